/*
 * png.c - image output: 8-bit RGB or RGBA PNG through libpng.
 *
 * The file is written as PATH.XXXXXX (mkstemp, same folder, so the rename
 * cannot cross file systems) and renamed over PATH only once libpng and
 * fclose have both succeeded. A reader therefore sees the old file or the
 * complete new one, never a part; a failure removes the temporary.
 */
#include "context.h"

#include <errno.h>
#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* libpng reports errors through a callback that must not return: it keeps
   the message here and jumps back to sw_write_png's setjmp. */
typedef struct png_failure {
    char message[128];
    int saved_errno;
} png_failure;

static void png_on_error(png_structp png, png_const_charp msg)
{
    png_failure *f = png_get_error_ptr(png);
    f->saved_errno = errno;
    snprintf(f->message, sizeof(f->message), "%s", msg ? msg : "libpng error");
    png_longjmp(png, 1);
}

static void png_on_warning(png_structp png, png_const_charp msg)
{
    /* A library does not print; warnings are about ancillary chunks. */
    (void)png;
    (void)msg;
}

/* The permission bits a new file would get: mkstemp makes 0600, which is
   wrong for an image. The process umask can only be read by setting it,
   which would race with other threads, so read it from /proc and fall
   back to the common 022. */
static mode_t file_mode(void)
{
    char line[128];
    unsigned mask = 022;
    FILE *f = fopen("/proc/self/status", "r");
    if (f != NULL) {
        while (fgets(line, sizeof(line), f) != NULL)
            if (sscanf(line, "Umask: %o", &mask) == 1)
                break;
        fclose(f);
    }
    return (mode_t)(0666 & ~mask);
}

/* Everything libpng touches, kept in one function so that no local that
   changes after setjmp is needed when it returns by longjmp. */
static int png_encode(FILE *file, const uint8_t *rgba, uint32_t width,
                      uint32_t height, size_t stride, int with_alpha,
                      uint8_t *row, png_failure *fail)
{
    png_structp png;
    png_infop info;
    uint32_t y, x;

    png = png_create_write_struct(PNG_LIBPNG_VER_STRING, fail, png_on_error,
                                  png_on_warning);
    if (png == NULL) {
        snprintf(fail->message, sizeof(fail->message), "cannot start libpng");
        return 0;
    }
    info = png_create_info_struct(png);
    if (info == NULL) {
        png_destroy_write_struct(&png, NULL);
        snprintf(fail->message, sizeof(fail->message), "cannot start libpng");
        return 0;
    }
    /* png and info are set before setjmp and not changed after it. */
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return 0;
    }
    png_init_io(png, file);
    png_set_IHDR(png, info, width, height, 8,
                 with_alpha ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (y = 0; y < height; y++) {
        const uint8_t *src = rgba + (size_t)y * stride;
        if (with_alpha) {
            png_write_row(png, src);
            continue;
        }
        for (x = 0; x < width; x++) {
            row[3 * (size_t)x + 0] = src[4 * (size_t)x + 0];
            row[3 * (size_t)x + 1] = src[4 * (size_t)x + 1];
            row[3 * (size_t)x + 2] = src[4 * (size_t)x + 2];
        }
        png_write_row(png, row);
    }
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return 1;
}

sw_status sw_write_png(sw_context *ctx, const char *path, const uint8_t *rgba,
                       uint32_t width, uint32_t height, size_t stride,
                       int with_alpha)
{
    static const char suffix[] = ".XXXXXX";
    png_failure fail = {"", 0};
    size_t plen, tlen, row_bytes, min_stride;
    char *tmp;
    uint8_t *row = NULL;
    sw_status st = SW_OK;
    FILE *file;
    int fd, e;

    if (ctx == NULL)
        return SW_ERR_INVALID;
    if (path == NULL || rgba == NULL)
        return ctx_fail(ctx, SW_ERR_INVALID, "sw_write_png: NULL argument");
    if (width < 1 || height < 1 || width > SW_MAX_IMAGE || height > SW_MAX_IMAGE)
        return ctx_fail(ctx, width < 1 || height < 1 ? SW_ERR_INVALID : SW_ERR_LIMIT,
                        "%s: image size %ux%u is outside 1..%u", path,
                        (unsigned)width, (unsigned)height, SW_MAX_IMAGE);
    if (!checked_mul_size(width, 4, &min_stride) || stride < min_stride)
        return ctx_fail(ctx, SW_ERR_INVALID,
                        "%s: row stride %zu is below 4 * width (%u)", path, stride,
                        (unsigned)width);
    plen = strlen(path);
    if (!checked_add_size(plen, sizeof(suffix), &tlen))
        return ctx_fail(ctx, SW_ERR_INVALID, "%s: path too long", path);
    tmp = ctx_alloc(ctx, tlen);
    if (tmp == NULL)
        return ctx_fail_nomem(ctx, "a file name", tlen);
    memcpy(tmp, path, plen);
    memcpy(tmp + plen, suffix, sizeof(suffix));
    if (!with_alpha) {
        row_bytes = (size_t)width * 3; /* width <= SW_MAX_IMAGE */
        row = ctx_alloc(ctx, row_bytes);
        if (row == NULL) {
            ctx_free(ctx, tmp);
            return ctx_fail_nomem(ctx, "a PNG row", row_bytes);
        }
    }

    fd = mkstemp(tmp);
    if (fd < 0) {
        st = ctx_fail(ctx, SW_ERR_CREATE, "%s: cannot create: %s", path,
                      strerror(errno));
        goto out;
    }
    /* From here on the temporary exists and must be removed on failure. */
    (void)fchmod(fd, file_mode());
    file = fdopen(fd, "wb");
    if (file == NULL) {
        e = errno;
        close(fd);
        st = ctx_fail(ctx, SW_ERR_CREATE, "%s: cannot create: %s", path,
                      strerror(e));
        goto unlink;
    }
    errno = 0; /* so that a libpng failure shows only its own errno */
    if (!png_encode(file, rgba, width, height, stride, with_alpha, row, &fail)) {
        fclose(file);
        st = ctx_fail(ctx, SW_ERR_IO, "%s: write failed: %s%s%s", path,
                      fail.message, fail.saved_errno ? ": " : "",
                      fail.saved_errno ? strerror(fail.saved_errno) : "");
        goto unlink;
    }
    /* Buffered data may meet a full disk only now. */
    if (fflush(file) != 0 || ferror(file)) {
        e = errno;
        fclose(file);
        st = ctx_fail(ctx, SW_ERR_IO, "%s: write failed: %s", path, strerror(e));
        goto unlink;
    }
    if (fclose(file) != 0) {
        st = ctx_fail(ctx, SW_ERR_IO, "%s: write failed on close: %s", path,
                      strerror(errno));
        goto unlink;
    }
    if (rename(tmp, path) != 0) {
        st = ctx_fail(ctx, SW_ERR_CREATE, "%s: cannot create: %s", path,
                      strerror(errno));
        goto unlink;
    }
    goto out;

unlink:
    unlink(tmp);
out:
    ctx_free(ctx, row);
    ctx_free(ctx, tmp);
    return st;
}
