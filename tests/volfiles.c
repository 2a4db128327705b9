/*
 * volfiles.c - see volfiles.h.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "testutil.h"
#include "volfiles.h"

/* A value of type t for voxel i, exactly representable in t. */
double vf_value_of(sw_scalar_type t, size_t i)
{
    double v = (double)(i * 37 % 101);
    int neg = i % 3 == 0 && (t == SW_INT8 || t == SW_INT16 || t == SW_INT32 ||
                             t == SW_FLOAT32 || t == SW_FLOAT64);
    if (t == SW_UINT16 || t == SW_INT16)
        v *= 300;
    if (t == SW_UINT32 || t == SW_INT32)
        v *= 1e6;
    if (t == SW_FLOAT32 || t == SW_FLOAT64)
        v = v * 0.25 + 0.5;
    return neg ? -v : v;
}

/* VF_NV samples of type t in byte order e at dst. */
size_t vf_put_samples(uint8_t *dst, sw_scalar_type t, sw_endian e)
{
    size_t n = sw_scalar_size(t), i;
    for (i = 0; i < VF_NV; i++)
        tu_put_sample(dst + i * n, t, e, vf_value_of(t, i));
    return VF_NV * n;
}

/* Compress with a gzip (gzip = 1) or zlib wrapper; malloc'ed. */
uint8_t *vf_pack(const void *data, size_t len, int gzip, size_t *out_len)
{
    z_stream zs;
    size_t cap = len + 256;
    uint8_t *out = malloc(cap);
    assert_non_null(out);
    memset(&zs, 0, sizeof(zs));
    assert_int_equal(deflateInit2(&zs, 6, Z_DEFLATED, gzip ? 31 : 15, 8, Z_DEFAULT_STRATEGY),
                     Z_OK);
    zs.next_in = (Bytef *)data;
    zs.avail_in = (uInt)len;
    zs.next_out = out;
    zs.avail_out = (uInt)cap;
    assert_int_equal(deflate(&zs, Z_FINISH), Z_STREAM_END);
    *out_len = cap - zs.avail_out;
    deflateEnd(&zs);
    return out;
}

/* Text followed by bytes, into dir/name. */
const char *vf_write_parts(const char *dir, const char *name, const char *text,
                           const void *data, size_t len)
{
    static char path[1024];
    size_t n = strlen(text);
    uint8_t *buf = malloc(n + len + 1);
    assert_non_null(buf);
    memcpy(buf, text, n);
    if (len > 0)
        memcpy(buf + n, data, len);
    snprintf(path, sizeof(path), "%s", tu_path(dir, name));
    assert_int_equal(tu_write_file(path, buf, n + len), 0);
    free(buf);
    return path;
}

/* Every sample equals the raw equivalent (value_of). */
void vf_check_samples(const sw_volume *v, sw_scalar_type t, double scale, double shift)
{
    sw_volume_desc d;
    uint32_t x, y, z;
    size_t i = 0;
    sw_volume_get_desc(v, &d);
    assert_int_equal(d.dims[0], VF_NX);
    assert_int_equal(d.dims[1], VF_NY);
    assert_int_equal(d.dims[2], VF_NZ);
    for (z = 0; z < VF_NZ; z++)
        for (y = 0; y < VF_NY; y++)
            for (x = 0; x < VF_NX; x++, i++) {
                double want = vf_value_of(t, i) * scale + shift;
                double got = sw_volume_sample(v, x, y, z);
                if (scale == 1 && shift == 0 ? got != want
                                             : fabs(got - want) > 1e-4 * (1 + fabs(want)))
                    fail_msg("%s voxel %zu: %g, want %g", sw_scalar_name(t), i, got, want);
            }
}

/* Open with default options and compare with the raw file of the same
   samples loaded by sw_volume_load: the raw loader is the reference. */
void vf_check_open(const char *dir, const char *path, sw_scalar_type t, sw_file_format format)
{
    sw_context *ctx;
    sw_volume *v = NULL, *raw = NULL;
    sw_file_info info;
    sw_volume_desc rd;
    uint8_t buf[VF_NV * 8];
    const char *raw_path;
    uint32_t x, y, z;

    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    if (sw_volume_open(ctx, path, NULL, &v, &info) != SW_OK)
        fail_msg("%s (%s): %s", path, sw_scalar_name(t), sw_context_error(ctx));
    assert_int_equal(info.format, format);
    vf_check_samples(v, t, 1, 0);

    raw_path =
        vf_write_parts(dir, "reference.raw", "", buf, vf_put_samples(buf, t, SW_LITTLE_ENDIAN));
    sw_volume_desc_init(&rd);
    rd.dims[0] = VF_NX;
    rd.dims[1] = VF_NY;
    rd.dims[2] = VF_NZ;
    rd.type = t;
    assert_int_equal(sw_volume_load(ctx, raw_path, &rd, &raw), SW_OK);
    for (z = 0; z < VF_NZ; z++)
        for (y = 0; y < VF_NY; y++)
            for (x = 0; x < VF_NX; x++)
                assert_true(sw_volume_sample(v, x, y, z) == sw_volume_sample(raw, x, y, z));
    sw_volume_destroy(raw);
    sw_volume_destroy(v);
    sw_context_destroy(ctx);
}

const char *const vf_nrrd_type[] = {"uchar", "signed char", "ushort", "short",
                                    "uint",  "int32_t",     "float",  "double"};
const char *const vf_meta_type[] = {"MET_UCHAR", "MET_CHAR", "MET_USHORT", "MET_SHORT",
                                    "MET_UINT",  "MET_INT",  "MET_FLOAT",  "MET_DOUBLE"};
const int vf_nifti_code[] = {2, 256, 512, 4, 768, 8, 16, 64};

size_t vf_nifti_header(uint8_t *h, int code, size_t bits, sw_endian e, float slope, float inter)
{
    int16_t dim[8] = {3, VF_NX, VF_NY, VF_NZ, 1, 1, 1, 1};
    float pixdim[8] = {1, 0.9f, 1.1f, 2.5f, 1, 1, 1, 1};
    float off = 352;
    int32_t size = 348;
    size_t i;
#define PUT(at, var) vf_put_swapped(h + (at), &(var), sizeof(var), e)
    memset(h, 0, 352);
    PUT(0, size);
    for (i = 0; i < 8; i++)
        PUT(40 + 2 * i, dim[i]);
    {
        int16_t c = (int16_t)code, b = (int16_t)bits;
        PUT(70, c);
        PUT(72, b);
    }
    for (i = 0; i < 8; i++)
        PUT(76 + 4 * i, pixdim[i]);
    PUT(108, off);
    PUT(112, slope);
    PUT(116, inter);
    memcpy(h + 344, "n+1\0", 4);
#undef PUT
    return 352;
}

void vf_put_swapped(uint8_t *dst, const void *src, size_t n, sw_endian e)
{
    const uint16_t probe = 1;
    uint8_t host_little, tmp[8];
    size_t i;
    memcpy(&host_little, &probe, 1);
    memcpy(tmp, src, n);
    for (i = 0; i < n; i++)
        dst[i] = (host_little != 0) == (e == SW_LITTLE_ENDIAN) ? tmp[i] : tmp[n - 1 - i];
}
