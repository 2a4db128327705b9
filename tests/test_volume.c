/*
 * test_volume.c - scalar types, descriptions and the raw loader.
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
#include "volume.h"

static int setup(void **state)
{
    *state = (void *)tu_tmpdir();
    return 0;
}

static int teardown(void **state)
{
    tu_rmtree(*state);
    return 0;
}

static void test_scalar_names(void **state)
{
    static const char *names[] = {"uint8",  "int8",  "uint16",  "int16",
                                  "uint32", "int32", "float32", "float64"};
    static const size_t sizes[] = {1, 1, 2, 2, 4, 4, 4, 8};
    sw_scalar_type t;
    int i;
    (void)state;
    for (i = 0; i < 8; i++) {
        assert_int_equal(sw_scalar_parse(names[i], &t), SW_OK);
        assert_int_equal(t, i);
        assert_string_equal(sw_scalar_name(t), names[i]);
        assert_int_equal(sw_scalar_size(t), sizes[i]);
    }
    assert_int_equal(sw_scalar_parse("uint12", &t), SW_ERR_INVALID);
    assert_int_equal(sw_scalar_parse("", &t), SW_ERR_INVALID);
    assert_int_equal(sw_scalar_parse("UINT8", &t), SW_ERR_INVALID);
    assert_null(sw_scalar_name((sw_scalar_type)99));
    assert_int_equal(sw_scalar_size((sw_scalar_type)-1), 0);
}

static double test_value(sw_scalar_type t, size_t i)
{
    int is_signed =
        t == SW_INT8 || t == SW_INT16 || t == SW_INT32 || t == SW_FLOAT32 || t == SW_FLOAT64;
    double v = (double)(i * 37 % 101);
    if (t == SW_UINT16 || t == SW_INT16)
        v *= 300;
    if (t == SW_UINT32 || t == SW_INT32)
        v *= 1e6;
    if (t == SW_FLOAT32 || t == SW_FLOAT64)
        v = v * 0.25 + 0.5;
    return is_signed && i % 3 == 0 ? -v : v;
}

static void test_load_every_type_and_order(void **state)
{
    const char *dir = *state;
    uint8_t file[16 + 4 * 3 * 2 * 8];
    sw_context *ctx;
    int t, e;
    size_t i, n = 4 * 3 * 2, ts;

    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    for (t = SW_UINT8; t <= SW_FLOAT64; t++) {
        for (e = 0; e < 2; e++) {
            sw_volume_desc d;
            sw_volume *v = NULL;
            double lo = INFINITY, hi = -INFINITY, mn, mx;
            const char *path;
            uint32_t x, y, z;

            ts = sw_scalar_size((sw_scalar_type)t);
            memset(file, 0xAB, 16); /* a header to skip */
            for (i = 0; i < n; i++) {
                double val = test_value((sw_scalar_type)t, i);
                tu_put_sample(file + 16 + i * ts, (sw_scalar_type)t, (sw_endian)e, val);
                lo = fmin(lo, val);
                hi = fmax(hi, val);
            }
            path = tu_path(dir, "v.raw");
            assert_int_equal(tu_write_file(path, file, 16 + n * ts), 0);
            sw_volume_desc_init(&d);
            d.dims[0] = 4;
            d.dims[1] = 3;
            d.dims[2] = 2;
            d.type = (sw_scalar_type)t;
            d.endian = (sw_endian)e;
            d.offset = 16;
            d.spacing[2] = 2.5;
            assert_int_equal(sw_volume_load(ctx, path, &d, &v), SW_OK);
            i = 0;
            for (z = 0; z < 2; z++)
                for (y = 0; y < 3; y++)
                    for (x = 0; x < 4; x++, i++)
                        assert_true(sw_volume_sample(v, x, y, z) ==
                                    test_value((sw_scalar_type)t, i));
            sw_volume_range(v, &mn, &mx);
            assert_true(mn == lo);
            assert_true(mx == hi);
            sw_volume_get_desc(v, &d);
            assert_int_equal(d.dims[0], 4);
            assert_int_equal(d.type, t);
            assert_true(d.spacing[2] == 2.5);
            sw_volume_destroy(v);
        }
    }
    sw_context_destroy(ctx);
}

static void write_zeros(const char *path, size_t n)
{
    uint8_t *z = calloc(n ? n : 1, 1);
    assert_non_null(z);
    assert_int_equal(tu_write_file(path, z, n), 0);
    free(z);
}

static void test_size_mismatch(void **state)
{
    const char *dir = *state;
    char path[4096];
    sw_context *ctx;
    sw_volume *v = NULL;
    sw_volume_desc d;
    const char *msg;

    snprintf(path, sizeof(path), "%s", tu_path(dir, "short.raw"));
    write_zeros(path, 1000);
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    sw_volume_desc_init(&d);
    d.dims[0] = 10;
    d.dims[1] = 10;
    d.dims[2] = 11; /* 1100 > 1000 */
    assert_int_equal(sw_volume_load(ctx, path, &d, &v), SW_ERR_FORMAT);
    assert_null(v);
    msg = sw_context_error(ctx);
    assert_non_null(strstr(msg, path));
    assert_non_null(strstr(msg, "1000"));
    assert_non_null(strstr(msg, "1100"));
    assert_non_null(strstr(msg, "short"));

    d.dims[2] = 9; /* 900 < 1000 */
    assert_int_equal(sw_volume_load(ctx, path, &d, &v), SW_ERR_FORMAT);
    msg = sw_context_error(ctx);
    assert_non_null(strstr(msg, "1000"));
    assert_non_null(strstr(msg, "900"));
    assert_non_null(strstr(msg, "long"));

    /* the header counts: 10 bytes of it make 910 */
    d.offset = 100;
    assert_int_equal(sw_volume_load(ctx, path, &d, &v), SW_OK);
    sw_volume_destroy(v);
    v = NULL;
    /* a wider type needs twice the bytes */
    d.offset = 0;
    d.type = SW_UINT16;
    d.dims[2] = 5;
    assert_int_equal(sw_volume_load(ctx, path, &d, &v), SW_OK);
    sw_volume_destroy(v);
    sw_context_destroy(ctx);
}

static void test_offset_honoured(void **state)
{
    const char *dir = *state;
    uint8_t buf[7 + 8];
    sw_context *ctx;
    sw_volume *v;
    sw_volume_desc d;
    int i;

    for (i = 0; i < 7; i++)
        buf[i] = 0xFF;
    for (i = 0; i < 8; i++)
        buf[7 + i] = (uint8_t)(i + 1);
    assert_int_equal(tu_write_file(tu_path(dir, "h.raw"), buf, sizeof(buf)), 0);
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = d.dims[2] = 2;
    d.offset = 7;
    assert_int_equal(sw_volume_load(ctx, tu_path(dir, "h.raw"), &d, &v), SW_OK);
    assert_true(sw_volume_sample(v, 0, 0, 0) == 1);
    assert_true(sw_volume_sample(v, 1, 0, 0) == 2);
    assert_true(sw_volume_sample(v, 0, 1, 0) == 3);
    assert_true(sw_volume_sample(v, 1, 1, 1) == 8);
    sw_volume_destroy(v);
    sw_context_destroy(ctx);
}

static void test_limits_and_desc(void **state)
{
    const char *dir = *state;
    sw_context *ctx;
    sw_volume *v = NULL;
    sw_volume_desc d;
    const char *path = tu_path(dir, "tiny.raw");

    write_zeros(path, 8);
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    sw_volume_desc_init(&d);
    assert_int_equal(d.type, SW_UINT8);
    assert_int_equal(d.endian, SW_LITTLE_ENDIAN);
    assert_true(d.spacing[0] == 1 && d.spacing[1] == 1 && d.spacing[2] == 1);
    /* dims unset */
    assert_int_equal(sw_volume_load(ctx, path, &d, &v), SW_ERR_INVALID);
    /* one axis above SW_MAX_DIM */
    d.dims[0] = SW_MAX_DIM + 1;
    d.dims[1] = 1;
    d.dims[2] = 1;
    assert_int_equal(sw_volume_load(ctx, path, &d, &v), SW_ERR_LIMIT);
    assert_non_null(strstr(sw_context_error(ctx), "32767"));
    /* the product above the default limit, though each axis is fine */
    d.dims[0] = d.dims[1] = d.dims[2] = 2000;
    assert_int_equal(sw_volume_load(ctx, path, &d, &v), SW_ERR_LIMIT);
    assert_non_null(strstr(sw_context_error(ctx), "max_voxels"));
    /* a user limit */
    d.dims[0] = d.dims[1] = d.dims[2] = 2;
    d.max_voxels = 7;
    assert_int_equal(sw_volume_load(ctx, path, &d, &v), SW_ERR_LIMIT);
    d.max_voxels = 8;
    assert_int_equal(sw_volume_load(ctx, path, &d, &v), SW_OK);
    sw_volume_destroy(v);
    v = NULL;
    /* bad spacing, bad type */
    d.spacing[1] = 0;
    assert_int_equal(sw_volume_load(ctx, path, &d, &v), SW_ERR_INVALID);
    d.spacing[1] = NAN;
    assert_int_equal(sw_volume_load(ctx, path, &d, &v), SW_ERR_INVALID);
    d.spacing[1] = 1;
    d.type = (sw_scalar_type)42;
    assert_int_equal(sw_volume_load(ctx, path, &d, &v), SW_ERR_INVALID);
    assert_null(v);
    sw_context_destroy(ctx);
}

static void test_open_errors(void **state)
{
    const char *dir = *state;
    sw_context *ctx;
    sw_volume *v = NULL;
    sw_volume_desc d;

    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = d.dims[2] = 2;
    assert_int_equal(sw_volume_load(ctx, tu_path(dir, "missing.raw"), &d, &v), SW_ERR_OPEN);
    assert_non_null(strstr(sw_context_error(ctx), "missing.raw"));
    assert_non_null(strstr(sw_context_error(ctx), "cannot open"));
    assert_int_equal(sw_volume_load(ctx, dir, &d, &v), SW_ERR_OPEN);
    assert_null(v);
    sw_context_destroy(ctx);
}

/* NaN and infinite samples are read as the smallest finite one (or, when
   opened so, as a given value) and counted: nothing downstream sees them. */
static void test_nan_replaced(void **state)
{
    const char *dir = *state;
    float f[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    double g[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    sw_context *ctx;
    sw_volume *v = NULL;
    sw_volume_desc d;
    sw_open_options oo;
    double lo, hi;

    f[5] = NAN;
    f[0] = -INFINITY;
    assert_int_equal(tu_write_file(tu_path(dir, "nan.raw"), f, sizeof(f)), 0);
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = d.dims[2] = 2;
    d.type = SW_FLOAT32;
    d.endian = SW_LITTLE_ENDIAN; /* the test host is little endian */
    assert_int_equal(sw_volume_load(ctx, tu_path(dir, "nan.raw"), &d, &v), SW_OK);
    assert_int_equal(sw_volume_nonfinite(v), 2);
    sw_volume_range(v, &lo, &hi);
    assert_true(lo == 1 && hi == 7);
    assert_true(sw_volume_sample(v, 1, 0, 1) == 1); /* voxel 5 */
    assert_true(sw_volume_sample(v, 0, 0, 0) == 1);
    sw_volume_destroy(v);
    /* opened with a value for them */
    sw_open_options_init(&oo);
    oo.raw = d;
    oo.replace_nonfinite = 1;
    oo.nonfinite_value = -3;
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "nan.raw"), &oo, &v, NULL), SW_OK);
    assert_int_equal(sw_volume_nonfinite(v), 2);
    sw_volume_range(v, &lo, &hi);
    assert_true(lo == -3 && hi == 7);
    assert_true(sw_volume_sample(v, 1, 0, 1) == -3);
    sw_volume_destroy(v);
    oo.nonfinite_value = NAN;
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "nan.raw"), &oo, &v, NULL),
                     SW_ERR_INVALID);
    /* from memory, and all of them */
    g[2] = INFINITY;
    d.type = SW_FLOAT64;
    assert_int_equal(sw_volume_create(ctx, &d, g, &v), SW_OK);
    assert_int_equal(sw_volume_nonfinite(v), 1);
    assert_true(sw_volume_sample(v, 0, 1, 0) == 0);
    sw_volume_destroy(v);
    for (size_t i = 0; i < 8; i++)
        g[i] = NAN;
    assert_int_equal(sw_volume_create(ctx, &d, g, &v), SW_OK);
    assert_int_equal(sw_volume_nonfinite(v), 8);
    sw_volume_range(v, &lo, &hi);
    assert_true(lo == 0 && hi == 0);
    sw_volume_destroy(v);
    sw_context_destroy(ctx);
}

/* A volume past the default allocator's large-buffer size (it then asks
   for huge pages, context.c): its samples, range and release as any
   other's (under make asan, the allocation and its release are checked). */
static void test_large_volume(void **state)
{
    const uint32_t n = 256;
    const size_t voxels = (size_t)n * n * n;
    uint8_t *data = malloc(voxels);
    sw_context *ctx;
    sw_volume *v = NULL;
    sw_volume_desc d;
    size_t i;
    (void)state;
    assert_non_null(data);
    for (i = 0; i < voxels; i++)
        data[i] = (uint8_t)(3 + i % 200);
    data[voxels - 1] = 250; /* the range's top at the very end */
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = d.dims[2] = n;
    assert_int_equal(sw_volume_create(ctx, &d, data, &v), SW_OK);
    assert_true(sw_volume_sample(v, 0, 0, 0) == 3);
    assert_true(sw_volume_sample(v, n - 1, n - 1, n - 1) == 250);
    assert_true(sw_volume_sample(v, 5, 0, 0) == 8);
    {
        double lo, hi;
        sw_volume_range(v, &lo, &hi);
        assert_true(lo == 3 && hi == 250);
    }
    sw_volume_destroy(v);
    sw_context_destroy(ctx);
    free(data);
}

static void test_allocation_failures(void **state)
{
    const char *dir = *state;
    const char *path = tu_path(dir, "alloc.raw");
    uint16_t s[64];
    tu_counter c;
    sw_allocator a;
    long k, failures = 0;
    int i;

    for (i = 0; i < 64; i++)
        s[i] = (uint16_t)(i * 1000);
    assert_int_equal(tu_write_file(path, s, sizeof(s)), 0);
    for (k = 1; k < 20; k++) {
        sw_context *ctx;
        sw_volume *v = NULL, *demo = NULL;
        sw_transfer *tf = NULL;
        sw_volume_desc d;
        sw_status st;

        a = tu_counting_allocator(&c);
        c.fail_at = k;
        if (sw_context_create(&a, &ctx) != SW_OK) {
            assert_int_equal(c.allocs, c.releases);
            failures++;
            continue;
        }
        sw_volume_desc_init(&d);
        d.dims[0] = d.dims[1] = d.dims[2] = 4;
        d.type = SW_UINT16;
        st = sw_volume_load(ctx, path, &d, &v);
        if (st == SW_OK)
            st = sw_volume_create(ctx, &d, s, &demo);
        if (st == SW_OK) {
            sw_volume_destroy(demo);
            demo = NULL;
            st = sw_volume_create_demo(ctx, 16, &demo);
        }
        if (st == SW_OK)
            st = sw_transfer_create(ctx, &tf);
        if (st == SW_OK)
            st = sw_transfer_demo(tf);
        if (st != SW_OK) {
            assert_int_equal(st, SW_ERR_NOMEM);
            assert_non_null(strstr(sw_context_error(ctx), "out of memory"));
            failures++;
        }
        sw_transfer_destroy(tf);
        sw_volume_destroy(demo);
        sw_volume_destroy(v);
        sw_context_destroy(ctx);
        assert_int_equal(c.allocs, c.releases);
    }
    /* every allocation up to the last one was made to fail once */
    assert_true(failures >= 7);
}

static void test_demo_volume(void **state)
{
    sw_context *ctx;
    sw_volume *v = NULL, *w = NULL;
    sw_volume_desc d;
    double lo, hi;
    uint32_t n = 64, x;
    int seen100 = 0, seen200 = 0;
    (void)state;

    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    assert_int_equal(sw_volume_create_demo(ctx, 15, &v), SW_ERR_INVALID);
    assert_int_equal(sw_volume_create_demo(ctx, 513, &v), SW_ERR_INVALID);
    assert_int_equal(sw_volume_create_demo(ctx, n, &v), SW_OK);
    assert_int_equal(sw_volume_create_demo(ctx, n, &w), SW_OK);
    sw_volume_get_desc(v, &d);
    assert_int_equal(d.dims[0], n);
    assert_int_equal(d.dims[2], n);
    assert_int_equal(d.type, SW_UINT8);
    sw_volume_range(v, &lo, &hi);
    assert_true(lo == 0);
    assert_true(hi == 255);
    /* the centre is the core, the corners are empty */
    assert_true(sw_volume_sample(v, n / 2, n / 2, n / 2) == 255);
    assert_true(sw_volume_sample(v, 0, 0, 0) == 0);
    /* deterministic */
    assert_memory_equal(((struct sw_volume *)v)->samples, ((struct sw_volume *)w)->samples,
                        (size_t)n * n * n);
    /* a line through the middle crosses the shell, and the knot is there */
    for (x = 0; x < n; x++)
        seen100 += sw_volume_sample(v, x, n / 2, n / 2) == 100;
    for (x = 0; x < n * n * n; x++)
        seen200 += volume_value(v, x) == 200;
    assert_true(seen100 >= 1);
    assert_true(seen200 > 1000);
    sw_volume_destroy(v);
    sw_volume_destroy(w);
    sw_context_destroy(ctx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scalar_names),
        cmocka_unit_test_setup_teardown(test_load_every_type_and_order, setup, teardown),
        cmocka_unit_test_setup_teardown(test_size_mismatch, setup, teardown),
        cmocka_unit_test_setup_teardown(test_offset_honoured, setup, teardown),
        cmocka_unit_test_setup_teardown(test_limits_and_desc, setup, teardown),
        cmocka_unit_test_setup_teardown(test_open_errors, setup, teardown),
        cmocka_unit_test_setup_teardown(test_nan_replaced, setup, teardown),
        cmocka_unit_test_setup_teardown(test_allocation_failures, setup, teardown),
        cmocka_unit_test(test_demo_volume),
        cmocka_unit_test(test_large_volume),
    };
    return cmocka_run_group_tests_name("volume", tests, NULL, NULL);
}
