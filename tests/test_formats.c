/*
 * test_formats.c - volume files with headers (NRRD, MetaImage, NIfTI-1),
 * the raw naming convention and gzip: every format and type loads the
 * same samples as the raw equivalent, and every crafted bad file gives a
 * clear error that names the file, before any large allocation.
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

#include "header.h"
#include "testutil.h"

#define NX 4
#define NY 3
#define NZ 2
#define NV (NX * NY * NZ)

static int setup(void **state)
{
    *state = (void *)tu_tmpdir();
    return 0;
}

static int teardown(void **state)
{
    tu_rmtree(*state);
    return 0;
}

/* ---- making files ----------------------------------------------------- */

/* A value of type t for voxel i, exactly representable in t. */
static double value_of(sw_scalar_type t, size_t i)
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

/* NV samples of type t in byte order e at dst. */
static size_t put_samples(uint8_t *dst, sw_scalar_type t, sw_endian e)
{
    size_t n = sw_scalar_size(t), i;
    for (i = 0; i < NV; i++)
        tu_put_sample(dst + i * n, t, e, value_of(t, i));
    return NV * n;
}

/* Compress with a gzip (gzip = 1) or zlib wrapper; malloc'ed. */
static uint8_t *pack(const void *data, size_t len, int gzip, size_t *out_len)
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
static const char *write_parts(const char *dir, const char *name, const char *text,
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
static void check_samples(const sw_volume *v, sw_scalar_type t, double scale, double shift)
{
    sw_volume_desc d;
    uint32_t x, y, z;
    size_t i = 0;
    sw_volume_get_desc(v, &d);
    assert_int_equal(d.dims[0], NX);
    assert_int_equal(d.dims[1], NY);
    assert_int_equal(d.dims[2], NZ);
    for (z = 0; z < NZ; z++)
        for (y = 0; y < NY; y++)
            for (x = 0; x < NX; x++, i++) {
                double want = value_of(t, i) * scale + shift;
                double got = sw_volume_sample(v, x, y, z);
                if (scale == 1 && shift == 0 ? got != want
                                             : fabs(got - want) > 1e-4 * (1 + fabs(want)))
                    fail_msg("%s voxel %zu: %g, want %g", sw_scalar_name(t), i, got, want);
            }
}

/* Open with default options and compare with the raw file of the same
   samples loaded by sw_volume_load: the raw loader is the reference. */
static void check_open(const char *dir, const char *path, sw_scalar_type t,
                       sw_file_format format)
{
    sw_context *ctx;
    sw_volume *v = NULL, *raw = NULL;
    sw_file_info info;
    sw_volume_desc rd;
    uint8_t buf[NV * 8];
    const char *raw_path;
    uint32_t x, y, z;

    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    if (sw_volume_open(ctx, path, NULL, &v, &info) != SW_OK)
        fail_msg("%s (%s): %s", path, sw_scalar_name(t), sw_context_error(ctx));
    assert_int_equal(info.format, format);
    check_samples(v, t, 1, 0);

    raw_path =
        write_parts(dir, "reference.raw", "", buf, put_samples(buf, t, SW_LITTLE_ENDIAN));
    sw_volume_desc_init(&rd);
    rd.dims[0] = NX;
    rd.dims[1] = NY;
    rd.dims[2] = NZ;
    rd.type = t;
    assert_int_equal(sw_volume_load(ctx, raw_path, &rd, &raw), SW_OK);
    for (z = 0; z < NZ; z++)
        for (y = 0; y < NY; y++)
            for (x = 0; x < NX; x++)
                assert_true(sw_volume_sample(v, x, y, z) == sw_volume_sample(raw, x, y, z));
    sw_volume_destroy(raw);
    sw_volume_destroy(v);
    sw_context_destroy(ctx);
}

static const char *const nrrd_type[] = {"uchar", "signed char", "ushort", "short",
                                        "uint",  "int32_t",     "float",  "double"};
static const char *const meta_type[] = {"MET_UCHAR", "MET_CHAR", "MET_USHORT", "MET_SHORT",
                                        "MET_UINT",  "MET_INT",  "MET_FLOAT",  "MET_DOUBLE"};
static const int nifti_code[] = {2, 256, 512, 4, 768, 8, 16, 64};

/* ---- good files ------------------------------------------------------- */

static void test_nrrd_every_type(void **state)
{
    const char *dir = *state;
    uint8_t data[NV * 8], *gz;
    char hdr[512];
    size_t n, glen;
    int t, e, enc;

    for (t = SW_UINT8; t <= SW_FLOAT64; t++)
        for (e = 0; e < 2; e++)
            for (enc = 0; enc < 2; enc++) {
                const char *path;
                n = put_samples(data, (sw_scalar_type)t, (sw_endian)e);
                snprintf(hdr, sizeof(hdr),
                         "NRRD0004\n# made by test_formats\ntype: %s\n"
                         "dimension: 3\nsizes: %d %d %d\nspacings: 1 1 2.5\n"
                         "encoding: %s\nendian: %s\nkinds: domain domain domain\n"
                         "content:=a key:=value pair\n\n",
                         nrrd_type[t], NX, NY, NZ, enc ? "gzip" : "raw", e ? "big" : "little");
                if (enc) {
                    gz = pack(data, n, 1, &glen);
                    path = write_parts(dir, "v.nrrd", hdr, gz, glen);
                    free(gz);
                } else {
                    path = write_parts(dir, "v.nrrd", hdr, data, n);
                }
                check_open(dir, path, (sw_scalar_type)t, SW_FORMAT_NRRD);
            }
}

static void test_nrrd_detached(void **state)
{
    const char *dir = *state;
    uint8_t data[NV * 8 + 64], *gz;
    sw_context *ctx;
    sw_volume *v;
    sw_volume_desc d;
    size_t n, glen;
    char sub[1024];

    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    snprintf(sub, sizeof(sub), "%s/data", dir);
    {
        char cmd[1200];
        snprintf(cmd, sizeof(cmd), "mkdir -p '%s'", sub);
        assert_int_equal(system(cmd), 0);
    }
    /* line skip 2, byte skip 5, then the samples, in data/ */
    n = put_samples(data, SW_INT16, SW_BIG_ENDIAN);
    write_parts(dir, "data/ct.raw", "one\ntwo\nABCDE", data, n);
    write_parts(dir, "ct.nhdr",
                "NRRD0005\ntype: int16\ndimension: 3\nsizes: 4 3 2\n"
                "space: right-anterior-superior\n"
                "space directions: (0.5,0,0) (0, 2, 0) (0,0,-3)\n"
                "encoding: raw\nendian: big\nline skip: 2\nbyte skip: 5\n"
                "data file: data/ct.raw\n",
                NULL, 0);
    v = NULL;
    if (sw_volume_open(ctx, tu_path(dir, "ct.nhdr"), NULL, &v, NULL) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    check_samples(v, SW_INT16, 1, 0);
    sw_volume_get_desc(v, &d);
    assert_true(d.spacing[0] == 0.5 && d.spacing[1] == 2 && d.spacing[2] == 3);
    sw_volume_destroy(v);

    /* byte skip -1: the samples are the last bytes */
    memset(data, 'x', 40);
    n = put_samples(data + 40, SW_FLOAT32, SW_LITTLE_ENDIAN);
    write_parts(dir, "tail.raw", "", data, 40 + n);
    write_parts(dir, "tail.nhdr",
                "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\n"
                "encoding: raw\nendian: little\nbyte skip: -1\n"
                "data file: ./tail.raw\n",
                NULL, 0);
    v = NULL;
    if (sw_volume_open(ctx, tu_path(dir, "tail.nhdr"), NULL, &v, NULL) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    check_samples(v, SW_FLOAT32, 1, 0);
    sw_volume_destroy(v);

    /* gzip with a byte skip inside the decompressed data */
    memset(data, 'y', 7);
    n = put_samples(data + 7, SW_UINT16, SW_LITTLE_ENDIAN);
    gz = pack(data, n + 7, 1, &glen);
    write_parts(dir, "data/u.raw.gz", "", gz, glen);
    free(gz);
    write_parts(dir, "u.nhdr",
                "NRRD0004\ntype: unsigned short\ndimension: 3\nsizes: 4 3 2\n"
                "encoding: gz\nendian: little\nbyte skip: 7\n"
                "datafile: data/u.raw.gz\n",
                NULL, 0);
    v = NULL;
    if (sw_volume_open(ctx, tu_path(dir, "u.nhdr"), NULL, &v, NULL) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    check_samples(v, SW_UINT16, 1, 0);
    sw_volume_destroy(v);
    sw_context_destroy(ctx);
}

static void test_metaimage_every_type(void **state)
{
    const char *dir = *state;
    uint8_t data[NV * 8], *z;
    char hdr[512];
    size_t n, zlen;
    int t, e, c;

    for (t = SW_UINT8; t <= SW_FLOAT64; t++)
        for (e = 0; e < 2; e++)
            for (c = 0; c < 2; c++) {
                const char *path;
                n = put_samples(data, (sw_scalar_type)t, (sw_endian)e);
                snprintf(hdr, sizeof(hdr),
                         "ObjectType = Image\nNDims = 3\nBinaryData = True\n"
                         "%s = %s\nCompressedData = %s\n"
                         "TransformMatrix = 1 0 0 0 1 0 0 0 1\n"
                         "DimSize = %d %d %d\nElementSpacing = 1 1 2.5\n"
                         "ElementType = %s\nElementDataFile = LOCAL\n",
                         e ? "BinaryDataByteOrderMSB" : "ElementByteOrderMSB",
                         e ? "True" : "False", c ? "True" : "False", NX, NY, NZ, meta_type[t]);
                if (c) {
                    z = pack(data, n, 0, &zlen);
                    path = write_parts(dir, "v.mha", hdr, z, zlen);
                    free(z);
                } else {
                    path = write_parts(dir, "v.mha", hdr, data, n);
                }
                check_open(dir, path, (sw_scalar_type)t, SW_FORMAT_METAIMAGE);
            }
}

static void test_metaimage_detached(void **state)
{
    const char *dir = *state;
    uint8_t data[NV * 8 + 100];
    size_t n;

    /* HeaderSize 100 */
    memset(data, 0, 100);
    n = put_samples(data + 100, SW_INT32, SW_BIG_ENDIAN);
    write_parts(dir, "v.dat", "", data, 100 + n);
    write_parts(dir, "v.mhd",
                "NDims = 3\nDimSize = 4 3 2\nElementType = MET_INT\n"
                "ElementByteOrderMSB = True\nHeaderSize = 100\n"
                "ElementDataFile = v.dat\n",
                NULL, 0);
    check_open(dir, tu_path(dir, "v.mhd"), SW_INT32, SW_FORMAT_METAIMAGE);
    /* HeaderSize -1: the last bytes */
    write_parts(dir, "w.mhd",
                "NDims = 3\nDimSize = 4 3 2\nElementType = MET_INT\n"
                "BinaryDataByteOrderMSB = True\nHeaderSize = -1\n"
                "ElementDataFile = v.dat\n",
                NULL, 0);
    check_open(dir, tu_path(dir, "w.mhd"), SW_INT32, SW_FORMAT_METAIMAGE);
}

static void put_swapped(uint8_t *dst, const void *src, size_t n, sw_endian e);

/* A NIfTI-1 header for NX x NY x NZ samples of code, in byte order e. */
static size_t nifti_header(uint8_t *h, int code, size_t bits, sw_endian e, float slope,
                           float inter)
{
    int16_t dim[8] = {3, NX, NY, NZ, 1, 1, 1, 1};
    float pixdim[8] = {1, 0.9f, 1.1f, 2.5f, 1, 1, 1, 1};
    float off = 352;
    int32_t size = 348;
    size_t i;
#define PUT(at, var) put_swapped(h + (at), &(var), sizeof(var), e)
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

static void put_swapped(uint8_t *dst, const void *src, size_t n, sw_endian e)
{
    const uint16_t probe = 1;
    uint8_t host_little, tmp[8];
    size_t i;
    memcpy(&host_little, &probe, 1);
    memcpy(tmp, src, n);
    for (i = 0; i < n; i++)
        dst[i] = (host_little != 0) == (e == SW_LITTLE_ENDIAN) ? tmp[i] : tmp[n - 1 - i];
}

static void test_nifti_every_type(void **state)
{
    const char *dir = *state;
    uint8_t file[352 + NV * 8], *gz;
    size_t n, glen;
    int t, e, g;

    for (t = SW_UINT8; t <= SW_FLOAT64; t++)
        for (e = 0; e < 2; e++)
            for (g = 0; g < 2; g++) {
                const char *path;
                size_t ts = sw_scalar_size((sw_scalar_type)t);
                nifti_header(file, nifti_code[t], ts * 8, (sw_endian)e, 0, 0);
                n = 352 + put_samples(file + 352, (sw_scalar_type)t, (sw_endian)e);
                if (g) {
                    gz = pack(file, n, 1, &glen);
                    path = write_parts(dir, "v.nii.gz", "", gz, glen);
                    free(gz);
                } else {
                    path = write_parts(dir, "v.nii", "", file, n);
                }
                check_open(dir, path, (sw_scalar_type)t, SW_FORMAT_NIFTI);
            }
}

static void test_nifti_pair(void **state)
{
    /* A .hdr ("ni1") with its samples in the .img of the same name, from
       vox_offset on: every type, both byte orders, the .img plain or
       gzipped (.img.gz), the .hdr itself gzipped once; the header must
       name the .img in data_file and the samples match */
    const char *dir = *state;
    uint8_t head[352], img[16 + NV * 8], *gz;
    size_t n, glen;
    int t, e, g;

    for (t = SW_UINT8; t <= SW_FLOAT64; t++)
        for (e = 0; e < 2; e++)
            for (g = 0; g < 3; g++) {
                const size_t ts = sw_scalar_size((sw_scalar_type)t);
                const float off = g == 1 ? 16.0f : 0.0f; /* bytes before the samples */
                sw_context *ctx;
                sw_volume *v = NULL;
                sw_file_info info;
                header_info hi;
                char hdr_name[32];
                nifti_header(head, nifti_code[t], ts * 8, (sw_endian)e, 0, 0);
                memcpy(head + 344, "ni1\0", 4);
                put_swapped(head + 108, &off, sizeof(off), (sw_endian)e);
                memset(img, 0x5a, (size_t)off);
                n = (size_t)off +
                    put_samples(img + (size_t)off, (sw_scalar_type)t, (sw_endian)e);
                /* a fresh name each time: no .img of an earlier case beside */
                snprintf(hdr_name, sizeof(hdr_name), "p%d%d%d.hdr%s", t, e, g,
                         g == 2 ? ".gz" : "");
                if (g == 2) {
                    uint8_t *hz = pack(head, sizeof(head), 1, &glen);
                    write_parts(dir, hdr_name, "", hz, glen);
                    free(hz);
                } else {
                    write_parts(dir, hdr_name, "", head, sizeof(head));
                }
                {
                    char img_name[32];
                    snprintf(img_name, sizeof(img_name), "p%d%d%d.img%s", t, e, g,
                             g == 1 ? ".gz" : "");
                    if (g == 1) {
                        gz = pack(img, n, 1, &glen);
                        write_parts(dir, img_name, "", gz, glen);
                        free(gz);
                    } else {
                        write_parts(dir, img_name, "", img, n);
                    }
                    check_open(dir, tu_path(dir, hdr_name), (sw_scalar_type)t, SW_FORMAT_NIFTI);
                    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
                    if (sw_volume_open(ctx, tu_path(dir, hdr_name), NULL, &v, &info) != SW_OK)
                        fail_msg("%s", sw_context_error(ctx));
                    assert_int_equal(nifti_parse_header(ctx, head, sizeof(head), &hi), SW_OK);
                    assert_true(hi.nifti_pair);
                    assert_string_equal(info.data_file, img_name);
                    assert_int_equal(info.encoding,
                                     g == 1 ? SW_ENCODING_GZIP : SW_ENCODING_RAW);
                    sw_volume_destroy(v);
                    sw_context_destroy(ctx);
                }
            }
}

static void test_nifti_scaling_and_spacing(void **state)
{
    const char *dir = *state;
    uint8_t file[352 + NV * 8];
    sw_context *ctx;
    sw_volume *v = NULL;
    sw_file_info info;
    sw_volume_desc d;
    size_t n;
    double lo, hi;

    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    nifti_header(file, 4, 16, SW_BIG_ENDIAN, 0.5f, -1024.0f);
    n = 352 + put_samples(file + 352, SW_INT16, SW_BIG_ENDIAN);
    write_parts(dir, "ct.nii", "", file, n);
    if (sw_volume_open(ctx, tu_path(dir, "ct.nii"), NULL, &v, &info) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    check_samples(v, SW_INT16, 0.5, -1024);
    assert_true(info.scale == 0.5 && info.shift == -1024);
    sw_volume_get_desc(v, &d);
    assert_int_equal(d.type, SW_FLOAT32); /* values in data units */
    assert_true(fabs(d.spacing[0] - 0.9) < 1e-6 && fabs(d.spacing[2] - 2.5) < 1e-6);
    sw_volume_range(v, &lo, &hi);
    assert_true(lo < -1024 && hi > -1024);
    sw_volume_destroy(v);
    sw_context_destroy(ctx);
}

static void test_raw_name_convention(void **state)
{
    static const struct {
        const char *name;
        sw_status st;
        uint32_t x, y, z;
        sw_scalar_type t;
    } cases[] = {
        {"skull_256x256x256_uint8.raw", SW_OK, 256, 256, 256, SW_UINT8},
        {"/data/mri_woman_256x256x109_uint16.raw", SW_OK, 256, 256, 109, SW_UINT16},
        {"a_1x2x3_float64.raw", SW_OK, 1, 2, 3, SW_FLOAT64},
        {"noname.raw", SW_ERR_FORMAT, 0, 0, 0, SW_UINT8},
        {"_4x4x4_uint8.raw", SW_ERR_FORMAT, 0, 0, 0, SW_UINT8},
        {"v_4x4_uint8.raw", SW_ERR_FORMAT, 0, 0, 0, SW_UINT8},
        {"v_4x4x4x4_uint8.raw", SW_ERR_FORMAT, 0, 0, 0, SW_UINT8},
        {"v_4x+4x4_uint8.raw", SW_ERR_FORMAT, 0, 0, 0, SW_UINT8},
        {"v_4x0x4_uint8.raw", SW_ERR_FORMAT, 0, 0, 0, SW_UINT8},
        {"v_4x4x4_uint12.raw", SW_ERR_FORMAT, 0, 0, 0, SW_UINT8},
        {"v_4x4x4_uint8.dat", SW_ERR_FORMAT, 0, 0, 0, SW_UINT8},
        {"v_4x99999x4_uint8.raw", SW_ERR_LIMIT, 0, 0, 0, SW_UINT8},
        {"v_4x99999999999999999999999x4_uint8.raw", SW_ERR_FORMAT, 0, 0, 0, SW_UINT8},
    };
    const char *dir = *state;
    sw_context *ctx;
    sw_volume *v = NULL;
    uint8_t data[NV * 8];
    size_t i, n;

    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
        sw_volume_desc d;
        sw_status st;
        sw_volume_desc_init(&d);
        st = rawname_parse(ctx, cases[i].name, &d);
        if (st != cases[i].st)
            fail_msg("%s: status %d, want %d (%s)", cases[i].name, st, cases[i].st,
                     sw_context_error(ctx));
        if (st == SW_OK) {
            assert_int_equal(d.dims[0], cases[i].x);
            assert_int_equal(d.dims[1], cases[i].y);
            assert_int_equal(d.dims[2], cases[i].z);
            assert_int_equal(d.type, cases[i].t);
        } else {
            assert_non_null(strstr(sw_context_error(ctx), cases[i].name));
        }
    }
    n = put_samples(data, SW_INT16, SW_LITTLE_ENDIAN);
    write_parts(dir, "head_4x3x2_int16.raw", "", data, n);
    if (sw_volume_open(ctx, tu_path(dir, "head_4x3x2_int16.raw"), NULL, &v, NULL) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    check_samples(v, SW_INT16, 1, 0);
    sw_volume_destroy(v);
    sw_context_destroy(ctx);
}

static void test_histogram(void **state)
{
    sw_context *ctx;
    sw_volume *v;
    sw_volume_desc d;
    uint8_t s[10] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
    uint64_t c[3];
    (void)state;
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    sw_volume_desc_init(&d);
    d.dims[0] = 10;
    d.dims[1] = 1;
    d.dims[2] = 1;
    assert_int_equal(sw_volume_create(ctx, &d, s, &v), SW_OK);
    sw_volume_histogram(v, 0, 9, c, 3); /* [0,3) [3,6) [6,9] */
    assert_int_equal(c[0], 3);
    assert_int_equal(c[1], 3);
    assert_int_equal(c[2], 4);
    sw_volume_histogram(v, 2, 4, c, 1);
    assert_int_equal(c[0], 3);
    sw_volume_histogram(v, 5, 5, c, 2);
    assert_int_equal(c[0], 1);
    assert_int_equal(c[1], 0);
    sw_volume_destroy(v);
    sw_context_destroy(ctx);
}

static void test_data_path_rules(void **state)
{
    const char *dir = *state;
    char text[2048], sub[1024], cmd[1200];
    uint8_t data[NV];
    sw_context *ctx;
    sw_volume *v = NULL;
    sw_open_options o;
    const char *base = strrchr(dir, '/') + 1;

    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    snprintf(sub, sizeof(sub), "%s/hdr", dir);
    snprintf(cmd, sizeof(cmd), "mkdir -p '%s'", sub);
    assert_int_equal(system(cmd), 0);
    memset(data, 7, sizeof(data));
    write_parts(dir, "x.raw", "", data, sizeof(data));
    /* ../x.raw climbs out of hdr/: refused, then allowed */
    write_parts(dir, "hdr/up.nhdr",
                "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 3 2\n"
                "encoding: raw\ndata file: ../x.raw\n",
                NULL, 0);
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "hdr/up.nhdr"), NULL, &v, NULL),
                     SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "--allow-any-data-path"));
    assert_non_null(strstr(sw_context_error(ctx), "up.nhdr"));
    sw_open_options_init(&o);
    o.allow_any_data_path = 1;
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "hdr/up.nhdr"), &o, &v, NULL), SW_OK);
    sw_volume_destroy(v);
    /* an absolute name, likewise */
    snprintf(text, sizeof(text),
             "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\n"
             "ElementType = MET_UCHAR\nElementDataFile = %s/x.raw\n",
             dir);
    write_parts(dir, "hdr/abs.mhd", text, NULL, 0);
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "hdr/abs.mhd"), NULL, &v, NULL),
                     SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "absolute"));
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "hdr/abs.mhd"), &o, &v, NULL), SW_OK);
    sw_volume_destroy(v);
    /* "../self/x.raw" also climbs; a name that merely starts with dots
       does not */
    snprintf(text, sizeof(text),
             "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 3 2\n"
             "encoding: raw\ndata file: ../%s/x.raw\n",
             base);
    write_parts(dir, "y.nhdr", text, NULL, 0);
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "y.nhdr"), NULL, &v, NULL),
                     SW_ERR_FORMAT);
    write_parts(dir, "..x.raw", "", data, sizeof(data));
    write_parts(dir, "z.nhdr",
                "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 3 2\n"
                "encoding: raw\ndata file: ..x.raw\n",
                NULL, 0);
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "z.nhdr"), NULL, &v, NULL), SW_OK);
    sw_volume_destroy(v);
    /* a header format with a raw description: the header decides */
    sw_open_options_init(&o);
    o.raw.dims[0] = o.raw.dims[1] = o.raw.dims[2] = 2;
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "z.nhdr"), &o, &v, NULL), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "NRRD"));
    sw_context_destroy(ctx);
}

/* The library allocates nothing large for a header that lies: a volume
   of 2^44 bytes described by a tiny file fails on its size alone. */
static void test_no_allocation_before_size_check(void **state)
{
    const char *dir = *state;
    tu_counter c;
    sw_allocator a;
    sw_context *ctx;
    sw_volume *v = NULL;
    sw_open_options o;
    uint8_t *gz, zeros[64] = {0};
    size_t glen;

    memset(&c, 0, sizeof(c));
    a = tu_counting_allocator(&c);
    assert_int_equal(sw_context_create(&a, &ctx), SW_OK);
    sw_open_options_init(&o);
    o.max_voxels = UINT64_MAX;
    write_parts(dir, "big.nrrd",
                "NRRD0004\ntype: uint16\ndimension: 3\nsizes: 32767 32767 16384\n"
                "encoding: raw\nendian: little\n\n",
                zeros, sizeof(zeros));
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "big.nrrd"), &o, &v, NULL),
                     SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "too short"));
    gz = pack(zeros, sizeof(zeros), 1, &glen);
    write_parts(dir, "big.nhdr",
                "NRRD0004\ntype: uint16\ndimension: 3\nsizes: 32767 32767 16384\n"
                "encoding: gzip\nendian: little\ndata file: big.raw.gz\n",
                NULL, 0);
    write_parts(dir, "big.raw.gz", "", gz, glen);
    free(gz);
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "big.nhdr"), &o, &v, NULL),
                     SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "cannot hold"));
    assert_non_null(strstr(sw_context_error(ctx), "big.raw.gz"));
    /* the header buffers only: a few small allocations, all returned */
    assert_true(c.allocs - c.releases == 1); /* the context itself */
    assert_true(c.allocs < 20);
    sw_context_destroy(ctx);
    assert_int_equal(c.allocs, c.releases);
}

/* Every allocation failure during an open is a clean SW_ERR_NOMEM. */
static void test_open_allocation_failures(void **state)
{
    const char *dir = *state;
    uint8_t data[352 + NV * 8], *gz;
    size_t n, glen;
    long k;

    nifti_header(data, 4, 16, SW_LITTLE_ENDIAN, 2.0f, 1.0f);
    n = 352 + put_samples(data + 352, SW_INT16, SW_LITTLE_ENDIAN);
    gz = pack(data, n, 1, &glen);
    write_parts(dir, "a.nii.gz", "", gz, glen);
    free(gz);
    for (k = 1; k < 40; k++) {
        tu_counter c;
        sw_allocator a;
        sw_context *ctx;
        sw_volume *v = NULL;
        sw_status st;
        memset(&c, 0, sizeof(c));
        c.fail_at = k + 1; /* the context is the first allocation */
        a = tu_counting_allocator(&c);
        assert_int_equal(sw_context_create(&a, &ctx), SW_OK);
        st = sw_volume_open(ctx, tu_path(dir, "a.nii.gz"), NULL, &v, NULL);
        if (st == SW_OK) {
            check_samples(v, SW_INT16, 2, 1);
            sw_volume_destroy(v);
            sw_context_destroy(ctx);
            assert_int_equal(c.allocs, c.releases);
            break;
        }
        if (st != SW_ERR_NOMEM)
            fail_msg("allocation %ld failing: status %d, %s", k + 1, st, sw_context_error(ctx));
        sw_context_destroy(ctx);
        assert_int_equal(c.allocs, c.releases);
    }
    assert_true(k < 40);
}

/* ---- bad files: one test each ----------------------------------------- */

typedef struct patch {
    int at;
    char kind; /* 'h' int16, 'i' int32, 'f' float, 'm' 4 magic bytes, 0 none */
    double v;
    const char *m;
} patch;

typedef struct bad_case {
    const char *name;
    const char *file; /* what is opened                              */
    const char *text; /* header text (text formats)                  */
    int nifti;        /* a valid uint8 NIfTI header instead, patched  */
    patch p[2];       /* p[0].at < 0: the header is cut by -at bytes  */
    long raw;         /* bytes after the header...                   */
    int fill;         /* ...of this value (0 by default)             */
    long gz;          /* > 0: then a gzip (or zlib) stream of gz zeros */
    int zlib, whole;  /* zlib wrapper; compress the whole file       */
    int cut;          /* bytes cut off the end of the stream         */
    const char *tail; /* then these bytes                            */
    const char *aux;  /* a second file...                            */
    long aux_bytes;   /* ...of this many bytes                       */
    uint64_t max_voxels;
    sw_status want;
    const char *msg;   /* part of the message                         */
    const char *names; /* the file the message must name (default file) */
} bad_case;

#define NRRD_U8 "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 3 2\n"
#define META_U8 "NDims = 3\nDimSize = 4 3 2\nElementType = MET_UCHAR\n"

static const bad_case bad_cases[] = {
    /* NRRD: data that does not match */
    {.name = "nrrd_truncated",
     .file = "v.nrrd",
     .text = NRRD_U8 "encoding: raw\n\n",
     .raw = 23,
     .want = SW_ERR_FORMAT,
     .msg = "1 bytes too short"},
    {.name = "nrrd_oversized",
     .file = "v.nrrd",
     .text = NRRD_U8 "encoding: raw\n\n",
     .raw = 25,
     .want = SW_ERR_FORMAT,
     .msg = "1 bytes too long"},
    {.name = "nrrd_gzip_ends_early",
     .file = "v.nrrd",
     .text = NRRD_U8 "encoding: gzip\n\n",
     .gz = 20,
     .want = SW_ERR_FORMAT,
     .msg = "ends early: 20 of the 24"},
    {.name = "nrrd_gzip_cut_short",
     .file = "v.nrrd",
     .text = NRRD_U8 "encoding: gzip\n\n",
     .gz = 24,
     .cut = 4,
     .want = SW_ERR_FORMAT,
     .msg = "cut short"},
    {.name = "nrrd_gzip_cut_deep",
     .file = "v.nrrd",
     .text = NRRD_U8 "encoding: gzip\n\n",
     .gz = 24,
     .cut = 12,
     .want = SW_ERR_FORMAT,
     .msg = "truncated"},
    {.name = "nrrd_gzip_runs_long",
     .file = "v.nrrd",
     .text = NRRD_U8 "encoding: gzip\n\n",
     .gz = 30,
     .want = SW_ERR_FORMAT,
     .msg = "runs long"},
    {.name = "nrrd_gzip_trailing_bytes",
     .file = "v.nrrd",
     .text = NRRD_U8 "encoding: gzip\n\n",
     .gz = 24,
     .tail = "junk",
     .want = SW_ERR_FORMAT,
     .msg = "bytes follow"},
    {.name = "nrrd_gzip_corrupt",
     .file = "v.nrrd",
     .text = NRRD_U8 "encoding: gzip\n\n\x78\x9c\xff\xff\xff\xff",
     .want = SW_ERR_FORMAT,
     .msg = "corrupt compressed data"},
    {.name = "nrrd_gzip_too_small_to_hold",
     .file = "v.nrrd",
     .text = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1000 1000 1000\n"
             "encoding: gzip\n\n",
     .gz = 24,
     .want = SW_ERR_FORMAT,
     .msg = "cannot hold"},
    {.name = "nrrd_voxel_limit",
     .file = "v.nrrd",
     .text = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2000 2000 2000\n"
             "encoding: raw\n\n",
     .raw = 24,
     .want = SW_ERR_LIMIT,
     .msg = "above the limit of 2147483648 (max_voxels)"},
    {.name = "nrrd_voxel_limit_option",
     .file = "v.nrrd",
     .text = NRRD_U8 "encoding: raw\n\n",
     .raw = 24,
     .max_voxels = 23,
     .want = SW_ERR_LIMIT,
     .msg = "limit of 23"},
    {.name = "nrrd_missing_data_file",
     .file = "v.nhdr",
     .text = NRRD_U8 "encoding: raw\ndata file: none.raw\n",
     .want = SW_ERR_OPEN,
     .msg = "cannot open",
     .names = "none.raw"},
    {.name = "nrrd_line_skip_past_end",
     .file = "v.nhdr",
     .text = NRRD_U8 "encoding: raw\nline skip: 5\ndata file: d.raw\n",
     .aux = "d.raw",
     .aux_bytes = 24,
     .want = SW_ERR_FORMAT,
     .msg = "line skip",
     .names = "d.raw"},
    {.name = "nrrd_absolute_data_file",
     .file = "v.nhdr",
     .text = NRRD_U8 "encoding: raw\ndata file: /etc/passwd\n",
     .want = SW_ERR_FORMAT,
     .msg = "absolute path"},
    {.name = "nrrd_climbing_data_file",
     .file = "v.nhdr",
     .text = NRRD_U8 "encoding: raw\ndata file: sub/../../d.raw\n",
     .want = SW_ERR_FORMAT,
     .msg = "outside the header's folder"},
    /* NRRD: numbers and token counts */
    {.name = "nrrd_size_above_limit",
     .file = "v.nrrd",
     .text = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 40000 2\n"
             "encoding: raw\n\n",
     .want = SW_ERR_LIMIT,
     .msg = "limit of 32767"},
    {.name = "nrrd_size_zero",
     .file = "v.nrrd",
     .text = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 0 2\nencoding: raw\n\n",
     .want = SW_ERR_FORMAT,
     .msg = ">= 1"},
    {.name = "nrrd_size_with_sign",
     .file = "v.nrrd",
     .text = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 +3 2\nencoding: raw\n\n",
     .want = SW_ERR_FORMAT,
     .msg = "not a whole number: '+3'"},
    {.name = "nrrd_size_negative",
     .file = "v.nrrd",
     .text = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 -3 2\nencoding: raw\n\n",
     .want = SW_ERR_FORMAT,
     .msg = "'-3'"},
    {.name = "nrrd_size_overflow",
     .file = "v.nrrd",
     .text = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 3 "
             "99999999999999999999999\nencoding: raw\n\n",
     .want = SW_ERR_FORMAT,
     .msg = "not a whole number"},
    {.name = "nrrd_sizes_too_many",
     .file = "v.nrrd",
     .text = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 3 2 1\nencoding: raw\n\n",
     .want = SW_ERR_FORMAT,
     .msg = "4 entries for dimension 3"},
    {.name = "nrrd_sizes_too_few",
     .file = "v.nrrd",
     .text = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 3\nencoding: raw\n\n",
     .want = SW_ERR_FORMAT,
     .msg = "2 entries for dimension 3"},
    {.name = "nrrd_sizes_before_dimension",
     .file = "v.nrrd",
     .text = "NRRD0004\ntype: uint8\nsizes: 4 3 2\ndimension: 3\nencoding: raw\n\n",
     .want = SW_ERR_FORMAT,
     .msg = "before 'dimension'"},
    {.name = "nrrd_spacing_infinite",
     .file = "v.nrrd",
     .text = NRRD_U8 "spacings: 1 inf 1\nencoding: raw\n\n",
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "not a number: 'inf'"},
    {.name = "nrrd_spacing_overflow",
     .file = "v.nrrd",
     .text = NRRD_U8 "spacings: 1 1e999 1\nencoding: raw\n\n",
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "1e999"},
    {.name = "nrrd_spacing_zero",
     .file = "v.nrrd",
     .text = NRRD_U8 "spacings: 1 0 1\nencoding: raw\n\n",
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "not 0"},
    {.name = "nrrd_directions_mixed",
     .file = "v.nrrd",
     .text = NRRD_U8 "space directions: (1,0,0) (0,1) (0,0,1)\nencoding: raw\n\n",
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "different lengths"},
    {.name = "nrrd_directions_too_many",
     .file = "v.nrrd",
     .text = NRRD_U8 "space directions: (1,0,0) (0,1,0) (0,0,1) (1,1,1)\n"
                     "encoding: raw\n\n",
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "more vectors"},
    {.name = "nrrd_directions_unclosed",
     .file = "v.nrrd",
     .text = NRRD_U8 "space directions: (1,0,0) (0,1,0) (0,0,1\nencoding: raw\n\n",
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "no ')'"},
    /* NRRD: what is valid but not handled */
    {.name = "nrrd_encoding_ascii",
     .file = "v.nrrd",
     .text = NRRD_U8 "encoding: ascii\n\n",
     .want = SW_ERR_UNSUPPORTED,
     .msg = "not supported"},
    {.name = "nrrd_encoding_bzip2",
     .file = "v.nrrd",
     .text = NRRD_U8 "encoding: bzip2\n\n",
     .want = SW_ERR_UNSUPPORTED,
     .msg = "not supported"},
    {.name = "nrrd_encoding_unknown",
     .file = "v.nrrd",
     .text = NRRD_U8 "encoding: zip\n\n",
     .want = SW_ERR_FORMAT,
     .msg = "unknown encoding"},
    {.name = "nrrd_dimension_4",
     .file = "v.nrrd",
     .text = "NRRD0004\ntype: uint8\ndimension: 4\nsizes: 1 4 3 2\nencoding: raw\n\n",
     .want = SW_ERR_UNSUPPORTED,
     .msg = "only 3-D"},
    {.name = "nrrd_type_int64",
     .file = "v.nrrd",
     .text = "NRRD0004\ntype: int64\ndimension: 3\nsizes: 4 3 2\nencoding: raw\n"
             "endian: little\n\n",
     .want = SW_ERR_UNSUPPORTED,
     .msg = "not supported"},
    {.name = "nrrd_type_unknown",
     .file = "v.nrrd",
     .text = "NRRD0004\ntype: quux\ndimension: 3\nsizes: 4 3 2\nencoding: raw\n\n",
     .want = SW_ERR_FORMAT,
     .msg = "unknown type"},
    {.name = "nrrd_data_file_list",
     .file = "v.nhdr",
     .text = NRRD_U8 "encoding: raw\ndata file: LIST\na.raw\nb.raw\n",
     .want = SW_ERR_UNSUPPORTED,
     .msg = "list"},
    {.name = "nrrd_data_file_pattern",
     .file = "v.nhdr",
     .text = NRRD_U8 "encoding: raw\ndata file: s%03d.raw 1 2 1 2\n",
     .want = SW_ERR_UNSUPPORTED,
     .msg = "pattern"},
    {.name = "nrrd_byte_skip_minus_one_gzip",
     .file = "v.nrrd",
     .text = NRRD_U8 "encoding: gzip\nbyte skip: -1\n\n",
     .gz = 24,
     .want = SW_ERR_UNSUPPORTED,
     .msg = "byte skip -1"},
    {.name = "nrrd_version_unknown",
     .file = "v.nrrd",
     .text = "NRRD0009\ntype: uint8\n\n",
     .want = SW_ERR_UNSUPPORTED,
     .msg = "NRRD0001 to NRRD0005"},
    /* NRRD: syntax */
    {.name = "nrrd_byte_skip_minus_two",
     .file = "v.nrrd",
     .text = NRRD_U8 "encoding: raw\nbyte skip: -2\n\n",
     .want = SW_ERR_FORMAT,
     .msg = "byte skip"},
    {.name = "nrrd_no_endian",
     .file = "v.nrrd",
     .text = "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nencoding: raw\n\n",
     .raw = 48,
     .want = SW_ERR_FORMAT,
     .msg = "no 'endian'"},
    {.name = "nrrd_no_blank_line",
     .file = "v.nrrd",
     .text = NRRD_U8 "encoding: raw\n",
     .want = SW_ERR_FORMAT,
     .msg = "no blank line"},
    {.name = "nrrd_magic_only",
     .file = "v.nrrd",
     .text = "NRRD0004\n",
     .want = SW_ERR_FORMAT,
     .msg = "no 'type'"},
    {.name = "nrrd_nul_in_header",
     .file = "v.nrrd",
     .text = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 3 2\nencoding: raw",
     .raw = 3,
     .want = SW_ERR_FORMAT,
     .msg = "NUL byte"},
    {.name = "nrrd_duplicate_field",
     .file = "v.nrrd",
     .text = NRRD_U8 "sizes: 4 3 2\nencoding: raw\n\n",
     .want = SW_ERR_FORMAT,
     .msg = "appears twice"},
    {.name = "nrrd_no_colon",
     .file = "v.nrrd",
     .text = NRRD_U8 "encoding raw\n\n",
     .want = SW_ERR_FORMAT,
     .msg = "expected 'field: value'"},

    /* MetaImage */
    {.name = "meta_truncated",
     .file = "v.mha",
     .text = META_U8 "ElementDataFile = LOCAL\n",
     .raw = 23,
     .want = SW_ERR_FORMAT,
     .msg = "too short"},
    {.name = "meta_oversized",
     .file = "v.mha",
     .text = META_U8 "ElementDataFile = LOCAL\n",
     .raw = 25,
     .want = SW_ERR_FORMAT,
     .msg = "too long"},
    {.name = "meta_compressed_ends_early",
     .file = "v.mha",
     .text = META_U8 "CompressedData = True\nElementDataFile = LOCAL\n",
     .gz = 20,
     .zlib = 1,
     .want = SW_ERR_FORMAT,
     .msg = "ends early"},
    {.name = "meta_compressed_runs_long",
     .file = "v.mha",
     .text = META_U8 "CompressedData = True\nElementDataFile = LOCAL\n",
     .gz = 25,
     .zlib = 1,
     .want = SW_ERR_FORMAT,
     .msg = "runs long"},
    {.name = "meta_dimsize_too_many",
     .file = "v.mha",
     .text = "NDims = 3\nDimSize = 4 3 2 1\nElementType = MET_UCHAR\n"
             "ElementDataFile = LOCAL\n",
     .want = SW_ERR_FORMAT,
     .msg = "4 entries for NDims 3"},
    {.name = "meta_dimsize_before_ndims",
     .file = "v.mha",
     .text = "DimSize = 4 3 2\nNDims = 3\nElementType = MET_UCHAR\n"
             "ElementDataFile = LOCAL\n",
     .want = SW_ERR_FORMAT,
     .msg = "before NDims"},
    {.name = "meta_dimsize_sign",
     .file = "v.mha",
     .text = "NDims = 3\nDimSize = 4 -3 2\nElementType = MET_UCHAR\n"
             "ElementDataFile = LOCAL\n",
     .want = SW_ERR_FORMAT,
     .msg = "'-3'"},
    {.name = "meta_ndims_2",
     .file = "v.mha",
     .text = "NDims = 2\nDimSize = 4 3\nElementType = MET_UCHAR\n"
             "ElementDataFile = LOCAL\n",
     .want = SW_ERR_UNSUPPORTED,
     .msg = "only 3-D"},
    {.name = "meta_type_long",
     .file = "v.mha",
     .text = "NDims = 3\nDimSize = 4 3 2\nElementType = MET_LONG_LONG\n"
             "ElementDataFile = LOCAL\n",
     .want = SW_ERR_UNSUPPORTED,
     .msg = "not supported"},
    {.name = "meta_channels",
     .file = "v.mha",
     .text = META_U8 "ElementNumberOfChannels = 3\nElementDataFile = LOCAL\n",
     .want = SW_ERR_UNSUPPORTED,
     .msg = "one channel"},
    {.name = "meta_spacing_nan",
     .file = "v.mha",
     .text = META_U8 "ElementSpacing = 1 nan 1\nElementDataFile = LOCAL\n",
     .want = SW_ERR_FORMAT,
     .msg = "'nan'"},
    {.name = "meta_byte_order_conflict",
     .file = "v.mha",
     .text = META_U8 "ElementByteOrderMSB = True\nBinaryDataByteOrderMSB = False\n"
                     "ElementDataFile = LOCAL\n",
     .want = SW_ERR_FORMAT,
     .msg = "disagrees"},
    {.name = "meta_header_size_bad",
     .file = "v.mha",
     .text = META_U8 "HeaderSize = -5\nElementDataFile = LOCAL\n",
     .want = SW_ERR_FORMAT,
     .msg = "-1"},
    {.name = "meta_header_size_tail_short",
     .file = "v.mhd",
     .text = META_U8 "HeaderSize = -1\nElementDataFile = d.raw\n",
     .aux = "d.raw",
     .aux_bytes = 10,
     .want = SW_ERR_FORMAT,
     .msg = "too short",
     .names = "d.raw"},
    {.name = "meta_no_data_file",
     .file = "v.mha",
     .text = META_U8,
     .want = SW_ERR_FORMAT,
     .msg = "no ElementDataFile"},
    {.name = "meta_data_file_list",
     .file = "v.mhd",
     .text = META_U8 "ElementDataFile = LIST\n",
     .want = SW_ERR_UNSUPPORTED,
     .msg = "lists and patterns"},
    {.name = "meta_data_file_climbs",
     .file = "v.mhd",
     .text = META_U8 "ElementDataFile = ../d.raw\n",
     .want = SW_ERR_FORMAT,
     .msg = "outside the header's folder"},
    {.name = "meta_ascii",
     .file = "v.mha",
     .text = META_U8 "BinaryData = False\nElementDataFile = LOCAL\n",
     .want = SW_ERR_UNSUPPORTED,
     .msg = "ASCII"},
    {.name = "meta_no_equals",
     .file = "v.mha",
     .text = "NDims 3\n",
     .want = SW_ERR_FORMAT,
     .msg = "Key = Value"},

    /* NIfTI-1 (the header is 352 bytes of a valid 4x3x2 uint8 file) */
    {.name = "nifti_header_short",
     .file = "v.nii",
     .nifti = 1,
     .p = {{.at = -200}},
     .want = SW_ERR_FORMAT,
     .msg = "truncated"},
    {.name = "nifti_sizeof_hdr",
     .file = "v.nii",
     .nifti = 1,
     .p = {{0, 'i', 349, NULL}},
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "not a NIfTI-1 file"},
    {.name = "nifti_version_2",
     .file = "v.nii",
     .nifti = 1,
     .p = {{0, 'i', 540, NULL}},
     .raw = 24,
     .want = SW_ERR_UNSUPPORTED,
     .msg = "NIfTI-2"},
    {.name = "nifti_pair_magic_in_a_nii",
     .file = "v.nii",
     .nifti = 1,
     .p = {{344, 'm', 0, "ni1"}},
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "not named .hdr"},
    {.name = "nifti_pair_without_img",
     .file = "v.hdr",
     .nifti = 1,
     .p = {{344, 'm', 0, "ni1"}},
     .raw = 24,
     .want = SW_ERR_OPEN,
     .msg = "belong in v.img (or v.img.gz)"},
    {.name = "nifti_pair_img_short",
     .file = "v.hdr",
     .nifti = 1,
     .p = {{344, 'm', 0, "ni1"}, {108, 'f', 0, NULL}},
     .aux = "v.img",
     .aux_bytes = 23,
     .want = SW_ERR_FORMAT,
     .msg = "too short",
     .names = "v.img"},
    {.name = "nifti_bad_magic",
     .file = "v.nii",
     .nifti = 1,
     .p = {{344, 'm', 0, "abc"}},
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "magic"},
    {.name = "nifti_vox_offset_nan",
     .file = "v.nii",
     .nifti = 1,
     .p = {{108, 'f', NAN, NULL}},
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "vox_offset"},
    {.name = "nifti_vox_offset_fraction",
     .file = "v.nii",
     .nifti = 1,
     .p = {{108, 'f', 352.5, NULL}},
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "vox_offset 352.5"},
    {.name = "nifti_vox_offset_huge",
     .file = "v.nii",
     .nifti = 1,
     .p = {{108, 'f', 1e30, NULL}},
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "vox_offset"},
    {.name = "nifti_vox_offset_small",
     .file = "v.nii",
     .nifti = 1,
     .p = {{108, 'f', 100, NULL}},
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "vox_offset"},
    {.name = "nifti_dim0_bad",
     .file = "v.nii",
     .nifti = 1,
     .p = {{40, 'h', 9, NULL}},
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "dim[0]"},
    {.name = "nifti_dim_negative",
     .file = "v.nii",
     .nifti = 1,
     .p = {{44, 'h', -3, NULL}},
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "dim[2] is -3"},
    {.name = "nifti_4d",
     .file = "v.nii",
     .nifti = 1,
     .p = {{40, 'h', 4, NULL}, {48, 'h', 2, NULL}},
     .raw = 24,
     .want = SW_ERR_UNSUPPORTED,
     .msg = "dim[4] is 2"},
    {.name = "nifti_voxel_limit",
     .file = "v.nii",
     .nifti = 1,
     .p = {{42, 'h', 32767, NULL}, {46, 'h', 32767, NULL}},
     .raw = 24,
     .want = SW_ERR_LIMIT,
     .msg = "max_voxels"},
    {.name = "nifti_datatype_rgb",
     .file = "v.nii",
     .nifti = 1,
     .p = {{70, 'h', 128, NULL}, {72, 'h', 24, NULL}},
     .raw = 24,
     .want = SW_ERR_UNSUPPORTED,
     .msg = "datatype 128"},
    {.name = "nifti_bitpix_mismatch",
     .file = "v.nii",
     .nifti = 1,
     .p = {{72, 'h', 16, NULL}},
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "bitpix"},
    {.name = "nifti_pixdim_infinite",
     .file = "v.nii",
     .nifti = 1,
     .p = {{80, 'f', INFINITY, NULL}},
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "pixdim[1]"},
    {.name = "nifti_inter_nan",
     .file = "v.nii",
     .nifti = 1,
     .p = {{112, 'f', 2, NULL}, {116, 'f', NAN, NULL}},
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "scl_inter"},
    {.name = "nifti_scaled_to_infinity",
     .file = "v.nii",
     .nifti = 1,
     .p = {{112, 'f', 3e38, NULL}, {116, 'f', 3e38, NULL}},
     .raw = 24,
     .fill = 9,
     .want = SW_ERR_FORMAT,
     .msg = "infinite"},
    {.name = "nifti_truncated",
     .file = "v.nii",
     .nifti = 1,
     .raw = 23,
     .want = SW_ERR_FORMAT,
     .msg = "too short"},
    {.name = "nifti_oversized",
     .file = "v.nii",
     .nifti = 1,
     .raw = 25,
     .want = SW_ERR_FORMAT,
     .msg = "too long"},
    {.name = "nifti_gz_truncated",
     .file = "v.nii.gz",
     .nifti = 1,
     .raw = 24,
     .whole = 1,
     .cut = 10,
     .want = SW_ERR_FORMAT,
     .msg = "truncated"},
    {.name = "nifti_gz_runs_long",
     .file = "v.nii.gz",
     .nifti = 1,
     .raw = 30,
     .whole = 1,
     .want = SW_ERR_FORMAT,
     .msg = "runs long"},
    {.name = "nifti_gz_header_cut",
     .file = "v.nii.gz",
     .nifti = 1,
     .p = {{.at = -100}},
     .whole = 1,
     .want = SW_ERR_FORMAT,
     .msg = "348"},

    /* raw */
    {.name = "raw_name_gives_no_dims",
     .file = "plain.raw",
     .text = "abc",
     .want = SW_ERR_FORMAT,
     .msg = "NAME_WxHxD_TYPE.raw"},
    {.name = "raw_name_wrong_size",
     .file = "v_4x3x2_uint16.raw",
     .text = "",
     .raw = 24,
     .want = SW_ERR_FORMAT,
     .msg = "24 bytes too short"},
};

static void put_patch(uint8_t *h, const patch *p)
{
    int16_t s = (int16_t)p->v;
    int32_t i = (int32_t)p->v;
    float f = (float)p->v;
    switch (p->kind) {
    case 'h':
        put_swapped(h + p->at, &s, 2, SW_LITTLE_ENDIAN);
        break;
    case 'i':
        put_swapped(h + p->at, &i, 4, SW_LITTLE_ENDIAN);
        break;
    case 'f':
        put_swapped(h + p->at, &f, 4, SW_LITTLE_ENDIAN);
        break;
    case 'm':
        memcpy(h + p->at, p->m, 4);
        break;
    default:
        break;
    }
}

static void test_bad_file(void **state)
{
    const bad_case *c = *state;
    const char *dir = tu_tmpdir();
    uint8_t *buf = calloc(1, 4096), *z;
    size_t n = 0, zlen, k;
    sw_context *ctx;
    sw_volume *v = NULL;
    sw_open_options o;
    sw_status st;
    const char *err, *want_name = c->names != NULL ? c->names : c->file;

    assert_non_null(buf);
    if (c->nifti) {
        size_t hl = nifti_header(buf, 2, 8, SW_LITTLE_ENDIAN, 0, 0);
        for (k = 0; k < 2; k++)
            put_patch(buf, &c->p[k]);
        n = c->p[0].at < 0 ? (size_t)((long)hl + c->p[0].at) : hl;
    } else {
        n = strlen(c->text);
        memcpy(buf, c->text, n);
    }
    memset(buf + n, c->fill, (size_t)c->raw);
    n += (size_t)c->raw;
    if (c->gz > 0) {
        uint8_t zeros[64] = {0};
        z = pack(zeros, (size_t)c->gz, !c->zlib, &zlen);
        zlen -= (size_t)c->cut;
        memcpy(buf + n, z, zlen);
        n += zlen;
        free(z);
    }
    if (c->whole) {
        z = pack(buf, n, 1, &zlen);
        zlen -= (size_t)c->cut;
        memcpy(buf, z, zlen);
        n = zlen;
        free(z);
    }
    if (c->tail != NULL) {
        memcpy(buf + n, c->tail, strlen(c->tail));
        n += strlen(c->tail);
    }
    assert_int_equal(tu_write_file(tu_path(dir, c->file), buf, n), 0);
    if (c->aux != NULL) {
        memset(buf, 'a', (size_t)c->aux_bytes);
        assert_int_equal(tu_write_file(tu_path(dir, c->aux), buf, (size_t)c->aux_bytes), 0);
    }
    free(buf);

    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    sw_open_options_init(&o);
    o.max_voxels = c->max_voxels;
    st = sw_volume_open(ctx, tu_path(dir, c->file), &o, &v, NULL);
    err = sw_context_error(ctx);
    if (st != c->want || strstr(err, c->msg) == NULL || strstr(err, want_name) == NULL)
        fail_msg("%s: status %d (want %d), \"%s\" (want \"%s\" naming %s)", c->name, st,
                 c->want, err, c->msg, want_name);
    assert_null(v);
    sw_context_destroy(ctx);
    tu_rmtree(dir);
}

int main(void)
{
    static const struct CMUnitTest good[] = {
        cmocka_unit_test_setup_teardown(test_nrrd_every_type, setup, teardown),
        cmocka_unit_test_setup_teardown(test_nrrd_detached, setup, teardown),
        cmocka_unit_test_setup_teardown(test_metaimage_every_type, setup, teardown),
        cmocka_unit_test_setup_teardown(test_metaimage_detached, setup, teardown),
        cmocka_unit_test_setup_teardown(test_nifti_every_type, setup, teardown),
        cmocka_unit_test_setup_teardown(test_nifti_pair, setup, teardown),
        cmocka_unit_test_setup_teardown(test_nifti_scaling_and_spacing, setup, teardown),
        cmocka_unit_test_setup_teardown(test_raw_name_convention, setup, teardown),
        cmocka_unit_test_setup_teardown(test_data_path_rules, setup, teardown),
        cmocka_unit_test_setup_teardown(test_no_allocation_before_size_check, setup, teardown),
        cmocka_unit_test_setup_teardown(test_open_allocation_failures, setup, teardown),
        cmocka_unit_test(test_histogram),
    };
    enum { NBAD = sizeof(bad_cases) / sizeof(bad_cases[0]) };
    struct CMUnitTest bad[NBAD];
    size_t i;
    int failed;

    for (i = 0; i < NBAD; i++) {
        memset(&bad[i], 0, sizeof(bad[i]));
        bad[i].name = bad_cases[i].name;
        bad[i].test_func = test_bad_file;
        bad[i].initial_state = (void *)&bad_cases[i];
    }
    failed = cmocka_run_group_tests_name("formats", good, NULL, NULL);
    failed += _cmocka_run_group_tests("bad files", bad, NBAD, NULL, NULL);
    return failed != 0;
}
