/*
 * classify_palette.c - the palette: the base colours the records index
 * (classify.h), and so the records' format.
 */
#include "classify.h"

#include <string.h>

sw_status classify_build_palette(sw_context *ctx, classified *c, int by_class)
{
    uint32_t k, n = 0;
    const float *prev = NULL;

    c->pass.class_colour = ctx_calloc_array(ctx, c->nclasses, sizeof(uint32_t));
    if (c->pass.class_colour == NULL)
        return ctx_fail_nomem(ctx, "the palette", (size_t)c->nclasses * 4);
    if (by_class) {
        for (k = 0; k < c->nclasses; k++)
            c->pass.class_colour[k] = k;
        c->palette_rgb = c->class_rgb;
        c->palette_is_classes = 1;
        c->npalette = c->nclasses;
    } else {
        c->palette_rgb = ctx_alloc_array(ctx, c->nclasses, 3 * sizeof(float));
        if (c->palette_rgb == NULL)
            return ctx_fail_nomem(ctx, "the palette", (size_t)c->nclasses * 12);
        /* a transfer function's colour is piecewise linear in the value:
           equal colours come in runs of classes, so comparing each with
           the last kept one finds them (a colour met again later only
           costs an entry) */
        for (k = 0; k < c->nclasses; k++) {
            const float *rgb = c->class_rgb + 3 * (size_t)k;
            if (!(c->class_alpha[k] > c->pass.min_opacity))
                continue;
            if (prev == NULL || memcmp(prev, rgb, 3 * sizeof(float)) != 0) {
                memcpy(c->palette_rgb + 3 * (size_t)n, rgb, 3 * sizeof(float));
                prev = rgb;
                n++;
            }
            c->pass.class_colour[k] = n - 1;
        }
        if (n == 0) { /* nothing visible: one black entry */
            memset(c->palette_rgb, 0, 3 * sizeof(float));
            n = 1;
        }
        c->npalette = n;
    }
    c->format = c->npalette == 1                      ? VOXEL_NARROW
                : c->npalette <= VOXEL_PACKED_COLOURS ? VOXEL_PACKED
                                                      : VOXEL_WIDE;
    return SW_OK;
}
