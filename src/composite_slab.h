/*
 * composite_slab.h - slabs: the scanlines of one slice over a chunk's
 * rows, decoded where a live pixel of a row that reads them may need a run
 * (decode_live), for the kernels that read more than two scanlines a row:
 * interpolated slices (composite_between.c) and a supersampled image
 * (composite_super.c). Internal to them and to composite.c, which lays
 * the slabs out; inline, as the decoding runs in their inner loops.
 */
#ifndef SW_COMPOSITE_SLAB_H
#define SW_COMPOSITE_SLAB_H

#include <math.h>

#include "composite_decode.h"
#include "composite_kernel.h"

/* Scanlines a slab holds at most. A chunk's rows start at a multiple of s
   and span COMPOSITE_ROW_CHUNK voxel rows (s times as many image rows);
   row v reads scanlines q = dj + v / s + roff[v % s] and q + 1, roff 0 or 1
   (always 0 for s = 1), and the dj of the sample planes one slab serves
   (those of two slices, or, for a slab that serves two steps, three)
   differ by at most three: |shear| is at most 1 a slice along the
   principal axis, and below 1.5 along the axis next in line, which the
   blend across the switch of the principal axis also slices (render.c;
   sw_render_options.axis_blend at most 10 degrees: 1 / tan 35 = 1.43).
   So the chunk's voxel rows, one for the bilinear footprint, one for roff
   and three for dj. */
#define COMPOSITE_SLAB_LINES (COMPOSITE_ROW_CHUNK + 5)

typedef struct slab {
    int32_t q0;         /* first scanline held                       */
    uint32_t nlines;    /* scanlines held: q0 .. q0 + nlines - 1     */
    decoded_line *line; /* COMPOSITE_SLAB_LINES, each ni + 3 entries  */
    /* The decoded entries of lines l and l + 1, pair[l] (npair[l]
       intervals, their union), made once a fill for the rows and planes
       that read the pair: each maps them to its pixels (merge_mapped). */
    interval *pair[COMPOSITE_SLAB_LINES];
    uint32_t npair[COMPOSITE_SLAB_LINES];
} slab;

/* floor(a / s) for s > 0 and any a */
static inline int32_t floor_div(int32_t a, int32_t s)
{
    return a >= 0 ? a / s : -((-a + s - 1) / s);
}

/* Record decoded columns [x0, x1) of a slab line, merging with the
   previous span where they touch (so spans keep a gap between them). */
static inline void add_columns(decoded_line *line, int32_t x0, int32_t x1)
{
    uint32_t n = line->nspans;
    if (n > 0 && line->spans[n - 1].hi >= x0 + 1) {
        line->spans[n - 1].hi = x1 + 1;
        return;
    }
    line->spans[n].lo = x0 + 1;
    line->spans[n].hi = x1 + 1;
    line->nspans = n + 1;
}

/*
 * Which pixels of an image s pixels a voxel reach which columns, for
 * samples whose column offset lies in [oi_lo, oi_hi]. Pixel u reads
 * columns floor(u / s + oi) and one more, so live pixels [a, b) need
 * columns [floor(a / s + oi_lo), floor((b - 1) / s + oi_hi) + 2), and
 * columns [c, c + len) reach pixels [floor(s (c - 1 - oi_hi)),
 * ceil(s (c + len - oi_lo)) + 1). s c is whole, so each floor and ceil is
 * taken once: floor(a / s + x) = floor_div(a + floor(s x), s).
 */
typedef struct line_reach {
    int32_t s, lo_off, hi_off, t_lo, t_hi, slack;
} line_reach;

SW_INLINE line_reach reach_for(double oi_lo, double oi_hi, unsigned s)
{
    line_reach r;
    r.s = (int32_t)s;
    r.lo_off = (int32_t)floor(-(double)s * (1.0 + oi_hi));
    r.hi_off = (int32_t)ceil(-(double)s * oi_lo) + 1;
    r.t_lo = (int32_t)floor((double)s * oi_lo);
    r.t_hi = (int32_t)floor((double)s * oi_hi);
    /* supersampled planes take their columns from residue tables, which
       may round the other way at an exact boundary: a column's margin */
    r.slack = s > 1;
    return r;
}

/*
 * Decode scanline q of slice k for rows [rlo, rhi] (the rows that read it;
 * others belong to another chunk or thread): only the voxels that a pixel
 * live (not yet opaque) in one of those rows can read, as rc says. The
 * live pixels come a word at a time, the opaque bits of the rows ANDed, as
 * in decode_line.
 */
SW_INLINE void decode_live(const frame_job *job, uint32_t k, int32_t q, const line_reach *rc,
                           int32_t rlo, int32_t rhi, decoded_line *line, int shaded)
{
    const composite_scene *sc = job->scene;
    const rle_volume *rle = sc->rle;
    const inter_image *img = job->img;
    const int32_t w = (int32_t)img->w, si = rc->s;
    const uint64_t *const rows = img->opaque + (size_t)(rlo > 0 ? rlo : 0) * img->opaque_words;
    const uint16_t *runs;
    uint64_t vox;
    uint32_t r, nruns, nrows;
    int32_t c = 0, live_at = -1, i_lo, i_hi;

    line->nspans = 0;
    /* (the crop box's columns; all of them, and all scanlines, without) */
    if (!cut_scanline(sc->cut, k, q, &i_lo, &i_hi) || rlo > rhi)
        return;
    rle_scanline(rle, (uint32_t)q, k, &runs, &nruns, &vox);
    if (nruns < 2)
        return;
    nrows = (uint32_t)(rhi - rlo + 1);
    /* live_at: as in decode_line, every pixel before it is opaque */
    for (r = 0; r + 1 < nruns; r += 2) {
        const int32_t len = runs[r + 1];
        int32_t lo, hi, p, c0, c1;
        c += runs[r];
        /* the run's columns within the crop box */
        c0 = c > i_lo ? c : i_lo;
        c1 = c + len < i_hi ? c + len : i_hi;
        if (c0 >= c1) {
            if (c >= i_hi)
                return;
            vox += len;
            c += len;
            continue;
        }
        lo = si * c0 + rc->lo_off;
        hi = si * c1 + rc->hi_off;
        if (lo < 0)
            lo = 0;
        if (hi > w)
            hi = w;
        if (lo > live_at) {
            live_at = first_live_of_rows(rows, img->opaque_words, nrows, lo, w);
            if (live_at >= w)
                return;
        }
        p = live_at;
        while (p < hi) {
            /* pixels live in some row: the rows' opaque bits ANDed */
            const uint32_t word = (uint32_t)p >> 6;
            uint64_t dead = ~(uint64_t)0;
            int32_t a, b, x0, x1;
            uint32_t v;
            for (v = 0; v < nrows; v++)
                dead &= rows[(size_t)v * img->opaque_words + word];
            if (!live_run(dead, p, &a, &b)) {
                p = a;
                continue;
            }
            if (a >= hi)
                break;
            if (b > hi)
                b = hi;
            x0 = floor_div(a + rc->t_lo, si) - rc->slack;
            x1 = floor_div(b - 1 + rc->t_hi, si) + 2 + rc->slack;
            if (x0 < c0)
                x0 = c0;
            if (x1 > c1)
                x1 = c1;
            if (line->nspans > 0 && x0 < line->spans[line->nspans - 1].hi - 1)
                x0 = line->spans[line->nspans - 1].hi - 1; /* decoded already */
            if (x0 < x1) {
                decode_voxels(sc, job->shade, vox + (uint64_t)(x0 - c), x1 - x0,
                              line->sample + x0 + 1, shaded);
                if (shaded && sc->cut->nplanes > 0)
                    decode_caps(sc, job->shade, k, q, x0, x1, vox + (uint64_t)(x0 - c),
                                line->sample + x0 + 1);
                add_columns(line, x0, x1);
            }
            p = b;
        }
        vox += len;
        c += len;
    }
}

/* Zero what the slab's lines decoded and empty it. */
void composite_slab_clear(slab *sb);

/* Each adjacent pair's decoded entries, once a slab is filled. */
void composite_slab_pairs(slab *sb);

/* The ray length plane t of a slice step stands for: d / m each, or with
   the samples between slices faded in (composite.h), their share of d / m
   each and the rest for the sample on the slice. */
static inline double plane_distance(const composite_scene *sc, uint32_t t)
{
    const double d = sc->view->sample_distance, m = sc->slice_samples;
    const double share = sc->between_share;
    if (share == 1.0)
        return d / m;
    return t == 0 ? d * (1.0 - share * (m - 1.0) / m) : d * share / m;
}

#endif /* SW_COMPOSITE_SLAB_H */
