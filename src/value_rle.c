/*
 * value_rle.c - the data values' encoding along each axis (the format is
 * drawn in value_rle.h).
 *
 * The volume is quantised once into a dense copy of 16-bit codes (0 at
 * or below the floor), then each axis is encoded from it in two passes,
 * one counting spans and values, one filling them, so that every array
 * is allocated once at its size; on demand, an axis when a frame first
 * looks along it, the copy kept until all three are made. A voxel whose
 * code rounds to 0 lies within half a quantum of the floor and is left
 * out with the others.
 */
#include "value_rle.h"

#include <math.h>
#include <string.h>

#include "rle.h"
#include "volume.h"

#define VALUE_QMAX 65535.0

/* Zeros between two runs of a scanline shorter than this are stored:
   the noise above an MRI's background came in spans of a few voxels,
   and walking a span cost the projections more than spreading and
   reading this many codes. */
#define VALUE_GAP 8u

void value_rle_free(sw_context *ctx, value_rle *v)
{
    unsigned a;
    ctx_free(ctx, v->codes);
    for (a = 0; a < 3; a++) {
        ctx_free(ctx, v->axis[a].line);
        ctx_free(ctx, v->axis[a].first);
        ctx_free(ctx, v->axis[a].spans);
        ctx_free(ctx, v->axis[a].q);
    }
    memset(v, 0, sizeof(*v));
}

uint64_t value_rle_bytes(const value_rle *v)
{
    uint64_t n = 0;
    unsigned a;
    for (a = 0; a < 3; a++) {
        const value_axis *x = &v->axis[a];
        const uint64_t lines = (uint64_t)x->nj * x->nk;
        if (x->line != NULL)
            n += (2 * lines + 1) * sizeof(uint64_t) + x->nspans * sizeof(value_span) +
                 x->nvalues * sizeof(uint16_t);
    }
    if (v->codes != NULL)
        n += (uint64_t)v->dims[0] * v->dims[1] * v->dims[2] * sizeof(uint16_t);
    return n;
}

/* Where scanline (j, k) of the encoding along axis starts in the dense
   plane, and its step between columns. */
static void scanline_at(const uint32_t dims[3], unsigned axis, uint32_t j, uint32_t k,
                        size_t *start, size_t *step)
{
    const size_t stride[3] = {1, dims[0], (size_t)dims[0] * dims[1]};
    unsigned ai, aj, ak;
    rle_axes(axis, &ai, &aj, &ak);
    *start = j * stride[aj] + k * stride[ak];
    *step = stride[ai];
}

/* Count (fill == 0) or fill one axis from the dense codes. */
static void encode_pass(const uint16_t *codes, const uint32_t dims[3], unsigned axis,
                        value_axis *x, int fill)
{
    uint64_t ns = 0, nv = 0;
    uint32_t j, k, i;
    for (k = 0; k < x->nk; k++)
        for (j = 0; j < x->nj; j++) {
            const size_t line = (size_t)j + (size_t)x->nj * k;
            size_t start, step;
            scanline_at(dims, axis, j, k, &start, &step);
            if (fill) {
                x->line[line] = ns;
                x->first[line] = nv;
            }
            i = 0;
            while (i < x->ni) {
                uint32_t lo;
                while (i < x->ni && codes[start + i * step] == 0)
                    i++;
                if (i == x->ni)
                    break;
                lo = i;
                for (;;) {
                    uint32_t end = i, gap;
                    while (end < x->ni && codes[start + end * step] != 0)
                        end++;
                    /* a short gap is stored as codes of 0 (the floor): a
                       span costs its readers more than VALUE_GAP codes */
                    for (gap = end; gap < x->ni && gap < end + VALUE_GAP; gap++)
                        if (codes[start + gap * step] != 0)
                            break;
                    if (gap == x->ni || gap == end + VALUE_GAP)
                        gap = end;
                    for (; i < gap; i++) {
                        if (fill)
                            x->q[nv] = codes[start + i * step];
                        nv++;
                    }
                    if (gap == end)
                        break;
                }
                if (fill) {
                    x->spans[ns].lo = (uint16_t)lo;
                    x->spans[ns].hi = (uint16_t)i;
                }
                ns++;
            }
        }
    if (fill)
        x->line[(size_t)x->nj * x->nk] = ns;
    x->nspans = ns;
    x->nvalues = nv;
}

/* The codes of n samples of type t; inlined where t is a constant, so
   that the commonest types read without a switch a sample. */
SW_INLINE void quantise(const void *samples, size_t n, sw_scalar_type t, value_rle *out)
{
    size_t i;
    for (i = 0; i < n; i++) {
        const double q =
            floor((volume_sample_as(samples, i, t) - out->floor) / out->scale + 0.5);
        out->codes[i] = (uint16_t)(q <= 0.0 ? 0.0 : q >= VALUE_QMAX ? VALUE_QMAX : q);
    }
}

/* Encode one axis from the dense codes. */
static sw_status encode_axis(sw_context *ctx, value_rle *v, unsigned a)
{
    value_axis *x = &v->axis[a];
    unsigned ai, aj, ak;
    size_t lines;
    rle_axes(a, &ai, &aj, &ak);
    x->ni = v->dims[ai];
    x->nj = v->dims[aj];
    x->nk = v->dims[ak];
    lines = (size_t)x->nj * x->nk;
    encode_pass(v->codes, v->dims, a, x, 0);
    x->line = ctx_alloc_array(ctx, lines + 1, sizeof(uint64_t));
    x->first = ctx_alloc_array(ctx, lines, sizeof(uint64_t));
    /* a volume with nothing above the floor still gets its arrays */
    x->spans = ctx_alloc_array(ctx, x->nspans + 1, sizeof(value_span));
    x->q = ctx_alloc_array(ctx, x->nvalues + 1, sizeof(uint16_t));
    if (!x->line || !x->first || !x->spans || !x->q) {
        const size_t bytes = (size_t)(x->nspans * sizeof(value_span) + x->nvalues * 2);
        ctx_free(ctx, x->line);
        ctx_free(ctx, x->first);
        ctx_free(ctx, x->spans);
        ctx_free(ctx, x->q);
        memset(x, 0, sizeof(*x));
        return ctx_fail_nomem(ctx, "the values' encoding", bytes);
    }
    encode_pass(v->codes, v->dims, a, x, 1);
    return SW_OK;
}

sw_status value_rle_build(sw_context *ctx, const sw_volume *vol, double level, int on_demand,
                          value_rle *out)
{
    const size_t n = volume_voxels(vol);
    sw_status st;
    unsigned a;

    memset(out, 0, sizeof(*out));
    memcpy(out->dims, vol->desc.dims, sizeof(out->dims));
    out->floor = level;
    out->scale = vol->max > level ? (vol->max - level) / VALUE_QMAX : 0.0;
    out->codes = ctx_alloc_array(ctx, n, sizeof(uint16_t));
    if (out->codes == NULL)
        return ctx_fail_nomem(ctx, "the values' quantised copy", n * sizeof(uint16_t));
    if (out->scale > 0.0)
        switch (vol->desc.type) {
        case SW_UINT8:
            quantise(vol->samples, n, SW_UINT8, out);
            break;
        case SW_INT16:
            quantise(vol->samples, n, SW_INT16, out);
            break;
        case SW_UINT16:
            quantise(vol->samples, n, SW_UINT16, out);
            break;
        default:
            quantise(vol->samples, n, vol->desc.type, out);
            break;
        }
    else
        memset(out->codes, 0, n * sizeof(uint16_t));
    for (a = 0; a < 3 && !on_demand; a++)
        if ((st = value_rle_axis(ctx, out, a)) != SW_OK) {
            value_rle_free(ctx, out);
            return st;
        }
    return SW_OK;
}

sw_status value_rle_axis(sw_context *ctx, value_rle *v, unsigned axis)
{
    sw_status st;
    if (v->axis[axis].line != NULL)
        return SW_OK;
    if ((st = encode_axis(ctx, v, axis)) != SW_OK)
        return st;
    /* the codes are kept until every axis is made from them */
    if (v->axis[0].line != NULL && v->axis[1].line != NULL && v->axis[2].line != NULL) {
        ctx_free(ctx, v->codes);
        v->codes = NULL;
    }
    return SW_OK;
}

uint16_t value_rle_at(const value_axis *a, uint32_t i, uint32_t j, uint32_t k)
{
    const size_t line = (size_t)j + (size_t)a->nj * k;
    uint64_t s, at = a->first[line];
    for (s = a->line[line]; s < a->line[line + 1]; s++) {
        const value_span *sp = &a->spans[s];
        if (i < sp->lo)
            return 0;
        if (i < sp->hi)
            return a->q[at + (i - sp->lo)];
        at += sp->hi - sp->lo;
    }
    return 0;
}
