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
    static char bin[4096], out[4096];
    char *argv[5], *so = NULL, *se = NULL;
    int status;

    (void)state;
    assert_non_null(dir);
    snprintf(bin, sizeof(bin), "%s", tu_build_path("bench"));
    snprintf(out, sizeof(out), "%s", dir);
    argv[0] = bin;
    argv[1] = (char *)"--smoke";
    argv[2] = (char *)"--out";
    argv[3] = out;
    argv[4] = NULL;
    status = tu_run(argv, &so, &se);
    assert_non_null(so);
    assert_non_null(se);
    if (status != 0 || strstr(so, "bench: smoke ok") == NULL)
        fail_msg("bench --smoke: status %d\nstdout:\n%s\nstderr:\n%s", status, so, se);
    assert_non_null(strstr(so, "1 vs 2 threads"));
    /* both renderers' pictures were written */
    assert_true(tu_exists(tu_path(dir, "brainsmall_volpack_az000.png")));
    assert_true(tu_exists(tu_path(dir, "brainsmall_shearwarp_az000.png")));
    free(so);
    free(se);
    tu_rmtree(dir);
}

static void test_usage(void **state)
{
    static char bin[4096];
    char *argv[3], *so = NULL, *se = NULL;

    (void)state;
    snprintf(bin, sizeof(bin), "%s", tu_build_path("bench"));
    argv[0] = bin;
    argv[1] = (char *)"--no-such-option";
    argv[2] = NULL;
    assert_int_equal(tu_run(argv, &so, &se), 64);
    assert_non_null(strstr(se, "Usage: bench"));
    free(so);
    free(se);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_smoke),
        cmocka_unit_test(test_usage),
    };
    return cmocka_run_group_tests_name("bench_smoke", tests, NULL, NULL);
}
