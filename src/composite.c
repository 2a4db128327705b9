/*
 * composite.c - front-to-back compositing of the sheared slices into the
 * intermediate image, with the transparency ruler or the float over
 * operator.
 *
 * Resampling. Slice k is translated by (shear_i k + trans_i, shear_j k +
 * trans_j), so intermediate pixel (u, v) lies over slice point
 * (u + oi, v + oj), oi = di + a with di integer and 0 <= a < 1 the same for
 * the whole slice (factor_slice_offset). The sample is the bilinear blend
 * of voxels (p, q), (p+1, q), (p, q+1), (p+1, q+1), p = u + di, q = v + dj,
 * with weights (1-a)(1-b), a(1-b), (1-a)b, ab. Intermediate row v thus
 * reads voxel scanlines q and q + 1 only.
 *
 * What is interpolated. A voxel is (C, St): colour and ruler step. Steps
 * are optical depths in units of a mark, the quantity that is linear in
 * the emission-absorption model, so the sample's step is the blend of the
 * voxels' steps, scaled by the sample distance d (opacity correction: a
 * sample that stands for d units of ray has transparency (1-O)^d, i.e.
 * step d St). The colour is blended weighted by step, so a transparent
 * neighbour does not darken it: C = sum w St C / sum w St. The weights and
 * d are per-slice constants, folded together.
 *
 * The ruler path. Pixel accumulator s (integer steps); a sample of step S
 * (rounded) and colour C adds C (R[s] - R[s + S]) and s += S. R reads 0 at
 * and past the ruler's length L, so a pixel is opaque once s >= L and
 * R[s + S] never needs a bounds test (S is clamped to L, the table holds
 * 2L + 2 entries). The float path keeps a transparency T instead: adds
 * C T (1 - t), t = exp(-mark S) unrounded, and T *= t, until T falls to
 * the ruler's smallest transparency.
 *
 * Skipping. Transparent runs: each scanline pair is reduced to the
 * intervals of pixels whose footprint touches a non-transparent voxel, and
 * only those pixels are visited. Opaque pixels: a row has skip links
 * next[u], with next[u] == u for a pixel still accumulating; when a pixel
 * becomes opaque, next[u] = u + 1, and finding the next live pixel follows
 * the links with path compression (next[w] == w is a sentinel), so a run of
 * opaque pixels is crossed in near constant time instead of being tested
 * pixel by pixel, as in Lacroute's renderer.
 *
 * Parallelism. Rows of the intermediate image are independent; threads take
 * chunks of rows and composite all slices into them.
 */
#include "composite.h"

#include <math.h>
#include <string.h>

#include "parallel.h"

#define ROW_CHUNK 8u

sw_status inter_image_reserve(sw_context *ctx, inter_image *img, uint32_t w,
                              uint32_t h, int with_depth)
{
    size_t npix, nnext;
    if (!checked_mul_size(w, h, &npix) ||
        !checked_mul_size((size_t)w + 1, h, &nnext))
        return ctx_fail(ctx, SW_ERR_LIMIT, "intermediate image %ux%u is too large", w, h);
    if (npix > img->pixel_capacity) {
        inter_pixel *p = ctx_alloc_array(ctx, npix, sizeof(*p));
        if (p == NULL)
            return ctx_fail_nomem(ctx, "the intermediate image", npix * sizeof(*p));
        ctx_free(ctx, img->pixels);
        img->pixels = p;
        img->pixel_capacity = npix;
    }
    if (nnext > img->next_capacity) {
        uint32_t *n = ctx_alloc_array(ctx, nnext, sizeof(*n));
        if (n == NULL)
            return ctx_fail_nomem(ctx, "the skip links", nnext * sizeof(*n));
        ctx_free(ctx, img->next);
        img->next = n;
        img->next_capacity = nnext;
    }
    if (with_depth && npix > img->depth_capacity) {
        float *d = ctx_alloc_array(ctx, npix, sizeof(*d));
        if (d == NULL)
            return ctx_fail_nomem(ctx, "the depth plane", npix * sizeof(*d));
        ctx_free(ctx, img->depth_store);
        img->depth_store = d;
        img->depth_capacity = npix;
    }
    img->depth = with_depth ? img->depth_store : NULL;
    img->w = w;
    img->h = h;
    return SW_OK;
}

void inter_image_free(sw_context *ctx, inter_image *img)
{
    ctx_free(ctx, img->pixels);
    ctx_free(ctx, img->next);
    ctx_free(ctx, img->depth_store);
    memset(img, 0, sizeof(*img));
}

/* ---- skip links ---------------------------------------------------------- */

/* The first pixel at or after u that is not opaque (w if none). */
static inline uint32_t skip_find(uint32_t *next, uint32_t u)
{
    uint32_t root = u, n;
    while (next[root] != root)
        root = next[root];
    while (next[u] != root && u != root) {
        n = next[u];
        next[u] = root;
        u = n;
    }
    return root;
}

/* ---- reading a scanline in column order ---------------------------------- */

typedef struct run_cursor {
    const uint16_t *runs;
    uint32_t nruns, r;           /* current run; odd runs are visible   */
    int32_t start, end;          /* its columns [start, end)            */
    const voxel_record *data;    /* first voxel of the current run      */
} run_cursor;

static inline void cursor_init(run_cursor *cu, const rle_volume *rle, int32_t j,
                               uint32_t k)
{
    if (j < 0 || (uint32_t)j >= rle->nj) {
        cu->runs = NULL;
        cu->data = NULL;
        cu->nruns = 0;
    } else {
        rle_scanline(rle, (uint32_t)j, k, &cu->runs, &cu->nruns, &cu->data);
    }
    cu->r = 0;
    cu->start = 0;
    cu->end = cu->nruns ? cu->runs[0] : INT32_MAX;
}

/* The voxel at column c, or NULL if it is transparent or outside. Columns
   must be asked for in non-decreasing order. */
static inline const voxel_record *cursor_at(run_cursor *cu, int32_t c)
{
    if (c < 0)
        return NULL;
    while (c >= cu->end) {
        if (cu->r & 1)
            cu->data += cu->end - cu->start;
        cu->r++;
        cu->start = cu->end;
        cu->end = cu->r < cu->nruns ? cu->end + cu->runs[cu->r] : INT32_MAX;
    }
    return (cu->r & 1) && cu->r < cu->nruns ? cu->data + (c - cu->start) : NULL;
}

/* ---- pixel intervals that a scanline pair touches -------------------------- */

typedef struct interval {
    int32_t lo, hi; /* pixels [lo, hi) */
} interval;

/* Pixels u whose footprint (columns u+di, u+di+1) meets a visible voxel. */
static uint32_t scanline_intervals(const run_cursor *cu, int32_t di, interval *out)
{
    uint32_t n = 0, q;
    int32_t c = 0;
    for (q = 0; q < cu->nruns; q++) {
        int32_t len = cu->runs[q];
        if (q & 1) {
            out[n].lo = c - 1 - di;
            out[n].hi = c + len - di;
            n++;
        }
        c += len;
    }
    return n;
}

/* Union of two sorted interval lists, clipped to [0, w). */
static uint32_t merge_intervals(const interval *a, uint32_t na, const interval *b,
                                uint32_t nb, int32_t w, interval *out)
{
    uint32_t ia = 0, ib = 0, n = 0;
    while (ia < na || ib < nb) {
        interval x;
        if (ib >= nb || (ia < na && a[ia].lo <= b[ib].lo))
            x = a[ia++];
        else
            x = b[ib++];
        if (x.lo < 0)
            x.lo = 0;
        if (x.hi > w)
            x.hi = w;
        if (x.lo >= x.hi)
            continue;
        if (n > 0 && x.lo <= out[n - 1].hi) {
            if (x.hi > out[n - 1].hi)
                out[n - 1].hi = x.hi;
        } else {
            out[n++] = x;
        }
    }
    return n;
}

/* ---- the kernel ----------------------------------------------------------- */

typedef struct slice_setup {
    int32_t di, dj;   /* integer offsets: voxel column = u + di, row = v + dj */
    float order;      /* front-to-back position of the slice: 0, 1, ...      */
    float w[4];       /* bilinear weights times the sample distance:
                         (p,q) (p+1,q) (p,q+1) (p+1,q+1)                  */
} slice_setup;

typedef struct frame_job {
    const composite_scene *scene;
    inter_image *img;
    slice_setup *slices;   /* in front-to-back order                      */
    uint32_t *slice_k;     /* slice index of each                         */
    interval *scratch;     /* per thread: 3 lists of max_intervals        */
    uint32_t max_intervals;
    parallel_counter rows;
    float min_transparency;
    float depth_steps;     /* ruler path: steps at the depth threshold      */
    float depth_log;       /* float path: ln(1 - depth threshold)           */
    float depth_opacity_left; /* float path: 1 - depth threshold            */
} frame_job;

/* Add one voxel's share to the sample's step and step-weighted colour. */
SW_INLINE void gather(const voxel_record *vx, float w, const float *class_rgb,
                      const shade_entry *shade, int shaded, float *step, float col[3])
{
    const float *base = class_rgb + 3 * (size_t)vx->class_id;
    float ws = w * (float)vx->step;
    *step += ws;
    if (shaded) {
        shade_entry e = shade[vx->normal];
        col[0] += ws * (base[0] * e.diffuse + e.specular);
        col[1] += ws * (base[1] * e.diffuse + e.specular);
        col[2] += ws * (base[2] * e.diffuse + e.specular);
    } else {
        col[0] += ws * base[0];
        col[1] += ws * base[1];
        col[2] += ws * base[2];
    }
}

SW_INLINE void composite_row(const frame_job *job, const slice_setup *sl, uint32_t k,
                             uint32_t v, interval *scratch, sw_composite mode,
                             int shaded, int depth)
{
    const composite_scene *sc = job->scene;
    inter_image *img = job->img;
    inter_pixel *row = img->pixels + (size_t)v * img->w;
    uint32_t *next = img->next + (size_t)v * (img->w + 1);
    float *zrow = depth ? img->depth + (size_t)v * img->w : NULL;
    const float *R = sc->ruler->table;
    const uint32_t L = sc->ruler->length;
    const float mark = (float)sc->ruler->mark;
    const float tmin = job->min_transparency;
    interval *ta = scratch, *tb = scratch + job->max_intervals;
    interval *merged = scratch + 2 * job->max_intervals;
    run_cursor top, bot;
    uint32_t na, nb, nm, m;
    int32_t q = (int32_t)v + sl->dj;

    cursor_init(&top, sc->rle, q, k);
    cursor_init(&bot, sc->rle, q + 1, k);
    if (top.nruns == 0 && bot.nruns == 0)
        return;
    na = scanline_intervals(&top, sl->di, ta);
    nb = scanline_intervals(&bot, sl->di, tb);
    nm = merge_intervals(ta, na, tb, nb, (int32_t)img->w, merged);

    for (m = 0; m < nm; m++) {
        uint32_t u = skip_find(next, (uint32_t)merged[m].lo);
        const uint32_t end = (uint32_t)merged[m].hi;
        while (u < end) {
            int32_t p = (int32_t)u + sl->di;
            const voxel_record *v00 = cursor_at(&top, p);
            const voxel_record *v10 = cursor_at(&top, p + 1);
            const voxel_record *v01 = cursor_at(&bot, p);
            const voxel_record *v11 = cursor_at(&bot, p + 1);
            float step = 0.0f, col[3] = {0.0f, 0.0f, 0.0f};
            inter_pixel *px = row + u;

            if (v00) gather(v00, sl->w[0], sc->class_rgb, sc->shade, shaded, &step, col);
            if (v10) gather(v10, sl->w[1], sc->class_rgb, sc->shade, shaded, &step, col);
            if (v01) gather(v01, sl->w[2], sc->class_rgb, sc->shade, shaded, &step, col);
            if (v11) gather(v11, sl->w[3], sc->class_rgb, sc->shade, shaded, &step, col);

            if (step > 0.0f) {
                if (mode == SW_COMPOSITE_RULER) {
                    uint32_t s = px->acc.steps;
                    uint32_t S = (uint32_t)(step + 0.5f);
                    float share;
                    if (S > L)
                        S = L;
                    share = (R[s] - R[s + S]) / step;
                    px->r += share * col[0];
                    px->g += share * col[1];
                    px->b += share * col[2];
                    if (depth && zrow[u] == INFINITY && (float)(s + S) >= job->depth_steps)
                        zrow[u] = sl->order - 0.5f + (job->depth_steps - (float)s) / (float)S;
                    s += S;
                    px->acc.steps = s;
                    if (s >= L)
                        next[u] = u + 1;
                } else {
                    float T = px->acc.transparency;
                    float t = expf(-mark * step);
                    float share = T * (1.0f - t) / step;
                    px->r += share * col[0];
                    px->g += share * col[1];
                    px->b += share * col[2];
                    if (depth && zrow[u] == INFINITY && T * t <= job->depth_opacity_left)
                        zrow[u] = sl->order - 0.5f + (job->depth_log - logf(T)) / (-mark * step);
                    T *= t;
                    px->acc.transparency = T;
                    if (T <= tmin)
                        next[u] = u + 1;
                }
            }
            u = skip_find(next, u + 1);
        }
    }
}

#define COMPOSITE_VARIANT(name, mode, shaded, depth)                              \
    static void name(const frame_job *job, const slice_setup *sl, uint32_t k,     \
                     uint32_t v, interval *scratch)                               \
    {                                                                             \
        composite_row(job, sl, k, v, scratch, mode, shaded, depth);               \
    }

COMPOSITE_VARIANT(row_ruler_flat, SW_COMPOSITE_RULER, 0, 0)
COMPOSITE_VARIANT(row_ruler_shaded, SW_COMPOSITE_RULER, 1, 0)
COMPOSITE_VARIANT(row_float_flat, SW_COMPOSITE_FLOAT, 0, 0)
COMPOSITE_VARIANT(row_float_shaded, SW_COMPOSITE_FLOAT, 1, 0)
COMPOSITE_VARIANT(row_ruler_flat_depth, SW_COMPOSITE_RULER, 0, 1)
COMPOSITE_VARIANT(row_ruler_shaded_depth, SW_COMPOSITE_RULER, 1, 1)
COMPOSITE_VARIANT(row_float_flat_depth, SW_COMPOSITE_FLOAT, 0, 1)
COMPOSITE_VARIANT(row_float_shaded_depth, SW_COMPOSITE_FLOAT, 1, 1)

typedef void (*row_kernel)(const frame_job *, const slice_setup *, uint32_t,
                           uint32_t, interval *);

/* The kernels, chosen once per frame: [mode][shaded][depth]. */
static const row_kernel row_kernels[2][2][2] = {
    {{row_ruler_flat, row_ruler_flat_depth}, {row_ruler_shaded, row_ruler_shaded_depth}},
    {{row_float_flat, row_float_flat_depth}, {row_float_shaded, row_float_shaded_depth}},
};

static void composite_worker(void *arg, unsigned thread)
{
    frame_job *job = arg;
    const composite_scene *sc = job->scene;
    inter_image *img = job->img;
    interval *scratch = job->scratch + (size_t)thread * 3 * job->max_intervals;
    const uint32_t nk = sc->view->nk;
    const float *R = sc->ruler->table;
    const factor_view *f = sc->view;
    const row_kernel kernel =
        row_kernels[sc->mode == SW_COMPOSITE_FLOAT][sc->shaded != 0][img->depth != NULL];
    uint32_t v0;

    while ((v0 = parallel_next(&job->rows, ROW_CHUNK)) < img->h) {
        uint32_t v1 = v0 + ROW_CHUNK < img->h ? v0 + ROW_CHUNK : img->h;
        uint32_t v, n, u;

        for (v = v0; v < v1; v++) {
            inter_pixel *row = img->pixels + (size_t)v * img->w;
            uint32_t *next = img->next + (size_t)v * (img->w + 1);
            for (u = 0; u < img->w; u++) {
                row[u].r = row[u].g = row[u].b = 0.0f;
                if (sc->mode == SW_COMPOSITE_RULER)
                    row[u].acc.steps = 0;
                else
                    row[u].acc.transparency = 1.0f;
                next[u] = u;
            }
            next[img->w] = img->w;
            if (img->depth != NULL)
                for (u = 0; u < img->w; u++)
                    img->depth[(size_t)v * img->w + u] = INFINITY;
        }
        for (n = 0; n < nk; n++)
            for (v = v0; v < v1; v++)
                kernel(job, &job->slices[n], job->slice_k[n], v, scratch);
        for (v = v0; v < v1; v++) {
            inter_pixel *row = img->pixels + (size_t)v * img->w;
            for (u = 0; u < img->w; u++) {
                if (sc->mode == SW_COMPOSITE_RULER)
                    row[u].acc.alpha = 1.0f - R[row[u].acc.steps];
                else
                    row[u].acc.alpha = 1.0f - row[u].acc.transparency;
            }
            if (img->depth != NULL) {
                /* slice order -> slice index -> physical depth */
                float *z = img->depth + (size_t)v * img->w;
                for (u = 0; u < img->w; u++) {
                    double k;
                    if (z[u] == INFINITY)
                        continue;
                    k = f->front_to_back_step > 0 ? z[u] : (double)(nk - 1) - z[u];
                    z[u] = (float)(f->depth_of[0] * u + f->depth_of[1] * v +
                                   f->depth_of[2] * k + f->depth_of[3]);
                }
            }
        }
    }
}

sw_status composite_frame(sw_context *ctx, const composite_scene *scene,
                          inter_image *img, unsigned nthreads)
{
    const factor_view *f = scene->view;
    frame_job job;
    uint32_t n, k;
    size_t scratch_count;
    double d = f->sample_distance;

    memset(&job, 0, sizeof(job));
    job.scene = scene;
    job.img = img;
    job.min_transparency = (float)ruler_transparency(scene->ruler,
                                                     scene->ruler->length - 0.5);
    if (img->depth != NULL) {
        double th = scene->depth_threshold;
        job.depth_log = (float)log1p(-th);
        job.depth_steps = (float)(-log1p(-th) / scene->ruler->mark);
        job.depth_opacity_left = (float)(1.0 - th);
    }
    /* A scanline of ni voxels has at most ni/2 + 1 visible runs. */
    job.max_intervals = f->ni / 2 + 2;
    if (!checked_mul_size((size_t)job.max_intervals * 3, nthreads, &scratch_count))
        return ctx_fail(ctx, SW_ERR_LIMIT, "compositing scratch too large");
    job.slices = ctx_alloc_array(ctx, f->nk, sizeof(*job.slices));
    job.slice_k = ctx_alloc_array(ctx, f->nk, sizeof(*job.slice_k));
    job.scratch = ctx_alloc_array(ctx, scratch_count, sizeof(*job.scratch));
    if (!job.slices || !job.slice_k || !job.scratch) {
        ctx_free(ctx, job.slices);
        ctx_free(ctx, job.slice_k);
        ctx_free(ctx, job.scratch);
        return ctx_fail_nomem(ctx, "compositing scratch", scratch_count * sizeof(interval));
    }

    for (n = 0; n < f->nk; n++) {
        double a, b;
        slice_setup *sl = &job.slices[n];
        k = f->front_to_back_step > 0 ? n : f->nk - 1 - n;
        job.slice_k[n] = k;
        sl->order = (float)n;
        factor_slice_offset(f->trans_i, f->shear_i, k, &sl->di, &a);
        factor_slice_offset(f->trans_j, f->shear_j, k, &sl->dj, &b);
        sl->w[0] = (float)(d * (1.0 - a) * (1.0 - b));
        sl->w[1] = (float)(d * a * (1.0 - b));
        sl->w[2] = (float)(d * (1.0 - a) * b);
        sl->w[3] = (float)(d * a * b);
    }

    parallel_run(ctx, nthreads, composite_worker, &job);

    ctx_free(ctx, job.slices);
    ctx_free(ctx, job.slice_k);
    ctx_free(ctx, job.scratch);
    return SW_OK;
}
