/*
 * composite.c - front-to-back compositing of the sheared slices into the
 * intermediate image, with the transparency ruler or the float over
 * operator.
 *
 * Resampling. Slice k is translated by (shear_i k + trans_i, shear_j k +
 * trans_j), so intermediate pixel (u, v) lies over slice point
 * (u + oi, v + oj), oi = di + a with di integer and 0 <= a < 1 the same for
 * the whole slice. The sample is the bilinear blend of voxels (p, q),
 * (p+1, q), (p, q+1), (p+1, q+1), p = u + di, q = v + dj, with weights
 * (1-a)(1-b), a(1-b), (1-a)b, ab. Intermediate row v thus reads voxel
 * scanlines q and q + 1 only.
 *
 * What is interpolated. A voxel is (C, St): colour and ruler step. Steps
 * are optical depths in units of a mark, the quantity that is linear in
 * the emission-absorption model, so the sample's step is the blend of the
 * voxels' steps, scaled by the sample distance d (opacity correction: a
 * sample that stands for d units of ray has transparency (1-O)^d, i.e.
 * step d St). The colour is blended weighted by step, so a transparent
 * neighbour does not darken it: C = sum w St C / sum w St. The weights and
 * d are per-slice constants, folded together.
 *
 * Decoding. Each voxel scanline a thread needs is decoded once per chunk
 * of rows into a dense buffer of premultiplied samples (St C, St): the
 * voxel is shaded there, once, instead of once for each of the four pixels
 * it reaches. A visible run whose pixels in both rows it feeds are already
 * opaque is not decoded at all. A sample is then four vector multiply-adds
 * of buffer entries, (sum w St C, sum w St) = (s.rgb, S) in one vector.
 *
 * The ruler path. Pixel accumulator s, in ticks (COMPOSITE_TICKS to a
 * mark: ruler.c explains why the accumulated steps need the fraction and
 * the table index does not; the voxels' steps come in ticks too,
 * code_ticks); a sample with step S (rounded once, to a tick) and colour C
 * adds C (R[s] - R[s + S]) with R read at the nearest mark (s starts at
 * half a tick, so that its whole marks are the nearest), that is s.rgb
 * times (R[s] - R[s + S]) / S, and s += S; the same
 * factor times S adds the opacity R[s] - R[s + S], so the pixel's fourth
 * lane accumulates its opacity exactly. R reads 0 at and past the ruler's
 * length L, so a pixel is opaque once s reaches L marks and R[s + S] never
 * needs a bounds test (S is clamped to L marks, the table holds 2L + 2
 * entries). The float path takes the transparency T = 1 - (the opacity
 * lane) instead: factor T (1 - t) / S, t = exp(-mark S) unrounded. It
 * counts the same ticks as the ruler, only to end the ray at the same
 * sample, which then takes all of T as the ruler's opaque tail does. (Ended
 * where T t falls to the ruler's smallest transparency, a ray whose exact
 * and rounded depths straddle that point ended one sample apart on the two
 * paths: up to 4/255 apart on bench --paper's volumes.)
 *
 * Skipping. Transparent runs: each scanline pair is reduced to the
 * intervals of pixels whose footprint touches a visible voxel, and only
 * those pixels are visited. Opaque pixels: each row's opaque bits
 * (composite_opaque.h) are walked a word at a time, so a run of opaque
 * pixels costs a test per 64, not one each (Lacroute's renderer crossed
 * them by skip links).
 *
 * Parallelism. Rows of the intermediate image are independent; threads take
 * chunks of rows and composite all slices into them.
 *
 * Four kernels share all of this: the plain one (one sample a slice, one
 * intermediate pixel a voxel), interpolated slices (slice_samples), a
 * supersampled intermediate image (supersample) and both at once, each in
 * eight variants (ruler or float, shaded or not, depth or not) chosen once
 * a frame.
 */
#include "composite.h"

#include <assert.h>
#include <math.h>
#include <string.h>

#include "composite_lines.h"
#include "composite_opaque.h"
#include "composite_slices.h"
#include "cpu.h"
#include "parallel.h"

/* The ruler path's accumulator: 2^8 ticks to a mark, as ruler.c's 32-bit
   steps. (2L + 2) marks stay below 2^25 ticks for L <= RULER_MAX_LENGTH. */
#define COMPOSITE_TICK_BITS RULER_FRAC_BITS
#define COMPOSITE_TICKS (1u << COMPOSITE_TICK_BITS)
#define COMPOSITE_HALF_TICK (COMPOSITE_TICKS / 2)
/* A pixel's accumulator before its first sample: half a tick, so that
   the accumulator shifted down is the nearest mark. */
#define COMPOSITE_ACC_START COMPOSITE_HALF_TICK

/* ---- the job ----------------------------------------------------------------- */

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

struct sample_plane;
/* The frame as one thread sees it: the same for every thread but for the
   shading table, the thread's own (composite_scene). */
typedef struct frame_job {
    const composite_scene *scene;
    const shade_entry *shade; /* shaded: this thread's table           */
    inter_image *img;
    const slice_setup *slices;         /* in front-to-back order                */
    const struct sample_plane *planes; /* supersampled: step n's sample
                                   planes from planes[n * slice_samples]
                                   (step_planes), or NULL              */
    float sample_span;                 /* slices a sample stands for: 1 / slice_samples
                                          (the depth within a sample is placed in
                                          that span about its order)            */
    float depth_ticks;                 /* ruler path: ticks at the depth threshold */
    float depth_log;                   /* float path: ln(1 - depth threshold)      */
    float depth_left;                  /* float path: 1 - depth threshold          */
} frame_job;

struct slab;
typedef struct thread_scratch {
    /* a cache line of its own, as each thread's block below: a line's
       span count is written every scanline */
    _Alignas(SW_CACHE_LINE) decoded_line line[2];
    interval *merged;  /* a row's pixels to visit                 */
    struct slab *slab; /* interpolated slices: [2]                */
    frame_job job;     /* the frame, with this thread's table     */
} thread_scratch;

/* What a frame's threads share: the rows, and each one's scratch. */
typedef struct frame_work {
    thread_scratch *scratch;              /* one per thread                        */
    parallel_share rows[PARALLEL_SHARES]; /* chunks of rows, parallel.h */
    unsigned nshares;
} frame_work;

/* ---- decoding a scanline ---------------------------------------------------------- */

/* Colour `colour` of the palette as {r, g, b, 0}. */
static inline v4f palette_colour(const composite_scene *sc, uint32_t colour)
{
    const float *p = sc->palette_rgb + 3 * (size_t)colour;
    return (v4f){p[0], p[1], p[2], 0.0f};
}

/* Shade one voxel of colour base ({r, g, b, 0}): its premultiplied sample
   (St C, St), that is (r d + s, g d + s, b d + s, 1) St for the normal's
   diffuse and specular terms, as vector operations; St in ticks. */
SW_INLINE v4f decode_one(v4f base, uint32_t code, uint32_t normal, const composite_scene *sc,
                         const shade_entry *shade, int shaded)
{
    const float st = sc->code_ticks[code];
    v4f s = base;
    if (shaded) {
        const shade_entry e = shade[normal];
        const v4f highlight = {e.specular, e.specular, e.specular, e.specular};
        s = base * e.diffuse + highlight;
    }
    s[3] = 1.0f;
    return s * st;
}

/* A narrow record's 24 bits. All but the encoding's last record are
   followed by another, so where the byte order allows they are read as
   one 4-byte word. */
static inline uint32_t narrow_record(const uint8_t *b, int whole_word)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    if (whole_word) {
        uint32_t w;
        memcpy(&w, b, sizeof(w));
        return w & 0xffffffu;
    }
#endif
    (void)whole_word;
    return (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16;
}

/* Shade voxels first .. first + n - 1 of the encoding into out[0, n) by
   the thread's table. The record format is the volume's (classify.h): one
   test a run, not a voxel. */
SW_INLINE void decode_voxels(const composite_scene *sc, const shade_entry *shade,
                             uint64_t first, int32_t n, v4f *out, int shaded)
{
    const rle_volume *rle = sc->rle;
    int32_t i;
    switch (rle->format) {
    case VOXEL_NARROW: {
        /* one colour: the palette's first */
        const v4f base = palette_colour(sc, 0);
        const uint8_t *b = (const uint8_t *)rle->voxels + 3 * first;
        const int32_t words = first + (uint64_t)n < rle->nvoxels ? n : n - 1;
        for (i = 0; i < words; i++, b += 3) {
            const uint32_t w = narrow_record(b, 1);
            out[i] = decode_one(base, w >> SHADE_NORMAL_BITS, w & VOXEL_NORMAL_MASK, sc, shade,
                                shaded);
        }
        for (; i < n; i++, b += 3) {
            const uint32_t w = narrow_record(b, 0);
            out[i] = decode_one(base, w >> SHADE_NORMAL_BITS, w & VOXEL_NORMAL_MASK, sc, shade,
                                shaded);
        }
        break;
    }
    case VOXEL_PACKED: {
        const uint32_t *vox = (const uint32_t *)rle->voxels + first;
        for (i = 0; i < n; i++) {
            const uint32_t w = vox[i];
            out[i] = decode_one(palette_colour(sc, w >> 24),
                                (w >> SHADE_NORMAL_BITS) & (VOXEL_CODES - 1),
                                w & VOXEL_NORMAL_MASK, sc, shade, shaded);
        }
        break;
    }
    case VOXEL_WIDE: {
        const uint16_t *vox = (const uint16_t *)rle->voxels + 3 * first;
        for (i = 0; i < n; i++, vox += 3)
            out[i] = decode_one(palette_colour(sc, vox[2]), vox[0], vox[1], sc, shade, shaded);
        break;
    }
    }
}

/* Record decoded columns [x0, x1) and visited pixels [p0, p1), merging
   with the previous span or interval where they touch. */
static inline void add_span(decoded_line *line, int32_t x0, int32_t x1, int32_t p0, int32_t p1)
{
    uint32_t n = line->nspans;
    if (n > 0 && line->spans[n - 1].hi >= x0 + 1 && line->pixels[n - 1].hi >= p0) {
        line->spans[n - 1].hi = x1 + 1;
        line->pixels[n - 1].hi = p1;
        return;
    }
    line->spans[n].lo = x0 + 1;
    line->spans[n].hi = x1 + 1;
    line->pixels[n].lo = p0;
    line->pixels[n].hi = p1;
    line->nspans = n + 1;
}

/*
 * Decode scanline q of slice k into line. Its runs feed row vt = q - dj as
 * the upper scanline and row vt - 1 as the lower one; rows outside
 * [row_lo, row_hi) belong to another thread or lie outside the image and do
 * not count. Only the voxels that a live (not yet opaque) pixel of a row
 * that counts will read are decoded: pixel p reads columns p + di and
 * p + di + 1, so column x is needed when pixel x - di or x - di - 1 is live.
 * The live pixels come a word at a time from the rows' opaque bits.
 */
SW_INLINE void decode_line(const frame_job *job, const slice_setup *sl, int32_t q,
                           int32_t row_lo, int32_t row_hi, decoded_line *line, int shaded)
{
    const composite_scene *sc = job->scene;
    const rle_volume *rle = sc->rle;
    const inter_image *img = job->img;
    const uint16_t *runs;
    uint64_t vox;
    /* rows that do not count read the image's all-opaque row */
    const uint64_t *const none = img->opaque + (size_t)img->h * img->opaque_words;
    const uint64_t *upper = none, *lower = none;
    const int32_t di = sl->di, w = (int32_t)img->w;
    int32_t vt = q - sl->dj, c = 0, reach, live_at;
    uint32_t r, nruns;

    line->nspans = 0;
    if (q < 0 || (uint32_t)q >= rle->nj)
        return;
    if (vt >= row_lo && vt < row_hi)
        upper = img->opaque + (size_t)vt * img->opaque_words;
    if (vt - 1 >= row_lo && vt - 1 < row_hi)
        lower = img->opaque + (size_t)(vt - 1) * img->opaque_words;
    if (upper == none && lower == none)
        return;
    {
        /* the whole scanline at once: nothing to do if every pixel it can
           reach is opaque in the rows that count (common behind a surface) */
        const uint16_t *ext = rle->extent + 2 * ((size_t)sl->k * rle->nj + (uint32_t)q);
        int32_t lo = (int32_t)ext[0] - 1 - di;
        reach = (int32_t)ext[1] - di;
        if (lo < 0)
            lo = 0;
        if (reach > w)
            reach = w;
        live_at = lo < reach ? first_live_of_two(upper, lower, lo, reach) : reach;
        if (live_at >= reach)
            return;
    }
    rle_scanline(rle, (uint32_t)q, sl->k, &runs, &nruns, &vox);
    /* the records are read where live pixels are, not in a stream the
       hardware can follow: ask for the next scanline's first lines early */
    if ((uint32_t)q + 1 < rle->nj) {
        const size_t bytes = voxel_bytes(rle->format), next = (size_t)sl->k * rle->nj + q + 1;
        const char *nv = (const char *)rle->voxels + rle->voxel_start[next] * bytes;
        const char *end = (const char *)rle->voxels + rle->voxel_start[next + 1] * bytes;
        const char *at;
        for (at = nv; at < end && at < nv + 1024; at += 64)
            __builtin_prefetch(at);
        __builtin_prefetch(rle->runs + rle->run_start[(size_t)sl->k * rle->nj + q + 1]);
    }
    /* runs come in pairs: transparent (skipped), then visible. live_at is
       the first live pixel at or after the last run's first pixel, so every
       pixel before it is opaque: behind a surface most runs end before it
       and cost a compare (the bits are not read again), and once it reaches
       the scanline's reach nothing later can be live. */
    for (r = 0; r + 1 < nruns; r += 2) {
        int32_t len = runs[r + 1];
        c += runs[r];
        {
            /* pixels this run can reach */
            int32_t lo = c - 1 - di, hi = c + len - di, p;
            if (lo < 0)
                lo = 0;
            if (hi > w)
                hi = w;
            if (lo > live_at) {
                live_at = first_live_of_two(upper, lower, lo, reach);
                if (live_at >= reach)
                    return;
            }
            p = live_at;
            while (p < hi) {
                const uint32_t word = (uint32_t)p >> 6;
                int32_t a, b, x0, x1;
                if (!live_run(upper[word] & lower[word], p, &a, &b)) {
                    p = a;
                    continue;
                }
                if (a >= hi)
                    break;
                if (b > hi)
                    b = hi;
                /* columns they read, within the run */
                x0 = a + di;
                x1 = b + di + 1;
                if (x0 < c)
                    x0 = c;
                if (x1 > c + len)
                    x1 = c + len;
                if (x0 < x1) {
                    decode_voxels(sc, job->shade, vox + (uint64_t)(x0 - c), x1 - x0,
                                  line->sample + x0 + 1, shaded);
                    add_span(line, x0, x1, a, b);
                }
                p = b;
            }
            vox += len;
        }
        c += len;
    }
}

/* ---- compositing a row --------------------------------------------------------------- */

/* What a row's samples accumulate into, and the constants of the update. */
typedef struct row_state {
    v4f *px;
    uint32_t *acc;
    uint64_t *opaque;
    float *zrow;
    const float *R;
    uint32_t full;   /* ticks: L marks, where R reads 0 and a pixel is
                        opaque (the accumulators hold ticks plus half a
                        tick, the rounding to R's nearest mark folded in) */
    float full_f;    /* the same, as float (exact: below 2^24)          */
    float mark_tick; /* ln 1/base of a tick: mark / COMPOSITE_TICKS     */
} row_state;

static inline void row_begin(const frame_job *job, uint32_t v, int depth, row_state *rs)
{
    const inter_image *img = job->img;
    const ruler *ru = job->scene->ruler;
    rs->px = (v4f *)(void *)img->rgba + (size_t)v * img->w;
    rs->acc = img->acc + (size_t)v * img->w;
    rs->opaque = img->opaque + (size_t)v * img->opaque_words;
    rs->zrow = depth ? img->depth + (size_t)v * img->w : NULL;
    rs->R = ru->table;
    /* ticks: the accumulator is fixed point, COMPOSITE_TICKS to a mark */
    rs->full = ru->length << COMPOSITE_TICK_BITS;
    rs->full_f = (float)rs->full;
    rs->mark_tick = (float)ru->mark / (float)COMPOSITE_TICKS;
}

/* Pixel u takes sample s = (step-weighted colour, step in ticks) at
   front-to-back position order. Steps come in ticks (code_ticks), and the
   accumulators hold ticks plus half a tick (COMPOSITE_ACC_START), so that
   a sample's count, rounding and table indices are an add and shifts: the
   same numbers, to the bit, as steps in marks times COMPOSITE_TICKS
   (powers of two scale floats exactly). */
SW_INLINE void accumulate(const frame_job *job, const row_state *rs, uint32_t u, v4f s,
                          float order, sw_composite mode, int depth)
{
    const float step = s[3];
    float ticks, share, t = 0.0f;
    uint32_t a, S;
    if (!(step > 0.0f))
        return;
    /* first, so that less lives across the call */
    if (mode == SW_COMPOSITE_FLOAT)
        t = expf(-rs->mark_tick * step);
    /* both paths count the ray's depth in ticks, so that both end it at
       the same sample: the step rounded to a tick, at most L marks */
    a = rs->acc[u];
    ticks = step + 0.5f;
    S = (uint32_t)(ticks < rs->full_f ? ticks : rs->full_f);
    if (mode == SW_COMPOSITE_RULER) {
        const float *R = rs->R;
        /* the table read at the nearest mark; the sum of the weights
           telescopes, so only the last read rounds */
        share = (R[a >> COMPOSITE_TICK_BITS] - R[(a + S) >> COMPOSITE_TICK_BITS]) / step;
        rs->px[u] += s * share;
        if (depth && rs->zrow[u] == INFINITY &&
            (float)(a + S - COMPOSITE_ACC_START) >= job->depth_ticks)
            rs->zrow[u] =
                order +
                job->sample_span *
                    ((job->depth_ticks - (float)(a - COMPOSITE_ACC_START)) / (float)S - 0.5f);
    } else {
        /* the transparency is what the opacity lane leaves */
        const v4f p = rs->px[u];
        const float Tr = 1.0f - p[3];
        /* (Tr at or below the threshold: it was crossed within the
           lane's rounding, at the sample's start) */
        if (depth && rs->zrow[u] == INFINITY && Tr * t <= job->depth_left)
            rs->zrow[u] = order + job->sample_span *
                                      ((Tr > job->depth_left ? (job->depth_log - logf(Tr)) /
                                                                   (-rs->mark_tick * step)
                                                             : 0.0f) -
                                       0.5f);
        /* where the ruler reads opaque, the sample takes what is left */
        if (a + S < rs->full)
            share = Tr * (1.0f - t) / step;
        else
            share = Tr / step;
        rs->px[u] = p + s * share;
    }
    a += S;
    rs->acc[u] = a;
    if (a >= rs->full) {
        opaque_mark(rs->opaque, u);
    }
}

/* Widen row v's span of visited pixels by its intervals m (sorted). */
static inline void note_visited(inter_image *img, uint32_t v, const interval *m, uint32_t nm)
{
    uint32_t *span = img->span + 2 * (size_t)v;
    if (nm == 0)
        return;
    if ((uint32_t)m[0].lo < span[0])
        span[0] = (uint32_t)m[0].lo;
    if ((uint32_t)m[nm - 1].hi > span[1])
        span[1] = (uint32_t)m[nm - 1].hi;
}

SW_INLINE void composite_row(const frame_job *job, const slice_setup *sl, uint32_t v,
                             const decoded_line *top, const decoded_line *bot,
                             thread_scratch *ts, sw_composite mode, int depth)
{
    const inter_image *img = job->img;
    const v4f w0 = {sl->w[0], sl->w[0], sl->w[0], sl->w[0]};
    const v4f w1 = {sl->w[1], sl->w[1], sl->w[1], sl->w[1]};
    const v4f w2 = {sl->w[2], sl->w[2], sl->w[2], sl->w[2]};
    const v4f w3 = {sl->w[3], sl->w[3], sl->w[3], sl->w[3]};
    const v4f *T = top->sample + 1 + sl->di, *B = bot->sample + 1 + sl->di;
    row_state rs;
    uint32_t nm, m;

    if (top->nspans == 0 && bot->nspans == 0)
        return;
    nm = merge_intervals(top->pixels, top->nspans, bot->pixels, bot->nspans, (int32_t)img->w,
                         ts->merged);
    note_visited(job->img, v, ts->merged, nm);
    row_begin(job, v, depth, &rs);
    for (m = 0; m < nm; m++) {
        live_walk walk = {rs.opaque, ts->merged[m].lo, ts->merged[m].hi};
        int32_t a, b, u;
        while (live_walk_next(&walk, &a, &b))
            for (u = a; u < b; u++) {
                v4f s = w0 * T[u] + w1 * T[u + 1] + w2 * B[u] + w3 * B[u + 1];
                accumulate(job, &rs, (uint32_t)u, s, sl->order, mode, depth);
            }
    }
}

/* ---- the kernel variants, chosen once per frame ----------------------------------------- */

SW_INLINE void composite_chunk(frame_job *job, thread_scratch *ts, uint32_t v0, uint32_t v1,
                               sw_composite mode, int shaded, int depth)
{
    const uint32_t nk = job->scene->view->nk;
    uint32_t n, v;
    for (n = 0; n < nk; n++) {
        const slice_setup *sl = &job->slices[n];
        decoded_line *top = &ts->line[0], *bot = &ts->line[1], *t;
        /* row v reads scanlines v + dj and v + dj + 1: only the rows that
           reach one of the slice's own, as the others read nothing */
        const int32_t first = sl->q_lo - sl->dj - 1, end = sl->q_hi - sl->dj;
        const uint32_t vs = first > (int32_t)v0 ? (uint32_t)first : v0;
        const uint32_t ve = end < (int32_t)v1 ? (uint32_t)(end > 0 ? end : 0) : v1;
        int32_t q = (int32_t)vs + sl->dj;
        if (vs >= ve)
            continue;
        decode_line(job, sl, q, (int32_t)v0, (int32_t)v1, top, shaded);
        for (v = vs; v < ve; v++, q++) {
            decode_line(job, sl, q + 1, (int32_t)v0, (int32_t)v1, bot, shaded);
            composite_row(job, sl, v, top, bot, ts, mode, depth);
            clear_line(top);
            t = top;
            top = bot;
            bot = t;
        }
        clear_line(top);
    }
}

/* ---- interpolated slices (Shear-Warp Deluxe) ----------------------------------------
 *
 * With m samples a slice, a ray also samples m - 1 planes between each pair
 * of slices n and n + 1: at tau = t / m of the way, slice index
 * kk = k(n) + step tau, the point under pixel (u, v) is (i, j) =
 * (u - trans_i - shear_i kk, v - trans_j - shear_j kk), interpolated
 * bilinearly in both slices at that same (i, j) and blended (1 - tau, tau):
 * trilinear interpolation. Each sample stands for d / m of ray. Both
 * slices' scanlines over the chunk's rows are decoded into "slabs", a run
 * only if some pixel that may read it is not yet opaque (decode_live).
 */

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
    int32_t c = 0, live_at = -1;

    line->nspans = 0;
    if (q < 0 || (uint32_t)q >= rle->nj || rlo > rhi)
        return;
    rle_scanline(rle, (uint32_t)q, k, &runs, &nruns, &vox);
    if (nruns < 2)
        return;
    nrows = (uint32_t)(rhi - rlo + 1);
    /* live_at: as in decode_line, every pixel before it is opaque */
    for (r = 0; r + 1 < nruns; r += 2) {
        const int32_t len = runs[r + 1];
        int32_t lo, hi, p;
        c += runs[r];
        lo = si * c + rc->lo_off;
        hi = si * (c + len) + rc->hi_off;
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
            if (x0 < c)
                x0 = c;
            if (x1 > c + len)
                x1 = c + len;
            if (line->nspans > 0 && x0 < line->spans[line->nspans - 1].hi - 1)
                x0 = line->spans[line->nspans - 1].hi - 1; /* decoded already */
            if (x0 < x1) {
                decode_voxels(sc, job->shade, vox + (uint64_t)(x0 - c), x1 - x0,
                              line->sample + x0 + 1, shaded);
                add_columns(line, x0, x1);
            }
            p = b;
        }
        vox += len;
        c += len;
    }
}

static void slab_clear(slab *sb)
{
    uint32_t l;
    for (l = 0; l < sb->nlines; l++)
        clear_line(&sb->line[l]);
    sb->nlines = 0;
}

/* Each adjacent pair's decoded entries, once a slab is filled. */
static void slab_pairs(slab *sb)
{
    uint32_t l;
    for (l = 0; l + 1 < sb->nlines; l++)
        sb->npair[l] =
            merge_mapped(sb->line[l].spans, sb->line[l].nspans, sb->line[l + 1].spans,
                         sb->line[l + 1].nspans, 1, 0, 0, INT32_MIN, INT32_MAX, sb->pair[l]);
}

/* One sub-sample plane of row v: tau of the way from slab a to slab b. */
SW_INLINE void composite_row_between(const frame_job *job, thread_scratch *ts, uint32_t v,
                                     const slab *a, const slab *b, int32_t di, int32_t dj,
                                     const float w[4], float tau, float order,
                                     sw_composite mode, int depth)
{
    const inter_image *img = job->img;
    const int32_t q = (int32_t)v + dj, la = q - a->q0, lb = b ? q - b->q0 : 0;
    const decoded_line *a0 = &a->line[la], *a1 = &a->line[la + 1];
    const decoded_line *b0 = b ? &b->line[lb] : NULL;
    const decoded_line *b1 = b ? &b->line[lb + 1] : NULL;
    const float ta = 1.0f - tau;
    const v4f wa0 = {w[0] * ta, w[0] * ta, w[0] * ta, w[0] * ta};
    const v4f wa1 = {w[1] * ta, w[1] * ta, w[1] * ta, w[1] * ta};
    const v4f wa2 = {w[2] * ta, w[2] * ta, w[2] * ta, w[2] * ta};
    const v4f wa3 = {w[3] * ta, w[3] * ta, w[3] * ta, w[3] * ta};
    const v4f wb0 = {w[0] * tau, w[0] * tau, w[0] * tau, w[0] * tau};
    const v4f wb1 = {w[1] * tau, w[1] * tau, w[1] * tau, w[1] * tau};
    const v4f wb2 = {w[2] * tau, w[2] * tau, w[2] * tau, w[2] * tau};
    const v4f wb3 = {w[3] * tau, w[3] * tau, w[3] * tau, w[3] * tau};
    const uint32_t na = a->npair[la], nb = b ? b->npair[lb] : 0;
    const interval *merged = ts->merged;
    uint32_t nm, m;
    row_state rs;
    /* (behind a surface and beside the volume, most rows' scanlines hold
       nothing to decode) */
    if (na == 0 && nb == 0)
        return;
    /* the pixels any of the four scanlines can reach: decoded entries
       [lo, hi) (entry = column + 1) reach pixels [lo - 2 - di, hi - 1 - di) */
    nm = merge_mapped(a->pair[la], na, b ? b->pair[lb] : NULL, nb, 1, -2 - di, -1 - di, 0,
                      (int32_t)img->w, ts->merged);
    if (nm == 0)
        return;
    note_visited(job->img, v, merged, nm);
    row_begin(job, v, depth, &rs);
    {
        const v4f *A0 = a0->sample + 1 + di, *A1 = a1->sample + 1 + di;
        const v4f *B0 = b ? b0->sample + 1 + di : NULL, *B1 = b ? b1->sample + 1 + di : NULL;
        for (m = 0; m < nm; m++) {
            live_walk walk = {rs.opaque, merged[m].lo, merged[m].hi};
            int32_t lo, hi, u;
            while (live_walk_next(&walk, &lo, &hi))
                for (u = lo; u < hi; u++) {
                    v4f smp = wa0 * A0[u] + wa1 * A0[u + 1] + wa2 * A1[u] + wa3 * A1[u + 1];
                    if (b != NULL)
                        smp += wb0 * B0[u] + wb1 * B0[u + 1] + wb2 * B1[u] + wb3 * B1[u + 1];
                    accumulate(job, &rs, (uint32_t)u, smp, order, mode, depth);
                }
        }
    }
}

/* The ray length plane t of a slice step stands for: d / m each, or with
   the samples between slices faded in (composite.h), their share of d / m
   each and the rest for the sample on the slice. */
static double plane_distance(const composite_scene *sc, uint32_t t)
{
    const double d = sc->view->sample_distance, m = sc->slice_samples;
    const double share = sc->between_share;
    if (share == 1.0)
        return d / m;
    return t == 0 ? d * (1.0 - share * (m - 1.0) / m) : d * share / m;
}

/* Fill a slab with slice k's scanlines q0 .. q0 + n - 1 for rows [v0, v1)
   whose samples read them with row offsets dj in [dj_lo, dj_hi] (row v
   reads q = v + dj and q + 1) and column offsets in [oi_lo, oi_hi]. */
SW_INLINE void slab_fill_live(const frame_job *job, uint32_t k, int32_t q0, uint32_t n,
                              slab *sb, int shaded, double oi_lo, double oi_hi, int32_t dj_lo,
                              int32_t dj_hi, uint32_t v0, uint32_t v1)
{
    const line_reach rc = reach_for(oi_lo, oi_hi, 1);
    uint32_t l;
    assert(n <= COMPOSITE_SLAB_LINES);
    slab_clear(sb);
    sb->q0 = q0;
    sb->nlines = n;
    for (l = 0; l < n; l++) {
        const int32_t q = q0 + (int32_t)l;
        int32_t rlo = q - 1 - dj_hi, rhi = q - dj_lo;
        if (rlo < (int32_t)v0)
            rlo = (int32_t)v0;
        if (rhi > (int32_t)v1 - 1)
            rhi = (int32_t)v1 - 1;
        decode_live(job, k, q, &rc, rlo, rhi, &sb->line[l], shaded);
    }
    slab_pairs(sb);
}

SW_INLINE void composite_chunk_between(frame_job *job, thread_scratch *ts, uint32_t v0,
                                       uint32_t v1, sw_composite mode, int shaded, int depth)
{
    const factor_view *f = job->scene->view;
    const uint32_t nk = f->nk, ms = job->scene->slice_samples;
    slab *cur = &ts->slab[0], *nxt = &ts->slab[1], *tmp;
    int32_t di[SW_MAX_SLICE_SAMPLES], dj[SW_MAX_SLICE_SAMPLES];
    float w[SW_MAX_SLICE_SAMPLES][4];
    uint32_t n, v, t;

    cur->nlines = nxt->nlines = 0;
    for (n = 0; n < nk; n++) {
        const uint32_t k = job->slices[n].k;
        const int has_next = n + 1 < nk;
        const uint32_t np = has_next ? ms : 1u; /* planes of this step */
        const uint32_t k2 = has_next ? job->slices[n + 1].k : k;
        /* the slices whose samples read this step's slabs: n and n + 1, and
           n + 2 for the next slice's, which the next step takes over */
        const uint32_t last = n + 2 < nk ? n + 2 : nk - 1;
        int32_t dj_lo = job->slices[n].dj, dj_hi = job->slices[n].dj;
        int32_t dj_lo2, dj_hi2;
        double oi_lo, oi_hi, oi_lo2, oi_hi2, e;
        uint32_t m;
        if (has_next) {
            if (job->slices[n + 1].dj < dj_lo)
                dj_lo = job->slices[n + 1].dj;
            if (job->slices[n + 1].dj > dj_hi)
                dj_hi = job->slices[n + 1].dj;
        }
        oi_lo = oi_hi = -f->trans_i - f->shear_i * (double)k;
        e = -f->trans_i - f->shear_i * (double)k2;
        if (e < oi_lo)
            oi_lo = e;
        if (e > oi_hi)
            oi_hi = e;
        dj_lo2 = dj_lo;
        dj_hi2 = dj_hi;
        oi_lo2 = oi_lo;
        oi_hi2 = oi_hi;
        for (m = n + 1; m <= last; m++) {
            e = -f->trans_i - f->shear_i * (double)job->slices[m].k;
            if (e < oi_lo2)
                oi_lo2 = e;
            if (e > oi_hi2)
                oi_hi2 = e;
            if (job->slices[m].dj < dj_lo2)
                dj_lo2 = job->slices[m].dj;
            if (job->slices[m].dj > dj_hi2)
                dj_hi2 = job->slices[m].dj;
        }
        /* scanlines the slabs need for rows v0 .. v1 - 1 at any tau:
           q = v + dj and q + 1; the next slice's for this step's samples
           and the next step's, so that it becomes the next step's current
           slab as it is (at most COMPOSITE_ROW_CHUNK + 4 lines: the dj of
           three slices differ by at most 3) */
        {
            const int32_t q0 = (int32_t)v0 + dj_lo, q0_next = (int32_t)v0 + dj_lo2;
            const uint32_t nl = (v1 - v0) + (uint32_t)(dj_hi - dj_lo) + 1;
            const uint32_t nl_next = (v1 - v0) + (uint32_t)(dj_hi2 - dj_lo2) + 1;
            tmp = cur;
            cur = nxt;
            nxt = tmp;
            if (!(n > 0 && cur->q0 <= q0 && cur->q0 + (int32_t)cur->nlines >= q0 + (int32_t)nl))
                slab_fill_live(job, k, q0, nl, cur, shaded, oi_lo, oi_hi, dj_lo, dj_hi, v0, v1);
            if (has_next)
                slab_fill_live(job, k2, q0_next, nl_next, nxt, shaded, oi_lo2, oi_hi2, dj_lo2,
                               dj_hi2, v0, v1);
            else
                slab_clear(nxt);
        }
        /* each sub-sample plane's offsets and bilinear weights, the same
           for every row (the slabs hold every pair of lines a row reads:
           asserted below, since a slab's pair counts past its last line
           are a former fill's) */
        for (t = 0; t < np; t++) {
            const double tau = (double)t / ms;
            const double kk = (double)k + f->front_to_back_step * tau;
            const double oi = -f->trans_i - f->shear_i * kk;
            const double oj = -f->trans_j - f->shear_j * kk;
            const double a = oi - floor(oi), b = oj - floor(oj);
            const double dstep = plane_distance(job->scene, t);
            di[t] = (int32_t)floor(oi);
            dj[t] = (int32_t)floor(oj);
            w[t][0] = (float)(dstep * (1.0 - a) * (1.0 - b));
            w[t][1] = (float)(dstep * a * (1.0 - b));
            w[t][2] = (float)(dstep * (1.0 - a) * b);
            w[t][3] = (float)(dstep * a * b);
            /* rows v0 .. v1 - 1 read lines v + dj and v + dj + 1 */
            assert((int32_t)v0 + dj[t] >= cur->q0 &&
                   (int32_t)v1 + dj[t] < cur->q0 + (int32_t)cur->nlines);
            assert(t == 0 || ((int32_t)v0 + dj[t] >= nxt->q0 &&
                              (int32_t)v1 + dj[t] < nxt->q0 + (int32_t)nxt->nlines));
        }
        for (v = v0; v < v1; v++)
            for (t = 0; t < np; t++) {
                const double tau = (double)t / ms;
                composite_row_between(job, ts, v, cur, t > 0 ? nxt : NULL, di[t], dj[t], w[t],
                                      (float)tau, (float)(n + tau), mode, depth);
            }
    }
    slab_clear(cur);
    slab_clear(nxt);
}

/* ---- a supersampled intermediate image ----------------------------------------------
 *
 * With s intermediate pixels per voxel along i and j, pixel (u, v) lies over
 * slice point (u / s + oi, v / s + oj): pixel u = s m + r reads columns
 * di + m + off[r] and one more, with weights that depend only on the
 * residue r (a table of s entries per slice), and row v = s n + rr reads
 * scanlines dj + n + roff[rr] and one more. A chunk's scanlines are decoded
 * into a slab (as for interpolated slices); the warp then magnifies
 * s times less, so silhouettes are composited at their own resolution
 * instead of interpolated afterwards.
 */

/* floor(r / s + frac) and the remaining fraction, for r = 0 .. s - 1 */
static void residue_table(unsigned s, double frac, int32_t *off, float *w)
{
    unsigned r;
    for (r = 0; r < s; r++) {
        double x = (double)r / s + frac, f = floor(x);
        off[r] = (int32_t)f;
        w[r] = (float)(x - f);
    }
}

/* A supersampled row's four bilinear weights for each residue r of u
   (column weight cw[r], row weight rb), times the ray length d a sample
   stands for: times 1 - tau into near[r], the near slice's, and times tau
   into far[r], the far one's (far NULL: tau 0, one slice). */
static inline void residue_weights(unsigned s, const float *cw, float rb, float d, float tau,
                                   v4f near[][4], v4f far[][4])
{
    unsigned r, e;
    for (r = 0; r < s; r++) {
        const float ca = cw[r];
        const float w4[4] = {d * (1 - ca) * (1 - rb), d * ca * (1 - rb), d * (1 - ca) * rb,
                             d * ca * rb};
        for (e = 0; e < 4; e++) {
            const float x = w4[e] * (1.0f - tau), y = w4[e] * tau;
            near[r][e] = (v4f){x, x, x, x};
            if (far != NULL)
                far[r][e] = (v4f){y, y, y, y};
        }
    }
}

/* ---- interpolated slices in a supersampled image ------------------------------------
 *
 * Both at once. Sample plane t of the step from slice n to n + 1 lies at
 * tau = t / m, slice index kk = k(n) + step tau, with column and row
 * offsets oi = -trans_i - shear_i kk, oj = -trans_j - shear_j kk; pixel
 * (u, v) of the s times finer image reads both slices at
 * (u / s + oi, v / s + oj), bilinearly, blended (1 - tau, tau): the
 * trilinear sample of interpolated slices at the supersampled pixel's
 * position. Each plane has its own residue tables (as the supersampled
 * kernel's slice has), the slabs hold the scanlines any plane of the step
 * reads, decoded where a live pixel of a row that reads them may need a
 * run, and the next slice's slab is handed on to the next step as in
 * composite_chunk_between.
 */

/* A sample plane: pixel u = s mu + r reads columns di + mu + coff[r] and
   one more, the second with weight cw[r]; row v = s nu + r reads
   scanlines dj + nu + roff[r] and one more, the second with weight rw[r].
   Columns [c0, c1) reach pixels [floor(s (c0 - 1 - oi)), ceil(s (c1 - oi))
   + 1), a pixel of margin each side: [s (c0 - 1) + px_lo, s c1 + px_hi),
   px_lo = floor(-s oi) and px_hi = ceil(-s oi) + 1 taken once a plane. */
typedef struct sample_plane {
    double oi;
    int32_t di, dj, px_lo, px_hi;
    int32_t coff[SW_MAX_SUPERSAMPLE], roff[SW_MAX_SUPERSAMPLE];
    float cw[SW_MAX_SUPERSAMPLE], rw[SW_MAX_SUPERSAMPLE];
    int32_t u_lo, u_hi; /* the pixels whose entries c, c + 1 (entry =
                           column + 1) lie in a line's buffer: c >= 0
                           and c + 1 < ni + 3 (an interval's margin may
                           pass either end) */
} sample_plane;

/* The first pixel u (from 0) whose first column in plane p,
   u / s + coff[u % s] (nondecreasing in u), is at least g. */
static inline int32_t plane_first_pixel(const sample_plane *p, unsigned s, int32_t g)
{
    /* below s m no pixel reaches g: each column there is at most
       m - 1 + coff[s - 1] < g; two steps of s on, every one does */
    const int32_t m = g - p->coff[s - 1] - 1;
    uint32_t u = m > 0 ? (uint32_t)m * s : 0;
    while ((int32_t)(u / s) + p->coff[u % s] < g)
        u++;
    return (int32_t)u;
}

/* The planes of step n (m of them, or one, tau 0, at the last slice);
   returns how many. composite_frame makes every step's once a frame
   (frame_job.planes). */
static uint32_t step_planes(const factor_view *f, const slice_setup *slices, uint32_t n,
                            uint32_t m, unsigned s, sample_plane *out)
{
    const uint32_t np = n + 1 < f->nk ? m : 1;
    uint32_t t;
    for (t = 0; t < np; t++) {
        sample_plane *p = &out[t];
        const double kk = (double)slices[n].k + f->front_to_back_step * ((double)t / m);
        const double oj = -f->trans_j - f->shear_j * kk;
        p->oi = -f->trans_i - f->shear_i * kk;
        p->di = (int32_t)floor(p->oi);
        p->dj = (int32_t)floor(oj);
        p->px_lo = (int32_t)floor(-(double)s * p->oi);
        p->px_hi = (int32_t)ceil(-(double)s * p->oi) + 1;
        residue_table(s, p->oi - p->di, p->coff, p->cw);
        residue_table(s, oj - p->dj, p->roff, p->rw);
        p->u_lo = plane_first_pixel(p, s, -1 - p->di);
        p->u_hi = plane_first_pixel(p, s, (int32_t)f->ni + 1 - p->di);
    }
    return np;
}

/* The first of the two scanlines row v reads in plane p (nondecreasing
   in v). */
static inline int32_t plane_row(const sample_plane *p, uint32_t v, unsigned s)
{
    return p->dj + (int32_t)(v / s) + p->roff[v % s];
}

/* Grow [*lo, *hi] to the scanlines planes p[0 .. n - 1] read for rows
   v0 .. v1 - 1 (row v reads plane_row and the line after it). */
static void planes_lines(const sample_plane *p, uint32_t n, uint32_t v0, uint32_t v1,
                         unsigned s, int32_t *lo, int32_t *hi)
{
    uint32_t t;
    for (t = 0; t < n; t++) {
        const int32_t a = plane_row(&p[t], v0, s), b = plane_row(&p[t], v1 - 1, s) + 1;
        if (a < *lo)
            *lo = a;
        if (b > *hi)
            *hi = b;
    }
}

/* Fill a slab with slice k's scanlines q0 .. q0 + nl - 1 for the rows
   [v0, v1) that read them in planes pa[0 .. na - 1] and pb[0 .. nb - 1]. */
SW_INLINE void slab_fill_planes(const frame_job *job, uint32_t k, int32_t q0, uint32_t nl,
                                slab *sb, int shaded, unsigned s, const sample_plane *pa,
                                uint32_t na, const sample_plane *pb, uint32_t nb, uint32_t v0,
                                uint32_t v1)
{
    int32_t first_row[COMPOSITE_SLAB_LINES], last_row[COMPOSITE_SLAB_LINES];
    double oi_lo = INFINITY, oi_hi = -INFINITY;
    line_reach rc;
    uint32_t l, t, v;
    assert(nl <= COMPOSITE_SLAB_LINES);
    for (l = 0; l < nl; l++) {
        first_row[l] = INT32_MAX;
        last_row[l] = INT32_MIN;
    }
    for (t = 0; t < na + nb; t++) {
        const sample_plane *p = t < na ? &pa[t] : &pb[t - na];
        oi_lo = fmin(oi_lo, p->oi);
        oi_hi = fmax(oi_hi, p->oi);
        for (v = v0; v < v1; v++) {
            /* a plane of the next step may read lines this slab lacks;
               that step then fills a slab of its own */
            const int32_t at = plane_row(p, v, s) - q0;
            int32_t e;
            for (e = at; e <= at + 1; e++) {
                if (e < 0 || e >= (int32_t)nl)
                    continue;
                if ((int32_t)v < first_row[e])
                    first_row[e] = (int32_t)v;
                if ((int32_t)v > last_row[e])
                    last_row[e] = (int32_t)v;
            }
        }
    }
    rc = reach_for(oi_lo, oi_hi, s);
    slab_clear(sb);
    sb->q0 = q0;
    sb->nlines = nl;
    for (l = 0; l < nl; l++)
        decode_live(job, k, q0 + (int32_t)l, &rc, first_row[l], last_row[l], &sb->line[l],
                    shaded);
    slab_pairs(sb);
}

/* The live pixels of [lo, hi) in row state rs take their samples in
   plane p from lines a0, a1 (weights wa) and, if blend, b0, b1 (wb).
   Every pixel of [lo, hi) reads two entries inside the lines' buffers. */
SW_INLINE void super_span(const frame_job *job, const row_state *rs, int32_t lo, int32_t hi,
                          const sample_plane *p, unsigned s, const decoded_line *a0,
                          const decoded_line *a1, const decoded_line *b0,
                          const decoded_line *b1, const v4f wa[][4], const v4f wb[][4],
                          int blend, float order, sw_composite mode, int depth)
{
    live_walk walk = {rs->opaque, lo, hi};
    int32_t u, run_lo, run_hi;
    while (live_walk_next(&walk, &run_lo, &run_hi))
        for (u = run_lo; u < run_hi; u++) {
            /* pixel u = s mu + rr reads entries c, c + 1 (entry = column + 1) */
            const uint32_t rr = (uint32_t)u % s;
            const int32_t c = p->di + (int32_t)((uint32_t)u / s) + p->coff[rr] + 1;
            v4f smp = a0->sample[c] * wa[rr][0] + a0->sample[c + 1] * wa[rr][1] +
                      a1->sample[c] * wa[rr][2] + a1->sample[c + 1] * wa[rr][3];
            if (blend)
                smp += b0->sample[c] * wb[rr][0] + b0->sample[c + 1] * wb[rr][1] +
                       b1->sample[c] * wb[rr][2] + b1->sample[c + 1] * wb[rr][3];
            accumulate(job, rs, (uint32_t)u, smp, order, mode, depth);
        }
}

/* A plane's bilinear weights for each residue of its rows (rr, v % s)
   and of its columns, times the ray length a sample stands for: times
   1 - tau for the near slice (near), times tau for the far one (far, when
   the plane blends two). The same for every row of a residue: made once a
   plane and chunk instead of once a row. */
typedef struct plane_weights {
    v4f near[SW_MAX_SUPERSAMPLE][SW_MAX_SUPERSAMPLE][4];
    v4f far[SW_MAX_SUPERSAMPLE][SW_MAX_SUPERSAMPLE][4];
} plane_weights;

static inline void plane_weights_fill(const sample_plane *p, unsigned s, float d, float tau,
                                      int blend, plane_weights *pw)
{
    unsigned rr;
    for (rr = 0; rr < s; rr++)
        residue_weights(s, p->cw, p->rw[rr], d, tau, pw->near[rr], blend ? pw->far[rr] : NULL);
}

/* Row v's samples in plane p, weighted by pw, tau of the way from slab a
   to slab b (b NULL at tau 0: pw's near weights alone). */
SW_INLINE void composite_row_super(const frame_job *job, thread_scratch *ts, uint32_t v,
                                   const slab *a, const slab *b, const sample_plane *p,
                                   unsigned s, const plane_weights *pw, float order,
                                   sw_composite mode, int depth)
{
    const int32_t w = (int32_t)job->img->w, q = plane_row(p, v, s);
    const int32_t la = q - a->q0, lb = b ? q - b->q0 : 0, si = (int32_t)s;
    const decoded_line *a0 = &a->line[la], *a1 = &a->line[la + 1];
    const decoded_line *b0 = b ? &b->line[lb] : NULL;
    const decoded_line *b1 = b ? &b->line[lb + 1] : NULL;
    const v4f(*wa)[4] = pw->near[v % s], (*wb)[4] = pw->far[v % s];
    const uint32_t na = a->npair[la], nb = b ? b->npair[lb] : 0;
    uint32_t nm, m;
    row_state rs;
    if (na == 0 && nb == 0)
        return;
    /* the pixels any of the four scanlines can reach: decoded entries
       [lo, hi) reach [s (lo - 2) + px_lo, s (hi - 1) + px_hi) */
    nm = merge_mapped(a->pair[la], na, b ? b->pair[lb] : NULL, nb, si, p->px_lo - 2 * si,
                      p->px_hi - si, 0, w, ts->merged);
    if (nm == 0)
        return;
    note_visited(job->img, v, ts->merged, nm);
    row_begin(job, v, depth, &rs);
    for (m = 0; m < nm; m++) {
        const int32_t lo = ts->merged[m].lo > p->u_lo ? ts->merged[m].lo : p->u_lo;
        const int32_t hi = ts->merged[m].hi < p->u_hi ? ts->merged[m].hi : p->u_hi;
        if (b != NULL)
            super_span(job, &rs, lo, hi, p, s, a0, a1, b0, b1, wa, wb, 1, order, mode, depth);
        else
            super_span(job, &rs, lo, hi, p, s, a0, a1, NULL, NULL, wa, NULL, 0, order, mode,
                       depth);
    }
}

/* A supersampled image, one plane a slice: the rows of the general
   kernel below with no planes between. */
SW_INLINE void composite_chunk_super(frame_job *job, thread_scratch *ts, uint32_t v0,
                                     uint32_t v1, sw_composite mode, int shaded, int depth,
                                     unsigned s_const)
{
    const factor_view *f = job->scene->view;
    /* s_const: the factor as a compile-time constant (2), or 0: f->super */
    const unsigned s = s_const ? s_const : f->super;
    const float d = (float)f->sample_distance;
    slab *sb = &ts->slab[0];
    plane_weights pw;
    uint32_t n, v;

    sb->nlines = 0;
    for (n = 0; n < f->nk; n++) {
        const sample_plane *plane = &job->planes[n];
        int32_t q0 = INT32_MAX, q_last = INT32_MIN;
        planes_lines(plane, 1, v0, v1, s, &q0, &q_last);
        slab_fill_planes(job, job->slices[n].k, q0, (uint32_t)(q_last - q0 + 1), sb, shaded, s,
                         plane, 1, NULL, 0, v0, v1);
        plane_weights_fill(plane, s, d, 0.0f, 0, &pw);
        for (v = v0; v < v1; v++)
            composite_row_super(job, ts, v, sb, NULL, plane, s, &pw, job->slices[n].order, mode,
                                depth);
    }
    slab_clear(sb);
}

/* The factor 2 (--quality high) gets its own constant, so that u / s and
   u % s are shifts and masks; other factors read it from the view. */
SW_INLINE void composite_chunk_supersampled(frame_job *job, thread_scratch *ts, uint32_t v0,
                                            uint32_t v1, sw_composite mode, int shaded,
                                            int depth)
{
    if (job->scene->view->super == 2)
        composite_chunk_super(job, ts, v0, v1, mode, shaded, depth, 2);
    else
        composite_chunk_super(job, ts, v0, v1, mode, shaded, depth, 0);
}

SW_INLINE void composite_chunk_between_super(frame_job *job, thread_scratch *ts, uint32_t v0,
                                             uint32_t v1, sw_composite mode, int shaded,
                                             int depth, unsigned s_const)
{
    const factor_view *f = job->scene->view;
    /* s_const: the factor as a compile-time constant (2), or 0: f->super */
    const unsigned s = s_const ? s_const : f->super;
    const uint32_t nk = f->nk, ms = job->scene->slice_samples;
    /* the ray lengths a sample on a slice and one between stand for */
    const float d_on = (float)plane_distance(job->scene, 0);
    const float d_between = (float)plane_distance(job->scene, 1);
    slab *cur = &ts->slab[0], *nxt = &ts->slab[1], *swap_slabs;
    plane_weights pw;
    uint32_t n, v, t;

    cur->nlines = nxt->nlines = 0;
    for (n = 0; n < nk; n++) {
        const int has_next = n + 1 < nk;
        /* the step's planes, and the next step's (one at the last slice) */
        const sample_plane *here = &job->planes[(size_t)n * ms];
        const sample_plane *ahead = has_next ? here + ms : NULL;
        const uint32_t nhere = has_next ? ms : 1, nahead = n + 2 < nk ? ms : 1;
        int32_t q0 = INT32_MAX, q_last = INT32_MIN, q0_next, q_last_next;
        /* the scanlines this step's planes read for rows v0 .. v1 - 1, and
           those the next slice's slab serves: this step's planes between
           the slices and all the next step's, so that it becomes the next
           step's current slab as it is */
        planes_lines(here, nhere, v0, v1, s, &q0, &q_last);
        q0_next = q0;
        q_last_next = q_last;
        if (has_next)
            planes_lines(ahead, nahead, v0, v1, s, &q0_next, &q_last_next);
        swap_slabs = cur;
        cur = nxt;
        nxt = swap_slabs;
        if (!(n > 0 && cur->q0 <= q0 && cur->q0 + (int32_t)cur->nlines > q_last))
            slab_fill_planes(job, job->slices[n].k, q0, (uint32_t)(q_last - q0 + 1), cur,
                             shaded, s, here, nhere, NULL, 0, v0, v1);
        if (has_next)
            slab_fill_planes(job, job->slices[n + 1].k, q0_next,
                             (uint32_t)(q_last_next - q0_next + 1), nxt, shaded, s, here + 1,
                             nhere - 1, ahead, nahead, v0, v1);
        else
            slab_clear(nxt);
        /* the slabs hold every pair of lines a row reads (a slab's pair
           counts past its last line are a former fill's) */
        assert(cur->q0 <= q0 && q_last < cur->q0 + (int32_t)cur->nlines);
        assert(nhere == 1 || (nxt->q0 <= q0 && q_last < nxt->q0 + (int32_t)nxt->nlines));
        /* plane by plane (each row takes its samples in plane order,
           and rows are independent), so that each plane's weights are
           made once */
        for (t = 0; t < nhere; t++) {
            const double tau = (double)t / ms;
            plane_weights_fill(&here[t], s, t > 0 ? d_between : d_on, (float)tau, t > 0, &pw);
            for (v = v0; v < v1; v++)
                composite_row_super(job, ts, v, cur, t > 0 ? nxt : NULL, &here[t], s, &pw,
                                    (float)(n + tau), mode, depth);
        }
    }
    slab_clear(cur);
    slab_clear(nxt);
}

/* As composite_chunk_supersampled: the factor 2 (--quality best) folded in. */
SW_INLINE void composite_chunk_between_supersampled(frame_job *job, thread_scratch *ts,
                                                    uint32_t v0, uint32_t v1, sw_composite mode,
                                                    int shaded, int depth)
{
    if (job->scene->view->super == 2)
        composite_chunk_between_super(job, ts, v0, v1, mode, shaded, depth, 2);
    else
        composite_chunk_between_super(job, ts, v0, v1, mode, shaded, depth, 0);
}

/* Eight variants of a chunk kernel: ruler or float, shaded or not, with
   depth or not, each with its constants folded in, and each compiled for
   the baseline and for x86-64-v3 (cpu.h). */
#define COMPOSITE_VARIANT(name, body, mode, shaded, depth)                                     \
    static void name(frame_job *job, thread_scratch *ts, uint32_t v0, uint32_t v1)             \
    {                                                                                          \
        body(job, ts, v0, v1, mode, shaded, depth);                                            \
    }                                                                                          \
    SW_TARGET_V3 static void name##_v3(frame_job *job, thread_scratch *ts, uint32_t v0,        \
                                       uint32_t v1)                                            \
    {                                                                                          \
        body(job, ts, v0, v1, mode, shaded, depth);                                            \
    }
#define COMPOSITE_VARIANTS(prefix, body)                                                       \
    COMPOSITE_VARIANT(prefix##_ruler_flat, body, SW_COMPOSITE_RULER, 0, 0)                     \
    COMPOSITE_VARIANT(prefix##_ruler_shaded, body, SW_COMPOSITE_RULER, 1, 0)                   \
    COMPOSITE_VARIANT(prefix##_float_flat, body, SW_COMPOSITE_FLOAT, 0, 0)                     \
    COMPOSITE_VARIANT(prefix##_float_shaded, body, SW_COMPOSITE_FLOAT, 1, 0)                   \
    COMPOSITE_VARIANT(prefix##_ruler_flat_depth, body, SW_COMPOSITE_RULER, 0, 1)               \
    COMPOSITE_VARIANT(prefix##_ruler_shaded_depth, body, SW_COMPOSITE_RULER, 1, 1)             \
    COMPOSITE_VARIANT(prefix##_float_flat_depth, body, SW_COMPOSITE_FLOAT, 0, 1)               \
    COMPOSITE_VARIANT(prefix##_float_shaded_depth, body, SW_COMPOSITE_FLOAT, 1, 1)

COMPOSITE_VARIANTS(chunk, composite_chunk)
COMPOSITE_VARIANTS(between, composite_chunk_between)
COMPOSITE_VARIANTS(super, composite_chunk_supersampled)
COMPOSITE_VARIANTS(between_super, composite_chunk_between_supersampled)

typedef void (*chunk_kernel)(frame_job *, thread_scratch *, uint32_t, uint32_t);

/* [plain, between slices, supersampled, both][float path][shaded][depth],
   for one instruction set (the names' suffix) */
#define KERNEL_TABLE(v)                                                                        \
    {                                                                                          \
        {{{chunk_ruler_flat##v, chunk_ruler_flat_depth##v},                                    \
          {chunk_ruler_shaded##v, chunk_ruler_shaded_depth##v}},                               \
         {{chunk_float_flat##v, chunk_float_flat_depth##v},                                    \
          {chunk_float_shaded##v, chunk_float_shaded_depth##v}}},                              \
            {{{between_ruler_flat##v, between_ruler_flat_depth##v},                            \
              {between_ruler_shaded##v, between_ruler_shaded_depth##v}},                       \
             {{between_float_flat##v, between_float_flat_depth##v},                            \
              {between_float_shaded##v, between_float_shaded_depth##v}}},                      \
            {{{super_ruler_flat##v, super_ruler_flat_depth##v},                                \
              {super_ruler_shaded##v, super_ruler_shaded_depth##v}},                           \
             {{super_float_flat##v, super_float_flat_depth##v},                                \
              {super_float_shaded##v, super_float_shaded_depth##v}}},                          \
        {                                                                                      \
            {{between_super_ruler_flat##v, between_super_ruler_flat_depth##v},                 \
             {between_super_ruler_shaded##v, between_super_ruler_shaded_depth##v}},            \
            {                                                                                  \
                {between_super_float_flat##v, between_super_float_flat_depth##v},              \
                {                                                                              \
                    between_super_float_shaded##v, between_super_float_shaded_depth##v         \
                }                                                                              \
            }                                                                                  \
        }                                                                                      \
    }

/* [baseline, x86-64-v3] then as KERNEL_TABLE */
static const chunk_kernel chunk_kernels[2][4][2][2][2] = {KERNEL_TABLE(), KERNEL_TABLE(_v3)};

static void composite_worker(void *arg, unsigned thread)
{
    frame_work *work = arg;
    thread_scratch *ts = &work->scratch[thread];
    frame_job *job = &ts->job;
    const composite_scene *sc = job->scene;
    inter_image *img = job->img;
    const factor_view *f = sc->view;
    const chunk_kernel kernel =
        chunk_kernels[sc->isa == SW_ISA_AVX2][2 * (f->super > 1) + (sc->slice_samples > 1)]
                     [sc->mode == SW_COMPOSITE_FLOAT][sc->shaded != 0][img->depth != NULL];
    /* the accumulators, in ticks on both paths */
    const uint32_t init = COMPOSITE_ACC_START;

    /* a supersampled chunk spans as many voxel rows as a plain one, so that
       each scanline is decoded about as often */
    const uint32_t chunk = COMPOSITE_ROW_CHUNK * f->super;
    uint32_t item;
    if (sc->shaded)
        shader_fill(sc->shader, sc->shade_tables + (size_t)thread * SHADE_ENTRIES, 0,
                    SHADE_ENTRIES, sc->isa);
    while ((item = parallel_share_next(work->rows, work->nshares, thread)) != UINT32_MAX) {
        const uint32_t v0 = item * chunk, v1 = v0 + chunk < img->h ? v0 + chunk : img->h;
        inter_image_rows_begin(img, v0, v1, init);
        kernel(job, ts, v0, v1);
        inter_image_rows_depth(img, f, v0, v1);
    }
}

sw_status composite_frame(sw_context *ctx, const composite_scene *scene, inter_image *img,
                          unsigned nthreads)
{
    const factor_view *f = scene->view;
    frame_job job;
    frame_work work;
    slice_setup *slices;
    sample_plane *planes = NULL;
    thread_scratch *scratch;
    uint8_t *block;
    void *scratch_raw, *block_raw;
    size_t line_entries = (size_t)f->ni + 3;
    /* decoded spans and their pixel intervals never touch each other, so
       a line has at most (ni + 2) / 2 of them; merged intervals are at
       most the sum of two lines' */
    size_t max_intervals = f->ni / 2 + 2;
    size_t per_thread = line_pair_bytes(line_entries, max_intervals, 2 * max_intervals);
    /* interpolated slices: two slabs of lines (each line's samples, its
       decoded runs and its pair's union with the next) and a row's pixels,
       the union of two pairs */
    const int between = scene->slice_samples > 1 || f->super > 1;
    const size_t slab_lines = 2 * (size_t)COMPOSITE_SLAB_LINES;
    size_t bytes;
    unsigned t;
    uint32_t n;

    if (between)
        per_thread += slab_lines * (sizeof(decoded_line) + line_entries * sizeof(v4f) +
                                    3 * max_intervals * sizeof(interval)) +
                      2 * sizeof(slab) + 4 * max_intervals * sizeof(interval);

    /* each thread's block starts a cache line (its first bytes are v4f) */
    per_thread = (per_thread + SW_CACHE_LINE - 1) & ~(size_t)(SW_CACHE_LINE - 1);
    if (!checked_mul_size(per_thread, nthreads, &bytes))
        return ctx_fail(ctx, SW_ERR_LIMIT, "compositing scratch too large");
    slices = ctx_alloc_array(ctx, f->nk, sizeof(*slices));
    if (f->super > 1)
        planes = ctx_alloc_array(ctx, f->nk, scene->slice_samples * sizeof(*planes));
    scratch = ctx_alloc_lines(ctx, nthreads, sizeof(*scratch), &scratch_raw);
    block = ctx_alloc_lines(ctx, nthreads, per_thread, &block_raw);
    if (slices == NULL || (f->super > 1 && planes == NULL) || scratch == NULL ||
        block == NULL) {
        ctx_free(ctx, slices);
        ctx_free(ctx, planes);
        ctx_free(ctx, scratch_raw);
        ctx_free(ctx, block_raw);
        return ctx_fail_nomem(ctx, "compositing scratch", bytes);
    }
    memset(block, 0, bytes);
    for (t = 0; t < nthreads; t++) {
        uint8_t *p = block + t * per_thread;
        thread_scratch *ts = &scratch[t];
        p = line_pair_layout(p, line_entries, max_intervals, 2 * max_intervals, ts->line,
                             &ts->merged);
        if (between) {
            size_t l;
            decoded_line *lines;
            ts->slab = (slab *)(void *)p;
            p += 2 * sizeof(slab);
            lines = (decoded_line *)(void *)p;
            p += slab_lines * sizeof(decoded_line);
            for (l = 0; l < slab_lines; l++) {
                lines[l].sample = (v4f *)(void *)p;
                p += line_entries * sizeof(v4f);
            }
            for (l = 0; l < slab_lines; l++) {
                lines[l].spans = (interval *)(void *)p;
                lines[l].pixels = NULL;
                lines[l].nspans = 0;
                p += max_intervals * sizeof(interval);
            }
            /* a pair's union: at most both lines' intervals */
            for (l = 0; l < slab_lines; l++) {
                ts->slab[l / COMPOSITE_SLAB_LINES].pair[l % COMPOSITE_SLAB_LINES] =
                    (interval *)(void *)p;
                p += 2 * max_intervals * sizeof(interval);
            }
            ts->slab[0].line = lines;
            ts->slab[1].line = lines + COMPOSITE_SLAB_LINES;
            ts->slab[0].nlines = ts->slab[1].nlines = 0;
            /* a row's pixels: the union of two pairs' */
            ts->merged = (interval *)(void *)p;
        }
        ts->line[0].nspans = ts->line[1].nspans = 0;
    }
    composite_slice_setups(f, scene->rle, slices);
    if (planes != NULL)
        for (n = 0; n < f->nk; n++)
            step_planes(f, slices, n, scene->slice_samples, f->super,
                        planes + (size_t)n * scene->slice_samples);

    memset(&job, 0, sizeof(job));
    job.scene = scene;
    job.img = img;
    job.slices = slices;
    job.planes = planes;
    job.sample_span = 1.0f / (float)scene->slice_samples;
    if (img->depth != NULL) {
        double th = scene->depth_threshold;
        job.depth_log = (float)log1p(-th);
        job.depth_ticks = (float)(-log1p(-th) / scene->ruler->mark * COMPOSITE_TICKS);
        job.depth_left = (float)(1.0 - th);
    }
    for (t = 0; t < nthreads; t++) {
        scratch[t].job = job;
        if (scene->shaded)
            scratch[t].job.shade = scene->shade_tables + (size_t)t * SHADE_ENTRIES;
    }
    memset(&work, 0, sizeof(work));
    work.scratch = scratch;
    {
        const uint32_t chunk = COMPOSITE_ROW_CHUNK * f->super;
        work.nshares = parallel_shares_init(work.rows, nthreads, (img->h + chunk - 1) / chunk);
    }

    if (scene->pool != NULL)
        parallel_pool_run(scene->pool, composite_worker, &work);
    else
        parallel_run(ctx, nthreads, composite_worker, &work);

    inter_image_spans_done(img);

    ctx_free(ctx, slices);
    ctx_free(ctx, planes);
    ctx_free(ctx, scratch_raw);
    ctx_free(ctx, block_raw);
    return SW_OK;
}
