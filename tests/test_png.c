/*
 * test_png.c - PNG output: pixels round-trip exactly through libpng, and a
 * failed write leaves nothing behind.
 */
#define _XOPEN_SOURCE 700 /* mknod, S_IFCHR: device nodes in the scratch folder */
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
#include <sys/stat.h>
#include <sys/sysmacros.h>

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

/* What sw_write_png makes of a linear byte: the sRGB code of b / 255,
   from the definition (IEC 61966-2-1). */
static uint8_t srgb_of(uint8_t b)
{
    const double c = b / 255.0;
    const double e = c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
    return (uint8_t)lrint(255.0 * e);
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
            for (k = 0; k < ch; k++) {
                const uint8_t b = src[y * stride + 4 * x + k];
                /* colour as sRGB, alpha as it is */
                assert_int_equal(back[(y * w + x) * ch + k], k == 3 ? b : srgb_of(b));
            }
    free(back);
    free(src);
    /* only the image itself: the temporary was renamed, not copied */
    assert_int_equal(tu_count_entries(dir), 1);
    sw_context_destroy(ctx);
}

static void test_rgb(void **state)
{
    roundtrip(*state, 0);
}
static void test_rgba(void **state)
{
    roundtrip(*state, 1);
}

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
    assert_true(back[0] == srgb_of(1) && back[1] == srgb_of(2) && back[2] == srgb_of(3));
    assert_int_equal(back[0], 13); /* 1/255 linear is a dark grey in sRGB */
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

/* A target that is a device node is written in place, never replaced
   (a rename over /dev/null would leave a plain file there); a folder is
   refused before anything is written. */
static void test_device_target(void **state)
{
    const char *dir = *state;
    char path[4096];
    uint8_t px[4] = {1, 2, 3, 4};
    sw_context *ctx;
    struct stat sb;

    snprintf(path, sizeof(path), "%s", tu_path(dir, "null.png"));
    if (mknod(path, S_IFCHR | 0666, makedev(1, 3)) != 0)
        skip(); /* not root */
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    assert_int_equal(sw_write_png(ctx, path, px, 1, 1, 4, 0), SW_OK);
    assert_int_equal(stat(path, &sb), 0);
    assert_true(S_ISCHR(sb.st_mode));
    assert_int_equal(tu_count_entries(dir), 1);
    assert_int_equal(sw_write_png(ctx, dir, px, 1, 1, 4, 0), SW_ERR_CREATE);
    assert_non_null(strstr(sw_context_error(ctx), "Is a directory"));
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

/* ---- float frames ------------------------------------------------------ */

/* A PNG read with no transformation: raw samples (16-bit big-endian),
   plus the colour chunks and text it carries. */
typedef struct raw_png {
    uint32_t w, h;
    int depth, color_type, srgb, has_gamma;
    png_fixed_point gamma;
    char software[64], command[256], view[256];
    uint8_t *px; /* rows packed, png_get_rowbytes apart */
    size_t rowbytes;
} raw_png;

static void read_raw(const char *path, raw_png *r)
{
    FILE *f = fopen(path, "rb");
    png_structp png;
    png_infop info;
    png_bytepp rows;
    png_textp text;
    int ntext = 0, i, intent;
    uint32_t y;

    memset(r, 0, sizeof(*r));
    assert_non_null(f);
    png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    info = png_create_info_struct(png);
    assert_non_null(png);
    assert_non_null(info);
    if (setjmp(png_jmpbuf(png)))
        fail_msg("%s: libpng cannot read it", path);
    png_init_io(png, f);
    png_read_png(png, info, PNG_TRANSFORM_IDENTITY, NULL);
    r->w = png_get_image_width(png, info);
    r->h = png_get_image_height(png, info);
    r->depth = png_get_bit_depth(png, info);
    r->color_type = png_get_color_type(png, info);
    r->srgb = png_get_sRGB(png, info, &intent) != 0;
    r->has_gamma = png_get_gAMA_fixed(png, info, &r->gamma) != 0;
    png_get_text(png, info, &text, &ntext);
    for (i = 0; i < ntext; i++) {
        if (strcmp(text[i].key, "Software") == 0)
            snprintf(r->software, sizeof(r->software), "%s", text[i].text);
        if (strcmp(text[i].key, "Command line") == 0)
            snprintf(r->command, sizeof(r->command), "%s", text[i].text);
        if (strcmp(text[i].key, "View") == 0)
            snprintf(r->view, sizeof(r->view), "%s", text[i].text);
    }
    r->rowbytes = png_get_rowbytes(png, info);
    r->px = malloc(r->rowbytes * r->h);
    assert_non_null(r->px);
    rows = png_get_rows(png, info);
    for (y = 0; y < r->h; y++)
        memcpy(r->px + y * r->rowbytes, rows[y], r->rowbytes);
    png_destroy_read_struct(&png, &info, NULL);
    fclose(f);
}

/* The oracle, straight from the definitions (png.c finds the same codes
   by a table search). */
static unsigned srgb8(double v)
{
    v = v > 0 ? (v < 1 ? v : 1) : 0;
    v = v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1 / 2.4) - 0.055;
    return (unsigned)lrint(255 * v);
}

static unsigned lin16(double v)
{
    v = v > 0 ? (v < 1 ? v : 1) : 0;
    return (unsigned)lrint(65535 * v);
}

/* A premultiplied frame: colour <= alpha except a few HDR pixels. */
static float *float_frame(uint32_t w, uint32_t h, size_t stride)
{
    float *p = malloc(stride * h * sizeof(float));
    uint32_t x, y;
    assert_non_null(p);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            float *q = p + y * stride + 4 * x;
            float a = (float)((x * 7 + y * 3) % 13) / 12.0f;
            q[0] = a * (float)x / (float)w;
            q[1] = a * (float)y / (float)h * 0.05f; /* dark: the sRGB toe */
            q[2] = (x + y) % 9 == 0 ? 1.7f : a * 0.5f;
            q[3] = a;
        }
    return p;
}

static void test_frame_16bit_linear(void **state)
{
    const char *dir = *state;
    const uint32_t w = 29, h = 17;
    const size_t stride = 4 * w + 4;
    float *rgba = float_frame(w, h, stride);
    sw_frame frame = {w, h, rgba, stride, NULL, 0, 0.5};
    sw_image_meta meta = {"shearwarp 0.1.0", "shearwarp --demo --bit-depth 16", "anterior"};
    sw_png_options o;
    sw_context *ctx;
    raw_png r;
    char path[4096];
    uint32_t x, y;
    int k;

    snprintf(path, sizeof(path), "%s", tu_path(dir, "f16.png"));
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    sw_png_options_init(&o);
    o.bit_depth = 16;
    o.background[0] = 0.25;
    o.background[1] = 0.5;
    o.background[2] = 1.0;
    assert_int_equal(sw_write_png_frame(ctx, path, &frame, &o, &meta), SW_OK);
    read_raw(path, &r);
    assert_int_equal(r.w, w);
    assert_int_equal(r.h, h);
    assert_int_equal(r.depth, 16);
    assert_int_equal(r.color_type, PNG_COLOR_TYPE_RGB);
    assert_false(r.srgb);
    assert_true(r.has_gamma);
    assert_int_equal(r.gamma, PNG_GAMMA_LINEAR);
    assert_string_equal(r.software, meta.software);
    assert_string_equal(r.command, meta.command_line);
    assert_string_equal(r.view, meta.view);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            const float *q = rgba + y * stride + 4 * x;
            const uint8_t *b = r.px + y * r.rowbytes + 6 * x;
            for (k = 0; k < 3; k++) {
                double over = q[k] + (1.0 - q[3]) * o.background[k];
                assert_int_equal((unsigned)(b[2 * k] << 8 | b[2 * k + 1]), lin16(over));
            }
        }
    free(r.px);

    /* with alpha: straight colour, linear alpha */
    o.alpha = 1;
    assert_int_equal(sw_write_png_frame(ctx, path, &frame, &o, NULL), SW_OK);
    read_raw(path, &r);
    assert_int_equal(r.color_type, PNG_COLOR_TYPE_RGB_ALPHA);
    assert_string_equal(r.software, "");
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            const float *q = rgba + y * stride + 4 * x;
            const uint8_t *b = r.px + y * r.rowbytes + 8 * x;
            for (k = 0; k < 3; k++)
                assert_int_equal((unsigned)(b[2 * k] << 8 | b[2 * k + 1]),
                                 q[3] > 0 ? lin16(q[k] / (double)q[3]) : 0);
            assert_int_equal((unsigned)(b[6] << 8 | b[7]), lin16(q[3]));
        }
    free(r.px);
    assert_int_equal(tu_count_entries(dir), 1);
    sw_context_destroy(ctx);
    free(rgba);
}

static void test_frame_8bit_srgb(void **state)
{
    const char *dir = *state;
    const uint32_t w = 31, h = 19;
    const size_t stride = 4 * w;
    float *rgba = float_frame(w, h, stride);
    sw_frame frame = {w, h, rgba, stride, NULL, 0, 0.5};
    sw_image_meta meta = {"shearwarp 0.1.0", "shearwarp -o 'caf\xc3\xa9.png'", NULL};
    sw_png_options o;
    sw_context *ctx;
    raw_png r;
    char path[4096];
    uint32_t x, y;
    int k;

    snprintf(path, sizeof(path), "%s", tu_path(dir, "f8.png"));
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    sw_png_options_init(&o);
    o.background[1] = 0.2;
    assert_int_equal(sw_write_png_frame(ctx, path, &frame, &o, &meta), SW_OK);
    read_raw(path, &r);
    assert_int_equal(r.depth, 8);
    assert_int_equal(r.color_type, PNG_COLOR_TYPE_RGB);
    assert_true(r.srgb);
    /* not ASCII: stored as iTXt, read back the same */
    assert_string_equal(r.command, meta.command_line);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            const float *q = rgba + y * stride + 4 * x;
            for (k = 0; k < 3; k++)
                assert_int_equal(r.px[y * r.rowbytes + 3 * x + k],
                                 srgb8(q[k] + (1.0 - q[3]) * o.background[k]));
        }
    free(r.px);

    o.alpha = 1;
    assert_int_equal(sw_write_png_frame(ctx, path, &frame, &o, &meta), SW_OK);
    read_raw(path, &r);
    assert_int_equal(r.color_type, PNG_COLOR_TYPE_RGB_ALPHA);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            const float *q = rgba + y * stride + 4 * x;
            const uint8_t *b = r.px + y * r.rowbytes + 4 * x;
            for (k = 0; k < 3; k++)
                assert_int_equal(b[k], q[3] > 0 ? srgb8(q[k] / (double)q[3]) : 0);
            assert_int_equal(b[3], (unsigned)lrint(255.0 * q[3]));
        }
    free(r.px);
    sw_context_destroy(ctx);
    free(rgba);
}

/* sw_encode_png_frame produces the bytes sw_write_png_frame stores. */
typedef struct membuf {
    uint8_t *data;
    size_t len, cap;
    int fail_after; /* calls before a refusal; < 0 never */
} membuf;

static int mem_write(void *user, const void *data, size_t size)
{
    membuf *m = user;
    if (m->fail_after == 0)
        return -1;
    if (m->fail_after > 0)
        m->fail_after--;
    if (m->len + size > m->cap) {
        m->cap = 2 * (m->len + size);
        m->data = realloc(m->data, m->cap);
        assert_non_null(m->data);
    }
    memcpy(m->data + m->len, data, size);
    m->len += size;
    return 0;
}

static void test_frame_stream(void **state)
{
    const char *dir = *state;
    const uint32_t w = 12, h = 9;
    float *rgba = float_frame(w, h, 4 * w);
    sw_frame frame = {w, h, rgba, 4 * w, NULL, 0, 0.5};
    sw_image_meta meta = {"x", NULL, NULL};
    membuf m = {NULL, 0, 0, -1};
    sw_png_options o;
    sw_context *ctx;
    char path[4096];
    char *file;
    size_t flen;

    snprintf(path, sizeof(path), "%s", tu_path(dir, "s.png"));
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    sw_png_options_init(&o);
    assert_int_equal(sw_encode_png_frame(ctx, &frame, &o, &meta, mem_write, &m), SW_OK);
    assert_int_equal(sw_write_png_frame(ctx, path, &frame, &o, &meta), SW_OK);
    file = tu_read_file(path, &flen);
    assert_non_null(file);
    assert_int_equal(flen, m.len);
    assert_memory_equal(file, m.data, flen);
    free(file);
    /* a refusing receiver stops the encoding */
    m.len = 0;
    m.fail_after = 2;
    assert_int_equal(sw_encode_png_frame(ctx, &frame, &o, &meta, mem_write, &m), SW_ERR_IO);
    /* options out of range */
    o.bit_depth = 12;
    assert_int_equal(sw_write_png_frame(ctx, path, &frame, &o, NULL), SW_ERR_INVALID);
    o.bit_depth = 8;
    o.background[2] = 1.5;
    assert_int_equal(sw_write_png_frame(ctx, path, &frame, &o, NULL), SW_ERR_INVALID);
    o.background[2] = 0;
    frame.rgba_stride = 4 * w - 4;
    assert_int_equal(sw_write_png_frame(ctx, path, &frame, &o, NULL), SW_ERR_INVALID);
    /* a missing folder: SW_ERR_CREATE, nothing made */
    frame.rgba_stride = 4 * w;
    assert_int_equal(sw_write_png_frame(ctx, tu_path(dir, "no/f.png"), &frame, &o, NULL),
                     SW_ERR_CREATE);
    assert_int_equal(tu_count_entries(dir), 1);
    free(m.data);
    sw_context_destroy(ctx);
    free(rgba);
}

/* Each compression gives the same pixels; only the sizes differ, in the
   order their names promise, on a smooth picture. */
static void test_compression_levels(void **state)
{
    static const sw_png_compression levels[] = {
        SW_PNG_COMPRESSION_DEFAULT, SW_PNG_COMPRESSION_FAST, SW_PNG_COMPRESSION_SMALL};
    const char *dir = *state;
    const uint32_t w = 203, h = 151;
    float *rgba = float_frame(w, h, 4 * w);
    sw_frame frame = {w, h, rgba, 4 * w, NULL, 0, 0.5};
    sw_png_options o;
    sw_context *ctx;
    raw_png r, first;
    size_t sizes[3], len;
    char *bytes;
    int mode, i;
    uint32_t x, y;

    /* smooth, with a band of noise: what deflate's levels differ on */
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            float *q = rgba + 4 * ((size_t)y * w + x);
            q[3] = 0.25f + 0.5f * (float)x / (float)w;
            q[0] = q[3] * (float)y / (float)h;
            q[1] = q[3] * (y > 60 && y < 80 ? (float)((x * 2654435761u) % 97) / 97.0f : 0.3f);
            q[2] = q[3] * 0.5f * (float)(x + y) / (float)(w + h);
        }
    memset(&first, 0, sizeof(first));
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    for (mode = 0; mode < 3; mode++) { /* RGB 8, RGBA 8, RGBA 16 */
        for (i = 0; i < 3; i++) {
            const char *path = tu_path(dir, "c.png");
            sw_png_options_init(&o);
            o.alpha = mode > 0;
            o.bit_depth = mode == 2 ? 16 : 8;
            o.compression = levels[i];
            assert_int_equal(sw_write_png_frame(ctx, path, &frame, &o, NULL), SW_OK);
            bytes = tu_read_file(path, &len);
            assert_non_null(bytes);
            free(bytes);
            sizes[i] = len;
            read_raw(path, &r);
            if (i == 0) {
                first = r;
                continue;
            }
            assert_int_equal(r.rowbytes, first.rowbytes);
            assert_memory_equal(r.px, first.px, r.rowbytes * h);
            free(r.px);
        }
        if (mode == 0) /* the pixels themselves, from the definition */
            for (y = 0; y < h; y++)
                for (x = 0; x < w; x++) {
                    const float *q = rgba + 4 * ((size_t)y * w + x);
                    for (i = 0; i < 3; i++)
                        assert_int_equal(first.px[y * first.rowbytes + 3 * x + (uint32_t)i],
                                         srgb8(q[i]));
                }
        free(first.px);
        if (!(sizes[2] <= sizes[0] && sizes[0] <= sizes[1]))
            fail_msg("mode %d: small %zu, default %zu, fast %zu bytes", mode, sizes[2],
                     sizes[0], sizes[1]);
    }
    sw_png_options_init(&o);
    o.compression = (sw_png_compression)3;
    assert_int_equal(sw_write_png_frame(ctx, tu_path(dir, "c.png"), &frame, &o, NULL),
                     SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "compression"));
    sw_context_destroy(ctx);
    free(rgba);
}

/* An image too large to deflate whole (over 64 MB filtered: 16-bit RGBA,
   2900 x 2900) streams through zlib: the same pixels by the definition. */
static void test_streamed_large(void **state)
{
    const char *dir = *state;
    const uint32_t w = 2900, h = 2900;
    float *rgba = float_frame(w, h, 4 * (size_t)w);
    sw_frame frame = {w, h, rgba, 4 * (size_t)w, NULL, 0, 0.5};
    sw_png_options o;
    sw_context *ctx;
    raw_png r;
    uint32_t x, y;
    int k;

    assert_true((8 * (size_t)w + 1) * h > ((size_t)64 << 20));
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    sw_png_options_init(&o);
    o.bit_depth = 16;
    o.alpha = 1;
    o.compression = SW_PNG_COMPRESSION_FAST;
    assert_int_equal(sw_write_png_frame(ctx, tu_path(dir, "big.png"), &frame, &o, NULL), SW_OK);
    read_raw(tu_path(dir, "big.png"), &r);
    assert_int_equal(r.depth, 16);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            const float *q = rgba + 4 * ((size_t)y * w + x);
            const uint8_t *b = r.px + y * r.rowbytes + 8 * (size_t)x;
            for (k = 0; k < 4; k++) {
                double v = k == 3 ? q[3] : q[3] > 0 ? q[k] / (double)q[3] : 0.0;
                unsigned got = (unsigned)b[2 * k] << 8 | b[2 * k + 1];
                if (got != lin16(v))
                    fail_msg("(%u, %u) channel %d: %u, want %u", x, y, k, got, lin16(v));
            }
        }
    free(r.px);
    sw_context_destroy(ctx);
    free(rgba);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_rgb, setup, teardown),
        cmocka_unit_test_setup_teardown(test_rgba, setup, teardown),
        cmocka_unit_test_setup_teardown(test_replace_existing, setup, teardown),
        cmocka_unit_test_setup_teardown(test_create_failures, setup, teardown),
        cmocka_unit_test_setup_teardown(test_device_target, setup, teardown),
        cmocka_unit_test_setup_teardown(test_frame_16bit_linear, setup, teardown),
        cmocka_unit_test_setup_teardown(test_frame_8bit_srgb, setup, teardown),
        cmocka_unit_test_setup_teardown(test_frame_stream, setup, teardown),
        cmocka_unit_test_setup_teardown(test_compression_levels, setup, teardown),
        cmocka_unit_test_setup_teardown(test_streamed_large, setup, teardown),
    };
    return cmocka_run_group_tests_name("png", tests, NULL, NULL);
}
