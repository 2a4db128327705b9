/*
 * classify_stream.h - the streaming pass that classifies a scalar volume.
 * Internal.
 *
 * One pass over the samples, slices shared out on the threads: no dense
 * per-voxel arrays, the visible voxels' records written in memory order
 * (the z encoding's voxels) and their visibility bits set. The pass is
 * compiled for the baseline and for x86-64-v3 (cpu.h) and runs the one
 * classified.isa names.
 */
#ifndef SW_CLASSIFY_STREAM_H
#define SW_CLASSIFY_STREAM_H

#include "classify.h"

struct parallel_pool;

/* Classify every voxel of c->pass.vol once the class table, the ruler,
   the step codes, the palette (and for pre-integration the near bits)
   are built: scratch.bits (allocated by the caller) and scratch.records
   filled, sharp normals remade where asked, nontransparent counted. On
   failure the caller frees c (classify_free). */
sw_status classify_stream_pass(sw_context *ctx, classified *c, struct parallel_pool *pool);

/* The slow path of classify_voxel for a scalar volume, from the volume
   itself: the streaming pass's arithmetic, voxel by voxel, so that the
   two agree to the bit. */
int classify_stream_voxel(const classified *c, uint32_t x, uint32_t y, uint32_t z,
                          voxel_record *out);

#endif /* SW_CLASSIFY_STREAM_H */
