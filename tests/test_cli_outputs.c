/*
 * test_cli_outputs.c - the shearwarp program's outputs, run as a user
 * would: frame name patterns, PNG and EXR with their metadata, standard
 * output, outputs that cannot be made (nothing left behind), devices and
 * FIFOs written in place.
 */
#define _XOPEN_SOURCE 700 /* mknod, S_IFCHR: device nodes in the scratch folder */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_run.h"
#include "testutil.h"

static void test_frame_patterns(void **state)
{
    static const char *bad[] = {"f_%s.png",  "f_%d_%d.png", "f.png",
                                "f_%ld.png", "f_%.3d.png",  "f_%n.png",
                                "f_%%.png",  "f_%x.png",    "f_%"};
    const char *dir = *state;
    char out[1024];
    cli_result r;
    size_t i;

    for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
        snprintf(out, sizeof(out), "%s", tu_path(dir, bad[i]));
        r = cli_run("--demo", "--size", "16x16", "--frames", "2", "-o", out, NULL);
        if (r.status != 64 || strstr(r.err, "pattern") == NULL)
            fail_msg("pattern %s: status %d, stderr %s", bad[i], r.status, r.err);
        cli_done(&r);
    }
    assert_int_equal(tu_count_entries(dir), 0);

    /* flags, width and %% are fine */
    snprintf(out, sizeof(out), "%s", tu_path(dir, "100%%_%-3i.png"));
    r = cli_run("--demo", "--size", "16x16", "--frames", "2", "-o", out, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    assert_true(tu_exists(tu_path(dir, "100%_0  .png")));
    assert_true(tu_exists(tu_path(dir, "100%_1  .png")));
}

static void test_outputs(void **state)
{
    const char *dir = *state;
    char exr[1024], png[1024];
    char *b;
    size_t len;
    cli_result r;

    /* EXR by the extension, with depth and the metadata in its header */
    snprintf(exr, sizeof(exr), "%s", tu_path(dir, "d.EXR"));
    r = cli_run("--demo", "--size", "32x24", "--depth", "--depth-threshold", "0.3", "-o", exr,
                NULL);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    cli_done(&r);
    b = cli_read_bytes(exr, &len);
    assert_true(len > 4 && memcmp(b, "\x76\x2f\x31\x01", 4) == 0);
    assert_true(cli_contains(b, len, "software"));
    assert_true(cli_contains(b, len, "shearwarp 0.1.0"));
    assert_true(cli_contains(b, len, "commandLine"));
    assert_true(cli_contains(b, len, "--depth-threshold 0.3"));
    free(b);

    /* PNG: 8-bit RGB by default, 16-bit, straight alpha (IHDR bytes 24, 25) */
    snprintf(png, sizeof(png), "%s", tu_path(dir, "p.png"));
    r = cli_run("--demo", "--size", "32x24", "-o", png, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    b = cli_read_bytes(png, &len);
    assert_true(len > 26 && b[24] == 8 && b[25] == 2);
    assert_true(cli_contains(b, len, "sRGB"));
    assert_true(cli_contains(b, len, "Command line"));
    free(b);
    r = cli_run("--demo", "--size", "32x24", "--bit-depth", "16", "--background", "transparent",
                "-o", png, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    b = cli_read_bytes(png, &len);
    assert_true(len > 26 && b[24] == 16 && b[25] == 6);
    assert_false(cli_contains(b, len, "sRGB"));
    free(b);
    cli_check_png_size(png, 32, 24);

    /* -o - writes the PNG to standard output and nothing else */
    r = cli_run("--demo", "--size", "32x24", "-o", "-", NULL);
    assert_int_equal(r.status, 0);
    assert_memory_equal(r.out, "\x89PNG\r\n\x1a\n", 8);
    assert_string_equal(r.err, "");
    cli_done(&r);
    assert_int_equal(tu_count_entries(dir), 2);
}

static void test_output_errors(void **state)
{
    const char *dir = *state;
    char png[1024], exr[1024], plain[1024], under[2048], pat[2048];
    cli_result r;

    snprintf(png, sizeof(png), "%s", tu_path(dir, "o.png"));
    snprintf(exr, sizeof(exr), "%s", tu_path(dir, "o.exr"));
    r = cli_run("--demo", "-o", tu_path(dir, "o.tif"), NULL);
    cli_assert_error(&r, 64, ".png, .exr, .jpg, .mp4 or .webm");
    cli_done(&r);
    r = cli_run("--demo", "--depth", "-o", png, NULL);
    cli_assert_error(&r, 64, "--depth");
    cli_done(&r);
    r = cli_run("--demo", "--bit-depth", "16", "-o", exr, NULL);
    cli_assert_error(&r, 64, "--bit-depth");
    cli_done(&r);
    r = cli_run("--demo", "--bit-depth", "12", "-o", png, NULL);
    cli_assert_error(&r, 64, "--bit-depth");
    cli_done(&r);
    r = cli_run("--demo", "--depth-threshold", "0.5", "-o", exr, NULL);
    cli_assert_error(&r, 64, "--depth-threshold");
    cli_done(&r);
    r = cli_run("--demo", "--depth", "--depth-threshold", "1", "-o", exr, NULL);
    cli_assert_error(&r, 64, "--depth-threshold");
    cli_done(&r);
    r = cli_run("--demo", "--axis", "w", "-o", png, NULL);
    cli_assert_error(&r, 64, "--axis");
    cli_done(&r);
    snprintf(pat, sizeof(pat), "%s", tu_path(dir, "f_%d.png"));
    r = cli_run("--demo", "--turntable", "4", "--frames", "4", "-o", pat, NULL);
    cli_assert_error(&r, 64, "--turntable");
    cli_done(&r);
    r = cli_run("--demo", "--turntable", "4", "--frame-range", "2:4", "-o", pat, NULL);
    cli_assert_error(&r, 64, "0..3");
    cli_done(&r);
    r = cli_run("--demo", "--turntable", "4", "--frame-range", "3:2", "-o", pat, NULL);
    cli_assert_error(&r, 64, "--frame-range");
    cli_done(&r);
    r = cli_run("--demo", "--turntable", "4", "--frame-range", ":", "-o", pat, NULL);
    cli_assert_error(&r, 64, "--frame-range");
    cli_done(&r);
    r = cli_run("--demo", "-o", "-", "--stats", "-", NULL);
    cli_assert_error(&r, 64, "standard output");
    cli_done(&r);
    assert_int_equal(tu_count_entries(dir), 0);

    /* outputs that cannot be created: 73, and nothing left anywhere
       (as root chmod would not stop the write: a missing folder, and a
       path under a regular file) */
    snprintf(plain, sizeof(plain), "%s", tu_path(dir, "plain"));
    assert_int_equal(tu_write_file(plain, "x", 1), 0);
    snprintf(under, sizeof(under), "%s/o.exr", plain);
    r = cli_run("--demo", "--size", "16x16", "--depth", "-o", under, NULL);
    cli_assert_error(&r, 73, "o.exr");
    cli_done(&r);
    snprintf(under, sizeof(under), "%s/f_%%d.png", plain);
    r = cli_run("--demo", "--size", "16x16", "--turntable", "3", "-o", under, NULL);
    cli_assert_error(&r, 73, "f_0.png");
    cli_done(&r);
    r = cli_run("--demo", "--size", "16x16", "-o", tu_path(dir, "none/o.png"), NULL);
    cli_assert_error(&r, 73, "none/o.png");
    cli_done(&r);
    assert_int_equal(tu_count_entries(dir), 1); /* plain */

    /* a turntable whose third frame cannot be made, while the fourth is
       rendering as the third is written: 73 naming it, the frames before
       it whole, none after, no temporary and no statistics left */
    {
        char sub[1024], stats[1024], blocked[1100];
        snprintf(sub, sizeof(sub), "%s", tu_path(dir, "turn"));
        assert_int_equal(mkdir(sub, 0755), 0);
        snprintf(blocked, sizeof(blocked), "%s/t_2.png", sub);
        assert_int_equal(mkdir(blocked, 0755), 0); /* a folder where it goes */
        snprintf(pat, sizeof(pat), "%s/t_%%d.png", sub);
        snprintf(stats, sizeof(stats), "%s", tu_path(dir, "turn.json"));
        r = cli_run("--demo", "--size", "24x16", "--turntable", "5", "-o", pat, "--stats",
                    stats, "--stats-per-frame", "--quiet", NULL);
        cli_assert_error(&r, 73, "t_2.png");
        cli_done(&r);
        snprintf(blocked, sizeof(blocked), "%s/t_0.png", sub);
        cli_check_png_size(blocked, 24, 16);
        snprintf(blocked, sizeof(blocked), "%s/t_1.png", sub);
        cli_check_png_size(blocked, 24, 16);
        assert_int_equal(tu_count_entries(sub), 3); /* t_0, t_1, the folder t_2 */
        assert_false(tu_exists(stats));
    }
}

/* A name of NAME_MAX (255) bytes, the longest a folder can hold, is
   written: the temporary beside it cuts the name short to take its
   suffix rather than fail with "File name too long". */
static void test_longest_names(void **state)
{
    static const char *tails[] = {".png", ".exr", ".json"};
    const char *dir = *state;
    char names[3][1024];
    size_t i;
    cli_result r;

    for (i = 0; i < 3; i++) {
        const size_t tail = strlen(tails[i]);
        char base[256];
        memset(base, 'n', 255 - tail);
        /* a two-byte character across the place the cut falls */
        memcpy(base + 247, "\xc3\xa9", 2);
        memcpy(base + 255 - tail, tails[i], tail + 1);
        assert_int_equal(strlen(base), 255);
        snprintf(names[i], sizeof(names[i]), "%s", tu_path(dir, base));
    }
    r = cli_run("--demo", "--size", "24x16", "-o", names[0], "--stats", names[2], NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    r = cli_run("--demo", "--size", "24x16", "--depth", "-o", names[1], NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    cli_check_png_size(names[0], 24, 16);
    assert_true(tu_exists(names[1]));
    {
        size_t len;
        char *b = cli_read_bytes(names[2], &len);
        assert_true(len > 0 && b[0] == '{');
        free(b);
    }
    assert_int_equal(tu_count_entries(dir), 3);
}

/* Run shearwarp on a demo of size with -o out and its standard output on
   /dev/full; returns its exit status, and its standard error in err. */
static int run_on_full(const char *dir, const char *size, const char *out, char err[4096])
{
    char errpath[1024];
    char *text;
    size_t len;
    int status;
    pid_t pid;

    snprintf(errpath, sizeof(errpath), "%s", tu_path(dir, "stderr.txt"));
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        static char bin[4096];
        char *argv[] = {bin,       "--demo", "--size",    (char *)size,
                        "--quiet", "-o",     (char *)out, NULL};
        int fo = open("/dev/full", O_WRONLY),
            fe = open(errpath, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fo < 0 || fe < 0 || dup2(fo, 1) < 0 || dup2(fe, 2) < 0)
            _exit(126);
        snprintf(bin, sizeof(bin), "%s", tu_build_path("shearwarp"));
        alarm(60); /* a writer that hangs fails rather than stalls the suite */
        execv(bin, argv);
        _exit(127);
    }
    assert_int_equal(waitpid(pid, &status, 0), pid);
    text = cli_read_bytes(errpath, &len);
    snprintf(err, 4096, "%.*s", (int)len, text);
    free(text);
    unlink(errpath);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/* A full disk (/dev/full, reached through links named as images, written
   in place as a device is): 74, and one line that gives the reason once,
   for PNG (a small image the final flush meets, a large one libpng's
   writes meet), EXR and standard output. */
static void test_full_disk(void **state)
{
    static const char *outs[] = {"full.png", "full.png", "full.exr", "-", "-"};
    static const char *sizes[] = {"16x16", "512x512", "64x64", "16x16", "512x512"};
    const char *dir = *state;
    size_t i;

    if (access("/dev/full", W_OK) != 0)
        skip();
    assert_int_equal(symlink("/dev/full", tu_path(dir, "full.png")), 0);
    assert_int_equal(symlink("/dev/full", tu_path(dir, "full.exr")), 0);
    for (i = 0; i < sizeof(outs) / sizeof(outs[0]); i++) {
        char out[1024], err[4096], want[1100];
        const int to_stdout = strcmp(outs[i], "-") == 0;
        int status;
        snprintf(out, sizeof(out), "%s", to_stdout ? "-" : tu_path(dir, outs[i]));
        status = run_on_full(dir, sizes[i], out, err);
        snprintf(want, sizeof(want), "shearwarp: %s: write failed: No space left on device\n",
                 to_stdout ? "standard output" : out);
        if (status != 74 || strcmp(err, want) != 0)
            fail_msg("-o %s at %s: status %d, stderr \"%s\"", outs[i], sizes[i], status, err);
    }
    assert_int_equal(tu_count_entries(dir), 2);
}

/* Outputs named by a device node or a FIFO are written as they are,
   never replaced by a file: renamed over, a /dev/null would become a
   plain file and break every program that writes there. The nodes are
   made in the scratch folder (a character device with /dev/null's
   numbers), never the real one. */
static int is_char_device(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 && S_ISCHR(sb.st_mode);
}

static void test_device_and_fifo_outputs(void **state)
{
    const char *dir = *state;
    char null_png[1024], null_json[1024], fifo[1024], png[1024];
    cli_result r;
    pid_t reader;
    int status;

    snprintf(null_png, sizeof(null_png), "%s", tu_path(dir, "null.png"));
    snprintf(null_json, sizeof(null_json), "%s", tu_path(dir, "null.json"));
    if (mknod(null_png, S_IFCHR | 0666, makedev(1, 3)) != 0 ||
        mknod(null_json, S_IFCHR | 0666, makedev(1, 3)) != 0)
        skip(); /* not root: no device nodes, and no harm possible either */

    r = cli_run("--demo", "--size", "24x16", "-o", null_png, "--stats", null_json, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    r = cli_run("--demo", "--size", "24x16", "--depth", "-o", tu_path(dir, "d.exr"), "--stats",
                null_json, "--stats-per-frame", NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    assert_true(is_char_device(null_png));
    assert_true(is_char_device(null_json));
    assert_int_equal(tu_count_entries(dir), 3); /* the two nodes and d.exr */

    /* a FIFO gets the statistics through it, whole */
    snprintf(fifo, sizeof(fifo), "%s", tu_path(dir, "stats.fifo"));
    snprintf(png, sizeof(png), "%s", tu_path(dir, "o.png"));
    assert_int_equal(mkfifo(fifo, 0600), 0);
    reader = fork();
    assert_true(reader >= 0);
    if (reader == 0) {
        char buf[8192];
        size_t n = 0;
        ssize_t got;
        FILE *f = fopen(fifo, "r");
        if (f == NULL)
            _exit(2);
        while ((got = (ssize_t)fread(buf + n, 1, sizeof(buf) - 1 - n, f)) > 0)
            n += (size_t)got;
        buf[n] = '\0';
        _exit(n > 0 && buf[0] == '{' && strstr(buf, "\"render_ms\"") != NULL ? 0 : 3);
    }
    r = cli_run("--demo", "--size", "24x16", "-o", png, "--stats", fifo, NULL);
    assert_int_equal(r.status, 0);
    cli_done(&r);
    assert_int_equal(waitpid(reader, &status, 0), reader);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    {
        struct stat sb;
        assert_int_equal(stat(fifo, &sb), 0);
        assert_true(S_ISFIFO(sb.st_mode));
    }
    cli_check_png_size(png, 24, 16);
    assert_int_equal(tu_count_entries(dir), 5);

    /* a folder is refused by name, before anything is rendered */
    r = cli_run("--demo", "--size", "24x16", "-o", png, "--stats", dir, NULL);
    cli_assert_error(&r, 73, "Is a directory");
    cli_done(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_frame_patterns, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_outputs, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_output_errors, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_longest_names, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_full_disk, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_device_and_fifo_outputs, cli_setup, cli_teardown),
    };
    return cmocka_run_group_tests_name("cli_outputs", tests, NULL, NULL);
}
