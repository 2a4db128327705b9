/*
 * test_cli_metadata.c - what an image says about the run that made it:
 * the command line names files without their folders (a clinical path
 * often holds a patient's name), and --no-metadata writes no text at all,
 * in PNG and EXR, with the pixels unchanged.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli_run.h"
#include "testutil.h"

static void test_folders_left_out(void **state)
{
    const char *dir = *state;
    char sub[1024], tf[1100], tf_eq[1200], out[1100], raw[1100];
    uint8_t v[64];
    char *b;
    size_t len, i;
    cli_result r;

    snprintf(sub, sizeof(sub), "%s", tu_path(dir, "Doe Jane 1970"));
    assert_int_equal(mkdir(sub, 0755), 0);
    for (i = 0; i < sizeof(v); i++)
        v[i] = (uint8_t)(i * 4);
    snprintf(raw, sizeof(raw), "%s/scan.raw", sub);
    snprintf(tf, sizeof(tf), "%s/look.tf", sub);
    snprintf(tf_eq, sizeof(tf_eq), "--tf=%s", tf);
    snprintf(out, sizeof(out), "%s/pic.png", sub);
    assert_int_equal(tu_write_file(raw, v, sizeof(v)), 0);
    assert_int_equal(tu_write_file(tf, "opacity 0 0\nopacity 255 1\n", 26), 0);

    r = cli_run("--quiet", "--dims", "4x4x4", raw, tf_eq, "--size", "16x16", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    b = cli_read_bytes(out, &len);
    assert_true(cli_contains(b, len,
                             "shearwarp --dims 4x4x4 scan.raw --tf=look.tf "
                             "--size 16x16 -o pic.png"));
    assert_false(cli_contains(b, len, "Doe Jane"));
    assert_false(cli_contains(b, len, dir));
    free(b);

    /* the same with the value as its own word, and "--" before INPUT */
    r = cli_run("--quiet", "--dims", "4x4x4", "--tf", tf, "--size", "16x16", "-o", out, "--",
                raw, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    b = cli_read_bytes(out, &len);
    assert_true(cli_contains(b, len, "--tf look.tf --size 16x16 -o pic.png -- scan.raw"));
    assert_false(cli_contains(b, len, "Doe Jane"));
    free(b);
}

static void test_no_metadata(void **state)
{
    const char *dir = *state;
    char with[1024], without[1024], exr[1024];
    static const char *const words[] = {"tEXt", "iTXt", "zTXt", "shearwarp", "azimuth"};
    char *b;
    size_t len, i;
    cli_result r;

    snprintf(with, sizeof(with), "%s", tu_path(dir, "with.png"));
    snprintf(without, sizeof(without), "%s", tu_path(dir, "without.png"));
    snprintf(exr, sizeof(exr), "%s", tu_path(dir, "without.exr"));
    r = cli_run("--demo", "--size", "24x24", "-o", with, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    r = cli_run("--demo", "--size", "24x24", "--no-metadata", "-o", without, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    r = cli_run("--demo", "--size", "24x24", "--no-metadata", "-o", exr, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);

    b = cli_read_bytes(with, &len);
    assert_true(cli_contains(b, len, "tEXt"));
    assert_true(cli_contains(b, len, "Command line"));
    free(b);
    b = cli_read_bytes(without, &len);
    for (i = 0; i < sizeof(words) / sizeof(words[0]); i++)
        if (cli_contains(b, len, words[i]))
            fail_msg("--no-metadata: the PNG holds '%s'", words[i]);
    free(b);
    assert_true(cli_same_pixels(with, without));
    b = cli_read_bytes(exr, &len);
    assert_false(cli_contains(b, len, "commandLine"));
    assert_false(cli_contains(b, len, "software"));
    assert_false(cli_contains(b, len, "azimuth"));
    free(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_folders_left_out, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_no_metadata, cli_setup, cli_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
