/*
 * test_frame8.c - the 8-bit conversion's table against its definition:
 * every sRGB code boundary and its neighbours, every bucket's edges, odd
 * values; then whole rows against the formulas, and sw_frame_to_rgb8's
 * refusals.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "frame8.h"

static void check_value(const frame8 *f, double v)
{
    unsigned want = frame8_code_search(f->thresholds, v), got = frame8_code(f, v);
    if (want != got)
        fail_msg("v = %.17g: table %u, search %u", v, got, want);
}

static void test_table_matches_search(void **state)
{
    const double bg[3] = {0, 0, 0};
    frame8 f;
    unsigned k, b, n;
    (void)state;
    frame8_init(&f, bg, 0);
    for (k = 0; k < 255; k++) {
        const double t = f.thresholds[k];
        check_value(&f, t);
        check_value(&f, nextafter(t, 0.0));
        check_value(&f, nextafter(t, 2.0));
        /* the threshold is where the code steps from k to k + 1 */
        assert_int_equal(frame8_code(&f, t), k + 1);
        assert_int_equal(frame8_code(&f, nextafter(t, 0.0)), k);
    }
    for (b = 0; b <= FRAME8_BUCKETS; b++) {
        const double e = (double)b / FRAME8_BUCKETS;
        check_value(&f, e);
        check_value(&f, nextafter(e, 0.0));
        check_value(&f, nextafter(e, 2.0));
    }
    srand(7);
    for (n = 0; n < 200000; n++)
        check_value(&f, (double)rand() / RAND_MAX);
    check_value(&f, NAN);
    check_value(&f, -0.0);
    check_value(&f, -1e-300);
    check_value(&f, 1e-300);
    check_value(&f, 1.0);
    check_value(&f, 7.5);
    check_value(&f, INFINITY);
    check_value(&f, -INFINITY);
}

/* The code from the formula, as a reader of the definition writes it. */
static unsigned srgb_formula(double v)
{
    v = v > 0 ? (v < 1 ? v : 1) : 0;
    v = v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1 / 2.4) - 0.055;
    return (unsigned)lrint(255 * v);
}

static void test_rows(void **state)
{
    const double bg[3] = {0.2, 0.0, 1.0};
    enum { W = 300 };
    float px[4 * W];
    uint8_t rgb[3 * W], rgba[4 * W];
    frame8 opaque, straight;
    unsigned x, k;
    (void)state;
    for (x = 0; x < W; x++) {
        float a = x % 5 == 0 ? 0.0f : (float)(x % 17) / 16.0f, *p = px + 4 * x;
        p[0] = a * (float)x / W;
        p[1] = a * 0.01f * (float)(x % 7);
        p[2] = x % 11 == 0 ? 1.5f : a * 0.5f;
        p[3] = a;
        if (x % 5 == 0) /* untouched pixels: all zeros, and one -0.0 */
            p[0] = p[1] = p[2] = x == 10 ? -0.0f : 0.0f;
    }
    frame8_init(&opaque, bg, 0);
    frame8_init(&straight, bg, 1);
    frame8_row(&opaque, px, W, rgb);
    frame8_row(&straight, px, W, rgba);
    for (x = 0; x < W; x++) {
        const float *p = px + 4 * x;
        double a = p[3] > 0 ? (p[3] < 1 ? p[3] : 1) : 0;
        for (k = 0; k < 3; k++) {
            unsigned over = srgb_formula(p[k] + (1.0 - a) * bg[k]);
            unsigned alone = srgb_formula(a > 0 ? p[k] / a : 0.0);
            if (rgb[3 * x + k] != over || rgba[4 * x + k] != alone)
                fail_msg("pixel %u channel %u: %u/%u, want %u/%u", x, k, rgb[3 * x + k],
                         rgba[4 * x + k], over, alone);
        }
        assert_int_equal(rgba[4 * x + 3], (unsigned)lrint(a * 255.0));
    }
}

static void test_frame_to_rgb8(void **state)
{
    const double bg[3] = {0.5, 0.5, 0.5}, bad_bg[3] = {0.5, 1.5, 0.5};
    float px[4 * 6 * 2] = {0};
    uint8_t out[3 * 7 * 2 + 1];
    sw_frame frame = {6, 2, px, 4 * 6, NULL, 0, 0.5};
    sw_context *ctx;
    frame8 f;
    unsigned i;
    (void)state;
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    px[3] = 1.0f; /* an opaque black pixel, the rest background */
    memset(out, 0xAB, sizeof(out));
    assert_int_equal(sw_frame_to_rgb8(ctx, &frame, bg, out, 3 * 7), SW_OK);
    frame8_init(&f, bg, 0);
    assert_int_equal(out[0], 0);
    for (i = 1; i < 6; i++)
        assert_int_equal(out[3 * i], frame8_code(&f, 0.5));
    assert_int_equal(out[3 * 6], 0xAB); /* the stride's padding untouched */
    assert_int_equal(out[21 + 3], frame8_code(&f, 0.5));
    assert_int_equal(sw_frame_to_rgb8(ctx, &frame, bg, out, 3 * 6 - 1), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "stride"));
    assert_int_equal(sw_frame_to_rgb8(ctx, &frame, bad_bg, out, 3 * 6), SW_ERR_INVALID);
    assert_int_equal(sw_frame_to_rgb8(ctx, NULL, bg, out, 3 * 6), SW_ERR_INVALID);
    frame.width = 0;
    assert_int_equal(sw_frame_to_rgb8(ctx, &frame, bg, out, 3 * 6), SW_ERR_INVALID);
    sw_context_destroy(ctx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table_matches_search),
        cmocka_unit_test(test_rows),
        cmocka_unit_test(test_frame_to_rgb8),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
