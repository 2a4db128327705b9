/*
 * composite_lines.h - voxel scanlines decoded into dense buffers, and the
 * sorted lists of pixel intervals they reach. Internal to the compositing
 * kernels (composite*.c), which build and merge them once a row, hence
 * inline.
 */
#ifndef SW_COMPOSITE_LINES_H
#define SW_COMPOSITE_LINES_H

#include <string.h>

#include "inter_image.h"

/* ---- pixel intervals ---------------------------------------------------------
 * Pixel u of a row reads voxel columns u + di and u + di + 1 of two
 * scanlines, so a visible run of columns [c0, c1) touches pixels
 * [c0 - 1 - di, c1 - di). */
typedef struct interval {
    int32_t lo, hi; /* pixels [lo, hi) */
} interval;

/* out[0 .. n) grown by x, which starts at or after out[n - 1]'s start:
   joined to it where they touch, else appended; the new count. Without
   a branch on the join (the lists' intervals interleave unpredictably):
   out[n] is written either way, so out needs room for one more. */
static inline uint32_t interval_add(interval *out, uint32_t n, interval x)
{
    const int32_t last_hi = out[n - 1].hi;
    const int join = x.lo <= last_hi;
    out[n - 1].hi = join && x.hi > last_hi ? x.hi : last_hi;
    out[n] = x;
    return n + (uint32_t)!join;
}

/* Union of two sorted interval lists, each interval [lo, hi) mapped to
   [scale lo + lo_off, scale hi + hi_off) (scale > 0, lo_off < hi_off)
   and clipped to [lo_bound, hi_bound); out has room for na + nb. */
static inline uint32_t merge_mapped(const interval *a, uint32_t na, const interval *b,
                                    uint32_t nb, int32_t scale, int32_t lo_off, int32_t hi_off,
                                    int32_t lo_bound, int32_t hi_bound, interval *out)
{
    uint32_t ia = 0, ib = 0, n = 0;
    while (ia < na || ib < nb) {
        interval x;
        if (ib >= nb) {
            x = a[ia++];
        } else if (ia >= na) {
            x = b[ib++];
        } else {
            /* the one that starts first, a's on a tie, chosen by value */
            const int take_a = a[ia].lo <= b[ib].lo;
            x = take_a ? a[ia] : b[ib];
            ia += (uint32_t)take_a;
            ib += (uint32_t)!take_a;
        }
        x.lo = scale * x.lo + lo_off;
        x.hi = scale * x.hi + hi_off;
        if (x.lo < lo_bound)
            x.lo = lo_bound;
        if (x.hi > hi_bound)
            x.hi = hi_bound;
        if (x.lo >= x.hi)
            continue;
        if (n == 0)
            out[n++] = x;
        else
            n = interval_add(out, n, x);
    }
    return n;
}

/* Union of two sorted interval lists, clipped to [0, w). */
static inline uint32_t merge_intervals(const interval *a, uint32_t na, const interval *b,
                                       uint32_t nb, int32_t w, interval *out)
{
    return merge_mapped(a, na, b, nb, 1, 0, 0, 0, w, out);
}

/* ---- decoded scanlines --------------------------------------------------------
 * A decoded scanline: buffer entry c + 1 holds voxel column c (so columns
 * -1 and ni read as empty), zero where nothing was decoded. Only the
 * decoded runs can change a pixel that is not yet opaque, so they alone
 * give the pixels to visit. (The colour ruler's entries hold {class id, 1,
 * diffuse, specular}; the transparency ruler's and float's, premultiplied
 * samples.) */
typedef struct decoded_line {
    v4f *sample;
    interval *spans;  /* decoded runs: buffer entries [lo, hi)          */
    interval *pixels; /* the pixels they touch, [lo, hi), clipped      */
    uint32_t nspans;
} decoded_line;

/* Zero what a line decoded, so that its buffer reads empty again: from
   its first span's start to its last one's end at once (the entries
   between spans are zero already; one call instead of one a span). */
static inline void clear_line(decoded_line *line)
{
    if (line->nspans > 0)
        memset(line->sample + line->spans[0].lo, 0,
               (size_t)(line->spans[line->nspans - 1].hi - line->spans[0].lo) * sizeof(v4f));
    line->nspans = 0;
}

/* Bytes of a thread's pair of lines: entries samples each, two interval
   lists of max_intervals each, and merged intervals after them. */
static inline size_t line_pair_bytes(size_t entries, size_t max_intervals, size_t merged)
{
    return 2 * entries * sizeof(v4f) + (4 * max_intervals + merged) * sizeof(interval);
}

/* Lay such a pair out from p (16-aligned: samples first); returns the
   first byte after it. */
static inline uint8_t *line_pair_layout(uint8_t *p, size_t entries, size_t max_intervals,
                                        size_t merged, decoded_line line[2],
                                        interval **merged_out)
{
    line[0].sample = (v4f *)(void *)p;
    line[1].sample = line[0].sample + entries;
    p += 2 * entries * sizeof(v4f);
    line[0].spans = (interval *)(void *)p;
    line[0].pixels = line[0].spans + max_intervals;
    line[1].spans = line[0].pixels + max_intervals;
    line[1].pixels = line[1].spans + max_intervals;
    *merged_out = line[1].pixels + max_intervals;
    return (uint8_t *)(*merged_out + merged);
}

#endif /* SW_COMPOSITE_LINES_H */
