/*
 * composite_internal.h - the machinery every compositing kernel shares:
 * the opaque bits of the rows, the pixel intervals a pair of voxel
 * scanlines can touch, and the per-slice resampling setup. Internal to the
 * compositing files (composite.c, composite_color.c).
 */
#ifndef SW_COMPOSITE_INTERNAL_H
#define SW_COMPOSITE_INTERNAL_H

#include <string.h>

#include "composite.h"
#include "parallel.h"

/* Rows of the intermediate image a thread takes at a time. */
#define COMPOSITE_ROW_CHUNK 8u

/* ---- opaque bits ------------------------------------------------------------
 * Each row keeps a bit a pixel, set when it becomes opaque. The kernels
 * visit an interval's live pixels by them, a run a word at a time
 * (live_walk: 64 opaque pixels cost one test, as Lacroute's skip links
 * made a run of them cost about one, without the links' writes or their
 * initialisation, and a run of live ones a compare each), and
 * "is this whole span opaque?", asked of every voxel run before it is
 * decoded, is a few word operations. */
static inline void opaque_mark(uint64_t *bits, uint32_t u)
{
    bits[u >> 6] |= (uint64_t)1 << (u & 63);
}

/* The first pixel in [p, hi) live in either of two rows (opaque in
   neither: the AND of their bits clear), or hi; a word at a time. */
static inline int32_t first_live_of_two(const uint64_t *a, const uint64_t *b, int32_t p,
                                        int32_t hi)
{
    while (p < hi) {
        const uint32_t word = (uint32_t)p >> 6;
        const uint64_t live = ~(a[word] & b[word]) >> (p & 63);
        if (live != 0) {
            p += __builtin_ctzll(live);
            return p < hi ? p : hi;
        }
        p = (p | 63) + 1;
    }
    return hi;
}

/* The first pixel in [p, hi) live in any of nrows rows (stride words
   apart), or hi. */
static inline int32_t first_live_of_rows(const uint64_t *rows, size_t stride, uint32_t nrows,
                                         int32_t p, int32_t hi)
{
    while (p < hi) {
        const uint32_t word = (uint32_t)p >> 6;
        uint64_t dead = ~(uint64_t)0, live;
        uint32_t v;
        for (v = 0; v < nrows; v++)
            dead &= rows[(size_t)v * stride + word];
        live = ~dead >> (p & 63);
        if (live != 0) {
            p += __builtin_ctzll(live);
            return p < hi ? p : hi;
        }
        p = (p | 63) + 1;
    }
    return hi;
}

/* The first run of live pixels from pixel p in p's word, whose opaque
   bits are dead: [*a, *b), *b at most the word's end. Returns 0, with *a
   the next word's first pixel, when no pixel of the word from p on lives. */
static inline int live_run(uint64_t dead, int32_t p, int32_t *a, int32_t *b)
{
    const uint32_t bit = (uint32_t)p & 63;
    uint64_t live = ~dead >> bit;
    if (live == 0) {
        *a = p + (64 - (int32_t)bit);
        return 0;
    }
    *a = p + __builtin_ctzll(live);
    /* the word's run of set bits from *a */
    live = ~(~dead >> (uint32_t)(*a & 63));
    *b = live == 0 ? *a + (64 - (*a & 63)) : *a + __builtin_ctzll(live);
    return 1;
}

/* A walk over the live pixels of a row's [at, hi), a run at a time:
       live_walk walk = {bits, lo, hi};
       while (live_walk_next(&walk, &a, &b))
           for (u = a; u < b; u++) ...
   A pixel turns opaque only when visited, and a row's pass visits each
   pixel once, so a run found before its pixels are visited stays right. */
typedef struct live_walk {
    const uint64_t *bits;
    int32_t at, hi;
} live_walk;

/* The walk's next run [*a, *b) (empty, *a >= *b, when the last live
   pixel lies beyond hi), or 0 when none is left. */
static inline int live_walk_next(live_walk *w, int32_t *a, int32_t *b)
{
    while (w->at < w->hi) {
        if (!live_run(w->bits[(uint32_t)w->at >> 6], w->at, a, b)) {
            w->at = *a;
            continue;
        }
        if (*b > w->hi)
            *b = w->hi;
        w->at = *b;
        return 1;
    }
    return 0;
}

static inline int opaque_span(const uint64_t *bits, uint32_t lo, uint32_t hi)
{
    uint32_t wlo = lo >> 6, whi = (hi - 1) >> 6, w;
    uint64_t first = ~(uint64_t)0 << (lo & 63);
    uint64_t last = ~(uint64_t)0 >> (63 - ((hi - 1) & 63));
    if (lo >= hi)
        return 1;
    if (wlo == whi)
        return (bits[wlo] & first & last) == (first & last);
    if ((bits[wlo] & first) != first || (bits[whi] & last) != last)
        return 0;
    for (w = wlo + 1; w < whi; w++)
        if (bits[w] != ~(uint64_t)0)
            return 0;
    return 1;
}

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

/* ---- per-slice resampling ----------------------------------------------------- */

typedef struct slice_setup {
    uint32_t k;         /* slice index in the encoding                      */
    float order;        /* front-to-back position: 0, 1, ...                */
    int32_t di, dj;     /* voxel column = u + di, voxel row = v + dj         */
    float w[4];         /* bilinear weights times the sample distance, for
                           (p,q) (p+1,q) (p,q+1) (p+1,q+1)                  */
    int32_t q_lo, q_hi; /* the slice's scanlines with a visible voxel lie
                           in [q_lo, q_hi) (both 0 if none)             */
} slice_setup;

/* Fill one setup per slice, in front-to-back order; rle, the encoding
   composited, gives each slice's scanlines. */
void composite_slice_setups(const factor_view *f, const rle_volume *rle, slice_setup *out);

#endif /* SW_COMPOSITE_INTERNAL_H */
