/*
 * classify_near.h - pre-integration's neighbourhood bitmap. Internal.
 *
 * Pre-integration's voxels: a ray segment between two samples, on
 * consecutive slices, integrates every value between them, and those lie
 * between the values of the eight voxels of the two samples' footprints,
 * which (a shear of at most a voxel a slice) are within two voxels of each
 * other across the slices and one along them. So a voxel is kept when a
 * visible class lies between the least and the greatest class in the
 * 5 x 5 x 5 voxels around it (any axis may be the principal one): then
 * both samples of every segment that crosses a visible class exist, with
 * every voxel of their footprints. Min and max filters, separable: along
 * x, then y within a slice, then over a ring of 5 slices.
 *
 * A bit a voxel, in the layout of the visibility bits (rows of
 * scratch.row_words words), in pass.near.
 */
#ifndef SW_CLASSIFY_NEAR_H
#define SW_CLASSIFY_NEAR_H

#include "classify.h"

/* pass.near, from the class table's visible classes (pass.visible_before). */
sw_status classify_near_bits(sw_context *ctx, classified *c);

/* Pre-integration: whether a visible class lies between the values near
   the voxel (classify_near_bits). */
static inline int classify_near_visible(const classified *c, const uint32_t pos[3])
{
    const uint64_t w =
        c->pass.near[((size_t)pos[2] * c->dims[1] + pos[1]) * c->scratch.row_words +
                     (pos[0] >> 6)];
    return (int)((w >> (pos[0] & 63)) & 1);
}

#endif /* SW_CLASSIFY_NEAR_H */
