/*
 * test_data_path_race.c - a header's data file is checked where it really
 * is twice: by name before opening (realpath), and as opened, from its
 * descriptor. The second check is what a symbolic link swapped between
 * the two steps meets; here the first is skipped, calling the loader
 * directly as sw_volume_open does after it, so the swap needs no timing.
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "shearwarp.h"
#include "testutil.h"
#include "volume.h"

static void test_opened_file_checked(void **state)
{
    const char *dir = tu_tmpdir();
    char inside[PATH_MAX], outside[PATH_MAX], real_inside[PATH_MAX];
    char secret[PATH_MAX + 16], own[PATH_MAX + 16], link[PATH_MAX + 16];
    sw_volume_desc d;
    volume_source src;
    sw_context *ctx;
    sw_volume *v = NULL;
    (void)state;

    snprintf(inside, sizeof(inside), "%s/data", dir);
    snprintf(outside, sizeof(outside), "%s/outside", dir);
    assert_int_equal(mkdir(inside, 0755), 0);
    assert_int_equal(mkdir(outside, 0755), 0);
    assert_non_null(realpath(inside, real_inside));
    snprintf(secret, sizeof(secret), "%s/secret.raw", outside);
    snprintf(own, sizeof(own), "%s/own.raw", inside);
    snprintf(link, sizeof(link), "%s/link.raw", inside);
    assert_int_equal(tu_write_file(secret, "SECRET!!", 8), 0);
    assert_int_equal(tu_write_file(own, "12345678", 8), 0);

    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = d.dims[2] = 2;
    memset(&src, 0, sizeof(src));
    src.hint = "the header's sizes and type";
    src.inside = real_inside;

    /* the link leads out: as if swapped after the name was checked */
    assert_int_equal(symlink(secret, link), 0);
    assert_int_equal(volume_load_source(ctx, link, &d, &src, &v), SW_ERR_FORMAT);
    assert_null(v);
    assert_non_null(strstr(sw_context_error(ctx), "the file opened is really"));
    assert_non_null(strstr(sw_context_error(ctx), "secret.raw"));
    assert_non_null(strstr(sw_context_error(ctx), "--allow-any-data-path"));

    /* a link that stays inside, and a plain file, are read */
    assert_int_equal(unlink(link), 0);
    assert_int_equal(symlink("own.raw", link), 0);
    assert_int_equal(volume_load_source(ctx, link, &d, &src, &v), SW_OK);
    sw_volume_destroy(v);
    v = NULL;
    assert_int_equal(volume_load_source(ctx, own, &d, &src, &v), SW_OK);
    sw_volume_destroy(v);
    v = NULL;

    /* without the folder to keep to, anything is read (allow_any_data_path) */
    src.inside = NULL;
    assert_int_equal(unlink(link), 0);
    assert_int_equal(symlink(secret, link), 0);
    assert_int_equal(volume_load_source(ctx, link, &d, &src, &v), SW_OK);
    sw_volume_destroy(v);

    sw_context_destroy(ctx);
    tu_rmtree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_opened_file_checked),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
