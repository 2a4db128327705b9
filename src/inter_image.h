/*
 * inter_image.h - the intermediate image: the sheared slices composited
 * front to back, before the warp resamples it into the final picture.
 * Internal. The compositors (composite.c, composite_color.c) write it a
 * chunk of rows at a time; the warp (warp.c) reads it.
 */
#ifndef SW_INTER_IMAGE_H
#define SW_INTER_IMAGE_H

#include "factor.h"

/* Four floats: a premultiplied sample, an intermediate pixel. */
typedef float v4f __attribute__((vector_size(16)));

/*
 * The intermediate image. Pixels are premultiplied colour and opacity, 4
 * floats; beside them each pixel's accumulator, the ray's optical depth in
 * ticks (the ruler reads its table there; the float path, whose
 * transparency is 1 - the opacity, keeps it only to end the ray where the
 * ruler does). One row more of opaque bits than of pixels, all set, is
 * what a row outside the current chunk reads.
 */
typedef struct inter_image {
    uint32_t w, h;
    float *rgba;            /* h rows of w pixels, 4 floats each, 16-aligned */
    uint32_t *acc;          /* h rows of w accumulators                      */
    uint64_t *opaque;       /* h + 1 rows of opaque_words words: a bit a
                               pixel, set once it is opaque
                               (composite_opaque.h); the last row all set */
    uint64_t *opaque_store; /* the allocation behind opaque              */
    float *depth;           /* h rows of w, or NULL: while compositing, the
                               fractional slice order where the opacity
                               reached the depth threshold; then its depth */
    float *depth_store;     /* the allocation behind depth                  */
    size_t capacity;        /* pixels allocated in rgba                     */
    size_t acc_capacity, opaque_capacity, depth_capacity;
    uint32_t opaque_words; /* words per row of opaque: (w + 63) / 64, up to
                              whole cache lines                         */
    /* Pixels outside [content_u0, content_u1) x [content_v0, content_v1)
       are empty (the warp need not look at them); the whole image unless
       the compositor says better. */
    uint32_t content_u0, content_u1, content_v0, content_v1;
    /* When spans_known (the compositor sets it for the frame): row v's
       pixels outside [span[2v], span[2v + 1]) are empty, and so are those
       of rows v - 1 .. v + 2 outside [reach[2v], reach[2v + 1]) (the rows
       a warp tap at row v reads), so the warp can skip footprints that
       read nothing. */
    uint32_t *span, *reach; /* 2 h entries each                        */
    size_t span_capacity;   /* entries allocated behind span and reach */
    int spans_known;
} inter_image;

/* Make room for a w x h intermediate image (kept between frames), with a
   depth plane if with_depth (else img->depth is NULL for this frame). */
sw_status inter_image_reserve(sw_context *ctx, inter_image *img, uint32_t w, uint32_t h,
                              int with_depth);
void inter_image_free(sw_context *ctx, inter_image *img);

/* Rows [v0, v1) before compositing: colour and opacity 0, accumulators
   acc_init, no pixel opaque, no depth yet. */
void inter_image_rows_begin(inter_image *img, uint32_t v0, uint32_t v1, uint32_t acc_init);

/* Rows [v0, v1) after compositing: each depth, held as the fractional
   front-to-back slice order where the threshold was reached, becomes the
   physical depth (factor.h: depth_of). */
void inter_image_rows_depth(inter_image *img, const factor_view *f, uint32_t v0, uint32_t v1);

/* With every row's span set (only its pixels in it can be other than
   empty): set the content box and the rows' reach from them, and
   spans_known. The compositors call it once a frame. */
void inter_image_spans_done(inter_image *img);

#endif /* SW_INTER_IMAGE_H */
