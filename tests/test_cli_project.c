/*
 * test_cli_project.c - the shearwarp program's value projections, run as
 * a user would: each --projection draws a picture of its own, the window
 * and the projection go into the image's metadata, --depth writes the
 * depth of the maximum, and bad values are refused with one line.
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

static void test_each_projection(void **state)
{
    static const char *const names[] = {"composite", "mip", "minip", "mean", "xray", "iso:200"};
    const char *dir = *state;
    char paths[6][1024];
    unsigned i, j;
    for (i = 0; i < 6; i++) {
        cli_result r;
        char *b;
        size_t len;
        snprintf(paths[i], sizeof(paths[i]), "%s", tu_path(dir, i == 5 ? "iso" : names[i]));
        strcat(paths[i], ".png");
        r = cli_run("--demo", "--size", "48x40", "--projection", names[i], "--azimuth", "30",
                    "-o", paths[i], NULL);
        assert_int_equal(r.status, 0);
        assert_string_equal(r.err, "");
        cli_done(&r);
        cli_check_png_size(paths[i], 48, 40);
        b = cli_read_bytes(paths[i], &len);
        if (i == 5) {
            assert_true(cli_contains(b, len, "projection iso, value 200"));
        } else if (i > 0) {
            char want[64];
            snprintf(want, sizeof(want), "projection %s, the volume's window", names[i]);
            assert_true(cli_contains(b, len, want));
        } else {
            assert_false(cli_contains(b, len, "; projection"));
        }
        free(b);
    }
    /* every projection shows something else */
    for (i = 0; i < 6; i++)
        for (j = i + 1; j < 6; j++)
            assert_false(cli_same_pixels(paths[i], paths[j]));
}

static void test_window_and_depth(void **state)
{
    const char *dir = *state;
    char exr[1024], png[1024];
    cli_result r;
    size_t len;
    char *b;

    snprintf(png, sizeof(png), "%s", tu_path(dir, "w.png"));
    r = cli_run("--demo", "--size", "32x32", "--projection", "mip", "--window", "100",
                "--level", "150", "-o", png, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    b = cli_read_bytes(png, &len);
    assert_true(cli_contains(b, len, "projection mip, window 100 to 200"));
    free(b);

    /* the Z channel of a MIP: the depth of the maximum */
    snprintf(exr, sizeof(exr), "%s", tu_path(dir, "d.exr"));
    r = cli_run("--demo", "--size", "32x32", "--projection", "mip", "--depth", "-o", exr, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    b = cli_read_bytes(exr, &len);
    assert_true(cli_contains(b, len, "projection mip"));
    free(b);

    r = cli_run("--demo", "--size", "32x32", "--projection", "xray:0.05", "-o", png, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
}

static void test_refusals(void **state)
{
    const char *dir = *state;
    char png[1024];
    cli_result r;

    snprintf(png, sizeof(png), "%s", tu_path(dir, "x.png"));
    r = cli_run("--demo", "--projection", "maximum", "-o", png, NULL);
    cli_assert_error(&r, 64, "--projection 'maximum'");
    cli_done(&r);
    r = cli_run("--demo", "--projection", "xray:0", "-o", png, NULL);
    cli_assert_error(&r, 64, "--projection 'xray:0'");
    cli_done(&r);
    r = cli_run("--demo", "--projection", "xray:inf", "-o", png, NULL);
    cli_assert_error(&r, 64, "--projection 'xray:inf'");
    cli_done(&r);
    r = cli_run("--demo", "--projection", "mip:2", "-o", png, NULL);
    cli_assert_error(&r, 64, "--projection 'mip:2'");
    cli_done(&r);
    r = cli_run("--demo", "--projection", "iso", "-o", png, NULL);
    cli_assert_error(&r, 64, "--projection 'iso'");
    cli_done(&r);
    r = cli_run("--demo", "--projection", "iso:x", "-o", png, NULL);
    cli_assert_error(&r, 64, "--projection 'iso:x'");
    cli_done(&r);
    /* at or below the background nothing is stored to cross: the library
       says which floor */
    r = cli_run("--demo", "--projection", "iso:-5", "-o", png, NULL);
    assert_int_not_equal(r.status, 0);
    assert_non_null(strstr(r.err, "iso value -5"));
    cli_done(&r);
    assert_false(tu_exists(png));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_each_projection, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_window_and_depth, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_refusals, cli_setup, cli_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
