/*
 * test_memory_limit.c - a volume whose render needs more memory than the
 * caller allows is refused before anything of its size is allocated, with
 * both numbers in the message; the CLI takes the limit from --max-memory
 * (here forced small, never by exhausting the machine) and says what
 * overrides it.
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
#include "shearwarp.h"
#include "testutil.h"

#define SIDE 64u
#define SAMPLES ((uint64_t)SIDE * SIDE * SIDE) /* uint8: 262144 bytes */
#define NEEDED (SAMPLES + SAMPLES / 8)         /* and a bit a voxel   */

/* The largest single allocation the context was asked for. */
typedef struct biggest {
    size_t largest;
} biggest;

static void *biggest_alloc(void *user, size_t size)
{
    biggest *b = user;
    if (size > b->largest)
        b->largest = size;
    return malloc(size ? size : 1);
}

static void biggest_release(void *user, void *ptr)
{
    (void)user;
    free(ptr);
}

static const char *volume_file(const char *dir)
{
    static char path[1024];
    uint8_t *v = malloc(SAMPLES);
    size_t i;
    assert_non_null(v);
    for (i = 0; i < SAMPLES; i++)
        v[i] = (uint8_t)(i * 7);
    snprintf(path, sizeof(path), "%s", tu_path(dir, "vol_64x64x64_uint8.raw"));
    assert_int_equal(tu_write_file(path, v, SAMPLES), 0);
    free(v);
    return path;
}

static void test_library_refuses_before_allocating(void **state)
{
    const char *dir = *state;
    char path[1024], want[256];
    biggest b = {0};
    sw_allocator a = {biggest_alloc, biggest_release, &b};
    sw_open_options oo;
    sw_context *c;
    sw_volume *vol = NULL;

    snprintf(path, sizeof(path), "%s", volume_file(dir));
    assert_int_equal(sw_context_create(&a, &c), SW_OK);
    sw_open_options_init(&oo);
    assert_int_equal(oo.max_memory, 0); /* no limit unless the caller sets one */

    oo.max_memory = NEEDED - 1;
    assert_int_equal(sw_volume_open(c, path, &oo, &vol, NULL), SW_ERR_LIMIT);
    assert_null(vol);
    snprintf(want, sizeof(want), "needs at least %llu bytes", (unsigned long long)NEEDED);
    assert_non_null(strstr(sw_context_error(c), want));
    snprintf(want, sizeof(want), "limit of %llu bytes", (unsigned long long)(NEEDED - 1));
    assert_non_null(strstr(sw_context_error(c), want));
    /* refused before the samples were allocated */
    assert_true(b.largest < SAMPLES);

    oo.max_memory = NEEDED;
    assert_int_equal(sw_volume_open(c, path, &oo, &vol, NULL), SW_OK);
    assert_true(b.largest >= SAMPLES);
    sw_volume_destroy(vol);
    sw_context_destroy(c);
}

static void test_cli_limit(void **state)
{
    const char *dir = *state;
    char path[1024], out[1024], want[256];
    cli_result r;

    snprintf(path, sizeof(path), "%s", volume_file(dir));
    snprintf(out, sizeof(out), "%s", tu_path(dir, "x.png"));

    r = cli_run(path, "--max-memory", "256K", "-o", out, NULL);
    snprintf(want, sizeof(want), "needs at least %llu bytes", (unsigned long long)NEEDED);
    cli_assert_error(&r, 65, want);
    assert_non_null(strstr(r.err, "above the limit of 262144 bytes"));
    assert_non_null(strstr(r.err, "--max-memory SIZE or --max-memory none overrides it"));
    cli_done(&r);
    r = cli_run("info", path, "--max-memory", "256K", NULL);
    cli_assert_error(&r, 65, want);
    cli_done(&r);
    assert_false(tu_exists(out));

    /* enough, no limit, and the machine's own (a small volume fits) */
    r = cli_run("--quiet", path, "--max-memory", "1M", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    r = cli_run("--quiet", path, "--max-memory", "none", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    r = cli_run("--quiet", path, "-o", out, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);

    r = cli_run(path, "--max-memory", "12Q", "-o", out, NULL);
    cli_assert_error(&r, 64, "--max-memory '12Q'");
    cli_done(&r);
    r = cli_run(path, "--max-memory", "0", "-o", out, NULL);
    cli_assert_error(&r, 64, "--max-memory '0'");
    cli_done(&r);
    r = cli_run(path, "--max-memory", "99999999999999999999", "-o", out, NULL);
    cli_assert_error(&r, 64, "--max-memory");
    cli_done(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_library_refuses_before_allocating, cli_setup,
                                        cli_teardown),
        cmocka_unit_test_setup_teardown(test_cli_limit, cli_setup, cli_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
