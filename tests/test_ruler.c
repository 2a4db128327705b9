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
#include "shearwarp_ruler.h"
#include "testctx.h"
#include "testutil.h"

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

/* ---- the stage's parameters and both methods ------------------------------------- */

static void test_marks_to_the_last_bit(void **state)
{
    /* R[k] = (1 - O0)^k, rounded once to float: against long double */
    sw_ruler *r;
    sw_ruler_info in;
    const double op[3] = {0.003, 0.2, 0.7};
    const float *R;
    uint32_t k;
    (void)state;
    assert_int_equal(sw_ruler_create(ctx, NULL, op, NULL, 3, &r), SW_OK);
    sw_ruler_get_info(r, &in);
    R = sw_ruler_table(r);
    assert_int_equal(in.entries, 2 * (size_t)in.length + 2);
    assert_int_equal(in.bytes, in.entries * sizeof(float));
    assert_true(pow(in.base, in.length) <= in.min_transparency * (1 + 1e-9));
    assert_true(pow(in.base, in.length - 1.0) > in.min_transparency);
    for (k = 0; k < in.length; k++) {
        long double exact = powl((long double)in.base, (long double)k);
        float f = (float)exact;
        if (R[k] != f) /* only a near-tie may round the other way */
            assert_true(fabsl((long double)R[k] - exact) <=
                        0.5000001L * (nextafterf(f, 2.0f) - f));
    }
    for (; k < in.entries; k++)
        assert_true(R[k] == 0.0f);
    sw_ruler_destroy(r);
}

static void test_steps_round_trip(void **state)
{
    sw_ruler *r;
    sw_ruler_errors e;
    double op[200];
    size_t i;
    int t;
    (void)state;
    srand(3);
    for (i = 0; i < 200; i++)
        op[i] = 0.002 + 0.99 * rand() / (double)RAND_MAX;
    for (t = 0; t < 2; t++) {
        sw_ruler_params p;
        sw_ruler_params_init(&p);
        p.step_type = t ? SW_RULER_STEP16 : SW_RULER_STEP32;
        assert_int_equal(sw_ruler_create(ctx, &p, op, NULL, 200, &r), SW_OK);
        sw_ruler_get_errors(r, 1024, &e);
        assert_float_equal(e.step_marks, t ? 0.5 : 0.5 / 256, 1e-15);
        for (i = 0; i < 200; i++) {
            double step = sw_ruler_step(r, i), exact = sw_ruler_step_exact(r, i);
            double o = sw_ruler_step_opacity(r, i);
            assert_true(fabs(step - exact) <= e.step_marks + 1e-9);
            /* the opacity's transparency within the step's relative bound */
            assert_true(fabs((1 - o) / (1 - op[i]) - 1) <= e.step_transparency * (1 + 1e-6));
        }
        sw_ruler_destroy(r);
    }
}

static void test_exact_method_finds_the_base(void **state)
{
    /* transparencies 0.8^2, 0.8^3, 0.8^7, 0.8^12: the base is 0.8 */
    double op[4];
    static const int pw[4] = {2, 3, 7, 12};
    sw_ruler_params p;
    sw_ruler_info in;
    sw_ruler *r;
    int i;
    (void)state;
    for (i = 0; i < 4; i++)
        op[i] = 1.0 - pow(0.8, pw[i]);
    sw_ruler_params_init(&p);
    p.method = SW_RULER_EXACT;
    p.precision = 4;
    assert_int_equal(sw_ruler_create(ctx, &p, op, NULL, 4, &r), SW_OK);
    sw_ruler_get_info(r, &in);
    assert_float_equal(in.base_opacity, 0.2, 1e-9);
    assert_true(in.iterations >= 1 && in.iterations < 10);
    for (i = 0; i < 4; i++) {
        double st = sw_ruler_step_exact(r, (size_t)i);
        /* whole marks: multiples of the refined precision */
        assert_float_equal(st, floor(st + 0.5), 1e-6);
        assert_float_equal(st / sw_ruler_step_exact(r, 0), pw[i] / 2.0, 1e-9);
    }
    sw_ruler_destroy(r);
}

static void test_exact_method_reports_failure(void **state)
{
    /* 0.9 and 0.9^sqrt(2): no common base; the reduction stops and says so */
    double op[2] = {0.1, 1.0 - pow(0.9, sqrt(2.0))};
    sw_ruler_params p;
    sw_ruler *r = NULL;
    char why[256];
    double a[2], scratch[2], g;
    unsigned it;
    (void)state;
    sw_ruler_params_init(&p);
    p.method = SW_RULER_EXACT;
    assert_int_equal(sw_ruler_create(ctx, &p, op, NULL, 2, &r), SW_ERR_LIMIT);
    assert_null(r);
    assert_non_null(strstr(sw_context_error(ctx), "exact method"));
    /* the reduction itself, bounded in rounds */
    a[0] = -log(0.9);
    a[1] = -sqrt(2.0) * log(0.9);
    assert_int_equal(ruler_exact_base(a, scratch, 2, 1e-9, 8, &g, &it, why, sizeof(why)), 0);
    assert_int_equal(it, 8);
    assert_non_null(strstr(why, "incommensurable"));
    assert_int_equal(ruler_exact_base(a, scratch, 2, 1e-9, 200, &g, &it, why, sizeof(why)), 0);
    assert_true(it < 200);
    /* the practical method is fine with the same opacities */
    assert_int_equal(sw_ruler_create(ctx, NULL, op, NULL, 2, &r), SW_OK);
    sw_ruler_destroy(r);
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
        cmocka_unit_test(test_marks_to_the_last_bit),
        cmocka_unit_test(test_steps_round_trip),
        cmocka_unit_test(test_exact_method_finds_the_base),
        cmocka_unit_test(test_exact_method_reports_failure),
    };
    return cmocka_run_group_tests_name("ruler", tests, tu_context_setup, tu_context_teardown);
}
