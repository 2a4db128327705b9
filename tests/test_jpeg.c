/*
 * test_jpeg.c - JPEG output: decoded by libjpeg, the picture is the 8-bit
 * sRGB one sw_frame_to_rgb8 gives within a lossy coder's tolerance, the
 * text is in COM markers, and a refused or failed write leaves nothing.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jpeglib.h>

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

typedef struct decoded {
    uint32_t w, h;
    int components, h_samp;
    uint8_t *px; /* 3 bytes a pixel */
    char comments[1024];
} decoded;

static void read_jpeg(const char *path, decoded *d)
{
    struct jpeg_decompress_struct cinfo;
    struct jpeg_error_mgr jerr;
    jpeg_saved_marker_ptr m;
    FILE *f = fopen(path, "rb");
    size_t used = 0;

    memset(d, 0, sizeof(*d));
    assert_non_null(f);
    cinfo.err = jpeg_std_error(&jerr); /* a bad file exits the test binary */
    jpeg_create_decompress(&cinfo);
    jpeg_stdio_src(&cinfo, f);
    jpeg_save_markers(&cinfo, JPEG_COM, 0xFFFF);
    jpeg_read_header(&cinfo, TRUE);
    d->h_samp = cinfo.comp_info[0].h_samp_factor;
    for (m = cinfo.marker_list; m != NULL; m = m->next)
        if (m->marker == JPEG_COM && used + m->data_length + 2 < sizeof(d->comments)) {
            memcpy(d->comments + used, m->data, m->data_length);
            used += m->data_length;
            d->comments[used++] = '\n';
            d->comments[used] = '\0';
        }
    cinfo.out_color_space = JCS_RGB;
    jpeg_start_decompress(&cinfo);
    d->w = cinfo.output_width;
    d->h = cinfo.output_height;
    d->components = cinfo.output_components;
    d->px = malloc((size_t)d->w * d->h * 3);
    assert_non_null(d->px);
    while (cinfo.output_scanline < cinfo.output_height) {
        JSAMPROW row = d->px + (size_t)cinfo.output_scanline * d->w * 3;
        jpeg_read_scanlines(&cinfo, &row, 1);
    }
    jpeg_finish_decompress(&cinfo);
    jpeg_destroy_decompress(&cinfo);
    fclose(f);
}

/* A smooth premultiplied picture on a part of the image, the rest 0. */
static float *smooth_frame(uint32_t w, uint32_t h)
{
    float *p = calloc((size_t)w * h * 4, sizeof(float));
    uint32_t x, y;
    assert_non_null(p);
    for (y = h / 4; y < h - h / 4; y++)
        for (x = w / 5; x < w - w / 5; x++) {
            float *q = p + 4 * ((size_t)y * w + x), a = 0.9f;
            q[0] = a * (float)x / (float)w;
            q[1] = a * (float)y / (float)h;
            q[2] = a * 0.4f;
            q[3] = a;
        }
    return p;
}

/* PSNR in dB of the decoded picture against the exact 8-bit one. */
static double psnr(const uint8_t *a, const uint8_t *b, size_t n)
{
    double se = 0;
    size_t i;
    for (i = 0; i < n; i++)
        se += ((double)a[i] - b[i]) * ((double)a[i] - b[i]);
    return se == 0 ? INFINITY : 10 * log10(255.0 * 255.0 / (se / (double)n));
}

static void test_pixels_and_text(void **state)
{
    const char *dir = *state;
    const uint32_t w = 97, h = 64;
    float *rgba = smooth_frame(w, h);
    sw_frame frame = {w, h, rgba, 4 * w, NULL, 0, 0.5};
    sw_image_meta meta = {"shearwarp 9.9", "shearwarp --demo -o x.jpg", "anterior"};
    sw_jpeg_options o;
    sw_context *ctx;
    uint8_t *exact = malloc((size_t)w * h * 3);
    double low_psnr, high_psnr;
    decoded d;

    assert_non_null(exact);
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    sw_jpeg_options_init(&o);
    assert_int_equal(o.quality, 90);
    o.background[2] = 0.25;
    assert_int_equal(sw_frame_to_rgb8(ctx, &frame, o.background, exact, 3 * (size_t)w), SW_OK);

    o.quality = 95;
    assert_int_equal(sw_write_jpeg_frame(ctx, tu_path(dir, "q95.jpg"), &frame, &o, &meta),
                     SW_OK);
    read_jpeg(tu_path(dir, "q95.jpg"), &d);
    assert_int_equal(d.w, w);
    assert_int_equal(d.h, h);
    assert_int_equal(d.components, 3);
    assert_int_equal(d.h_samp, 1); /* 4:4:4 */
    assert_non_null(strstr(d.comments, "Software: shearwarp 9.9\n"));
    assert_non_null(strstr(d.comments, "Command line: shearwarp --demo -o x.jpg\n"));
    assert_non_null(strstr(d.comments, "View: anterior\n"));
    high_psnr = psnr(d.px, exact, (size_t)w * h * 3);
    free(d.px);

    o.quality = 30;
    assert_int_equal(sw_write_jpeg_frame(ctx, tu_path(dir, "q30.jpg"), &frame, &o, NULL),
                     SW_OK);
    read_jpeg(tu_path(dir, "q30.jpg"), &d);
    assert_int_equal(d.h_samp, 2); /* 4:2:0 */
    assert_string_equal(d.comments, "");
    low_psnr = psnr(d.px, exact, (size_t)w * h * 3);
    free(d.px);
    /* the picture, not noise: close at 95, and closer than at 30 */
    if (!(high_psnr > 38 && low_psnr > 25 && high_psnr > low_psnr))
        fail_msg("PSNR %.1f dB at quality 95, %.1f at 30", high_psnr, low_psnr);
    free(exact);
    sw_context_destroy(ctx);
    free(rgba);
}

static void test_refusals(void **state)
{
    const char *dir = *state;
    float px[4 * 4] = {0};
    sw_frame frame = {2, 2, px, 8, NULL, 0, 0.5};
    sw_jpeg_options o;
    sw_context *ctx;

    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    sw_jpeg_options_init(&o);
    o.quality = 0;
    assert_int_equal(sw_write_jpeg_frame(ctx, tu_path(dir, "a.jpg"), &frame, &o, NULL),
                     SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "quality 0"));
    o.quality = 101;
    assert_int_equal(sw_write_jpeg_frame(ctx, tu_path(dir, "a.jpg"), &frame, &o, NULL),
                     SW_ERR_INVALID);
    o.quality = 50;
    o.background[0] = -1;
    assert_int_equal(sw_write_jpeg_frame(ctx, tu_path(dir, "a.jpg"), &frame, &o, NULL),
                     SW_ERR_INVALID);
    o.background[0] = 0;
    o.struct_size = 3;
    assert_int_equal(sw_write_jpeg_frame(ctx, tu_path(dir, "a.jpg"), &frame, &o, NULL),
                     SW_ERR_INVALID);
    o.struct_size = sizeof(o);
    frame.rgba_stride = 4;
    assert_int_equal(sw_write_jpeg_frame(ctx, tu_path(dir, "a.jpg"), &frame, &o, NULL),
                     SW_ERR_INVALID);
    frame.rgba_stride = 8;
    assert_int_equal(sw_write_jpeg_frame(ctx, tu_path(dir, "no/a.jpg"), &frame, &o, NULL),
                     SW_ERR_CREATE);
    assert_int_equal(tu_count_entries(dir), 0);
    /* the defaults with NULL options; a full device fails with nothing left */
    assert_int_equal(sw_write_jpeg_frame(ctx, tu_path(dir, "b.jpg"), &frame, NULL, NULL),
                     SW_OK);
    assert_int_equal(tu_count_entries(dir), 1);
    if (tu_exists("/dev/full")) {
        assert_int_equal(sw_write_jpeg_frame(ctx, "/dev/full", &frame, NULL, NULL), SW_ERR_IO);
        assert_non_null(strstr(sw_context_error(ctx), "/dev/full"));
    }
    sw_context_destroy(ctx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_pixels_and_text, setup, teardown),
        cmocka_unit_test_setup_teardown(test_refusals, setup, teardown),
    };
    return cmocka_run_group_tests_name("jpeg", tests, NULL, NULL);
}
