/*
 * test_cli.c - the shearwarp program, run as a user would: help, version
 * and the documentation made from its options, usage and data errors,
 * header formats and info. The other test_cli_*.c suites check its
 * pictures, outputs and animations; cli_run.c runs it.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_run.h"
#include "testutil.h"

static void test_help_and_version(void **state)
{
    static const char *opts[] = {"--dims",
                                 "--type",
                                 "--endian",
                                 "--header-bytes",
                                 "--spacing",
                                 "--max-voxels",
                                 "--demo",
                                 "--tf",
                                 "--min-opacity",
                                 "--max-opacity",
                                 "--composite",
                                 "--azimuth",
                                 "--elevation",
                                 "--roll",
                                 "--zoom",
                                 "--size",
                                 "--shading",
                                 "--light",
                                 "--material",
                                 "--background",
                                 "--frames",
                                 "--step",
                                 "--threads",
                                 "-o",
                                 "--stats",
                                 "--help",
                                 "--version",
                                 "--turntable",
                                 "--axis",
                                 "--frame-range",
                                 "--quiet",
                                 "--bit-depth",
                                 "--depth",
                                 "--depth-threshold",
                                 "--stats-per-frame",
                                 "--window",
                                 "--level",
                                 "--allow-any-data-path",
                                 "--normals",
                                 "--axis-blend",
                                 "shearwarp info"};
    cli_result r;
    size_t i;
    (void)state;

    r = cli_run("--help", NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "Usage: shearwarp"));
    for (i = 0; i < sizeof(opts) / sizeof(opts[0]); i++)
        if (strstr(r.out, opts[i]) == NULL)
            fail_msg("--help does not mention %s", opts[i]);
    assert_string_equal(r.err, "");
    cli_done(&r);

    r = cli_run("--version", NULL);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, "shearwarp 0.1.0\n");
    cli_done(&r);
}

/* The man page's OPTIONS and the README's usage block are what the option
   table makes of them (shearwarp_docs --check names what is stale and
   the command that remakes it). */
static void test_docs_match_the_options(void **state)
{
    const char *src = getenv("SW_SOURCE");
    char man[4096], readme[4096], bin[4096];
    char *argv[5], *out, *err;
    int status;
    (void)state;

    src = src && *src ? src : ".";
    snprintf(man, sizeof(man), "%s/man/shearwarp.1", src);
    snprintf(readme, sizeof(readme), "%s/README.md", src);
    snprintf(bin, sizeof(bin), "%s", tu_build_path("shearwarp_docs"));
    argv[0] = bin;
    argv[1] = "--check";
    argv[2] = man;
    argv[3] = readme;
    argv[4] = NULL;
    status = tu_run(argv, &out, &err);
    if (status != 0)
        fail_msg("status %d: %s", status, err != NULL ? err : "");
    free(out);
    free(err);
}

static void test_usage_errors(void **state)
{
    const char *dir = *state;
    char raw[1024], out[1024];
    cli_result r;

    snprintf(raw, sizeof(raw), "%s", tu_path(dir, "v.raw"));
    snprintf(out, sizeof(out), "%s", tu_path(dir, "out.png"));
    assert_int_equal(tu_write_file(raw, "12345678", 8), 0);

    r = cli_run(raw, "--dims", "128x128", "-o", out, NULL);
    cli_assert_error(&r, 64, "--dims");
    cli_done(&r);
    r = cli_run(raw, "--dims", "2x2x2x", "-o", out, NULL);
    cli_assert_error(&r, 64, "--dims");
    cli_done(&r);
    r = cli_run(raw, "--dims", "2x-2x2", "-o", out, NULL);
    cli_assert_error(&r, 64, "--dims");
    cli_done(&r);
    r = cli_run(raw, "--dims", "2x2x2", "--type", "uint12", "-o", out, NULL);
    cli_assert_error(&r, 64, "--type 'uint12'");
    cli_done(&r);
    r = cli_run(raw, "--dims", "2x2x2", "--zoom", "0", "-o", out, NULL);
    cli_assert_error(&r, 64, "--zoom");
    cli_done(&r);
    r = cli_run(raw, "--dims", "2x2x2", "--composite", "color-ruler", "--quality", "best", "-o",
                out, NULL);
    cli_assert_error(&r, 64, "--composite color-ruler");
    cli_done(&r);
    r = cli_run(raw, "--dims", "2x2x2", "--zoom", "1.5x", "-o", out, NULL);
    cli_assert_error(&r, 64, "--zoom");
    cli_done(&r);
    r = cli_run(raw, "--dims", "2x2x2", "--header-bytes", "-1", "-o", out, NULL);
    cli_assert_error(&r, 64, "--header-bytes");
    cli_done(&r);
    r = cli_run(raw, "--dims", "2x2x2", "--size", "0x10", "-o", out, NULL);
    cli_assert_error(&r, 64, "--size");
    cli_done(&r);
    r = cli_run(raw, "--dims", "2x2x2", "--quality", "finest", "-o", out, NULL);
    cli_assert_error(&r, 64, "--quality 'finest'");
    cli_done(&r);
    r = cli_run(raw, "--dims", "2x2x2", "--supersample", "5", "-o", out, NULL);
    cli_assert_error(&r, 64, "--supersample '5'");
    cli_done(&r);
    r = cli_run(raw, "--dims", "2x2x2", "--slice-samples", "1.5", "-o", out, NULL);
    cli_assert_error(&r, 64, "--slice-samples '1.5'");
    assert_non_null(strstr(r.err, "or auto"));
    cli_done(&r);
    r = cli_run(raw, "--dims", "2x2x2", "--background", "0,0,2", "-o", out, NULL);
    cli_assert_error(&r, 64, "--background");
    cli_done(&r);
    r = cli_run(raw, "--dims", "2x2x2", "--light", "0,0,0", "-o", out, NULL);
    cli_assert_error(&r, 64, "--light");
    cli_done(&r);
    r = cli_run(raw, "--dims", "2x2x2", "--bogus", "1", "-o", out, NULL);
    cli_assert_error(&r, 64, "unknown option '--bogus'");
    cli_done(&r);
    r = cli_run(raw, "--dims", "2x2x2", NULL);
    cli_assert_error(&r, 64, "-o");
    cli_done(&r);
    /* no --dims and a name that gives none: the library says so */
    r = cli_run(raw, "-o", out, NULL);
    cli_assert_error(&r, 65, "--dims");
    cli_done(&r);
    r = cli_run("--demo", raw, "-o", out, NULL);
    cli_assert_error(&r, 64, "not both");
    cli_done(&r);
    r = cli_run("--demo", "--azimuth", "nan", "-o", out, NULL);
    cli_assert_error(&r, 64, "--azimuth");
    cli_done(&r);
    /* a file-valued option with its file forgotten takes no option for
       it; "-" alone is standard input or output, and "=" or "./" names a
       file that starts with '-' */
    r = cli_run("--demo", "--tf", "-o", out, NULL);
    cli_assert_error(&r, 64, "--tf needs a FILE, and '-o' looks like an option");
    cli_done(&r);
    r = cli_run("--demo", "--size", "8x8", "-o", "--stats", "s.json", NULL);
    cli_assert_error(&r, 64, "--output=--stats");
    cli_done(&r);
    r = cli_run("--demo", "--labels", "--quiet", "-o", out, NULL);
    cli_assert_error(&r, 64, "--labels needs a FILE");
    cli_done(&r);
    r = cli_run("--demo", "--tf=-x.tf", "-o", out, NULL);
    cli_assert_error(&r, 66, "-x.tf");
    cli_done(&r);
    assert_false(tu_exists(out));
    assert_int_equal(tu_count_entries(dir), 1);
}

/* An unknown option names the nearest known one when it is close enough
   to be a typo of it, and none when it is not. */
static void test_unknown_option_suggestion(void **state)
{
    cli_result r;
    (void)state;

    r = cli_run("--demo", "--azimth", "30", "-o", "x.png", NULL);
    cli_assert_error(&r, 64, "unknown option '--azimth'; did you mean '--azimuth'?");
    cli_done(&r);
    r = cli_run("--demo", "--stats-per-fame", "-o", "x.png", NULL);
    cli_assert_error(&r, 64, "did you mean '--stats-per-frame'?");
    cli_done(&r);
    r = cli_run("--demo", "-zoom", "2", "-o", "x.png", NULL);
    cli_assert_error(&r, 64, "did you mean '--zoom'?");
    cli_done(&r);
    r = cli_run("--demo", "--bogus", "-o", "x.png", NULL);
    cli_assert_error(&r, 64, "unknown option '--bogus'");
    assert_null(strstr(r.err, "did you mean"));
    cli_done(&r);
    /* a flag given a value is not a typo: no suggestion of itself */
    r = cli_run("--demo=1", "-o", "x.png", NULL);
    cli_assert_error(&r, 64, "unknown option '--demo'");
    assert_null(strstr(r.err, "did you mean"));
    cli_done(&r);
}

static void test_data_errors(void **state)
{
    const char *dir = *state;
    char raw[1024], out[1024], tf[1024];
    uint8_t vox[64];
    cli_result r;
    int i;

    for (i = 0; i < 64; i++)
        vox[i] = (uint8_t)(i * 4);
    snprintf(raw, sizeof(raw), "%s", tu_path(dir, "v.raw"));
    snprintf(out, sizeof(out), "%s", tu_path(dir, "out.png"));
    snprintf(tf, sizeof(tf), "%s", tu_path(dir, "bad.tf"));
    assert_int_equal(tu_write_file(raw, vox, sizeof(vox)), 0);

    /* dims disagree with the file size */
    r = cli_run(raw, "--dims", "4x4x5", "-o", out, NULL);
    cli_assert_error(&r, 65, raw);
    assert_non_null(strstr(r.err, "64"));
    assert_non_null(strstr(r.err, "80"));
    cli_done(&r);
    /* too large */
    r = cli_run(raw, "--dims", "4x4x4", "--max-voxels", "63", "-o", out, NULL);
    cli_assert_error(&r, 65, "limit");
    cli_done(&r);
    /* a malformed transfer function */
    assert_int_equal(tu_write_file(tf, "opacity 0 0\n# fine\nopacity 10 7\n", 31), 0);
    r = cli_run(raw, "--dims", "4x4x4", "--tf", tf, "-o", out, NULL);
    cli_assert_error(&r, 65, "bad.tf:3: ");
    cli_done(&r);
    /* missing input, missing tf */
    r = cli_run(tu_path(dir, "none.raw"), "--dims", "4x4x4", "-o", out, NULL);
    cli_assert_error(&r, 66, "none.raw");
    cli_done(&r);
    r = cli_run(raw, "--dims", "4x4x4", "--tf", tu_path(dir, "none.tf"), "-o", out, NULL);
    cli_assert_error(&r, 66, "none.tf");
    cli_done(&r);
    /* an output that cannot be created */
    r = cli_run(raw, "--dims", "4x4x4", "-o", tu_path(dir, "no/dir/out.png"), NULL);
    cli_assert_error(&r, 73, "no/dir/out.png");
    cli_done(&r);
    /* a stats file that cannot be created stops before any image */
    r = cli_run(raw, "--dims", "4x4x4", "-o", out, "--stats", tu_path(dir, "no/dir/s.json"),
                NULL);
    cli_assert_error(&r, 73, "s.json");
    cli_done(&r);
    assert_false(tu_exists(out));
    assert_int_equal(tu_count_entries(dir), 2); /* v.raw and bad.tf */

    /* and the same volume renders with sane arguments */
    r = cli_run(raw, "--dims", "4x4x4", "--size", "32x16", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    assert_true(tu_exists(out));
    cli_done(&r);
}

/* Header formats as INPUT, "info", --window/--level. */
static void test_input_formats(void **state)
{
    static const char hdr[] = "NRRD0004\ntype: short\ndimension: 3\n"
                              "sizes: 8 8 8\nspacings: 1 1 2\nencoding: raw\n"
                              "endian: big\n\n";
    const char *dir = *state;
    char nrrd[1024], out[1024], named[1024];
    uint8_t file[sizeof(hdr) - 1 + 8 * 8 * 8 * 2];
    size_t i, h = sizeof(hdr) - 1;
    cli_result r;

    memcpy(file, hdr, h);
    for (i = 0; i < 512; i++) { /* -1000 .. 1555, big endian */
        int v = (int)(i * 5) - 1000;
        file[h + 2 * i] = (uint8_t)((unsigned)v >> 8);
        file[h + 2 * i + 1] = (uint8_t)v;
    }
    snprintf(nrrd, sizeof(nrrd), "%s", tu_path(dir, "ct.nrrd"));
    snprintf(out, sizeof(out), "%s", tu_path(dir, "ct.png"));
    assert_int_equal(tu_write_file(nrrd, file, sizeof(file)), 0);

    r = cli_run("info", nrrd, NULL);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    assert_non_null(strstr(r.out, "format:    NRRD\n"));
    assert_non_null(strstr(r.out, "dims:      8 x 8 x 8 (512 voxels)"));
    assert_non_null(strstr(r.out, "type:      int16, big endian"));
    assert_non_null(strstr(r.out, "spacing:   1 x 1 x 2"));
    assert_non_null(strstr(r.out, "range:     -1000 .. 1555"));
    assert_non_null(strstr(r.out, "histogram: 32 bins"));
    assert_non_null(strstr(r.out, "#"));
    cli_done(&r);

    r = cli_run(nrrd, "--window", "400", "--level", "40", "--size", "32x32", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    cli_check_png_size(out, 32, 32);
    cli_done(&r);
    /* the header gives the dims: --dims is a mistake */
    r = cli_run(nrrd, "--dims", "8x8x8", "-o", out, NULL);
    cli_assert_error(&r, 65, "NRRD");
    cli_done(&r);
    r = cli_run(nrrd, "--window", "400", "-o", out, NULL);
    cli_assert_error(&r, 64, "--level");
    cli_done(&r);
    r = cli_run(nrrd, "--window", "-4", "--level", "0", "-o", out, NULL);
    cli_assert_error(&r, 64, "--window");
    cli_done(&r);
    r = cli_run(nrrd, "--window", "4", "--level", "0", "--tf", "x.tf", "-o", out, NULL);
    cli_assert_error(&r, 64, "not both");
    cli_done(&r);
    r = cli_run("info", tu_path(dir, "none.nrrd"), NULL);
    cli_assert_error(&r, 66, "none.nrrd");
    cli_done(&r);
    r = cli_run("info", "--demo", NULL);
    cli_assert_error(&r, 64, "info");
    cli_done(&r);

    /* the raw naming convention, without --dims */
    snprintf(named, sizeof(named), "%s", tu_path(dir, "ct_8x8x8_int16.raw"));
    assert_int_equal(tu_write_file(named, file + h, 1024), 0);
    r = cli_run("info", "--endian", "big", named, NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "range:     -1000 .. 1555"));
    cli_done(&r);
}

/* A real MRI (Colin27, Debian's mricron-data), if it is installed. */
static void test_real_mri(void **state)
{
    static const char colin[] = "/usr/share/mricron/templates/ch2better.nii.gz";
    const char *dir = *state;
    char out[1024];
    const char *san = getenv("SW_SANITIZE");
    cli_result r;

    if (!tu_exists(colin) || (san != NULL && *san != '\0'))
        skip(); /* slow under sanitizers: 35 million voxels */
    snprintf(out, sizeof(out), "%s", tu_path(dir, "colin.png"));
    r = cli_run("info", colin, NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "dims:      301 x 370 x 316"));
    assert_non_null(strstr(r.out, "NIfTI-1, gzip"));
    cli_done(&r);
    r = cli_run(colin, "--window", "60", "--level", "70", "--elevation", "90", "--size",
                "64x64", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    cli_check_png_size(out, 64, 64);
    cli_done(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_input_formats, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_real_mri, cli_setup, cli_teardown),
        cmocka_unit_test(test_help_and_version),
        cmocka_unit_test(test_docs_match_the_options),
        cmocka_unit_test_setup_teardown(test_usage_errors, cli_setup, cli_teardown),
        cmocka_unit_test(test_unknown_option_suggestion),
        cmocka_unit_test_setup_teardown(test_data_errors, cli_setup, cli_teardown),
    };
    return cmocka_run_group_tests_name("cli", tests, NULL, NULL);
}
