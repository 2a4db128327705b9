/*
 * test_options.c - every function that takes an options struct refuses
 * one whose struct_size is not its sizeof (never initialised, or from
 * another version of the header) with SW_ERR_INVALID and a message that
 * names the struct's _init function, before it reads any other field or
 * touches a file.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_open_options),
        cmocka_unit_test(test_png_options),
    };
    return cmocka_run_group_tests(tests, tu_context_setup, tu_context_teardown);
}
