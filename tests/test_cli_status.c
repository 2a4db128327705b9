/*
 * test_cli_status.c - the exit statuses shearwarp documents (sysexits(3),
 * docs/cli.md) for inputs that are the wrong kind of file or use what
 * this build does not read: each case names the file in one line and
 * leaves no image behind.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "cli_run.h"
#include "testutil.h"

/* A 4x4x4 uint8 label volume (ids 0, 1, 2) as a raw file in dir. */
static const char *label_volume(const char *dir)
{
    static char path[1024];
    uint8_t v[64];
    size_t i;
    for (i = 0; i < sizeof(v); i++)
        v[i] = (uint8_t)(i % 3);
    snprintf(path, sizeof(path), "%s", tu_path(dir, "labels.raw"));
    assert_int_equal(tu_write_file(path, v, sizeof(v)), 0);
    return path;
}

static void test_wrong_kinds_of_file(void **state)
{
    const char *dir = *state;
    char vol[1024], empty[1024], comments[1024], out[1024];
    cli_result r;

    snprintf(vol, sizeof(vol), "%s", label_volume(dir));
    snprintf(empty, sizeof(empty), "%s", tu_path(dir, "empty.txt"));
    snprintf(comments, sizeof(comments), "%s", tu_path(dir, "comments.txt"));
    snprintf(out, sizeof(out), "%s", tu_path(dir, "x.png"));
    assert_int_equal(tu_write_file(empty, "", 0), 0);
    assert_int_equal(tu_write_file(comments, "# none yet\n\n", 12), 0);

    /* a folder as the transfer function: it cannot be opened (66), not a
       read failing part way (74) */
    r = cli_run("--demo", "--size", "16x16", "--tf", dir, "-o", out, NULL);
    cli_assert_error(&r, 66, "is a directory");
    assert_non_null(strstr(r.err, dir));
    cli_done(&r);

    /* a folder and an endless device as the label table */
    r = cli_run("--dims", "4x4x4", vol, "--labels", dir, "-o", out, NULL);
    cli_assert_error(&r, 66, "is a directory");
    cli_done(&r);
    r = cli_run("--dims", "4x4x4", vol, "--labels", "/dev/zero", "-o", out, NULL);
    cli_assert_error(&r, 66, "/dev/zero: cannot open: not a regular file");
    cli_done(&r);

    /* a table without labels would draw nothing without a word */
    r = cli_run("--dims", "4x4x4", vol, "--labels", empty, "-o", out, NULL);
    cli_assert_error(&r, 65, "holds no labels");
    assert_non_null(strstr(r.err, "empty.txt"));
    cli_done(&r);
    r = cli_run("--dims", "4x4x4", vol, "--labels", comments, "-o", out, NULL);
    cli_assert_error(&r, 65, "comments.txt: the label table holds no labels");
    cli_done(&r);
    assert_false(tu_exists(out));

    /* one label is enough */
    assert_int_equal(tu_write_file(comments, "1 a 255 0 0 255\n", 16), 0);
    r = cli_run("--quiet", "--dims", "4x4x4", vol, "--labels", comments, "-o", out, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    assert_true(tu_exists(out));
}

static void test_unsupported_feature(void **state)
{
    const char *dir = *state;
    static const char bzip2[] = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\n"
                                "encoding: bzip2\ndata file: x.raw.bz2\n";
    char nhdr[1024], out[1024];
    cli_result r;

    snprintf(nhdr, sizeof(nhdr), "%s", tu_path(dir, "b.nhdr"));
    snprintf(out, sizeof(out), "%s", tu_path(dir, "x.png"));
    assert_int_equal(tu_write_file(nhdr, bzip2, sizeof(bzip2) - 1), 0);
    /* a valid file using what this build does not read: 69, not 70 */
    r = cli_run(nhdr, "-o", out, NULL);
    cli_assert_error(&r, 69, "bzip2");
    cli_done(&r);
    r = cli_run("info", nhdr, NULL);
    cli_assert_error(&r, 69, "encoding: not supported");
    cli_done(&r);
    assert_false(tu_exists(out));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_wrong_kinds_of_file, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_unsupported_feature, cli_setup, cli_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
