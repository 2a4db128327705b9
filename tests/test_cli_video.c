/*
 * test_cli_video.c - -o NAME.mp4 and NAME.webm through ffmpeg, run as a
 * user would: the video holds every frame and the picture; without ffmpeg
 * the error names its package; an ffmpeg that fails or dies mid-stream is
 * reported with its own words and leaves nothing behind. Also JPEG frames
 * and the output options' checks. The real ffmpeg comes from
 * scripts/install-deps.sh (make test); the failing ones are scripts.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli_run.h"
#include "testutil.h"

static int have(const char *exe)
{
    return access(exe, X_OK) == 0;
}

/* A stand-in "ffmpeg" in its own folder dir/sub, put first on the PATH; the old
   PATH goes to saved (free it with restore_path). */
static char *fake_ffmpeg(const char *dir, const char *sub, const char *body)
{
    char script[4096], path[8192], *saved = strdup(getenv("PATH") ? getenv("PATH") : "");
    FILE *f;
    snprintf(script, sizeof(script), "%s/%s", dir, sub);
    assert_int_equal(mkdir(script, 0755), 0);
    snprintf(path, sizeof(path), "%s:%s", script, saved);
    strcat(script, "/ffmpeg");
    f = fopen(script, "w");
    assert_non_null(f);
    fprintf(f, "#!/bin/sh\n%s\n", body);
    fclose(f);
    assert_int_equal(chmod(script, 0755), 0);
    setenv("PATH", path, 1);
    return saved;
}

static void restore_path(char *saved)
{
    setenv("PATH", saved, 1);
    free(saved);
}

/* ffprobe's count of decoded frames and the size, "W,H,N". */
static void probe(const char *video, char *out, size_t size)
{
    char *argv[] = {"/usr/bin/ffprobe",
                    "-v",
                    "error",
                    "-count_frames",
                    "-select_streams",
                    "v:0",
                    "-show_entries",
                    "stream=width,height,nb_read_frames",
                    "-of",
                    "csv=p=0",
                    (char *)video,
                    NULL};
    char *o = NULL, *e = NULL;
    assert_int_equal(tu_run(argv, &o, &e), 0);
    snprintf(out, size, "%s", o);
    out[strcspn(out, "\r\n")] = '\0';
    free(o);
    free(e);
}

static void test_mp4_and_webm(void **state)
{
    const char *dir = *state;
    char mp4[1024], webm[1024], png[1024], got[128];
    char *argv[12], *o = NULL, *e = NULL;
    uint8_t *a, *b;
    size_t na, nb, i;
    double diff = 0;
    cli_result r;

    if (!have("/usr/bin/ffmpeg") || !have("/usr/bin/ffprobe"))
        skip(); /* scripts/install-deps.sh installs Debian's ffmpeg */
    snprintf(mp4, sizeof(mp4), "%s", tu_path(dir, "turn.mp4"));
    snprintf(webm, sizeof(webm), "%s", tu_path(dir, "turn.webm"));
    r = cli_run("--demo", "--quiet", "--size", "64x48", "--turntable", "5", "-o", mp4, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    probe(mp4, got, sizeof(got));
    assert_string_equal(got, "64,48,5");
    r = cli_run("--demo", "--quiet", "--size", "63x47", "--frames", "3", "-o", webm, NULL);
    if (r.status != 0)
        fail_msg("webm: %s", r.err);
    cli_done(&r);
    probe(webm, got, sizeof(got));
    assert_string_equal(got, "64,48,3");        /* odd sides padded for 4:2:0 */
    assert_int_equal(tu_count_entries(dir), 2); /* no temporaries */

    /* frame 0 of the video is the PNG's picture, within H.264's loss */
    snprintf(png, sizeof(png), "%s", tu_path(dir, "f0.png"));
    r = cli_run("--demo", "--quiet", "--size", "64x48", "-o", png, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    argv[0] = "/usr/bin/ffmpeg";
    argv[1] = "-v";
    argv[2] = "error";
    argv[3] = "-i";
    argv[4] = mp4;
    argv[5] = "-frames:v";
    argv[6] = "1";
    argv[7] = (char *)tu_path(dir, "v0.png");
    argv[8] = NULL;
    assert_int_equal(tu_run(argv, &o, &e), 0);
    free(o);
    free(e);
    a = cli_png_pixels(png, &na);
    b = cli_png_pixels(tu_path(dir, "v0.png"), &nb);
    assert_int_equal(na, nb);
    for (i = 0; i < na; i++)
        diff += abs((int)a[i] - (int)b[i]);
    diff /= (double)na;
    if (diff > 4.0)
        fail_msg("frame 0 differs from the PNG by %.2f a sample on average", diff);
    free(a);
    free(b);
}

static void test_no_ffmpeg(void **state)
{
    const char *dir = *state;
    char *saved = strdup(getenv("PATH") ? getenv("PATH") : "");
    char out[1024];
    cli_result r;

    snprintf(out, sizeof(out), "%s", tu_path(dir, "turn.mp4"));
    setenv("PATH", dir, 1); /* a folder without ffmpeg */
    r = cli_run("--demo", "--size", "16x16", "--frames", "2", "-o", out, NULL);
    restore_path(saved);
    cli_assert_error(&r, 70, "Debian package ffmpeg");
    cli_done(&r);
    assert_int_equal(tu_count_entries(dir), 0);
}

static void test_ffmpeg_fails(void **state)
{
    const char *dir = *state;
    char out[1024];
    char *saved;
    cli_result r;

    snprintf(out, sizeof(out), "%s", tu_path(dir, "out/turn.mp4"));
    assert_int_equal(mkdir(tu_path(dir, "out"), 0755), 0);
    /* refuses at once, with a reason */
    saved = fake_ffmpeg(dir, "bin1", "echo 'Unknown encoder libx264' >&2; exit 3");
    r = cli_run("--demo", "--size", "16x16", "--frames", "4", "-o", out, NULL);
    restore_path(saved);
    assert_int_equal(r.status, 70);
    assert_non_null(strstr(r.err, "ffmpeg: Unknown encoder libx264"));
    assert_non_null(strstr(r.err, "turn.mp4"));
    cli_done(&r);
    assert_int_equal(tu_count_entries(tu_path(dir, "out")), 0);

    /* reads two frames' worth, then dies: the pipe breaks mid-run */
    saved = fake_ffmpeg(dir, "bin2",
                        "head -c 2000 >/dev/null; echo 'Conversion failed!' >&2; exit 1");
    r = cli_run("--demo", "--size", "32x32", "--frames", "40", "-o", out, NULL);
    restore_path(saved);
    assert_int_equal(r.status, 70);
    assert_non_null(strstr(r.err, "Conversion failed!"));
    cli_done(&r);
    assert_int_equal(tu_count_entries(tu_path(dir, "out")), 0);
}

/* A signal at moments spread over a video's run (with a stats file, whose
   handler the video's goes on to): the process ends by it or has
   finished, and leaves the whole video or nothing, never a temporary. */
static void test_signal_leaves_nothing(void **state)
{
    static const int signals[] = {SIGTERM, SIGINT, SIGHUP, SIGTERM};
    const char *dir = *state;
    int run;
    if (!have("/usr/bin/ffmpeg"))
        skip();
    for (run = 0; run < 4; run++) {
        struct timespec delay = {0, 40000000L + 60000000L * run}; /* 40..220 ms */
        char sub[1024], out[1100], json[1100];
        int status, n;
        pid_t pid;
        snprintf(sub, sizeof(sub), "%s/run%d", dir, run);
        assert_int_equal(mkdir(sub, 0755), 0);
        snprintf(out, sizeof(out), "%s/t.mp4", sub);
        snprintf(json, sizeof(json), "%s/s.json", sub);
        pid = fork();
        assert_true(pid >= 0);
        if (pid == 0) {
            static char bin[4096];
            char *argv[] = {bin,       "--demo", "--size", "256x256", "--turntable", "60",
                            "--quiet", "-o",     out,      "--stats", json,          NULL};
            snprintf(bin, sizeof(bin), "%s", tu_build_path("shearwarp"));
            execv(bin, argv);
            _exit(127);
        }
        nanosleep(&delay, NULL);
        kill(pid, signals[run]);
        assert_int_equal(waitpid(pid, &status, 0), pid);
        n = tu_count_entries(sub);
        if (WIFEXITED(status)) {
            assert_int_equal(WEXITSTATUS(status), 0);
            assert_int_equal(n, 2); /* the video and the stats */
        } else {
            assert_true(WIFSIGNALED(status) && WTERMSIG(status) == signals[run]);
            if (n != 0)
                fail_msg("run %d, killed: %d files left in %s", run, n, sub);
        }
    }
}

static void test_jpeg_and_checks(void **state)
{
    const char *dir = *state;
    char out[1024], *bytes;
    size_t len;
    cli_result r;

    snprintf(out, sizeof(out), "%s", tu_path(dir, "f_%02d.jpg"));
    r = cli_run("--demo", "--quiet", "--size", "40x30", "--frames", "2", "--jpeg-quality", "75",
                "-o", out, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    bytes = cli_read_bytes(tu_path(dir, "f_01.jpg"), &len);
    assert_true(len > 4 && (uint8_t)bytes[0] == 0xFF && (uint8_t)bytes[1] == 0xD8);
    assert_true(cli_contains(bytes, len, "Command line: "));
    assert_true(cli_contains(bytes, len, "--jpeg-quality 75"));
    free(bytes);
    assert_int_equal(tu_count_entries(dir), 2);

    /* the wall time of the frames and their writes, beside the render's */
    r = cli_run("--demo", "--quiet", "--size", "40x30", "--frames", "2", "-o", out, "--stats",
                tu_path(dir, "s.json"), NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    bytes = cli_read_bytes(tu_path(dir, "s.json"), &len);
    {
        const char *w = strstr(bytes, "\"frames_wall_ms\":");
        double wall = w != NULL ? atof(w + strlen("\"frames_wall_ms\":")) : -1;
        assert_non_null(w);
        assert_true(wall > 0);
    }
    free(bytes);
    unlink(tu_path(dir, "s.json"));

    r = cli_run("--demo", "--png-compression", "fast", "-o", tu_path(dir, "a.jpg"), NULL);
    cli_assert_error(&r, 64, "--png-compression is for PNG");
    cli_done(&r);
    r = cli_run("--demo", "--jpeg-quality", "80", "-o", tu_path(dir, "a.png"), NULL);
    cli_assert_error(&r, 64, "--jpeg-quality is for JPEG");
    cli_done(&r);
    r = cli_run("--demo", "--jpeg-quality", "101", "-o", tu_path(dir, "a.jpg"), NULL);
    cli_assert_error(&r, 64, "from 1 to 100");
    cli_done(&r);
    r = cli_run("--demo", "--png-compression", "tiny", "-o", tu_path(dir, "a.png"), NULL);
    cli_assert_error(&r, 64, "expected fast, default or small");
    cli_done(&r);
    r = cli_run("--demo", "--background", "transparent", "-o", tu_path(dir, "a.mp4"), NULL);
    cli_assert_error(&r, 64, "no alpha");
    cli_done(&r);
    r = cli_run("--demo", "-o", tu_path(dir, "a.gif"), NULL);
    cli_assert_error(&r, 64, ".mp4 or .webm");
    cli_done(&r);
    assert_int_equal(tu_count_entries(dir), 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_mp4_and_webm, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_no_ffmpeg, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_ffmpeg_fails, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_signal_leaves_nothing, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_jpeg_and_checks, cli_setup, cli_teardown),
    };
    return cmocka_run_group_tests_name("cli_video", tests, NULL, NULL);
}
