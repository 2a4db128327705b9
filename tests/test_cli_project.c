/*
 * test_cli_project.c - the shearwarp program's value projections, run as
 * a user would: each --projection draws a picture of its own, the window
 * and the projection go into the image's metadata, --depth writes the
 * depth of the maximum, --crop and --clip cut every projection, --colormap
 * colours one, and bad values are refused with one line.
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
#include "shearwarp.h"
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

/* --crop and --clip with each projection: the demo's right half cropped
   away leaves nothing there and the left half as it was; a plane changes
   the picture; a box beyond the volume is refused, naming the limit. */
static void test_cuts(void **state)
{
    static const char *const names[] = {"mip", "minip", "mean", "xray", "iso:200"};
    const char *dir = *state;
    char whole[1024], crop[1024], clip[1024];
    unsigned i;
    cli_result r;
    snprintf(whole, sizeof(whole), "%s", tu_path(dir, "whole.png"));
    snprintf(crop, sizeof(crop), "%s", tu_path(dir, "crop.png"));
    snprintf(clip, sizeof(clip), "%s", tu_path(dir, "clip.png"));
    for (i = 0; i < 5; i++) {
        uint8_t *a, *b;
        size_t na, nb, p, right = 0, left_moved = 0;
        r = cli_run("--demo", "--size", "64x64", "--projection", names[i], "--window", "255",
                    "--level", "127.5", "-o", whole, NULL);
        assert_int_equal(r.status, 0);
        cli_done(&r);
        r = cli_run("--demo", "--size", "64x64", "--projection", names[i], "--window", "255",
                    "--level", "127.5", "--crop", "0:63,0:127,0:127", "-o", crop, NULL);
        assert_int_equal(r.status, 0);
        assert_string_equal(r.err, "");
        cli_done(&r);
        r = cli_run("--demo", "--size", "64x64", "--projection", names[i], "--window", "255",
                    "--level", "127.5", "--clip", "0,0,1,10", "-o", clip, NULL);
        assert_int_equal(r.status, 0);
        cli_done(&r);
        assert_false(cli_same_pixels(whole, crop));
        assert_false(cli_same_pixels(whole, clip));
        a = cli_png_pixels(whole, &na);
        b = cli_png_pixels(crop, &nb);
        assert_int_equal(na, nb);
        /* x runs left to right over the 64 pixels, the box's far side
           seen a little from the side: the cropped half's pixels are
           empty (black), and the far left's, whose rays never reach the
           cut, unchanged */
        for (p = 0; p < na / 4; p++) {
            const size_t x = p % 64;
            if (x >= 50)
                right += b[4 * p] + b[4 * p + 1] + b[4 * p + 2] > 0;
            if (x < 16)
                left_moved += memcmp(a + 4 * p, b + 4 * p, 4) != 0;
        }
        assert_int_equal(right, 0);
        assert_int_equal(left_moved, 0);
        free(a);
        free(b);
    }
    r = cli_run("--demo", "--projection", "mip", "--crop", "0:128,0:127,0:127", "-o", crop,
                NULL);
    assert_int_not_equal(r.status, 0);
    assert_non_null(strstr(r.err, "0:127"));
    cli_done(&r);
}

/* --colormap NAME with a projection colours it by the map over the
   window: the MIP in hot is no longer grey, and its brightest pixel (the
   demo's largest value, at the window's top) takes hot's top colour. */
static void test_colormap(void **state)
{
    const char *dir = *state;
    char grey[1024], hot[1024];
    uint8_t *a, *b;
    size_t na, nb, p, brightest = 0, coloured = 0;
    double top[3];
    cli_result r;
    snprintf(grey, sizeof(grey), "%s", tu_path(dir, "grey.png"));
    snprintf(hot, sizeof(hot), "%s", tu_path(dir, "hot.png"));
    r = cli_run("--demo", "--size", "64x64", "--projection", "mip", "-o", grey, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    r = cli_run("--demo", "--size", "64x64", "--projection", "mip", "--colormap", "hot", "-o",
                hot, NULL);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    cli_done(&r);
    a = cli_png_pixels(grey, &na);
    b = cli_png_pixels(hot, &nb);
    assert_int_equal(na, nb);
    for (p = 0; p < na / 4; p++) {
        /* grey: r = g = b everywhere; hot: red above blue somewhere */
        assert_true(a[4 * p] == a[4 * p + 1] && a[4 * p + 1] == a[4 * p + 2]);
        coloured += b[4 * p] > b[4 * p + 2] + 20;
        if (a[4 * p] > a[4 * brightest])
            brightest = p;
    }
    assert_true(coloured > 50);
    assert_int_equal(sw_colormap_eval("hot", 1.0, top), 1);
    print_message("brightest grey %u; hot there %u %u %u, hot's top %.3f %.3f %.3f\n",
                  a[4 * brightest], b[4 * brightest], b[4 * brightest + 1],
                  b[4 * brightest + 2], top[0], top[1], top[2]);
    assert_true(a[4 * brightest] >= 250);
    for (p = 0; p < 3; p++)
        assert_true(abs((int)b[4 * brightest + p] - (int)(top[p] * 255.0 + 0.5)) <= 3);
    free(a);
    free(b);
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
        cmocka_unit_test_setup_teardown(test_cuts, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_colormap, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_refusals, cli_setup, cli_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
