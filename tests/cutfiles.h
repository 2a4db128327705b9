/*
 * cutfiles.h - what the suites of the crop box share (test_cuts,
 * test_project_cuts): a volume cut to a box through a file of its own,
 * the oracle a crop is held to, and the comparison of two pictures one
 * shifted against the other.
 */
#ifndef SW_CUTFILES_H
#define SW_CUTFILES_H

#include <stdint.h>

#include "shearwarp.h"

/* vol's voxels in box (inclusive, 8-bit samples), written as a NRRD file
   of their own in dir and read back through ctx. */
sw_volume *cf_cut_through_file(sw_context *ctx, const sw_volume *vol, const uint32_t box[3][2],
                               const char *dir);

/* The largest channel difference between full's pixels and cut's (both
   w x w RGBA8), cut's picture moved by (dx, dy) pixels (where cut's lies
   beyond its frame, full must be empty there). */
int cf_shifted_max(const uint8_t *full, const uint8_t *cut, uint32_t w, int dx, int dy);

#endif
