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
 *
 * Files. This one sets a frame up (the threads' scratch, the job) and
 * runs it; composite_kernel.h holds what the kernels share (the pixel
 * update, the ruler path's arithmetic, the variants), composite_decode.h
 * the records' decoding, and composite_plain.c, composite_between.c and
 * composite_super.c the four kernels.
 */
#include "composite.h"

#include <math.h>
#include <string.h>

#include "composite_kernel.h"
#include "composite_slab.h"
#include "composite_super.h"
#include "parallel.h"

/* What a frame's threads share: the kernel, the rows, and each one's
   scratch. */
typedef struct frame_work {
    chunk_kernel kernel;                  /* the frame's variant (choose_kernel)  */
    thread_scratch *scratch;              /* one per thread                        */
    parallel_share rows[PARALLEL_SHARES]; /* chunks of rows, parallel.h */
    unsigned nshares;
} frame_work;

/* The variant of the kernel that the scene and image ask for, for the
   scene's instruction set: chosen once a frame, so that no inner loop
   tests an option. */
static chunk_kernel choose_kernel(const composite_scene *sc, const inter_image *img)
{
    /* [plain, between slices, supersampled, both] */
    static const chunk_kernel(*const families[4])[2][2][2] = {
        composite_plain_kernels, composite_between_kernels, composite_super_kernels,
        composite_between_super_kernels};
    const factor_view *f = sc->view;
    return families[2 * (f->super > 1) + (sc->slice_samples > 1)][sc->isa == SW_ISA_AVX2]
                   [sc->mode == SW_COMPOSITE_FLOAT][sc->shaded != 0][img->depth != NULL];
}

static void composite_worker(void *arg, unsigned thread)
{
    frame_work *work = arg;
    thread_scratch *ts = &work->scratch[thread];
    frame_job *job = &ts->job;
    const composite_scene *sc = job->scene;
    inter_image *img = job->img;
    const factor_view *f = sc->view;
    const chunk_kernel kernel = work->kernel;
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

/* The shape of a thread's block of scratch: its decoded lines, their
   interval lists and, for the kernels that read more than two scanlines
   a row, its slabs. */
typedef struct scratch_shape {
    size_t line_entries;  /* entries a decoded line holds: ni + 3     */
    size_t max_intervals; /* intervals a line's list holds            */
    int slabs;            /* interpolated slices or supersampled      */
    size_t per_thread;    /* bytes of a thread's block, whole lines   */
} scratch_shape;

static scratch_shape scratch_shape_of(const composite_scene *scene)
{
    const factor_view *f = scene->view;
    scratch_shape sh;
    sh.line_entries = (size_t)f->ni + 3;
    /* decoded spans and their pixel intervals never touch each other, so
       a line has at most (ni + 2) / 2 of them; merged intervals are at
       most the sum of two lines' */
    sh.max_intervals = f->ni / 2 + 2;
    sh.per_thread = line_pair_bytes(sh.line_entries, sh.max_intervals, 2 * sh.max_intervals);
    /* interpolated slices: two slabs of lines (each line's samples, its
       decoded runs and its pair's union with the next) and a row's pixels,
       the union of two pairs */
    sh.slabs = scene->slice_samples > 1 || f->super > 1;
    if (sh.slabs)
        sh.per_thread += 2 * (size_t)COMPOSITE_SLAB_LINES *
                             (sizeof(decoded_line) + sh.line_entries * sizeof(v4f) +
                              3 * sh.max_intervals * sizeof(interval)) +
                         2 * sizeof(slab) + 4 * sh.max_intervals * sizeof(interval);
    /* each thread's block starts a cache line (its first bytes are v4f) */
    sh.per_thread = (sh.per_thread + SW_CACHE_LINE - 1) & ~(size_t)(SW_CACHE_LINE - 1);
    return sh;
}

/* Lay a thread's two slabs out from p, after its pair of lines; returns
   where its row's merged pixels go. */
static interval *slabs_layout(uint8_t *p, thread_scratch *ts, const scratch_shape *sh)
{
    const size_t slab_lines = 2 * (size_t)COMPOSITE_SLAB_LINES;
    size_t l;
    decoded_line *lines;
    ts->slab = (slab *)(void *)p;
    p += 2 * sizeof(slab);
    lines = (decoded_line *)(void *)p;
    p += slab_lines * sizeof(decoded_line);
    for (l = 0; l < slab_lines; l++) {
        lines[l].sample = (v4f *)(void *)p;
        p += sh->line_entries * sizeof(v4f);
    }
    for (l = 0; l < slab_lines; l++) {
        lines[l].spans = (interval *)(void *)p;
        lines[l].pixels = NULL;
        lines[l].nspans = 0;
        p += sh->max_intervals * sizeof(interval);
    }
    /* a pair's union: at most both lines' intervals */
    for (l = 0; l < slab_lines; l++) {
        ts->slab[l / COMPOSITE_SLAB_LINES].pair[l % COMPOSITE_SLAB_LINES] =
            (interval *)(void *)p;
        p += 2 * sh->max_intervals * sizeof(interval);
    }
    ts->slab[0].line = lines;
    ts->slab[1].line = lines + COMPOSITE_SLAB_LINES;
    ts->slab[0].nlines = ts->slab[1].nlines = 0;
    /* a row's pixels: the union of two pairs' */
    return (interval *)(void *)p;
}

/* Lay a thread's scratch out in its block (zeroed). */
static void scratch_layout(uint8_t *block, thread_scratch *ts, const scratch_shape *sh)
{
    uint8_t *p = line_pair_layout(block, sh->line_entries, sh->max_intervals,
                                  2 * sh->max_intervals, ts->line, &ts->merged);
    if (sh->slabs)
        ts->merged = slabs_layout(p, ts, sh);
    ts->line[0].nspans = ts->line[1].nspans = 0;
}

/* The frame as every thread sees it, before each takes its own shading
   table. */
static frame_job frame_job_make(const composite_scene *scene, inter_image *img,
                                const slice_setup *slices, const sample_plane *planes)
{
    frame_job job;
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
    return job;
}

sw_status composite_frame(sw_context *ctx, const composite_scene *scene, inter_image *img,
                          unsigned nthreads)
{
    const factor_view *f = scene->view;
    const scratch_shape sh = scratch_shape_of(scene);
    frame_job job;
    frame_work work;
    slice_setup *slices;
    sample_plane *planes = NULL;
    thread_scratch *scratch;
    uint8_t *block;
    void *scratch_raw, *block_raw;
    size_t bytes;
    unsigned t;
    uint32_t n;

    if (!checked_mul_size(sh.per_thread, nthreads, &bytes))
        return ctx_fail(ctx, SW_ERR_LIMIT, "compositing scratch too large");
    slices = ctx_alloc_array(ctx, f->nk, sizeof(*slices));
    if (f->super > 1)
        planes = ctx_alloc_array(ctx, f->nk, scene->slice_samples * sizeof(*planes));
    scratch = ctx_alloc_lines(ctx, nthreads, sizeof(*scratch), &scratch_raw);
    block = ctx_alloc_lines(ctx, nthreads, sh.per_thread, &block_raw);
    if (slices == NULL || (f->super > 1 && planes == NULL) || scratch == NULL ||
        block == NULL) {
        ctx_free(ctx, slices);
        ctx_free(ctx, planes);
        ctx_free(ctx, scratch_raw);
        ctx_free(ctx, block_raw);
        return ctx_fail_nomem(ctx, "compositing scratch", bytes);
    }
    memset(block, 0, bytes);
    for (t = 0; t < nthreads; t++)
        scratch_layout(block + t * sh.per_thread, &scratch[t], &sh);
    composite_slice_setups(f, scene->rle, scene->cut, slices);
    if (planes != NULL)
        for (n = 0; n < f->nk; n++)
            composite_super_step_planes(f, slices, n, scene->slice_samples, f->super,
                                        planes + (size_t)n * scene->slice_samples);

    job = frame_job_make(scene, img, slices, planes);
    for (t = 0; t < nthreads; t++) {
        scratch[t].job = job;
        if (scene->shaded)
            scratch[t].job.shade = scene->shade_tables + (size_t)t * SHADE_ENTRIES;
    }
    memset(&work, 0, sizeof(work));
    work.kernel = choose_kernel(scene, img);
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
