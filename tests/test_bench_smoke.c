/*
 * test_bench_smoke.c - bench --smoke, run as make test would: VolPack and
 * shearwarp both draw brainsmall, the pictures agree (PSNR floor inside
 * the program), nothing crashes. A correctness check, not a timing: the
 * times it prints are not looked at.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static void test_smoke(void **state)
{
    const char *dir = tu_tmpdir();
    char *so;

    (void)state;
    assert_non_null(dir);
    so = tu_run_smoke("bench", dir);
    assert_non_null(strstr(so, "1 vs 2 threads"));
    /* both renderers' pictures were written */
    assert_true(tu_exists(tu_path(dir, "brainsmall_volpack_az000.png")));
    assert_true(tu_exists(tu_path(dir, "brainsmall_shearwarp_az000.png")));
    free(so);
    tu_rmtree(dir);
}

static void test_usage(void **state)
{
    (void)state;
    tu_check_usage_error("bench");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_smoke),
        cmocka_unit_test(test_usage),
    };
    return cmocka_run_group_tests_name("bench_smoke", tests, NULL, NULL);
}
