/*
 * nifti.c - the NIfTI-1 header (neuroimaging): 348 bytes in the writer's
 * byte order, told apart by sizeof_hdr, which is 348 in the right one.
 * A single file (.nii, magic "n+1") holds the samples from vox_offset on;
 * .nii.gz is the same file gzipped. The fields read here:
 *
 *     offset  size  field
 *          0     4  int32   sizeof_hdr     348
 *         40    16  int16   dim[8]         dim[0] = axes used, 1..7;
 *                                          axes 4.. must be 1
 *         70     2  int16   datatype       2 uint8, 4 int16, 8 int32,
 *                                          16 float32, 64 float64,
 *                                          256 int8, 512 uint16, 768 uint32
 *         72     2  int16   bitpix         bits of the datatype
 *         76    32  float32 pixdim[8]      [1..3] voxel size
 *        108     4  float32 vox_offset     where the samples start
 *        112     4  float32 scl_slope      value = stored * slope + inter,
 *        116     4  float32 scl_inter      unless slope is 0 (or not finite)
 *        344     4  char    magic          "n+1\0", or "ni1\0": a .hdr whose
 *                                          samples are in the .img beside it,
 *                                          from vox_offset (often 0)
 *
 * Every float is checked to be finite before it is used, and vox_offset
 * to be a whole number, before any conversion to an integer.
 */
#include "header.h"

#include <math.h>
#include <string.h>

#define NIFTI1_HEADER 348
#define NIFTI2_HEADER 540
#define NIFTI_MAX_OFFSET ((double)(1u << 30))

typedef struct nifti_reader {
    const uint8_t *b;
    int swap;
} nifti_reader;

static uint32_t rd_u32(const nifti_reader *r, size_t at)
{
    const uint8_t *p = r->b + at;
    if (r->swap)
        return (uint32_t)p[3] | (uint32_t)p[2] << 8 | (uint32_t)p[1] << 16 |
               (uint32_t)p[0] << 24;
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static uint32_t le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static int16_t rd_i16(const nifti_reader *r, size_t at)
{
    const uint8_t *p = r->b + at;
    uint16_t u = r->swap ? (uint16_t)(p[1] | p[0] << 8) : (uint16_t)(p[0] | p[1] << 8);
    int16_t v;
    memcpy(&v, &u, sizeof(v));
    return v;
}

static double rd_f32(const nifti_reader *r, size_t at)
{
    uint32_t u = rd_u32(r, at);
    float f;
    memcpy(&f, &u, sizeof(f));
    return f;
}

static const struct {
    int code;
    sw_scalar_type type;
} nifti_types[] = {
    {2, SW_UINT8},    {4, SW_INT16},  {8, SW_INT32},    {16, SW_FLOAT32},
    {64, SW_FLOAT64}, {256, SW_INT8}, {512, SW_UINT16}, {768, SW_UINT32},
};

sw_status nifti_parse_header(sw_context *ctx, const void *buf, size_t len, header_info *out)
{
    header_info h;
    nifti_reader r;
    uint32_t size_le;
    int ndim, i, code, bitpix;
    double off, slope, inter;
    size_t k;
    int found = 0;

    if (ctx == NULL)
        return SW_ERR_INVALID;
    if ((buf == NULL && len > 0) || out == NULL)
        return ctx_fail(ctx, SW_ERR_INVALID, "nifti_parse_header: NULL argument");
    if (len < NIFTI1_HEADER)
        return ctx_fail(ctx, SW_ERR_FORMAT,
                        "NIfTI header: %zu bytes, a NIfTI-1 header needs %d "
                        "(truncated?)",
                        len, NIFTI1_HEADER);
    r.b = buf;
    size_le = le32(r.b);
    if (size_le == NIFTI1_HEADER) {
        r.swap = 0;
    } else if (size_le == 0x5c010000u) {
        r.swap = 1;
    } else if (size_le == NIFTI2_HEADER || size_le == 0x1c020000u) {
        return ctx_fail(ctx, SW_ERR_UNSUPPORTED,
                        "NIfTI header: NIfTI-2 is not supported (only NIfTI-1)");
    } else {
        return ctx_fail(ctx, SW_ERR_FORMAT,
                        "NIfTI header: sizeof_hdr is %lu in either byte order, "
                        "not 348 (not a NIfTI-1 file)",
                        (unsigned long)size_le);
    }
    /* Host-independent: the reader assembles values from bytes, so a swap
       is relative to little endian, the byte order read by le32. */
    header_info_init(&h, SW_FORMAT_NIFTI);
    h.desc.endian = r.swap ? SW_BIG_ENDIAN : SW_LITTLE_ENDIAN;

    if (memcmp(r.b + 344, "ni1\0", 4) == 0)
        h.nifti_pair = 1;
    else if (memcmp(r.b + 344, "n+1\0", 4) != 0)
        return ctx_fail(ctx, SW_ERR_FORMAT,
                        "NIfTI header: magic is neither 'n+1' nor 'ni1' (not a "
                        "NIfTI-1 file; Analyze 7.5 headers are not read)");

    ndim = rd_i16(&r, 40);
    if (ndim < 1 || ndim > 7)
        return ctx_fail(ctx, SW_ERR_FORMAT, "NIfTI header: dim[0] is %d, not 1..7", ndim);
    for (i = 1; i <= 7; i++) {
        int d = i <= ndim ? rd_i16(&r, 40 + 2 * (size_t)i) : 1;
        if (d < 1)
            return ctx_fail(ctx, SW_ERR_FORMAT, "NIfTI header: dim[%d] is %d, not >= 1", i, d);
        if (i <= 3) {
            if ((unsigned)d > SW_MAX_DIM)
                return ctx_fail(ctx, SW_ERR_LIMIT,
                                "NIfTI header: dim[%d] is %d, above the limit of "
                                "%u voxels per axis",
                                i, d, SW_MAX_DIM);
            h.desc.dims[i - 1] = (uint32_t)d;
        } else if (d != 1) {
            return ctx_fail(ctx, SW_ERR_UNSUPPORTED,
                            "NIfTI header: dim[%d] is %d; only 3-D volumes (one "
                            "time point, one component) are supported",
                            i, d);
        }
    }

    code = rd_i16(&r, 70);
    for (k = 0; k < sizeof(nifti_types) / sizeof(nifti_types[0]); k++) {
        if (nifti_types[k].code == code) {
            h.desc.type = nifti_types[k].type;
            found = 1;
        }
    }
    if (!found)
        return ctx_fail(ctx, SW_ERR_UNSUPPORTED,
                        "NIfTI header: datatype %d is not supported (2, 4, 8, "
                        "16, 64, 256, 512 and 768 are)",
                        code);
    bitpix = rd_i16(&r, 72);
    if ((size_t)bitpix != 8 * sw_scalar_size(h.desc.type))
        return ctx_fail(ctx, SW_ERR_FORMAT,
                        "NIfTI header: bitpix %d does not match datatype %d (%s)", bitpix, code,
                        sw_scalar_name(h.desc.type));

    for (i = 1; i <= 3; i++) {
        double s = rd_f32(&r, 76 + 4 * (size_t)i);
        if (i > ndim)
            continue;
        if (!isfinite(s))
            return ctx_fail(ctx, SW_ERR_FORMAT, "NIfTI header: pixdim[%d] is not finite", i);
        /* 0 means unknown: keep 1. */
        if (s != 0)
            h.desc.spacing[i - 1] = fabs(s);
    }

    /* a single file's samples follow the header; a pair's .img is all
       samples from vox_offset on */
    off = rd_f32(&r, 108);
    if (!isfinite(off) || off < (h.nifti_pair ? 0 : NIFTI1_HEADER) || off > NIFTI_MAX_OFFSET ||
        floor(off) != off)
        return ctx_fail(ctx, SW_ERR_FORMAT,
                        "NIfTI header: vox_offset %g is not a whole number in "
                        "%d..%.0f",
                        off, h.nifti_pair ? 0 : NIFTI1_HEADER, NIFTI_MAX_OFFSET);
    h.byte_skip = (uint64_t)off;

    slope = rd_f32(&r, 112);
    inter = rd_f32(&r, 116);
    if (isfinite(slope) && slope != 0) {
        if (!isfinite(inter))
            return ctx_fail(ctx, SW_ERR_FORMAT, "NIfTI header: scl_inter is not finite");
        h.scale = slope;
        h.shift = inter;
    }
    *out = h;
    return SW_OK;
}
