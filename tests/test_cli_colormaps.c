/*
 * test_cli_colormaps.c - ParaView colour maps and the other label-table
 * formats through the shearwarp program: a preset is stretched over the
 * volume's range and draws what the equivalent .tf draws, what was made
 * up is said, errors are one line with the file, line and column, and a
 * label table's colours and visibility reach the picture.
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

#define N 16

/* A 16^3 uint8 volume: a cube of value 200 (or label 1) in a field of
   0, named so that its name gives its dims and type. */
static const char *write_cube(const char *dir, const char *name)
{
    static uint8_t v[N * N * N];
    int x, y, z;
    for (z = 0; z < N; z++)
        for (y = 0; y < N; y++)
            for (x = 0; x < N; x++)
                v[(z * N + y) * N + x] =
                    x >= 4 && x < 12 && y >= 4 && y < 12 && z >= 4 && z < 12 ? 200 : 0;
    assert_int_equal(tu_write_file(tu_path(dir, name), v, sizeof(v)), 0);
    return tu_path(dir, name);
}

static void put(const char *dir, const char *name, const char *text)
{
    assert_int_equal(tu_write_file(tu_path(dir, name), text, strlen(text)), 0);
}

static void test_preset_draws_as_its_tf(void **state)
{
    const char *dir = *state;
    char vol[4096], json[4096], tf[4096], a[4096], b[4096];
    cli_result r;
    (void)state;
    snprintf(vol, sizeof(vol), "%s", write_cube(dir, "cube_16x16x16_uint8.raw"));
    /* red throughout, opacity 0 to 0.8 across the preset's 0..1, which
       becomes the volume's 0..200 */
    put(dir, "red.json",
        "[{\"Name\": \"Red\", \"ColorSpace\": \"RGB\", \"RGBPoints\": [0, 1, 0, 0, 1, 1, 0, 0],"
        " \"Points\": [0, 0, 0.5, 0, 1, 0.8, 0.5, 0]}]\n");
    put(dir, "red.tf", "opacity 0 0\nopacity 200 0.8\ncolor 0 1 0 0\n");
    snprintf(json, sizeof(json), "%s:Red", tu_path(dir, "red.json"));
    snprintf(tf, sizeof(tf), "%s", tu_path(dir, "red.tf"));
    snprintf(a, sizeof(a), "%s", tu_path(dir, "a.png"));
    snprintf(b, sizeof(b), "%s", tu_path(dir, "b.png"));
    r = cli_run(vol, "--tf", json, "--size", "40x40", "-o", a, NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "range 0..1 is stretched over the volume's 0..200"));
    cli_done(&r);
    r = cli_run(vol, "--tf", tf, "--size", "40x40", "-o", b, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    assert_true(cli_same_pixels(a, b));
    /* without opacity points the made-up ramp is said */
    put(dir, "noop.json", "[{\"Name\": \"n\", \"RGBPoints\": [0, 1, 1, 1, 1, 0, 0, 0]}]\n");
    r = cli_run(vol, "--tf", tu_path(dir, "noop.json"), "--size", "40x40", "-o", a, NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "has no opacity points: opacity ramps from 0 to 1"));
    cli_done(&r);
    /* XML too, found by content */
    put(dir, "map",
        "<ColorMaps><ColorMap name=\"m\" space=\"Lab\"><Point x=\"0\" r=\"1\" g=\"0\" b=\"0\"/>"
        "<Point x=\"1\" r=\"1\" g=\"0\" b=\"0\"/></ColorMap></ColorMaps>\n");
    r = cli_run(vol, "--tf", tu_path(dir, "map"), "--size", "40x40", "--quiet", "-o", a, NULL);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    cli_done(&r);
}

static void test_errors(void **state)
{
    const char *dir = *state;
    char vol[4096], path[4096], out[4096];
    cli_result r;
    snprintf(vol, sizeof(vol), "%s", write_cube(dir, "cube_16x16x16_uint8.raw"));
    snprintf(out, sizeof(out), "%s", tu_path(dir, "x.png"));
    put(dir, "bad.json", "[{\"Name\": \"a\",\n  \"RGBPoints\": [0, 1, 1, ]}]\n");
    r = cli_run(vol, "--tf", tu_path(dir, "bad.json"), "-o", out, NULL);
    cli_assert_error(&r, 65, "bad.json:2:");
    cli_done(&r);
    put(dir, "bad.xml", "<ColorMaps>\n<ColorMap>\n<Point x=\"0\" r=\"0\" g=\"0\"/>\n");
    r = cli_run(vol, "--tf", tu_path(dir, "bad.xml"), "-o", out, NULL);
    cli_assert_error(&r, 65, "bad.xml:3:1: <Point> lacks the attribute b");
    cli_done(&r);
    put(dir, "ok.json", "[{\"Name\": \"a\", \"RGBPoints\": [0, 1, 1, 1]}]\n");
    snprintf(path, sizeof(path), "%s:b", tu_path(dir, "ok.json"));
    r = cli_run(vol, "--tf", path, "-o", out, NULL);
    cli_assert_error(&r, 65, "no preset named \"b\" (there are \"a\")");
    cli_done(&r);
    assert_false(tu_exists(out)); /* nothing written on failure */
}

static void test_label_formats(void **state)
{
    const char *dir = *state;
    char vol[4096], out[4096];
    cli_result r;
    uint8_t *px;
    size_t n, i, red = 0, other = 0;
    snprintf(vol, sizeof(vol), "%s", write_cube(dir, "seg_16x16x16_uint8.raw"));
    snprintf(out, sizeof(out), "%s", tu_path(dir, "l.png"));
    /* ITK-SNAP: label 200 red and opaque */
    put(dir, "snap.txt",
        "# ITK-SnAP Label Description File\n"
        "    0     0    0    0        0  0  0    \"Clear Label\"\n"
        "  200   255    0    0        1  1  1    \"the cube\"\n");
    r = cli_run(vol, "--labels", tu_path(dir, "snap.txt"), "--size", "32x32", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    px = cli_png_pixels(out, &n);
    for (i = 0; i < n; i += 4) {
        if (px[i] > 100 && px[i] > 2 * px[i + 1] && px[i] > 2 * px[i + 2])
            red++;
        else if (px[i] > 40 || px[i + 1] > 40 || px[i + 2] > 40)
            other++;
    }
    free(px);
    if (red <= 50 || other > red / 20) /* an edge pixel may blend */
        fail_msg("red pixels %zu, others %zu", red, other);
    /* VIS 0 hides it: nothing but the background */
    put(dir, "hidden.txt",
        "# ITK-SnAP Label Description File\n"
        "  200   255    0    0        1  0  1    \"the cube\"\n");
    r = cli_run(vol, "--labels", tu_path(dir, "hidden.txt"), "--size", "32x32", "-o", out,
                NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    px = cli_png_pixels(out, &n);
    for (i = 0, red = 0; i < n; i += 4)
        red += px[i] > 10 || px[i + 1] > 10 || px[i + 2] > 10;
    free(px);
    assert_int_equal(red, 0);
    /* FreeSurfer: A 0 is opaque there */
    put(dir, "fs.txt",
        "#$Id: FreeSurferColorLUT.txt\n"
        "0   Unknown    0 0 0 0\n"
        "200 Cube       0 255 0 0\n");
    r = cli_run(vol, "--labels", tu_path(dir, "fs.txt"), "--size", "32x32", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    px = cli_png_pixels(out, &n);
    for (i = 0, red = 0; i < n; i += 4)
        red += px[i + 1] > 100 && px[i + 1] > 2 * px[i] && px[i + 1] > 2 * px[i + 2];
    free(px);
    assert_true(red > 50);
    /* a line of the wrong shape names the file, line and the format */
    put(dir, "bad.txt", "# ITK-SnAP Label Description File\n1 2 3\n");
    r = cli_run(vol, "--labels", tu_path(dir, "bad.txt"), "-o", out, NULL);
    cli_assert_error(&r, 65, "bad.txt:2: expected IDX R G B A VIS MSH \"LABEL\" (ITK-SNAP)");
    cli_done(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_preset_draws_as_its_tf, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_errors, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_label_formats, cli_setup, cli_teardown),
    };
    return cmocka_run_group_tests_name("cli_colormaps", tests, NULL, NULL);
}
