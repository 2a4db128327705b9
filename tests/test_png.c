/*
 * test_png.c - PNG output: pixels round-trip exactly through libpng, and a
 * failed write leaves nothing behind.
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
#include <sys/stat.h>

#include "testutil.h"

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

/* Read an 8-bit PNG back as RGBA or RGB rows; returns malloc'ed pixels. */
static uint8_t *read_png(const char *path, uint32_t *w, uint32_t *h, int *channels)
{
    png_image img;
    uint8_t *px;
    memset(&img, 0, sizeof(img));
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path))
        return NULL;
    *channels = (img.format & PNG_FORMAT_FLAG_ALPHA) ? 4 : 3;
    img.format = *channels == 4 ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB;
    px = malloc(PNG_IMAGE_SIZE(img));
    if (px == NULL || !png_image_finish_read(&img, NULL, px, 0, NULL)) {
        free(px);
        png_image_free(&img);
        return NULL;
    }
    *w = img.width;
    *h = img.height;
    return px;
}

/* A test pattern with a stride wider than the row, padding poisoned. */
static uint8_t *pattern(uint32_t w, uint32_t h, size_t stride)
{
    uint8_t *p = malloc(stride * h);
    uint32_t x, y;
    assert_non_null(p);
    memset(p, 0xEE, stride * h);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            uint8_t *q = p + y * stride + 4 * x;
            q[0] = (uint8_t)(x * 7 + y);
            q[1] = (uint8_t)(y * 13);
            q[2] = (uint8_t)(x ^ y);
            q[3] = (uint8_t)(x * y + 3);
        }
    return p;
}

static void roundtrip(const char *dir, int with_alpha)
{
    const uint32_t w = 37, h = 23;
    const size_t stride = 4 * w + 12;
    uint8_t *src = pattern(w, h, stride), *back;
    uint32_t rw, rh, x, y;
    int ch, k;
    sw_context *ctx;
    const char *path = tu_path(dir, with_alpha ? "rgba.png" : "rgb.png");
    char keep[4096];

    snprintf(keep, sizeof(keep), "%s", path);
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    assert_int_equal(sw_write_png(ctx, keep, src, w, h, stride, with_alpha), SW_OK);
    back = read_png(keep, &rw, &rh, &ch);
    assert_non_null(back);
    assert_int_equal(rw, w);
    assert_int_equal(rh, h);
    assert_int_equal(ch, with_alpha ? 4 : 3);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            for (k = 0; k < ch; k++)
                assert_int_equal(back[(y * w + x) * ch + k], src[y * stride + 4 * x + k]);
    free(back);
    free(src);
    /* only the image itself: the temporary was renamed, not copied */
    assert_int_equal(tu_count_entries(dir), 1);
    sw_context_destroy(ctx);
}

static void test_rgb(void **state) { roundtrip(*state, 0); }
static void test_rgba(void **state) { roundtrip(*state, 1); }

static void test_replace_existing(void **state)
{
    const char *dir = *state;
    char path[4096];
    uint8_t px[4] = {1, 2, 3, 4}, *back;
    uint32_t w, h;
    int ch;
    sw_context *ctx;
    struct stat sb;

    snprintf(path, sizeof(path), "%s", tu_path(dir, "img.png"));
    assert_int_equal(tu_write_file(path, "old", 3), 0);
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    assert_int_equal(sw_write_png(ctx, path, px, 1, 1, 4, 0), SW_OK);
    back = read_png(path, &w, &h, &ch);
    assert_non_null(back);
    assert_true(back[0] == 1 && back[1] == 2 && back[2] == 3);
    free(back);
    /* a normal file mode, not mkstemp's 0600 */
    assert_int_equal(stat(path, &sb), 0);
    assert_true((sb.st_mode & 0044) != 0);

    /* invalid arguments leave the old image in place */
    assert_int_equal(sw_write_png(ctx, path, px, 0, 1, 4, 0), SW_ERR_INVALID);
    assert_int_equal(sw_write_png(ctx, path, px, 2, 1, 4, 0), SW_ERR_INVALID);
    back = read_png(path, &w, &h, &ch);
    assert_non_null(back);
    free(back);
    assert_int_equal(tu_count_entries(dir), 1);
    sw_context_destroy(ctx);
}

static void test_create_failures(void **state)
{
    const char *dir = *state;
    char path[4096], file[1024], sub[1024];
    uint8_t px[16] = {0};
    sw_context *ctx;

    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    /* a folder that does not exist */
    snprintf(path, sizeof(path), "%s/no/such/dir/out.png", dir);
    assert_int_equal(sw_write_png(ctx, path, px, 2, 2, 8, 1), SW_ERR_CREATE);
    assert_non_null(strstr(sw_context_error(ctx), path));
    assert_false(tu_exists(path));
    /* a parent that is a regular file (root ignores chmod, not this) */
    snprintf(file, sizeof(file), "%s", tu_path(dir, "plain"));
    assert_int_equal(tu_write_file(file, "x", 1), 0);
    snprintf(path, sizeof(path), "%s/out.png", file);
    assert_int_equal(sw_write_png(ctx, path, px, 2, 2, 8, 0), SW_ERR_CREATE);
    assert_non_null(strstr(sw_context_error(ctx), "cannot create"));
    /* a target that is a folder: the rename fails, the temporary goes */
    snprintf(sub, sizeof(sub), "%s/adir", dir);
    assert_int_equal(mkdir(sub, 0755), 0);
    assert_int_equal(tu_write_file(tu_path(sub, "f"), "x", 1), 0);
    assert_int_equal(sw_write_png(ctx, sub, px, 2, 2, 8, 0), SW_ERR_CREATE);
    assert_int_equal(tu_count_entries(dir), 2); /* plain and adir only */
    sw_context_destroy(ctx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_rgb, setup, teardown),
        cmocka_unit_test_setup_teardown(test_rgba, setup, teardown),
        cmocka_unit_test_setup_teardown(test_replace_existing, setup, teardown),
        cmocka_unit_test_setup_teardown(test_create_failures, setup, teardown),
    };
    return cmocka_run_group_tests_name("png", tests, NULL, NULL);
}
