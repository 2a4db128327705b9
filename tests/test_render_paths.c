/*
 * test_render_paths.c - what must not depend on the way a frame is made:
 * thread counts, encodings made on demand and instruction sets give the
 * same bytes; writes stay inside the image's rows; random scenes on
 * every path render sound frames.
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

#include "scenes.h"
#include "shearwarp.h"
#include "testctx.h"

/* ---- threads, encodings on demand, instruction sets ---------------------------------- */

static void test_threads_give_identical_images(void **state)
{
    /* every kernel, at 1, 2 and 7 threads: the same bytes */
    static const unsigned threads[] = {2, 7};
    /* supersample, slices: each kernel, both at once with the factor 2
       folded in and with 3 read from the view */
    static const unsigned quality[][2] = {{1, 1}, {2, 1}, {1, 3}, {2, 2}, {3, 3}};
    sw_volume *vol = sc_blobs(40);
    sw_transfer *tf = sc_blob_tf();
    sc_options o;
    unsigned q, t;
    (void)state;
    for (q = 0; q < sizeof(quality) / sizeof(quality[0]); q++) {
        uint8_t *a;
        sc_options_init(&o);
        o.frame.supersample = quality[q][0];
        o.frame.slice_samples = quality[q][1];
        o.made_for.threads = o.frame.threads = 1;
        a = sc_render(vol, tf, &o, 33, 12, 150, 100);
        for (t = 0; t < 2; t++) {
            uint8_t *b;
            o.made_for.threads = o.frame.threads = threads[t];
            b = sc_render(vol, tf, &o, 33, 12, 150, 100);
            assert_memory_equal(a, b, 150 * 100 * 4);
            free(b);
        }
        free(a);
    }
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

static void test_encoding_on_demand(void **state)
{
    /* views along z, x, y and z again, each principal axis's encoding
       made by its first frame: the same bytes as a renderer that made
       all three at once, and the same sizes once all three are made */
    static const double views[][2] = {{10, 5}, {80, 10}, {20, 75}, {-5, 0}, {100, 30}};
    sw_volume *vol = sc_blobs(40);
    sw_transfer *tf = sc_blob_tf();
    sc_options o;
    sw_renderer *eager, *lazy;
    sw_stats se, sl;
    uint8_t *a = malloc(120 * 90 * 4), *b = malloc(120 * 90 * 4);
    unsigned i, t;
    (void)state;
    for (t = 1; t <= 2; t++) {
        sc_options_init(&o);
        o.made_for.threads = o.frame.threads = t;
        assert_int_equal(sc_create(ctx, vol, tf, &o, &eager), SW_OK);
        o.made_for.encode_on_demand = 1;
        assert_int_equal(sc_create(ctx, vol, tf, &o, &lazy), SW_OK);
        sw_renderer_get_stats(eager, &se);
        sw_renderer_get_stats(lazy, &sl);
        /* z alone so far */
        assert_true(sl.rle_bytes > 0 && sl.rle_bytes < se.rle_bytes / 2);
        for (i = 0; i < sizeof(views) / sizeof(views[0]); i++) {
            sw_view v;
            sw_view_init(&v);
            v.azimuth = views[i][0];
            v.elevation = views[i][1];
            assert_int_equal(sw_render(eager, &v, 120, 90, a, 120 * 4), SW_OK);
            assert_int_equal(sw_render(lazy, &v, 120, 90, b, 120 * 4), SW_OK);
            assert_memory_equal(a, b, 120 * 90 * 4);
        }
        sw_renderer_get_stats(lazy, &sl);
        assert_true(sl.rle_bytes == se.rle_bytes);
        sw_renderer_destroy(eager);
        sw_renderer_destroy(lazy);
    }
    free(a);
    free(b);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

static void test_instruction_sets_give_identical_images(void **state)
{
    /* every kernel and path, with the baseline loops and the x86-64-v3
       ones (cpu.h): the same bytes, and the same floats from the depth
       variants; where the CPU lacks x86-64-v3, asking for it is refused */
    static const struct {
        unsigned supersample, slices;
        sw_composite composite;
        sw_warp_filter filter;
        int shading;
    } modes[] = {
        {1, 1, SW_COMPOSITE_RULER, SW_WARP_CUBIC, 1},
        {1, 1, SW_COMPOSITE_FLOAT, SW_WARP_BILINEAR, 0},
        {1, 2, SW_COMPOSITE_RULER, SW_WARP_CUBIC, 1},
        {2, 1, SW_COMPOSITE_FLOAT, SW_WARP_CUBIC, 1},
        {2, 2, SW_COMPOSITE_RULER, SW_WARP_BILINEAR, 0},
        {3, 3, SW_COMPOSITE_RULER, SW_WARP_CUBIC, 1},
        {1, 1, SW_COMPOSITE_COLOR_RULER, SW_WARP_CUBIC, 1},
        {1, 1, SW_COMPOSITE_PREINTEGRATED, SW_WARP_CUBIC, 1},
        {1, 0, SW_COMPOSITE_RULER, SW_WARP_CATMULL_ROM, 1},
    };
    const uint32_t w = 120, h = 90;
    sw_volume *vol = sc_blobs(40);
    sw_transfer *tf = sc_blob_tf();
    sc_options o;
    sw_renderer *r;
    unsigned m;
    (void)state;
    sc_options_init(&o);
    o.made_for.isa = o.frame.isa = SW_ISA_AVX2;
    if (sc_create(ctx, vol, tf, &o, &r) == SW_ERR_UNSUPPORTED) {
        print_message("no x86-64-v3 here: only the refusal is checked\n");
        assert_non_null(strstr(sw_context_error(ctx), "x86-64-v3"));
        sw_transfer_destroy(tf);
        sw_volume_destroy(vol);
        return;
    }
    sw_renderer_destroy(r);
    for (m = 0; m < sizeof(modes) / sizeof(modes[0]); m++) {
        uint8_t *a, *b;
        float *fa, *fb;
        sc_options_init(&o);
        o.frame.supersample = modes[m].supersample;
        o.frame.slice_samples = modes[m].slices;
        o.made_for.composite = o.frame.composite = modes[m].composite;
        o.frame.warp_filter = modes[m].filter;
        o.frame.shading = modes[m].shading;
        o.made_for.isa = o.frame.isa = SW_ISA_BASELINE;
        a = sc_render(vol, tf, &o, 33, 12, w, h);
        fa = sc_render_with_depth(vol, tf, &o, 100, -20, w, h);
        o.made_for.isa = o.frame.isa = SW_ISA_AVX2;
        b = sc_render(vol, tf, &o, 33, 12, w, h);
        fb = sc_render_with_depth(vol, tf, &o, 100, -20, w, h);
        assert_memory_equal(a, b, (size_t)w * h * 4);
        assert_memory_equal(fa, fb, (size_t)w * h * 4 * sizeof(float));
        free(a);
        free(b);
        free(fa);
        free(fb);
    }
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* ---- the image is written inside its rows only ---------------------------------------- */

static void test_writes_stay_in_the_image(void **state)
{
    /* rows with guard bytes after them; views at and near the axes (where
       the warp's edges are nearly parallel to the rows), zooms, odd sizes,
       each kernel (plain, supersampled, interpolated slices, both). Under
       AddressSanitizer an overflow past the last row shows too. */
    sw_volume *vol = sc_blobs(24);
    sw_transfer *tf = sc_blob_tf();
    sc_options o;
    sw_renderer *r;
    static const double az[] = {0, 90, 180, 270, 45, 1e-9, 89.999999, 30, 137};
    static const double zoom[] = {0.5, 1.0, 1.7, 3.0};
    static const uint32_t size[][2] = {{37, 23}, {64, 64}, {1, 1}, {101, 7}};
    unsigned i, j, k, ss;
    (void)state;
    sc_options_init(&o);
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_OK);
    for (ss = 1; ss <= 4; ss++) {
        o.frame.supersample = ss == 3 ? 1 : ss == 4 ? 3 : ss;
        o.frame.slice_samples = ss >= 3 ? 3 : 1;
        assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_OK);
        for (i = 0; i < sizeof(az) / sizeof(az[0]); i++)
            for (j = 0; j < 4; j++)
                for (k = 0; k < 4; k++) {
                    const uint32_t w = size[k][0], h = size[k][1];
                    const size_t stride = 4 * (size_t)w + 16;
                    uint8_t *img = malloc(stride * h);
                    sw_view v;
                    uint32_t y, g;
                    memset(img, 0xA5, stride * h);
                    sw_view_init(&v);
                    v.azimuth = az[i];
                    v.elevation = i % 3 == 0 ? 0.0 : 20.0;
                    v.zoom = zoom[j];
                    assert_int_equal(sw_render(r, &v, w, h, img, stride), SW_OK);
                    for (y = 0; y < h; y++)
                        for (g = 0; g < 16; g++)
                            assert_int_equal(img[y * stride + 4 * w + g], 0xA5);
                    free(img);
                }
    }
    sw_renderer_destroy(r);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* ---- random scenes ---------------------------------------------------------------- */

static unsigned rnd(unsigned n)
{
    return (unsigned)(rand() % (int)n);
}

static void test_random_scenes(void **state)
{
    /*
     * Random volumes (1..37 voxels a side, anisotropic), transfer functions,
     * options (every path and kernel, normals, threads, depth) and views, rendered
     * into exact-size buffers: every call succeeds, float frames hold
     * finite pixels of opacity 0 to 1, and under make asan nothing is read
     * or written out of bounds. (It found a misaligned scratch block in the
     * colour-ruler path.)
     */
    int it;
    (void)state;
    srand(11);
    for (it = 0; it < 60; it++) {
        uint32_t d[3] = {1 + rnd(37), 1 + rnd(37), 1 + rnd(37)};
        size_t n = (size_t)d[0] * d[1] * d[2], i;
        uint8_t *data = malloc(n);
        int kind = (int)rnd(3), f;
        sw_volume_desc de;
        sw_volume *vol;
        sw_transfer *tf;
        sc_options o;
        sw_renderer *r;
        for (i = 0; i < n; i++)
            data[i] = kind == 0   ? (uint8_t)rnd(256)
                      : kind == 1 ? (uint8_t)(rnd(10) < 3 ? 200 : 0)
                                  : (uint8_t)((i * 7) & 255);
        sw_volume_desc_init(&de);
        memcpy(de.dims, d, sizeof(d));
        de.spacing[0] = 0.5 + rnd(4) * 0.5;
        de.spacing[2] = 0.5 + rnd(4) * 0.5;
        assert_int_equal(sw_volume_create(ctx, &de, data, &vol), SW_OK);
        assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
        assert_int_equal(sw_transfer_add_opacity(tf, rnd(100), 0), SW_OK);
        assert_int_equal(sw_transfer_add_opacity(tf, 100 + rnd(155), rnd(101) / 100.0), SW_OK);
        assert_int_equal(sw_transfer_add_color(tf, 0, 1, 0.5, 0.2), SW_OK);
        assert_int_equal(sw_transfer_add_color(tf, 255, 0.2, 0.5, 1), SW_OK);
        if (rnd(2)) {
            assert_int_equal(sw_transfer_add_gradient(tf, 0, 0), SW_OK);
            assert_int_equal(sw_transfer_add_gradient(tf, rnd(20), 1), SW_OK);
        }
        sc_options_init(&o);
        o.made_for.threads = o.frame.threads = 1 + rnd(3);
        o.frame.shading = (int)rnd(2);
        o.made_for.min_opacity = rnd(3) * 0.02;
        o.made_for.max_opacity = 0.9 + rnd(10) * 0.01;
        o.made_for.composite = o.frame.composite = (sw_composite)rnd(4);
        /* the kernels: plain (a factor of 1), supersampled, interpolated
           slices, both */
        switch (rnd(3)) {
        case 0:
            o.frame.supersample = 1 + rnd(4);
            break;
        case 1:
            o.frame.slice_samples = 1 + rnd(4);
            break;
        default:
            o.frame.supersample = 1 + rnd(4);
            o.frame.slice_samples = 1 + rnd(4);
        }
        /* the colour ruler has neither option (and refuses them) */
        if (o.frame.composite == SW_COMPOSITE_COLOR_RULER)
            o.frame.supersample = o.frame.slice_samples = 1;
        /* sharp normals' stencils on sides of 1 to 8 voxels too; views in
           a wide band about the axis switch blended */
        o.made_for.normals = rnd(2) ? SW_NORMALS_SHARP : SW_NORMALS_CENTRAL;
        o.frame.axis_blend = rnd(2) ? SW_MAX_AXIS_BLEND : 0.0;
        assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_OK);
        for (f = 0; f < 4; f++) {
            sw_view v;
            uint32_t w = 1 + rnd(90), h = 1 + rnd(90);
            sw_view_init(&v);
            v.azimuth = rnd(3600) / 10.0;
            v.elevation = rnd(1800) / 10.0 - 90;
            v.roll = rnd(360);
            v.zoom = 0.3 + rnd(40) / 10.0;
            if (rnd(4) == 0) {
                v.azimuth = 90.0 * rnd(4);
                v.elevation = v.roll = 0;
            }
            if (rnd(2)) {
                uint8_t *img = malloc((size_t)w * h * 4);
                assert_int_equal(sw_render(r, &v, w, h, img, (size_t)w * 4), SW_OK);
                free(img);
            } else {
                float *rgba = malloc((size_t)w * h * 16), *dep = malloc((size_t)w * h * 4);
                sw_frame fr;
                memset(&fr, 0, sizeof(fr));
                fr.width = w;
                fr.height = h;
                fr.rgba = rgba;
                fr.rgba_stride = 4 * (size_t)w;
                if (rnd(2)) {
                    fr.depth = dep;
                    fr.depth_stride = w;
                    fr.depth_threshold = 0.5;
                }
                assert_int_equal(sw_render_frame(r, &v, &fr), SW_OK);
                /* every pixel a finite premultiplied colour, its opacity
                   in [0, 1] within the rounding of float sums (the colour
                   ruler's sums of table entries overshot by up to 5e-4
                   until an opaque pixel was scaled back to 1) */
                const float most = 1.00001f;
                for (i = 0; i < (size_t)w * h; i++) {
                    const float *px = rgba + 4 * i;
                    assert_true(isfinite(px[0]) && isfinite(px[1]) && isfinite(px[2]));
                    assert_true(px[3] >= 0.0f && px[3] <= most);
                }
                free(rgba);
                free(dep);
            }
        }
        sw_renderer_destroy(r);
        sw_transfer_destroy(tf);
        sw_volume_destroy(vol);
        free(data);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_threads_give_identical_images),
        cmocka_unit_test(test_encoding_on_demand),
        cmocka_unit_test(test_instruction_sets_give_identical_images),
        cmocka_unit_test(test_writes_stay_in_the_image),
        cmocka_unit_test(test_random_scenes),
    };
    return cmocka_run_group_tests_name("render paths", tests, tu_context_setup,
                                       tu_context_teardown);
}
