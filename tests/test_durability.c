/*
 * test_durability.c - an output renamed into place is durable: its
 * temporary is fsync'ed before the rename and the folder after it, for
 * PNG and EXR images and for --stats. A power loss cannot be staged in a
 * test, so the order of the calls is read from strace's log of a real
 * run; without strace (or where tracing is not allowed) the test skips.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli_run.h"
#include "testutil.h"

#define MAX_LINES 20000

typedef struct trace {
    char *line[MAX_LINES];
    int n;
} trace;

/* The log, each call on one line: strace -f splits a call that another
   thread interrupts into "<unfinished ...>" and "<... resumed>", which
   are joined again here by their process id. */
static void trace_read(const char *path, trace *t)
{
    static char pending[64][4096];
    static long pending_pid[64];
    char buf[4096];
    FILE *f = fopen(path, "r");
    int i;
    assert_non_null(f);
    t->n = 0;
    for (i = 0; i < 64; i++)
        pending_pid[i] = 0;
    while (fgets(buf, sizeof(buf), f) != NULL && t->n < MAX_LINES) {
        char *end = NULL, *cut, *resumed;
        long pid = strtol(buf, &end, 10);
        char joined[sizeof(buf) + sizeof(pending[0])];
        buf[strcspn(buf, "\n")] = '\0';
        if ((cut = strstr(buf, " <unfinished ...>")) != NULL) {
            *cut = '\0';
            for (i = 0; i < 64 && pending_pid[i] != 0; i++)
                ;
            assert_true(i < 64);
            pending_pid[i] = pid;
            snprintf(pending[i], sizeof(pending[i]), "%s", buf);
            continue;
        }
        if ((resumed = strstr(buf, " resumed>")) != NULL) {
            for (i = 0; i < 64 && pending_pid[i] != pid; i++)
                ;
            assert_true(i < 64);
            snprintf(joined, sizeof(joined), "%s%s", pending[i], resumed + 9);
            pending_pid[i] = 0;
            t->line[t->n++] = strdup(joined);
            continue;
        }
        t->line[t->n++] = strdup(buf);
    }
    fclose(f);
}

static void trace_free(trace *t)
{
    int i;
    for (i = 0; i < t->n; i++)
        free(t->line[i]);
    t->n = 0;
}

/* The first line from `from` on holding both a and b (b may be NULL);
   -1 if none. */
static int find(const trace *t, int from, const char *a, const char *b)
{
    int i;
    for (i = from < 0 ? 0 : from; i < t->n; i++)
        if (strstr(t->line[i], a) != NULL && (b == NULL || strstr(t->line[i], b) != NULL))
            return i;
    return -1;
}

/* The descriptor a call returned ("... = 3"). */
static int result_fd(const char *line)
{
    const char *eq = strrchr(line, '=');
    assert_non_null(eq);
    return atoi(eq + 1);
}

/* target (a full path in dir) was written to a temporary that was synced
   before its rename over target, and dir was synced after it. */
static void check_durable(const trace *t, const char *dir, const char *target)
{
    char tmp_open[4200], fsync_call[32], ren[4200], dir_open[4200];
    int open_at, sync_at, ren_at, dir_at, dir_sync_at;

    snprintf(tmp_open, sizeof(tmp_open), "\"%s.", target);
    open_at = find(t, 0, "openat(", tmp_open);
    if (open_at < 0)
        fail_msg("no temporary of %s was opened", target);
    snprintf(fsync_call, sizeof(fsync_call), "fsync(%d)", result_fd(t->line[open_at]));
    sync_at = find(t, open_at + 1, fsync_call, NULL);
    snprintf(ren, sizeof(ren), "rename(\"%s.", target);
    ren_at = find(t, open_at + 1, ren, NULL);
    if (ren_at < 0)
        fail_msg("%s was not renamed into place", target);
    if (sync_at < 0 || sync_at > ren_at)
        fail_msg("%s: its temporary was not synced before the rename", target);
    snprintf(dir_open, sizeof(dir_open), "\"%s\", ", dir);
    dir_at = find(t, ren_at + 1, dir_open, "O_DIRECTORY");
    if (dir_at < 0)
        fail_msg("%s: its folder was not opened after the rename", target);
    snprintf(fsync_call, sizeof(fsync_call), "fsync(%d)", result_fd(t->line[dir_at]));
    dir_sync_at = find(t, dir_at + 1, fsync_call, NULL);
    if (dir_sync_at < 0)
        fail_msg("%s: its folder was not synced after the rename", target);
}

/* Run shearwarp under strace with the given arguments after the output's
   options; skips the test when strace cannot run. */
static void traced_run(const char *dir, const char *log, char **args, int nargs)
{
    char *argv[40], *so = NULL, *se = NULL;
    static char strace[] = "/usr/bin/strace", bin[4096];
    int i, n = 0, status;

    if (access(strace, X_OK) != 0)
        skip();
    snprintf(bin, sizeof(bin), "%s", tu_build_path("shearwarp"));
    argv[n++] = strace;
    argv[n++] = (char *)"-f";
    argv[n++] = (char *)"-qq";
    argv[n++] = (char *)"-e";
    argv[n++] = (char *)"trace=openat,fsync,rename";
    argv[n++] = (char *)"-o";
    argv[n++] = (char *)log;
    argv[n++] = bin;
    for (i = 0; i < nargs; i++)
        argv[n++] = args[i];
    argv[n] = NULL;
    status = tu_run(argv, &so, &se);
    if (status != 0 && se != NULL && strstr(se, "ptrace") != NULL) {
        free(so);
        free(se);
        skip();
    }
    if (status != 0)
        fail_msg("strace shearwarp: status %d\n%s", status, se ? se : "");
    (void)dir;
    free(so);
    free(se);
}

static void test_outputs_synced(void **state)
{
    const char *dir = *state;
    char png[4096], exr[4096], jpg[4096], stats[4096], log[4096];
    char *args[] = {(char *)"--quiet", (char *)"--demo",
                    (char *)"--size",  (char *)"32x32",
                    (char *)"-o",      png,
                    (char *)"--stats", stats};
    char *args_exr[] = {(char *)"--quiet", (char *)"--demo", (char *)"--size",
                        (char *)"32x32",   (char *)"-o",     exr};
    char *args_jpg[] = {(char *)"--quiet", (char *)"--demo", (char *)"--size",
                        (char *)"32x32",   (char *)"-o",     jpg};
    trace t;

    snprintf(png, sizeof(png), "%s/a.png", dir);
    snprintf(exr, sizeof(exr), "%s/a.exr", dir);
    snprintf(jpg, sizeof(jpg), "%s/a.jpg", dir);
    snprintf(stats, sizeof(stats), "%s/stats.json", dir);
    snprintf(log, sizeof(log), "%s/strace.log", dir);

    traced_run(dir, log, args, 8);
    trace_read(log, &t);
    check_durable(&t, dir, png);
    check_durable(&t, dir, stats);
    trace_free(&t);

    traced_run(dir, log, args_exr, 6);
    trace_read(log, &t);
    check_durable(&t, dir, exr);
    trace_free(&t);

    traced_run(dir, log, args_jpg, 6);
    trace_read(log, &t);
    check_durable(&t, dir, jpg);
    trace_free(&t);
}

/* --no-fsync (sw_context_set_sync(ctx, 0)): the outputs are renamed
   into place without a sync, on the writer's thread too */
static void test_no_fsync(void **state)
{
    const char *dir = *state;
    char pat[4096], stats[4096], log[4096], frame[4096];
    char *args[] = {(char *)"--quiet",
                    (char *)"--demo",
                    (char *)"--size",
                    (char *)"32x32",
                    (char *)"--frames",
                    (char *)"3",
                    (char *)"--no-fsync",
                    (char *)"-o",
                    pat,
                    (char *)"--stats",
                    stats};
    trace t;
    int i;

    snprintf(pat, sizeof(pat), "%s/f_%%d.png", dir);
    snprintf(stats, sizeof(stats), "%s/stats.json", dir);
    snprintf(log, sizeof(log), "%s/strace.log", dir);
    traced_run(dir, log, args, 11);
    trace_read(log, &t);
    assert_int_equal(find(&t, 0, "fsync(", NULL), -1);
    assert_true(find(&t, 0, "rename(", "stats.json") >= 0);
    trace_free(&t);
    for (i = 0; i < 3; i++) {
        snprintf(frame, sizeof(frame), "%s/f_%d.png", dir, i);
        assert_true(tu_exists(frame));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_outputs_synced, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_no_fsync, cli_setup, cli_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
