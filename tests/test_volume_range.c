/*
 * test_volume_range.c - a volume's range (sw_volume_range, which
 * volume.c's lanes of minima and maxima find) against a plain loop over
 * its samples: every integer type, lengths around the lanes' 32, the
 * extremes at the first sample, inside the lanes, in the rest, and at
 * the last.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdlib.h>

#include "testutil.h"

static void check_range(sw_context *ctx, sw_scalar_type t, uint32_t n, uint32_t at_lo,
                        uint32_t at_hi, uint32_t seed)
{
    const size_t bytes = sw_scalar_size(t);
    const uint16_t one = 1;
    const sw_endian host = *(const uint8_t *)&one ? SW_LITTLE_ENDIAN : SW_BIG_ENDIAN;
    /* the type's extremes, and values strictly between them */
    const double least = t == SW_INT8    ? -128.0
                         : t == SW_INT16 ? -32768.0
                         : t == SW_INT32 ? -2147483648.0
                                         : 0.0;
    const double most = t == SW_UINT8    ? 255.0
                        : t == SW_INT8   ? 127.0
                        : t == SW_UINT16 ? 65535.0
                        : t == SW_INT16  ? 32767.0
                        : t == SW_UINT32 ? 4294967295.0
                                         : 2147483647.0;
    uint8_t *data = malloc((size_t)n * bytes);
    double want_lo = 0, want_hi = 0, lo, hi;
    sw_volume_desc d;
    sw_volume *v = NULL;
    uint32_t i, s = seed;
    assert_non_null(data);
    for (i = 0; i < n; i++) {
        double x;
        s = s * 1664525u + 1013904223u;
        x = least + 1.0 + (double)(s >> 8) / 16777216.0 * (most - least - 2.0);
        x = (double)(long long)x;
        if (i == at_lo)
            x = least;
        else if (i == at_hi)
            x = most;
        tu_put_sample(data + (size_t)i * bytes, t, host, x);
        if (i == 0 || x < want_lo)
            want_lo = x;
        if (i == 0 || x > want_hi)
            want_hi = x;
    }
    sw_volume_desc_init(&d);
    d.type = t;
    d.dims[0] = n;
    d.dims[1] = 1;
    d.dims[2] = 1;
    assert_int_equal(sw_volume_create(ctx, &d, data, &v), SW_OK);
    sw_volume_range(v, &lo, &hi);
    assert_true(lo == want_lo);
    assert_true(hi == want_hi);
    sw_volume_destroy(v);
    free(data);
}

static void test_integer_ranges(void **state)
{
    static const sw_scalar_type types[] = {SW_UINT8, SW_INT8,   SW_UINT16,
                                           SW_INT16, SW_UINT32, SW_INT32};
    static const uint32_t lengths[] = {1, 2, 31, 32, 33, 63, 64, 65, 100, 1000, 4099};
    sw_context *ctx;
    size_t t, l;
    (void)state;
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    for (t = 0; t < sizeof(types) / sizeof(types[0]); t++)
        for (l = 0; l < sizeof(lengths) / sizeof(lengths[0]); l++) {
            const uint32_t n = lengths[l];
            /* the extremes: nowhere (n as a position), first, last, in
               the lanes, in the rest after the last whole 32 */
            const uint32_t at[][2] = {{n, n},         {0, n - 1},          {n - 1, 0},
                                      {n / 2, n / 3}, {n - 1 - n % 32, n}, {n, n - 1 - n % 32}};
            size_t k;
            for (k = 0; k < sizeof(at) / sizeof(at[0]); k++)
                check_range(ctx, types[t], n, at[k][0], at[k][1],
                            (uint32_t)(t * 131 + l * 7 + k));
        }
    sw_context_destroy(ctx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_integer_ranges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
