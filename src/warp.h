/*
 * warp.h - the 2-D warp from the intermediate image to the final one.
 * Internal.
 */
#ifndef SW_WARP_H
#define SW_WARP_H

#include "inter_image.h"
#include "parallel.h"

typedef enum warp_format {
    WARP_RGBA8_OVER_BACKGROUND, /* 8-bit, colour over the background, A = opacity */
    WARP_RGBA_FLOAT             /* float, premultiplied, no background          */
} warp_format;

typedef struct warp_target {
    warp_format format;
    uint32_t width, height;
    void *pixels;
    size_t stride; /* bytes between rows                       */
    float background[3];
    float *depth;        /* or NULL; needs the intermediate depth     */
    size_t depth_stride; /* floats between rows                       */
    sw_warp_filter filter;
    sw_isa isa; /* resolved: never SW_ISA_AUTO               */
} warp_target;

/* Resample the intermediate image (opacities, after composite_frame) into
   the target by the view's affine warp, with the target's filter. */
sw_status warp_frame(sw_context *ctx, const factor_view *view, const inter_image *img,
                     const warp_target *target, unsigned nthreads);
/* The same on a pool's threads. */
void warp_frame_pool(struct parallel_pool *pool, const factor_view *view,
                     const inter_image *img, const warp_target *target);

/* Near the switch of the principal axis: the target's pixels (and depth,
   when it has one) from two float frames of width x height, packed rows,
   (1 - share) of first and share of second (render.c); on the pool's
   threads, or on the caller's for a NULL pool. */
void warp_blend(struct parallel_pool *pool, const float *first, const float *second,
                float share, const float *first_depth, const float *second_depth,
                const warp_target *target);

#endif /* SW_WARP_H */
