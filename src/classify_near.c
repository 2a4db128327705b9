/*
 * classify_near.c - pre-integration's neighbourhood bitmap (classify_near.h
 * says which voxels it keeps and why): 5 x 5 x 5 minimum and maximum
 * filters of the voxels' classes, separable.
 */
#include "classify_near.h"

#include <string.h>

#include "volume.h"

#define NEAR_REACH 2

/* The classes of samples first .. first + n - 1: 8- and 16-bit integers
   read in place and classed as the streaming pass does (the value less the
   type's least: classify_class_of's arithmetic gives exactly that), the other types
   through volume_value and classify_class_of. */
SW_INLINE void classes_typed(const classified *c, size_t first, size_t n, sw_scalar_type t,
                             uint32_t *out)
{
    const int32_t least = classify_least(c);
    size_t i;
    for (i = 0; i < n; i++)
        out[i] = (uint32_t)(classify_sample_int(c->pass.vol->samples, first + i, t) - least);
}

static void classes_of(const classified *c, size_t first, size_t n, uint32_t *out)
{
    size_t i;
    switch (c->pass.vol->desc.type) {
    case SW_UINT8:
        classes_typed(c, first, n, SW_UINT8, out);
        return;
    case SW_INT8:
        classes_typed(c, first, n, SW_INT8, out);
        return;
    case SW_UINT16:
        classes_typed(c, first, n, SW_UINT16, out);
        return;
    case SW_INT16:
        classes_typed(c, first, n, SW_INT16, out);
        return;
    case SW_UINT32:
    case SW_INT32:
    case SW_FLOAT32:
    case SW_FLOAT64:
        break;
    }
    for (i = 0; i < n; i++)
        out[i] = classify_class_of(c, (float)volume_value(c->pass.vol, first + i));
}

/* out[x] = the least (most, when most) of r[0][x] .. r[4][x], the five
   rows of a window (a window past an edge repeats the edge's row or
   sample, which changes neither): eight lanes at a time in vector
   arithmetic (the compiler's own vectoriser leaves such loops alone at
   -O2), the tail one by one. */
typedef uint16_t u16x8 __attribute__((vector_size(16)));

static inline u16x8 load8(const uint16_t *p)
{
    u16x8 v;
    memcpy(&v, p, sizeof(v));
    return v;
}

static inline u16x8 pick8(u16x8 a, u16x8 b, int most)
{
    const u16x8 m = (u16x8)(most ? a > b : a < b);
    return (a & m) | (b & ~m);
}

static void min5_rows(const uint16_t *const r[5], size_t n, int most, uint16_t *out)
{
    size_t x = 0;
    for (; x + 8 <= n; x += 8) {
        u16x8 a = pick8(load8(r[0] + x), load8(r[1] + x), most);
        u16x8 b = pick8(load8(r[2] + x), load8(r[3] + x), most);
        a = pick8(pick8(a, b, most), load8(r[4] + x), most);
        memcpy(out + x, &a, sizeof(a));
    }
    for (; x < n; x++) {
        uint16_t a = r[0][x], i;
        for (i = 1; i < 5; i++)
            a = most ? (r[i][x] > a ? r[i][x] : a) : (r[i][x] < a ? r[i][x] : a);
        out[x] = a;
    }
}

/* The five pointers of a window about index i of n rows (edges repeated). */
static void window5(uint16_t *base, size_t stride, uint32_t i, uint32_t n, const uint16_t *r[5])
{
    int d;
    for (d = -NEAR_REACH; d <= NEAR_REACH; d++) {
        int64_t j = (int64_t)i + d;
        j = j < 0 ? 0 : j > (int64_t)n - 1 ? (int64_t)n - 1 : j;
        r[d + NEAR_REACH] = base + (size_t)j * stride;
    }
}

sw_status classify_near_bits(sw_context *ctx, classified *c)
{
    const uint32_t nx = c->dims[0], ny = c->dims[1], nz = c->dims[2];
    const size_t slice = (size_t)nx * ny, ring = 2 * NEAR_REACH + 1;
    uint32_t *cls = ctx_alloc_array(ctx, nx, sizeof(uint32_t));
    /* a row of classes with its edges repeated twice at each end */
    uint16_t *padded = ctx_alloc_array(ctx, (size_t)nx + 2 * NEAR_REACH, sizeof(uint16_t));
    /* one slice filtered along x (min, max), and a ring of slices filtered
       along x and y */
    uint16_t *xlo = ctx_alloc_array(ctx, slice, sizeof(uint16_t));
    uint16_t *xhi = ctx_alloc_array(ctx, slice, sizeof(uint16_t));
    uint16_t *lo = ctx_alloc_array(ctx, ring * slice, sizeof(uint16_t));
    uint16_t *hi = ctx_alloc_array(ctx, ring * slice, sizeof(uint16_t));
    uint16_t *zlo = ctx_alloc_array(ctx, nx, sizeof(uint16_t));
    uint16_t *zhi = ctx_alloc_array(ctx, nx, sizeof(uint16_t));
    uint32_t x, y, z;
    sw_status st = SW_OK;

    c->pass.near = ctx_calloc_array(ctx, c->scratch.row_words * ny * nz, sizeof(uint64_t));
    if (!cls || !padded || !xlo || !xhi || !lo || !hi || !zlo || !zhi || !c->pass.near) {
        st = ctx_fail_nomem(ctx, "pre-integration's neighbourhoods", ring * slice * 4);
        goto done;
    }
    /* slice z's 5 x 5 minima and maxima go to ring entry z % ring; slice
       z - NEAR_REACH is decided once z is in */
    for (z = 0; z < nz + NEAR_REACH; z++) {
        if (z < nz) {
            const uint16_t *r[5];
            for (y = 0; y < ny; y++) {
                const size_t row = (size_t)y * nx;
                classes_of(c, (size_t)z * slice + row, nx, cls);
                for (x = 0; x < nx; x++)
                    padded[x + NEAR_REACH] = (uint16_t)cls[x];
                for (x = 0; x < NEAR_REACH; x++) {
                    padded[x] = padded[NEAR_REACH];
                    padded[nx + NEAR_REACH + x] = padded[nx + NEAR_REACH - 1];
                }
                for (x = 0; x < 5; x++)
                    r[x] = padded + x;
                min5_rows(r, nx, 0, xlo + row);
                min5_rows(r, nx, 1, xhi + row);
            }
            for (y = 0; y < ny; y++) {
                const size_t at = (z % ring) * slice + (size_t)y * nx;
                window5(xlo, nx, y, ny, r);
                min5_rows(r, nx, 0, lo + at);
                window5(xhi, nx, y, ny, r);
                min5_rows(r, nx, 1, hi + at);
            }
        }
        if (z >= NEAR_REACH) {
            const uint32_t zc = z - NEAR_REACH;
            for (y = 0; y < ny; y++) {
                const uint16_t *r[5];
                uint64_t *bits = c->pass.near + ((size_t)zc * ny + y) * c->scratch.row_words;
                int d;
                for (d = -NEAR_REACH; d <= NEAR_REACH; d++) {
                    int64_t j = (int64_t)zc + d;
                    j = j < 0 ? 0 : j > (int64_t)nz - 1 ? (int64_t)nz - 1 : j;
                    r[d + NEAR_REACH] = lo + ((size_t)j % ring) * slice + (size_t)y * nx;
                }
                min5_rows(r, nx, 0, zlo);
                for (d = 0; d < 5; d++)
                    r[d] = hi + (size_t)(r[d] - lo);
                min5_rows(r, nx, 1, zhi);
                for (x = 0; x < nx; x++)
                    if (c->pass.visible_before[zhi[x] + 1] > c->pass.visible_before[zlo[x]])
                        bits[x >> 6] |= (uint64_t)1 << (x & 63);
            }
        }
    }
done:
    ctx_free(ctx, cls);
    ctx_free(ctx, padded);
    ctx_free(ctx, xlo);
    ctx_free(ctx, xhi);
    ctx_free(ctx, lo);
    ctx_free(ctx, hi);
    ctx_free(ctx, zlo);
    ctx_free(ctx, zhi);
    return st;
}
