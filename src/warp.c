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

static inline uint8_t to_byte(float x)
{
    if (!(x > 0.0f))
        return 0;
    if (x >= 1.0f)
        return 255;
    return (uint8_t)(x * 255.0f + 0.5f);
}

static void warp_worker(void *arg, unsigned thread)
{
    warp_job *job = arg;
    const warp_target *t = job->target;
    const double (*m)[3] = job->view->unwarp;
    uint32_t y;
    (void)thread;

    while ((y = parallel_next(&job->rows, 1)) < t->height) {
        uint8_t *line = (uint8_t *)t->pixels + (size_t)y * t->stride;
        double sy = y + 0.5;
        uint32_t x;
        for (x = 0; x < t->width; x++) {
            double sx = x + 0.5;
            double u = m[0][0] * sx + m[0][1] * sy + m[0][2];
            double v = m[1][0] * sx + m[1][1] * sy + m[1][2];
            double fu = floor(u), fv = floor(v);
            float a = (float)(u - fu), b = (float)(v - fv);
            float acc[4] = {0.0f, 0.0f, 0.0f, 0.0f};
            int32_t iu = 0, iv = 0;

            int inside = fu > -2.0 && fv > -2.0 && fu < (double)job->img->w &&
                         fv < (double)job->img->h;
            if (inside) {
                iu = (int32_t)fu;
                iv = (int32_t)fv;
                add_pixel(job->img, iu, iv, (1 - a) * (1 - b), acc);
                add_pixel(job->img, iu + 1, iv, a * (1 - b), acc);
                add_pixel(job->img, iu, iv + 1, (1 - a) * b, acc);
                add_pixel(job->img, iu + 1, iv + 1, a * b, acc);
            }
            if (t->depth != NULL)
                t->depth[(size_t)y * t->depth_stride + x] =
                    inside ? sample_depth(job->img, iu, iv, a, b) : INFINITY;
            if (t->format == WARP_RGBA_FLOAT) {
                float *o = (float *)(void *)line + 4 * (size_t)x;
                o[0] = acc[0];
                o[1] = acc[1];
                o[2] = acc[2];
                o[3] = acc[3];
            } else {
                uint8_t *o = line + 4 * (size_t)x;
                float rest = 1.0f - acc[3];
                o[0] = to_byte(acc[0] + rest * t->background[0]);
                o[1] = to_byte(acc[1] + rest * t->background[1]);
                o[2] = to_byte(acc[2] + rest * t->background[2]);
                o[3] = to_byte(acc[3]);
            }
        }
    }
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
