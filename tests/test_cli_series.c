/*
 * test_cli_series.c - the shearwarp program on a 4-D file, as a user runs
 * it: --volume N draws the picture of volume N's own 3-D file;
 * --time-series draws one frame a volume through an output pattern (a
 * frame range and --volume-step choosing some), each with the view held
 * and the transfer function of volume 0; the errors name the volume, the
 * count and the frames; info tells the volumes; a DICOM file is named.
 *
 * The files are NRRD, written here from teem's format description
 * (teem.sourceforge.net/nrrd/format.html): a ball that moves along x
 * from volume to volume.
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

#include "cli_run.h"
#include "testutil.h"

#define N 16 /* voxels a side */
#define NT 4 /* volumes       */

/* Volume k's voxel: a ball of radius 5 around (4 + 2.5 k, 8, 8), its
   value falling from 250 at the centre. */
static uint8_t ball(unsigned k, unsigned x, unsigned y, unsigned z)
{
    const double cx = 4 + 2.5 * k,
                 d = sqrt((x - cx) * (x - cx) + (y - 8.0) * (y - 8.0) + (z - 8.0) * (z - 8.0));
    return d < 5 ? (uint8_t)(250 - 40 * d) : 0;
}

static void put_volume(uint8_t *dst, unsigned k)
{
    unsigned x, y, z;
    for (z = 0; z < N; z++)
        for (y = 0; y < N; y++)
            for (x = 0; x < N; x++)
                dst[(z * N + y) * N + x] = ball(k, x, y, z);
}

/* dir/s.nrrd, the series (volumes along the last axis, kind time), and
   dir/vK.nrrd, each volume on its own. */
static void write_files(const char *dir)
{
    static const char series[] = "NRRD0004\ntype: uint8\ndimension: 4\nsizes: 16 16 16 4\n"
                                 "kinds: domain domain domain time\nencoding: raw\n\n";
    static const char single[] = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 16 16 16\n"
                                 "encoding: raw\n\n";
    static uint8_t buf[sizeof(series) + NT * N * N * N];
    char name[16];
    unsigned k;
    memcpy(buf, series, sizeof(series) - 1);
    for (k = 0; k < NT; k++)
        put_volume(buf + sizeof(series) - 1 + (size_t)k * N * N * N, k);
    assert_int_equal(
        tu_write_file(tu_path(dir, "s.nrrd"), buf, sizeof(series) - 1 + NT * N * N * N), 0);
    for (k = 0; k < NT; k++) {
        memcpy(buf, single, sizeof(single) - 1);
        put_volume(buf + sizeof(single) - 1, k);
        snprintf(name, sizeof(name), "v%u.nrrd", k);
        assert_int_equal(tu_write_file(tu_path(dir, name), buf, sizeof(single) - 1 + N * N * N),
                         0);
    }
}

/* dir/name, in a buffer of the caller's. */
static const char *at(char *buf, size_t size, const char *dir, const char *name)
{
    snprintf(buf, size, "%s/%s", dir, name);
    return buf;
}

static void test_volume_option(void **state)
{
    const char *dir = *state;
    char s[1024], v[1024], a[1024], b[1024], name[32];
    unsigned k;
    cli_result r;
    write_files(dir);
    at(s, sizeof(s), dir, "s.nrrd");
    for (k = 0; k < NT; k += 3) {
        char num[8];
        snprintf(num, sizeof(num), "%u", k);
        snprintf(name, sizeof(name), "v%u.nrrd", k);
        r = cli_run(s, "--volume", num, "--size", "64x64", "-o", at(a, sizeof(a), dir, "a.png"),
                    NULL);
        assert_int_equal(r.status, 0);
        cli_done(&r);
        r = cli_run(at(v, sizeof(v), dir, name), "--size", "64x64", "-o",
                    at(b, sizeof(b), dir, "b.png"), NULL);
        assert_int_equal(r.status, 0);
        cli_done(&r);
        if (!cli_same_pixels(a, b))
            fail_msg("--volume %u differs from the picture of %s", k, name);
    }
    /* the ball moved: volume 3 is not volume 0 */
    r = cli_run(s, "--size", "64x64", "-o", at(b, sizeof(b), dir, "b.png"), NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    assert_false(cli_same_pixels(a, b));

    r = cli_run(s, "--volume", "4", "-o", a, NULL);
    cli_assert_error(&r, 65, "volume 4 asked for, but the file holds 4 volumes (0..3)");
    cli_done(&r);
    r = cli_run(s, "--volume", "x", "-o", a, NULL);
    cli_assert_error(&r, 64, "--volume 'x': expected a whole number");
    cli_done(&r);

    r = cli_run("info", s, "--volume", "2", NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "volumes:   4 along axis 3, kind time; this is volume 2"));
    cli_done(&r);
}

static void test_time_series(void **state)
{
    const char *dir = *state;
    char s[1024], pat[1024], frame[1024], v[1024], b[1024], name[32];
    unsigned k;
    cli_result r;
    write_files(dir);
    at(s, sizeof(s), dir, "s.nrrd");
    at(pat, sizeof(pat), dir, "f_%02d.png");

    /* a fixed transfer function: frame k is volume k's own picture */
    r = cli_run(s, "--time-series", "--window", "200", "--level", "120", "--size", "64x64",
                "-o", pat, NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "-frames:v 4 "));
    cli_done(&r);
    for (k = 0; k < NT; k++) {
        snprintf(name, sizeof(name), "f_%02u.png", k);
        at(frame, sizeof(frame), dir, name);
        snprintf(name, sizeof(name), "v%u.nrrd", k);
        r = cli_run(at(v, sizeof(v), dir, name), "--window", "200", "--level", "120", "--size",
                    "64x64", "-o", at(b, sizeof(b), dir, "b.png"), NULL);
        assert_int_equal(r.status, 0);
        cli_done(&r);
        if (!cli_same_pixels(frame, b))
            fail_msg("frame %u differs from the picture of %s", k, name);
    }
    assert_false(tu_exists(at(frame, sizeof(frame), dir, "f_04.png")));

    /* the default transfer function is volume 0's, for every frame */
    r = cli_run(s, "--time-series", "--size", "64x64", "-o",
                at(pat, sizeof(pat), dir, "d_%02d.png"), "--quiet", NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    r = cli_run(s, "--volume", "0", "--size", "64x64", "-o", at(b, sizeof(b), dir, "b.png"),
                NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    assert_true(cli_same_pixels(at(frame, sizeof(frame), dir, "d_00.png"), b));

    /* every second volume, then only the second frame of that */
    r = cli_run(s, "--time-series", "--volume-step", "2", "--window", "200", "--level", "120",
                "--size", "64x64", "--frame-range", "1:1", "-o",
                at(pat, sizeof(pat), dir, "g_%d.png"), "--stats", "-", "--stats-per-frame",
                NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "{\"frame\":1,\"file\":"));
    assert_non_null(strstr(r.out, ",\"volume\":2}\n"));
    cli_done(&r);
    assert_false(tu_exists(at(frame, sizeof(frame), dir, "g_0.png")));
    assert_false(tu_exists(at(frame, sizeof(frame), dir, "g_2.png")));
    assert_true(cli_same_pixels(at(frame, sizeof(frame), dir, "g_1.png"),
                                at(b, sizeof(b), dir, "f_02.png")));
    {
        /* its image's view names the volume */
        size_t len;
        char *bytes = cli_read_bytes(frame, &len);
        assert_true(cli_contains(bytes, len, "; volume 2"));
        free(bytes);
    }
}

static void test_series_errors(void **state)
{
    const char *dir = *state;
    char s[1024], pat[1024], out[1024], v[1024];
    cli_result r;
    write_files(dir);
    at(s, sizeof(s), dir, "s.nrrd");
    at(pat, sizeof(pat), dir, "f_%02d.png");

    r = cli_run(s, "--time-series", "--frame-range", "3:5", "-o", pat, NULL);
    cli_assert_error(&r, 64, "--frame-range 3:5: the series of ");
    assert_non_null(strstr(r.err, "has frames 0..3 (4 volumes)"));
    cli_done(&r);
    assert_false(tu_exists(at(out, sizeof(out), dir, "f_03.png")));
    r = cli_run(s, "--time-series", "-o", at(out, sizeof(out), dir, "one.png"), NULL);
    cli_assert_error(&r, 64, "--time-series writes a frame a volume, so the name must be a");
    cli_done(&r);
    r = cli_run(s, "--time-series", "--turntable", "4", "-o", pat, NULL);
    cli_assert_error(&r, 64, "not with --turntable, --frames or --step");
    cli_done(&r);
    r = cli_run(s, "--time-series", "--volume", "1", "-o", pat, NULL);
    cli_assert_error(&r, 64, "give one or the other");
    cli_done(&r);
    r = cli_run(s, "--volume-step", "2", "-o", out, NULL);
    cli_assert_error(&r, 64, "--volume-step needs --time-series");
    cli_done(&r);
    r = cli_run(s, "--time-series", "--volume-step", "0", "-o", pat, NULL);
    cli_assert_error(&r, 64, "--volume-step '0': expected a whole number 1..");
    cli_done(&r);
    r = cli_run("--demo", "--volume", "1", "-o", out, NULL);
    cli_assert_error(&r, 64, "--volume is for the volumes of a 4-D INPUT; --demo has one");
    cli_done(&r);
    r = cli_run("--demo", "--time-series", "-o", pat, NULL);
    cli_assert_error(&r, 64, "--time-series is for the volumes of a 4-D INPUT");
    cli_done(&r);
    r = cli_run(s, "--time-series", "-o", "-", NULL);
    cli_assert_error(&r, 64, "-o '-': --time-series writes a frame a volume");
    cli_done(&r);
    r = cli_run("info", s, "--time-series", NULL);
    cli_assert_error(&r, 64, "info reads one volume: --volume N, not --time-series");
    cli_done(&r);
    /* a 3-D file is a series of one */
    r = cli_run(at(v, sizeof(v), dir, "v1.nrrd"), "--volume", "1", "-o", out, NULL);
    cli_assert_error(&r, 65, "volume 1 asked for, but the file holds one volume (0)");
    cli_done(&r);

    /* a DICOM file is named as such, with its converter */
    {
        uint8_t dicom[200];
        memset(dicom, 0, sizeof(dicom));
        memcpy(dicom + 128, "DICM", 4);
        assert_int_equal(tu_write_file(at(v, sizeof(v), dir, "IM_0001"), dicom, sizeof(dicom)),
                         0);
        r = cli_run(v, "-o", out, NULL);
        cli_assert_error(&r, 69, "IM_0001 is a DICOM file");
        assert_non_null(strstr(r.err, "dcm2niix"));
        cli_done(&r);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_volume_option, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_time_series, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_series_errors, cli_setup, cli_teardown),
    };
    return cmocka_run_group_tests_name("cli_series", tests, NULL, NULL);
}
