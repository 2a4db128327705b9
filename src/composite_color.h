/*
 * composite_color.h - compositing with the colour ruler (equation 15).
 * Internal; the kernel is composite_color.c.
 */
#ifndef SW_COMPOSITE_COLOR_H
#define SW_COMPOSITE_COLOR_H

#include "composite.h"

typedef struct color_scene {
    const rle_volume *rle; /* the encoding along the principal axis     */
    const factor_view *view;
    const shader *shader; /* shading: as composite_scene's             */
    shade_entry *shade_tables;
    int shaded;
    int labels;               /* classes are labels: nearest neighbour     */
    double depth_threshold;   /* opacity for img->depth, when present      */
    const ruler *ruler;       /* 32-bit steps (ticks)                      */
    const color_ruler *table; /* built for view->sample_distance           */
    const int32_t *column;    /* class -> material column, -1: transparent */
    uint32_t nclasses;
    const float *material; /* 4 floats a material: r, g, b, 1           */
    /* Pre-integration (table NULL then): over the classes, the optical
       depth a unit of ray gathers below class k (nclasses + 1 prefix
       sums), and the same weighted by the colour's three components and
       by the class value (4 (nclasses + 1)). NULL for the colour ruler. */
    const double *pre_depth, *pre_moment;
    struct parallel_pool *pool; /* the renderer's workers, or NULL           */
    sw_isa isa;                 /* resolved: never SW_ISA_AUTO               */
    const cut_frame *cut;       /* the crop box and clipping planes          */
} color_scene;

/* Composite every slice front to back into img (reserved to the view's
   intermediate size): premultiplied colour and opacity in img->rgba. */
sw_status composite_color_frame(sw_context *ctx, const color_scene *scene, inter_image *img,
                                unsigned nthreads);

#endif /* SW_COMPOSITE_COLOR_H */
