/*
 * test_factor.c - the shear-warp factorization: principal axis, slice
 * order, and that the warp after the shear is the view.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>

#include "factor.h"
#include "testctx.h"
#include "testutil.h"

static factor_view factor(double az, double el, double roll, const uint32_t dims[3],
                          const double spacing[3])
{
    sw_view v;
    factor_view f;
    factor_geometry g;
    sw_view_init(&v);
    v.azimuth = az;
    v.elevation = el;
    v.roll = roll;
    factor_geometry_index(dims, spacing, &g);
    assert_int_equal(factor_compute(ctx, &v, &g, 320, 240, &f), SW_OK);
    return f;
}

static void test_principal_axis(void **state)
{
    const uint32_t dims[3] = {40, 50, 60};
    const double iso[3] = {1, 1, 1};
    (void)state;
    assert_int_equal(factor(0, 0, 0, dims, iso).axis, 2);
    assert_int_equal(factor(90, 0, 0, dims, iso).axis, 0);
    assert_int_equal(factor(0, 90, 0, dims, iso).axis, 1);
    assert_int_equal(factor(44, 0, 0, dims, iso).axis, 2);
    assert_int_equal(factor(46, 0, 0, dims, iso).axis, 0);
    assert_int_equal(factor(180, 0, 33, dims, iso).axis, 2); /* roll never changes it */
    /* thick slices along z make z rays relatively longer in index units:
       at 40 degrees the index-space ray is still mostly along x */
    {
        const double thick[3] = {1, 1, 2};
        assert_int_equal(factor(40, 0, 0, dims, thick).axis, 0);
        assert_int_equal(factor(40, 0, 0, dims, iso).axis, 2);
    }
}

static void test_shear_bounded_and_order(void **state)
{
    const uint32_t dims[3] = {31, 17, 23};
    const double spacing[3] = {1.0, 1.5, 0.7};
    int i;
    (void)state;
    srand(99);
    for (i = 0; i < 500; i++) {
        double az = rand() % 3600 / 10.0, el = rand() % 1800 / 10.0 - 90, ro = rand() % 360;
        factor_view f = factor(az, el, ro, dims, spacing);
        unsigned ai = (f.axis + 1) % 3, aj = (f.axis + 2) % 3;
        double front[4] = {0, 0, 0, 1}, back[4] = {0, 0, 0, 1}, ef = 0, eb = 0;
        int a;
        assert_true(fabs(f.shear_i) <= 1.0 + 1e-12);
        assert_true(fabs(f.shear_j) <= 1.0 + 1e-12);
        /* the first slice composited is nearer the viewer than the last */
        front[f.axis] = f.front_to_back_step > 0 ? 0 : dims[f.axis] - 1;
        back[f.axis] = f.front_to_back_step > 0 ? dims[f.axis] - 1 : 0;
        (void)ai;
        (void)aj;
        /* eye z of an object point: row 2 of rotation * S * (p - c), the
           world of a volume without orientation being its index axes' */
        for (a = 0; a < 3; a++) {
            double c = (dims[a] - 1) * 0.5;
            ef += f.rotation[2][a] * spacing[a] * (front[a] - c);
            eb += f.rotation[2][a] * spacing[a] * (back[a] - c);
        }
        assert_true(ef >= eb);
        assert_true(f.sample_distance >= 1.0 - 1e-12);
    }
}

static void test_warp_after_shear_is_the_view(void **state)
{
    const uint32_t dims[3] = {64, 48, 40};
    const double spacing[3] = {1.0, 1.0, 2.5};
    int i, n;
    (void)state;
    srand(5);
    for (i = 0; i < 200; i++) {
        double az = rand() % 3600 / 10.0, el = rand() % 1800 / 10.0 - 90, ro = rand() % 360;
        factor_view f = factor(az, el, ro, dims, spacing);
        unsigned ai = (f.axis + 1) % 3, aj = (f.axis + 2) % 3, ak = f.axis;
        for (n = 0; n < 20; n++) {
            double p[3], u, v, sx, sy, wx, wy, back_u, back_v;
            int a;
            for (a = 0; a < 3; a++)
                p[a] = (dims[a] - 1) * (rand() / (double)RAND_MAX);
            /* the view, directly */
            sx = f.to_screen[0][3];
            sy = f.to_screen[1][3];
            for (a = 0; a < 3; a++) {
                sx += f.to_screen[0][a] * p[a];
                sy += f.to_screen[1][a] * p[a];
            }
            /* the shear, then the warp */
            u = p[ai] + f.shear_i * p[ak] + f.trans_i;
            v = p[aj] + f.shear_j * p[ak] + f.trans_j;
            wx = f.warp[0][0] * u + f.warp[0][1] * v + f.warp[0][2];
            wy = f.warp[1][0] * u + f.warp[1][1] * v + f.warp[1][2];
            assert_float_equal(wx, sx, 1e-9);
            assert_float_equal(wy, sy, 1e-9);
            /* the intermediate image holds the point with a pixel to spare */
            assert_true(u >= 1.0 - 1e-9 && u <= f.inter_w - 2.0);
            assert_true(v >= 1.0 - 1e-9 && v <= f.inter_h - 2.0);
            /* and the unwarp inverts the warp */
            back_u = f.unwarp[0][0] * wx + f.unwarp[0][1] * wy + f.unwarp[0][2];
            back_v = f.unwarp[1][0] * wx + f.unwarp[1][1] * wy + f.unwarp[1][2];
            assert_float_equal(back_u, u, 1e-7);
            assert_float_equal(back_v, v, 1e-7);
        }
    }
}

static void test_scale_independent_of_angle(void **state)
{
    /* the bounding sphere fits the image at every angle: the screen length
       of the volume's diagonal direction scaled by its size is constant */
    const uint32_t dims[3] = {50, 30, 20};
    const double iso[3] = {1, 1, 1};
    double ref = -1;
    int az;
    (void)state;
    for (az = 0; az < 360; az += 17) {
        factor_view f = factor(az, 10, 0, dims, iso);
        /* the y axis stays vertical under azimuth and elevation only in
           length along the screen: use the norm of the whole 2x3 block */
        double s = 0;
        int r, c;
        for (r = 0; r < 2; r++)
            for (c = 0; c < 3; c++)
                s += f.to_screen[r][c] * f.to_screen[r][c];
        if (ref < 0)
            ref = s;
        assert_float_equal(s, ref, 1e-9 * ref);
    }
    /* zoom 1 puts the bounding sphere's diameter on the smaller side */
    {
        factor_view f = factor(0, 0, 0, dims, iso);
        double diameter = sqrt(50.0 * 50 + 30 * 30 + 20 * 20);
        assert_float_equal(f.to_screen[0][0] * diameter, 240.0, 1e-9);
        /* the volume centre is the image centre */
        assert_float_equal(f.to_screen[0][0] * 24.5 + f.to_screen[0][3], 160.0, 1e-9);
    }
}

static void test_opacity_correction_distance(void **state)
{
    const uint32_t dims[3] = {32, 32, 32};
    const double iso[3] = {1, 1, 1};
    (void)state;
    assert_float_equal(factor(0, 0, 0, dims, iso).sample_distance, 1.0, 1e-12);
    assert_float_equal(factor(30, 0, 0, dims, iso).sample_distance,
                       1.0 / cos(3.14159265358979323846 / 6), 1e-12);
    assert_float_equal(factor(45, 35.2643896827546, 0, dims, iso).sample_distance, sqrt(3.0),
                       1e-6);
    {
        const double thick[3] = {1, 1, 3};
        /* along z, slices are 3 units of the smallest spacing apart */
        assert_float_equal(factor(0, 0, 0, dims, thick).sample_distance, 3.0, 1e-12);
    }
}

static void test_bad_views(void **state)
{
    const uint32_t dims[3] = {8, 8, 8};
    const double iso[3] = {1, 1, 1};
    sw_view v;
    factor_view f;
    factor_geometry g;
    (void)state;
    factor_geometry_index(dims, iso, &g);
    sw_view_init(&v);
    v.zoom = 0;
    assert_int_equal(factor_compute(ctx, &v, &g, 10, 10, &f), SW_ERR_INVALID);
    v.zoom = 1;
    v.azimuth = NAN;
    assert_int_equal(factor_compute(ctx, &v, &g, 10, 10, &f), SW_ERR_INVALID);
    v.azimuth = 0;
    v.from = (sw_view_from)99;
    assert_int_equal(factor_compute(ctx, &v, &g, 10, 10, &f), SW_ERR_INVALID);
    v.from = SW_VIEW_AUTO;
    v.use_rotation = 1;
    v.rotation[0][0] = -1; /* a reflection is no rotation */
    assert_int_equal(factor_compute(ctx, &v, &g, 10, 10, &f), SW_ERR_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_principal_axis),
        cmocka_unit_test(test_shear_bounded_and_order),
        cmocka_unit_test(test_warp_after_shear_is_the_view),
        cmocka_unit_test(test_scale_independent_of_angle),
        cmocka_unit_test(test_opacity_correction_distance),
        cmocka_unit_test(test_bad_views),
    };
    return cmocka_run_group_tests_name("factor", tests, tu_context_setup, tu_context_teardown);
}
