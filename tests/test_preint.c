/*
 * test_preint.c - pre-integrated classification (SW_COMPOSITE_PREINTEGRATED)
 * against exact answers: a thin feature of the transfer function that the
 * samples fall beside or on, and a thick band, where the exact opacity
 * follows from how long the ray stays in the feature; the same picture on
 * any thread count; and the options it refuses.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "scenes.h"
#include "shearwarp.h"
#include "testctx.h"
#include "testutil.h"

#define N_XY 24u
#define N_Z 64u
#define GRADE 4 /* data value per voxel along z */
#define PI 3.14159265358979323846

/* value = GRADE z: the data change along z only */
static sw_volume *ramp_volume(void)
{
    static uint8_t data[N_XY * N_XY * N_Z];
    sw_volume_desc d;
    sw_volume *vol;
    uint32_t x, y, z;
    for (z = 0; z < N_Z; z++)
        for (y = 0; y < N_XY; y++)
            for (x = 0; x < N_XY; x++)
                data[(z * N_XY + y) * N_XY + x] = (uint8_t)(GRADE * z);
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = N_XY;
    d.dims[2] = N_Z;
    assert_int_equal(sw_volume_create(ctx, &d, data, &vol), SW_OK);
    return vol;
}

/* Opacity alpha at the single value 128 (the class [127.5, 128.5)), 0
   elsewhere; white. */
static sw_transfer *thin_tf(double alpha)
{
    sw_transfer *tf;
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 127.9, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 128.0, alpha), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 128.1, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 0.0, 1.0, 1.0, 1.0), SW_OK);
    return tf;
}

static sw_renderer *make(const sw_volume *vol, const sw_transfer *tf, sw_composite mode,
                         unsigned threads)
{
    sc_options o;
    sw_renderer *r;
    sc_options_init(&o);
    o.frame.shading = 0;
    o.made_for.composite = o.frame.composite = mode;
    o.made_for.threads = o.frame.threads = threads;
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_OK);
    return r;
}

/* The opacity of the image's centre pixel at azimuth az. */
static double centre_alpha(sw_renderer *r, double az)
{
    enum { W = 64 };
    static float rgba[W * W * 4];
    sw_view v;
    sw_view_init(&v);
    v.azimuth = az;
    assert_int_equal(sw_render_float(r, &v, W, W, rgba, 4 * W), SW_OK);
    return rgba[4 * ((W / 2) * W + W / 2) + 3];
}

static void test_thin_feature_exact(void **state)
{
    /*
     * The ray meets the class of value 128 over 1/GRADE of a voxel along
     * z, 1 / (GRADE cos az) along itself: exact opacity 1 - (1 - alpha)^
     * (1 / (GRADE cos az)). The samples lie on the slices, at values
     * GRADE k: at azimuth 0 one falls on 128 exactly, and classifying the
     * sample (the colour ruler) gives the whole alpha, 3.1 times too much;
     * pre-integration integrates the segment. Stated tolerance 1% (the
     * segment's steps rounded to ticks; measured below 0.2%).
     */
    static const double az[] = {0.0, 20.0, 35.0};
    const double alpha = 0.5;
    sw_volume *vol = ramp_volume();
    sw_transfer *tf = thin_tf(alpha);
    sw_renderer *pre = make(vol, tf, SW_COMPOSITE_PREINTEGRATED, 1);
    sw_renderer *col = make(vol, tf, SW_COMPOSITE_COLOR_RULER, 1);
    unsigned i;
    (void)state;
    for (i = 0; i < sizeof(az) / sizeof(az[0]); i++) {
        const double exact = 1.0 - pow(1.0 - alpha, 1.0 / (GRADE * cos(az[i] * PI / 180)));
        const double p = centre_alpha(pre, az[i]), c = centre_alpha(col, az[i]);
        print_message("az %4.1f: exact %.4f, pre-integrated %.4f, colour ruler %.4f\n", az[i],
                      exact, p, c);
        assert_true(fabs(p - exact) <= 0.01 * exact);
        if (az[i] == 0.0)
            assert_true(c > 2.5 * exact); /* the point sample's answer */
    }
    sw_renderer_destroy(pre);
    sw_renderer_destroy(col);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* The largest relative error of the opacity against the thin shell's
   exact one (test_thin_shell_exact), over the pixels out to 0.7 R. */
static double shell_error(sw_renderer *r, uint32_t n, double R, double alpha, uint32_t *checked)
{
    enum { W = 96 };
    static float rgba[W * W * 4];
    /* at zoom 1 the bounding sphere, radius sqrt(3) n / 2, fits the image */
    const double scale = W / (sqrt(3.0) * n);
    double worst = 0.0;
    uint32_t x, y;
    sw_view v;
    sw_view_init(&v);
    v.azimuth = 33;
    v.elevation = 21;
    assert_int_equal(sw_render_float(r, &v, W, W, rgba, 4 * W), SW_OK);
    *checked = 0;
    for (y = 0; y < W; y++)
        for (x = 0; x < W; x++) {
            double dx = (x + 0.5 - W / 2.0) / scale, dy = (y + 0.5 - W / 2.0) / scale;
            double rho = sqrt(dx * dx + dy * dy), exact;
            if (rho > 0.7 * R)
                continue;
            exact = 1.0 - pow(1.0 - alpha, 0.25 / sqrt(1.0 - rho * rho / (R * R)));
            worst = fmax(worst, fabs(rgba[4 * (y * W + x) + 3] - exact) / exact);
            (*checked)++;
        }
    return worst;
}

static void test_thin_shell_exact(void **state)
{
    /*
     * A ball whose value falls through 128 at radius R, 8 a voxel
     * (value = 128 + 8 (R - r), clamped), and the thin feature at 128: a
     * spherical shell an eighth of a voxel thick. A ray at distance rho
     * from the centre crosses it twice, each over 1/8 / sqrt(1 - rho^2 /
     * R^2) of ray: exact opacity 1 - (1 - alpha)^(1/4 / sqrt(1 - rho^2 /
     * R^2)). Pixels out to rho = 0.7 R, at an oblique view. The voxels hold
     * the value rounded to a whole number, which moves the shell by up to
     * 1/16 voxel from voxel to voxel and changes its slope between them by
     * up to 1/8: stated 5% (measured: 3.7% at worst, below 1% on most
     * pixels; the colour ruler, which classifies the samples, is far off:
     * docs/rulers.md). The neighbourhood of classify_near.c's
     * classify_near_bits (every voxel within two of a value range that
     * crosses a visible class) keeps both samples of such a segment; with
     * the face neighbours alone segments lost their first sample.
     */
    enum { N = 48 };
    static uint8_t data[N * N * N];
    const double R = 16.0, alpha = 0.5, c = (N - 1) / 2.0;
    sw_volume_desc d;
    sw_volume *vol;
    sw_transfer *tf = thin_tf(alpha);
    sw_renderer *pre, *col;
    uint32_t x, y, z, checked;
    double worst, worst_col;
    (void)state;
    for (z = 0; z < N; z++)
        for (y = 0; y < N; y++)
            for (x = 0; x < N; x++) {
                double rr = sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
                double val = 128.0 + 8.0 * (R - rr);
                data[((size_t)z * N + y) * N + x] = (uint8_t)(val < 0     ? 0
                                                              : val > 255 ? 255
                                                                          : floor(val + 0.5));
            }
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = d.dims[2] = N;
    assert_int_equal(sw_volume_create(ctx, &d, data, &vol), SW_OK);
    pre = make(vol, tf, SW_COMPOSITE_PREINTEGRATED, 1);
    col = make(vol, tf, SW_COMPOSITE_COLOR_RULER, 1);
    worst = shell_error(pre, N, R, alpha, &checked);
    worst_col = shell_error(col, N, R, alpha, &checked);
    print_message("thin shell: %u pixels, largest relative error %.4f (colour ruler %.4f)\n",
                  checked, worst, worst_col);
    assert_true(checked > 400);
    assert_true(worst <= 0.05);
    sw_renderer_destroy(pre);
    sw_renderer_destroy(col);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

static void test_gradient_ramp_scales_the_step(void **state)
{
    /* the ramp's factor weighs the voxels as coverage does, so a factor of
       1/2 everywhere halves the segment's optical depth: exact opacity
       1 - (1 - alpha)^(1 / (2 GRADE)); a ramp at 0 for the volume's
       gradient (GRADE a voxel) hides it */
    const double alpha = 0.5, exact = 1.0 - pow(1.0 - alpha, 1.0 / (2.0 * GRADE));
    sw_volume *vol = ramp_volume();
    sw_transfer *tf = thin_tf(alpha);
    sw_renderer *r;
    double p;
    (void)state;
    assert_int_equal(sw_transfer_add_gradient(tf, 0.0, 0.5), SW_OK);
    assert_int_equal(sw_transfer_add_gradient(tf, 1000.0, 0.5), SW_OK);
    r = make(vol, tf, SW_COMPOSITE_PREINTEGRATED, 1);
    p = centre_alpha(r, 0.0);
    print_message("ramp 1/2: exact %.4f, pre-integrated %.4f\n", exact, p);
    assert_true(fabs(p - exact) <= 0.01 * exact);
    sw_renderer_destroy(r);
    sw_transfer_destroy(tf);
    tf = thin_tf(alpha);
    assert_int_equal(sw_transfer_add_gradient(tf, 2.0 * GRADE, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_gradient(tf, 3.0 * GRADE, 1.0), SW_OK);
    r = make(vol, tf, SW_COMPOSITE_PREINTEGRATED, 1);
    assert_true(centre_alpha(r, 0.0) == 0.0);
    sw_renderer_destroy(r);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

static void test_thick_feature_exact(void **state)
{
    /*
     * A band of one opacity, values 59.5 to 180.5 (z 14.875 to 45.125):
     * the centre ray stays inside the volume's sides while it crosses the
     * band at these views, so its exact opacity is 1 - (1 - alpha)^L, L
     * the band's 30.25 voxels of z over the cosine between the ray and z.
     * Pre-integration takes the band's edges where they are; the point
     * samples count whole segments there. Stated 1% (measured 0.1%).
     */
    static const double az[] = {0.0, 10.0}, el[] = {0.0, 5.0};
    const double alpha = 0.04;
    sw_volume *vol = ramp_volume();
    sw_transfer *tf;
    sw_renderer *pre, *col;
    unsigned i;
    (void)state;
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 59.5, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 59.5, alpha), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 180.5, alpha), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 180.5, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 0.0, 1.0, 1.0, 1.0), SW_OK);
    pre = make(vol, tf, SW_COMPOSITE_PREINTEGRATED, 1);
    col = make(vol, tf, SW_COMPOSITE_COLOR_RULER, 1);
    for (i = 0; i < 2; i++) {
        sw_view v;
        enum { W = 64 };
        static float rgba[W * W * 4];
        const double c = cos(az[i] * PI / 180) * cos(el[i] * PI / 180);
        const double exact = 1.0 - pow(1.0 - alpha, 30.25 / c);
        double p, q;
        sw_view_init(&v);
        v.azimuth = az[i];
        v.elevation = el[i];
        assert_int_equal(sw_render_float(pre, &v, W, W, rgba, 4 * W), SW_OK);
        p = rgba[4 * ((W / 2) * W + W / 2) + 3];
        assert_int_equal(sw_render_float(col, &v, W, W, rgba, 4 * W), SW_OK);
        q = rgba[4 * ((W / 2) * W + W / 2) + 3];
        print_message("band at az %g el %g: exact %.4f, pre-integrated %.4f, colour ruler "
                      "%.4f\n",
                      az[i], el[i], exact, p, q);
        assert_true(fabs(p - exact) <= 0.01 * exact);
    }
    sw_renderer_destroy(pre);
    sw_renderer_destroy(col);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

static void test_same_on_any_thread_count(void **state)
{
    enum { W = 40 };
    static uint8_t a[W * W * 4], b[W * W * 4];
    sw_volume *vol = ramp_volume();
    sw_transfer *tf = thin_tf(0.7);
    sw_renderer *r1 = make(vol, tf, SW_COMPOSITE_PREINTEGRATED, 1);
    sw_renderer *r3 = make(vol, tf, SW_COMPOSITE_PREINTEGRATED, 3);
    sw_view v;
    (void)state;
    sw_view_init(&v);
    v.azimuth = 70;
    v.elevation = -30;
    assert_int_equal(sw_render(r1, &v, W, W, a, 4 * W), SW_OK);
    assert_int_equal(sw_render(r3, &v, W, W, b, 4 * W), SW_OK);
    assert_memory_equal(a, b, sizeof(a));
    sw_renderer_destroy(r1);
    sw_renderer_destroy(r3);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

static void test_refusals(void **state)
{
    sw_volume *vol = ramp_volume();
    sw_transfer *tf = thin_tf(0.5);
    sc_options o;
    sw_renderer *r;
    (void)state;
    /* one sample a slice on the voxel grid */
    sc_options_init(&o);
    o.made_for.composite = o.frame.composite = SW_COMPOSITE_PREINTEGRATED;
    o.frame.slice_samples = 2;
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_ERR_UNSUPPORTED);
    o.frame.slice_samples = 1;
    o.frame.supersample = 2;
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_ERR_UNSUPPORTED);
    /* chosen when the renderer is made: it stores the voxels around thin
       features, and ramp factors instead of steps, so a renderer so made
       takes it or the colour ruler (which reads only classes) */
    sc_options_init(&o);
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_OK);
    o.made_for.composite = o.frame.composite = SW_COMPOSITE_PREINTEGRATED;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "pre-integration"));
    sw_renderer_destroy(r);
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_OK);
    o.frame.composite = SW_COMPOSITE_RULER;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_ERR_INVALID);
    o.frame.composite = SW_COMPOSITE_AUTO;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_ERR_INVALID);
    o.frame.composite = SW_COMPOSITE_COLOR_RULER;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_OK);
    o.frame.composite = SW_COMPOSITE_PREINTEGRATED;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_OK);
    sw_renderer_destroy(r);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

static void test_labels_refused(void **state)
{
    static const uint8_t ids[8] = {0, 1, 1, 0, 1, 0, 0, 1};
    static const char table[] = "1 one 255 128 64 255\n";
    sw_volume_desc d;
    sw_volume *vol;
    sw_labels *labels;
    sc_options o;
    sw_renderer *r;
    (void)state;
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = d.dims[2] = 2;
    assert_int_equal(sw_volume_create(ctx, &d, ids, &vol), SW_OK);
    assert_int_equal(sw_labels_parse(ctx, table, strlen(table), "table", &labels), SW_OK);
    sc_options_init(&o);
    o.made_for.composite = o.frame.composite = SW_COMPOSITE_PREINTEGRATED;
    assert_int_equal(sc_create_labels(ctx, vol, labels, &o, &r), SW_ERR_UNSUPPORTED);
    assert_non_null(strstr(sw_context_error(ctx), "label"));
    sw_labels_destroy(labels);
    sw_volume_destroy(vol);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_thin_feature_exact),
        cmocka_unit_test(test_thin_shell_exact),
        cmocka_unit_test(test_gradient_ramp_scales_the_step),
        cmocka_unit_test(test_thick_feature_exact),
        cmocka_unit_test(test_same_on_any_thread_count),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_labels_refused),
    };
    return cmocka_run_group_tests_name("preint", tests, tu_context_setup, tu_context_teardown);
}
