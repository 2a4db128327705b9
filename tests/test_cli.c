/*
 * test_cli.c - the shearwarp program, run as a user would: exit statuses,
 * messages, and that a failure leaves no output behind.
 * The binary is $SW_BUILD/shearwarp (SW_BUILD defaults to "build").
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

typedef struct result {
    int status;
    char *out, *err;
} result;

/* Run shearwarp with up to 31 arguments, NULL-terminated. */
static result sw(const char *first, ...)
{
    char *argv[32];
    const char *a;
    result r;
    va_list ap;
    int n = 0;
    static char bin[4096];

    snprintf(bin, sizeof(bin), "%s", tu_build_path("shearwarp"));
    argv[n++] = bin;
    va_start(ap, first);
    for (a = first; a != NULL && n < 31; a = va_arg(ap, const char *))
        argv[n++] = (char *)a;
    va_end(ap);
    argv[n] = NULL;
    r.status = tu_run(argv, &r.out, &r.err);
    assert_non_null(r.out);
    assert_non_null(r.err);
    return r;
}

static void done(result *r)
{
    free(r->out);
    free(r->err);
}

/* An error is one line starting "shearwarp: " that contains want. */
static void assert_error(const result *r, int status, const char *want)
{
    if (r->status != status || strncmp(r->err, "shearwarp: ", 11) != 0 ||
        strstr(r->err, want) == NULL || strchr(r->err, '\n') != strrchr(r->err, '\n'))
        fail_msg("status %d (want %d), stderr \"%s\" (want \"%s\")", r->status,
                 status, r->err, want);
}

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

static void test_help_and_version(void **state)
{
    static const char *opts[] = {
        "--dims", "--type", "--endian", "--header-bytes", "--spacing",
        "--max-voxels", "--demo", "--tf", "--min-opacity", "--max-opacity",
        "--composite", "--azimuth", "--elevation", "--roll", "--zoom", "--size",
        "--shading", "--light", "--material", "--background", "--frames",
        "--step", "--threads", "-o", "--stats", "--help", "--version"};
    result r;
    size_t i;
    (void)state;

    r = sw("--help", NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "Usage: shearwarp"));
    for (i = 0; i < sizeof(opts) / sizeof(opts[0]); i++)
        if (strstr(r.out, opts[i]) == NULL)
            fail_msg("--help does not mention %s", opts[i]);
    assert_string_equal(r.err, "");
    done(&r);

    r = sw("--version", NULL);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, "shearwarp 0.1.0\n");
    done(&r);
}

static void test_readme_has_help(void **state)
{
    const char *src = getenv("SW_SOURCE");
    char path[4096];
    char *readme;
    result r;
    (void)state;

    snprintf(path, sizeof(path), "%s/README.md", src && *src ? src : ".");
    readme = tu_read_file(path, NULL);
    if (readme == NULL)
        fail_msg("cannot read %s (set SW_SOURCE to the source folder)", path);
    r = sw("--help", NULL);
    if (strstr(readme, r.out) == NULL)
        fail_msg("README.md's usage section is not the --help text verbatim");
    done(&r);
    free(readme);
}

static void test_usage_errors(void **state)
{
    const char *dir = *state;
    char raw[1024], out[1024];
    result r;

    snprintf(raw, sizeof(raw), "%s", tu_path(dir, "v.raw"));
    snprintf(out, sizeof(out), "%s", tu_path(dir, "out.png"));
    assert_int_equal(tu_write_file(raw, "12345678", 8), 0);

    r = sw(raw, "--dims", "128x128", "-o", out, NULL);
    assert_error(&r, 64, "--dims");
    done(&r);
    r = sw(raw, "--dims", "2x2x2x", "-o", out, NULL);
    assert_error(&r, 64, "--dims");
    done(&r);
    r = sw(raw, "--dims", "2x-2x2", "-o", out, NULL);
    assert_error(&r, 64, "--dims");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--type", "uint12", "-o", out, NULL);
    assert_error(&r, 64, "--type 'uint12'");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--zoom", "0", "-o", out, NULL);
    assert_error(&r, 64, "--zoom");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--zoom", "1.5x", "-o", out, NULL);
    assert_error(&r, 64, "--zoom");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--header-bytes", "-1", "-o", out, NULL);
    assert_error(&r, 64, "--header-bytes");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--size", "0x10", "-o", out, NULL);
    assert_error(&r, 64, "--size");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--background", "0,0,2", "-o", out, NULL);
    assert_error(&r, 64, "--background");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--light", "0,0,0", "-o", out, NULL);
    assert_error(&r, 64, "--light");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", "--bogus", "1", "-o", out, NULL);
    assert_error(&r, 64, "unknown option '--bogus'");
    done(&r);
    r = sw(raw, "--dims", "2x2x2", NULL);
    assert_error(&r, 64, "-o");
    done(&r);
    r = sw(raw, "-o", out, NULL);
    assert_error(&r, 64, "--dims");
    done(&r);
    r = sw("--demo", raw, "-o", out, NULL);
    assert_error(&r, 64, "not both");
    done(&r);
    r = sw("--demo", "--azimuth", "nan", "-o", out, NULL);
    assert_error(&r, 64, "--azimuth");
    done(&r);
    assert_false(tu_exists(out));
    assert_int_equal(tu_count_entries(dir), 1);
}

static void test_data_errors(void **state)
{
    const char *dir = *state;
    char raw[1024], out[1024], tf[1024];
    uint8_t vox[64];
    result r;
    int i;

    for (i = 0; i < 64; i++)
        vox[i] = (uint8_t)(i * 4);
    snprintf(raw, sizeof(raw), "%s", tu_path(dir, "v.raw"));
    snprintf(out, sizeof(out), "%s", tu_path(dir, "out.png"));
    snprintf(tf, sizeof(tf), "%s", tu_path(dir, "bad.tf"));
    assert_int_equal(tu_write_file(raw, vox, sizeof(vox)), 0);

    /* dims disagree with the file size */
    r = sw(raw, "--dims", "4x4x5", "-o", out, NULL);
    assert_error(&r, 65, raw);
    assert_non_null(strstr(r.err, "64"));
    assert_non_null(strstr(r.err, "80"));
    done(&r);
    /* too large */
    r = sw(raw, "--dims", "4x4x4", "--max-voxels", "63", "-o", out, NULL);
    assert_error(&r, 65, "limit");
    done(&r);
    /* a malformed transfer function */
    assert_int_equal(tu_write_file(tf, "opacity 0 0\n# fine\nopacity 10 7\n", 31), 0);
    r = sw(raw, "--dims", "4x4x4", "--tf", tf, "-o", out, NULL);
    assert_error(&r, 65, "bad.tf:3: ");
    done(&r);
    /* missing input, missing tf */
    r = sw(tu_path(dir, "none.raw"), "--dims", "4x4x4", "-o", out, NULL);
    assert_error(&r, 66, "none.raw");
    done(&r);
    r = sw(raw, "--dims", "4x4x4", "--tf", tu_path(dir, "none.tf"), "-o", out, NULL);
    assert_error(&r, 66, "none.tf");
    done(&r);
    /* an output that cannot be created */
    r = sw(raw, "--dims", "4x4x4", "-o", tu_path(dir, "no/dir/out.png"), NULL);
    assert_error(&r, 73, "no/dir/out.png");
    done(&r);
    /* a stats file that cannot be created stops before any image */
    r = sw(raw, "--dims", "4x4x4", "-o", out, "--stats",
           tu_path(dir, "no/dir/s.json"), NULL);
    assert_error(&r, 73, "s.json");
    done(&r);
    assert_false(tu_exists(out));
    assert_int_equal(tu_count_entries(dir), 2); /* v.raw and bad.tf */

    /* and the same volume renders with sane arguments */
    r = sw(raw, "--dims", "4x4x4", "--size", "32x16", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    assert_true(tu_exists(out));
    done(&r);
}

static void check_png_size(const char *path, uint32_t w, uint32_t h)
{
    png_image img;
    memset(&img, 0, sizeof(img));
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path))
        fail_msg("%s is not a PNG: %s", path, img.message);
    assert_int_equal(img.width, w);
    assert_int_equal(img.height, h);
    png_image_free(&img);
}

static void test_demo_and_stats(void **state)
{
    static const char *keys[] = {
        "\"classify_ms\":", "\"encode_ms\":", "\"render_ms\":[",
        "\"render_ms_median\":", "\"voxels\":", "\"nontransparent_voxels\":",
        "\"rle_bytes\":", "\"threads\":", "\"frames\":1,", "\"composite\":\"float\"",
        "\"width\":96,", "\"height\":64,", "\"ruler_length\":"};
    const char *dir = *state;
    char out[1024], stats[1024];
    char *json;
    result r;
    size_t i;

    snprintf(out, sizeof(out), "%s", tu_path(dir, "demo.png"));
    r = sw("--demo", "--size", "96x64", "--composite", "float", "-o", out,
           "--stats", "-", NULL);
    assert_int_equal(r.status, 0);
    check_png_size(out, 96, 64);
    /* one JSON object, on one line */
    assert_true(r.out[0] == '{');
    assert_non_null(strstr(r.out, "}\n"));
    assert_true(strchr(r.out, '\n') == r.out + strlen(r.out) - 1);
    for (i = 0; i < sizeof(keys) / sizeof(keys[0]); i++)
        if (strstr(r.out, keys[i]) == NULL)
            fail_msg("stats lack %s: %s", keys[i], r.out);
    done(&r);

    /* a turntable and a stats file */
    snprintf(out, sizeof(out), "%s", tu_path(dir, "f_%03d.png"));
    snprintf(stats, sizeof(stats), "%s", tu_path(dir, "s.json"));
    r = sw("--demo", "--size", "40x30", "--frames", "3", "--step", "10", "-o", out,
           "--stats", stats, "--threads", "1", NULL);
    assert_int_equal(r.status, 0);
    done(&r);
    check_png_size(tu_path(dir, "f_000.png"), 40, 30);
    check_png_size(tu_path(dir, "f_002.png"), 40, 30);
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
    assert_int_equal(tu_count_entries(dir), 5); /* demo.png, 3 frames, s.json */
}

static void test_frame_patterns(void **state)
{
    static const char *bad[] = {"f_%s.png", "f_%d_%d.png", "f.png", "f_%ld.png",
                                "f_%.3d.png", "f_%n.png", "f_%%.png", "f_%x.png",
                                "f_%"};
    const char *dir = *state;
    char out[1024];
    result r;
    size_t i;

    for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
        snprintf(out, sizeof(out), "%s", tu_path(dir, bad[i]));
        r = sw("--demo", "--size", "16x16", "--frames", "2", "-o", out, NULL);
        if (r.status != 64 || strstr(r.err, "pattern") == NULL)
            fail_msg("pattern %s: status %d, stderr %s", bad[i], r.status, r.err);
        done(&r);
    }
    assert_int_equal(tu_count_entries(dir), 0);

    /* flags, width and %% are fine */
    snprintf(out, sizeof(out), "%s", tu_path(dir, "100%%_%-3i.png"));
    r = sw("--demo", "--size", "16x16", "--frames", "2", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    done(&r);
    assert_true(tu_exists(tu_path(dir, "100%_0  .png")));
    assert_true(tu_exists(tu_path(dir, "100%_1  .png")));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_help_and_version),
        cmocka_unit_test(test_readme_has_help),
        cmocka_unit_test_setup_teardown(test_usage_errors, setup, teardown),
        cmocka_unit_test_setup_teardown(test_data_errors, setup, teardown),
        cmocka_unit_test_setup_teardown(test_demo_and_stats, setup, teardown),
        cmocka_unit_test_setup_teardown(test_frame_patterns, setup, teardown),
    };
    return cmocka_run_group_tests_name("cli", tests, NULL, NULL);
}
