/*
 * test_warp.c - the warp against a direct evaluation of its filters: for
 * every final pixel, the sum over the intermediate pixels of the filter
 * kernel at their distances, in double precision, the kernel written as
 * Mitchell and Netravali define it (two pieces in |x|, parameters B and C)
 * rather than as warp.c's per-tap polynomials. Random intermediate images
 * and affine maps (rotations, magnification and minification, shifts that
 * put the image partly outside the frame), each filter, both output
 * formats, the content box honoured; and the x86-64-v3 loops give the
 * same floats as the baseline ones.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cpu.h"
#include "warp.h"
#include "testctx.h"
#include "testutil.h"

/* Mitchell and Netravali's family of cubics, parameters B and C. */
static double bc_cubic(double x, double B, double C)
{
    x = fabs(x);
    if (x < 1.0)
        return ((12 - 9 * B - 6 * C) * x * x * x + (-18 + 12 * B + 6 * C) * x * x +
                (6 - 2 * B)) /
               6;
    if (x < 2.0)
        return ((-B - 6 * C) * x * x * x + (6 * B + 30 * C) * x * x + (-12 * B - 48 * C) * x +
                (8 * B + 24 * C)) /
               6;
    return 0.0;
}

/* SW_WARP_CUBIC: B = C = 1/3. */
static double mitchell(double x)
{
    return bc_cubic(x, 1.0 / 3, 1.0 / 3);
}

/* SW_WARP_CATMULL_ROM: B = 0, C = 1/2. */
static double catmull_rom(double x)
{
    return bc_cubic(x, 0.0, 0.5);
}

static double tent(double x)
{
    x = fabs(x);
    return x < 1.0 ? 1.0 - x : 0.0;
}

/* The filtered intermediate image at (u, v): pixel (i, j) sits at (i, j). */
static void direct(const inter_image *img, double u, double v, sw_warp_filter filter,
                   double out[4])
{
    double (*k)(double) = filter == SW_WARP_CUBIC         ? mitchell
                          : filter == SW_WARP_CATMULL_ROM ? catmull_rom
                                                          : tent;
    int32_t i, j, c;
    memset(out, 0, 4 * sizeof(double));
    for (j = 0; j < (int32_t)img->h; j++) {
        double wy = k(v - j);
        if (wy == 0.0)
            continue;
        for (i = 0; i < (int32_t)img->w; i++) {
            double w = wy * k(u - i);
            for (c = 0; c < 4 && w != 0.0; c++)
                out[c] += w * img->rgba[4 * ((size_t)j * img->w + i) + c];
        }
    }
    /* back into the premultiplied range, as the warp clamps */
    out[3] = out[3] < 0.0 ? 0.0 : out[3] > 1.0 ? 1.0 : out[3];
    for (c = 0; c < 3; c++)
        out[c] = out[c] < 0.0 ? 0.0 : out[c] > out[3] ? out[3] : out[c];
}

static double uniform(void)
{
    return rand() / (RAND_MAX + 1.0);
}

/* A random premultiplied image, empty outside its content box; with
   spans, also outside a random span of each row (some rows empty), which
   the image then knows (inter_image_spans_done), as the compositor's
   do. */
static void random_image(inter_image *img, uint32_t w, uint32_t h, int spans)
{
    uint32_t x, y;
    assert_int_equal(inter_image_reserve(ctx, img, w, h, 0), SW_OK);
    img->content_u0 = 1 + (uint32_t)rand() % 4;
    img->content_v0 = (uint32_t)rand() % 4;
    img->content_u1 = w - (uint32_t)rand() % 4;
    img->content_v1 = h - 1 - (uint32_t)rand() % 3;
    for (y = 0; y < h; y++) {
        uint32_t lo = img->content_u0, hi = img->content_u1;
        if (spans) {
            lo += (uint32_t)rand() % (hi - lo);
            hi = lo + (uint32_t)rand() % (hi - lo + 1);
            if (y < img->content_v0 || y >= img->content_v1 || rand() % 5 == 0)
                lo = hi = 0;
            img->span[2 * y] = lo;
            img->span[2 * y + 1] = hi;
        }
        for (x = 0; x < w; x++) {
            float *p = img->rgba + 4 * ((size_t)y * w + x);
            int inside = x >= lo && x < hi && y >= img->content_v0 && y < img->content_v1;
            /* half the pixels opaque-ish, so the cubic's lobes overshoot */
            float a = inside ? (float)(rand() % 2 ? 1.0 : uniform()) : 0.0f;
            p[3] = a;
            p[0] = a * (float)uniform();
            p[1] = a * (float)uniform();
            p[2] = a;
        }
    }
    if (spans)
        inter_image_spans_done(img);
}

/* A float RGBA target of W x H pixels at rgba, the filter's, baseline loops. */
static warp_target float_target(float *rgba, uint32_t W, uint32_t H, sw_warp_filter filter)
{
    warp_target t;
    memset(&t, 0, sizeof(t));
    t.format = WARP_RGBA_FLOAT;
    t.width = W;
    t.height = H;
    t.pixels = rgba;
    t.stride = (size_t)W * 4 * sizeof(float);
    t.filter = filter;
    t.isa = SW_ISA_BASELINE;
    return t;
}

static void check_warp(const inter_image *img, const factor_view *f, sw_warp_filter filter,
                       uint32_t W, uint32_t H, double *worst, double *worst8)
{
    float *rgba = malloc((size_t)W * H * 4 * sizeof(float));
    uint8_t *rgba8 = malloc((size_t)W * H * 4);
    warp_target t;
    uint32_t x, y, c;
    assert_non_null(rgba);
    assert_non_null(rgba8);
    t = float_target(rgba, W, H, filter);
    assert_int_equal(warp_frame(ctx, f, img, &t, 1), SW_OK);
    if (img->spans_known) {
        /* footprints skipped by the rows' reach: what blending gives */
        inter_image blind = *img;
        float *again = malloc((size_t)W * H * 4 * sizeof(float));
        assert_non_null(again);
        blind.spans_known = 0;
        t.pixels = again;
        assert_int_equal(warp_frame(ctx, f, &blind, &t, 1), SW_OK);
        assert_memory_equal(rgba, again, (size_t)W * H * 4 * sizeof(float));
        free(again);
        t.pixels = rgba;
    }
    if (cpu_has_avx2()) {
        /* the x86-64-v3 loops: the same floats */
        float *again = malloc((size_t)W * H * 4 * sizeof(float));
        assert_non_null(again);
        t.pixels = again;
        t.isa = SW_ISA_AVX2;
        assert_int_equal(warp_frame(ctx, f, img, &t, 1), SW_OK);
        assert_memory_equal(rgba, again, (size_t)W * H * 4 * sizeof(float));
        free(again);
        t.isa = SW_ISA_BASELINE;
    }
    t.format = WARP_RGBA8_OVER_BACKGROUND;
    t.pixels = rgba8;
    t.stride = (size_t)W * 4;
    t.background[0] = 0.25f;
    t.background[1] = 0.5f;
    t.background[2] = 1.0f;
    assert_int_equal(warp_frame(ctx, f, img, &t, 1), SW_OK);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            const double sx = x + 0.5, sy = y + 0.5;
            const double u = f->unwarp[0][0] * sx + f->unwarp[0][1] * sy + f->unwarp[0][2];
            const double v = f->unwarp[1][0] * sx + f->unwarp[1][1] * sy + f->unwarp[1][2];
            double want[4];
            direct(img, u, v, filter, want);
            for (c = 0; c < 4; c++) {
                double e = fabs(rgba[4 * ((size_t)y * W + x) + c] - want[c]);
                double over = c < 3 ? want[c] + (1.0 - want[3]) * t.background[c] : want[3];
                double e8 = fabs(rgba8[4 * ((size_t)y * W + x) + c] - over * 255.0);
                if (e > *worst)
                    *worst = e;
                if (e8 > *worst8)
                    *worst8 = e8;
            }
        }
    free(rgba);
    free(rgba8);
}

static void test_filters_match_direct_evaluation(void **state)
{
    int trial, filter;
    (void)state;
    srand(7);
    static const sw_warp_filter filters[] = {SW_WARP_CUBIC, SW_WARP_CATMULL_ROM,
                                             SW_WARP_BILINEAR};
    static const char *const names[] = {"cubic", "catmull-rom", "bilinear"};
    for (filter = 0; filter < 3; filter++) {
        const sw_warp_filter flt = filters[filter];
        double worst = 0.0, worst8 = 0.0;
        for (trial = 0; trial < 24; trial++) {
            inter_image img;
            factor_view f;
            const uint32_t w = 8 + (uint32_t)rand() % 24, h = 8 + (uint32_t)rand() % 24;
            const uint32_t W = 16 + (uint32_t)rand() % 48, H = 16 + (uint32_t)rand() % 48;
            /* (u, v) = scale R(angle) (x, y) + shift: magnified 4x down to
               minified 2x, at any angle, the image's centre anywhere near
               the frame's; every fourth trial axis-aligned */
            const double angle = trial % 4 == 0 ? 0.0 : 2.0 * 3.14159265358979 * uniform();
            const double scale = 0.25 + 1.75 * uniform();
            memset(&img, 0, sizeof(img));
            memset(&f, 0, sizeof(f));
            random_image(&img, w, h, trial % 2);
            f.unwarp[0][0] = scale * cos(angle);
            f.unwarp[0][1] = -scale * sin(angle);
            f.unwarp[1][0] = scale * sin(angle);
            f.unwarp[1][1] = scale * cos(angle);
            f.unwarp[0][2] = w / 2.0 - (f.unwarp[0][0] * W + f.unwarp[0][1] * H) / 2.0 +
                             (uniform() - 0.5) * w;
            f.unwarp[1][2] = h / 2.0 - (f.unwarp[1][0] * W + f.unwarp[1][1] * H) / 2.0 +
                             (uniform() - 0.5) * h;
            check_warp(&img, &f, flt, W, H, &worst, &worst8);
            inter_image_free(ctx, &img);
        }
        print_message("%s: largest difference %.2g (float), %.2f/255 (8-bit over background)\n",
                      names[filter], worst, worst8);
        assert_true(worst < 2e-6);
        /* rounding to 8 bits: half a level, and the float sum's error */
        assert_true(worst8 < 0.5 + 1e-3);
    }
}

/* A w x h image of one opaque colour. */
static void constant_image(inter_image *img, uint32_t w, uint32_t h)
{
    uint32_t i;
    memset(img, 0, sizeof(*img));
    assert_int_equal(inter_image_reserve(ctx, img, w, h, 0), SW_OK);
    for (i = 0; i < w * h; i++) {
        img->rgba[4 * i + 0] = 0.5f;
        img->rgba[4 * i + 1] = 0.25f;
        img->rgba[4 * i + 2] = 0.75f;
        img->rgba[4 * i + 3] = 1.0f;
    }
}

static void test_cubic_weights_sum_to_one(void **state)
{
    /* a constant opaque image stays exactly opaque and constant under
       either cubic, away from its edges: the weights sum to 1 */
    static const sw_warp_filter cubics[] = {SW_WARP_CUBIC, SW_WARP_CATMULL_ROM};
    inter_image img;
    factor_view f;
    const uint32_t w = 24, h = 20, W = 40, H = 40;
    float *rgba = malloc((size_t)W * H * 4 * sizeof(float));
    warp_target t;
    uint32_t k, x, y;
    (void)state;
    memset(&f, 0, sizeof(f));
    assert_non_null(rgba);
    constant_image(&img, w, h);
    /* a 3x magnification turned by 0.3 radians around the image centre */
    f.unwarp[0][0] = cos(0.3) / 3;
    f.unwarp[0][1] = -sin(0.3) / 3;
    f.unwarp[1][0] = sin(0.3) / 3;
    f.unwarp[1][1] = cos(0.3) / 3;
    f.unwarp[0][2] = w / 2.0 - (f.unwarp[0][0] * W + f.unwarp[0][1] * H) / 2.0;
    f.unwarp[1][2] = h / 2.0 - (f.unwarp[1][0] * W + f.unwarp[1][1] * H) / 2.0;
    for (k = 0; k < 2; k++) {
        double worst = 0.0;
        uint32_t inside = 0;
        t = float_target(rgba, W, H, cubics[k]);
        assert_int_equal(warp_frame(ctx, &f, &img, &t, 1), SW_OK);
        for (y = 0; y < H; y++)
            for (x = 0; x < W; x++) {
                const float *p = rgba + 4 * ((size_t)y * W + x);
                const double sx = x + 0.5, sy = y + 0.5;
                const double u = f.unwarp[0][0] * sx + f.unwarp[0][1] * sy + f.unwarp[0][2];
                const double v = f.unwarp[1][0] * sx + f.unwarp[1][1] * sy + f.unwarp[1][2];
                if (u < 1.0 || v < 1.0 || u > w - 2.0 || v > h - 2.0)
                    continue;
                inside++;
                worst = fmax(worst, fabs(p[0] - 0.5));
                worst = fmax(worst, fabs(p[1] - 0.25));
                worst = fmax(worst, fabs(p[2] - 0.75));
                worst = fmax(worst, fabs(p[3] - 1.0));
            }
        assert_true(inside > W * H / 4);
        assert_true(worst < 1e-6);
    }
    inter_image_free(ctx, &img);
    free(rgba);
}

static void test_catmull_rom_passes_through_pixels(void **state)
{
    /* where the final pixels fall on intermediate ones (an unmagnified
       map, shifted by whole pixels), Catmull-Rom gives the pixels
       themselves, to the bit; Mitchell's filter does not (it smooths) */
    inter_image img;
    factor_view f;
    const uint32_t w = 20, h = 18, W = 12, H = 10;
    float *rgba = malloc((size_t)W * H * 4 * sizeof(float));
    warp_target t;
    uint32_t x, y;
    int smoothed = 0;
    (void)state;
    srand(11);
    memset(&img, 0, sizeof(img));
    memset(&f, 0, sizeof(f));
    assert_non_null(rgba);
    random_image(&img, w, h, 0);
    /* final pixel centre (x + 1/2, y + 1/2) onto intermediate pixel
       (x + 4, y + 3), all taps inside */
    f.unwarp[0][0] = f.unwarp[1][1] = 1.0;
    f.unwarp[0][2] = 3.5;
    f.unwarp[1][2] = 2.5;
    t = float_target(rgba, W, H, SW_WARP_CATMULL_ROM);
    assert_int_equal(warp_frame(ctx, &f, &img, &t, 1), SW_OK);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++)
            assert_memory_equal(rgba + 4 * ((size_t)y * W + x),
                                img.rgba + 4 * ((size_t)(y + 3) * w + x + 4),
                                4 * sizeof(float));
    t = float_target(rgba, W, H, SW_WARP_CUBIC);
    assert_int_equal(warp_frame(ctx, &f, &img, &t, 1), SW_OK);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++)
            smoothed |= memcmp(rgba + 4 * ((size_t)y * W + x),
                               img.rgba + 4 * ((size_t)(y + 3) * w + x + 4), 4 * sizeof(float));
    assert_true(smoothed);
    inter_image_free(ctx, &img);
    free(rgba);
}

static void test_cpu_level_from_cpuid(void **state)
{
    /* cpu.c reads the x86-64-v3 features from CPUID itself, for clang's
       sake; GCC's own model of the CPU must agree with it */
    (void)state;
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
    __builtin_cpu_init();
    assert_int_equal(cpu_has_avx2(), __builtin_cpu_supports("x86-64-v3") != 0);
    assert_int_equal(cpu_resolve(SW_ISA_AUTO), cpu_has_avx2() ? SW_ISA_AVX2 : SW_ISA_BASELINE);
#else
    skip();
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_filters_match_direct_evaluation),
        cmocka_unit_test(test_cubic_weights_sum_to_one),
        cmocka_unit_test(test_catmull_rom_passes_through_pixels),
        cmocka_unit_test(test_cpu_level_from_cpuid),
    };
    return cmocka_run_group_tests_name("warp", tests, tu_context_setup, tu_context_teardown);
}
