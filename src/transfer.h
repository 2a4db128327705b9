/*
 * transfer.h - the transfer function as the classification stage reads it.
 * Internal.
 */
#ifndef SW_TRANSFER_H
#define SW_TRANSFER_H

#include "context.h"

typedef struct tf_point {
    double x;    /* data value (or gradient magnitude)  */
    double y[3]; /* alpha | r,g,b | factor, unused zero */
} tf_point;

typedef struct tf_curve {
    tf_point *points; /* sorted by x, ascending; equal x kept in order of
                         insertion (a step)                              */
    size_t count, capacity;
} tf_curve;

/* The shading a transfer function may carry (a 3D Slicer volume
   property, a preset, a .tf file's shading and material rules): the
   frame's unless the user chose otherwise. */
typedef struct tf_shading {
    int has_shading, shading; /* shading: 0 or 1           */
    int has_material;
    double material[4]; /* ambient, diffuse, specular, shininess */
} tf_shading;

struct sw_transfer {
    sw_context *ctx;
    tf_curve opacity, color, gradient;
    /* from a ParaView colour map (tf_paraview.c): its NaN colour, the
       range its points span (ParaView stretches that over the data), and
       what the user should hear about the import */
    int has_nan, from_preset;
    double nan_rgb[3];
    double preset_range[2];
    char note[256];
    tf_shading shade;
};

/* Append a point to a curve, unsorted (transfer_add_curves sorts). */
sw_status transfer_curve_push(sw_context *ctx, tf_curve *c, const tf_point *p);
void transfer_curve_free(sw_context *ctx, tf_curve *c);
/* Sort the three curves (opacity, colour, gradient) and add every point
   to tf: either all of them or, on failure, none. */
sw_status transfer_add_curves(sw_transfer *tf, tf_curve src[3]);

/* ParaView colour maps, JSON presets or XML (tf_paraview.c): the preset
   of that name, or the first when preset is NULL, added to tf. */
sw_status tf_paraview_parse(sw_transfer *tf, const char *text, size_t len, const char *name,
                            const char *preset);

/* A whole file read through the context (at most 16 MB, pipes too);
 *text is the caller's to ctx_free. */
sw_status tf_read_file(sw_context *ctx, const char *path, char **text, size_t *len);

/* Add every point of src's curves to tf, and the shading src carries;
   all or nothing. */
sw_status tf_merge(sw_transfer *tf, const sw_transfer *src);

#endif /* SW_TRANSFER_H */
