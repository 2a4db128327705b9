/*
 * composite.h - compositing sheared slices into the intermediate image.
 * Internal.
 */
#ifndef SW_COMPOSITE_H
#define SW_COMPOSITE_H

#include "cut.h"
#include "factor.h"
#include "inter_image.h"
#include "rle.h"
#include "ruler.h"
#include "shade.h"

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
       cores, which cost two threads a visible part of a frame.) */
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
    const cut_frame *cut;       /* the crop box and clipping planes      */
} composite_scene;

/* Composite every slice front to back into img (already reserved to the
   view's intermediate size). */
sw_status composite_frame(sw_context *ctx, const composite_scene *scene, inter_image *img,
                          unsigned nthreads);

#endif /* SW_COMPOSITE_H */
