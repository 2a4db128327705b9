/*
 * test_quality_smoke.c - quality --smoke, run as make test would: every
 * mode, VolPack and the reference draw the small scenes, and every number
 * in quality.csv is sane (PSNR finite and above a floor, SSIM in [0, 1],
 * differences within 0..255, times positive). Not a judgement of quality
 * or speed: make quality measures those.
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

/* Below this the pictures are not of the same scene (the smoke sizes
   measure well above it everywhere). */
#define PSNR_FLOOR 15.0

static void check_csv(const char *csv)
{
    const char *line = strchr(csv, '\n');
    int psnr = 0, ssim = 0, other = 0;

    assert_non_null(line);
    assert_true(strncmp(csv, "table,scene,view,renderer,metric,value\n", 39) == 0);
    for (line++; *line;) {
        const char *end = strchr(line, '\n'), *comma = line, *metric = NULL;
        char field[64];
        double v;
        int commas = 0;
        size_t n;

        assert_non_null(end);
        /* metric is the fifth field, the value the sixth */
        for (; comma < end; comma++)
            if (*comma == ',' && ++commas == 4)
                metric = comma + 1;
        assert_int_equal(commas, 5);
        n = (size_t)(strchr(metric, ',') - metric);
        assert_true(n < sizeof(field));
        memcpy(field, metric, n);
        field[n] = '\0';
        v = strtod(metric + n + 1, NULL);
        if (!isfinite(v))
            fail_msg("not finite: %.*s", (int)(end - line), line);
        if (strcmp(field, "psnr") == 0) {
            if (!(v >= PSNR_FLOOR && v <= 99.0))
                fail_msg("PSNR out of range: %.*s", (int)(end - line), line);
            psnr++;
        } else if (strcmp(field, "ssim") == 0) {
            if (!(v >= 0.0 && v <= 1.0))
                fail_msg("SSIM out of range: %.*s", (int)(end - line), line);
            ssim++;
        } else if (strcmp(field, "mean_ms") == 0) {
            if (!(v > 0.0))
                fail_msg("time not positive: %.*s", (int)(end - line), line);
            other++;
        } else {
            /* largest, mean and spread of differences, 1/255 units */
            if (!(v >= 0.0 && v <= 255.0))
                fail_msg("difference out of range: %.*s", (int)(end - line), line);
            other++;
        }
        line = end + 1;
    }
    assert_true(psnr >= 20);
    assert_true(ssim >= 8);
    assert_true(other >= 10);
}

static void test_smoke(void **state)
{
    const char *dir = tu_tmpdir();
    char *so, *csv;

    (void)state;
    assert_non_null(dir);
    so = tu_run_smoke("quality", dir);
    /* the tables are there */
    assert_non_null(strstr(so, "against the exact integral"));
    assert_non_null(strstr(so, "against the reference ray caster"));
    assert_non_null(strstr(so, "per mode: mean frame time"));
    csv = tu_read_file(tu_path(dir, "quality.csv"), NULL);
    assert_non_null(csv);
    check_csv(csv);
    free(csv);
    /* the compared pictures were written */
    assert_true(tu_exists(tu_path(dir, "ball_az045_exact.png")));
    assert_true(tu_exists(tu_path(dir, "ball_az045_volpack.png")));
    assert_true(tu_exists(tu_path(dir, "ball_az045_default.png")));
    assert_true(tu_exists(tu_path(dir, "ball_az045_reference.png")));
    assert_true(tu_exists(tu_path(dir, "brainsmall_az030_el20_reference.png")));
    assert_true(tu_exists(tu_path(dir, "brainsmall_jump45_volpack.png")));
    free(so);
    tu_rmtree(dir);
}

static void test_usage(void **state)
{
    (void)state;
    tu_check_usage_error("quality");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_smoke),
        cmocka_unit_test(test_usage),
    };
    return cmocka_run_group_tests_name("quality_smoke", tests, NULL, NULL);
}
