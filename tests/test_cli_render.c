/*
 * test_cli_render.c - the shearwarp program's rendering options, run as a
 * user would: statistics, quality levels, warp filters, instruction sets,
 * normals, the axis blend, and a turntable's statistics file.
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

/* The demo with --stats -: one JSON object on one line, every key in it. */
static void check_stats_json(const char *out)
{
    static const char *keys[] = {
        "\"classify_ms\":",        "\"encode_ms\":", "\"render_ms\":[",
        "\"render_ms_median\":",   "\"voxels\":",    "\"nontransparent_voxels\":",
        "\"rle_bytes\":",          "\"threads\":",   "\"frames\":1,",
        "\"composite\":\"float\"", "\"width\":96,",  "\"height\":64,",
        "\"ruler_length\":",       "\"isa\":\""};
    cli_result r;
    size_t i;

    r = cli_run("--demo", "--size", "96x64", "--composite", "float", "-o", out, "--stats", "-",
                NULL);
    assert_int_equal(r.status, 0);
    cli_check_png_size(out, 96, 64);
    /* one JSON object, on one line */
    assert_true(r.out[0] == '{');
    assert_non_null(strstr(r.out, "}\n"));
    assert_true(strchr(r.out, '\n') == r.out + strlen(r.out) - 1);
    for (i = 0; i < sizeof(keys) / sizeof(keys[0]); i++)
        if (strstr(r.out, keys[i]) == NULL)
            fail_msg("stats lack %s: %s", keys[i], r.out);
    cli_done(&r);
}

/* The quality modes render too. */
static void check_quality_levels(const char *out)
{
    cli_result r;

    r = cli_run("--demo", "--size", "48x40", "--quality", "high", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    cli_check_png_size(out, 48, 40);
    cli_done(&r);
    r = cli_run("--demo", "--size", "48x40", "--slice-samples", "3", "--threads", "2", "-o",
                out, NULL);
    assert_int_equal(r.status, 0);
    cli_check_png_size(out, 48, 40);
    cli_done(&r);
    r = cli_run("--demo", "--size", "48x40", "--quality", "best", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    cli_check_png_size(out, 48, 40);
    cli_done(&r);
    r = cli_run("--demo", "--size", "48x40", "--supersample", "3", "--slice-samples", "2",
                "--threads", "2", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    cli_check_png_size(out, 48, 40);
    cli_done(&r);
}

/* The bilinear warp renders, and not the cubic default's picture; so do
   the other filters, instruction sets, normals and the axis blend, each
   checked against out, the default's picture. */
static void check_warp_isa_normals(const char *dir, const char *out)
{
    cli_result r;
    char bilinear[1024];

    snprintf(bilinear, sizeof(bilinear), "%s", tu_path(dir, "bilinear.png"));
    r = cli_run("--demo", "--size", "48x40", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    r = cli_run("--demo", "--size", "48x40", "--warp-filter", "bilinear", "-o", bilinear, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    cli_check_png_size(bilinear, 48, 40);
    assert_false(cli_same_pixels(out, bilinear));
    /* so does Catmull-Rom, a picture of its own */
    {
        char sharp[1024];
        snprintf(sharp, sizeof(sharp), "%s", tu_path(dir, "catmull-rom.png"));
        r = cli_run("--demo", "--size", "48x40", "--warp-filter", "catmull-rom", "-o", sharp,
                    NULL);
        assert_int_equal(r.status, 0);
        cli_done(&r);
        cli_check_png_size(sharp, 48, 40);
        assert_false(cli_same_pixels(out, sharp));
        assert_false(cli_same_pixels(bilinear, sharp));
        assert_int_equal(remove(sharp), 0);
    }
    assert_int_equal(remove(bilinear), 0);
    r = cli_run("--demo", "--warp-filter", "lanczos", "-o", bilinear, NULL);
    cli_assert_error(&r, 64, "--warp-filter 'lanczos'");
    cli_done(&r);
    /* the baseline loops: the default's picture, to the byte */
    r = cli_run("--demo", "--size", "48x40", "--isa", "baseline", "-o", bilinear, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    assert_true(cli_same_pixels(out, bilinear));
    assert_int_equal(remove(bilinear), 0);
    r = cli_run("--demo", "--isa", "sse9", "-o", bilinear, NULL);
    cli_assert_error(&r, 64, "--isa 'sse9'");
    cli_done(&r);
    /* sharp normals shade otherwise; central ones are the default */
    r = cli_run("--demo", "--size", "48x40", "--normals", "sharp", "-o", bilinear, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    assert_false(cli_same_pixels(out, bilinear));
    r = cli_run("--demo", "--size", "48x40", "--normals", "central", "-o", bilinear, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    assert_true(cli_same_pixels(out, bilinear));
    r = cli_run("--demo", "--normals", "sobel", "-o", bilinear, NULL);
    cli_assert_error(&r, 64, "--normals 'sobel'");
    cli_done(&r);
    /* the blend across the axis switch: the default's picture away
       from it, another within DEG of it */
    r = cli_run("--demo", "--size", "48x40", "--axis-blend", "2", "-o", bilinear, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    assert_true(cli_same_pixels(out, bilinear));
    {
        char plain[1024];
        snprintf(plain, sizeof(plain), "%s", tu_path(dir, "plain44.png"));
        r = cli_run("--demo", "--size", "48x40", "--azimuth", "44", "-o", plain, NULL);
        assert_int_equal(r.status, 0);
        cli_done(&r);
        r = cli_run("--demo", "--size", "48x40", "--azimuth", "44", "--axis-blend", "2", "-o",
                    bilinear, NULL);
        assert_int_equal(r.status, 0);
        cli_done(&r);
        assert_false(cli_same_pixels(plain, bilinear));
        assert_int_equal(remove(plain), 0);
    }
    r = cli_run("--demo", "--axis-blend", "12", "-o", bilinear, NULL);
    cli_assert_error(&r, 64, "--axis-blend '12'");
    cli_done(&r);
    r = cli_run("--demo", "--axis-blend", "-1", "-o", bilinear, NULL);
    cli_assert_error(&r, 64, "--axis-blend '-1'");
    cli_done(&r);
    assert_int_equal(remove(bilinear), 0);
}

/* Near 45 degrees the default (--quality normal, --slice-samples auto)
   takes a sample between slices, and --quality fast does not. */
static void check_slices_near_45(const char *dir, const char *out)
{
    cli_result r;
    char other[1024];

    snprintf(other, sizeof(other), "%s", tu_path(dir, "other.png"));
    r = cli_run("--demo", "--size", "48x40", "--azimuth", "44", "--elevation", "0", "-o", out,
                NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    r = cli_run("--demo", "--size", "48x40", "--azimuth", "44", "--elevation", "0", "--quality",
                "normal", "-o", other, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    assert_true(cli_same_pixels(out, other));
    r = cli_run("--demo", "--size", "48x40", "--azimuth", "44", "--elevation", "0",
                "--slice-samples", "auto", "-o", other, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    assert_true(cli_same_pixels(out, other));
    r = cli_run("--demo", "--size", "48x40", "--azimuth", "44", "--elevation", "0", "--quality",
                "fast", "-o", other, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    assert_false(cli_same_pixels(out, other));
    assert_int_equal(remove(other), 0);
}

/* A turntable and a stats file. */
static void check_turntable_stats(const char *dir)
{
    char out[1024], stats[1024];
    char *json;
    cli_result r;

    snprintf(out, sizeof(out), "%s", tu_path(dir, "f_%03d.png"));
    snprintf(stats, sizeof(stats), "%s", tu_path(dir, "s.json"));
    r = cli_run("--demo", "--size", "40x30", "--frames", "3", "--step", "10", "-o", out,
                "--stats", stats, "--threads", "1", NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    cli_check_png_size(tu_path(dir, "f_000.png"), 40, 30);
    cli_check_png_size(tu_path(dir, "f_002.png"), 40, 30);
    assert_false(tu_exists(tu_path(dir, "f_003.png")));
    json = tu_read_file(stats, NULL);
    assert_non_null(json);
    assert_non_null(strstr(json, "\"frames\":3,"));
    assert_non_null(strstr(json, "\"composite\":\"ruler\""));
    /* three numbers in render_ms */
    {
        const char *a = strstr(json, "\"render_ms\":[");
        int commas = 0;
        assert_non_null(a);
        for (a += 13; *a && *a != ']'; a++)
            commas += *a == ',';
        assert_int_equal(commas, 2);
    }
    free(json);
}

static void test_demo_and_stats(void **state)
{
    const char *dir = *state;
    char out[1024];

    snprintf(out, sizeof(out), "%s", tu_path(dir, "demo.png"));
    check_stats_json(out);
    check_quality_levels(out);
    check_warp_isa_normals(dir, out);
    check_slices_near_45(dir, out);
    check_turntable_stats(dir);
    assert_int_equal(tu_count_entries(dir), 5); /* demo.png, 3 frames, s.json */
}

/* The default's lines on stderr: a constant volume's warning, NaN voxels'
   count, a label atlas's colouring and how to choose otherwise; info's
   percentiles and default. */
static void test_default_messages(void **state)
{
    const char *dir = *state;
    static const uint8_t zeros[16 * 16 * 16];
    float f[8 * 8 * 8];
    const char *aal = "/usr/share/mricron/templates/aal.nii.gz";
    char in[512], out[512];
    cli_result r;
    size_t i;

    snprintf(out, sizeof(out), "%s", tu_path(dir, "x.png"));
    snprintf(in, sizeof(in), "%s", tu_path(dir, "zero_16x16x16_uint8.raw"));
    assert_int_equal(tu_write_file(in, zeros, sizeof(zeros)), 0);
    r = cli_run(in, "--size", "32x32", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "shearwarp: warning: every voxel of"));
    assert_non_null(strstr(r.err, "is 0: the picture is empty\n"));
    cli_done(&r);
    r = cli_run("info", in, NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "default:   empty: every voxel is 0\n"));
    cli_done(&r);

    for (i = 0; i < 8 * 8 * 8; i++)
        f[i] = i % 5 == 0 ? NAN : (float)(i % 8);
    snprintf(in, sizeof(in), "%s", tu_path(dir, "nan_8x8x8_float32.raw"));
    assert_int_equal(tu_write_file(in, f, sizeof(f)), 0);
    r = cli_run(in, "--size", "32x32", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "shearwarp: 103 voxels of"));
    assert_non_null(strstr(r.err, "are NaN or infinite"));
    assert_non_null(strstr(r.err, "(--nan-value V to choose)\n"));
    cli_done(&r);
    r = cli_run(in, "--size", "32x32", "--nan-value", "3", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    cli_done(&r);
    r = cli_run("info", in, "--nan-value", "3", NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "non-finite: 103 voxels (NaN or infinite), read as 3"));
    assert_non_null(strstr(r.out, "percentiles of the voxels above it:\n  1% "));
    assert_non_null(strstr(r.out, "default:   ramp "));
    cli_done(&r);
    r = cli_run(in, "--nan-value", "nan", "-o", out, NULL);
    cli_assert_error(&r, 64, "--nan-value 'nan': expected a finite number");
    cli_done(&r);

    if (!tu_exists(aal))
        return;
    r = cli_run(aal, "--size", "32x32", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "looks like labels (116 distinct values besides 0)"));
    assert_non_null(strstr(r.err, "--tf, --window or --labels FILE to choose\n"));
    assert_true(strchr(r.err, '\n') == r.err + strlen(r.err) - 1); /* one line */
    cli_done(&r);
    r = cli_run(aal, "--size", "32x32", "--window", "50", "--level", "60", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    cli_done(&r);
    r = cli_run("info", aal, NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "default:   labels: 116 distinct values besides 0"));
    cli_done(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_demo_and_stats, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_default_messages, cli_setup, cli_teardown),
    };
    return cmocka_run_group_tests_name("cli_render", tests, NULL, NULL);
}
