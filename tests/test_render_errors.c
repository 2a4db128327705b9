/*
 * test_render_errors.c - a renderer refuses bad arguments with a clear
 * message, and every allocation failure while it is made or renders its
 * first frame is SW_ERR_NOMEM and leaks nothing.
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
#include "shearwarp_ruler.h"
#include "testctx.h"
#include "testutil.h"

/* ---- bad arguments ----------------------------------------------------------------- */

static void test_bad_arguments(void **state)
{
    sw_volume *vol = sc_blobs(16);
    sw_transfer *tf = sc_blob_tf();
    sc_options o;
    sw_renderer *r;
    sw_view v;
    uint8_t img[16 * 16 * 4];
    (void)state;

    sc_options_init(&o);
    o.made_for.min_opacity = 1.5;
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "min opacity"));
    sc_options_init(&o);
    o.made_for.max_opacity = 0.0;
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_ERR_INVALID);
    sc_options_init(&o);
    o.frame.nlights = 0;
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_ERR_INVALID);
    sc_options_init(&o);
    o.frame.background[1] = 2.0;
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_ERR_INVALID);

    sc_options_init(&o);
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_OK);
    sw_view_init(&v);
    assert_int_equal(sw_render(r, &v, 0, 16, img, 64), SW_ERR_LIMIT);
    assert_int_equal(sw_render(r, &v, SW_MAX_IMAGE + 1, 1, img, 64), SW_ERR_LIMIT);
    assert_int_equal(sw_render(r, &v, 16, 16, img, 60), SW_ERR_INVALID);
    v.zoom = -1;
    assert_int_equal(sw_render(r, &v, 16, 16, img, 64), SW_ERR_INVALID);
    o.frame.shading = 2;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "shading"));
    sc_options_init(&o);
    o.frame.warp_filter = (sw_warp_filter)7;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "warp filter"));
    o.frame.warp_filter = SW_WARP_BILINEAR;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_OK);
    o.frame.composite = (sw_composite)9;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "unknown compositing mode"));
    assert_int_equal(sw_renderer_set_options(r, NULL), SW_ERR_INVALID);
    /* a refused change leaves the options the renderer had */
    {
        sw_render_options now;
        sw_render_options_init(&now);
        assert_int_equal(sw_renderer_get_options(r, &now), SW_OK);
        assert_int_equal(now.warp_filter, SW_WARP_BILINEAR);
        assert_int_equal(now.composite, SW_COMPOSITE_AUTO);
        assert_int_equal(now.shading, 1);
    }
    sw_renderer_destroy(r);
    /* no renderer options: the defaults */
    assert_int_equal(sw_renderer_create(ctx, vol, tf, NULL, &r), SW_OK);
    sw_renderer_destroy(r);
    sc_options_init(&o);
    o.made_for.normals = (sw_normals)-1;
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "unknown normal estimator"));
    o.made_for.normals = SW_NORMALS_CENTRAL;
    o.made_for.composite = (sw_composite)9;
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "unknown compositing mode"));
    sc_options_init(&o);
    o.frame.axis_blend = SW_MAX_AXIS_BLEND + 1;
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "axis blend"));
    o.frame.axis_blend = NAN;
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_ERR_INVALID);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* The header's rule for NULL: an *_init or a getter that returns nothing
   does nothing, a getter that returns a value returns a neutral one, and
   an output a getter is given is left as it was when the object is NULL. */
static void test_null_arguments(void **state)
{
    static const double opacities[2] = {0.25, 1.0};
    sw_volume *vol = sc_blobs(8);
    sw_transfer *tf = sc_blob_tf();
    sw_renderer *r;
    sw_ruler *ruler;
    sw_stats stats;
    sw_ruler_info info;
    sw_ruler_errors errors;
    sw_volume_desc desc;
    char code[4];
    (void)state;

    sw_volume_desc_init(NULL);
    sw_open_options_init(NULL);
    sw_renderer_options_init(NULL);
    sw_render_options_init(NULL);
    sw_view_init(NULL);
    sw_png_options_init(NULL);
    sw_ruler_params_init(NULL);

    assert_int_equal(sw_renderer_create(ctx, vol, tf, NULL, &r), SW_OK);
    memset(&stats, 0x5a, sizeof(stats));
    sw_renderer_get_stats(NULL, &stats);
    assert_int_equal(stats.threads, 0x5a5a5a5au);
    sw_renderer_get_stats(r, NULL);
    sw_renderer_destroy(r);

    assert_int_equal(sw_ruler_create(ctx, NULL, opacities, NULL, 2, &ruler), SW_OK);
    memset(&info, 0x5a, sizeof(info));
    sw_ruler_get_info(NULL, &info);
    assert_int_equal(info.length, 0x5a5a5a5au);
    sw_ruler_get_info(ruler, NULL);
    memset(&errors, 0x5a, sizeof(errors));
    sw_ruler_get_errors(NULL, 4, &errors);
    assert_int_equal(errors.samples, 0x5a5a5a5au);
    sw_ruler_get_errors(ruler, 4, NULL);
    assert_null(sw_ruler_table(NULL));
    assert_null(sw_ruler_color_table(NULL));
    assert_true(sw_ruler_step_exact(NULL, 0) == 0.0);
    assert_true(sw_ruler_step(NULL, 0) == 0.0);
    assert_int_equal(sw_ruler_step_units(NULL, 0), 0);
    assert_true(sw_ruler_step_opacity(NULL, 0) == 0.0);
    /* and the ruler itself still reads */
    assert_non_null(sw_ruler_table(ruler));
    assert_true(sw_ruler_step_opacity(ruler, 1) == 1.0);
    sw_ruler_destroy(ruler);

    assert_true(sw_volume_sample(NULL, 0, 0, 0) == 0.0);
    memset(&desc, 0x5a, sizeof(desc));
    sw_volume_get_desc(NULL, &desc);
    assert_int_equal(desc.dims[0], 0x5a5a5a5au);
    assert_int_equal(sw_orientation_code(NULL, code), -1);
    assert_string_equal(code, "???");
    sw_volume_desc_init(&desc);
    assert_int_equal(sw_orientation_code(desc.world_from_index, NULL), -1);
    assert_true(sw_transfer_gradient_factor(NULL, 1.0) == 1.0);
    assert_string_equal(sw_context_error(NULL), "no context");
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* ---- allocation failures ------------------------------------------------------------ */

/* Each allocation of the making of a renderer and its first frame failed
   in turn: every failure is SW_ERR_NOMEM and leaves nothing allocated.
   With labels, a label volume, whose classification keeps dense opacities
   and whose encoder makes its own visibility bits. With on_demand, the
   encodings made on demand, by frames along z, x and y. */
static void allocation_failures(int labels, int on_demand)
{
    static const char table[] = "1 skin 220 180 150 90\n2 bone 240 240 240 255\n";
    enum { N = 12 };
    uint8_t ids[N * N * N];
    long k;
    int completed = 0, retries = 0, x, y, z;
    for (z = 0; z < N; z++)
        for (y = 0; y < N; y++)
            for (x = 0; x < N; x++) {
                const int d2 = (x - N / 2) * (x - N / 2) + (y - N / 2) * (y - N / 2) +
                               (z - N / 2) * (z - N / 2);
                ids[(z * N + y) * N + x] = d2 < 9 ? 2 : d2 < 25 ? 1 : 0;
            }
    for (k = 1; k < 400 && !completed; k++) {
        tu_counter count;
        sw_allocator a = tu_counting_allocator(&count);
        sw_context *c;
        sw_volume *vol = NULL;
        sw_transfer *tf = NULL;
        sw_labels *lab = NULL;
        sw_renderer *r = NULL;
        sc_options o;
        sw_view v;
        uint8_t img[24 * 24 * 4];
        sw_status st;
        int retried = 0;

        count.fail_at = k;
        if (sw_context_create(&a, &c) != SW_OK)
            continue;
        sc_options_init(&o);
        o.made_for.threads = o.frame.threads = 1;
        o.made_for.encode_on_demand = on_demand;
        o.frame.axis_blend = on_demand ? 2.0 : 0.0;
        if (labels) {
            sw_volume_desc d;
            sw_volume_desc_init(&d);
            d.dims[0] = d.dims[1] = d.dims[2] = N;
            st = sw_volume_create(c, &d, ids, &vol);
            if (st == SW_OK)
                st = sw_labels_parse(c, table, sizeof(table) - 1, "table", &lab);
            if (st == SW_OK)
                st = sc_create_labels(c, vol, lab, &o, &r);
        } else {
            st = sw_volume_create_demo(c, 16, &vol);
            if (st == SW_OK)
                st = sw_transfer_create(c, &tf);
            if (st == SW_OK)
                st = sw_transfer_demo(tf);
            if (st == SW_OK)
                st = sc_create(c, vol, tf, &o, &r);
        }
        sw_view_init(&v);
        if (st == SW_OK)
            st = sw_render(r, &v, 24, 24, img, 24 * 4);
        if (st == SW_OK && on_demand) {
            /* blended across the switch to x (its encoding and the blend's
               frames made there), along x, then y; a frame that failed
               leaves the renderer whole, and the same frame then succeeds
               (only the k-th allocation fails) */
            static const double views[3][2] = {{44.5, 0}, {90, 0}, {0, 90}};
            int i;
            for (i = 0; i < 3 && st == SW_OK; i++) {
                v.azimuth = views[i][0];
                v.elevation = views[i][1];
                st = sw_render(r, &v, 24, 24, img, 24 * 4);
                if (st != SW_OK) {
                    assert_int_equal(st, SW_ERR_NOMEM);
                    retried = 1;
                    st = sw_render(r, &v, 24, 24, img, 24 * 4);
                    assert_int_equal(st, SW_OK);
                }
            }
        }
        retries += retried;
        if (st == SW_OK && !retried)
            completed = 1; /* no allocation failed: every one was tried */
        else if (st != SW_OK)
            assert_int_equal(st, SW_ERR_NOMEM);
        sw_renderer_destroy(r);
        sw_labels_destroy(lab);
        sw_transfer_destroy(tf);
        sw_volume_destroy(vol);
        sw_context_destroy(c);
        assert_int_equal(count.allocs, count.releases);
    }
    assert_true(completed);
    /* the walk reached the later frames' allocations (on demand, a
       scalar volume's x and y encodings among them), each failure retried */
    assert_true(on_demand ? retries > 0 : retries == 0);
}

static void test_allocation_failures(void **state)
{
    (void)state;
    allocation_failures(0, 0);
}

static void test_label_allocation_failures(void **state)
{
    (void)state;
    allocation_failures(1, 0);
}

static void test_allocation_failures_on_demand(void **state)
{
    (void)state;
    allocation_failures(0, 1);
    allocation_failures(1, 1); /* labels: all three at once regardless */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_arguments),
        cmocka_unit_test(test_null_arguments),
        cmocka_unit_test(test_allocation_failures),
        cmocka_unit_test(test_label_allocation_failures),
        cmocka_unit_test(test_allocation_failures_on_demand),
    };
    return cmocka_run_group_tests_name("render errors", tests, tu_context_setup,
                                       tu_context_teardown);
}
