/*
 * composite.h - compositing sheared slices into the intermediate image.
 * Internal.
 */
#ifndef SW_COMPOSITE_H
#define SW_COMPOSITE_H

#include "factor.h"
#include "rle.h"
#include "ruler.h"
#include "shade.h"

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
                               (composite_internal.h); the last row all set */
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

/* With every row's span set (only its pixels in it can be other than
   empty): set the content box and the rows' reach from them, and
   spans_known. composite_frame calls it. */
void inter_image_spans_done(inter_image *img);

typedef struct composite_scene {
    const rle_volume *rle; /* the encoding along the principal axis */
    const factor_view *view;
    const float *palette_rgb; /* 3 floats a colour of the records      */
    const float *code_ticks;  /* VOXEL_CODES: a record's step, in ticks
                                 (2^RULER_FRAC_BITS to a mark)         */
    /* Shading (when shaded): the view's shader, prepared, and a table of
       SHADE_ENTRIES for each thread, cache-line aligned, which that thread
       fills and alone reads. (One table filled by all and read by all had
       each thread's lookups of entries another had written cross between
       cores: two threads on brainsmall take 14-16% less a frame now.) */
    const shader *shader;
    shade_entry *shade_tables;
    const ruler *ruler;
    sw_composite mode;
    int shaded;
    double depth_threshold; /* opacity for img->depth, when present  */
    unsigned slice_samples; /* samples a ray takes per slice (>= 1)  */
    /* The share of a slice step's ray that its samples between the slices
       stand for, as a fraction of the even split (each of m samples d / m):
       1, or less (SW_SLICE_SAMPLES_AUTO fading them in); in (0, 1] when
       slice_samples > 1. The sample on the slice stands for the rest. */
    double between_share;
    struct parallel_pool *pool; /* the renderer's workers, or NULL       */
    sw_isa isa;                 /* resolved: never SW_ISA_AUTO           */
} composite_scene;

/* Composite every slice front to back into img (already reserved to the
   view's intermediate size). */
sw_status composite_frame(sw_context *ctx, const composite_scene *scene, inter_image *img,
                          unsigned nthreads);

#endif /* SW_COMPOSITE_H */
