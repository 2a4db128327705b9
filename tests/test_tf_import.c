/*
 * test_tf_import.c - the transfer functions that come from elsewhere: 3D
 * Slicer's volume properties (.vp) and presets, the named colour maps,
 * the extension dispatcher of sw_transfer_import, and sw_transfer_format's
 * .tf text read back.
 *
 * Debian has no 3D Slicer, so the .vp files here are written from the
 * format as Slicer's own writer lays it out (vtkMRMLVolumePropertyStorageNode::
 * WriteDataInternal in Modules/Loadable/VolumeRendering/MRML: interpolation,
 * shade, diffuse, ambient, specular, specular power, one a line, then
 * vtkMRMLVolumePropertyNode::DataToString of the scalar opacity, gradient
 * opacity and colour functions: a count, then the numbers, at 15 digits).
 * The numbers are the CT-Bone preset's (Slicer's presets.xml).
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

#include "testutil.h"
#include "transfer.h"

#define EPS 1e-12

/* CT-Bone as Slicer saves it: the volume property of its presets.xml
   written by WriteDataInternal. */
static const char ct_bone_vp[] =
    "1\n"
    "1\n"
    "0.9\n"
    "0.1\n"
    "0.2\n"
    "10\n"
    "8 -3024 0 -16.4458 0 641.385 0.715686 3071 0.705882\n"
    "4 0 1 255 1\n"
    "16 -3024 0 0 0 -16.4458 0.729412 0.254902 0.301961 641.385 0.905882 0.815686 "
    "0.552941 3071 1 1 1\n";

static int setup(void **state)
{
    sw_context *ctx;
    if (sw_context_create(NULL, &ctx) != SW_OK)
        return -1;
    *state = ctx;
    return 0;
}

static int teardown(void **state)
{
    sw_context_destroy(*state);
    return 0;
}

static double srgb_to_linear(double c)
{
    return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

/* A volume of spacing sx, sy, sz (the importers read only that). */
static sw_volume *volume_spaced(sw_context *ctx, double sx, double sy, double sz)
{
    static const uint8_t samples[8] = {0};
    sw_volume_desc d;
    sw_volume *vol;
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = d.dims[2] = 2;
    d.spacing[0] = sx;
    d.spacing[1] = sy;
    d.spacing[2] = sz;
    assert_int_equal(sw_volume_create(ctx, &d, samples, &vol), SW_OK);
    return vol;
}

static void test_slicer_ct_bone(void **state)
{
    sw_context *ctx = *state;
    sw_transfer *tf;
    double rgba[4], m[4];
    size_t a, c, g;
    int shading = -1;

    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(
        sw_transfer_parse_slicer(tf, ct_bone_vp, strlen(ct_bone_vp), "CT-Bone.vp", NULL),
        SW_OK);
    sw_transfer_counts(tf, &a, &c, &g);
    /* the gradient curve is 1 everywhere: left out */
    assert_true(a == 4 && c == 4 && g == 0);
    /* spacing 1 mm: the opacities as written */
    sw_transfer_eval(tf, 641.385, rgba);
    assert_true(fabs(rgba[3] - 0.715686) < EPS);
    /* halfway between two points, linear */
    sw_transfer_eval(tf, (641.385 + 3071) / 2, rgba);
    assert_true(fabs(rgba[3] - (0.715686 + 0.705882) / 2) < EPS);
    sw_transfer_eval(tf, -3024, rgba);
    assert_true(rgba[3] == 0 && rgba[0] == 0);
    /* colours: Slicer's sRGB as linear light */
    sw_transfer_eval(tf, -16.4458, rgba);
    assert_true(fabs(rgba[0] - srgb_to_linear(0.729412)) < EPS);
    assert_true(fabs(rgba[1] - srgb_to_linear(0.254902)) < EPS);
    assert_true(fabs(rgba[2] - srgb_to_linear(0.301961)) < EPS);
    /* the shading: line 3 is diffuse, line 4 ambient */
    assert_int_equal(sw_transfer_get_shading(tf, &shading, m), SW_TF_SHADING | SW_TF_MATERIAL);
    assert_int_equal(shading, 1);
    assert_true(m[0] == 0.1 && m[1] == 0.9 && m[2] == 0.2 && m[3] == 10);
    sw_transfer_destroy(tf);
}

/* Opacity per mm becomes opacity per smallest spacing; gradient
   magnitudes per mm become per voxel. */
static void test_slicer_units(void **state)
{
    static const char vp[] = "1\n0\n1\n0.2\n0\n1\n"
                             "4 0 0 100 0.5\n"
                             "6 0 0 10 0.5 20 1\n"
                             "\n";
    sw_context *ctx = *state;
    sw_volume *vol = volume_spaced(ctx, 0.5, 0.75, 2);
    sw_transfer *tf;
    double rgba[4];
    size_t c;
    int shading = -1;

    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_parse_slicer(tf, vp, strlen(vp), "u.vp", vol), SW_OK);
    sw_transfer_eval(tf, 100, rgba);
    /* 0.5 over 1 mm is 1 - 0.5^0.5 over the 0.5 mm the ruler counts in */
    assert_true(fabs(rgba[3] - (1 - sqrt(0.5))) < EPS);
    /* 10 per mm is 5 per voxel of 0.5 mm */
    assert_true(fabs(sw_transfer_gradient_factor(tf, 5) - 0.5) < EPS);
    assert_true(fabs(sw_transfer_gradient_factor(tf, 10) - 1) < EPS);
    /* an empty colour line: no colour points, white */
    sw_transfer_counts(tf, NULL, &c, NULL);
    assert_int_equal(c, 0);
    assert_int_equal(sw_transfer_get_shading(tf, &shading, NULL),
                     SW_TF_SHADING | SW_TF_MATERIAL);
    assert_int_equal(shading, 0);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);

    /* a magnitude that is finite per mm but not per voxel of 2 mm */
    vol = volume_spaced(ctx, 2, 2, 2);
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(
        sw_transfer_parse_slicer(tf, "1\n1\n1\n0\n0\n1\n\n2 1e308 0.5\n\n", 26, "big.vp", vol),
        SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "big.vp:8: gradient magnitude 1e+308 is too "
                                                  "large for voxels of 2 mm"));
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* The centre pixel's opacity of a uniform block of nx x ny x nz voxels
   of the given spacing, seen along z, under a volume property whose
   opacity is a everywhere. */
static double block_alpha(sw_context *ctx, uint32_t nz, const double spacing[3], double a)
{
    enum { NXY = 8, W = 32 };
    static uint8_t samples[NXY * NXY * 32];
    static float rgba[W * W * 4];
    char vp[128];
    sw_volume_desc d;
    sw_volume *vol;
    sw_transfer *tf;
    sw_renderer *r;
    sw_render_options ro;
    sw_view view;
    sw_frame frame;

    assert_true(nz <= 32);
    memset(samples, 100, sizeof(samples));
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = NXY;
    d.dims[2] = nz;
    memcpy(d.spacing, spacing, sizeof(d.spacing));
    assert_int_equal(sw_volume_create(ctx, &d, samples, &vol), SW_OK);
    snprintf(vp, sizeof(vp), "1\n0\n1\n0.2\n0\n1\n2 0 %.17g\n\n4 0 1 1 1\n", a);
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_parse_slicer(tf, vp, strlen(vp), "block.vp", vol), SW_OK);
    assert_int_equal(sw_renderer_create(ctx, vol, tf, NULL, &r), SW_OK);
    sw_render_options_init(&ro);
    ro.shading = 0;
    ro.composite = SW_COMPOSITE_FLOAT;
    /* one sample a slice, each standing for the slices' distance: with a
       sample between each two slices, each of the 2 nz - 1 samples stands
       for half of it, nz - 1/2 distances in all; where a ray's length
       ends is the renderer's business, not the conversion's */
    ro.slice_samples = 1;
    assert_int_equal(sw_renderer_set_options(r, &ro), SW_OK);
    sw_view_init(&view);
    memset(&frame, 0, sizeof(frame));
    frame.width = frame.height = W;
    frame.rgba = rgba;
    frame.rgba_stride = 4 * W;
    frame.depth_threshold = 0.5;
    assert_int_equal(sw_render_frame(r, &view, &frame), SW_OK);
    sw_renderer_destroy(r);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
    return rgba[(W / 2 * W + W / 2) * 4 + 3];
}

/* Slicer's opacity is per mm of ray: a block 16 mm deep looks the same
   whatever its voxels, 1 - (1 - a)^16, rendered through the whole
   pipeline. */
static void test_slicer_opacity_per_mm_renders(void **state)
{
    static const double fine[3] = {1, 1, 1}, deep[3] = {1, 1, 2}, coarse[3] = {2, 2, 2};
    const double a = 0.05, want = 1 - pow(1 - a, 16);
    const double got[3] = {block_alpha(*state, 16, fine, a), block_alpha(*state, 8, deep, a),
                           block_alpha(*state, 8, coarse, a)};
    int k;
    for (k = 0; k < 3; k++)
        if (fabs(got[k] - want) > 0.01)
            fail_msg("block %d: opacity %.4f, 16 mm of %.2f per mm is %.4f", k, got[k], a,
                     want);
}

/* US-Fetal's gradient curve starts below 0: cut at 0, where it is the
   curve's value there; x that falls back is raised, as Slicer does. */
static void test_slicer_negative_gradient_and_order(void **state)
{
    static const char vp[] = "1\n1\n0.9\n0.1\n0.2\n10\n"
                             "6 0 0 50 1 40 0.5\n"
                             "8 -10 0 -1 1 20 1 90 1\n"
                             "4 0 1 1 1\n";
    sw_context *ctx = *state;
    sw_transfer *tf;
    double rgba[4];
    size_t a, g;

    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_parse_slicer(tf, vp, strlen(vp), "f.vp", NULL), SW_OK);
    sw_transfer_counts(tf, &a, NULL, &g);
    assert_true(a == 3 && g == 3);
    assert_true(fabs(sw_transfer_gradient_factor(tf, 0) - 1) < EPS);
    /* 40 after 50 is 50: a step from 1 to 0.5 */
    sw_transfer_eval(tf, 49.999, rgba);
    assert_true(rgba[3] > 0.99);
    sw_transfer_eval(tf, 50, rgba);
    assert_true(fabs(rgba[3] - 0.5) < EPS);
    sw_transfer_destroy(tf);
}

static void expect_slicer_error(sw_context *ctx, const char *text, const char *want)
{
    sw_transfer *tf;
    size_t a = 9, c = 9, g = 9;
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 0, 0.5), SW_OK);
    assert_int_equal(sw_transfer_parse_slicer(tf, text, strlen(text), "bad.vp", NULL),
                     SW_ERR_FORMAT);
    if (strstr(sw_context_error(ctx), want) == NULL)
        fail_msg("error '%s' lacks '%s'", sw_context_error(ctx), want);
    /* nothing added, no shading */
    sw_transfer_counts(tf, &a, &c, &g);
    assert_true(a == 1 && c == 0 && g == 0);
    assert_int_equal(sw_transfer_get_shading(tf, NULL, NULL), 0);
    sw_transfer_destroy(tf);
}

static void test_slicer_errors(void **state)
{
    sw_context *ctx = *state;
    expect_slicer_error(ctx, "", "bad.vp:1: the file ends early");
    expect_slicer_error(ctx, "1\n1\n0.9\n0.1\n0.2\n10\n4 0 0 1 1\n",
                        "bad.vp:8: the file ends early");
    expect_slicer_error(ctx, "2\n1\n0.9\n0.1\n0.2\n10\n\n\n\n",
                        "bad.vp:1: the interpolation type 2 is neither 0 nor 1");
    expect_slicer_error(ctx, "1\n1 1\n0.9\n0.1\n0.2\n10\n\n\n\n",
                        "bad.vp:2: expected the shade flag alone on its line");
    expect_slicer_error(ctx, "1\n1\n-0.9\n0.1\n0.2\n10\n\n\n\n",
                        "bad.vp:3: the diffuse -0.9 is negative");
    expect_slicer_error(ctx, "1\n1\n0.9\nx\n0.2\n10\n\n\n\n",
                        "bad.vp:4: ambient 'x' is not a number");
    expect_slicer_error(ctx, "1\n1\n0.9\n0.1\n0.2\n10\n3 0 0 1\n\n\n",
                        "bad.vp:7: the scalar opacity's count 3 is not a multiple of 2");
    expect_slicer_error(ctx, "1\n1\n0.9\n0.1\n0.2\n10\n4 0 0 1\n\n\n",
                        "bad.vp:7: the scalar opacity's count says 4 numbers, 3 follow");
    expect_slicer_error(ctx, "1\n1\n0.9\n0.1\n0.2\n10\n2 0 1.5\n\n\n",
                        "bad.vp:7: opacity 1.5 is outside [0,1]");
    expect_slicer_error(ctx, "1\n1\n0.9\n0.1\n0.2\n10\n\n2 0 nan\n\n",
                        "bad.vp:8: gradient opacity 'nan' is not a number");
    expect_slicer_error(ctx, "1\n1\n0.9\n0.1\n0.2\n10\n\n\n8 0 0 0 0 1 1 1\n",
                        "bad.vp:9: the colour's count says 8 numbers, 7 follow");
    expect_slicer_error(ctx, "1\n1\n0.9\n0.1\n0.2\n10\n\n\n4 0 0 2 0\n",
                        "bad.vp:9: green 2 is outside [0,1]");
    expect_slicer_error(ctx, "1\n1\n0.9\n0.1\n0.2\n10\n\n\n\n\nmore\n",
                        "bad.vp:11: text after the colour line");
    expect_slicer_error(ctx, "1\n1\n0.9\n0.1\n0.2\n10\n-4 0 0 1 1\n\n\n",
                        "bad.vp:7: the scalar opacity's count '-4' is not a whole number");
}

/* Every preset reads; CT-Bone is the file Slicer saves for it. */
static void test_presets(void **state)
{
    sw_context *ctx = *state;
    sw_volume *vol = volume_spaced(ctx, 0.7, 0.7, 1.5);
    sw_transfer *a, *b;
    size_t i, n = sw_preset_count(), len;
    char *ta, *tb;
    int seen_bone = 0, seen_mr = 0;

    assert_true(n >= 25);
    assert_null(sw_preset_name(n));
    assert_null(sw_preset_description(n));
    for (i = 0; i < n; i++) {
        size_t o = 0;
        assert_non_null(sw_preset_description(i));
        assert_true(strlen(sw_preset_description(i)) < 80);
        seen_bone |= strcmp(sw_preset_name(i), "CT-Bone") == 0;
        seen_mr |= strcmp(sw_preset_name(i), "MR-Default") == 0;
        assert_int_equal(sw_transfer_create(ctx, &a), SW_OK);
        assert_int_equal(sw_transfer_preset(a, sw_preset_name(i), vol), SW_OK);
        sw_transfer_counts(a, &o, NULL, NULL);
        assert_true(o >= 2);
        assert_int_equal(sw_transfer_get_shading(a, NULL, NULL),
                         SW_TF_SHADING | SW_TF_MATERIAL);
        sw_transfer_destroy(a);
    }
    assert_true(seen_bone && seen_mr);

    assert_int_equal(sw_transfer_create(ctx, &a), SW_OK);
    assert_int_equal(sw_transfer_create(ctx, &b), SW_OK);
    assert_int_equal(sw_transfer_preset(a, "ct-bone", vol), SW_OK); /* case aside */
    assert_int_equal(sw_transfer_parse_slicer(b, ct_bone_vp, strlen(ct_bone_vp), "b", vol),
                     SW_OK);
    len = sw_transfer_format(a, NULL, 0);
    assert_int_equal(len, sw_transfer_format(b, NULL, 0));
    ta = malloc(len + 1);
    tb = malloc(len + 1);
    assert_true(ta != NULL && tb != NULL);
    sw_transfer_format(a, ta, len + 1);
    sw_transfer_format(b, tb, len + 1);
    assert_string_equal(ta, tb);
    free(ta);
    free(tb);
    assert_int_equal(sw_transfer_preset(a, "CT-Nothing", vol), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "preset 'CT-Nothing' is unknown"));
    sw_transfer_destroy(a);
    sw_transfer_destroy(b);
    sw_volume_destroy(vol);
}

/* The published tables' entries, at the entries' own t. */
static void test_colormap_values(void **state)
{
    static const struct {
        const char *name;
        double t, rgb[3], tol;
    } known[] = {
        /* matplotlib's _cm_listed.py, entries 0, 128, 255 */
        {"viridis", 0, {0.267004, 0.004874, 0.329415}, 1e-6},
        {"viridis", 128.0 / 255, {0.127568, 0.566949, 0.550556}, 1e-6},
        {"viridis", 1, {0.993248, 0.906157, 0.143936}, 1e-6},
        {"turbo", 0, {0.18995, 0.07176, 0.23217}, 1e-6},
        {"turbo", 1, {0.4796, 0.01583, 0.01055}, 1e-6},
        {"magma", 0, {0.001462, 0.000466, 0.013866}, 1e-6},
        {"magma", 1, {0.987053, 0.991438, 0.749504}, 1e-6},
        /* matplotlib's hot: red rises first, from 0.0416 */
        {"hot", 0, {0.0416, 0, 0}, 1e-6},
        {"hot", 1, {1, 1, 1}, 1e-6},
        /* Moreland's table (2009): 59 76 192, 221 221 221, 180 4 38 of 255 */
        {"cool-to-warm", 0, {59 / 255.0, 76 / 255.0, 192 / 255.0}, 0.003},
        {"cool-to-warm", 0.5, {221 / 255.0, 221 / 255.0, 221 / 255.0}, 0.005},
        {"cool-to-warm", 1, {180 / 255.0, 4 / 255.0, 38 / 255.0}, 0.003},
        {"grey", 0.25, {0.25, 0.25, 0.25}, 1e-12},
        {"gray", 2, {1, 1, 1}, 1e-12},
    };
    double rgb[3];
    size_t i;
    int k;
    (void)state;

    for (i = 0; i < sizeof(known) / sizeof(known[0]); i++) {
        assert_int_equal(sw_colormap_eval(known[i].name, known[i].t, rgb), 1);
        for (k = 0; k < 3; k++)
            if (fabs(rgb[k] - known[i].rgb[k]) > known[i].tol)
                fail_msg("%s at %g: component %d is %.6f, published %.6f", known[i].name,
                         known[i].t, k, rgb[k], known[i].rgb[k]);
    }
    /* between entries 0 and 1, linear */
    assert_int_equal(sw_colormap_eval("viridis", 0.5 / 255, rgb), 1);
    assert_true(fabs(rgb[0] - (0.267004 + 0.268510) / 2) < 1e-6);
    assert_int_equal(sw_colormap_eval("jet", 0.5, rgb), 0);
    assert_int_equal(sw_colormap_count(), 9);
    for (i = 0; i < sw_colormap_count(); i++)
        assert_int_equal(sw_colormap_eval(sw_colormap_name(i), 0.3, rgb), 1);
    assert_null(sw_colormap_name(sw_colormap_count()));
}

static void test_colormap_on_transfer(void **state)
{
    sw_context *ctx = *state;
    sw_transfer *tf;
    double rgba[4], rgb[3], lo = 0, hi = 0;
    size_t c;

    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 5, 1, 0, 0), SW_OK);
    assert_int_equal(sw_transfer_colormap(tf, "viridis", 100, 355), SW_OK);
    sw_transfer_counts(tf, NULL, &c, NULL);
    assert_int_equal(c, 256); /* the red point replaced */
    sw_transfer_eval(tf, 100 + 128, rgba);
    sw_colormap_eval("viridis", 128.0 / 255, rgb);
    assert_true(fabs(rgba[1] - srgb_to_linear(rgb[1])) < 1e-9);
    sw_transfer_eval(tf, 1000, rgba);
    assert_true(fabs(rgba[0] - srgb_to_linear(0.993248)) < 1e-6);
    assert_int_equal(sw_transfer_colormap(tf, "jet", 0, 1), SW_ERR_INVALID);
    assert_non_null(
        strstr(sw_context_error(ctx), "colour map 'jet' is unknown (known: grey, "));
    assert_int_equal(sw_transfer_colormap(tf, "hot", 1, 1), SW_ERR_INVALID);

    /* the span: last lowest point before the first highest */
    assert_int_equal(sw_transfer_opacity_span(tf, &lo, &hi), 0);
    assert_int_equal(sw_transfer_add_opacity(tf, -10, 0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 20, 0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 60, 0.8), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 90, 0.8), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 200, 0.1), SW_OK);
    assert_int_equal(sw_transfer_opacity_span(tf, &lo, &hi), 1);
    assert_true(lo == 20 && hi == 60);
    sw_transfer_destroy(tf);
}

/* Formatted, parsed back: the same curves to the bit, and the shading. */
static void test_format_round_trip(void **state)
{
    sw_context *ctx = *state;
    sw_transfer *a, *b;
    double m[4] = {0.25, 0.5, 0.125, 7}, got[4], ra[4], rb[4];
    size_t len, i;
    char *text, small[16];
    int shading = -1;

    srand(7);
    assert_int_equal(sw_transfer_create(ctx, &a), SW_OK);
    for (i = 0; i < 40; i++) {
        const double x = (rand() % 2000) / 7.0 - 100, y = rand() / (double)RAND_MAX;
        assert_int_equal(sw_transfer_add_opacity(a, x, y), SW_OK);
        assert_int_equal(sw_transfer_add_color(a, x / 3, y, 1 - y, y * y), SW_OK);
        if (i % 4 == 0)
            assert_int_equal(sw_transfer_add_gradient(a, fabs(x), y), SW_OK);
    }
    assert_int_equal(sw_transfer_add_opacity(a, 10, 0.3), SW_OK); /* steps at 10 */
    assert_int_equal(sw_transfer_add_opacity(a, 10, 0.9), SW_OK);
    assert_int_equal(sw_transfer_set_shading(a, 0, m), SW_OK);
    len = sw_transfer_format(a, NULL, 0);
    text = malloc(len + 1);
    assert_non_null(text);
    assert_int_equal(sw_transfer_format(a, text, len + 1), len);
    assert_int_equal(strlen(text), len);
    /* too small a buffer: cut short, still a string, the same length */
    assert_int_equal(sw_transfer_format(a, small, sizeof(small)), len);
    assert_int_equal(strlen(small), sizeof(small) - 1);
    assert_memory_equal(small, text, sizeof(small) - 1);

    assert_int_equal(sw_transfer_create(ctx, &b), SW_OK);
    assert_int_equal(sw_transfer_parse(b, text, len, "saved.tf"), SW_OK);
    for (i = 0; i <= 4000; i++) {
        const double x = -150 + i * 0.1;
        sw_transfer_eval(a, x, ra);
        sw_transfer_eval(b, x, rb);
        assert_memory_equal(ra, rb, sizeof(ra));
        assert_true(sw_transfer_gradient_factor(a, fabs(x)) ==
                    sw_transfer_gradient_factor(b, fabs(x)));
    }
    assert_int_equal(sw_transfer_get_shading(b, &shading, got), SW_TF_SHADING | SW_TF_MATERIAL);
    assert_int_equal(shading, 0);
    assert_memory_equal(got, m, sizeof(m));
    assert_int_equal(sw_transfer_set_shading(b, 2, NULL), SW_ERR_INVALID);
    m[1] = -1;
    assert_int_equal(sw_transfer_set_shading(b, 1, m), SW_ERR_INVALID);
    free(text);
    sw_transfer_destroy(a);
    sw_transfer_destroy(b);
}

static void test_shading_rules(void **state)
{
    static const char good[] = "shading off\nmaterial 0.1 0.8 0 3\nshading on\n";
    sw_context *ctx = *state;
    sw_transfer *tf;
    double m[4];
    int shading = -1;

    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_get_shading(tf, &shading, m), 0);
    assert_int_equal(sw_transfer_parse(tf, good, strlen(good), "s.tf"), SW_OK);
    assert_int_equal(sw_transfer_get_shading(tf, &shading, m), SW_TF_SHADING | SW_TF_MATERIAL);
    assert_true(shading == 1 && m[0] == 0.1 && m[1] == 0.8 && m[2] == 0 && m[3] == 3);
    assert_int_equal(sw_transfer_parse(tf, "shading maybe\n", 14, "s.tf"), SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "s.tf:1: expected 'shading on' or"));
    assert_int_equal(sw_transfer_parse(tf, "material 1 2 3\n", 15, "s.tf"), SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "s.tf:1: expected 4 numbers after"));
    assert_int_equal(sw_transfer_parse(tf, "material 1 2 -3 4\n", 18, "s.tf"), SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "s.tf:1: specular -3 is negative"));
    sw_transfer_destroy(tf);
}

/* The dispatcher: extension first, checked against the content. */
static void expect_import(sw_context *ctx, const char *dir, const char *name, const char *text,
                          sw_status want, const char *message)
{
    const char *path = tu_path(dir, name);
    sw_transfer *tf;
    size_t a = 9;
    assert_int_equal(tu_write_file(path, text, strlen(text)), 0);
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_import(tf, path, NULL), want);
    sw_transfer_counts(tf, &a, NULL, NULL);
    if (want == SW_OK) {
        assert_true(a > 0 || message == NULL);
    } else {
        assert_int_equal(a, 0);
        if (strstr(sw_context_error(ctx), message) == NULL)
            fail_msg("%s: error '%s' lacks '%s'", name, sw_context_error(ctx), message);
    }
    sw_transfer_destroy(tf);
}

static void test_import_dispatch(void **state)
{
    static const char tf_text[] = "# skin\nopacity 40 0\nopacity 90 1\n";
    sw_context *ctx = *state;
    const char *dir = tu_tmpdir();

    expect_import(ctx, dir, "a.tf", tf_text, SW_OK, "");
    expect_import(ctx, dir, "a.vp", ct_bone_vp, SW_OK, "");
    expect_import(ctx, dir, "A.VP", ct_bone_vp, SW_OK, "");
    /* Slicer's other name for a volume property, and no extension */
    expect_import(ctx, dir, "b.txt", ct_bone_vp, SW_OK, "");
    expect_import(ctx, dir, "bone", ct_bone_vp, SW_OK, "");
    expect_import(ctx, dir, "skin", tf_text, SW_OK, "");
    expect_import(ctx, dir, "empty", "# nothing yet\n", SW_OK, NULL);
    expect_import(ctx, dir, "c.vp", tf_text, SW_ERR_FORMAT,
                  "c.vp: named .vp, a 3D Slicer volume property, but its content is a "
                  "shearwarp transfer function; rename it");
    expect_import(ctx, dir, "d.tf", ct_bone_vp, SW_ERR_FORMAT,
                  "d.tf: named .tf, a shearwarp transfer function, but its content is a 3D "
                  "Slicer volume property");
    expect_import(ctx, dir, "e.tf", "[{\"Name\": \"Cool to Warm\"}]\n", SW_ERR_FORMAT,
                  "e.tf: named .tf, a shearwarp transfer function, but its content is a "
                  "ParaView JSON colour map; rename it");
    /* content that is JSON is read as ParaView's, whatever the name */
    expect_import(ctx, dir, "f.json", "{\"x\": 1}\n", SW_ERR_FORMAT, "f.json");
    expect_import(ctx, dir, "f.dat", "{\"x\": 1}\n", SW_ERR_FORMAT, "f.dat");
    expect_import(ctx, dir, "j.xml", tf_text, SW_ERR_FORMAT,
                  "j.xml: named .xml, a ParaView XML colour map, but its content is a "
                  "shearwarp transfer function; rename it");
    expect_import(ctx, dir, "g.dat", "hello\n", SW_ERR_FORMAT,
                  "g.dat: the extension .dat is none of the transfer function formats' "
                  "(.tf, .vp, .json, .xml)");
    expect_import(ctx, dir, "h", "hello\n", SW_ERR_FORMAT,
                  "h: no extension, and the content is none of the transfer function "
                  "formats' (.tf, .vp, .json, .xml)");
    /* a .vp that is broken is reported as a .vp */
    expect_import(ctx, dir, "i.vp", "1\n1\n0.9\n", SW_ERR_FORMAT,
                  "i.vp:4: the file ends early");
    tu_rmtree(dir);
}

static void test_import_allocation_failures(void **state)
{
    const char *dir = tu_tmpdir(), *path = tu_path(dir, "bone.vp");
    tu_counter c;
    sw_allocator al;
    long k, failed = 0;
    (void)state;

    assert_int_equal(tu_write_file(path, ct_bone_vp, strlen(ct_bone_vp)), 0);
    for (k = 1; k < 40; k++) {
        sw_context *ctx;
        sw_transfer *tf = NULL;
        sw_status st;
        size_t a = 0;

        al = tu_counting_allocator(&c);
        c.fail_at = k;
        if (sw_context_create(&al, &ctx) != SW_OK) {
            failed++;
            continue;
        }
        st = sw_transfer_create(ctx, &tf);
        if (st == SW_OK) {
            st = sw_transfer_import(tf, path, NULL);
            sw_transfer_counts(tf, &a, NULL, NULL);
            assert_true(st == SW_OK ? a == 4 : a == 0);
        }
        if (st != SW_OK) {
            assert_int_equal(st, SW_ERR_NOMEM);
            failed++;
        }
        sw_transfer_destroy(tf);
        sw_context_destroy(ctx);
        assert_int_equal(c.allocs, c.releases);
    }
    assert_true(failed > 0 && failed < 39); /* the last ones ran clean */
    tu_rmtree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_slicer_ct_bone, setup, teardown),
        cmocka_unit_test_setup_teardown(test_slicer_units, setup, teardown),
        cmocka_unit_test_setup_teardown(test_slicer_negative_gradient_and_order, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_slicer_opacity_per_mm_renders, setup, teardown),
        cmocka_unit_test_setup_teardown(test_slicer_errors, setup, teardown),
        cmocka_unit_test_setup_teardown(test_presets, setup, teardown),
        cmocka_unit_test(test_colormap_values),
        cmocka_unit_test_setup_teardown(test_colormap_on_transfer, setup, teardown),
        cmocka_unit_test_setup_teardown(test_format_round_trip, setup, teardown),
        cmocka_unit_test_setup_teardown(test_shading_rules, setup, teardown),
        cmocka_unit_test_setup_teardown(test_import_dispatch, setup, teardown),
        cmocka_unit_test(test_import_allocation_failures),
    };
    return cmocka_run_group_tests_name("tf_import", tests, NULL, NULL);
}
