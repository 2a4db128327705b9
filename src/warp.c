/*
 * warp.c - the warp: each final pixel centre (x + 1/2, y + 1/2) maps back
 * through the inverse of the view's affine warp to a point (u, v) of the
 * intermediate image, where the four nearest intermediate pixels are
 * blended bilinearly. Intermediate pixels hold premultiplied colour and
 * opacity, so blending them is correct at silhouettes; outside the
 * intermediate image the volume is empty. The final colour is then put
 * over the background.
 *
 * Depth is not a quantity to blend across a silhouette: where all four
 * neighbours have a depth it is interpolated like colour, elsewhere the
 * nearest neighbour's (possibly infinite) depth is taken.
 */
#include "warp.h"

#include <math.h>
#include <string.h>

#include "composite_internal.h"
#include "parallel.h"

typedef struct warp_job {
    const factor_view *view;
    const inter_image *img;
    const warp_target *target;
    parallel_counter rows;
} warp_job;

static inline void add_pixel(const inter_image *img, int32_t u, int32_t v, float w,
                             float acc[4])
{
    const float *p;
    if (u < 0 || v < 0 || (uint32_t)u >= img->w || (uint32_t)v >= img->h)
        return;
    p = img->rgba + 4 * ((size_t)v * img->w + (uint32_t)u);
    acc[0] += w * p[0];
    acc[1] += w * p[1];
    acc[2] += w * p[2];
    acc[3] += w * p[3];
}

static inline float depth_at(const inter_image *img, int32_t u, int32_t v)
{
    if (u < 0 || v < 0 || (uint32_t)u >= img->w || (uint32_t)v >= img->h)
        return INFINITY;
    return img->depth[(size_t)v * img->w + (uint32_t)u];
}

static float sample_depth(const inter_image *img, int32_t u, int32_t v, float a, float b)
{
    const float z[4] = {depth_at(img, u, v), depth_at(img, u + 1, v),
                        depth_at(img, u, v + 1), depth_at(img, u + 1, v + 1)};
    const float w[4] = {(1 - a) * (1 - b), a * (1 - b), (1 - a) * b, a * b};
    int i, nearest = 0;
    if (isfinite(z[0]) && isfinite(z[1]) && isfinite(z[2]) && isfinite(z[3]))
        return w[0] * z[0] + w[1] * z[1] + w[2] * z[2] + w[3] * z[3];
    for (i = 1; i < 4; i++)
        if (w[i] > w[nearest])
            nearest = i;
    return z[nearest];
}

/* Clip [*lo, *hi) to the x where a0 + da * (x + 1/2) lies in (amin, amax). */
static void clip_range(double a0, double da, double amin, double amax, double *lo,
                       double *hi)
{
    if (da == 0.0) {
        double a = a0;
        if (!(a > amin && a < amax))
            *hi = *lo;
        return;
    }
    {
        double x1 = (amin - a0) / da - 0.5, x2 = (amax - a0) / da - 0.5;
        if (x1 > x2) {
            double t = x1;
            x1 = x2;
            x2 = t;
        }
        if (x1 > *lo)
            *lo = x1;
        if (x2 < *hi)
            *hi = x2;
    }
}

static inline void store_pixel(const warp_target *t, uint8_t *line, uint32_t x,
                               const v4f c)
{
    if (t->format == WARP_RGBA_FLOAT) {
        memcpy((float *)(void *)line + 4 * (size_t)x, &c, sizeof(c));
    } else {
        typedef int32_t v4i __attribute__((vector_size(16)));
        const v4f bg = {t->background[0], t->background[1], t->background[2], 0.0f};
        uint8_t *o = line + 4 * (size_t)x;
        v4f f = c + bg * (1.0f - c[3]);
        v4i q;
        int i;
        for (i = 0; i < 4; i++) {
            float e = f[i] > 0.0f ? f[i] : 0.0f; /* NaN-safe clamp to [0, 1] */
            f[i] = e < 1.0f ? e : 1.0f;
        }
        q = __builtin_convertvector(f * 255.0f + 0.5f, v4i);
        o[0] = (uint8_t)q[0];
        o[1] = (uint8_t)q[1];
        o[2] = (uint8_t)q[2];
        o[3] = (uint8_t)q[3];
    }
}

/*
 * One row. Where the pixel's footprint lies wholly outside the
 * intermediate image it is background; where all four neighbours are
 * inside, the blend needs no bounds tests; the few pixels between take the
 * careful path. (u, v) advance by a constant per pixel.
 */
static void warp_row(const warp_job *job, uint32_t y)
{
    const warp_target *t = job->target;
    const inter_image *img = job->img;
    const double (*m)[3] = job->view->unwarp;
    uint8_t *line = (uint8_t *)t->pixels + (size_t)y * t->stride;
    float *zline = t->depth ? t->depth + (size_t)y * t->depth_stride : NULL;
    const double sy = y + 0.5;
    const double u0 = m[0][1] * sy + m[0][2], du = m[0][0];
    const double v0 = m[1][1] * sy + m[1][2], dv = m[1][0];
    const v4f empty = {0.0f, 0.0f, 0.0f, 0.0f};
    const v4f *px = (const v4f *)(const void *)img->rgba;
    double lo = 0.0, hi = t->width, flo = 0.0, fhi = t->width;
    uint32_t x, touch_lo, touch_hi, fast_lo, fast_hi;

    clip_range(u0, du, -1.0, (double)img->w, &lo, &hi);
    clip_range(v0, dv, -1.0, (double)img->h, &lo, &hi);
    clip_range(u0, du, 0.0, (double)img->w - 1.0, &flo, &fhi);
    clip_range(v0, dv, 0.0, (double)img->h - 1.0, &flo, &fhi);
    touch_lo = lo <= 0.0 ? 0 : (uint32_t)floor(lo);
    touch_hi = hi <= lo ? touch_lo : hi >= t->width ? t->width : (uint32_t)ceil(hi) + 1;
    if (touch_hi > t->width)
        touch_hi = t->width;
    /* the fast range, one pixel in from its bounds for rounding */
    fast_lo = flo + 1.0 <= 0.0 ? 0 : (uint32_t)ceil(flo + 1.0);
    fast_hi = fhi - 1.0 <= (double)fast_lo ? fast_lo : (uint32_t)floor(fhi - 1.0);
    if (fast_lo < touch_lo)
        fast_lo = touch_lo;
    if (fast_hi > touch_hi)
        fast_hi = touch_hi;
    if (fast_hi < fast_lo)
        fast_hi = fast_lo;

    for (x = 0; x < t->width; x++) {
        if (x == touch_lo && x < touch_hi) {
            /* the part of the row the intermediate image reaches */
            for (; x < touch_hi; x++) {
                double u = u0 + du * (x + 0.5), v = v0 + dv * (x + 0.5);
                int32_t iu, iv;
                float a, b;
                v4f c;
                if (!(u > -1.0 && v > -1.0)) {
                    /* the range is rounded outwards: this one is outside */
                    store_pixel(t, line, x, empty);
                    if (zline)
                        zline[x] = INFINITY;
                    continue;
                }
                /* u, v > -1: truncation after adding 1 is floor, without
                   a call to floor() */
                iu = (int32_t)(u + 1.0) - 1;
                iv = (int32_t)(v + 1.0) - 1;
                a = (float)(u - iu);
                b = (float)(v - iv);
                if (x >= fast_lo && x < fast_hi) {
                    const v4f *p = px + (size_t)iv * img->w + iu;
                    c = p[0] * ((1 - a) * (1 - b)) + p[1] * (a * (1 - b)) +
                        p[img->w] * ((1 - a) * b) + p[img->w + 1] * (a * b);
                } else {
                    float acc[4] = {0.0f, 0.0f, 0.0f, 0.0f};
                    add_pixel(img, iu, iv, (1 - a) * (1 - b), acc);
                    add_pixel(img, iu + 1, iv, a * (1 - b), acc);
                    add_pixel(img, iu, iv + 1, (1 - a) * b, acc);
                    add_pixel(img, iu + 1, iv + 1, a * b, acc);
                    c = (v4f){acc[0], acc[1], acc[2], acc[3]};
                }
                store_pixel(t, line, x, c);
                if (zline)
                    zline[x] = sample_depth(img, iu, iv, a, b);
            }
            if (x >= t->width)
                break;
        }
        store_pixel(t, line, x, empty);
        if (zline)
            zline[x] = INFINITY;
    }
}

static void warp_worker(void *arg, unsigned thread)
{
    warp_job *job = arg;
    uint32_t y;
    (void)thread;
    while ((y = parallel_next(&job->rows, 1)) < job->target->height)
        warp_row(job, y);
}

sw_status warp_frame(sw_context *ctx, const factor_view *view,
                     const inter_image *img, const warp_target *target,
                     unsigned nthreads)
{
    warp_job job;
    job.view = view;
    job.img = img;
    job.target = target;
    job.rows.next = 0;
    return parallel_run(ctx, nthreads, warp_worker, &job);
}
