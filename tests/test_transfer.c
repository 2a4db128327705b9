/*
 * test_transfer.c - control points, evaluation and the .tf text format.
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
#include "transfer.h"

#define EPS 1e-12

static int setup(void **state)
{
    sw_context *ctx;
    if (sw_context_create(NULL, &ctx) != SW_OK)
        return -1;
    *state = ctx;
    return 0;
}

static int teardown(void **state)
{
    sw_context_destroy(*state);
    return 0;
}

static double alpha_at(const sw_transfer *tf, double v)
{
    double rgba[4];
    sw_transfer_eval(tf, v, rgba);
    return rgba[3];
}

static void test_defaults(void **state)
{
    sw_transfer *tf;
    double rgba[4];
    size_t a = 9, c = 9, g = 9;

    assert_int_equal(sw_transfer_create(*state, &tf), SW_OK);
    sw_transfer_eval(tf, 123.0, rgba);
    assert_true(rgba[0] == 1 && rgba[1] == 1 && rgba[2] == 1 && rgba[3] == 0);
    assert_true(sw_transfer_gradient_factor(tf, 5.0) == 1.0);
    sw_transfer_counts(tf, &a, &c, &g);
    assert_true(a == 0 && c == 0 && g == 0);
    sw_transfer_destroy(tf);
    sw_transfer_destroy(NULL);
}

static void test_interpolation_and_clamping(void **state)
{
    sw_transfer *tf;
    double rgba[4];

    assert_int_equal(sw_transfer_create(*state, &tf), SW_OK);
    /* out of order on purpose */
    assert_int_equal(sw_transfer_add_opacity(tf, 100, 1.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 0, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 50, 0.2), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 10, 1, 0, 0), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 20, 0, 0, 1), SW_OK);
    assert_int_equal(sw_transfer_add_gradient(tf, 0, 0), SW_OK);
    assert_int_equal(sw_transfer_add_gradient(tf, 10, 1), SW_OK);

    assert_true(fabs(alpha_at(tf, 25) - 0.1) < EPS);
    assert_true(fabs(alpha_at(tf, 75) - 0.6) < EPS);
    assert_true(alpha_at(tf, 50) == 0.2);
    assert_true(alpha_at(tf, -1e9) == 0.0);
    assert_true(alpha_at(tf, 1e9) == 1.0);
    sw_transfer_eval(tf, 15, rgba);
    assert_true(fabs(rgba[0] - 0.5) < EPS && rgba[1] == 0 && fabs(rgba[2] - 0.5) < EPS);
    sw_transfer_eval(tf, 0, rgba);
    assert_true(rgba[0] == 1 && rgba[2] == 0);
    sw_transfer_eval(tf, 30, rgba);
    assert_true(rgba[0] == 0 && rgba[2] == 1);
    assert_true(fabs(sw_transfer_gradient_factor(tf, 2.5) - 0.25) < EPS);
    assert_true(sw_transfer_gradient_factor(tf, 100) == 1.0);
    sw_transfer_destroy(tf);
}

static void test_steps_from_equal_x(void **state)
{
    sw_transfer *tf;

    assert_int_equal(sw_transfer_create(*state, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 0, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 100, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 100, 0.8), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 200, 0.8), SW_OK);
    assert_true(alpha_at(tf, 99.999) == 0.0);
    assert_true(alpha_at(tf, 100) == 0.8);
    assert_true(alpha_at(tf, 150) == 0.8);
    sw_transfer_destroy(tf);

    /* the order of insertion, not of value, decides the step's direction */
    assert_int_equal(sw_transfer_create(*state, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 10, 0.9), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 10, 0.1), SW_OK);
    assert_true(alpha_at(tf, 9) == 0.9);
    assert_true(alpha_at(tf, 11) == 0.1);
    sw_transfer_destroy(tf);
}

static void test_range_checks(void **state)
{
    sw_transfer *tf;
    size_t a, c, g;

    assert_int_equal(sw_transfer_create(*state, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 1, 1.5), SW_ERR_INVALID);
    assert_int_equal(sw_transfer_add_opacity(tf, 1, -0.1), SW_ERR_INVALID);
    assert_int_equal(sw_transfer_add_opacity(tf, NAN, 0.5), SW_ERR_INVALID);
    assert_int_equal(sw_transfer_add_opacity(tf, INFINITY, 0.5), SW_ERR_INVALID);
    assert_int_equal(sw_transfer_add_opacity(tf, 1, NAN), SW_ERR_INVALID);
    assert_int_equal(sw_transfer_add_color(tf, 1, 0, 2, 0), SW_ERR_INVALID);
    assert_int_equal(sw_transfer_add_color(tf, 1, 0, 0, NAN), SW_ERR_INVALID);
    assert_int_equal(sw_transfer_add_gradient(tf, -1, 0.5), SW_ERR_INVALID);
    assert_int_equal(sw_transfer_add_gradient(tf, 1, 1.01), SW_ERR_INVALID);
    assert_int_equal(sw_transfer_ramp(tf, 10, 5, 0.5), SW_ERR_INVALID);
    assert_int_equal(sw_transfer_ramp(tf, 0, 5, 2), SW_ERR_INVALID);
    sw_transfer_counts(tf, &a, &c, &g);
    assert_true(a == 0 && c == 0 && g == 0);
    sw_transfer_destroy(tf);
}

static void test_ramp_and_demo(void **state)
{
    sw_transfer *tf;
    double rgba[4];
    size_t a, c, g;

    assert_int_equal(sw_transfer_create(*state, &tf), SW_OK);
    assert_int_equal(sw_transfer_ramp(tf, 10, 20, 0.5), SW_OK);
    sw_transfer_eval(tf, 10, rgba);
    assert_true(rgba[3] == 0 && fabs(rgba[0] - 0.3) < EPS);
    sw_transfer_eval(tf, 20, rgba);
    assert_true(rgba[3] == 0.5 && rgba[0] == 1 && rgba[1] == 1 && rgba[2] == 1);
    sw_transfer_eval(tf, 15, rgba);
    assert_true(fabs(rgba[3] - 0.25) < EPS && fabs(rgba[1] - 0.65) < EPS);
    sw_transfer_destroy(tf);

    assert_int_equal(sw_transfer_create(*state, &tf), SW_OK);
    assert_int_equal(sw_transfer_demo(tf), SW_OK);
    sw_transfer_counts(tf, &a, &c, &g);
    assert_true(a >= 4 && c >= 3);
    assert_true(alpha_at(tf, 0) == 0);
    /* shell translucent, knot nearly opaque, core opaque and red */
    assert_true(alpha_at(tf, 100) >= 0.1 && alpha_at(tf, 100) <= 0.3);
    assert_true(alpha_at(tf, 200) >= 0.8);
    sw_transfer_eval(tf, 255, rgba);
    assert_true(rgba[3] == 1.0 && rgba[0] > 0.8 && rgba[1] < 0.3);
    sw_transfer_eval(tf, 200, rgba);
    assert_true(rgba[2] >= rgba[0]); /* bluish */
    sw_transfer_destroy(tf);
}

static void test_parse_good(void **state)
{
    static const char text[] = "# a skin\n"
                               "\n"
                               "   opacity 40 0.0   # starts here\n"
                               "opacity\t90\t1\r\n"
                               "color 40 1 0.5 0.25\n"
                               "   \t\n"
                               "gradient 0 0.5\n"
                               "gradient 1e1 1.0"; /* no final newline */
    sw_transfer *tf;
    double rgba[4];
    size_t a, c, g;

    assert_int_equal(sw_transfer_create(*state, &tf), SW_OK);
    assert_int_equal(sw_transfer_parse(tf, text, strlen(text), "skin.tf"), SW_OK);
    sw_transfer_counts(tf, &a, &c, &g);
    assert_true(a == 2 && c == 1 && g == 2);
    sw_transfer_eval(tf, 65, rgba);
    assert_true(fabs(rgba[3] - 0.5) < EPS);
    assert_true(rgba[0] == 1 && rgba[1] == 0.5 && rgba[2] == 0.25);
    assert_true(fabs(sw_transfer_gradient_factor(tf, 5) - 0.75) < EPS);
    /* empty and comment-only texts add nothing */
    assert_int_equal(sw_transfer_parse(tf, "", 0, "e.tf"), SW_OK);
    assert_int_equal(sw_transfer_parse(tf, NULL, 0, "e.tf"), SW_OK);
    assert_int_equal(sw_transfer_parse(tf, "# x\n#y", 6, "e.tf"), SW_OK);
    sw_transfer_counts(tf, &a, &c, &g);
    assert_true(a == 2 && c == 1 && g == 2);
    sw_transfer_destroy(tf);
}

static void test_parse_not_terminated(void **state)
{
    /* "opacity 1 0.5" followed by bytes that must not be read */
    char buf[32];
    sw_transfer *tf;
    size_t a;

    memset(buf, '7', sizeof(buf));
    memcpy(buf, "opacity 1 0.5", 13);
    assert_int_equal(sw_transfer_create(*state, &tf), SW_OK);
    assert_int_equal(sw_transfer_parse(tf, buf, 13, "buf"), SW_OK);
    sw_transfer_counts(tf, &a, NULL, NULL);
    assert_int_equal(a, 1);
    assert_true(alpha_at(tf, 1) == 0.5); /* not 0.57777... */
    /* a number cut by len is the cut number */
    assert_int_equal(sw_transfer_parse(tf, "opacity 2 0.25xyz", 14, "buf"), SW_OK);
    assert_true(alpha_at(tf, 2) == 0.25);
    sw_transfer_destroy(tf);
}

struct bad_case {
    const char *text;
    const char *expect1, *expect2;
};

static void test_parse_errors(void **state)
{
    static const struct bad_case cases[] = {
        {"opacity 0 0\nopacity 1 0.5\nopacity 2 1.5\n",
         "skin.tf:3: ", "alpha 1.5 is outside [0,1]"},
        {"\n\n\n\n\n\nopacty 3 1\n", "skin.tf:7: ", "unknown rule 'opacty'"},
        {"opacity 40\n", "skin.tf:1: ", "expected 2 numbers after 'opacity', found 1"},
        {"color 40 1 1\n", "skin.tf:1: ", "expected 4 numbers after 'color', found 3"},
        {"opacity 1 2 3 4 5 6 7\n", "skin.tf:1: ", "found 5 or more"},
        {"# c\nopacity 4x 0.5\n", "skin.tf:2: ", "'4x' is not a number"},
        {"opacity 4 0.5x\n", "skin.tf:1: ", "alpha '0.5x' is not a number"},
        {"opacity nan 0.5\n", "skin.tf:1: ", "not finite"},
        {"opacity 1e999 0.5\n", "skin.tf:1: ", "not finite"},
        {"opacity 1 0.5\ncolor 1 0 0 -0.5\n", "skin.tf:2: ", "blue -0.5 is outside"},
        {"gradient -3 0.5\n", "skin.tf:1: ", "negative"},
        {"gradient 3 1.5\n", "skin.tf:1: ", "gradient factor 1.5"},
        {"opacity 1 0.5\r\nOPACITY 1 0.5\r\n", "skin.tf:2: ", "unknown rule 'OPACITY'"},
    };
    sw_transfer *tf;
    size_t i, a, c, g;

    assert_int_equal(sw_transfer_create(*state, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 7, 0.7), SW_OK);
    for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
        const char *msg;
        assert_int_equal(sw_transfer_parse(tf, cases[i].text, strlen(cases[i].text), "skin.tf"),
                         SW_ERR_FORMAT);
        msg = sw_context_error(*state);
        if (strncmp(msg, cases[i].expect1, strlen(cases[i].expect1)) != 0 ||
            strstr(msg, cases[i].expect2) == NULL)
            fail_msg("case %zu: got \"%s\", want \"%s...%s\"", i, msg, cases[i].expect1,
                     cases[i].expect2);
        /* tf unchanged: still just the one point */
        sw_transfer_counts(tf, &a, &c, &g);
        assert_true(a == 1 && c == 0 && g == 0);
        assert_true(alpha_at(tf, 0) == 0.7);
    }
    sw_transfer_destroy(tf);
}

static void test_load(void **state)
{
    const char *dir = tu_tmpdir();
    char path[4096], big[4096], line[64];
    sw_transfer *tf;
    size_t a;
    FILE *f;
    long i;

    snprintf(path, sizeof(path), "%s", tu_path(dir, "ok.tf"));
    assert_int_equal(tu_write_file(path, "opacity 1 0\nopacity 2 1\n", 24), 0);
    assert_int_equal(sw_transfer_create(*state, &tf), SW_OK);
    assert_int_equal(sw_transfer_load(tf, path), SW_OK);
    sw_transfer_counts(tf, &a, NULL, NULL);
    assert_int_equal(a, 2);

    assert_int_equal(tu_write_file(path, "opacity 1 0\nbogus\n", 18), 0);
    assert_int_equal(sw_transfer_load(tf, path), SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(*state), "ok.tf:2: "));

    assert_int_equal(sw_transfer_load(tf, tu_path(dir, "none.tf")), SW_ERR_OPEN);
    assert_non_null(strstr(sw_context_error(*state), "none.tf"));

    /* over 16 MiB of comments */
    snprintf(big, sizeof(big), "%s", tu_path(dir, "big.tf"));
    f = fopen(big, "wb");
    assert_non_null(f);
    memset(line, 'x', sizeof(line));
    line[0] = '#';
    line[63] = '\n';
    for (i = 0; i < (16L << 20) / 64; i++)
        assert_int_equal(fwrite(line, 1, 64, f), 64);
    fputc('\n', f); /* one byte over */
    assert_int_equal(fclose(f), 0);
    assert_int_equal(sw_transfer_load(tf, big), SW_ERR_LIMIT);
    sw_transfer_counts(tf, &a, NULL, NULL);
    assert_int_equal(a, 2);
    sw_transfer_destroy(tf);
    tu_rmtree(dir);
}

static void test_allocation_failures(void **state)
{
    static const char text[] = "opacity 1 0\nopacity 2 1\ncolor 1 1 1 1\n"
                               "gradient 0 1\n";
    tu_counter c;
    sw_allocator al;
    long k, failed = 0;
    (void)state;

    for (k = 1; k < 16; k++) {
        sw_context *ctx;
        sw_transfer *tf = NULL;
        sw_status st;
        size_t a = 0, n = 0, g = 0;

        al = tu_counting_allocator(&c);
        c.fail_at = k;
        if (sw_context_create(&al, &ctx) != SW_OK) {
            failed++;
            continue;
        }
        st = sw_transfer_create(ctx, &tf);
        if (st == SW_OK)
            st = sw_transfer_add_opacity(tf, 0, 0.5);
        if (st == SW_OK) {
            st = sw_transfer_parse(tf, text, strlen(text), "t");
            sw_transfer_counts(tf, &a, &n, &g);
            /* all or nothing */
            if (st == SW_OK)
                assert_true(a == 3 && n == 1 && g == 1);
            else
                assert_true(a == 1 && n == 0 && g == 0);
        }
        if (st != SW_OK) {
            assert_int_equal(st, SW_ERR_NOMEM);
            failed++;
        }
        sw_transfer_destroy(tf);
        sw_context_destroy(ctx);
        assert_int_equal(c.allocs, c.releases);
    }
    assert_true(failed >= 6);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_defaults, setup, teardown),
        cmocka_unit_test_setup_teardown(test_interpolation_and_clamping, setup, teardown),
        cmocka_unit_test_setup_teardown(test_steps_from_equal_x, setup, teardown),
        cmocka_unit_test_setup_teardown(test_range_checks, setup, teardown),
        cmocka_unit_test_setup_teardown(test_ramp_and_demo, setup, teardown),
        cmocka_unit_test_setup_teardown(test_parse_good, setup, teardown),
        cmocka_unit_test_setup_teardown(test_parse_not_terminated, setup, teardown),
        cmocka_unit_test_setup_teardown(test_parse_errors, setup, teardown),
        cmocka_unit_test_setup_teardown(test_load, setup, teardown),
        cmocka_unit_test(test_allocation_failures),
    };
    return cmocka_run_group_tests_name("transfer", tests, NULL, NULL);
}
