/*
 * cli_run.c - see cli_run.h.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_run.h"
#include "testutil.h"

cli_result cli_run(const char *first, ...)
{
    char *argv[32];
    const char *a;
    cli_result r;
    va_list ap;
    int n = 0;
    static char bin[4096];

    snprintf(bin, sizeof(bin), "%s", tu_build_path("shearwarp"));
    argv[n++] = bin;
    va_start(ap, first);
    for (a = first; a != NULL && n < 31; a = va_arg(ap, const char *))
        argv[n++] = (char *)a;
    va_end(ap);
    argv[n] = NULL;
    r.status = tu_run(argv, &r.out, &r.err);
    assert_non_null(r.out);
    assert_non_null(r.err);
    return r;
}

void cli_done(cli_result *r)
{
    free(r->out);
    free(r->err);
}

void cli_assert_error(const cli_result *r, int status, const char *want)
{
    if (r->status != status || strncmp(r->err, "shearwarp: ", 11) != 0 ||
        strstr(r->err, want) == NULL || strchr(r->err, '\n') != strrchr(r->err, '\n'))
        fail_msg("status %d (want %d), stderr \"%s\" (want \"%s\")", r->status, status, r->err,
                 want);
}

int cli_setup(void **state)
{
    *state = (void *)tu_tmpdir();
    return 0;
}

int cli_teardown(void **state)
{
    tu_rmtree(*state);
    return 0;
}

uint8_t *cli_png_pixels(const char *path, size_t *n)
{
    png_image img;
    uint8_t *px;
    memset(&img, 0, sizeof(img));
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path))
        fail_msg("%s: %s", path, img.message);
    img.format = PNG_FORMAT_RGBA;
    *n = PNG_IMAGE_SIZE(img);
    px = malloc(*n);
    assert_non_null(px);
    if (!png_image_finish_read(&img, NULL, px, 0, NULL))
        fail_msg("%s: %s", path, img.message);
    return px;
}

int cli_same_pixels(const char *a, const char *b)
{
    size_t na, nb;
    uint8_t *pa = cli_png_pixels(a, &na), *pb = cli_png_pixels(b, &nb);
    int same;
    assert_int_equal(na, nb);
    same = memcmp(pa, pb, na) == 0;
    free(pa);
    free(pb);
    return same;
}

void cli_check_png_size(const char *path, uint32_t w, uint32_t h)
{
    png_image img;
    memset(&img, 0, sizeof(img));
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path))
        fail_msg("%s is not a PNG: %s", path, img.message);
    assert_int_equal(img.width, w);
    assert_int_equal(img.height, h);
    png_image_free(&img);
}

char *cli_read_bytes(const char *path, size_t *len)
{
    char *b = tu_read_file(path, len);
    if (b == NULL)
        fail_msg("cannot read %s", path);
    return b;
}

int cli_contains(const char *data, size_t len, const char *want)
{
    size_t n = strlen(want), i;
    for (i = 0; i + n <= len; i++)
        if (memcmp(data + i, want, n) == 0)
            return 1;
    return 0;
}
