/*
 * test_series.c - 4-D files as series of volumes: NIfTI-1 (dim[4]) and
 * NRRD (dimension 4) written from the formats' documents, raw and
 * gzipped, attached and detached; volume k opened through
 * sw_open_options.volume must hold exactly volume k's samples, and a
 * volume past the last is refused naming the count. The same against
 * files nibabel (python3-nibabel) and teem's unu (teem-apps) write, where
 * they are installed, each volume compared with the 3-D file of it the
 * same tool writes; dipy's data sets where python3-dipy is installed. And
 * the formats not read, by their first bytes.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testctx.h"
#include "testutil.h"
#include "volfiles.h"

#define PYTHON "/usr/bin/python3"
#define UNU "/usr/bin/teem-unu"
#define NT 5 /* volumes in the series */

/* Volume k's sample i: every volume and voxel its own value (int16). */
static int16_t series_value(unsigned k, size_t i)
{
    return (int16_t)(1000 * (int)k - 300 + 7 * (int)i);
}

/* NT volumes of VF_NV int16 samples, little endian, volume after volume
   (the slowest axis is the series'). */
static size_t put_series(uint8_t *dst)
{
    unsigned k;
    size_t i, n = 0;
    for (k = 0; k < NT; k++)
        for (i = 0; i < VF_NV; i++) {
            tu_put_sample(dst + n, SW_INT16, SW_LITTLE_ENDIAN, series_value(k, i));
            n += 2;
        }
    return n;
}

/* Every sample of v is volume k's. */
static void check_samples(const sw_volume *v, const char *path, unsigned k)
{
    size_t i;
    for (i = 0; i < VF_NV; i++) {
        const double got =
            sw_volume_sample(v, (uint32_t)(i % VF_NX), (uint32_t)(i / VF_NX % VF_NY),
                             (uint32_t)(i / VF_NX / VF_NY));
        if (got != series_value(k, i))
            fail_msg("%s, volume %u, voxel %zu: %g, want %d", path, k, i, got,
                     series_value(k, i));
    }
}

/* Open volume k of path and check every sample, the count and the axis. */
static void check_volume(const char *path, unsigned k, const char *axis)
{
    sw_open_options o;
    sw_file_info info;
    sw_volume *v = NULL;
    sw_open_options_init(&o);
    o.volume = k;
    if (sw_volume_open(ctx, path, &o, &v, &info) != SW_OK)
        fail_msg("%s, volume %u: %s", path, k, sw_context_error(ctx));
    assert_int_equal(info.volumes, NT);
    if (strstr(info.series_axis, axis) == NULL)
        fail_msg("%s: series axis '%s', want '%s'", path, info.series_axis, axis);
    check_samples(v, path, k);
    sw_volume_destroy(v);
}

/* The same volumes through one sw_series: in order, then out of order
   (a gzipped stream started over), then past the last. */
static void check_series_reader(const char *path)
{
    static const unsigned order[] = {0, 1, 2, 3, 4, 3, 1, 4, 0, 2};
    sw_series *s = NULL;
    sw_file_info info;
    sw_volume *v;
    size_t i;
    if (sw_series_open(ctx, path, NULL, &s, &info) != SW_OK)
        fail_msg("%s: %s", path, sw_context_error(ctx));
    assert_int_equal(sw_series_count(s), NT);
    assert_int_equal(info.volumes, NT);
    for (i = 0; i < sizeof(order) / sizeof(order[0]); i++) {
        v = NULL;
        if (sw_series_read(s, order[i], &v) != SW_OK)
            fail_msg("%s, series volume %u: %s", path, order[i], sw_context_error(ctx));
        check_samples(v, path, order[i]);
        sw_volume_destroy(v);
    }
    v = NULL;
    assert_int_equal(sw_series_read(s, NT, &v), SW_ERR_INVALID);
    assert_null(v);
    assert_non_null(strstr(sw_context_error(ctx), "holds 5 volumes (0..4)"));
    sw_series_destroy(s);
}

/* Every volume, then one past the last: SW_ERR_INVALID naming both. */
static void check_series(const char *path, const char *axis)
{
    sw_open_options o;
    sw_volume *v = NULL;
    unsigned k;
    for (k = 0; k < NT; k++)
        check_volume(path, k, axis);
    sw_open_options_init(&o);
    o.volume = NT;
    assert_int_equal(sw_volume_open(ctx, path, &o, &v, NULL), SW_ERR_INVALID);
    assert_null(v);
    assert_non_null(strstr(sw_context_error(ctx), "volume 5 asked for"));
    assert_non_null(strstr(sw_context_error(ctx), "holds 5 volumes (0..4)"));
    check_series_reader(path);
}

/* NIfTI-1 (nifti1.h): dim[0] = 4, dim[4] = NT, pixdim[4] the step and
   xyzt_units 10 (mm, seconds); the samples follow vox_offset 352. */
static void test_nifti_series(void **state)
{
    const char *dir = tu_tmpdir();
    static uint8_t buf[352 + NT * VF_NV * 2];
    const int16_t four = 4, nt = NT;
    const float step = 2.5f;
    size_t n = vf_nifti_header(buf, 4, 16, SW_LITTLE_ENDIAN, 1, 0), zlen;
    uint8_t *z;
    char path[4096];
    (void)state;
    vf_put_swapped(buf + 40, &four, 2, SW_LITTLE_ENDIAN);
    vf_put_swapped(buf + 48, &nt, 2, SW_LITTLE_ENDIAN);
    vf_put_swapped(buf + 92, &step, 4, SW_LITTLE_ENDIAN);
    buf[123] = 2 | 8;
    n += put_series(buf + n);
    snprintf(path, sizeof(path), "%s", tu_path(dir, "s.nii"));
    assert_int_equal(tu_write_file(path, buf, n), 0);
    check_series(path, "dim[4], step 2.5 s");

    z = vf_pack(buf, n, 1, &zlen);
    snprintf(path, sizeof(path), "%s", tu_path(dir, "s.nii.gz"));
    assert_int_equal(tu_write_file(path, z, zlen), 0);
    free(z);
    check_series(path, "dim[4]");
    tu_rmtree(dir);
}

/* NRRD (teem's format.html): dimension 4, the series' kind on the last
   axis, attached raw and gzip, and a detached header. */
static void test_nrrd_series(void **state)
{
    static const char head[] = "NRRD0004\ntype: short\ndimension: 4\nsizes: 4 3 2 5\n"
                               "space: RAS\nspace directions: (1,0,0) (0,1,0) (0,0,2) none\n"
                               "kinds: domain domain domain time\nendian: little\n";
    const char *dir = tu_tmpdir();
    static uint8_t samples[NT * VF_NV * 2 + 7];
    static char text[1024];
    const size_t n = put_series(samples);
    size_t zlen;
    uint8_t *z;
    char path[4096];
    (void)state;

    snprintf(text, sizeof(text), "%sencoding: raw\n\n", head);
    snprintf(path, sizeof(path), "%s", vf_write_parts(dir, "s.nrrd", text, samples, n));
    check_series(path, "axis 3, kind time");

    z = vf_pack(samples, n, 1, &zlen);
    snprintf(text, sizeof(text), "%sencoding: gzip\n\n", head);
    snprintf(path, sizeof(path), "%s", vf_write_parts(dir, "g.nrrd", text, z, zlen));
    free(z);
    check_series(path, "axis 3");

    /* no kinds: the last axis is the series, its direction "none" */
    assert_int_equal(tu_write_file(tu_path(dir, "d.raw"), samples, n), 0);
    snprintf(text, sizeof(text),
             "NRRD0004\ntype: short\ndimension: 4\nsizes: 4 3 2 5\nendian: little\n"
             "encoding: raw\ndata file: d.raw\n");
    snprintf(path, sizeof(path), "%s", vf_write_parts(dir, "d.nhdr", text, NULL, 0));
    check_series(path, "axis 3");

    /* byte skip -1: the series is the data file's last bytes */
    memmove(samples + 7, samples, n);
    memcpy(samples, "junk..\n", 7);
    assert_int_equal(tu_write_file(tu_path(dir, "e.raw"), samples, n + 7), 0);
    snprintf(text, sizeof(text),
             "NRRD0004\ntype: short\ndimension: 4\nsizes: 4 3 2 5\nendian: little\n"
             "encoding: raw\nbyte skip: -1\ndata file: e.raw\n");
    snprintf(path, sizeof(path), "%s", vf_write_parts(dir, "e.nhdr", text, NULL, 0));
    check_series(path, "axis 3");
    tu_rmtree(dir);
}

/* A gzipped series cut inside volume 3: the reader gives volumes 0..2,
   says where volume 3 ends early, and starts over for the next read. And
   every allocation failure of opening and reading is SW_ERR_NOMEM, with
   nothing leaked. */
static void test_series_reader_failures(void **state)
{
    const char *dir = tu_tmpdir();
    static uint8_t buf[352 + NT * VF_NV * 2];
    const int16_t four = 4, nt = NT;
    size_t n = vf_nifti_header(buf, 4, 16, SW_LITTLE_ENDIAN, 1, 0), zlen;
    uint8_t *z;
    char path[4096];
    sw_series *s = NULL;
    sw_volume *v = NULL;
    unsigned k;
    long fail_at;
    (void)state;
    vf_put_swapped(buf + 40, &four, 2, SW_LITTLE_ENDIAN);
    vf_put_swapped(buf + 48, &nt, 2, SW_LITTLE_ENDIAN);
    n += put_series(buf + n);
    /* the stream of 3.5 volumes, its end and checksum as gzip writes them */
    z = vf_pack(buf, 352 + (size_t)(3.5 * VF_NV * 2), 1, &zlen);
    snprintf(path, sizeof(path), "%s", tu_path(dir, "cut.nii.gz"));
    assert_int_equal(tu_write_file(path, z, zlen), 0);
    free(z);
    assert_int_equal(sw_series_open(ctx, path, NULL, &s, NULL), SW_OK);
    for (k = 0; k < 3; k++) {
        assert_int_equal(sw_series_read(s, k, &v), SW_OK);
        check_samples(v, path, k);
        sw_volume_destroy(v);
    }
    v = NULL;
    assert_int_equal(sw_series_read(s, 3, &v), SW_ERR_FORMAT);
    assert_null(v);
    assert_non_null(strstr(sw_context_error(ctx), "ends early"));
    assert_int_equal(sw_series_read(s, 1, &v), SW_OK);
    check_samples(v, path, 1);
    sw_volume_destroy(v);
    sw_series_destroy(s);
    sw_series_destroy(NULL);

    /* a detached header whose gzipped data file is missing: both named */
    snprintf(path, sizeof(path), "%s",
             vf_write_parts(dir, "m.nhdr",
                            "NRRD0004\ntype: short\ndimension: 4\nsizes: 4 3 2 5\n"
                            "endian: little\nencoding: gzip\ndata file: m.raw.gz\n",
                            NULL, 0));
    s = NULL;
    assert_int_equal(sw_series_open(ctx, path, NULL, &s, NULL), SW_ERR_OPEN);
    assert_null(s);
    assert_non_null(strstr(sw_context_error(ctx), "m.raw.gz"));
    assert_non_null(strstr(sw_context_error(ctx), "(the data file of "));

    z = vf_pack(buf, n, 1, &zlen);
    snprintf(path, sizeof(path), "%s", tu_path(dir, "s.nii.gz"));
    assert_int_equal(tu_write_file(path, z, zlen), 0);
    free(z);
    for (fail_at = 1; fail_at < 40; fail_at++) {
        tu_counter c;
        sw_allocator a;
        sw_context *fctx;
        sw_status st;
        memset(&c, 0, sizeof(c));
        c.fail_at = fail_at;
        a = tu_counting_allocator(&c);
        assert_int_equal(sw_context_create(&a, &fctx), SW_OK);
        s = NULL;
        st = sw_series_open(fctx, path, NULL, &s, NULL);
        for (k = 0; st == SW_OK && k < NT; k++) {
            v = NULL;
            st = sw_series_read(s, k, &v);
            if (st == SW_OK)
                check_samples(v, path, k);
            sw_volume_destroy(v);
        }
        assert_true(st == SW_OK || st == SW_ERR_NOMEM);
        sw_series_destroy(s);
        sw_context_destroy(fctx);
        assert_int_equal(c.allocs, c.releases);
        if (st == SW_OK)
            break;
    }
    assert_true(fail_at < 40); /* it did end by succeeding */
    tu_rmtree(dir);
}

/* The series' volumes of a 3-D file: only volume 0, and a raw file too. */
static void test_one_volume(void **state)
{
    const char *dir = tu_tmpdir();
    uint8_t buf[VF_NV];
    sw_open_options o;
    sw_file_info info;
    sw_volume *v = NULL;
    (void)state;
    vf_put_samples(buf, SW_UINT8, SW_LITTLE_ENDIAN);
    assert_int_equal(tu_write_file(tu_path(dir, "a_4x3x2_uint8.raw"), buf, VF_NV), 0);
    sw_open_options_init(&o);
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "a_4x3x2_uint8.raw"), &o, &v, &info),
                     SW_OK);
    assert_int_equal(info.volumes, 1);
    assert_string_equal(info.series_axis, "");
    sw_volume_destroy(v);
    v = NULL;
    o.volume = 1;
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "a_4x3x2_uint8.raw"), &o, &v, NULL),
                     SW_ERR_INVALID);
    assert_null(v);
    assert_non_null(strstr(sw_context_error(ctx), "volume 1 asked for"));
    tu_rmtree(dir);
}

/* Whether prog runs here; the test is skipped if not. */
static void need(char *const argv[])
{
    char *out = NULL, *err = NULL;
    if (!tu_exists(argv[0]) || tu_run(argv, &out, &err) != 0) {
        free(out);
        free(err);
        skip();
    }
    free(out);
    free(err);
}

/* Volume k of a series against the 3-D file of it: every sample. */
static void check_against(const char *series, unsigned k, const char *single)
{
    sw_open_options o;
    sw_volume *a = NULL, *b = NULL;
    sw_volume_desc da, db;
    uint32_t x, y, z;
    sw_open_options_init(&o);
    o.volume = k;
    if (sw_volume_open(ctx, series, &o, &a, NULL) != SW_OK)
        fail_msg("%s volume %u: %s", series, k, sw_context_error(ctx));
    if (sw_volume_open(ctx, single, NULL, &b, NULL) != SW_OK)
        fail_msg("%s: %s", single, sw_context_error(ctx));
    sw_volume_get_desc(a, &da);
    sw_volume_get_desc(b, &db);
    assert_memory_equal(da.dims, db.dims, sizeof(da.dims));
    for (z = 0; z < da.dims[2]; z++)
        for (y = 0; y < da.dims[1]; y++)
            for (x = 0; x < da.dims[0]; x++)
                if (sw_volume_sample(a, x, y, z) != sw_volume_sample(b, x, y, z))
                    fail_msg("%s volume %u (%u,%u,%u): %g, %s has %g", series, k, x, y, z,
                             sw_volume_sample(a, x, y, z), single,
                             sw_volume_sample(b, x, y, z));
    sw_volume_destroy(a);
    sw_volume_destroy(b);
}

/* nibabel writes a 4-D int16 series (.nii and .nii.gz) and each of its
   volumes as a 3-D file. */
static void test_nibabel_series(void **state)
{
    static const char script[] =
        "import sys, numpy as np, nibabel as nib\n"
        "d = sys.argv[1]\n"
        "a = (np.arange(6 * 5 * 4 * 3) * 37 % 3001 - 1000).reshape((6, 5, 4, 3), order='F')\n"
        "a = a.astype(np.int16)\n"
        "img = nib.Nifti1Image(a, np.diag([2.0, 2.0, 3.0, 1.0]))\n"
        "nib.save(img, d + '/s.nii'); nib.save(img, d + '/s.nii.gz')\n"
        "for k in range(3):\n"
        "    nib.save(nib.Nifti1Image(a[..., k], img.affine), '%s/v%d.nii' % (d, k))\n";
    char *argv[] = {(char *)PYTHON, (char *)"-c", (char *)"import nibabel", NULL, NULL};
    char *out = NULL, *err = NULL, series[4096], single[4096];
    const char *dir;
    unsigned k, gz;
    sw_file_info info;
    sw_volume *v;
    (void)state;
    need(argv);
    dir = tu_tmpdir();
    argv[2] = (char *)script;
    argv[3] = (char *)dir;
    if (tu_run(argv, &out, &err) != 0)
        fail_msg("nibabel's writer failed: %s", err);
    free(out);
    free(err);
    for (gz = 0; gz < 2; gz++) {
        snprintf(series, sizeof(series), "%s/s.nii%s", dir, gz ? ".gz" : "");
        assert_int_equal(sw_volume_open(ctx, series, NULL, &v, &info), SW_OK);
        assert_int_equal(info.volumes, 3);
        sw_volume_destroy(v);
        for (k = 0; k < 3; k++) {
            snprintf(single, sizeof(single), "%s/v%u.nii", dir, k);
            check_against(series, k, single);
        }
    }
    tu_rmtree(dir);
}

/* teem's unu makes a 4-D NRRD (gzip, kinds with time last) from raw
   samples, and slices volume k out of it as a 3-D one. */
static void test_unu_series(void **state)
{
    char *argv[24] = {(char *)UNU, (char *)"about", NULL};
    char raw[4096], series[4096], single[4096], pos[16];
    static uint8_t samples[NT * VF_NV * 2];
    char *out = NULL, *err = NULL;
    const char *dir;
    unsigned k;
    (void)state;
    need(argv);
    dir = tu_tmpdir();
    assert_int_equal(tu_write_file(tu_path(dir, "s.raw"), samples, put_series(samples)), 0);
    snprintf(raw, sizeof(raw), "%s", tu_path(dir, "s.raw"));
    snprintf(series, sizeof(series), "%s", tu_path(dir, "s.nrrd"));
    {
        char *make[] = {(char *)UNU, "make",   "-i",     raw,    "-t",  "short",
                        "-s",        "4",      "3",      "2",    "5",   "-k",
                        "domain",    "domain", "domain", "time", "-en", "little",
                        "-e",        "gzip",   "-o",     series, NULL};
        if (tu_run(make, &out, &err) != 0)
            fail_msg("unu make failed: %s", err);
        free(out);
        free(err);
    }
    for (k = 0; k < NT; k++) {
        char *slice[] = {(char *)UNU, "slice", "-i", series, "-a", "3",
                         "-p",        pos,     "-o", single, NULL};
        snprintf(pos, sizeof(pos), "%u", k);
        snprintf(single, sizeof(single), "%s/v%u.nrrd", dir, k);
        if (tu_run(slice, &out, &err) != 0)
            fail_msg("unu slice failed: %s", err);
        free(out);
        free(err);
        check_against(series, k, single);
        check_volume(series, k, "kind time");
    }
    tu_rmtree(dir);
}

/* Debian's python3-dipy ships small diffusion data sets (4-D NIfTI, one
   volume a gradient direction) and 3-D ones: each opens, and a series'
   last volume reads through sw_series. */
static void test_dipy_files(void **state)
{
    static const char *const names[] = {
        "small_64D.nii",    "small_25.nii.gz",  "small_101D.nii.gz", "S0_10slices.nii.gz",
        "aniso_vox.nii.gz", "func_coef.nii.gz", "test_piesno.nii.gz"};
    static const uint32_t volumes[] = {65, 26, 102, 1, 1, 45, 1};
    size_t i, found = 0;
    (void)state;
    for (i = 0; i < sizeof(names) / sizeof(names[0]); i++) {
        char path[512];
        sw_series *s = NULL;
        sw_volume *v = NULL;
        sw_file_info info;
        snprintf(path, sizeof(path), "/usr/lib/python3/dist-packages/dipy/data/files/%s",
                 names[i]);
        if (!tu_exists(path))
            continue;
        found++;
        if (sw_series_open(ctx, path, NULL, &s, &info) != SW_OK ||
            sw_series_read(s, info.volumes - 1, &v) != SW_OK)
            fail_msg("%s: %s", path, sw_context_error(ctx));
        assert_int_equal(info.volumes, volumes[i]);
        assert_int_equal(info.format, SW_FORMAT_NIFTI);
        sw_volume_destroy(v);
        sw_series_destroy(s);
    }
    if (found == 0)
        skip(); /* no python3-dipy here */
}

/* A format not read, by its first bytes in a file whose name says
   nothing: refused as SW_ERR_UNSUPPORTED naming the format and the
   converter, never "the name does not end in .raw". */
static void check_foreign(const char *dir, const char *name, const void *bytes, size_t len,
                          int gzip, const char *format, const char *converter)
{
    const char *path = tu_path(dir, name);
    sw_volume *v = NULL;
    const char *err;
    if (gzip) {
        size_t zlen;
        uint8_t *z = vf_pack(bytes, len, 1, &zlen);
        assert_int_equal(tu_write_file(path, z, zlen), 0);
        free(z);
    } else {
        assert_int_equal(tu_write_file(path, bytes, len), 0);
    }
    assert_int_equal(sw_volume_open(ctx, path, NULL, &v, NULL), SW_ERR_UNSUPPORTED);
    assert_null(v);
    err = sw_context_error(ctx);
    if (strstr(err, format) == NULL || strstr(err, converter) == NULL ||
        strstr(err, name) == NULL)
        fail_msg("%s: \"%s\", want %s and %s", name, err, format, converter);
}

static void test_foreign_formats(void **state)
{
    /* MGH: version 1, 4 x 3 x 2 x 1 voxels, type 0 (uchar), big endian */
    static const uint8_t mgh[32] = {0, 0, 0, 1, 0, 0, 0, 4, 0, 0, 0, 3,
                                    0, 0, 0, 2, 0, 0, 0, 1, 0, 0, 0, 0};
    static const char vtk[] = "# vtk DataFile Version 3.0\nvolume\nBINARY\n";
    static const char vtkxml[] = "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\">\n";
    uint8_t dicom[256];
    const char *dir = tu_tmpdir();
    sw_volume *v = NULL;
    (void)state;
    memset(dicom, 0, sizeof(dicom));
    memcpy(dicom + 128, "DICM", 4);
    check_foreign(dir, "IM0001", dicom, sizeof(dicom), 0, "DICOM", "dcm2niix");
    check_foreign(dir, "slice.dcm", "x", 1, 0, "DICOM", "dcm2niix");
    check_foreign(dir, "brain", mgh, sizeof(mgh), 0, "MGH", "mri_convert");
    check_foreign(dir, "brain.mgz", mgh, sizeof(mgh), 1, "MGH/MGZ", "mri_convert");
    check_foreign(dir, "brainz", mgh, sizeof(mgh), 1, "MGH", "nibabel");
    check_foreign(dir, "t1.mnc", "CDF\001\0\0\0\0", 8, 0, "MINC 1", "mnc2nii");
    check_foreign(dir, "t1", "CDF\002\0\0\0\0", 8, 0, "netCDF", "mnc2nii");
    check_foreign(dir, "t2.mnc", "\211HDF\r\n\032\n\0\0", 10, 0, "MINC 2", "mnc2nii");
    check_foreign(dir, "vol", vtk, sizeof(vtk) - 1, 0, "VTK", "MetaImage");
    check_foreign(dir, "vol2", vtkxml, sizeof(vtkxml) - 1, 0, "VTK", "NRRD");

    /* a name that describes raw samples wins over any first bytes */
    {
        uint8_t raw[VF_NV];
        memset(raw, 0, sizeof(raw));
        memcpy(raw, "CDF\001", 4);
        assert_int_equal(tu_write_file(tu_path(dir, "a_4x3x2_uint8.raw"), raw, VF_NV), 0);
        assert_int_equal(sw_volume_open(ctx, tu_path(dir, "a_4x3x2_uint8.raw"), NULL, &v, NULL),
                         SW_OK);
        sw_volume_destroy(v);
    }
    /* and bytes of no known format keep the name's complaint */
    assert_int_equal(tu_write_file(tu_path(dir, "mystery"), "abcdefgh", 8), 0);
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "mystery"), NULL, &v, NULL),
                     SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "does not end in .raw"));
    tu_rmtree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nifti_series),   cmocka_unit_test(test_nrrd_series),
        cmocka_unit_test(test_one_volume),     cmocka_unit_test(test_series_reader_failures),
        cmocka_unit_test(test_nibabel_series), cmocka_unit_test(test_unu_series),
        cmocka_unit_test(test_dipy_files),     cmocka_unit_test(test_foreign_formats),
    };
    return cmocka_run_group_tests(tests, tu_context_setup, tu_context_teardown);
}
