/*
 * rle.c - run-length encoding of the classified volume along an axis.
 *
 * The compositor walks slices front to back and, in each slice, scanlines
 * in order; a scanline alternates runs of transparent voxels, which are
 * skipped without being read, and runs of non-transparent voxels, which
 * are the only voxels stored. Three encodings, one per principal axis,
 * let every view walk its slices in storage order.
 *
 *   scanline (j, k), s = k * nj + j, of ni voxels:
 *
 *     voxels:  . . . # # # # . . . . . # # . .     (. transparent)
 *     runs:   [  3  |   4   |    5    | 2 ]        uint16 lengths, in
 *              transp  visible transp  vis         pairs: transparent
 *                                                  (maybe 0 long), then
 *                                                  visible (never 0); the
 *                                                  trailing transparent
 *                                                  run is implied
 *
 *   runs[]        uint16  | s0 runs | s1 runs | ...   run_start[s] .. run_start[s+1]
 *   voxels[]      3, 4 or | s0 #... | s1 #... | ...   voxel_start[s] ..
 *                 6 bytes: code, normal, colour (classify.h), in i order
 *
 *   A scanline with no non-transparent voxel has no runs at all
 *   (run_start[s] == run_start[s+1]). run_start and voxel_start are 32-bit
 *   (rle_check_size), so a scanline costs 12 bytes of index with extent.
 *
 *   extent[2s], extent[2s+1]   uint16: first visible column, one past the
 *                              last (0, 0 for an empty scanline)
 *
 * Run lengths fit 16 bits because ni <= SW_MAX_DIM. Run r of a scanline is
 * non-transparent exactly when r is odd; a scanline has an even number of
 * runs, so a reader steps a pair at a time and meets only visible runs.
 */
#include "rle.h"

#include <string.h>

static void object_xyz(unsigned axis, uint32_t i, uint32_t j, uint32_t k, uint32_t p[3])
{
    unsigned ai, aj, ak;
    rle_axes(axis, &ai, &aj, &ak);
    p[ai] = i;
    p[aj] = j;
    p[ak] = k;
}

static int voxel_visible(const classified *c, const uint32_t p[3])
{
    voxel_record rec;
    return classify_voxel(c, p[0], p[1], p[2], &rec);
}

sw_status rle_encode(sw_context *ctx, const classified *c, unsigned axis, rle_volume *out)
{
    unsigned ai, aj, ak;
    rle_volume r;
    size_t nscan, s;
    uint64_t nruns = 0, nvox = 0;
    uint32_t i, j, k;
    sw_status st;

    memset(&r, 0, sizeof(r));
    rle_axes(axis, &ai, &aj, &ak);
    r.axis = axis;
    r.ni = c->dims[ai];
    r.nj = c->dims[aj];
    r.nk = c->dims[ak];
    nscan = (size_t)r.nj * r.nk;

    r.run_start = ctx_alloc_array(ctx, nscan + 1, sizeof(uint32_t));
    r.voxel_start = ctx_alloc_array(ctx, nscan + 1, sizeof(uint32_t));
    r.extent = ctx_calloc_array(ctx, nscan, 2 * sizeof(uint16_t));
    if (!r.run_start || !r.voxel_start || !r.extent) {
        rle_free(ctx, &r);
        return ctx_fail_nomem(ctx, "run-length offsets", (nscan + 1) * 12);
    }

    /* Pass 1: count runs and voxels, so that each array is allocated once. */
    for (k = 0, s = 0; k < r.nk; k++) {
        for (j = 0; j < r.nj; j++, s++) {
            uint32_t runs = 0, visible = 0;
            int prev = 0;
            r.run_start[s] = (uint32_t)nruns; /* checked below */
            r.voxel_start[s] = (uint32_t)nvox;
            for (i = 0; i < r.ni; i++) {
                uint32_t p[3];
                int vis;
                object_xyz(axis, i, j, k, p);
                vis = voxel_visible(c, p);
                if (vis != prev) {
                    runs++;
                    prev = vis;
                }
                visible += (uint32_t)vis;
            }
            if (visible) {
                /* a pair per visible run: the changes, plus the leading
                   transparent run if the scanline starts visible, less
                   the trailing transparent run if it ends transparent */
                nruns += runs + (prev ? 1 : 0);
                nvox += visible;
            }
        }
    }
    r.run_start[nscan] = (uint32_t)nruns;
    r.voxel_start[nscan] = (uint32_t)nvox;
    if ((st = rle_check_size(ctx, axis, nruns, nvox)) != SW_OK) {
        rle_free(ctx, &r);
        return st;
    }

    r.runs = ctx_alloc_array(ctx, nruns ? nruns : 1, sizeof(uint16_t));
    r.format = c->format;
    r.voxels = ctx_alloc_array(ctx, nvox ? nvox : 1, voxel_bytes(r.format));
    if (!r.runs || !r.voxels) {
        rle_free(ctx, &r);
        return ctx_fail_nomem(ctx, "run-length encoded voxels", nvox * voxel_bytes(c->format));
    }
    r.nruns = nruns;
    r.nvoxels = nvox;

    /* Pass 2: the runs and the records. */
    for (k = 0, s = 0; k < r.nk; k++) {
        for (j = 0; j < r.nj; j++, s++) {
            uint16_t *run = r.runs + r.run_start[s];
            uint64_t vox = r.voxel_start[s];
            uint32_t nrun = 0, len = 0, end = 0, q;
            int cur = 0;
            if (r.run_start[s + 1] == r.run_start[s])
                continue;
            for (i = 0; i < r.ni; i++) {
                uint32_t p[3];
                voxel_record rec;
                int vis;
                object_xyz(axis, i, j, k, p);
                vis = classify_voxel(c, p[0], p[1], p[2], &rec);
                if (vis != cur) {
                    run[nrun++] = (uint16_t)len;
                    len = 0;
                    cur = vis;
                }
                len++;
                if (vis)
                    voxel_store(r.voxels, vox++, r.format, &rec);
            }
            if (cur)
                run[nrun++] = (uint16_t)len;
            for (q = 0; q < nrun; q++)
                end += run[q];
            r.extent[2 * s] = run[0];
            r.extent[2 * s + 1] = (uint16_t)end;
        }
    }
    if ((st = rle_index_slices(ctx, &r)) != SW_OK) {
        rle_free(ctx, &r);
        return st;
    }
    *out = r;
    return SW_OK;
}

sw_status rle_index_slices(sw_context *ctx, rle_volume *r)
{
    uint32_t k, j;
    r->slice_rows = ctx_calloc_array(ctx, r->nk ? r->nk : 1, 2 * sizeof(uint32_t));
    if (r->slice_rows == NULL)
        return ctx_fail_nomem(ctx, "the slices' index", (size_t)r->nk * 8);
    for (k = 0; k < r->nk; k++) {
        const uint16_t *ext = r->extent + 2 * (size_t)k * r->nj;
        uint32_t *rows = r->slice_rows + 2 * (size_t)k;
        for (j = 0; j < r->nj; j++)
            if (ext[2 * j] < ext[2 * j + 1]) {
                if (rows[1] == 0)
                    rows[0] = j;
                rows[1] = j + 1;
            }
    }
    return SW_OK;
}

sw_status rle_check_size(sw_context *ctx, unsigned axis, uint64_t nruns, uint64_t nvoxels)
{
    static const char name[3] = {'x', 'y', 'z'};
    if (nruns > RLE_MAX_ITEMS || nvoxels > RLE_MAX_ITEMS)
        return ctx_fail(ctx, SW_ERR_LIMIT,
                        "the %c encoding would hold %llu runs and %llu visible voxels; "
                        "the limit is %llu of each",
                        name[axis % 3], (unsigned long long)nruns, (unsigned long long)nvoxels,
                        (unsigned long long)RLE_MAX_ITEMS);
    return SW_OK;
}

void rle_free(sw_context *ctx, rle_volume *r)
{
    ctx_free(ctx, r->run_start);
    ctx_free(ctx, r->voxel_start);
    ctx_free(ctx, r->runs);
    ctx_free(ctx, r->voxels);
    ctx_free(ctx, r->extent);
    ctx_free(ctx, r->slice_rows);
    memset(r, 0, sizeof(*r));
}

uint64_t rle_bytes(const rle_volume *r)
{
    uint64_t nscan = (uint64_t)r->nj * r->nk + 1;
    return r->nruns * sizeof(uint16_t) + r->nvoxels * voxel_bytes(r->format) +
           nscan * 2 * sizeof(uint32_t) + (nscan - 1) * 2 * sizeof(uint16_t) +
           (uint64_t)r->nk * 2 * sizeof(uint32_t);
}

void rle_decode_scanline(const rle_volume *r, uint32_t j, uint32_t k, voxel_record *out)
{
    const uint16_t *runs;
    uint64_t vox;
    uint32_t nruns, q, i = 0, e;

    memset(out, 0, (size_t)r->ni * sizeof(*out));
    rle_scanline(r, j, k, &runs, &nruns, &vox);
    for (q = 0; q < nruns; q++) {
        uint32_t n = runs[q];
        if (q & 1)
            for (e = 0; e < n; e++)
                voxel_load(r->voxels, vox++, r->format, &out[i + e]);
        i += n;
    }
}
