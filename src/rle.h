/*
 * rle.h - the run-length encoded classified volume, one per principal
 * axis. Internal. The format is drawn in rle.c.
 */
#ifndef SW_RLE_H
#define SW_RLE_H

#include "classify.h"

/* Object coordinates of the voxel at (i, j, k) of the encoding along
   `axis`: slices are perpendicular to axis (k), scanlines run along
   (axis + 1) % 3 (i) and follow each other along (axis + 2) % 3 (j). */
static inline void rle_axes(unsigned axis, unsigned *ai, unsigned *aj, unsigned *ak)
{
    *ak = axis;
    *ai = (axis + 1) % 3;
    *aj = (axis + 2) % 3;
}

/* Runs, and voxels, an encoding holds at most: 32-bit offsets keep the
   index at 8 bytes a scanline. (4 G visible voxels would take 12 GB or
   more in each of the three encodings.) */
#define RLE_MAX_ITEMS UINT32_MAX

/* SW_ERR_LIMIT, naming the encoding, if it would hold more than that. */
sw_status rle_check_size(sw_context *ctx, unsigned axis, uint64_t nruns, uint64_t nvoxels);

struct rle_volume;
/* The encoding's slice_rows from its extents: both encoders end with it. */
sw_status rle_index_slices(sw_context *ctx, struct rle_volume *r);

typedef struct rle_volume {
    unsigned axis;
    uint32_t ni, nj, nk;   /* voxels a scanline, scanlines a slice, slices */
    uint32_t *run_start;   /* nj*nk + 1: first run of each scanline   */
    uint32_t *voxel_start; /* nj*nk + 1: first voxel of each scanline
                              (32 bits: at most RLE_MAX_ITEMS of each) */
    uint16_t *runs;        /* run lengths, all scanlines in order     */
    uint16_t *extent;      /* nj*nk pairs: columns [lo, hi) that hold
                              the scanline's visible voxels (0, 0 if
                              none), so a reader can skip it whole   */
    uint32_t *slice_rows;  /* nk pairs: scanlines [lo, hi) of each
                              slice that hold visible voxels (0, 0 if
                              none), so a reader can skip the rest of
                              the slice                             */
    void *voxels;          /* non-transparent voxels, in order, stored
                              as classify.h's voxel_store does        */
    voxel_format format;   /* how the records are stored              */
    uint64_t nruns, nvoxels;
} rle_volume;

/* One encoding, the slow, obvious way: the volume walked in the
   encoding's order (the reference the tests hold rle_encode_all to). */
sw_status rle_encode(sw_context *ctx, const classified *c, unsigned axis, rle_volume *out);

/* All three encodings, reading the volume in memory order, on the pool's
   threads (or nthreads started for the purpose when pool is NULL);
   rle_build.c. Each equals rle_encode()'s. The classification's records,
   if any, become the z encoding's voxels (c->records is left NULL). */
struct parallel_pool;
sw_status rle_encode_all(sw_context *ctx, classified *c, rle_volume out[3],
                         struct parallel_pool *pool, unsigned nthreads);

/* The same for the axes of mask `axes` (bit a: axis a) that out does not
   hold yet (an encoding is held once its voxels are; out zeroed before
   the first call), and the z encoding whatever the mask, since x and y
   are filled from it. x and y also read c->bits, which the caller keeps
   until both are made (label volumes, without it, take all three at
   once). On failure only what this call made is freed. */
sw_status rle_encode_axes(sw_context *ctx, classified *c, rle_volume out[3], unsigned axes,
                          struct parallel_pool *pool, unsigned nthreads);
void rle_free(sw_context *ctx, rle_volume *r);

/* Bytes held by an encoding. */
uint64_t rle_bytes(const rle_volume *r);

/* Expand scanline (j, k) into ni records, transparent voxels as all-zero
   records: the slow, obvious reading the tests compare against. */
void rle_decode_scanline(const rle_volume *r, uint32_t j, uint32_t k, voxel_record *out);

/* A scanline: its runs and the index of its first voxel. */
static inline void rle_scanline(const rle_volume *r, uint32_t j, uint32_t k,
                                const uint16_t **runs, uint32_t *nruns, uint64_t *first)
{
    size_t s = (size_t)k * r->nj + j;
    *runs = r->runs + r->run_start[s];
    *nruns = (uint32_t)(r->run_start[s + 1] - r->run_start[s]);
    *first = r->voxel_start[s];
}

#endif /* SW_RLE_H */
