/*
 * composite_slices.h - how the compositors walk a frame: the rows a thread
 * takes at a time, and each slice's resampling offsets and weights.
 * Internal to the compositing files (composite*.c).
 */
#ifndef SW_COMPOSITE_SLICES_H
#define SW_COMPOSITE_SLICES_H

#include "cut.h"
#include "factor.h"
#include "rle.h"

/* Rows of the intermediate image a thread takes at a time. */
#define COMPOSITE_ROW_CHUNK 8u

typedef struct slice_setup {
    uint32_t k;         /* slice index in the encoding                      */
    float order;        /* front-to-back position: 0, 1, ...                */
    int32_t di, dj;     /* voxel column = u + di, voxel row = v + dj         */
    double oi, oj;      /* pixel (u, v)'s sample point: (u + oi, v + oj)     */
    float w[4];         /* bilinear weights times the sample distance, for
                           (p,q) (p+1,q) (p,q+1) (p+1,q+1)                  */
    int32_t q_lo, q_hi; /* the slice's scanlines with a visible voxel lie
                           in [q_lo, q_hi) (both 0 if none)             */
} slice_setup;

/* Fill one setup per slice, in front-to-back order; rle, the encoding
   composited, gives each slice's scanlines, narrowed to the crop box's. */
void composite_slice_setups(const factor_view *f, const rle_volume *rle, const cut_frame *cut,
                            slice_setup *out);

#endif /* SW_COMPOSITE_SLICES_H */
