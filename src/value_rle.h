/*
 * value_rle.h - the data values of a volume, run-length encoded along
 * each principal axis, for the value projections (project.c). Internal.
 *
 * The classified records hold no data value and the renderer drops the
 * volume once it is made, so a renderer made with `values` keeps this
 * encoding beside the records. A voxel at or below the floor (the
 * background level) is not stored: it reads as the floor exactly, which
 * is what a maximum, a sum of densities above the floor or a mean with
 * the ray's chord needs, and empty space is never read. Stored values
 * are quantised to 16 bits over [floor, max]:
 *
 *     value = floor + q * scale,   scale = (max - floor) / 65535
 *
 * Scanline (j, k) of the encoding along `axis` (rle.h's i, j, k order):
 *
 *     line[j + nj k] .. line[j + nj k + 1]     its spans, in order
 *     span = { lo, hi }                        columns [lo, hi) stored
 *     first[j + nj k]                          index of its first value
 *     q[first + ...]                           the spans' values, in order
 *
 * Every scanline's spans are disjoint, sorted and at least one column
 * apart; a span may hold codes of 0 (a short gap between two runs,
 * stored rather than split), which read as the floor like the columns
 * between spans. A span starts and ends with a code above 0.
 */
#ifndef SW_VALUE_RLE_H
#define SW_VALUE_RLE_H

#include "context.h"

typedef struct value_span {
    uint16_t lo, hi;
} value_span;

typedef struct value_axis {
    uint32_t ni, nj, nk;
    uint64_t *line;    /* nj nk + 1 entries: first span of each scanline  */
    uint64_t *first;   /* nj nk entries: first value of each scanline     */
    value_span *spans; /* all scanlines' spans in order                   */
    uint16_t *q;       /* all stored values in order                      */
    uint64_t nspans, nvalues;
} value_axis;

typedef struct value_rle {
    double floor;       /* the level at or below which voxels are not stored */
    double scale;       /* data units of one quantum (0 when nothing stored) */
    value_axis axis[3]; /* line NULL: not made yet                     */
    uint32_t dims[3];
    uint16_t *codes; /* the dense codes, x fastest, until all three axes
                        are made                                       */
} value_rle;

/* Encode the volume (already in the renderer's storage order) along all
   three axes, voxels at or below level (the floor) left out; with
   on_demand, only quantise it, each axis made by value_rle_axis. */
sw_status value_rle_build(sw_context *ctx, const sw_volume *vol, double level, int on_demand,
                          value_rle *out);
/* Make the encoding along axis if it is not made yet. */
sw_status value_rle_axis(sw_context *ctx, value_rle *v, unsigned axis);
void value_rle_free(sw_context *ctx, value_rle *v);
uint64_t value_rle_bytes(const value_rle *v);

/* The stored value q (0 for a voxel not stored) of voxel (i, j, k) of
   the encoding along axis: the slow, obvious reading for the tests. */
uint16_t value_rle_at(const value_axis *a, uint32_t i, uint32_t j, uint32_t k);

#endif /* SW_VALUE_RLE_H */
