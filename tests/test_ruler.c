/*
 * test_ruler.c - the transparency ruler's identities (METHOD.md sections 2
 * and 6) and its bounds.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ruler.h"

static sw_context *ctx;

static int setup(void **state)
{
    (void)state;
    return sw_context_create(NULL, &ctx) == SW_OK ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    sw_context_destroy(ctx);
    return 0;
}

static void test_marks_are_powers_of_the_base(void **state)
{
    ruler r;
    uint32_t k;
    (void)state;
    assert_int_equal(ruler_build(ctx, &r, 0.01, 1.0 / 512, 16.0), SW_OK);
    assert_true(r.length > 1);
    assert_float_equal(r.table[0], 1.0, 0.0);
    for (k = 0; k < r.length; k += 97)
        assert_float_equal(r.table[k], pow(r.base, k), 1e-6);
    /* the base is the smallest opacity's transparency to the 1/precision */
    assert_float_equal(r.base, pow(0.99, 1.0 / 16), 1e-12);
    ruler_free(ctx, &r);
}

static void test_length_and_opaque_tail(void **state)
{
    ruler r;
    uint32_t k;
    (void)state;
    assert_int_equal(ruler_build(ctx, &r, 0.05, 0.002, 8.0), SW_OK);
    /* L = ceil(ln T / ln base): the first mark at or below T */
    assert_true(pow(r.base, r.length) <= 0.002 * (1 + 1e-9));
    assert_true(pow(r.base, r.length - 1.0) > 0.002);
    assert_float_equal(r.length, ceil(log(0.002) / log(r.base)), 1.0);
    /* past the end the ruler reads opaque, for 2L+2 entries: R[s + S] with
       s < L and S <= L needs no bounds test */
    for (k = r.length; k < 2 * r.length + 2; k++)
        assert_true(r.table[k] == 0.0f);
    ruler_free(ctx, &r);
}

static void test_steps_add_as_transparencies_multiply(void **state)
{
    ruler r;
    uint32_t a, b;
    (void)state;
    assert_int_equal(ruler_build(ctx, &r, 0.02, 1.0 / 512, 16.0), SW_OK);
    for (a = 0; a < r.length; a += 411)
        for (b = 0; a + b < r.length; b += 523)
            assert_float_equal(r.table[a + b], (double)r.table[a] * r.table[b], 2e-6);
    ruler_free(ctx, &r);
}

static void test_sample_weight_from_two_marks(void **state)
{
    /* R[s] - R[s + St] = R[s] * O, with O = 1 - base^St */
    ruler r;
    uint32_t s, st;
    (void)state;
    assert_int_equal(ruler_build(ctx, &r, 0.01, 1.0 / 512, 16.0), SW_OK);
    for (s = 0; s < r.length; s += 1009)
        for (st = 1; st <= r.length; st += 733) {
            double o = 1.0 - pow(r.base, st);
            double expect = s + st >= r.length ? r.table[s] : r.table[s] * o;
            assert_float_equal(r.table[s] - r.table[s + st], expect, 2e-6);
        }
    ruler_free(ctx, &r);
}

static void test_step_rounding_is_half_a_mark(void **state)
{
    ruler r;
    int i;
    (void)state;
    srand(7);
    assert_int_equal(ruler_build(ctx, &r, 0.004, 1.0 / 512, 16.0), SW_OK);
    assert_int_equal(ruler_step(&r, 0.004), 16);
    assert_int_equal(ruler_step(&r, 0.0), 0);
    assert_int_equal(ruler_step(&r, 1.0), r.length);
    for (i = 0; i < 10000; i++) {
        double o = 0.004 + (0.99 - 0.004) * rand() / (double)RAND_MAX;
        uint32_t st = ruler_step(&r, o);
        double exact = log(1.0 - o) / log(r.base);
        if (exact < r.length)
            assert_true(fabs(st - exact) <= 0.5 + 1e-9);
        else
            assert_int_equal(st, r.length);
    }
    ruler_free(ctx, &r);
}

static void test_length_is_capped(void **state)
{
    /* a tiny smallest opacity would need millions of marks: the marks widen */
    ruler r;
    (void)state;
    assert_int_equal(ruler_build(ctx, &r, 1e-7, 1.0 / 512, 16.0), SW_OK);
    assert_int_equal(r.length, RULER_MAX_LENGTH);
    assert_true(pow(r.base, r.length) <= 1.0 / 512 * (1 + 1e-9));
    assert_true(ruler_step(&r, 1e-7) >= 1);
    ruler_free(ctx, &r);
}

static void test_bad_parameters(void **state)
{
    ruler r;
    (void)state;
    assert_int_equal(ruler_build(ctx, &r, 0.0, 0.01, 16), SW_ERR_INVALID);
    assert_int_equal(ruler_build(ctx, &r, 0.1, 0.0, 16), SW_ERR_INVALID);
    assert_int_equal(ruler_build(ctx, &r, 0.1, 0.01, 0.5), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "ruler"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_marks_are_powers_of_the_base),
        cmocka_unit_test(test_length_and_opaque_tail),
        cmocka_unit_test(test_steps_add_as_transparencies_multiply),
        cmocka_unit_test(test_sample_weight_from_two_marks),
        cmocka_unit_test(test_step_rounding_is_half_a_mark),
        cmocka_unit_test(test_length_is_capped),
        cmocka_unit_test(test_bad_parameters),
    };
    return cmocka_run_group_tests_name("ruler", tests, setup, teardown);
}
