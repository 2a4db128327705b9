/*
 * defaults.h - what defaults.c shares with its tests. Internal.
 */
#ifndef SW_DEFAULTS_H
#define SW_DEFAULTS_H

#include "shearwarp.h"

/* The bins of the default's histograms. */
#define DEFAULT_BINS 4096

/* sw_default_analyze reading the voxels one by one for each of its
   histograms and label tests, as it does for the types wider than 16
   bits: the reference that the counts of 8- and 16-bit values must
   match to the bit. */
sw_status defaults_analyze_voxels(const sw_volume *vol, sw_default_info *out);

/* Its histogram over [lo, hi] of vol's samples, from the value counts
   (by_counts, 8- and 16-bit types) or voxel by voxel: the bins, and the
   samples below lo and above hi. */
sw_status defaults_histogram(const sw_volume *vol, int by_counts, double lo, double hi,
                             uint64_t bins[DEFAULT_BINS], uint64_t *below, uint64_t *above);

/* Its label test's pairs of x-neighbours (integer volumes of values in
   0..65535): those both not 0, and of them those equal; a row at a time
   (by_rows, uint8 and uint16 volumes) or voxel by voxel. */
void defaults_label_pairs(const sw_volume *vol, int by_rows, uint64_t *pairs, uint64_t *same);

#endif /* SW_DEFAULTS_H */
