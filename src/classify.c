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

sw_status classify_build(sw_context *ctx, const sw_volume *vol,
                         const sw_transfer *tf, const sw_render_options *opts,
                         classified *c)
{
    size_t n = volume_voxels(vol), i;
    int use_gradient = tf->gradient.count > 0;
    double smallest = 2.0, min_transparency;
    uint64_t kept = 0;
    uint32_t k, x, y, z;
    sw_status st;

    memset(c, 0, sizeof(*c));
    memcpy(c->dims, vol->desc.dims, sizeof(c->dims));
    memcpy(c->spacing, vol->desc.spacing, sizeof(c->spacing));
    class_mapping(vol, c);

    c->class_rgb = ctx_alloc_array(ctx, c->nclasses, 3 * sizeof(float));
    c->class_alpha = ctx_alloc_array(ctx, c->nclasses, sizeof(double));
    c->values = ctx_alloc_array(ctx, n, sizeof(float));
    c->alpha = ctx_alloc_array(ctx, n, sizeof(float));
    if (!c->class_rgb || !c->class_alpha || !c->values || !c->alpha) {
        classify_free(ctx, c);
        return ctx_fail_nomem(ctx, "the classified volume", n * 2 * sizeof(float));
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

    for (i = 0; i < n; i++)
        c->values[i] = (float)volume_value(vol, i);

    i = 0;
    for (z = 0; z < c->dims[2]; z++) {
        for (y = 0; y < c->dims[1]; y++) {
            for (x = 0; x < c->dims[0]; x++, i++) {
                double a = c->class_alpha[class_of(c, c->values[i])];
                if (use_gradient && a > opts->min_opacity) {
                    double g[3];
                    gradient_at(c, x, y, z, g);
                    a *= sw_transfer_gradient_factor(
                        tf, sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]));
                }
                if (a > opts->min_opacity) {
                    c->alpha[i] = (float)a;
                    if (a < smallest)
                        smallest = a;
                    kept++;
                } else {
                    c->alpha[i] = 0.0f;
                }
            }
        }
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
    double g[3], n[3];
    float a = c->alpha[i];

    if (a <= 0.0f)
        return 0;
    gradient_at(c, x, y, z, g);
    n[0] = -g[0] / c->spacing[0];
    n[1] = -g[1] / c->spacing[1];
    n[2] = -g[2] / c->spacing[2];
    out->step = (uint16_t)ruler_step(&c->ruler, a);
    out->class_id = (uint16_t)class_of(c, c->values[i]);
    out->normal = shade_encode_normal(n);
    return 1;
}

void classify_release_dense(sw_context *ctx, classified *c)
{
    ctx_free(ctx, c->values);
    ctx_free(ctx, c->alpha);
    c->values = NULL;
    c->alpha = NULL;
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
