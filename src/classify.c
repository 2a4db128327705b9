/*
 * classify.c - from data values to classified voxels.
 *
 * The transfer function is evaluated once per class (a quantised data
 * value), not once per voxel. A voxel's opacity is its class's opacity
 * times the gradient ramp at its gradient magnitude (central differences,
 * data units per voxel, one-sided at the faces); at or below the minimum
 * opacity it is transparent and is never stored. Its ruler step is
 * computed against the ruler whose base comes from the smallest opacity
 * that remains (the paper's practical method). Normals are the negated
 * gradient in physical units (each difference divided by the spacing), so
 * they point out of dense material, quantised for the shading table.
 */
#include "classify.h"

#include <math.h>
#include <string.h>

#include "parallel.h"
#include "shade.h"
#include "transfer.h"
#include "volume.h"

#define FLOAT_CLASSES 65536u

static void class_mapping(const sw_volume *vol, classified *c)
{
    switch (vol->desc.type) {
    case SW_UINT8:
        c->nclasses = 256; c->class_lo = 0.0; c->class_scale = 1.0;
        return;
    case SW_INT8:
        c->nclasses = 256; c->class_lo = -128.0; c->class_scale = 1.0;
        return;
    case SW_UINT16:
        c->nclasses = 65536; c->class_lo = 0.0; c->class_scale = 1.0;
        return;
    case SW_INT16:
        c->nclasses = 65536; c->class_lo = -32768.0; c->class_scale = 1.0;
        return;
    case SW_UINT32:
    case SW_INT32:
    case SW_FLOAT32:
    case SW_FLOAT64:
        break;
    }
    c->nclasses = FLOAT_CLASSES;
    c->class_lo = vol->min;
    c->class_scale = vol->max > vol->min ? (FLOAT_CLASSES - 1) / (vol->max - vol->min) : 0.0;
}

static inline uint32_t class_of(const classified *c, float value)
{
    double q = ((double)value - c->class_lo) * c->class_scale + 0.5;
    if (!(q > 0.0))
        return 0;
    if (q >= c->nclasses)
        return c->nclasses - 1;
    return (uint32_t)q;
}

/* Central differences in index space, one-sided at the faces. */
static void gradient_at(const classified *c, uint32_t x, uint32_t y, uint32_t z,
                        double g[3])
{
    const size_t nx = c->dims[0], ny = c->dims[1];
    const size_t stride[3] = {1, nx, nx * ny};
    const uint32_t pos[3] = {x, y, z};
    const float *v = (c->shape != NULL ? c->shape : c->values) + (size_t)z * stride[2] +
                     (size_t)y * nx + x;
    int a;

    for (a = 0; a < 3; a++) {
        uint32_t n = c->dims[a];
        if (n < 2)
            g[a] = 0.0;
        else if (pos[a] == 0)
            g[a] = (double)v[stride[a]] - v[0];
        else if (pos[a] == n - 1)
            g[a] = (double)v[0] - v[-(ptrdiff_t)stride[a]];
        else
            g[a] = 0.5 * ((double)v[stride[a]] - v[-(ptrdiff_t)stride[a]]);
    }
}

/* Samples [first, first + count) as float, one loop per type. */
static void to_float(const sw_volume *vol, size_t first, size_t count, float *out)
{
    size_t i;
#define SW_CONVERT(T)                                                             \
    do {                                                                          \
        const T *in = (const T *)vol->samples + first;                            \
        for (i = 0; i < count; i++)                                               \
            out[i] = (float)in[i];                                                \
    } while (0)
    switch (vol->desc.type) {
    case SW_UINT8: SW_CONVERT(uint8_t); return;
    case SW_INT8: SW_CONVERT(int8_t); return;
    case SW_UINT16: SW_CONVERT(uint16_t); return;
    case SW_INT16: SW_CONVERT(int16_t); return;
    case SW_UINT32: SW_CONVERT(uint32_t); return;
    case SW_INT32: SW_CONVERT(int32_t); return;
    case SW_FLOAT32: SW_CONVERT(float); return;
    case SW_FLOAT64: SW_CONVERT(double); return;
    }
#undef SW_CONVERT
}

/* The gradient ramp at magnitude m: sw_transfer_gradient_factor's
   piecewise-linear curve (first point above m found by a scan: ramps have
   a handful of points), inlined for the per-voxel loop. */
static inline double gradient_factor(const tf_curve *g, double m)
{
    size_t n = g->count, i = 0;
    const tf_point *a, *b;
    if (n == 0)
        return 1.0;
    while (i < n && g->points[i].x <= m)
        i++;
    if (i == 0)
        return g->points[0].y[0];
    if (i == n)
        return g->points[n - 1].y[0];
    a = &g->points[i - 1];
    b = &g->points[i];
    return a->y[0] + (m - a->x) / (b->x - a->x) * (b->y[0] - a->y[0]);
}

/* The quantised outward normal from an index-space gradient. */
static inline uint16_t normal_of(const classified *c, const double g[3])
{
    double n[3];
    n[0] = -g[0] / c->spacing[0];
    n[1] = -g[1] / c->spacing[1];
    n[2] = -g[2] / c->spacing[2];
    return shade_encode_normal(n);
}

typedef struct classify_job {
    const sw_volume *vol;
    const sw_transfer *tf;
    classified *c;
    double min_opacity;
    int use_gradient;
    int stage;               /* 0: convert, 1: opacities                */
    parallel_counter next;
    double smallest[PARALLEL_MAX_THREADS];
    uint64_t kept[PARALLEL_MAX_THREADS];
} classify_job;

/* One z slice a work item: the samples as float (stage 0), then each
   voxel's opacity (stage 1: needs the neighbouring slices' samples). */
static void classify_worker(void *arg, unsigned thread)
{
    classify_job *job = arg;
    classified *c = job->c;
    const uint32_t nx = c->dims[0], ny = c->dims[1], nz = c->dims[2];
    const size_t slice = (size_t)nx * ny;
    double smallest = 2.0;
    uint64_t kept = 0;
    uint32_t z, y, x;

    while ((z = parallel_next(&job->next, 1)) < nz) {
        size_t i = (size_t)z * slice;
        if (job->stage == 0) {
            to_float(job->vol, i, slice, c->values + i);
            continue;
        }
        /* The gradient is computed once, for voxels that may be visible;
           it gives the gradient ramp's factor and, for the visible ones,
           the normal that the encodings store. */
        for (y = 0; y < ny; y++) {
            for (x = 0; x < nx; x++, i++) {
                double a = c->class_alpha[class_of(c, c->values[i])], g[3];
                if (!(a > job->min_opacity)) {
                    c->alpha[i] = 0.0f;
                    continue;
                }
                gradient_at(c, x, y, z, g);
                if (job->use_gradient)
                    a *= gradient_factor(&job->tf->gradient,
                                         sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]));
                if (a > job->min_opacity) {
                    c->alpha[i] = (float)a;
                    c->normal[i] = normal_of(c, g);
                    if (a < smallest)
                        smallest = a;
                    kept++;
                } else {
                    c->alpha[i] = 0.0f;
                }
            }
        }
    }
    if (smallest < job->smallest[thread])
        job->smallest[thread] = smallest;
    job->kept[thread] += kept;
}

static void classify_stage(classify_job *job, int stage, parallel_pool *pool,
                           sw_context *ctx)
{
    job->stage = stage;
    job->next.next = 0;
    if (pool != NULL)
        parallel_pool_run(pool, classify_worker, job);
    else
        parallel_run(ctx, 1, classify_worker, job);
}

sw_status classify_build(sw_context *ctx, const sw_volume *vol,
                         const sw_transfer *tf, const sw_render_options *opts,
                         classified *c, parallel_pool *pool)
{
    size_t n = volume_voxels(vol);
    double smallest = 2.0, min_transparency;
    uint64_t kept = 0;
    uint32_t k;
    unsigned t, nthreads = pool != NULL ? parallel_pool_threads(pool) : 1;
    classify_job job;
    sw_status st;

    memset(c, 0, sizeof(*c));
    memcpy(c->dims, vol->desc.dims, sizeof(c->dims));
    memcpy(c->spacing, vol->desc.spacing, sizeof(c->spacing));
    class_mapping(vol, c);

    c->class_rgb = ctx_alloc_array(ctx, c->nclasses, 3 * sizeof(float));
    c->class_alpha = ctx_alloc_array(ctx, c->nclasses, sizeof(double));
    c->values = ctx_alloc_array(ctx, n, sizeof(float));
    c->alpha = ctx_alloc_array(ctx, n, sizeof(float));
    c->normal = ctx_alloc_array(ctx, n, sizeof(uint16_t));
    if (!c->class_rgb || !c->class_alpha || !c->values || !c->alpha || !c->normal) {
        classify_free(ctx, c);
        return ctx_fail_nomem(ctx, "the classified volume", n * 10);
    }

    for (k = 0; k < c->nclasses; k++) {
        double rgba[4];
        double value = c->class_scale > 0.0 ? c->class_lo + k / c->class_scale
                                            : c->class_lo;
        sw_transfer_eval(tf, value, rgba);
        c->class_rgb[3 * k + 0] = (float)rgba[0];
        c->class_rgb[3 * k + 1] = (float)rgba[1];
        c->class_rgb[3 * k + 2] = (float)rgba[2];
        c->class_alpha[k] = rgba[3];
    }

    memset(&job, 0, sizeof(job));
    job.vol = vol;
    job.tf = tf;
    job.c = c;
    job.min_opacity = opts->min_opacity;
    job.use_gradient = tf->gradient.count > 0;
    for (t = 0; t < PARALLEL_MAX_THREADS; t++)
        job.smallest[t] = 2.0;
    classify_stage(&job, 0, pool, ctx);
    classify_stage(&job, 1, pool, ctx);
    for (t = 0; t < nthreads; t++) {
        if (job.smallest[t] < smallest)
            smallest = job.smallest[t];
        kept += job.kept[t];
    }

    c->nontransparent = kept;
    if (kept == 0)
        smallest = opts->min_opacity > 0.0 ? opts->min_opacity : 1.0 / 512;
    c->smallest_opacity = smallest;

    min_transparency = 1.0 - opts->max_opacity;
    if (min_transparency < 1.0 / (1 << 20))
        min_transparency = 1.0 / (1 << 20);
    st = ruler_build(ctx, &c->ruler, smallest, min_transparency,
                     RULER_DEFAULT_PRECISION);
    if (st != SW_OK) {
        classify_free(ctx, c);
        return st;
    }
    return SW_OK;
}

int classify_voxel(const classified *c, uint32_t x, uint32_t y, uint32_t z,
                   voxel_record *out)
{
    size_t i = ((size_t)z * c->dims[1] + y) * c->dims[0] + x;
    float a = c->alpha[i];

    if (a <= 0.0f)
        return 0;
    if (c->normal != NULL) {
        out->normal = c->normal[i];
    } else {
        double g[3];
        gradient_at(c, x, y, z, g);
        out->normal = normal_of(c, g);
    }
    out->step = (uint16_t)ruler_step(&c->ruler, a);
    out->class_id = (uint16_t)class_of(c, c->values[i]);
    return 1;
}

void classify_release_dense(sw_context *ctx, classified *c)
{
    ctx_free(ctx, c->values);
    ctx_free(ctx, c->alpha);
    ctx_free(ctx, c->normal);
    c->values = NULL;
    c->alpha = NULL;
    c->normal = NULL;
    c->shape = NULL;
}

void classify_free(sw_context *ctx, classified *c)
{
    classify_release_dense(ctx, c);
    ctx_free(ctx, c->class_rgb);
    ctx_free(ctx, c->class_alpha);
    ruler_free(ctx, &c->ruler);
    c->class_rgb = NULL;
    c->class_alpha = NULL;
}
