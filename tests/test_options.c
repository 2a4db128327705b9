/*
 * test_options.c - every function that takes an options struct refuses
 * one whose struct_size is not its sizeof (never initialised, or from
 * another version of the header) with SW_ERR_INVALID and a message that
 * names the struct's _init function, before it reads any other field or
 * touches a file; a renderer's options reach its frames until frame
 * options are set, and frame options change between frames.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdlib.h>
#include <string.h>

#include "scenes.h"
#include "shearwarp.h"
#include "testctx.h"
#include "testutil.h"

/* The sizes a caller may get wrong: a struct never initialised, and one
   from an older or a newer header. */
static size_t wrong_size(size_t right, int k)
{
    return k == 0 ? 0 : k == 1 ? right - sizeof(double) : right + sizeof(double);
}

static void expect_refused(sw_status st, const char *init)
{
    assert_int_equal(st, SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), init));
}

static int refuse_write(void *user, const void *data, size_t size)
{
    (void)user;
    (void)data;
    (void)size;
    fail_msg("a refused encoding wrote %zu bytes", size);
    return 1;
}

static void test_open_options(void **state)
{
    const char *dir = tu_tmpdir();
    const char *path = tu_path(dir, "tiny_2x2x2_uint8.raw");
    const uint8_t samples[8] = {0};
    sw_open_options o;
    sw_volume *vol = NULL;
    int k;
    (void)state;

    assert_int_equal(tu_write_file(path, samples, sizeof(samples)), 0);
    for (k = 0; k < 3; k++) {
        sw_open_options_init(&o);
        o.struct_size = wrong_size(sizeof(o), k);
        expect_refused(sw_volume_open(ctx, path, &o, &vol, NULL), "sw_open_options_init");
        assert_null(vol);
    }
    sw_open_options_init(&o);
    assert_int_equal(o.struct_size, sizeof(o));
    assert_int_equal(sw_volume_open(ctx, path, &o, &vol, NULL), SW_OK);
    sw_volume_destroy(vol);
    tu_rmtree(dir);
}

static void test_png_options(void **state)
{
    const char *dir = tu_tmpdir();
    const char *path = tu_path(dir, "frame.png");
    float rgba[2 * 2 * 4] = {0};
    sw_frame frame = {2, 2, rgba, 8, NULL, 0, 0.5};
    sw_png_options o;
    int k;
    (void)state;

    for (k = 0; k < 3; k++) {
        sw_png_options_init(&o);
        o.struct_size = wrong_size(sizeof(o), k);
        expect_refused(sw_write_png_frame(ctx, path, &frame, &o, NULL), "sw_png_options_init");
        assert_false(tu_exists(path));
        expect_refused(sw_encode_png_frame(ctx, &frame, &o, NULL, refuse_write, NULL),
                       "sw_png_options_init");
    }
    sw_png_options_init(&o);
    assert_int_equal(o.struct_size, sizeof(o));
    assert_int_equal(sw_write_png_frame(ctx, path, &frame, &o, NULL), SW_OK);
    assert_true(tu_exists(path));
    tu_rmtree(dir);
}

static void test_renderer_options(void **state)
{
    static const char table[] = "1 skin 220 180 150 90\n";
    const uint8_t ids[8] = {0, 1, 1, 0, 1, 0, 0, 1};
    sw_volume *vol = sc_blobs(16), *label_vol;
    sw_transfer *tf = sc_blob_tf();
    sw_labels *labels;
    sw_volume_desc d;
    sw_renderer_options o;
    sw_renderer *r = NULL;
    int k;
    (void)state;

    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = d.dims[2] = 2;
    assert_int_equal(sw_volume_create(ctx, &d, ids, &label_vol), SW_OK);
    assert_int_equal(sw_labels_parse(ctx, table, sizeof(table) - 1, "table", &labels), SW_OK);
    for (k = 0; k < 3; k++) {
        sw_renderer_options_init(&o);
        o.struct_size = wrong_size(sizeof(o), k);
        expect_refused(sw_renderer_create(ctx, vol, tf, &o, &r), "sw_renderer_options_init");
        assert_null(r);
        expect_refused(sw_renderer_create_labels(ctx, label_vol, labels, &o, &r),
                       "sw_renderer_options_init");
        assert_null(r);
    }
    sw_renderer_options_init(&o);
    assert_int_equal(o.struct_size, sizeof(o));
    assert_int_equal(sw_renderer_create_labels(ctx, label_vol, labels, &o, &r), SW_OK);
    sw_renderer_destroy(r);
    sw_labels_destroy(labels);
    sw_volume_destroy(label_vol);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

static void test_frame_options(void **state)
{
    sw_volume *vol = sc_blobs(16);
    sw_transfer *tf = sc_blob_tf();
    sw_render_options o, now;
    sw_renderer *r;
    int k;
    (void)state;

    assert_int_equal(sw_renderer_create(ctx, vol, tf, NULL, &r), SW_OK);
    for (k = 0; k < 3; k++) {
        sw_render_options_init(&o);
        o.struct_size = wrong_size(sizeof(o), k);
        o.shading = 0;
        expect_refused(sw_renderer_set_options(r, &o), "sw_render_options_init");
        sw_render_options_init(&now);
        now.struct_size = wrong_size(sizeof(now), k);
        expect_refused(sw_renderer_get_options(r, &now), "sw_render_options_init");
    }
    /* the refused changes changed nothing */
    sw_render_options_init(&now);
    assert_int_equal(sw_renderer_get_options(r, &now), SW_OK);
    assert_int_equal(now.struct_size, sizeof(now));
    assert_int_equal(now.shading, 1);
    sw_renderer_destroy(r);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* Field by field: padding between them need not match. */
static void expect_same_frame_options(const sw_render_options *a, const sw_render_options *b)
{
    unsigned l;
    assert_int_equal(a->struct_size, b->struct_size);
    assert_int_equal(a->composite, b->composite);
    assert_int_equal(a->shading, b->shading);
    assert_int_equal(a->nlights, b->nlights);
    for (l = 0; l < SW_MAX_LIGHTS; l++)
        assert_memory_equal(a->lights[l], b->lights[l], sizeof(a->lights[l]));
    assert_true(a->ambient == b->ambient && a->diffuse == b->diffuse &&
                a->specular == b->specular && a->shininess == b->shininess);
    assert_memory_equal(a->background, b->background, sizeof(a->background));
    assert_int_equal(a->threads, b->threads);
    assert_int_equal(a->slice_samples, b->slice_samples);
    assert_int_equal(a->supersample, b->supersample);
    assert_int_equal(a->warp_filter, b->warp_filter);
    assert_true(a->axis_blend == b->axis_blend);
    assert_int_equal(a->isa, b->isa);
}

/* A frame of r at the view (az, el), 48 x 48; malloc'ed. */
static uint8_t *frame_of(sw_renderer *r, double az, double el)
{
    uint8_t *img = malloc(48 * 48 * 4);
    sw_view v;
    sw_view_init(&v);
    v.azimuth = az;
    v.elevation = el;
    assert_non_null(img);
    assert_int_equal(sw_render(r, &v, 48, 48, img, 48 * 4), SW_OK);
    return img;
}

/* Options given only when the renderer is made reach its frames: the
   compositing path, threads and instruction set are the frames' first,
   the rest of the frame options the defaults, and the picture is the one
   of a renderer given the same frame options explicitly. */
static void test_creation_options_alone(void **state)
{
    sw_volume *vol = sc_blobs(24);
    sw_transfer *tf = sc_blob_tf();
    sw_renderer_options made_for;
    sw_render_options defaults, now;
    sw_renderer *alone, *explicit_frame;
    sw_stats st;
    uint8_t *a, *b;
    (void)state;

    sw_renderer_options_init(&made_for);
    made_for.composite = SW_COMPOSITE_FLOAT;
    made_for.threads = 2;
    made_for.isa = SW_ISA_BASELINE;
    made_for.min_opacity = 0.02;
    made_for.normals = SW_NORMALS_SHARP;
    assert_int_equal(sw_renderer_create(ctx, vol, tf, &made_for, &alone), SW_OK);
    sw_render_options_init(&now);
    assert_int_equal(sw_renderer_get_options(alone, &now), SW_OK);
    sw_render_options_init(&defaults);
    defaults.composite = SW_COMPOSITE_FLOAT;
    defaults.threads = 2;
    defaults.isa = SW_ISA_BASELINE;
    expect_same_frame_options(&now, &defaults);

    a = frame_of(alone, 35, 20);
    sw_renderer_get_stats(alone, &st);
    assert_int_equal(st.composite, SW_COMPOSITE_FLOAT);
    assert_int_equal(st.isa, SW_ISA_BASELINE);
    assert_int_equal(st.threads, 2);

    assert_int_equal(sw_renderer_create(ctx, vol, tf, &made_for, &explicit_frame), SW_OK);
    assert_int_equal(sw_renderer_set_options(explicit_frame, &defaults), SW_OK);
    b = frame_of(explicit_frame, 35, 20);
    assert_memory_equal(a, b, 48 * 48 * 4);
    free(a);
    free(b);
    sw_renderer_destroy(alone);
    sw_renderer_destroy(explicit_frame);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* Frame options change between frames of one renderer: each frame is the
   one a new renderer with those options draws, and going back gives the
   first picture again. */
static void test_frame_options_change(void **state)
{
    sw_volume *vol = sc_blobs(24);
    sw_transfer *tf = sc_blob_tf();
    sw_render_options first, second;
    sw_renderer *r, *fresh;
    uint8_t *a, *b, *c, *d;
    (void)state;

    assert_int_equal(sw_renderer_create(ctx, vol, tf, NULL, &r), SW_OK);
    sw_render_options_init(&first);
    assert_int_equal(sw_renderer_get_options(r, &first), SW_OK);
    a = frame_of(r, 30, 10);

    second = first;
    second.shading = 0;
    second.background[0] = 0.2;
    second.composite = SW_COMPOSITE_FLOAT;
    second.warp_filter = SW_WARP_BILINEAR;
    second.slice_samples = 2;
    assert_int_equal(sw_renderer_set_options(r, &second), SW_OK);
    b = frame_of(r, 30, 10);
    assert_true(memcmp(a, b, 48 * 48 * 4) != 0);

    assert_int_equal(sw_renderer_create(ctx, vol, tf, NULL, &fresh), SW_OK);
    assert_int_equal(sw_renderer_set_options(fresh, &second), SW_OK);
    c = frame_of(fresh, 30, 10);
    assert_memory_equal(b, c, 48 * 48 * 4);

    assert_int_equal(sw_renderer_set_options(r, &first), SW_OK);
    d = frame_of(r, 30, 10);
    assert_memory_equal(a, d, 48 * 48 * 4);
    free(a);
    free(b);
    free(c);
    free(d);
    sw_renderer_destroy(fresh);
    sw_renderer_destroy(r);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_open_options),
        cmocka_unit_test(test_png_options),
        cmocka_unit_test(test_renderer_options),
        cmocka_unit_test(test_frame_options),
        cmocka_unit_test(test_creation_options_alone),
        cmocka_unit_test(test_frame_options_change),
    };
    return cmocka_run_group_tests(tests, tu_context_setup, tu_context_teardown);
}
