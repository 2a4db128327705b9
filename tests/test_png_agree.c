/*
 * test_png_agree.c - the library's two ways to a PNG show the same
 * picture: sw_render + sw_write_png (8-bit linear bytes, the documented
 * short path) and sw_render_frame + sw_write_png_frame (a float frame to
 * 8-bit sRGB, what the CLI does). Both files are sRGB and tagged so; they
 * differ only by the rounding of the 8-bit linear bytes, which is largest
 * in the shadows (stated bounds below, measured values printed).
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenes.h"
#include "shearwarp.h"
#include "testctx.h"
#include "testutil.h"

#define SIDE 96u

/* The file's RGB as 8-bit sRGB (libpng's simplified reader converts what
   is tagged otherwise), and whether it carries an sRGB chunk. */
static uint8_t *read_rgb(const char *path, int *srgb_chunk)
{
    png_image img;
    uint8_t *px;
    size_t len, i;
    char *bytes = tu_read_file(path, &len);
    assert_non_null(bytes);
    *srgb_chunk = 0;
    for (i = 0; i + 4 <= len; i++)
        if (memcmp(bytes + i, "sRGB", 4) == 0)
            *srgb_chunk = 1;
    free(bytes);
    memset(&img, 0, sizeof(img));
    img.version = PNG_IMAGE_VERSION;
    assert_true(png_image_begin_read_from_file(&img, path));
    assert_int_equal(img.width, SIDE);
    img.format = PNG_FORMAT_RGB;
    px = malloc(PNG_IMAGE_SIZE(img));
    assert_non_null(px);
    assert_true(png_image_finish_read(&img, NULL, px, 0, NULL));
    return px;
}

static void test_short_path_looks_like_the_cli(void **state)
{
    const char *dir = tu_tmpdir();
    sw_volume *vol = sc_blobs(48);
    sw_transfer *tf = sc_blob_tf();
    static uint8_t rgba[SIDE * SIDE * 4];
    static float frgba[SIDE * SIDE * 4];
    char a[1024], b[1024];
    sw_png_options po;
    sw_frame f;
    sw_renderer *r;
    sc_options o;
    sw_view v;
    uint8_t *pa, *pb;
    double sum_a = 0, sum_b = 0, sum_abs = 0;
    int tag_a, tag_b, worst = 0;
    size_t i, n = SIDE * SIDE * 3;
    (void)state;

    snprintf(a, sizeof(a), "%s/short.png", dir);
    snprintf(b, sizeof(b), "%s/float.png", dir);
    sc_options_init(&o);
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_OK);
    sw_view_init(&v);
    v.azimuth = 35.0;
    v.elevation = 20.0;
    v.zoom = 1.8;
    assert_int_equal(sw_render(r, &v, SIDE, SIDE, rgba, SIDE * 4), SW_OK);
    assert_int_equal(sw_write_png(ctx, a, rgba, SIDE, SIDE, SIDE * 4, 0), SW_OK);
    memset(&f, 0, sizeof(f));
    f.width = f.height = SIDE;
    f.rgba = frgba;
    f.rgba_stride = SIDE * 4;
    assert_int_equal(sw_render_frame(r, &v, &f), SW_OK);
    sw_png_options_init(&po); /* 8-bit sRGB over black, as the renderer's background */
    assert_int_equal(sw_write_png_frame(ctx, b, &f, &po, NULL), SW_OK);

    pa = read_rgb(a, &tag_a);
    pb = read_rgb(b, &tag_b);
    assert_true(tag_a);
    assert_true(tag_b);
    for (i = 0; i < n; i++) {
        const int d = abs((int)pa[i] - (int)pb[i]);
        sum_a += pa[i];
        sum_b += pb[i];
        sum_abs += d;
        if (d > worst)
            worst = d;
    }
    printf("short path mean %.2f, float path mean %.2f, mean |d| %.3f, max %d\n", sum_a / n,
           sum_b / n, sum_abs / n, worst);
    /* a picture, not a black square */
    assert_true(sum_b / n > 10.0);
    /* the means agree (linear bytes written raw were about a third darker) */
    assert_true(fabs(sum_a - sum_b) / n < 0.5);
    assert_true(sum_abs / n < 1.0);
    /* one linear step in the darkest shadows is up to 13 sRGB codes */
    assert_true(worst <= 13);

    free(pa);
    free(pb);
    sw_renderer_destroy(r);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
    tu_rmtree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_short_path_looks_like_the_cli),
    };
    return cmocka_run_group_tests(tests, tu_context_setup, tu_context_teardown);
}
