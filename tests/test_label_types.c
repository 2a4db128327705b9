/*
 * test_label_types.c - label atlases of every integer type: an int8,
 * int16, int32 or uint32 volume whose ids are in 0..65535 (many NIfTI
 * atlases are int16 or int32) is detected as labels, gets the default
 * table of the same ids, and renders the very picture of the uint16
 * volume of those ids, the type the label path has always taken (and
 * the render suites check); ids outside 0..65535 are refused naming the
 * range, float ids as a type.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdlib.h>
#include <string.h>

#include "testctx.h"
#include "testutil.h"

#define N 24
#define PIXELS 48

/* Blocks of labels 3, 17 and 100 in a box of 0s: an atlas's ids. */
static uint16_t atlas_id(size_t x, size_t y, size_t z)
{
    if (x < 4 || x >= N - 4 || y < 4 || y >= N - 4 || z < 4 || z >= N - 4)
        return 0;
    return x < 10 ? 3 : y < 12 ? 17 : 100;
}

/* The atlas as type t, with id at voxel 0 replaced by first. */
static sw_volume *atlas_as(sw_scalar_type t, double first)
{
    static uint8_t samples[N * N * N * 4];
    sw_volume_desc d;
    sw_volume *v = NULL;
    size_t i;
    for (i = 0; i < N * N * N; i++) {
        const double id = i == 0 ? first : atlas_id(i % N, i / N % N, i / N / N);
        switch (t) {
        case SW_INT8:
            ((int8_t *)samples)[i] = (int8_t)id;
            break;
        case SW_UINT16:
            ((uint16_t *)samples)[i] = (uint16_t)id;
            break;
        case SW_INT16:
            ((int16_t *)samples)[i] = (int16_t)id;
            break;
        case SW_INT32:
            ((int32_t *)samples)[i] = (int32_t)id;
            break;
        case SW_UINT32:
            ((uint32_t *)samples)[i] = (uint32_t)id;
            break;
        case SW_FLOAT32:
            ((float *)samples)[i] = (float)id;
            break;
        default:
            fail_msg("type %s not made here", sw_scalar_name(t));
        }
    }
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = d.dims[2] = N;
    d.type = t;
    assert_int_equal(sw_volume_create(ctx, &d, samples, &v), SW_OK);
    return v;
}

/* The default look of v (it must be labels) drawn at an angle. */
static float *render_labels(sw_volume *v, size_t *count)
{
    sw_default_info why;
    sw_labels *labels = NULL;
    sw_renderer *r = NULL;
    sw_view view;
    sw_frame f;
    float *rgba = calloc(PIXELS * PIXELS * 4, sizeof(float));
    assert_non_null(rgba);
    assert_int_equal(sw_default_analyze(v, &why), SW_OK);
    assert_int_equal(why.kind, SW_DEFAULT_LABELS);
    assert_int_equal(why.labels, 3);
    if (sw_labels_default(ctx, v, &labels) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    *count = sw_labels_count(labels);
    if (sw_renderer_create_labels(ctx, v, labels, NULL, &r) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    sw_view_init(&view);
    view.azimuth = 30;
    view.elevation = 20;
    memset(&f, 0, sizeof(f));
    f.width = f.height = PIXELS;
    f.rgba = rgba;
    f.rgba_stride = PIXELS * 4;
    f.depth_threshold = 0.5;
    assert_int_equal(sw_render_frame(r, &view, &f), SW_OK);
    sw_renderer_destroy(r);
    sw_labels_destroy(labels);
    return rgba;
}

static void test_integer_atlases(void **state)
{
    static const sw_scalar_type types[] = {SW_INT8, SW_INT16, SW_INT32, SW_UINT32};
    sw_volume *v = atlas_as(SW_UINT16, 0);
    size_t count, n, i, lit = 0;
    float *want = render_labels(v, &count), *got;
    (void)state;
    sw_volume_destroy(v);
    assert_int_equal(count, 3);
    for (i = 0; i < PIXELS * PIXELS; i++)
        lit += want[4 * i + 3] > 0.5f;
    assert_true(lit > PIXELS * PIXELS / 10); /* the atlas is in the picture */
    for (i = 0; i < sizeof(types) / sizeof(types[0]); i++) {
        v = atlas_as(types[i], 0);
        got = render_labels(v, &n);
        assert_int_equal(n, count);
        if (memcmp(got, want, PIXELS * PIXELS * 4 * sizeof(float)) != 0)
            fail_msg("the %s atlas is drawn unlike the uint16 one", sw_scalar_name(types[i]));
        free(got);
        sw_volume_destroy(v);
    }
    free(want);
}

static void test_ids_out_of_range(void **state)
{
    static const struct {
        sw_scalar_type t;
        double first;
        const char *msg;
    } bad[] = {
        {SW_INT16, -1, "this int16 volume's run from -1 to 100"},
        {SW_INT32, 70000, "this int32 volume's run from 0 to 70000"},
        {SW_UINT32, 65536, "from 0 to 65536"},
    };
    sw_labels *labels = NULL;
    sw_renderer *r = NULL;
    sw_default_info why;
    sw_volume *v;
    size_t i;
    (void)state;
    assert_int_equal(sw_labels_parse(ctx, "3 a 255 0 0 255\n", 16, "lut", &labels), SW_OK);
    for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
        v = atlas_as(bad[i].t, bad[i].first);
        /* not taken for labels by default, and refused as such */
        assert_int_equal(sw_default_analyze(v, &why), SW_OK);
        assert_int_equal(why.kind, SW_DEFAULT_RAMP);
        assert_int_equal(sw_renderer_create_labels(ctx, v, labels, NULL, &r), SW_ERR_LIMIT);
        assert_null(r);
        if (strstr(sw_context_error(ctx), bad[i].msg) == NULL ||
            strstr(sw_context_error(ctx), "0..65535") == NULL)
            fail_msg("case %zu: \"%s\"", i, sw_context_error(ctx));
        assert_int_equal(sw_labels_default(ctx, v, &labels), SW_ERR_LIMIT);
        sw_volume_destroy(v);
    }
    v = atlas_as(SW_FLOAT32, 0);
    assert_int_equal(sw_renderer_create_labels(ctx, v, labels, NULL, &r), SW_ERR_UNSUPPORTED);
    assert_non_null(strstr(sw_context_error(ctx), "integers"));
    sw_volume_destroy(v);
    sw_labels_destroy(labels);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_integer_atlases),
        cmocka_unit_test(test_ids_out_of_range),
    };
    return cmocka_run_group_tests(tests, tu_context_setup, tu_context_teardown);
}
