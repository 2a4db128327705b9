/*
 * test_cli_views.c - the shearwarp program's views of patient space, run
 * as a user would on phantom.h's phantom written as a NIfTI-1 file (an
 * sform, stored in an order nothing like RAS): --view names a side and
 * the PNG's View text says which; turntables turn about the patient's
 * superior axis; --orientation none and a raw file keep the index-space
 * camera.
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

#include "cli_run.h"
#include "phantom.h"
#include "testutil.h"

/* axes y, z, x (order 3 of ph_storage_order's six), x and z reversed */
#define ORDER (8 * 3 + 5)

static const double spacing[3] = {1.0, 1.25, 0.75};
static const double origin[3] = {-20.0, 31.5, -7.25};

/* The phantom in ORDER, as dir/phantom.nii (oriented) or as the same
   samples in dir/phantom.raw (no orientation); the path (static). */
static const char *write_phantom(const char *dir, int raw, sw_volume_desc *d)
{
    static char path[1024];
    uint8_t *s = ph_stored(ORDER, spacing, origin, d);
    const size_t n = (size_t)d->dims[0] * d->dims[1] * d->dims[2];
    uint8_t *file = malloc(352 + n);
    assert_non_null(file);
    snprintf(path, sizeof(path), "%s", tu_path(dir, raw ? "phantom.raw" : "phantom.nii"));
    if (raw)
        assert_int_equal(tu_write_file(path, s, n), 0);
    else
        assert_int_equal(
            tu_write_file(path, file, ph_nifti_file(file, d, s, 0, SW_LITTLE_ENDIAN)), 0);
    free(file);
    free(s);
    return path;
}

/* The PNG's text under key, or "" (static). */
static const char *png_text_of(const char *path, const char *key)
{
    static char value[1024];
    FILE *f = fopen(path, "rb");
    png_structp png;
    png_infop info;
    png_textp text;
    int ntext = 0, i;
    value[0] = '\0';
    assert_non_null(f);
    png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    assert_non_null(png);
    info = png_create_info_struct(png);
    assert_non_null(info);
    if (setjmp(png_jmpbuf(png)))
        fail_msg("%s: libpng cannot read it", path);
    png_init_io(png, f);
    png_read_png(png, info, PNG_TRANSFORM_IDENTITY, NULL);
    png_get_text(png, info, &text, &ntext);
    for (i = 0; i < ntext; i++)
        if (strcmp(text[i].key, key) == 0)
            snprintf(value, sizeof(value), "%s", text[i].text);
    png_destroy_read_struct(&png, &info, NULL);
    fclose(f);
    return value;
}

/* The largest difference between two PNGs' pixels; *n the bytes that
   differ, *total all of them. */
static unsigned worst_difference(const char *a, const char *b, size_t *n, size_t *total)
{
    size_t na, nb, i;
    uint8_t *pa = cli_png_pixels(a, &na), *pb = cli_png_pixels(b, &nb);
    unsigned worst = 0;
    assert_int_equal(na, nb);
    *n = 0;
    *total = na;
    for (i = 0; i < na; i++) {
        const unsigned d = (unsigned)abs(pa[i] - pb[i]);
        *n += d != 0;
        worst = d > worst ? d : worst;
    }
    free(pa);
    free(pb);
    return worst;
}

static void run_ok(cli_result r)
{
    if (r.status != 0)
        fail_msg("status %d: %s", r.status, r.err);
    cli_done(&r);
}

/* --view on an oriented file: each side renders and is named in the
   picture; a side that is none of them is refused. */
static void test_view_names_the_side(void **state)
{
    static const char *const sides[] = {"anterior", "posterior", "left",
                                        "right",    "superior",  "inferior"};
    const char *dir = *state;
    char nii[1024], png[1024], want[64];
    sw_volume_desc d;
    size_t i;
    cli_result r;
    snprintf(nii, sizeof(nii), "%s", write_phantom(dir, 0, &d));
    snprintf(png, sizeof(png), "%s", tu_path(dir, "view.png"));
    for (i = 0; i < sizeof(sides) / sizeof(sides[0]); i++) {
        r = cli_run(nii, "--size", "64x64", "--view", sides[i], "-o", png, NULL);
        assert_int_equal(r.status, 0);
        assert_null(strstr(r.err, "has no orientation"));
        cli_done(&r);
        cli_check_png_size(png, 64, 64);
        snprintf(want, sizeof(want), "%s, azimuth 0, elevation 0, roll 0; ", sides[i]);
        if (strncmp(png_text_of(png, "View"), want, strlen(want)) != 0)
            fail_msg("--view %s: View is \"%s\"", sides[i], png_text_of(png, "View"));
    }
    /* the default is anterior, and says so */
    run_ok(cli_run(nii, "--size", "64x64", "-o", png, NULL));
    assert_true(strncmp(png_text_of(png, "View"), "anterior, ", 10) == 0);

    r = cli_run(nii, "--view", "bogus", "-o", png, NULL);
    cli_assert_error(&r, 64, "--view 'bogus'");
    cli_done(&r);
}

/* A turntable about superior turns the patient under the camera: frame 0
   is the still picture, frame 2 of 4 the view from behind; only from a
   start view whose up is not superior does the turn about the patient's
   axis part from the turn about the screen's. */
static void test_turntable_about_superior(void **state)
{
    const char *dir = *state;
    char nii[1024], still[1024], back[1024], pat[1024], pat_y[1024], f[4][1024], fy[1024];
    sw_volume_desc d;
    unsigned i;
    snprintf(nii, sizeof(nii), "%s", write_phantom(dir, 0, &d));
    snprintf(still, sizeof(still), "%s", tu_path(dir, "still.png"));
    snprintf(back, sizeof(back), "%s", tu_path(dir, "back.png"));
    snprintf(pat, sizeof(pat), "%s", tu_path(dir, "t_%d.png"));
    snprintf(pat_y, sizeof(pat_y), "%s", tu_path(dir, "y_%d.png"));
    for (i = 0; i < 4; i++)
        snprintf(f[i], sizeof(f[i]), "%s/t_%u.png", dir, i);
    snprintf(fy, sizeof(fy), "%s/y_1.png", dir);

    run_ok(cli_run(nii, "--size", "64x64", "-o", still, "--quiet", NULL));
    run_ok(cli_run(nii, "--size", "64x64", "--view", "posterior", "-o", back, "--quiet", NULL));
    run_ok(cli_run(nii, "--size", "64x64", "--turntable", "4", "--axis", "superior", "-o", pat,
                   "--quiet", NULL));
    /* pixels, not bytes: the metadata names the turn */
    assert_true(cli_same_pixels(f[0], still));
    /* frame 2's rotation is the posterior view's but for entries of
       1e-16 (sin of pi): the same picture */
    {
        size_t n, total;
        const unsigned worst = worst_difference(f[2], back, &n, &total);
        print_message("frame 2 against --view posterior: %zu of %zu bytes, by up to %u\n", n,
                      total, worst);
        assert_int_equal(worst, 0);
        assert_int_equal(n, 0);
    }
    assert_false(cli_same_pixels(f[1], still));
    assert_non_null(strstr(png_text_of(f[2], "View"), "turned 180 degrees about superior"));

    /* raised by 30 degrees the two still agree: the azimuth turns the
       patient before the elevation tilts the camera, so --axis y too
       turns about the patient's vertical axis. From above they part:
       about superior the head spins in the picture's plane, about the
       screen's y it tips over. */
    run_ok(cli_run(nii, "--size", "64x64", "--elevation", "30", "--turntable", "4", "--axis",
                   "superior", "-o", pat, "--quiet", NULL));
    run_ok(cli_run(nii, "--size", "64x64", "--elevation", "30", "--turntable", "4", "--axis",
                   "y", "-o", pat_y, "--quiet", NULL));
    assert_true(cli_same_pixels(f[1], fy));
    run_ok(cli_run(nii, "--size", "64x64", "--view", "superior", "--elevation", "30",
                   "--turntable", "4", "--axis", "superior", "-o", pat, "--quiet", NULL));
    run_ok(cli_run(nii, "--size", "64x64", "--view", "superior", "--elevation", "30",
                   "--turntable", "4", "--axis", "y", "-o", pat_y, "--quiet", NULL));
    assert_false(cli_same_pixels(f[1], fy));
}

/* --orientation none draws the file as the index-space camera always
   has: the picture of the same samples as a raw file, which differs
   from the oriented default. */
static void test_orientation_none_is_index_space(void **state)
{
    const char *dir = *state;
    char nii[1024], raw[1024], dims[64], sp[64], a[1024], b[1024], c[1024];
    sw_volume_desc d;
    snprintf(nii, sizeof(nii), "%s", write_phantom(dir, 0, &d));
    snprintf(raw, sizeof(raw), "%s", write_phantom(dir, 1, &d));
    snprintf(dims, sizeof(dims), "%ux%ux%u", d.dims[0], d.dims[1], d.dims[2]);
    snprintf(sp, sizeof(sp), "%g,%g,%g", d.spacing[0], d.spacing[1], d.spacing[2]);
    snprintf(a, sizeof(a), "%s", tu_path(dir, "none.png"));
    snprintf(b, sizeof(b), "%s", tu_path(dir, "raw.png"));
    snprintf(c, sizeof(c), "%s", tu_path(dir, "oriented.png"));
    run_ok(cli_run(nii, "--size", "64x64", "--orientation", "none", "-o", a, NULL));
    run_ok(cli_run(raw, "--dims", dims, "--spacing", sp, "--size", "64x64", "-o", b, NULL));
    run_ok(cli_run(nii, "--size", "64x64", "-o", c, NULL));
    assert_true(cli_same_pixels(a, b));
    assert_false(cli_same_pixels(a, c));
    assert_true(strncmp(png_text_of(a, "View"), "index space, ", 13) == 0);
}

/* --view on a file without orientation: a warning that the index axes
   stand in for the patient's, then the picture. */
static void test_view_on_a_raw_file_warns(void **state)
{
    const char *dir = *state;
    char raw[1024], dims[64], png[1024];
    sw_volume_desc d;
    cli_result r;
    snprintf(raw, sizeof(raw), "%s", write_phantom(dir, 1, &d));
    snprintf(dims, sizeof(dims), "%ux%ux%u", d.dims[0], d.dims[1], d.dims[2]);
    snprintf(png, sizeof(png), "%s", tu_path(dir, "raw.png"));
    r = cli_run(raw, "--dims", dims, "--size", "48x40", "--view", "left", "-o", png, NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "phantom.raw has no orientation"));
    cli_done(&r);
    cli_check_png_size(png, 48, 40);
    assert_true(strncmp(png_text_of(png, "View"), "left, ", 6) == 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_view_names_the_side, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_turntable_about_superior, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_orientation_none_is_index_space, cli_setup,
                                        cli_teardown),
        cmocka_unit_test_setup_teardown(test_view_on_a_raw_file_warns, cli_setup, cli_teardown),
    };
    return cmocka_run_group_tests_name("cli_views", tests, NULL, NULL);
}
