/*
 * test_special_files.c - names that are not what they seem: a FIFO where a
 * volume, a data file or a label table should be is refused at once (an
 * open that waited for a writer would hang the reader), while a transfer
 * function still reads from a pipe; a symbolic link that leads a header's
 * data file out of the header's folder is refused unless any data path is
 * allowed, and one that stays inside is followed.
 *
 * Every open of a FIFO runs in a child process under alarm(), so that a
 * regression fails the test instead of hanging the suite.
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "testutil.h"
#include "volfiles.h"

/* Long enough for a loaded machine to open a small file, short enough
   that a hang is noticed. */
#define HANG_SECONDS 5

static int setup(void **state)
{
    *state = (void *)tu_tmpdir();
    return 0;
}

static int teardown(void **state)
{
    tu_rmtree(*state);
    return 0;
}

static void make_fifo(const char *dir, const char *name)
{
    if (mkfifo(tu_path(dir, name), 0600) != 0)
        fail_msg("mkfifo %s: %s", tu_path(dir, name), strerror(errno));
}

static void make_link(const char *dir, const char *name, const char *target)
{
    if (symlink(target, tu_path(dir, name)) != 0)
        fail_msg("symlink %s: %s", tu_path(dir, name), strerror(errno));
}

static void make_dir(const char *dir, const char *name)
{
    if (mkdir(tu_path(dir, name), 0700) != 0)
        fail_msg("mkdir %s: %s", tu_path(dir, name), strerror(errno));
}

enum what { OPEN_VOLUME, OPEN_RAW, LOAD_LABELS, LOAD_TF };

/* What a child's call returned: its status and the context's message. */
typedef struct outcome {
    sw_status status;
    char error[1024];
} outcome;

static sw_status call(enum what w, const char *path, char *error, size_t size)
{
    sw_context *ctx;
    sw_status st;
    if (sw_context_create(NULL, &ctx) != SW_OK)
        return SW_ERR_NOMEM;
    if (w == OPEN_VOLUME || w == OPEN_RAW) {
        sw_open_options o;
        sw_volume *v = NULL;
        sw_open_options_init(&o);
        if (w == OPEN_RAW) {
            o.raw.dims[0] = VF_NX;
            o.raw.dims[1] = VF_NY;
            o.raw.dims[2] = VF_NZ;
            o.raw.type = SW_UINT8;
        }
        st = sw_volume_open(ctx, path, &o, &v, NULL);
        sw_volume_destroy(v);
    } else if (w == LOAD_LABELS) {
        sw_labels *l = NULL;
        st = sw_labels_load(ctx, path, &l);
        sw_labels_destroy(l);
    } else {
        sw_transfer *tf = NULL;
        st = sw_transfer_create(ctx, &tf);
        if (st == SW_OK)
            st = sw_transfer_load(tf, path);
        sw_transfer_destroy(tf);
    }
    snprintf(error, size, "%s", sw_context_error(ctx));
    sw_context_destroy(ctx);
    return st;
}

/* Run the call in a child killed after HANG_SECONDS; a child that is
   killed fails the test. */
static outcome run_guarded(enum what w, const char *path)
{
    outcome r;
    int fds[2], status;
    pid_t pid;
    size_t got = 0;
    ssize_t n;

    memset(&r, 0, sizeof(r));
    assert_int_equal(pipe(fds), 0);
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        outcome c;
        close(fds[0]);
        alarm(HANG_SECONDS);
        memset(&c, 0, sizeof(c));
        c.status = call(w, path, c.error, sizeof(c.error));
        if (write(fds[1], &c, sizeof(c)) != (ssize_t)sizeof(c))
            _exit(2);
        _exit(0);
    }
    close(fds[1]);
    while (got < sizeof(r) && (n = read(fds[0], (char *)&r + got, sizeof(r) - got)) > 0)
        got += (size_t)n;
    close(fds[0]);
    assert_int_equal(waitpid(pid, &status, 0), pid);
    if (WIFSIGNALED(status))
        fail_msg("%s: the reader was killed by signal %d (hung for %d s?)", path,
                 WTERMSIG(status), HANG_SECONDS);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    assert_int_equal(got, sizeof(r));
    r.error[sizeof(r.error) - 1] = '\0';
    return r;
}

static void check_refused_fifo(enum what w, const char *path, const char *fifo)
{
    outcome r = run_guarded(w, path);
    if (r.status != SW_ERR_OPEN || strstr(r.error, "not a regular file") == NULL ||
        strstr(r.error, fifo) == NULL)
        fail_msg("%s: want SW_ERR_OPEN, \"not a regular file\" and %s; got %d, \"%s\"", path,
                 fifo, (int)r.status, r.error);
}

/* ---- FIFOs -------------------------------------------------------------- */

static void test_fifo_input_is_refused(void **state)
{
    const char *dir = *state;
    static const char *const names[] = {"in.nrrd",   "in.nhdr", "in.mha", "in.nii",
                                        "in.nii.gz", "in.hdr",  "in"};
    char path[PATH_MAX];
    size_t i;
    for (i = 0; i < sizeof(names) / sizeof(names[0]); i++) {
        make_fifo(dir, names[i]);
        snprintf(path, sizeof(path), "%s", tu_path(dir, names[i]));
        check_refused_fifo(OPEN_VOLUME, path, path);
    }
    /* raw, described by the options */
    make_fifo(dir, "in.raw");
    snprintf(path, sizeof(path), "%s", tu_path(dir, "in.raw"));
    check_refused_fifo(OPEN_RAW, path, path);
}

static void test_fifo_data_file_is_refused(void **state)
{
    const char *dir = *state;
    uint8_t head[352];
    const float off = 0.0f;
    char path[PATH_MAX], fifo[PATH_MAX];

    make_fifo(dir, "samples.raw");
    snprintf(fifo, sizeof(fifo), "%s", tu_path(dir, "samples.raw"));
    vf_write_parts(dir, "d.nhdr",
                   "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 3 2\n"
                   "encoding: raw\ndata file: samples.raw\n",
                   NULL, 0);
    snprintf(path, sizeof(path), "%s", tu_path(dir, "d.nhdr"));
    check_refused_fifo(OPEN_VOLUME, path, fifo);

    vf_write_parts(dir, "d.mhd",
                   "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\n"
                   "ElementType = MET_UCHAR\nElementDataFile = samples.raw\n",
                   NULL, 0);
    snprintf(path, sizeof(path), "%s", tu_path(dir, "d.mhd"));
    check_refused_fifo(OPEN_VOLUME, path, fifo);

    /* the .img of a .hdr/.img pair */
    vf_nifti_header(head, vf_nifti_code[SW_UINT8], 8, SW_LITTLE_ENDIAN, 0, 0);
    memcpy(head + 344, "ni1\0", 4);
    vf_put_swapped(head + 108, &off, sizeof(off), SW_LITTLE_ENDIAN);
    vf_write_parts(dir, "pair.hdr", "", head, sizeof(head));
    make_fifo(dir, "pair.img");
    snprintf(path, sizeof(path), "%s", tu_path(dir, "pair.hdr"));
    snprintf(fifo, sizeof(fifo), "%s", tu_path(dir, "pair.img"));
    check_refused_fifo(OPEN_VOLUME, path, fifo);
}

static void test_fifo_label_table_is_refused(void **state)
{
    const char *dir = *state;
    char path[PATH_MAX];
    make_fifo(dir, "labels.txt");
    snprintf(path, sizeof(path), "%s", tu_path(dir, "labels.txt"));
    check_refused_fifo(LOAD_LABELS, path, path);
}

/* A transfer function is read to its end, not by its size: one written
   into a pipe by another program loads. */
static void test_transfer_function_reads_from_a_fifo(void **state)
{
    static const char text[] = "opacity 0 0\nopacity 100 1\ncolor 0 1 1 1\n";
    const char *dir = *state;
    char path[PATH_MAX];
    pid_t writer;
    outcome r;
    int status;

    make_fifo(dir, "tf.fifo");
    snprintf(path, sizeof(path), "%s", tu_path(dir, "tf.fifo"));
    writer = fork();
    assert_true(writer >= 0);
    if (writer == 0) {
        int fd;
        alarm(HANG_SECONDS);
        fd = open(path, O_WRONLY);
        if (fd < 0 || write(fd, text, sizeof(text) - 1) != (ssize_t)(sizeof(text) - 1))
            _exit(1);
        close(fd);
        _exit(0);
    }
    r = run_guarded(LOAD_TF, path);
    assert_int_equal(waitpid(writer, &status, 0), writer);
    if (r.status != SW_OK)
        fail_msg("%s: %s", path, r.error);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

/* ---- symbolic links ------------------------------------------------------ */

/* dir/outside/secret.raw, reached from dir/sub/ by a link. */
static void write_outside(const char *dir)
{
    uint8_t data[VF_NV];
    memset(data, 9, sizeof(data));
    make_dir(dir, "sub");
    make_dir(dir, "outside");
    vf_write_parts(dir, "outside/secret.raw", "", data, sizeof(data));
    vf_write_parts(dir, "outside/secret.img", "", data, sizeof(data));
}

static void real(const char *dir, const char *name, char out[PATH_MAX])
{
    if (realpath(tu_path(dir, name), out) == NULL)
        fail_msg("realpath %s: %s", tu_path(dir, name), strerror(errno));
}

/* header (under dir) is refused by default with a message naming the
   data file's real path and the header's real folder, and opens when any
   data path is allowed. */
static void check_escape(const char *dir, const char *header, const char *target)
{
    char path[PATH_MAX], real_target[PATH_MAX], real_sub[PATH_MAX];
    sw_context *ctx;
    sw_volume *v = NULL;
    sw_open_options o;
    sw_volume_desc d;

    real(dir, target, real_target);
    real(dir, "sub", real_sub);
    snprintf(path, sizeof(path), "%s", tu_path(dir, header));
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    assert_int_equal(sw_volume_open(ctx, path, NULL, &v, NULL), SW_ERR_FORMAT);
    assert_null(v);
    if (strstr(sw_context_error(ctx), real_target) == NULL ||
        strstr(sw_context_error(ctx), real_sub) == NULL ||
        strstr(sw_context_error(ctx), path) == NULL ||
        strstr(sw_context_error(ctx), "--allow-any-data-path") == NULL)
        fail_msg("%s: want %s, %s and the option named in \"%s\"", path, real_target, real_sub,
                 sw_context_error(ctx));
    sw_open_options_init(&o);
    o.allow_any_data_path = 1;
    if (sw_volume_open(ctx, path, &o, &v, NULL) != SW_OK)
        fail_msg("%s with any data path allowed: %s", path, sw_context_error(ctx));
    sw_volume_get_desc(v, &d);
    assert_int_equal(d.dims[0], VF_NX);
    sw_volume_destroy(v);
    sw_context_destroy(ctx);
}

static void test_link_out_of_the_folder_is_refused(void **state)
{
    const char *dir = *state;
    uint8_t head[352];
    const float off = 0.0f;

    write_outside(dir);
    make_link(dir, "sub/link.raw", "../outside/secret.raw");
    vf_write_parts(dir, "sub/h.nhdr",
                   "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 3 2\n"
                   "encoding: raw\ndata file: link.raw\n",
                   NULL, 0);
    check_escape(dir, "sub/h.nhdr", "outside/secret.raw");
    vf_write_parts(dir, "sub/h.mhd",
                   "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\n"
                   "ElementType = MET_UCHAR\nElementDataFile = link.raw\n",
                   NULL, 0);
    check_escape(dir, "sub/h.mhd", "outside/secret.raw");

    /* a .hdr/.img pair whose .img is the link */
    vf_nifti_header(head, vf_nifti_code[SW_UINT8], 8, SW_LITTLE_ENDIAN, 0, 0);
    memcpy(head + 344, "ni1\0", 4);
    vf_put_swapped(head + 108, &off, sizeof(off), SW_LITTLE_ENDIAN);
    vf_write_parts(dir, "sub/p.hdr", "", head, sizeof(head));
    make_link(dir, "sub/p.img", "../outside/secret.img");
    check_escape(dir, "sub/p.hdr", "outside/secret.img");

    /* a folder in the name that is itself a link out */
    make_link(dir, "sub/away", "../outside");
    vf_write_parts(dir, "sub/f.nhdr",
                   "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 3 2\n"
                   "encoding: raw\ndata file: away/secret.raw\n",
                   NULL, 0);
    check_escape(dir, "sub/f.nhdr", "outside/secret.raw");
}

static void test_link_inside_the_folder_is_followed(void **state)
{
    const char *dir = *state;
    uint8_t data[VF_NV];
    sw_context *ctx;
    sw_volume *v = NULL;

    memset(data, 5, sizeof(data));
    make_dir(dir, "sub");
    make_dir(dir, "sub/inner");
    vf_write_parts(dir, "sub/inner/data.raw", "", data, sizeof(data));
    /* one link down, and one whose spelling climbs but lands inside */
    make_link(dir, "sub/down.raw", "inner/data.raw");
    make_link(dir, "sub/round.raw", "../sub/inner/data.raw");
    /* a header whose folder is itself reached through a link */
    make_link(dir, "alias", "sub");
    vf_write_parts(dir, "sub/down.nhdr",
                   "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 3 2\n"
                   "encoding: raw\ndata file: down.raw\n",
                   NULL, 0);
    vf_write_parts(dir, "sub/round.mhd",
                   "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\n"
                   "ElementType = MET_UCHAR\nElementDataFile = round.raw\n",
                   NULL, 0);
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    if (sw_volume_open(ctx, tu_path(dir, "sub/down.nhdr"), NULL, &v, NULL) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    sw_volume_destroy(v);
    if (sw_volume_open(ctx, tu_path(dir, "sub/round.mhd"), NULL, &v, NULL) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    sw_volume_destroy(v);
    if (sw_volume_open(ctx, tu_path(dir, "alias/down.nhdr"), NULL, &v, NULL) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    sw_volume_destroy(v);
    sw_context_destroy(ctx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_fifo_input_is_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_fifo_data_file_is_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_fifo_label_table_is_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_transfer_function_reads_from_a_fifo, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_link_out_of_the_folder_is_refused, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_link_inside_the_folder_is_followed, setup,
                                        teardown),
    };
    return cmocka_run_group_tests_name("special_files", tests, NULL, NULL);
}
