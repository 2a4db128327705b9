/*
 * test_cli_escape.c - what the programs print from files reaches the
 * terminal escaped: a transfer-function token, a header's data-file name,
 * a label's name, an output name holding ESC sequences (retitle the
 * window, clear the screen) or a bell are shown as \xHH, never sent raw;
 * and rulerdump's JSON is JSON (numbers as numbers, null where a value
 * is not finite, names as escaped strings).
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_run.h"
#include "testutil.h"

/* No byte a terminal acts on but the line ends. */
static void assert_no_controls(const char *what, const char *s)
{
    const unsigned char *p;
    for (p = (const unsigned char *)s; *p; p++)
        if ((*p < 0x20 && *p != '\n') || *p == 0x7f)
            fail_msg("%s holds the control byte 0x%02x:\n%s", what, *p, s);
}

static void test_shearwarp_messages(void **state)
{
    const char *dir = *state;
    static const char tf[] = "opacity 0 0\nbogus\033]0;pwned\007 1\n";
    static const char nhdr[] = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\n"
                               "encoding: raw\ndata file: d\033[2J.raw\n";
    char tf_path[1024], nhdr_path[1024], data[1024], out[1024];
    cli_result r;

    snprintf(tf_path, sizeof(tf_path), "%s", tu_path(dir, "evil.tf"));
    snprintf(nhdr_path, sizeof(nhdr_path), "%s", tu_path(dir, "evil.nhdr"));
    snprintf(out, sizeof(out), "%s", tu_path(dir, "x.png"));
    assert_int_equal(tu_write_file(tf_path, tf, sizeof(tf) - 1), 0);
    assert_int_equal(tu_write_file(nhdr_path, nhdr, sizeof(nhdr) - 1), 0);

    /* a transfer-function token */
    r = cli_run("--demo", "--size", "8x8", "--tf", tf_path, "-o", out, NULL);
    cli_assert_error(&r, 65, "unknown rule 'bogus\\x1b]0;pwned\\x07'");
    assert_no_controls("stderr", r.err);
    cli_done(&r);

    /* a data-file name, missing and then present */
    r = cli_run(nhdr_path, "-o", out, NULL);
    cli_assert_error(&r, 66, "d\\x1b[2J.raw: cannot open");
    assert_no_controls("stderr", r.err);
    cli_done(&r);
    snprintf(data, sizeof(data), "%s", tu_path(dir, "d\033[2J.raw"));
    assert_int_equal(tu_write_file(data, "\0\0\0\0\0\0\0\1", 8), 0);
    r = cli_run("info", nhdr_path, NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "data file: d\\x1b[2J.raw\n"));
    assert_no_controls("info", r.out);
    cli_done(&r);

    /* a name from the command line, and a C1 control in its UTF-8 form */
    r = cli_run("--demo", "-o",
                "a\033[2J\xc2\x9b"
                "b.pnx",
                NULL);
    cli_assert_error(&r, 64, "a\\x1b[2J\\xc2\\x9bb.pnx");
    assert_no_controls("stderr", r.err);
    cli_done(&r);
    /* UTF-8 text is left as it is */
    r = cli_run("--demo", "-o", "caf\xc3\xa9.pnx", NULL);
    cli_assert_error(&r, 64, "caf\xc3\xa9.pnx");
    cli_done(&r);
}

static char *rulerdump(const char *table, const char *fmt)
{
    static char bin[4096];
    char *argv[7], *out = NULL, *err = NULL;
    snprintf(bin, sizeof(bin), "%s", tu_build_path("rulerdump"));
    argv[0] = bin;
    argv[1] = (char *)"--labels";
    argv[2] = (char *)table;
    argv[3] = (char *)"--range";
    argv[4] = (char *)"0:2";
    argv[5] = (char *)fmt;
    argv[6] = NULL;
    if (fmt == NULL)
        argv[5] = NULL;
    if (tu_run(argv, &out, &err) != 0)
        fail_msg("rulerdump %s: %s", fmt ? fmt : "", err);
    free(err);
    return out;
}

static void test_rulerdump(void **state)
{
    const char *dir = *state;
    static const char table[] = "1 a\033]0;pwned\007 255 0 0 255\n2 q\"x,y 0 255 0 128\n";
    char path[1024], *out;

    snprintf(path, sizeof(path), "%s", tu_path(dir, "evil.txt"));
    assert_int_equal(tu_write_file(path, table, sizeof(table) - 1), 0);

    out = rulerdump(path, "--json");
    assert_no_controls("--json", out);
    /* the summary's numbers are numbers, its word a string */
    assert_non_null(strstr(out, "{\"summary\":{\"method\":\"practical\",\"step_type\":32,"));
    assert_null(strstr(out, "\"base\":\""));
    assert_null(strstr(out, "\"length\":\""));
    /* the step of opacity 1 is infinite: null, not -1 */
    assert_non_null(strstr(out, "\"step_exact\":null"));
    assert_null(strstr(out, "\"step_exact\":-1"));
    assert_non_null(strstr(out, "\"name\":\"1:a\\u001b]0;pwned\\u0007\""));
    assert_non_null(strstr(out, "\"name\":\"2:q\\\"x,y\""));
    assert_non_null(strstr(out, "\"ruler\":[[0,1],[1,"));
    free(out);

    out = rulerdump(path, "--csv");
    assert_no_controls("--csv", out);
    assert_non_null(strstr(out, "material,0,1:a\\x1b]0;pwned\\x07,1,"));
    assert_non_null(strstr(out, "material,1,\"2:q\"\"x,y\","));
    free(out);

    out = rulerdump(path, NULL);
    assert_no_controls("the table", out);
    assert_non_null(strstr(out, "1:a\\x1b]0;pwned\\x07"));
    free(out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_shearwarp_messages, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_rulerdump, cli_setup, cli_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
