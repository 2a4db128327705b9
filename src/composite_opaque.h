/*
 * composite_opaque.h - the opaque bits of the intermediate image's rows
 * (inter_image.opaque), and the walks over the live pixels between them.
 * Internal to the compositing kernels, which test and set them in their
 * inner loops, hence inline.
 */
#ifndef SW_COMPOSITE_OPAQUE_H
#define SW_COMPOSITE_OPAQUE_H

#include <stddef.h>
#include <stdint.h>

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

#endif /* SW_COMPOSITE_OPAQUE_H */
