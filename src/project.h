/*
 * project.h - value projections on the shear-warp pipeline: maximum,
 * minimum, mean and X-ray along each ray, into the intermediate image
 * that warp.c resamples. Internal.
 */
#ifndef SW_PROJECT_H
#define SW_PROJECT_H

#include "cut.h"
#include "inter_image.h"
#include "value_rle.h"

struct parallel_pool;

typedef struct project_scene {
    const value_axis *values; /* the encoding along the view's axis      */
    const factor_view *view;
    sw_projection mode;  /* never SW_PROJECTION_COMPOSITE               */
    double floor, scale; /* value = floor + q scale (value_rle.h)       */
    double lo, hi;       /* the window, data units, lo < hi            */
    /* the transfer function's colours at ncolors values evenly over
       [floor, floor + 65535 scale], 3 floats each; NULL: white */
    const float *colors;
    uint32_t ncolors;
    int opaque_colors; /* colors shown opaque, not at the window's g   */
    double xray_mu;    /* attenuation of a value at hi, per physical unit */
    double step;       /* physical length between slices along a ray      */
    /* iso: the threshold in codes (> 0), the colour at it (with colors),
       and the shading: eye normal = -grad_to_eye g for a gradient g in
       codes per voxel along object x, y, z; unit lights and halfway
       vectors, the material */
    double iso;
    float iso_color[3];
    int shading;
    unsigned nlights;
    double lights[SW_MAX_LIGHTS][3], halfway[SW_MAX_LIGHTS][3];
    double ambient, diffuse, specular, shininess;
    double grad_to_eye[3][3];
    struct parallel_pool *pool; /* or NULL                              */
    sw_isa isa;                 /* resolved: never SW_ISA_AUTO          */
    /* the crop box and clipping planes in the encoding's terms (cut.h):
       a sample counts only inside the box of the box's voxel centres and
       where no plane removes it, as if the volume had been cut first */
    const cut_frame *cut;
} project_scene;

/* The projection of every intermediate pixel: premultiplied RGBA (the
   window's g as opacity, white or the colour; iso: the lit surface,
   opaque), and where img has a depth plane, the depth of the maximum
   (MIP), minimum (MinIP) or crossing (iso), +infinity for the other modes
   and where the ray meets no value above the floor or no crossing. */
sw_status project_frame(sw_context *ctx, const project_scene *scene, inter_image *img,
                        unsigned nthreads);

#endif /* SW_PROJECT_H */
