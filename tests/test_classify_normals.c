/*
 * test_classify_normals.c - the normals of a batch of gradients, four at
 * a time (classify_gradient_normals), against the one-by-one normal
 * (classify_gradient_normal, shade_encode_normal), to the bit: the axes
 * both ways, signed zeros, gradients too small to have a normal, the
 * fold's corner (straight down -z), the lower half, integer differences
 * as 8- and 16-bit data give, random ones, spacings that differ, and
 * batch lengths that leave one to three for the scalar tail; for both
 * instruction sets (the x86-64-v3 build where the CPU has it).
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "classify_gradient.h"
#include "cpu.h"

#define MAX_N 203

static void normals_baseline(const classified *c, const double *a, const double *b,
                             const double *d, uint32_t n, uint16_t *out)
{
    classify_gradient_normals(c, a, b, d, n, out);
}

SW_TARGET_V3 static void normals_v3(const classified *c, const double *a, const double *b,
                                    const double *d, uint32_t n, uint16_t *out)
{
    classify_gradient_normals(c, a, b, d, n, out);
}

static void check_batch(const classified *c, const double *a, const double *b, const double *d,
                        uint32_t n)
{
    uint16_t got[MAX_N], want[MAX_N];
    uint32_t k;
    for (k = 0; k < n; k++) {
        const double g[3] = {a[k], b[k], d[k]};
        want[k] = classify_gradient_normal(c, g);
    }
    memset(got, 0xff, sizeof(got));
    normals_baseline(c, a, b, d, n, got);
    assert_memory_equal(got, want, n * sizeof(uint16_t));
    if (cpu_has_avx2()) {
        memset(got, 0xff, sizeof(got));
        normals_v3(c, a, b, d, n, got);
        assert_memory_equal(got, want, n * sizeof(uint16_t));
    }
}

static void test_batches_equal_one_by_one(void **state)
{
    static const double special[][3] = {
        {1, 0, 0},         {-1, 0, 0},      {0, 1, 0},         {0, -1, 0},
        {0, 0, 1},         {0, 0, -1},      {-0.0, -0.0, 1},   {0, 0, -0.0},
        {0, 0, 0},         {-0.0, 0, 0},    {1e-13, 0, 0},     {0, 3e-13, -1e-13},
        {1e-12, 1e-12, 0}, {0.5, 0.5, 0.5}, {-0.5, 0.5, -0.5}, {127.5, -2, 0.5},
        {-255, 255, -255}, {1, 1, -1},      {-1, -1, -1},      {0.5, 0, -0.5},
    };
    static const double spacings[][3] = {{1, 1, 1}, {2, 2, 2}, {1, 0.37, 3.1}};
    double a[MAX_N], b[MAX_N], d[MAX_N];
    const size_t ns = sizeof(special) / sizeof(special[0]);
    uint32_t rng = 4242, k, n, s;
    classified c;
    (void)state;
    for (s = 0; s < 3; s++) {
        memset(&c, 0, sizeof(c));
        c.pass.inv_spacing[0] = 1.0 / spacings[s][0];
        c.pass.inv_spacing[1] = 1.0 / spacings[s][1];
        c.pass.inv_spacing[2] = 1.0 / spacings[s][2];
        /* the special gradients, then halves of integer differences
           (the classification's), then random doubles */
        for (k = 0; k < MAX_N; k++) {
            rng = rng * 1664525u + 1013904223u;
            if (k < ns) {
                a[k] = special[k][0];
                b[k] = special[k][1];
                d[k] = special[k][2];
            } else if (k < 150) {
                a[k] = 0.5 * (double)((int)(rng >> 8) % 511 - 255);
                rng = rng * 1664525u + 1013904223u;
                b[k] = 0.5 * (double)((int)(rng >> 8) % 511 - 255);
                rng = rng * 1664525u + 1013904223u;
                d[k] = 0.5 * (double)((int)(rng >> 8) % 131071 - 65535);
            } else {
                a[k] = ldexp((double)(rng >> 8) - 8388608.0, -20);
                rng = rng * 1664525u + 1013904223u;
                b[k] = ldexp((double)(rng >> 8) - 8388608.0, -22);
                rng = rng * 1664525u + 1013904223u;
                d[k] = ldexp((double)(rng >> 8) - 8388608.0, -21);
            }
        }
        for (n = 0; n <= MAX_N; n += n < 9 ? 1 : 97)
            check_batch(&c, a, b, d, n);
        /* every offset, so that each special case falls in each lane */
        for (k = 0; k < 4; k++)
            check_batch(&c, a + k, b + k, d + k, MAX_N - 4);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_batches_equal_one_by_one),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
