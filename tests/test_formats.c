/*
 * test_formats.c - volume files with headers (NRRD, MetaImage, NIfTI-1),
 * the raw naming convention and gzip: every format and type loads the
 * same samples as the raw equivalent, data files stay where they may,
 * and nothing large is allocated before the sizes are checked. The
 * crafted bad files are test_bad_files.c's.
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

#include "header.h"
#include "testutil.h"
#include "volfiles.h"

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

/* ---- good files ------------------------------------------------------- */

static void test_nrrd_every_type(void **state)
{
    const char *dir = *state;
    uint8_t data[VF_NV * 8], *gz;
    char hdr[512];
    size_t n, glen;
    int t, e, enc;

    for (t = SW_UINT8; t <= SW_FLOAT64; t++)
        for (e = 0; e < 2; e++)
            for (enc = 0; enc < 2; enc++) {
                const char *path;
                n = vf_put_samples(data, (sw_scalar_type)t, (sw_endian)e);
                snprintf(hdr, sizeof(hdr),
                         "NRRD0004\n# made by test_formats\ntype: %s\n"
                         "dimension: 3\nsizes: %d %d %d\nspacings: 1 1 2.5\n"
                         "encoding: %s\nendian: %s\nkinds: domain domain domain\n"
                         "content:=a key:=value pair\n\n",
                         vf_nrrd_type[t], VF_NX, VF_NY, VF_NZ, enc ? "gzip" : "raw",
                         e ? "big" : "little");
                if (enc) {
                    gz = vf_pack(data, n, 1, &glen);
                    path = vf_write_parts(dir, "v.nrrd", hdr, gz, glen);
                    free(gz);
                } else {
                    path = vf_write_parts(dir, "v.nrrd", hdr, data, n);
                }
                vf_check_open(dir, path, (sw_scalar_type)t, SW_FORMAT_NRRD);
            }
}

static void test_nrrd_detached(void **state)
{
    const char *dir = *state;
    uint8_t data[VF_NV * 8 + 64], *gz;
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
    n = vf_put_samples(data, SW_INT16, SW_BIG_ENDIAN);
    vf_write_parts(dir, "data/ct.raw", "one\ntwo\nABCDE", data, n);
    vf_write_parts(dir, "ct.nhdr",
                   "NRRD0005\ntype: int16\ndimension: 3\nsizes: 4 3 2\n"
                   "space: right-anterior-superior\n"
                   "space directions: (0.5,0,0) (0, 2, 0) (0,0,-3)\n"
                   "encoding: raw\nendian: big\nline skip: 2\nbyte skip: 5\n"
                   "data file: data/ct.raw\n",
                   NULL, 0);
    v = NULL;
    if (sw_volume_open(ctx, tu_path(dir, "ct.nhdr"), NULL, &v, NULL) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    vf_check_samples(v, SW_INT16, 1, 0);
    sw_volume_get_desc(v, &d);
    assert_true(d.spacing[0] == 0.5 && d.spacing[1] == 2 && d.spacing[2] == 3);
    sw_volume_destroy(v);

    /* byte skip -1: the samples are the last bytes */
    memset(data, 'x', 40);
    n = vf_put_samples(data + 40, SW_FLOAT32, SW_LITTLE_ENDIAN);
    vf_write_parts(dir, "tail.raw", "", data, 40 + n);
    vf_write_parts(dir, "tail.nhdr",
                   "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\n"
                   "encoding: raw\nendian: little\nbyte skip: -1\n"
                   "data file: ./tail.raw\n",
                   NULL, 0);
    v = NULL;
    if (sw_volume_open(ctx, tu_path(dir, "tail.nhdr"), NULL, &v, NULL) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    vf_check_samples(v, SW_FLOAT32, 1, 0);
    sw_volume_destroy(v);

    /* gzip with a byte skip inside the decompressed data */
    memset(data, 'y', 7);
    n = vf_put_samples(data + 7, SW_UINT16, SW_LITTLE_ENDIAN);
    gz = vf_pack(data, n + 7, 1, &glen);
    vf_write_parts(dir, "data/u.raw.gz", "", gz, glen);
    free(gz);
    vf_write_parts(dir, "u.nhdr",
                   "NRRD0004\ntype: unsigned short\ndimension: 3\nsizes: 4 3 2\n"
                   "encoding: gz\nendian: little\nbyte skip: 7\n"
                   "datafile: data/u.raw.gz\n",
                   NULL, 0);
    v = NULL;
    if (sw_volume_open(ctx, tu_path(dir, "u.nhdr"), NULL, &v, NULL) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    vf_check_samples(v, SW_UINT16, 1, 0);
    sw_volume_destroy(v);
    sw_context_destroy(ctx);
}

static void test_metaimage_every_type(void **state)
{
    const char *dir = *state;
    uint8_t data[VF_NV * 8], *z;
    char hdr[512];
    size_t n, zlen;
    int t, e, c;

    for (t = SW_UINT8; t <= SW_FLOAT64; t++)
        for (e = 0; e < 2; e++)
            for (c = 0; c < 2; c++) {
                const char *path;
                n = vf_put_samples(data, (sw_scalar_type)t, (sw_endian)e);
                snprintf(hdr, sizeof(hdr),
                         "ObjectType = Image\nNDims = 3\nBinaryData = True\n"
                         "%s = %s\nCompressedData = %s\n"
                         "TransformMatrix = 1 0 0 0 1 0 0 0 1\n"
                         "DimSize = %d %d %d\nElementSpacing = 1 1 2.5\n"
                         "ElementType = %s\nElementDataFile = LOCAL\n",
                         e ? "BinaryDataByteOrderMSB" : "ElementByteOrderMSB",
                         e ? "True" : "False", c ? "True" : "False", VF_NX, VF_NY, VF_NZ,
                         vf_meta_type[t]);
                if (c) {
                    z = vf_pack(data, n, 0, &zlen);
                    path = vf_write_parts(dir, "v.mha", hdr, z, zlen);
                    free(z);
                } else {
                    path = vf_write_parts(dir, "v.mha", hdr, data, n);
                }
                vf_check_open(dir, path, (sw_scalar_type)t, SW_FORMAT_METAIMAGE);
            }
}

static void test_metaimage_detached(void **state)
{
    const char *dir = *state;
    uint8_t data[VF_NV * 8 + 100];
    size_t n;

    /* HeaderSize 100 */
    memset(data, 0, 100);
    n = vf_put_samples(data + 100, SW_INT32, SW_BIG_ENDIAN);
    vf_write_parts(dir, "v.dat", "", data, 100 + n);
    vf_write_parts(dir, "v.mhd",
                   "NDims = 3\nDimSize = 4 3 2\nElementType = MET_INT\n"
                   "ElementByteOrderMSB = True\nHeaderSize = 100\n"
                   "ElementDataFile = v.dat\n",
                   NULL, 0);
    vf_check_open(dir, tu_path(dir, "v.mhd"), SW_INT32, SW_FORMAT_METAIMAGE);
    /* HeaderSize -1: the last bytes */
    vf_write_parts(dir, "w.mhd",
                   "NDims = 3\nDimSize = 4 3 2\nElementType = MET_INT\n"
                   "BinaryDataByteOrderMSB = True\nHeaderSize = -1\n"
                   "ElementDataFile = v.dat\n",
                   NULL, 0);
    vf_check_open(dir, tu_path(dir, "w.mhd"), SW_INT32, SW_FORMAT_METAIMAGE);
}

static void test_nifti_every_type(void **state)
{
    const char *dir = *state;
    uint8_t file[352 + VF_NV * 8], *gz;
    size_t n, glen;
    int t, e, g;

    for (t = SW_UINT8; t <= SW_FLOAT64; t++)
        for (e = 0; e < 2; e++)
            for (g = 0; g < 2; g++) {
                const char *path;
                size_t ts = sw_scalar_size((sw_scalar_type)t);
                vf_nifti_header(file, vf_nifti_code[t], ts * 8, (sw_endian)e, 0, 0);
                n = 352 + vf_put_samples(file + 352, (sw_scalar_type)t, (sw_endian)e);
                if (g) {
                    gz = vf_pack(file, n, 1, &glen);
                    path = vf_write_parts(dir, "v.nii.gz", "", gz, glen);
                    free(gz);
                } else {
                    path = vf_write_parts(dir, "v.nii", "", file, n);
                }
                vf_check_open(dir, path, (sw_scalar_type)t, SW_FORMAT_NIFTI);
            }
}

static void test_nifti_pair(void **state)
{
    /* A .hdr ("ni1") with its samples in the .img of the same name, from
       vox_offset on: every type, both byte orders, the .img plain or
       gzipped (.img.gz), the .hdr itself gzipped once; the header must
       name the .img in data_file and the samples match */
    const char *dir = *state;
    uint8_t head[352], img[16 + VF_NV * 8], *gz;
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
                vf_nifti_header(head, vf_nifti_code[t], ts * 8, (sw_endian)e, 0, 0);
                memcpy(head + 344, "ni1\0", 4);
                vf_put_swapped(head + 108, &off, sizeof(off), (sw_endian)e);
                memset(img, 0x5a, (size_t)off);
                n = (size_t)off +
                    vf_put_samples(img + (size_t)off, (sw_scalar_type)t, (sw_endian)e);
                /* a fresh name each time: no .img of an earlier case beside */
                snprintf(hdr_name, sizeof(hdr_name), "p%d%d%d.hdr%s", t, e, g,
                         g == 2 ? ".gz" : "");
                if (g == 2) {
                    uint8_t *hz = vf_pack(head, sizeof(head), 1, &glen);
                    vf_write_parts(dir, hdr_name, "", hz, glen);
                    free(hz);
                } else {
                    vf_write_parts(dir, hdr_name, "", head, sizeof(head));
                }
                {
                    char img_name[32];
                    snprintf(img_name, sizeof(img_name), "p%d%d%d.img%s", t, e, g,
                             g == 1 ? ".gz" : "");
                    if (g == 1) {
                        gz = vf_pack(img, n, 1, &glen);
                        vf_write_parts(dir, img_name, "", gz, glen);
                        free(gz);
                    } else {
                        vf_write_parts(dir, img_name, "", img, n);
                    }
                    vf_check_open(dir, tu_path(dir, hdr_name), (sw_scalar_type)t,
                                  SW_FORMAT_NIFTI);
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
    uint8_t file[352 + VF_NV * 8];
    sw_context *ctx;
    sw_volume *v = NULL;
    sw_file_info info;
    sw_volume_desc d;
    size_t n;
    double lo, hi;

    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    vf_nifti_header(file, 4, 16, SW_BIG_ENDIAN, 0.5f, -1024.0f);
    n = 352 + vf_put_samples(file + 352, SW_INT16, SW_BIG_ENDIAN);
    vf_write_parts(dir, "ct.nii", "", file, n);
    if (sw_volume_open(ctx, tu_path(dir, "ct.nii"), NULL, &v, &info) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    vf_check_samples(v, SW_INT16, 0.5, -1024);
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
    uint8_t data[VF_NV * 8];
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
    n = vf_put_samples(data, SW_INT16, SW_LITTLE_ENDIAN);
    vf_write_parts(dir, "head_4x3x2_int16.raw", "", data, n);
    if (sw_volume_open(ctx, tu_path(dir, "head_4x3x2_int16.raw"), NULL, &v, NULL) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    vf_check_samples(v, SW_INT16, 1, 0);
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
    uint8_t data[VF_NV];
    sw_context *ctx;
    sw_volume *v = NULL;
    sw_open_options o;
    const char *base = strrchr(dir, '/') + 1;

    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    snprintf(sub, sizeof(sub), "%s/hdr", dir);
    snprintf(cmd, sizeof(cmd), "mkdir -p '%s'", sub);
    assert_int_equal(system(cmd), 0);
    memset(data, 7, sizeof(data));
    vf_write_parts(dir, "x.raw", "", data, sizeof(data));
    /* ../x.raw climbs out of hdr/: refused, then allowed */
    vf_write_parts(dir, "hdr/up.nhdr",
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
    vf_write_parts(dir, "hdr/abs.mhd", text, NULL, 0);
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
    vf_write_parts(dir, "y.nhdr", text, NULL, 0);
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "y.nhdr"), NULL, &v, NULL),
                     SW_ERR_FORMAT);
    vf_write_parts(dir, "..x.raw", "", data, sizeof(data));
    vf_write_parts(dir, "z.nhdr",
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
    vf_write_parts(dir, "big.nrrd",
                   "NRRD0004\ntype: uint16\ndimension: 3\nsizes: 32767 32767 16384\n"
                   "encoding: raw\nendian: little\n\n",
                   zeros, sizeof(zeros));
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "big.nrrd"), &o, &v, NULL),
                     SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "too short"));
    gz = vf_pack(zeros, sizeof(zeros), 1, &glen);
    vf_write_parts(dir, "big.nhdr",
                   "NRRD0004\ntype: uint16\ndimension: 3\nsizes: 32767 32767 16384\n"
                   "encoding: gzip\nendian: little\ndata file: big.raw.gz\n",
                   NULL, 0);
    vf_write_parts(dir, "big.raw.gz", "", gz, glen);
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
    uint8_t data[352 + VF_NV * 8], *gz;
    size_t n, glen;
    long k;

    vf_nifti_header(data, 4, 16, SW_LITTLE_ENDIAN, 2.0f, 1.0f);
    n = 352 + vf_put_samples(data + 352, SW_INT16, SW_LITTLE_ENDIAN);
    gz = vf_pack(data, n, 1, &glen);
    vf_write_parts(dir, "a.nii.gz", "", gz, glen);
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
            vf_check_samples(v, SW_INT16, 2, 1);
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
    return cmocka_run_group_tests_name("formats", good, NULL, NULL);
}
