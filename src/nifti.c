/*
 * nifti.c - the NIfTI-1 header (neuroimaging): 348 bytes in the writer's
 * byte order, told apart by sizeof_hdr, which is 348 in the right one.
 * A single file (.nii, magic "n+1") holds the samples from vox_offset on;
 * .nii.gz is the same file gzipped. The fields read here:
 *
 *     offset  size  field
 *          0     4  int32   sizeof_hdr     348
 *         40    16  int16   dim[8]         dim[0] = axes used, 1..7;
 *                                          dim[4] a series' volumes,
 *                                          dim[5].. must be 1
 *         70     2  int16   datatype       2 uint8, 4 int16, 8 int32,
 *                                          16 float32, 64 float64,
 *                                          256 int8, 512 uint16, 768 uint32
 *         72     2  int16   bitpix         bits of the datatype
 *         76    32  float32 pixdim[8]      [1..3] voxel size, [4] the
 *                                          series' step
 *        108     4  float32 vox_offset     where the samples start
 *        112     4  float32 scl_slope      value = stored * slope + inter,
 *        116     4  float32 scl_inter      unless slope is 0 (or not finite)
 *        123     1  char    xyzt_units     bits 0x38: pixdim[4]'s unit
 *        252     2  int16   qform_code     > 0: the quaternion below holds
 *        254     2  int16   sform_code     > 0: srow_x/y/z hold
 *        256    12  float32 quatern_b/c/d  the qform's rotation
 *        268    12  float32 qoffset_x/y/z  the qform's origin
 *        280    48  float32 srow_x/y/z     the sform: rows of a 3x4 matrix
 *        344     4  char    magic          "n+1\0", or "ni1\0": a .hdr whose
 *                                          samples are in the .img beside it,
 *                                          from vox_offset (often 0)
 *
 * Where the voxels are (NIfTI-1's three methods, its world already RAS
 * millimetres): sform_code > 0 wins, and the sform is the matrix as it
 * stands; else qform_code > 0 gives a rotation R from the unit quaternion
 * (a, b, c, d), a = sqrt(1 - b^2 - c^2 - d^2), and
 *
 *     world = R * diag(pixdim[1], pixdim[2], qfac * pixdim[3]) * index + qoffset
 *
 * with qfac -1 when pixdim[0] is negative, else 1 (a left-handed index
 * grid, a rotation cannot flip); else only pixdim is known and the volume
 * has no orientation.
 *
 * Every float is checked to be finite before it is used, and vox_offset
 * to be a whole number, before any conversion to an integer.
 */
#include "header.h"
#include "orient.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NIFTI1_HEADER 348
#define NIFTI2_HEADER 540
#define NIFTI_MAX_OFFSET ((double)(1u << 30))
/* b^2 + c^2 + d^2 may pass 1 by float32 rounding when a is about 0 */
#define NIFTI_QUATERN_SLACK 1e-4
/* ... or fall short of 1 by as much: a half turn about a diagonal, (b, c,
   d) with components 1/sqrt(2), is a = 0, not a = sqrt(the rounding), a
   turn off by a few hundredths of a degree. The NIfTI reference library
   draws the line at the same place. */
#define NIFTI_HALF_TURN 1e-7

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

/* nifti1.h's names of the xform codes, for the source of a matrix */
static const char *xform_name(int code)
{
    switch (code) {
    case 1:
        return "scanner";
    case 2:
        return "aligned";
    case 3:
        return "Talairach";
    case 4:
        return "MNI 152";
    case 5:
        return "template";
    default:
        return NULL;
    }
}

static void name_source(header_info *h, const char *form, int code)
{
    const char *name = xform_name(code);
    if (name != NULL)
        snprintf(h->orientation_source, sizeof(h->orientation_source), "%s (code %d, %s)", form,
                 code, name);
    else
        snprintf(h->orientation_source, sizeof(h->orientation_source), "%s (code %d)", form,
                 code);
}

/* The sform: srow_x, srow_y, srow_z are the matrix's rows. */
static sw_status read_sform(sw_context *ctx, const nifti_reader *r, double m[3][4])
{
    unsigned row, col;
    for (row = 0; row < 3; row++)
        for (col = 0; col < 4; col++) {
            m[row][col] = rd_f32(r, 280 + 16 * (size_t)row + 4 * (size_t)col);
            if (!isfinite(m[row][col]))
                return ctx_fail(ctx, SW_ERR_FORMAT,
                                "NIfTI header: sform row %u (srow_%c) is not finite", row + 1,
                                "xyz"[row]);
        }
    return SW_OK;
}

/* The qform: the quaternion's rotation, the grid's handedness (qfac),
   the voxel's sizes (spacing, from pixdim) and qoffset. */
static sw_status read_qform(sw_context *ctx, const nifti_reader *r, const double spacing[3],
                            double m[3][4])
{
    double q[4], size[3], rot[3][3], norm2;
    unsigned i, row, col;
    for (i = 0; i < 3; i++) {
        q[i + 1] = rd_f32(r, 256 + 4 * (size_t)i);
        m[i][3] = rd_f32(r, 268 + 4 * (size_t)i);
        if (!isfinite(q[i + 1]))
            return ctx_fail(ctx, SW_ERR_FORMAT, "NIfTI header: qform quatern_%c is not finite",
                            "bcd"[i]);
        if (!isfinite(m[i][3]))
            return ctx_fail(ctx, SW_ERR_FORMAT, "NIfTI header: qform qoffset_%c is not finite",
                            "xyz"[i]);
        size[i] = spacing[i];
    }
    norm2 = q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    if (norm2 > 1.0 + NIFTI_QUATERN_SLACK)
        return ctx_fail(ctx, SW_ERR_FORMAT,
                        "NIfTI header: qform quaternion (b, c, d) = (%g, %g, %g) is longer "
                        "than 1, so it is no rotation",
                        q[1], q[2], q[3]);
    if (norm2 >= 1.0 - NIFTI_HALF_TURN) {
        /* a rotation by 180 degrees, (b, c, d) its axis */
        const double len = sqrt(norm2);
        q[0] = 0.0;
        for (i = 1; i < 4; i++)
            q[i] /= len;
    } else {
        q[0] = sqrt(1.0 - norm2);
    }
    rot[0][0] = q[0] * q[0] + q[1] * q[1] - q[2] * q[2] - q[3] * q[3];
    rot[0][1] = 2.0 * (q[1] * q[2] - q[0] * q[3]);
    rot[0][2] = 2.0 * (q[1] * q[3] + q[0] * q[2]);
    rot[1][0] = 2.0 * (q[1] * q[2] + q[0] * q[3]);
    rot[1][1] = q[0] * q[0] + q[2] * q[2] - q[1] * q[1] - q[3] * q[3];
    rot[1][2] = 2.0 * (q[2] * q[3] - q[0] * q[1]);
    rot[2][0] = 2.0 * (q[1] * q[3] - q[0] * q[2]);
    rot[2][1] = 2.0 * (q[2] * q[3] + q[0] * q[1]);
    rot[2][2] = q[0] * q[0] + q[3] * q[3] - q[1] * q[1] - q[2] * q[2];
    if (rd_f32(r, 76) < 0.0)
        size[2] = -size[2];
    for (row = 0; row < 3; row++)
        for (col = 0; col < 3; col++)
            m[row][col] = rot[row][col] * size[col];
    return SW_OK;
}

/* The matrix of the first method the header says holds (sform, then
   qform), checked, and the spacing taken from it; else no orientation. */
static sw_status read_geometry(sw_context *ctx, const nifti_reader *r, header_info *h)
{
    const int qcode = rd_i16(r, 252), scode = rd_i16(r, 254);
    sw_status st;
    if (scode > 0) {
        st = read_sform(ctx, r, h->desc.world_from_index);
        name_source(h, "sform", scode);
    } else if (qcode > 0) {
        st = read_qform(ctx, r, h->desc.spacing, h->desc.world_from_index);
        name_source(h, "qform", qcode);
    } else {
        return SW_OK;
    }
    if (st != SW_OK)
        return st;
    h->desc.oriented = 1;
    st = orient_check(ctx, &h->desc, scode > 0 ? "NIfTI header: sform" : "NIfTI header: qform");
    if (st != SW_OK)
        return st;
    orient_take_spacing(&h->desc);
    return SW_OK;
}

/* pixdim[4]'s unit, from xyzt_units' time bits (NIfTI-1: 8 s, 16 ms,
   24 us; 32 Hz, 40 ppm, 48 rad/s for spectra); "" when unknown. */
static const char *time_unit(const nifti_reader *r)
{
    switch (r->b[123] & 0x38) {
    case 8:
        return " s";
    case 16:
        return " ms";
    case 24:
        return " us";
    case 32:
        return " Hz";
    case 40:
        return " ppm";
    case 48:
        return " rad/s";
    default:
        return "";
    }
}

/* dim[]: three spatial dims, each 1..SW_MAX_DIM; dim[4] the volumes of a
   series (time points, or diffusion directions), each stored after the
   other; dim[5] (components of a vector voxel) and beyond must be 1.
   *ndim the number of dims the header uses. */
static sw_status read_dims(sw_context *ctx, const nifti_reader *r, header_info *h,
                           int *ndim_out)
{
    const int ndim = rd_i16(r, 40);
    int i;

    if (ndim < 1 || ndim > 7)
        return ctx_fail(ctx, SW_ERR_FORMAT, "NIfTI header: dim[0] is %d, not 1..7", ndim);
    for (i = 1; i <= 7; i++) {
        int d = i <= ndim ? rd_i16(r, 40 + 2 * (size_t)i) : 1;
        if (d < 1)
            return ctx_fail(ctx, SW_ERR_FORMAT, "NIfTI header: dim[%d] is %d, not >= 1", i, d);
        if (i <= 3) {
            if ((unsigned)d > SW_MAX_DIM)
                return ctx_fail(ctx, SW_ERR_LIMIT,
                                "NIfTI header: dim[%d] is %d, above the limit of "
                                "%u voxels per axis",
                                i, d, SW_MAX_DIM);
            h->desc.dims[i - 1] = (uint32_t)d;
        } else if (i == 4) {
            h->volumes = (uint32_t)d;
        } else if (d != 1) {
            return ctx_fail(ctx, SW_ERR_UNSUPPORTED,
                            "NIfTI header: dim[%d] is %d; %s are not supported (only "
                            "scalar voxels, in one volume or a series along dim[4])",
                            i, d,
                            i == 5 ? "voxels of several components (vectors, tensors, "
                                     "colours: dim[5])"
                                   : "dims beyond the fifth");
        }
    }
    if (h->volumes > 1) {
        const double step = rd_f32(r, 92);
        if (isfinite(step) && step > 0)
            snprintf(h->series_axis, sizeof(h->series_axis), "dim[4], step %.6g%s", step,
                     time_unit(r));
        else
            snprintf(h->series_axis, sizeof(h->series_axis), "dim[4]");
    }
    *ndim_out = ndim;
    return SW_OK;
}

sw_status nifti_parse_header(sw_context *ctx, const void *buf, size_t len, header_info *out)
{
    header_info h;
    nifti_reader r;
    uint32_t size_le;
    int ndim = 0, i, code, bitpix;
    double off, slope, inter;
    size_t k;
    int found = 0;
    sw_status st;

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

    if ((st = read_dims(ctx, &r, &h, &ndim)) != SW_OK)
        return st;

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

    if ((st = read_geometry(ctx, &r, &h)) != SW_OK)
        return st;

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
