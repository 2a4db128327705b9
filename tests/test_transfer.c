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
#include <time.h>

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

/* A file's rules give the curves that adding them one by one in file order
   gives (sw_transfer_add_*): the same steps where values repeat, on top of
   points that were there before. */
static void test_parse_matches_one_by_one(void **state)
{
    enum { RULES = 3000 };
    sw_context *ctx = *state;
    sw_transfer *parsed, *added;
    size_t cap = (size_t)RULES * 64, len = 0, i, n[2][3];
    char *text = malloc(cap);
    uint32_t seed = 12345;
    int k;

    assert_non_null(text);
    assert_int_equal(sw_transfer_create(ctx, &parsed), SW_OK);
    assert_int_equal(sw_transfer_create(ctx, &added), SW_OK);
    /* points before the file, at values the file repeats */
    for (k = 0; k < 40; k += 3) {
        assert_int_equal(sw_transfer_add_opacity(parsed, k, 0.25), SW_OK);
        assert_int_equal(sw_transfer_add_opacity(added, k, 0.25), SW_OK);
        assert_int_equal(sw_transfer_add_gradient(parsed, k / 4.0, 0.5), SW_OK);
        assert_int_equal(sw_transfer_add_gradient(added, k / 4.0, 0.5), SW_OK);
    }
    for (i = 0; i < RULES; i++) {
        /* few distinct values, so that most repeat: steps of two and more */
        double v, y[3];
        int rule, c;
        seed = seed * 1664525u + 1013904223u;
        rule = (int)(seed >> 30) % 3;
        v = (double)((seed >> 8) % 41) / (rule == 2 ? 4.0 : 1.0);
        for (c = 0; c < 3; c++) {
            seed = seed * 1664525u + 1013904223u;
            y[c] = (double)((seed >> 8) % 1001) / 1000.0;
        }
        if (rule == 0) {
            len += (size_t)snprintf(text + len, cap - len, "opacity %.17g %.17g\n", v, y[0]);
            assert_int_equal(sw_transfer_add_opacity(added, v, y[0]), SW_OK);
        } else if (rule == 1) {
            len += (size_t)snprintf(text + len, cap - len, "color %.17g %.17g %.17g %.17g\n", v,
                                    y[0], y[1], y[2]);
            assert_int_equal(sw_transfer_add_color(added, v, y[0], y[1], y[2]), SW_OK);
        } else {
            len += (size_t)snprintf(text + len, cap - len, "gradient %.17g %.17g\n", v, y[0]);
            assert_int_equal(sw_transfer_add_gradient(added, v, y[0]), SW_OK);
        }
        assert_true(len < cap);
    }
    assert_int_equal(sw_transfer_parse(parsed, text, len, "rules"), SW_OK);
    sw_transfer_counts(parsed, &n[0][0], &n[0][1], &n[0][2]);
    sw_transfer_counts(added, &n[1][0], &n[1][1], &n[1][2]);
    for (k = 0; k < 3; k++)
        assert_int_equal(n[0][k], n[1][k]);
    /* every point's value (where a step is decided), and between them */
    for (i = 0; i <= 41 * 16; i++) {
        const double v = -1.0 + i / 16.0;
        double a[4], b[4];
        sw_transfer_eval(parsed, v, a);
        sw_transfer_eval(added, v, b);
        for (k = 0; k < 4; k++)
            if (a[k] != b[k])
                fail_msg("value %g, channel %d: parsed %.17g, added one by one %.17g", v, k,
                         a[k], b[k]);
        if (sw_transfer_gradient_factor(parsed, v / 4.0) !=
            sw_transfer_gradient_factor(added, v / 4.0))
            fail_msg("gradient magnitude %g differs", v / 4.0);
    }
    /* and each curve's points themselves, order included */
    for (k = 0; k < 3; k++) {
        const tf_curve *c = k == 0   ? &parsed->opacity
                            : k == 1 ? &parsed->color
                                     : &parsed->gradient;
        const tf_curve *d = k == 0   ? &added->opacity
                            : k == 1 ? &added->color
                                     : &added->gradient;
        assert_int_equal(c->count, d->count);
        assert_memory_equal(c->points, d->points, c->count * sizeof(*c->points));
    }
    sw_transfer_destroy(parsed);
    sw_transfer_destroy(added);
    free(text);
}

/* Seconds of this thread's processor time to parse text, the least of a
   few runs, so that other work on the machine counts as little as it can;
   a run over give_up seconds ends the runs. */
static double parse_seconds(sw_context *ctx, const char *text, size_t len, double give_up)
{
    double best = 0.0;
    int run;
    for (run = 0; run < 3; run++) {
        struct timespec t0, t1;
        sw_transfer *tf;
        double s;
        assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0);
        assert_int_equal(sw_transfer_parse(tf, text, len, "rules"), SW_OK);
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t1);
        sw_transfer_destroy(tf);
        s = (double)(t1.tv_sec - t0.tv_sec) + (double)(t1.tv_nsec - t0.tv_nsec) * 1e-9;
        if (run == 0 || s < best)
            best = s;
        if (s > give_up)
            break;
    }
    return best;
}

/* Rules listed in descending order parse about as fast as the same rules
   ascending: no rule's placement costs a move of those already read. */
static void test_parse_time_does_not_depend_on_order(void **state)
{
    enum { RULES = 200000 };
    /* a sort's log n over a parse that is linear, with room for noise */
    const double max_ratio = 4.0;
    sw_context *ctx = *state;
    size_t cap = (size_t)RULES * 32, len[2] = {0, 0}, i;
    char *text[2] = {malloc(cap), malloc(cap)};
    double up, down;

    assert_non_null(text[0]);
    assert_non_null(text[1]);
    for (i = 0; i < RULES; i++) {
        len[0] += (size_t)snprintf(text[0] + len[0], cap - len[0], "opacity %zu 0.5\n", i);
        len[1] += (size_t)snprintf(text[1] + len[1], cap - len[1], "opacity %zu 0.5\n",
                                   RULES - 1 - i);
    }
    assert_true(len[0] < cap && len[1] < cap);
    up = parse_seconds(ctx, text[0], len[0], 1e9);
    down = parse_seconds(ctx, text[1], len[1], max_ratio * up);
    if (down > max_ratio * up)
        fail_msg("%d descending rules took %.3f s, %.1f times the %.3f s of ascending ones "
                 "(at most %.1f)",
                 RULES, down, down / up, up, max_ratio);
    free(text[0]);
    free(text[1]);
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
        cmocka_unit_test_setup_teardown(test_parse_matches_one_by_one, setup, teardown),
        cmocka_unit_test_setup_teardown(test_parse_time_does_not_depend_on_order, setup,
                                        teardown),
    };
    return cmocka_run_group_tests_name("transfer", tests, NULL, NULL);
}
