/*
 * test_tf_paraview.c - ParaView's colour maps: the colour spaces against
 * known values, the sampled transfer function against the colour space's
 * own interpolation (the reference), the JSON and XML readers and their
 * errors, and sw_transfer_load's choice by content.
 *
 * Debian has no ParaView to write files with, so the files here follow
 * ParaView's sources: the JSON is Remoting/Views/ColorMaps.json's own
 * presets ("Cool to Warm", "Black-Body Radiation", "X Ray"), the XML the
 * legacy form vtkSMTransferFunctionProxy::ConvertLegacyColorMapXMLToJSON
 * reads (<ColorMaps>, <ColorMap name space indexedLookup>, <Point x o r g
 * b>, <NaN r g b>).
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
#include "tf_color.h"

static const char presets[] =
    "[\n"
    "  {\n"
    "    \"ColorSpace\": \"Diverging\",\n"
    "    \"Name\": \"Cool to Warm\",\n"
    "    \"NanColor\": [1, 1, 0],\n"
    "    \"DefaultMap\": true,\n"
    "    \"RGBPoints\": [0, 0.23137254902, 0.298039215686, 0.752941176471,\n"
    "                  0.5, 0.865, 0.865, 0.865,\n"
    "                  1, 0.705882352941, 0.0156862745098, 0.149019607843]\n"
    "  },\n"
    "  {\n"
    "    \"ColorSpace\": \"RGB\",\n"
    "    \"Name\": \"Black-Body Radiation\",\n"
    "    \"NanColor\": [0, 0.498039215686, 1],\n"
    "    \"RGBPoints\": [0, 0, 0, 0, 0.4, 0.901960784314, 0, 0,\n"
    "                  0.8, 0.901960784314, 0.901960784314, 0, 1, 1, 1, 1]\n"
    "  },\n"
    "  {\n"
    "    \"ColorSpace\": \"RGB\",\n"
    "    \"Name\": \"X Ray\",\n"
    "    \"NanColor\": [1, 0, 0],\n"
    "    \"RGBPoints\": [0, 1, 1, 1, 1, 0, 0, 0],\n"
    "    \"Points\": [0, 0, 0.5, 0, 10, 0.8, 0.5, 0, 20, 0.2, 0.5, 0]\n"
    "  }\n"
    "]\n";

static sw_context *new_context(void)
{
    sw_context *ctx;
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    return ctx;
}

static void near3(const double got[3], double r, double g, double b, double tol)
{
    if (fabs(got[0] - r) > tol || fabs(got[1] - g) > tol || fabs(got[2] - b) > tol)
        fail_msg("got %.5f %.5f %.5f, want %.5f %.5f %.5f (within %g)", got[0], got[1], got[2],
                 r, g, b, tol);
}

/* ---- the colour spaces ---------------------------------------------------- */

static void test_srgb_and_lab(void **state)
{
    static const double red[3] = {1, 0, 0}, white[3] = {1, 1, 1}, black[3] = {0, 0, 0};
    double lab[3], rgb[3];
    (void)state;
    /* ((0.5 + 0.055) / 1.055)^2.4 = 0.21404 */
    assert_true(fabs(tf_color_decode(0.5) - 0.21404) < 1e-5);
    assert_true(fabs(tf_color_encode(tf_color_decode(0.3)) - 0.3) < 1e-12);
    /* sRGB red is L*a*b* (53.24, 80.09, 67.20) under D65 (Lindbloom's
       tables); VTK's rounded white and matrix move it by hundredths */
    tf_color_rgb_to_lab(red, lab);
    near3(lab, 53.24, 80.09, 67.20, 0.1);
    tf_color_rgb_to_lab(white, lab);
    near3(lab, 100, 0, 0, 0.01);
    tf_color_rgb_to_lab(black, lab);
    near3(lab, 0, 0, 0, 1e-9);
    tf_color_lab_to_rgb(lab, rgb);
    near3(rgb, 0, 0, 0, 1e-9);
    /* halfway from black to white in Lab is L* = 50: Y = (66/116)^3 =
       0.18419, encoded 1.055 * 0.18419^(1/2.4) - 0.055 = 0.4663 */
    tf_color_mix(TF_SPACE_LAB, 0, black, white, 0.5, rgb);
    near3(rgb, 0.4663, 0.4663, 0.4663, 0.001);
    /* and in RGB, the numbers themselves */
    tf_color_mix(TF_SPACE_RGB, 0, black, white, 0.25, rgb);
    near3(rgb, 0.25, 0.25, 0.25, 1e-12);
    /* a colour outside the display's gamut is scaled into it: L* 100 with
       a large a* has red above 1 */
    lab[0] = 100, lab[1] = 80, lab[2] = 0;
    tf_color_lab_to_rgb(lab, rgb);
    assert_true(rgb[0] <= 1 && rgb[1] >= 0 && rgb[2] <= 1 && fabs(rgb[0] - 1) < 1e-12);
}

static void test_hsv(void **state)
{
    static const double red[3] = {1, 0, 0}, blue[3] = {0, 0, 1}, orange[3] = {1, 0.5, 0};
    double hsv[3], rgb[3];
    (void)state;
    tf_color_rgb_to_hsv(orange, hsv);
    near3(hsv, 30.0 / 360, 1, 1, 1e-12); /* hue 30 degrees */
    tf_color_hsv_to_rgb(hsv, rgb);
    near3(rgb, 1, 0.5, 0, 1e-12);
    /* red (hue 0) to blue (hue 2/3): straight through 1/3, green ... */
    tf_color_mix(TF_SPACE_HSV, 0, red, blue, 0.5, rgb);
    near3(rgb, 0, 1, 0, 1e-12);
    /* ... or, wrapped, the short way back through 5/6, magenta */
    tf_color_mix(TF_SPACE_HSV, 1, red, blue, 0.5, rgb);
    near3(rgb, 1, 0, 1, 1e-12);
}

static void test_diverging(void **state)
{
    /* Moreland's cool-warm endpoints and his published table of the map
       (Diverging Color Maps for Scientific Visualization, 2009, and the
       33-entry table that goes with it): 0.25 -> (141, 176, 254), 0.5 ->
       (221, 221, 221), 0.75 -> (244, 154, 123), in 8-bit codes */
    static const double cool[3] = {0.230, 0.299, 0.754}, warm[3] = {0.706, 0.016, 0.150};
    static const double blue[3] = {0, 0, 1};
    double rgb[3], lab[3], msh[3], back[3];
    (void)state;
    tf_color_mix(TF_SPACE_DIVERGING, 0, cool, warm, 0.5, rgb);
    near3(rgb, 221 / 255.0, 221 / 255.0, 221 / 255.0, 1.0 / 255);
    tf_color_mix(TF_SPACE_DIVERGING, 0, cool, warm, 0.25, rgb);
    near3(rgb, 141 / 255.0, 176 / 255.0, 254 / 255.0, 1.5 / 255);
    tf_color_mix(TF_SPACE_DIVERGING, 0, cool, warm, 0.75, rgb);
    near3(rgb, 244 / 255.0, 154 / 255.0, 123 / 255.0, 1.5 / 255);
    tf_color_mix(TF_SPACE_DIVERGING, 0, cool, warm, 0, rgb);
    near3(rgb, cool[0], cool[1], cool[2], 1e-3);
    /* Msh is Lab in spherical form: there and back */
    tf_color_rgb_to_lab(blue, lab);
    tf_color_lab_to_msh(lab, msh);
    assert_true(fabs(msh[0] - sqrt(lab[0] * lab[0] + lab[1] * lab[1] + lab[2] * lab[2])) <
                1e-9);
    tf_color_msh_to_lab(msh, back);
    near3(back, lab[0], lab[1], lab[2], 1e-9);
}

/* ---- the sampled function against the reference ------------------------- */

/* The worst difference, on every channel after sRGB encoding, between
   tf's colour and the colour space's own interpolation between two
   control points, over n evenly spaced values of [x0, x1]. */
static double worst_error(const sw_transfer *tf, tf_color_space space, int wrap, double x0,
                          const double c0[3], double x1, const double c1[3], int n)
{
    double worst = 0, rgba[4], want[3];
    int i, k;
    for (i = 0; i <= n; i++) {
        const double t = (double)i / n;
        sw_transfer_eval(tf, x0 + t * (x1 - x0), rgba);
        tf_color_mix(space, wrap, c0, c1, t, want);
        for (k = 0; k < 3; k++)
            worst = fmax(worst, fabs(tf_color_encode(rgba[k]) - want[k]));
    }
    return worst;
}

static void test_sampling_accuracy(void **state)
{
    static const char *const spaces[] = {"RGB", "HSV", "Lab", "Diverging"};
    static const tf_color_space codes[] = {TF_SPACE_RGB, TF_SPACE_HSV, TF_SPACE_LAB,
                                           TF_SPACE_DIVERGING};
    static const double a[3] = {0.230, 0.299, 0.754}, b[3] = {0.706, 0.016, 0.150};
    static const double k0[3] = {0, 0, 0}, k1[3] = {1, 0.9, 0.2};
    sw_context *ctx = new_context();
    char text[512];
    int s, wrap;
    (void)state;
    for (s = 0; s < 4; s++) {
        for (wrap = 0; wrap < 2; wrap++) {
            sw_transfer *tf;
            size_t colors;
            double e1, e2;
            snprintf(text, sizeof(text),
                     "[{\"Name\": \"m\", \"ColorSpace\": \"%s\", \"HSVWrap\": %d, "
                     "\"RGBPoints\": [-5, %g, %g, %g, 20, %g, %g, %g, 30, %g, %g, %g, 100, %g, "
                     "%g, %g]}]",
                     spaces[s], wrap, a[0], a[1], a[2], b[0], b[1], b[2], k0[0], k0[1], k0[2],
                     k1[0], k1[1], k1[2]);
            assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
            if (sw_transfer_parse_paraview(tf, text, strlen(text), "m.json", NULL) != SW_OK)
                fail_msg("%s", sw_context_error(ctx));
            e1 = worst_error(tf, codes[s], wrap, -5, a, 20, b, 5000);
            e2 = worst_error(tf, codes[s], wrap, 30, k0, 100, k1, 5000);
            if (e1 > 1.0 / 512 || e2 > 1.0 / 512)
                fail_msg("%s wrap %d: worst errors %g, %g above 1/512", spaces[s], wrap, e1,
                         e2);
            sw_transfer_counts(tf, NULL, &colors, NULL);
            /* sampled, but not wastefully: a few dozen points a segment */
            assert_true(colors > 4 && colors < 400);
            sw_transfer_destroy(tf);
        }
    }
    sw_context_destroy(ctx);
}

/* ---- JSON --------------------------------------------------------------- */

static void test_json_presets(void **state)
{
    sw_context *ctx = new_context();
    sw_transfer *tf;
    double rgba[4], range[2], nan[3];
    size_t op, co, gr;
    (void)state;
    /* the first preset: Cool to Warm, Diverging, no opacity */
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    if (sw_transfer_parse_paraview(tf, presets, strlen(presets), "p.json", NULL) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    assert_int_equal(sw_transfer_preset_range(tf, range), 1);
    assert_true(range[0] == 0 && range[1] == 1);
    assert_int_equal(sw_transfer_nan_color(tf, nan), 1);
    near3(nan, 1, 1, 0, 0);
    assert_non_null(sw_transfer_note(tf));
    assert_non_null(strstr(sw_transfer_note(tf), "no opacity points"));
    /* the default opacity: ParaView's 0 to 1 over the range */
    sw_transfer_eval(tf, 0.25, rgba);
    assert_true(fabs(rgba[3] - 0.25) < 1e-12);
    /* the control point's own colour, 0.865 grey, at 0.5 */
    sw_transfer_eval(tf, 0.5, rgba);
    rgba[0] = tf_color_encode(rgba[0]), rgba[1] = tf_color_encode(rgba[1]);
    rgba[2] = tf_color_encode(rgba[2]);
    near3(rgba, 0.865, 0.865, 0.865, 1e-9);
    sw_transfer_counts(tf, &op, &co, &gr);
    assert_int_equal(op, 2);
    assert_int_equal(gr, 0);
    /* stretched over data 0..200, as ParaView applies a preset */
    assert_int_equal(sw_transfer_rescale(tf, 0, 1, 0, 200), SW_OK);
    sw_transfer_eval(tf, 50, rgba);
    assert_true(fabs(rgba[3] - 0.25) < 1e-12);
    assert_int_equal(sw_transfer_preset_range(tf, range), 1);
    assert_true(range[0] == 0 && range[1] == 200);
    assert_int_equal(sw_transfer_rescale(tf, 1, 1, 0, 1), SW_ERR_INVALID);
    sw_transfer_destroy(tf);

    /* by name: X Ray, RGB, with opacity points */
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(
        sw_transfer_parse_paraview(tf, presets, strlen(presets), "p.json", "X Ray"), SW_OK);
    assert_null(sw_transfer_note(tf));
    sw_transfer_eval(tf, 5, rgba);
    assert_true(fabs(rgba[3] - 0.4) < 1e-12);
    sw_transfer_eval(tf, 15, rgba);
    assert_true(fabs(rgba[3] - 0.5) < 1e-12);
    /* halfway in the numbers, 0.5 grey, is linear 0.214 */
    sw_transfer_eval(tf, 0.5, rgba);
    near3(rgba, 0.21404, 0.21404, 0.21404, 2e-3);
    sw_transfer_destroy(tf);

    /* one preset object, not in an array, is a file too */
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(
        sw_transfer_parse_paraview(tf, "{\"RGBPoints\": [3, 1, 0, 0]}", 27, "one.json", NULL),
        SW_OK);
    sw_transfer_eval(tf, 100, rgba);
    near3(rgba, 1, 0, 0, 0);
    assert_int_equal(sw_transfer_nan_color(tf, NULL), 0);
    sw_transfer_destroy(tf);
    sw_context_destroy(ctx);
}

static void test_opacity_midpoint_sharpness(void **state)
{
    /* vtkPiecewiseFunction's header: the midpoint is where the curve is
       halfway between the two values; sharpness 1 is a step there */
    static const char text[] = "[{\"RGBPoints\": [0, 1, 1, 1, 1, 1, 1, 1],"
                               " \"Points\": [0, 0, 0.25, 0, 1, 1, 0.5, 0,"
                               "              2, 0, 0.5, 1, 3, 1, 0.5, 0]}]";
    sw_context *ctx = new_context();
    sw_transfer *tf;
    double rgba[4];
    (void)state;
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    if (sw_transfer_parse_paraview(tf, text, strlen(text), "o.json", NULL) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    sw_transfer_eval(tf, 0.25, rgba); /* the midpoint: halfway */
    assert_true(fabs(rgba[3] - 0.5) < 2.0 / 1024);
    sw_transfer_eval(tf, 0.125, rgba); /* linear on each side of it */
    assert_true(fabs(rgba[3] - 0.25) < 2.0 / 1024);
    sw_transfer_eval(tf, 0.625, rgba);
    assert_true(fabs(rgba[3] - 0.75) < 2.0 / 1024);
    sw_transfer_eval(tf, 2.4, rgba); /* sharpness 1: 0 until halfway ... */
    assert_true(rgba[3] < 2.0 / 1024);
    sw_transfer_eval(tf, 2.6, rgba); /* ... then 1 */
    assert_true(rgba[3] > 1 - 2.0 / 1024);
    sw_transfer_destroy(tf);
    sw_context_destroy(ctx);
}

static void check_error(sw_context *ctx, const char *text, const char *name, const char *preset,
                        sw_status want, const char *msg)
{
    sw_transfer *tf;
    size_t op, co;
    sw_status st;
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 0, 0.5), SW_OK);
    st = sw_transfer_parse_paraview(tf, text, strlen(text), name, preset);
    if (st != want || strstr(sw_context_error(ctx), msg) == NULL)
        fail_msg("%s: status %d \"%s\" (want %d \"%s\")", text, st, sw_context_error(ctx), want,
                 msg);
    /* nothing half-added */
    sw_transfer_counts(tf, &op, &co, NULL);
    assert_int_equal(op, 1);
    assert_int_equal(co, 0);
    assert_int_equal(sw_transfer_preset_range(tf, NULL), 0);
    sw_transfer_destroy(tf);
}

static void test_json_errors(void **state)
{
    sw_context *ctx = new_context();
    (void)state;
    /* syntax: the file, line and column */
    check_error(ctx, "[{\"Name\": \"a\",\n  \"RGBPoints\": [0, 1, 1, ]}]", "a.json", NULL,
                SW_ERR_FORMAT, "a.json:2:");
    check_error(ctx, "[{\"Name\": \"a\", \"Name\": \"b\"}]", "a.json", NULL, SW_ERR_FORMAT,
                "a.json:1:");
    check_error(ctx, "[{\"RGBPoints\": [0, 1, 1]}]", "a.json", NULL, SW_ERR_FORMAT,
                "not groups of four");
    check_error(ctx, "[{\"RGBPoints\": [0, 1, 1, 2]}]", "a.json", NULL, SW_ERR_FORMAT,
                "RGBPoints[3] = 2 is outside [0,1]");
    check_error(ctx, "[{\"RGBPoints\": [0, 1, \"x\", 1]}]", "a.json", NULL, SW_ERR_FORMAT,
                "RGBPoints[2] is not a number");
    check_error(ctx,
                "[{\"Name\": \"c\", \"RGBPoints\": [0, 1, 1, 1], \"Points\": [0, 2, 0.5, 0]}]",
                "a.json", NULL, SW_ERR_FORMAT, "preset \"c\": Points[1] = 2");
    check_error(ctx, "[{\"ColorSpace\": \"Step\", \"RGBPoints\": [0, 1, 1, 1]}]", "a.json",
                NULL, SW_ERR_UNSUPPORTED, "ColorSpace \"Step\"");
    check_error(ctx, "[{\"IndexedColors\": [1, 0, 0]}]", "a.json", NULL, SW_ERR_UNSUPPORTED,
                "categorical");
    check_error(ctx, "[{\"Name\": \"e\"}]", "a.json", NULL, SW_ERR_FORMAT, "no colour points");
    check_error(ctx, "[]", "a.json", NULL, SW_ERR_FORMAT, "no presets");
    check_error(ctx, "[3]", "a.json", NULL, SW_ERR_FORMAT, "item 0 is not a preset object");
    check_error(ctx, "[{\"RGBPoints\": [0, 1, 1, 1], \"NanColor\": [1, 1]}]", "a.json", NULL,
                SW_ERR_FORMAT, "NanColor");
    check_error(
        ctx, presets, "p.json", "Jet", SW_ERR_FORMAT,
        "no preset named \"Jet\" (there are \"Cool to Warm\", \"Black-Body Radiation\", "
        "\"X Ray\")");
    check_error(ctx, "opacity 0 1\n", "t.json", NULL, SW_ERR_FORMAT,
                "not a ParaView colour map");
    sw_context_destroy(ctx);
}

/* ---- XML ---------------------------------------------------------------- */

static const char xml_maps[] =
    "<?xml version=\"1.0\"?>\n"
    "<ColorMaps>\n"
    "  <!-- the legacy form -->\n"
    "  <ColorMap name=\"Blue to Red Rainbow\" space=\"HSV\" indexedLookup=\"false\">\n"
    "    <Point x=\"0\" o=\"0\" r=\"0\" g=\"0\" b=\"1\"/>\n"
    "    <Point x=\"1\" o=\"1\" r=\"1\" g=\"0\" b=\"0\"/>\n"
    "    <NaN r=\"0.498039\" g=\"0.498039\" b=\"0.498039\"/>\n"
    "  </ColorMap>\n"
    "  <ColorMap name=\"Wrapped\" space=\"Wrapped\">\n"
    "    <Point x=\"10\" o=\"1\" r=\"1\" g=\"0\" b=\"0\"/>\n"
    "    <Point x=\"20\" o=\"1\" r=\"0\" g=\"0\" b=\"1\"/>\n"
    "  </ColorMap>\n"
    "</ColorMaps>\n";

static void test_xml(void **state)
{
    sw_context *ctx = new_context();
    sw_transfer *tf;
    double rgba[4], nan[3], range[2];
    (void)state;
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    if (sw_transfer_parse_paraview(tf, xml_maps, strlen(xml_maps), "m.xml", NULL) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    /* blue (hue 2/3) to red (hue 0) in HSV, not wrapped: green halfway */
    sw_transfer_eval(tf, 0.5, rgba);
    near3(rgba, 0, 1, 0, 2e-3);
    assert_int_equal(sw_transfer_nan_color(tf, nan), 1);
    near3(nan, 0.498039, 0.498039, 0.498039, 0);
    /* ParaView reads no opacity from the XML: its default ramp */
    assert_non_null(sw_transfer_note(tf));
    sw_transfer_eval(tf, 0.5, rgba);
    assert_true(fabs(rgba[3] - 0.5) < 1e-12);
    sw_transfer_destroy(tf);

    /* by name; Wrapped is HSV the short way: magenta halfway */
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(
        sw_transfer_parse_paraview(tf, xml_maps, strlen(xml_maps), "m.xml", "Wrapped"), SW_OK);
    sw_transfer_eval(tf, 15, rgba);
    near3(rgba, 1, 0, 1, 2e-3);
    assert_int_equal(sw_transfer_preset_range(tf, range), 1);
    assert_true(range[0] == 10 && range[1] == 20);
    assert_int_equal(sw_transfer_nan_color(tf, NULL), 0);
    sw_transfer_destroy(tf);

    /* a lone ColorMap */
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(
        sw_transfer_parse_paraview(
            tf,
            "<ColorMap space=\"Lab\"><Point x=\"0\" r=\"0\" g=\"0\" b=\"0\"/>"
            "<Point x=\"1\" r=\"1\" g=\"1\" b=\"1\"/></ColorMap>",
            strlen("<ColorMap space=\"Lab\"><Point x=\"0\" r=\"0\" g=\"0\" b=\"0\"/>"
                   "<Point x=\"1\" r=\"1\" g=\"1\" b=\"1\"/></ColorMap>"),
            "lone.xml", NULL),
        SW_OK);
    sw_transfer_eval(tf, 0.5, rgba); /* L* 50 (see test_srgb_and_lab) */
    assert_true(fabs(tf_color_encode(rgba[0]) - 0.4663) < 2e-3);
    sw_transfer_destroy(tf);

    check_error(ctx, "<ColorMaps>\n<ColorMap>\n<Point x=\"0\" r=\"2\" g=\"0\" b=\"0\"/>",
                "b.xml", NULL, SW_ERR_FORMAT,
                "b.xml:3:1: <Point r=\"2\">: expected a number in");
    check_error(ctx, "<ColorMaps>\n <ColorMap>\n  <Point x=\"0\" g=\"0\" b=\"0\"/>", "b.xml",
                NULL, SW_ERR_FORMAT, "b.xml:3:3: <Point> lacks the attribute r");
    check_error(ctx, "<ColorMaps>\n<ColorMap>\n</ColorMaps>", "b.xml", NULL, SW_ERR_FORMAT,
                "b.xml:3:3: mismatched tag");
    check_error(ctx, "<Colormap/>", "b.xml", NULL, SW_ERR_FORMAT, "expected <ColorMaps>");
    check_error(ctx, "<!DOCTYPE x [<!ENTITY a \"b\">]><ColorMap/>", "b.xml", NULL,
                SW_ERR_FORMAT, "DOCTYPE");
    check_error(ctx, "<ColorMap indexedLookup=\"true\"/>", "b.xml", NULL, SW_ERR_UNSUPPORTED,
                "categorical");
    check_error(ctx, "<ColorMap space=\"Lab/CIEDE2000\"/>", "b.xml", NULL, SW_ERR_UNSUPPORTED,
                "space");
    check_error(ctx, "<ColorMap/>", "b.xml", NULL, SW_ERR_FORMAT, "no colour points");
    check_error(ctx, xml_maps, "m.xml", "Jet", SW_ERR_FORMAT,
                "no colour map named \"Jet\" (there are \"Blue to Red Rainbow\", \"Wrapped\")");
    sw_context_destroy(ctx);
}

/* ---- sw_transfer_load ------------------------------------------------------ */

static void test_load_by_content(void **state)
{
    const char *dir = tu_tmpdir();
    char path[4096];
    sw_context *ctx = new_context();
    sw_transfer *tf;
    double rgba[4];
    (void)state;
    assert_int_equal(tu_write_file(tu_path(dir, "p.json"), presets, strlen(presets)), 0);
    assert_int_equal(tu_write_file(tu_path(dir, "m.xml"), xml_maps, strlen(xml_maps)), 0);
    assert_int_equal(tu_write_file(tu_path(dir, "maps"), xml_maps, strlen(xml_maps)), 0);
    assert_int_equal(tu_write_file(tu_path(dir, "rules.json"), "opacity 0 1\n", 12), 0);
    assert_int_equal(tu_write_file(tu_path(dir, "x.xml"), "[{}]", 4), 0);
    assert_int_equal(tu_write_file(tu_path(dir, "a.tf"), "opacity 0 1\n", 12), 0);

    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_load(tf, tu_path(dir, "p.json")), SW_OK);
    assert_int_equal(sw_transfer_preset_range(tf, NULL), 1);
    sw_transfer_destroy(tf);
    /* a preset by name after the file's */
    snprintf(path, sizeof(path), "%s:X Ray", tu_path(dir, "p.json"));
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    if (sw_transfer_load(tf, path) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    sw_transfer_eval(tf, 15, rgba);
    assert_true(fabs(rgba[3] - 0.5) < 1e-12);
    sw_transfer_destroy(tf);
    snprintf(path, sizeof(path), "%s:Nope", tu_path(dir, "m.xml"));
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_load(tf, path), SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "no colour map named \"Nope\""));
    /* XML without the extension, by its '<' */
    assert_int_equal(sw_transfer_load(tf, tu_path(dir, "maps")), SW_OK);
    sw_transfer_destroy(tf);
    /* a name and content that disagree */
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_load(tf, tu_path(dir, "rules.json")), SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "rules.json: named .json"));
    assert_int_equal(sw_transfer_load(tf, tu_path(dir, "x.xml")), SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "x.xml: named .xml"));
    snprintf(path, sizeof(path), "%s:Name", tu_path(dir, "none.json"));
    assert_int_equal(sw_transfer_load(tf, path), SW_ERR_OPEN);
    assert_non_null(strstr(sw_context_error(ctx), "none.json: cannot open"));
    /* the project's own format still reads as before */
    assert_int_equal(sw_transfer_load(tf, tu_path(dir, "a.tf")), SW_OK);
    assert_int_equal(sw_transfer_preset_range(tf, NULL), 0);
    sw_transfer_destroy(tf);
    sw_context_destroy(ctx);
    tu_rmtree(dir);
}

/* Every allocation of an import may fail: a clean SW_ERR_NOMEM, tf as it
   was, and nothing leaked (jansson's and expat's memory included). */
static void test_allocation_failures(void **state)
{
    const char *const texts[] = {presets, xml_maps};
    int which;
    (void)state;
    for (which = 0; which < 2; which++) {
        long k;
        for (k = 1; k < 4000; k++) {
            tu_counter c;
            sw_allocator a;
            sw_context *ctx;
            sw_transfer *tf;
            size_t co;
            sw_status st;
            memset(&c, 0, sizeof(c));
            c.fail_at = k;
            a = tu_counting_allocator(&c);
            assert_int_equal(sw_context_create(&a, &ctx), SW_OK);
            st = sw_transfer_create(ctx, &tf);
            if (st == SW_OK) {
                st = sw_transfer_parse_paraview(tf, texts[which], strlen(texts[which]), "f",
                                                NULL);
                assert_true(st == SW_OK || st == SW_ERR_NOMEM);
                sw_transfer_counts(tf, NULL, &co, NULL);
                assert_true(st == SW_OK ? co > 0 : co == 0);
                sw_transfer_destroy(tf);
            }
            sw_context_destroy(ctx);
            assert_int_equal(c.allocs, c.releases);
            if (st == SW_OK)
                break;
        }
        assert_true(k < 4000);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_srgb_and_lab),
        cmocka_unit_test(test_hsv),
        cmocka_unit_test(test_diverging),
        cmocka_unit_test(test_sampling_accuracy),
        cmocka_unit_test(test_json_presets),
        cmocka_unit_test(test_opacity_midpoint_sharpness),
        cmocka_unit_test(test_json_errors),
        cmocka_unit_test(test_xml),
        cmocka_unit_test(test_load_by_content),
        cmocka_unit_test(test_allocation_failures),
    };
    return cmocka_run_group_tests_name("tf_paraview", tests, NULL, NULL);
}
