/*
 * rle_build.c - all three run-length encodings at once, fast.
 *
 * rle_encode() (rle.c) walks the volume in each encoding's own order,
 * which for two of the three axes strides through memory, and classifies
 * every visible voxel three times. Here the volume is read in memory
 * order only:
 *
 *   1. a bit per voxel says whether it is visible (opacity above the
 *      minimum), slices in parallel;
 *   2. the z encoding (slices along z, scanlines along x) is memory order
 *      itself: count its runs and voxels per scanline, lay out the arrays,
 *      then fill them, classifying each visible voxel once (normal, step,
 *      class), slices in parallel;
 *   3. the x and y encodings take the same records: walking the bits in
 *      memory order, a voxel (x, y, z) is the next voxel of x-scanline
 *      (j = z, k = x) at position y, and of y-scanline (j = x, k = y) at
 *      position z; since memory order visits y (resp. z) in increasing
 *      order for every such scanline, each scanline is appended to in
 *      order. Counting and filling split the work by strips of x (for x)
 *      and by y (for y), so that no two threads append to one scanline;
 *      the two encodings are counted in one parallel pass (with AVX2 by
 *      columns of bits, count_x_v3 and count_y_v3) and filled in another.
 *
 * The result equals rle_encode()'s for every axis (tests/test_rle.c).
 */
#include <string.h>

#include "cpu.h"
#include "parallel.h"
#include "rle.h"

#if SW_HAVE_V3
#include <immintrin.h>
#endif

/* Where the x or y encoding's next voxel of a scanline goes, in one place
   (three arrays were three cache lines a voxel, scanlines being met in
   no order the caches follow). */
typedef struct scan_cursor {
    uint32_t run;      /* the current run's gap, in runs[] (its length
                          follows)                                     */
    uint32_t voxel;    /* the next voxel, in voxels[]                   */
    uint32_t end;      /* one past the last voxel appended, plus one;
                          0 before the first                           */
    uint16_t gap, len; /* the current run's                             */
} scan_cursor;

typedef struct build_job {
    classified *c;
    rle_volume *rle;           /* [3]                                      */
    uint64_t *bits;            /* visibility, memory order                 */
    size_t row_words;          /* words per x row of bits                  */
    uint32_t *count_voxels[3]; /* per scanline of the axis being counted:
                                [2] the z encoding, [0] x, [1] y      */
    uint32_t *count_runs[3];
    scan_cursor *cursor[2];    /* per scanline of x and y, being filled    */
    uint32_t x_items;          /* the x encoding's work items (strips)      */
    uint32_t item_lo, item_hi; /* stage_xy's items: x strips [0, x_items),
                                then y rows; the axes being built's     */
    int fill;                  /* 0: count, 1: fill                        */
    parallel_counter next;
} build_job;

/* 1. Visibility bits, one z slice a work item. */
static void stage_bits(void *arg, unsigned thread)
{
    build_job *job = arg;
    const classified *c = job->c;
    const uint32_t nx = c->dims[0], ny = c->dims[1], nz = c->dims[2];
    uint32_t z, y, x;
    (void)thread;
    while ((z = parallel_next(&job->next, 1)) < nz) {
        for (y = 0; y < ny; y++) {
            size_t row = (size_t)z * ny + y;
            const float *a = c->scratch.alpha + row * nx;
            uint64_t *w = job->bits + row * job->row_words;
            memset(w, 0, job->row_words * sizeof(*w));
            for (x = 0; x < nx; x++)
                if (a[x] > 0.0f)
                    w[x >> 6] |= (uint64_t)1 << (x & 63);
        }
    }
}

/* 2. The z encoding: scanline s = z * ny + y is x row (y, z). Runs come
   from the bits a word at a time: a run starts at a set bit whose lower
   neighbour (the previous word's top bit at bit 0) is clear. Compiled for
   the baseline and x86-64-v3 (stage_z below), whose popcount is one
   instruction, not a call. */
SW_INLINE void stage_z_body(build_job *job)
{
    classified *c = job->c;
    rle_volume *r = &job->rle[2];
    const uint32_t ny = c->dims[1], nz = c->dims[2];
    const size_t words = job->row_words;
    uint32_t z, y;
    while ((z = parallel_next(&job->next, 1)) < nz) {
        for (y = 0; y < ny; y++) {
            size_t row = (size_t)z * ny + y, wi;
            const uint64_t *w = job->bits + row * words;
            if (!job->fill) {
                uint32_t runs = 0, vis = 0;
                uint64_t carry = 0;
                for (wi = 0; wi < words; wi++) {
                    uint64_t m = w[wi];
                    runs += (uint32_t)__builtin_popcountll(m & ~((m << 1) | carry));
                    vis += (uint32_t)__builtin_popcountll(m);
                    carry = m >> 63;
                }
                job->count_runs[2][row] = 2 * runs;
                job->count_voxels[2][row] = vis;
            } else {
                uint16_t *run = r->runs + r->run_start[row];
                uint64_t vox = r->voxel_start[row];
                uint32_t end = 0, nrun = 0, x, q;
                if (r->run_start[row + 1] == r->run_start[row])
                    continue;
                /* each run: its first set bit, then its first clear one */
                x = 0;
                for (;;) {
                    uint32_t start, stop;
                    wi = x >> 6;
                    {
                        uint64_t m = wi < words ? w[wi] & (~(uint64_t)0 << (x & 63)) : 0;
                        while (m == 0 && ++wi < words)
                            m = w[wi];
                        if (wi >= words)
                            break;
                        start = (uint32_t)(wi * 64) + (uint32_t)__builtin_ctzll(m);
                    }
                    {
                        uint64_t m = ~w[wi] & (~(uint64_t)0 << (start & 63));
                        while (m == 0 && ++wi < words)
                            m = ~w[wi];
                        stop = wi >= words ? (uint32_t)(words * 64)
                                           : (uint32_t)(wi * 64) + (uint32_t)__builtin_ctzll(m);
                    }
                    if (stop > c->dims[0])
                        stop = c->dims[0];
                    run[nrun++] = (uint16_t)(start - end);
                    run[nrun++] = (uint16_t)(stop - start);
                    /* the streaming pass has the records in this order
                       already; label volumes classify here */
                    if (c->scratch.records_in_place == 0)
                        for (q = start; q < stop; q++) {
                            voxel_record rec;
                            classify_voxel(c, q, y, z, &rec);
                            voxel_store(r->voxels, vox++, r->format, &rec);
                        }
                    end = stop;
                    x = stop;
                    if (x >= c->dims[0])
                        break;
                }
                r->extent[2 * row] = run[0];
                r->extent[2 * row + 1] = (uint16_t)end;
            }
        }
    }
}

static void stage_z_baseline(build_job *job)
{
    stage_z_body(job);
}
SW_TARGET_V3 static void stage_z_v3(build_job *job)
{
    stage_z_body(job);
}

static void stage_z(void *arg, unsigned thread)
{
    build_job *job = arg;
    (void)thread;
    if (job->c->isa == SW_ISA_AVX2)
        stage_z_v3(job);
    else
        stage_z_baseline(job);
}

/* Append voxel i of scanline s (runs and the record: z encoding voxel
   `from`) in the x or y encoding. */
SW_INLINE void append(scan_cursor *cursor, rle_volume *r, size_t s, uint32_t i,
                      const rle_volume *rz, uint64_t from, voxel_format format)
{
    scan_cursor *cu = &cursor[s];
    /* a new visible run or one more voxel of the current one: which, is
       as good as random where surfaces are thin, so no branch takes it:
       the current run's pair is rewritten whole every time, and a new run
       moves the pair on (but not for the scanline's first) */
    const uint32_t end = cu->end, fresh = end != i + 1;
    const uint32_t gap = i - (end ? end - 1 : 0);
    uint16_t *run;
    cu->run += 2u * (fresh & (end != 0));
    cu->gap = fresh ? (uint16_t)gap : cu->gap;
    cu->len = fresh ? 1 : (uint16_t)(cu->len + 1);
    run = r->runs + cu->run;
    run[0] = cu->gap;
    run[1] = cu->len;
    cu->end = i + 2;
    voxel_copy(r->voxels, cu->voxel++, rz->voxels, from, format);
}

/*
 * 3. The x encoding (scanline s = x * nz + z, position y) by strips of
 * XY_STRIP x, or the y encoding (scanline s = y * nx + x, position z) by y
 * rows.
 * Either way a thread owns whole scanlines, a contiguous range of them, so
 * that its counters, cursors, runs and records share no cache line with
 * another thread's but at the ends (blocks of z for the x encoding had
 * both threads writing the lines where blocks met, for every x, and two
 * threads counted far slower than one; strips of 64, four items for 256 x,
 * balanced badly). Strips of 32 also halve the scanlines a thread appends
 * to at once, which helps one thread too; 16 read each row too often.
 * Counting reads only the bits; filling takes the records from the z
 * encoding, whose voxels are in memory order: a row's first record of a
 * strip lies past the visible voxels before the strip, and then sets the
 * extents of the item's scanlines from their runs and cursors.
 */
#define XY_STRIP 32u /* divides 64: a strip lies in one word of bits */

SW_INLINE void stage_xy_body(build_job *job, int along_x, int fill, voxel_format format,
                             uint32_t item)
{
    const classified *c = job->c;
    const uint32_t nx = c->dims[0], ny = c->dims[1], nz = c->dims[2];
    const size_t row_words = job->row_words;
    const rle_volume *rz = &job->rle[2];
    rle_volume *r = &job->rle[along_x ? 0 : 1];
    uint32_t *const count_voxels = job->count_voxels[along_x ? 0 : 1];
    uint32_t *const count_runs = job->count_runs[along_x ? 0 : 1];
    scan_cursor *const cursor = job->cursor[along_x ? 0 : 1];
    uint32_t x;

    {
        /* x: the strip `item` (in word w0, its bits `strip`), every row;
           y: row y = item of every slice, every word */
        const uint32_t x0 = along_x ? item * XY_STRIP : 0;
        const uint32_t w0 = x0 >> 6;
        const uint32_t w1 = along_x ? w0 + 1 : (uint32_t)row_words;
        const uint64_t before = ((uint64_t)1 << (x0 & 63)) - 1; /* bits of w0 before x0 */
        const uint64_t strip =
            along_x ? (((uint64_t)1 << XY_STRIP) - 1) << (x0 & 63) : ~(uint64_t)0;
        const uint32_t nouter = along_x ? nz * ny : nz;
        uint32_t outer;
        for (outer = 0; outer < nouter; outer++) {
            const uint32_t z = along_x ? outer / ny : outer;
            const uint32_t y = along_x ? outer % ny : item;
            const size_t row = (size_t)z * ny + y;
            const uint64_t *w = job->bits + row * row_words;
            /* the row one position back along the scanlines (y - 1 for x,
               z - 1 for y): a voxel whose neighbour there is clear starts
               a run */
            const int has_prev = along_x ? y > 0 : z > 0;
            const uint64_t *pw = has_prev ? w - (along_x ? 1 : ny) * row_words : NULL;
            uint64_t rec = 0;
            uint32_t word;
            if (fill) {
                rec = rz->voxel_start[row];
                for (word = 0; word < w0; word++)
                    rec += (uint64_t)__builtin_popcountll(w[word]);
                rec += (uint64_t)__builtin_popcountll(w[w0] & before);
            }
            for (word = w0; word < w1; word++) {
                uint64_t m = w[word] & strip;
                const uint64_t starts = m & ~(pw != NULL ? pw[word] : 0);
                while (m != 0) {
                    size_t s;
                    uint32_t i;
                    x = word * 64 + (uint32_t)__builtin_ctzll(m);
                    m &= m - 1;
                    if (along_x) {
                        s = (size_t)x * nz + z;
                        i = y;
                    } else {
                        s = (size_t)y * nx + x;
                        i = z;
                    }
                    if (!fill) {
                        count_voxels[s]++;
                        count_runs[s] += 2u * (uint32_t)((starts >> (x & 63)) & 1);
                    } else {
                        append(cursor, r, s, i, rz, rec++, format);
                    }
                }
            }
        }
        if (fill) {
            /* the item's scanlines: x in the strip for every z, or x for
               the row y; the first run is the gap before the first
               voxel, the cursor ends one past the last plus one */
            const size_t s0 = along_x ? (size_t)x0 * nz : (size_t)item * nx;
            const size_t s1 =
                along_x ? (size_t)(x0 + XY_STRIP < nx ? x0 + XY_STRIP : nx) * nz : s0 + nx;
            size_t s;
            for (s = s0; s < s1; s++)
                if (cursor[s].end != 0) {
                    r->extent[2 * s] = r->runs[r->run_start[s]];
                    r->extent[2 * s + 1] = (uint16_t)(cursor[s].end - 1);
                }
        }
    }
}

/* The filling variants, one an axis and record format, each for the
   baseline and x86-64-v3 (cpu.h): the per-voxel loop tests neither (the
   format's switch was a tenth of the filling's instructions); the
   baseline's counts (the x86-64-v3 ones below count by columns). */
#define FILL_XY(name, along_x, format)                                                         \
    static void name(build_job *job, uint32_t item)                                            \
    {                                                                                          \
        stage_xy_body(job, along_x, 1, format, item);                                          \
    }                                                                                          \
    SW_TARGET_V3 static void name##_v3(build_job *job, uint32_t item)                          \
    {                                                                                          \
        stage_xy_body(job, along_x, 1, format, item);                                          \
    }
FILL_XY(fill_x_narrow, 1, VOXEL_NARROW)
FILL_XY(fill_x_packed, 1, VOXEL_PACKED)
FILL_XY(fill_x_wide, 1, VOXEL_WIDE)
FILL_XY(fill_y_narrow, 0, VOXEL_NARROW)
FILL_XY(fill_y_packed, 0, VOXEL_PACKED)
FILL_XY(fill_y_wide, 0, VOXEL_WIDE)

static void count_x(build_job *job, uint32_t item)
{
    stage_xy_body(job, 1, 0, VOXEL_NARROW, item);
}
static void count_y(build_job *job, uint32_t item)
{
    stage_xy_body(job, 0, 0, VOXEL_NARROW, item);
}

#if SW_HAVE_V3
/*
 * The x and y encodings' counts by columns of bits: scanline (x, z) of the
 * x encoding holds as many voxels as slice z has rows y with bit x set,
 * and one run more for each such row whose row before has the bit clear;
 * scanline (x, y) of the y encoding the same over the slices z of row y.
 * So each row adds its bits, and its run starts, 32 at a time to byte
 * counters, one a column, in a few vector operations, where
 * stage_xy_body spends a few a visible voxel; the bytes go into 32-bit
 * totals before they can overflow. x86-64-v3 only (a byte shuffle); the
 * counts are the same.
 */
/* Byte i all ones where bit i of m is set, else zero. */
SW_TARGET_V3 static inline __m256i column_bits(uint32_t m)
{
    /* byte i takes byte i / 8 of m (each 16-byte lane holds m four
       times, and the shuffle stays within a lane), then its bit i % 8 */
    const __m256i pick = _mm256_setr_epi8(0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 2, 2,
                                          2, 2, 2, 2, 2, 2, 3, 3, 3, 3, 3, 3, 3, 3);
    const __m256i bit = _mm256_set1_epi64x((long long)0x8040201008040201ull);
    const __m256i bytes = _mm256_shuffle_epi8(_mm256_set1_epi32((int)m), pick);
    return _mm256_cmpeq_epi8(_mm256_and_si256(bytes, bit), bit);
}

/* Add the 32 byte counters to 32-bit totals. */
SW_TARGET_V3 static inline void column_totals(__m256i bytes, uint32_t *totals)
{
    uint8_t b[32];
    unsigned i;
    _mm256_storeu_si256((__m256i *)(void *)b, bytes);
    for (i = 0; i < 32; i++)
        totals[i] += b[i];
}

SW_TARGET_V3 static void count_x_v3(build_job *job, uint32_t item)
{
    const classified *c = job->c;
    const uint32_t nx = c->dims[0], ny = c->dims[1], nz = c->dims[2];
    const size_t row_words = job->row_words;
    const uint32_t x0 = item * XY_STRIP, shift = x0 & 63;
    const uint32_t width = nx - x0 < XY_STRIP ? nx - x0 : XY_STRIP;
    uint32_t *const count_voxels = job->count_voxels[0];
    uint32_t *const count_runs = job->count_runs[0];
    uint32_t z, y, i;
    for (z = 0; z < nz; z++) {
        const uint64_t *w = job->bits + (size_t)z * ny * row_words + (x0 >> 6);
        __m256i set = _mm256_setzero_si256(), starts = _mm256_setzero_si256();
        uint32_t voxels[XY_STRIP] = {0}, runs[XY_STRIP] = {0}, prev = 0, pending = 0;
        for (y = 0; y < ny; y++, w += row_words) {
            const uint32_t m = (uint32_t)(*w >> shift);
            /* minus all ones: plus one */
            set = _mm256_sub_epi8(set, column_bits(m));
            starts = _mm256_sub_epi8(starts, column_bits(m & ~prev));
            prev = m;
            if (++pending == 255 || y + 1 == ny) {
                column_totals(set, voxels);
                column_totals(starts, runs);
                set = starts = _mm256_setzero_si256();
                pending = 0;
            }
        }
        for (i = 0; i < width; i++) {
            const size_t s = (size_t)(x0 + i) * nz + z;
            count_voxels[s] = voxels[i];
            count_runs[s] = 2 * runs[i];
        }
    }
}

/* Row y of the y encoding, 256 columns x at a time over all slices z. */
#define COLUMN_BLOCK 8u /* chunks of 32 columns */
SW_TARGET_V3 static void count_y_v3(build_job *job, uint32_t y)
{
    const classified *c = job->c;
    const uint32_t nx = c->dims[0], ny = c->dims[1], nz = c->dims[2];
    const size_t row_words = job->row_words;
    const uint32_t chunks = (nx + 31) / 32;
    uint32_t *const count_voxels = job->count_voxels[1] + (size_t)y * nx;
    uint32_t *const count_runs = job->count_runs[1] + (size_t)y * nx;
    uint32_t c0, z, k, i;
    for (c0 = 0; c0 < chunks; c0 += COLUMN_BLOCK) {
        const uint32_t nc = chunks - c0 < COLUMN_BLOCK ? chunks - c0 : COLUMN_BLOCK;
        const uint32_t width = nx - 32 * c0 < 32 * nc ? nx - 32 * c0 : 32 * nc;
        __m256i set[COLUMN_BLOCK], starts[COLUMN_BLOCK];
        uint32_t prev[COLUMN_BLOCK], voxels[32 * COLUMN_BLOCK], runs[32 * COLUMN_BLOCK];
        uint32_t pending = 0;
        for (k = 0; k < COLUMN_BLOCK; k++) {
            set[k] = starts[k] = _mm256_setzero_si256();
            prev[k] = 0;
        }
        memset(voxels, 0, sizeof(voxels));
        memset(runs, 0, sizeof(runs));
        for (z = 0; z < nz; z++) {
            const uint64_t *w = job->bits + ((size_t)z * ny + y) * row_words;
            for (k = 0; k < nc; k++) {
                /* chunk c0 + k: half a word (x = 32 chunk + bit) */
                const uint32_t ch = c0 + k;
                const uint32_t m = (uint32_t)(w[ch >> 1] >> (32 * (ch & 1)));
                set[k] = _mm256_sub_epi8(set[k], column_bits(m));
                starts[k] = _mm256_sub_epi8(starts[k], column_bits(m & ~prev[k]));
                prev[k] = m;
            }
            if (++pending == 255 || z + 1 == nz) {
                for (k = 0; k < nc; k++) {
                    column_totals(set[k], voxels + 32 * k);
                    column_totals(starts[k], runs + 32 * k);
                    set[k] = starts[k] = _mm256_setzero_si256();
                }
                pending = 0;
            }
        }
        for (i = 0; i < width; i++) {
            count_voxels[32 * c0 + i] = voxels[i];
            count_runs[32 * c0 + i] = 2 * runs[i];
        }
    }
}
#else
#define count_x_v3 count_x
#define count_y_v3 count_y
#endif

static void stage_xy(void *arg, unsigned thread)
{
    build_job *job = arg;
    /* [baseline, x86-64-v3][y, x] */
    static void (*const counts[2][2])(build_job *, uint32_t) = {{count_y, count_x},
                                                                {count_y_v3, count_x_v3}};
    /* [baseline, x86-64-v3][y, x][narrow, packed, wide] */
    static void (*const fills[2][2][3])(build_job *, uint32_t) = {
        {{fill_y_narrow, fill_y_packed, fill_y_wide},
         {fill_x_narrow, fill_x_packed, fill_x_wide}},
        {{fill_y_narrow_v3, fill_y_packed_v3, fill_y_wide_v3},
         {fill_x_narrow_v3, fill_x_packed_v3, fill_x_wide_v3}}};
    const int v3 = job->c->isa == SW_ISA_AVX2;
    const voxel_format f = job->c->format;
    const int format = f == VOXEL_NARROW ? 0 : f == VOXEL_PACKED ? 1 : 2;
    uint32_t item;
    (void)thread;
    /* both encodings in one pass (one wake-up of the workers, not two),
       the x strips first: they are the larger items */
    while ((item = job->item_lo + parallel_next(&job->next, 1)) < job->item_hi) {
        const int along_x = item < job->x_items;
        const uint32_t at = along_x ? item : item - job->x_items;
        if (job->fill)
            fills[v3][along_x][format](job, at);
        else
            counts[v3][along_x](job, at);
    }
}

static void run_stage(parallel_pool *pool, unsigned nthreads, sw_context *ctx,
                      void (*fn)(void *, unsigned), build_job *job)
{
    job->next.next = 0;
    if (pool != NULL)
        parallel_pool_run(pool, fn, job);
    else
        parallel_run(ctx, nthreads, fn, job);
}

/* Lay out one encoding from its per-scanline counts; its voxels are
   `records` (taken over) when given. */
static sw_status layout(sw_context *ctx, rle_volume *r, const uint32_t *runs,
                        const uint32_t *voxels, size_t nscan, voxel_format format,
                        void **records)
{
    uint64_t nr = 0, nv = 0;
    size_t s;
    sw_status st;
    for (s = 0; s < nscan; s++) {
        nr += runs[s];
        nv += voxels[s];
    }
    if ((st = rle_check_size(ctx, r->axis, nr, nv)) != SW_OK)
        return st;
    r->run_start = ctx_alloc_array(ctx, nscan + 1, sizeof(uint32_t));
    r->voxel_start = ctx_alloc_array(ctx, nscan + 1, sizeof(uint32_t));
    r->extent = ctx_calloc_array(ctx, nscan, 2 * sizeof(uint16_t));
    if (!r->run_start || !r->voxel_start || !r->extent)
        return ctx_fail_nomem(ctx, "run-length offsets", (nscan + 1) * 12);
    nr = nv = 0;
    for (s = 0; s < nscan; s++) {
        r->run_start[s] = (uint32_t)nr;
        r->voxel_start[s] = (uint32_t)nv;
        nr += runs[s];
        nv += voxels[s];
    }
    r->run_start[nscan] = (uint32_t)nr;
    r->voxel_start[nscan] = (uint32_t)nv;
    r->nruns = nr;
    r->nvoxels = nv;
    r->runs = ctx_alloc_array(ctx, nr ? nr : 1, sizeof(uint16_t));
    if (records != NULL && *records != NULL) {
        r->voxels = *records;
        *records = NULL;
    } else {
        r->voxels = ctx_alloc_array(ctx, nv ? nv : 1, voxel_bytes(format));
    }
    r->format = format;
    if (!r->runs || !r->voxels)
        return ctx_fail_nomem(ctx, "run-length encoded voxels", nv * voxel_bytes(format));
    return SW_OK;
}

sw_status rle_encode_axes(sw_context *ctx, classified *c, rle_volume out[3], unsigned axes,
                          parallel_pool *pool, unsigned nthreads)
{
    const uint32_t nx = c->dims[0], ny = c->dims[1], nz = c->dims[2];
    size_t nrows = (size_t)ny * nz, words;
    build_job job;
    sw_status st = SW_OK;
    unsigned a, made = 0, xy;
    size_t s;

    memset(&job, 0, sizeof(job));
    for (a = 0; a < 3; a++) {
        unsigned ai, aj, ak;
        if (out[a].voxels != NULL)
            continue;
        /* not held (never made, or freed by a failed call) */
        memset(&out[a], 0, sizeof(out[a]));
        rle_axes(a, &ai, &aj, &ak);
        out[a].axis = a;
        out[a].ni = c->dims[ai];
        out[a].nj = c->dims[aj];
        out[a].nk = c->dims[ak];
    }
    /* x and y still to make: bit 0 x, bit 1 y */
    xy = axes & 3u & ~((out[0].voxels != NULL ? 1u : 0u) | (out[1].voxels != NULL ? 2u : 0u));
    job.c = c;
    job.rle = out;
    job.row_words = ((size_t)nx + 63) / 64;
    if (!checked_mul_size(job.row_words, nrows, &words))
        return ctx_fail(ctx, SW_ERR_LIMIT, "visibility bits: volume too large");
    if (out[2].voxels != NULL && xy == 0)
        return SW_OK;
    /* the streaming classification made the bits; label volumes have
       dense opacities to make them from (and make every encoding at
       once: their opacities do not outlive the renderer's making) */
    if (c->scratch.bits == NULL && c->scratch.alpha == NULL)
        return ctx_fail(ctx, SW_ERR_INVALID, "the encodings: the visibility is gone");
    job.bits = c->scratch.bits != NULL ? c->scratch.bits
                                       : ctx_alloc_array(ctx, words, sizeof(uint64_t));
    if (job.bits == NULL) {
        st = ctx_fail_nomem(ctx, "the visibility bits", words * 8);
        goto done;
    }
    job.x_items = (nx + XY_STRIP - 1) / XY_STRIP;
    for (a = 0; a < 3; a++) {
        const size_t nscan = (size_t)out[a].nj * out[a].nk;
        if (a < 2 ? (xy >> a & 1u) == 0 : out[2].voxels != NULL)
            continue;
        job.count_voxels[a] = ctx_calloc_array(ctx, nscan, sizeof(uint32_t));
        job.count_runs[a] = ctx_calloc_array(ctx, nscan, sizeof(uint32_t));
        if (a < 2)
            job.cursor[a] = ctx_alloc_array(ctx, nscan, sizeof(scan_cursor));
        if (!job.count_voxels[a] || !job.count_runs[a] || (a < 2 && !job.cursor[a])) {
            st = ctx_fail_nomem(ctx, "the encoder's working arrays", nscan * 20);
            goto done;
        }
    }

    if (c->scratch.bits == NULL)
        run_stage(pool, nthreads, ctx, stage_bits, &job);

    if (out[2].voxels == NULL) {
        /* z: count, lay out, fill */
        job.fill = 0;
        run_stage(pool, nthreads, ctx, stage_z, &job);
        c->scratch.records_in_place = c->scratch.records != NULL;
        made |= 4u;
        if ((st = layout(ctx, &out[2], job.count_runs[2], job.count_voxels[2], nrows, c->format,
                         &c->scratch.records)) != SW_OK)
            goto done;
        job.fill = 1;
        run_stage(pool, nthreads, ctx, stage_z, &job);
    }

    if (xy != 0) {
        /* x and y: count from the bits, lay out, append the z records */
        job.item_lo = xy & 1u ? 0 : job.x_items;
        job.item_hi = xy & 2u ? job.x_items + ny : job.x_items;
        job.fill = 0;
        run_stage(pool, nthreads, ctx, stage_xy, &job);
        for (a = 0; a < 2; a++) {
            const size_t nscan = (size_t)out[a].nj * out[a].nk;
            if ((xy >> a & 1u) == 0)
                continue;
            made |= 1u << a;
            if ((st = layout(ctx, &out[a], job.count_runs[a], job.count_voxels[a], nscan,
                             c->format, NULL)) != SW_OK)
                goto done;
            for (s = 0; s < nscan; s++) {
                job.cursor[a][s].run = out[a].run_start[s];
                job.cursor[a][s].voxel = out[a].voxel_start[s];
                job.cursor[a][s].end = 0;
                job.cursor[a][s].gap = job.cursor[a][s].len = 0;
            }
        }
        job.fill = 1;
        run_stage(pool, nthreads, ctx, stage_xy, &job);
    }
    for (a = 0; a < 3 && st == SW_OK; a++)
        if (made >> a & 1u)
            st = rle_index_slices(ctx, &out[a]);

done:
    if (job.bits != c->scratch.bits)
        ctx_free(ctx, job.bits);
    for (a = 0; a < 3; a++) {
        ctx_free(ctx, job.count_voxels[a]);
        ctx_free(ctx, job.count_runs[a]);
        if (a < 2)
            ctx_free(ctx, job.cursor[a]);
    }
    /* what this call made, and only that, goes on failure */
    if (st != SW_OK)
        for (a = 0; a < 3; a++)
            if (made >> a & 1u)
                rle_free(ctx, &out[a]);
    return st;
}

sw_status rle_encode_all(sw_context *ctx, classified *c, rle_volume out[3], parallel_pool *pool,
                         unsigned nthreads)
{
    memset(out, 0, 3 * sizeof(*out));
    return rle_encode_axes(ctx, c, out, 7u, pool, nthreads);
}
