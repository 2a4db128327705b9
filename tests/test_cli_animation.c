/*
 * test_cli_animation.c - the shearwarp program's animations, run as a
 * user would: interrupted turntables leave only whole frames, frame
 * ranges give the same bytes as the whole sequence, progress and the
 * ffmpeg hint, per-frame statistics.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli_run.h"
#include "testutil.h"

/* A signal at moments spread over a turntable: the process ends by it (or
   has finished), and leaves only whole frames, never a temporary: the
   CLI holds the signal off while a file is written, and the library's
   threads never take it. With --stats, whose temporary is open the whole
   time, the signal's handler removes that one and ends the process by
   the same signal. */
static void terminate_runs(const char *dir, const char *stats)
{
    static const int signals[] = {SIGTERM, SIGTERM, SIGHUP, SIGTERM, SIGINT, SIGTERM};
    int run;
    for (run = 0; run < 6; run++) {
        const int sig = stats != NULL ? signals[run] : SIGTERM;
        char sub[1024], pat[1100], name[1200];
        struct timespec delay = {0, 30000000L + 40000000L * run}; /* 30..230 ms */
        DIR *d;
        struct dirent *e;
        int status;
        pid_t pid;
        snprintf(sub, sizeof(sub), "%s/%srun%d", dir, stats != NULL ? "stats" : "", run);
        assert_int_equal(mkdir(sub, 0755), 0);
        snprintf(pat, sizeof(pat), "%s/f_%%02d.png", sub);
        pid = fork();
        assert_true(pid >= 0);
        if (pid == 0) {
            static char bin[4096], json[1200];
            char *argv[] = {bin,       "--demo", "--size", "256x256", "--turntable", "40",
                            "--quiet", "-o",     pat,      "--stats", json,          NULL};
            snprintf(bin, sizeof(bin), "%s", tu_build_path("shearwarp"));
            snprintf(json, sizeof(json), "%s/%s", sub, stats != NULL ? stats : "");
            if (stats == NULL)
                argv[9] = NULL;
            execv(bin, argv);
            _exit(127);
        }
        nanosleep(&delay, NULL);
        kill(pid, sig);
        assert_int_equal(waitpid(pid, &status, 0), pid);
        assert_true((WIFSIGNALED(status) && WTERMSIG(status) == sig) ||
                    (WIFEXITED(status) && WEXITSTATUS(status) == 0));
        d = opendir(sub);
        assert_non_null(d);
        while ((e = readdir(d)) != NULL) {
            unsigned k;
            char tail;
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
                continue;
            if (stats != NULL && strcmp(e->d_name, stats) == 0 && WIFEXITED(status))
                continue; /* a run that finished */
            if (sscanf(e->d_name, "f_%2u.pn%c", &k, &tail) != 2 || tail != 'g' ||
                strlen(e->d_name) != 8)
                fail_msg("run %d left %s", run, e->d_name);
            snprintf(name, sizeof(name), "%s/%s", sub, e->d_name);
            cli_check_png_size(name, 256, 256);
        }
        closedir(d);
    }
}

static void test_terminated_leaves_no_temporary(void **state)
{
    terminate_runs(*state, NULL);
}

static void test_terminated_leaves_no_stats_temporary(void **state)
{
    terminate_runs(*state, "stats.json");
}

/* Frames split into ranges are the same files, byte for byte, as the whole
   sequence: each frame's view depends on its number alone, and the
   metadata leaves --frame-range out. */
static void test_frame_range(void **state)
{
    static const char *pieces[] = {"0:1", "2:2", "3:"};
    const char *dir = *state;
    char pat[1024], whole[6][1024], name[1024];
    size_t i;
    cli_result r;

    snprintf(pat, sizeof(pat), "%s", tu_path(dir, "t_%02d.png"));
    r = cli_run("--demo", "--size", "24x20", "--turntable", "6", "--axis", "x", "-o", pat,
                "--quiet", NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    for (i = 0; i < 6; i++) {
        char from[1024];
        snprintf(from, sizeof(from), "%s/t_%02u.png", dir, (unsigned)i);
        snprintf(whole[i], sizeof(whole[i]), "%s/whole_%u", dir, (unsigned)i);
        assert_int_equal(rename(from, whole[i]), 0);
    }
    for (i = 0; i < sizeof(pieces) / sizeof(pieces[0]); i++) {
        r = cli_run("--demo", "--size", "24x20", "--turntable", "6", "--axis", "x", "-o", pat,
                    "--frame-range", pieces[i], "--threads", i == 1 ? "1" : "3", NULL);
        assert_int_equal(r.status, 0);
        cli_done(&r);
    }
    assert_int_equal(tu_count_entries(dir), 12);
    for (i = 0; i < 6; i++) {
        size_t la, lb;
        char *a, *b;
        snprintf(name, sizeof(name), "%s/t_%02u.png", dir, (unsigned)i);
        a = cli_read_bytes(whole[i], &la);
        b = cli_read_bytes(name, &lb);
        if (la != lb || memcmp(a, b, la) != 0)
            fail_msg("frame %u differs between the whole and the pieces", (unsigned)i);
        free(a);
        free(b);
    }
    /* and the axis matters: frame 1 about y is another picture */
    r = cli_run("--demo", "--size", "24x20", "--turntable", "6", "-o", pat, "--frame-range",
                "1:1", NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    {
        size_t la, lb;
        char *a = cli_read_bytes(whole[1], &la), *b;
        snprintf(name, sizeof(name), "%s/t_01.png", dir);
        b = cli_read_bytes(name, &lb);
        assert_true(la != lb || memcmp(a, b, la) != 0);
        free(a);
        free(b);
    }
}

static void test_animation_messages(void **state)
{
    const char *dir = *state;
    char pat[1024];
    const char *line;
    int lines = 0;
    cli_result r;

    /* not a terminal: no progress line, but the ffmpeg command, and a
       warning for the odd width */
    snprintf(pat, sizeof(pat), "%s", tu_path(dir, "v_%03d.png"));
    r = cli_run("--demo", "--size", "25x20", "--turntable", "3", "-o", pat, NULL);
    assert_int_equal(r.status, 0);
    assert_null(strchr(r.err, '\r'));
    assert_non_null(strstr(r.err, "ffmpeg -framerate 24 -start_number 0 -i "));
    assert_non_null(strstr(r.err, "v_%03d.png -frames:v 3 "));
    assert_non_null(strstr(r.err, "pad=ceil(iw/2)*2:ceil(ih/2)*2"));
    assert_non_null(strstr(r.err, "/v.mp4\n"));
    assert_non_null(strstr(r.err, "warning: the size 25x20 is odd"));
    cli_done(&r);

    /* --quiet: nothing at all; per-frame stats as JSON lines */
    r = cli_run("--demo", "--size", "26x20", "--turntable", "3", "--frame-range", "1:", "-o",
                pat, "--quiet", "--stats", "-", "--stats-per-frame", NULL);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    for (line = r.out; *line; line = strchr(line, '\n') + 1) {
        char want[32];
        snprintf(want, sizeof(want), "{\"frame\":%d,\"file\":", lines + 1);
        if (strncmp(line, want, strlen(want)) != 0 || strchr(line, '\n') == NULL)
            fail_msg("stats line %d: %s", lines, line);
        assert_non_null(strstr(line, "\"render_ms\":"));
        lines++;
    }
    assert_int_equal(lines, 2);
    cli_done(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_terminated_leaves_no_temporary, cli_setup,
                                        cli_teardown),
        cmocka_unit_test_setup_teardown(test_terminated_leaves_no_stats_temporary, cli_setup,
                                        cli_teardown),
        cmocka_unit_test_setup_teardown(test_frame_range, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_animation_messages, cli_setup, cli_teardown),
    };
    return cmocka_run_group_tests_name("cli_animation", tests, NULL, NULL);
}
