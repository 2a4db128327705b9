/*
 * classify_gradient.h - the gradient estimators and the normals made from
 * them. Internal.
 *
 * Two estimators of a voxel's gradient in index space: central
 * differences (one-sided at the faces), which the streaming pass computes
 * inline from its window of slices and classify_gradient_central computes
 * from a dense field; and the eighth-order "sharp" differences of
 * SW_NORMALS_SHARP, which remake the normals of the visible voxels once
 * the pass is done. The normal is the negated gradient in physical units.
 */
#ifndef SW_CLASSIFY_GRADIENT_H
#define SW_CLASSIFY_GRADIENT_H

#include "classify.h"
#include "shade.h"

struct parallel_pool;

/* The quantised outward normal from an index-space gradient. */
static inline uint16_t classify_gradient_normal(const classified *c, const double g[3])
{
    double n[3];
    n[0] = -g[0] * c->pass.inv_spacing[0];
    n[1] = -g[1] * c->pass.inv_spacing[1];
    n[2] = -g[2] * c->pass.inv_spacing[2];
    return shade_encode_normal(n);
}

/* The central-difference gradient of voxel (x, y, z) of a label volume's
   dense field (scratch.shape, or scratch.values where shape is NULL). */
void classify_gradient_central(const classified *c, uint32_t x, uint32_t y, uint32_t z,
                               double g[3]);

/* The sharp gradient of voxel pos of the volume (sharp_gradient_of in
   classify_gradient.c), for the slow path (classify_voxel). */
void classify_gradient_sharp(const sw_volume *vol, const uint32_t pos[3], double g[3]);

/* Sharp normals: each visible voxel's normal in records (the streaming
   pass's, in memory order, slice z's from first[z] on, in the order of
   scratch.bits) remade from the sharp gradient, slices shared out on the
   pool's threads (pool may be NULL: the calling thread alone). */
void classify_gradient_sharpen(struct parallel_pool *pool, const classified *c,
                               const size_t *first, void *records);

#endif /* SW_CLASSIFY_GRADIENT_H */
