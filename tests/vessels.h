/*
 * vessels.h - a vessel phantom, for the value projections' suites and
 * quality rows: a tree of thin bright tubes in noise, as an angiogram
 * shows arteries. Plain C, no test framework, so that tools/quality
 * links it too.
 */
#ifndef SW_VESSELS_H
#define SW_VESSELS_H

#include <stdint.h>

#include "shearwarp.h"

/* The tree's value on a vessel's axis, and the noise's range [0, top). */
#define VESSEL_PEAK 220
#define VESSEL_NOISE 48

/*
 * n^3 uint8 samples (malloc'ed, x fastest; NULL when out of memory): a
 * trunk rising along +y from near the bottom face, forking four times
 * into two branches each 0.75 as long and 0.7 as wide, turned 35 degrees
 * apart about alternating axes, so that the 31 segments run in every
 * direction; each vessel a Gaussian tube of peak VESSEL_PEAK and radius
 * (its e^-1 width) from n / 40 for the trunk down to about a voxel for the
 * last branches, over uniform noise in [0, VESSEL_NOISE) from a fixed
 * seed. The same n always gives the same samples.
 */
uint8_t *vessels_samples(uint32_t n);

/* The same as a volume of ctx (spacing 1), or NULL on failure. */
sw_volume *vessels_volume(sw_context *ctx, uint32_t n);

#endif /* SW_VESSELS_H */
