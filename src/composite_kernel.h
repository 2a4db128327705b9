/*
 * composite_kernel.h - what every transparency-ruler and float kernel
 * shares: the frame as a thread sees it, a pixel's update by a sample
 * (accumulate), and the macros that instantiate a kernel in its eight
 * variants for both instruction sets. Internal to composite.c and the
 * kernels, composite_plain.c, composite_between.c and composite_super.c.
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
 */
#ifndef SW_COMPOSITE_KERNEL_H
#define SW_COMPOSITE_KERNEL_H

#include <math.h>

#include "composite.h"
#include "composite_lines.h"
#include "composite_opaque.h"
#include "composite_slices.h"
#include "cpu.h"

/* The ruler path's accumulator: 2^8 ticks to a mark, as ruler.c's 32-bit
   steps. (2L + 2) marks stay below 2^25 ticks for L <= RULER_MAX_LENGTH. */
#define COMPOSITE_TICK_BITS RULER_FRAC_BITS
#define COMPOSITE_TICKS (1u << COMPOSITE_TICK_BITS)
#define COMPOSITE_HALF_TICK (COMPOSITE_TICKS / 2)
/* A pixel's accumulator before its first sample: half a tick, so that
   the accumulator shifted down is the nearest mark. */
#define COMPOSITE_ACC_START COMPOSITE_HALF_TICK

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
                                   (composite_super.h), or NULL        */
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

/* ---- the kernel variants, chosen once per frame ----------------------------------------- */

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

typedef void (*chunk_kernel)(frame_job *, thread_scratch *, uint32_t, uint32_t);

/* A kernel family's variants, [float path][shaded][depth], for one
   instruction set (the names' suffix v). */
#define COMPOSITE_TABLE(prefix, v)                                                             \
    {                                                                                          \
        {{prefix##_ruler_flat##v, prefix##_ruler_flat_depth##v},                               \
         {prefix##_ruler_shaded##v, prefix##_ruler_shaded_depth##v}},                          \
            {{prefix##_float_flat##v, prefix##_float_flat_depth##v},                           \
             {prefix##_float_shaded##v, prefix##_float_shaded_depth##v}},                      \
    }

/* A kernel family, body, in its eight variants for both instruction sets,
   and its table composite_<prefix>_kernels: [baseline, x86-64-v3] then as
   COMPOSITE_TABLE. */
#define COMPOSITE_KERNELS(prefix, body)                                                        \
    COMPOSITE_VARIANTS(prefix, body)                                                           \
    const chunk_kernel composite_##prefix##_kernels[2][2][2][2] = {                            \
        COMPOSITE_TABLE(prefix, ), COMPOSITE_TABLE(prefix, _v3)};

/* The four families: one sample a slice and one pixel a voxel
   (composite_plain.c), interpolated slices (composite_between.c), a
   supersampled image and both at once (composite_super.c). */
extern const chunk_kernel composite_plain_kernels[2][2][2][2];
extern const chunk_kernel composite_between_kernels[2][2][2][2];
extern const chunk_kernel composite_super_kernels[2][2][2][2];
extern const chunk_kernel composite_between_super_kernels[2][2][2][2];

#endif /* SW_COMPOSITE_KERNEL_H */
