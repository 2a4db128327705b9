/*
 * frame8.c - a float frame as 8-bit sRGB rows.
 *
 * A float frame is linear and premultiplied. For an 8-bit image it becomes
 *     opaque:      C' = C + (1 - A) * background          (over, linear)
 *     with alpha:  C' = C / A  (0 where A = 0)             (straight alpha)
 * and then the code round(255 * srgb(C')), with srgb(c) = 12.92 c for
 * c <= 0.0031308, else 1.055 c^(1/2.4) - 0.055; alpha is linear,
 * round(255 * A). The code is found without a pow: code >= k + 1 exactly
 * when C' >= srgb^-1((k + 0.5) / 255). A binary search over those 255
 * thresholds is the definition; a frame is converted through a table of
 * the code at the start of FRAME8_BUCKETS equal buckets and one compare
 * with the threshold above it, which gives the same code (frame8.h says
 * why one compare is enough; tests/test_frame8.c checks every boundary).
 * Pixels the volume does not touch are four zeros and take a code made
 * once.
 */
#include "frame8.h"

#include "context.h"

#include <math.h>
#include <string.h>

static double srgb_decode(double e)
{
    return e <= 0.04045 ? e / 12.92 : pow((e + 0.055) / 1.055, 2.4);
}

void frame8_thresholds(double thr[255])
{
    int k;
    for (k = 0; k < 255; k++)
        thr[k] = srgb_decode((k + 0.5) / 255.0);
}

unsigned frame8_code_search(const double thr[255], double v)
{
    unsigned lo = 0, hi = 255; /* the code is in [lo, hi] */
    while (lo < hi) {
        unsigned mid = (lo + hi) / 2;
        if (v >= thr[mid])
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo; /* NaN compares false everywhere: code 0 */
}

static double clamp01(double v)
{
    return v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0; /* NaN -> 0 */
}

static uint8_t alpha_code(float a)
{
    return (uint8_t)lrint(clamp01(a) * 255.0);
}

unsigned frame8_code(const frame8 *f, double v)
{
    unsigned code;
    if (!(v > 0.0)) /* also NaN */
        return 0;
    if (v >= 1.0)
        return 255;
    /* v * FRAME8_BUCKETS is exact (a power of two), so the bucket holds v */
    code = f->lut[(unsigned)(v * FRAME8_BUCKETS)];
    return code < 255 && v >= f->thresholds[code] ? code + 1 : code;
}

void frame8_init(frame8 *f, const double background[3], int with_alpha)
{
    unsigned b;
    int k;
    memset(f, 0, sizeof(*f));
    for (k = 0; k < 3; k++)
        f->background[k] = background[k];
    f->with_alpha = with_alpha != 0;
    frame8_thresholds(f->thresholds);
    for (b = 0; b < FRAME8_BUCKETS; b++)
        f->lut[b] = (uint8_t)frame8_code_search(f->thresholds, (double)b / FRAME8_BUCKETS);
    /* a pixel of zeros: the background, or transparent black */
    for (k = 0; k < 3; k++)
        f->clear[k] = (uint8_t)(f->with_alpha ? 0 : frame8_code(f, background[k]));
    f->clear[3] = 0;
}

/* In double: a float product such as 255 * (2/12.f) can land on either
   side of a tie that the definition puts exactly on it. */
static void opaque_pixel(const frame8 *f, const float *p, uint8_t *out)
{
    const double a = clamp01(p[3]);
    int k;
    for (k = 0; k < 3; k++)
        out[k] = (uint8_t)frame8_code(f, p[k] + (1.0 - a) * f->background[k]);
}

static void alpha_pixel(const frame8 *f, const float *p, uint8_t *out)
{
    const double a = clamp01(p[3]);
    int k;
    for (k = 0; k < 3; k++)
        out[k] = (uint8_t)frame8_code(f, a > 0.0 ? p[k] / a : 0.0);
    out[3] = alpha_code(p[3]);
}

static int is_clear(const float *p)
{
    uint32_t w[4];
    memcpy(w, p, sizeof(w)); /* +0.0 only: -0.0 takes the long way, to the same code */
    return (w[0] | w[1] | w[2] | w[3]) == 0;
}

void frame8_row(const frame8 *f, const float *src, uint32_t width, uint8_t *out)
{
    const size_t ch = f->with_alpha ? 4 : 3;
    uint32_t x;
    for (x = 0; x < width; x++, src += 4, out += ch) {
        if (is_clear(src))
            memcpy(out, f->clear, ch);
        else if (f->with_alpha)
            alpha_pixel(f, src, out);
        else
            opaque_pixel(f, src, out);
    }
}

sw_status sw_frame_to_rgb8(sw_context *ctx, const sw_frame *frame, const double background[3],
                           uint8_t *rgb, size_t stride)
{
    frame8 *conv;
    uint32_t y;
    int k;

    if (ctx == NULL)
        return SW_ERR_INVALID;
    if (frame == NULL || frame->rgba == NULL || background == NULL || rgb == NULL)
        return ctx_fail(ctx, SW_ERR_INVALID, "sw_frame_to_rgb8: NULL argument");
    if (frame->width < 1 || frame->height < 1 || frame->width > SW_MAX_IMAGE ||
        frame->height > SW_MAX_IMAGE)
        return ctx_fail(ctx, SW_ERR_INVALID,
                        "sw_frame_to_rgb8: image size %ux%u is outside 1..%u",
                        (unsigned)frame->width, (unsigned)frame->height, SW_MAX_IMAGE);
    if (frame->rgba_stride / 4 < frame->width || stride / 3 < frame->width)
        return ctx_fail(ctx, SW_ERR_INVALID,
                        "sw_frame_to_rgb8: a row stride is below the width (%u)",
                        (unsigned)frame->width);
    for (k = 0; k < 3; k++)
        if (!(background[k] >= 0 && background[k] <= 1))
            return ctx_fail(ctx, SW_ERR_INVALID,
                            "sw_frame_to_rgb8: background %g is outside [0,1]", background[k]);
    conv = ctx_alloc(ctx, sizeof(*conv));
    if (conv == NULL)
        return ctx_fail_nomem(ctx, "an sRGB table", sizeof(*conv));
    frame8_init(conv, background, 0);
    for (y = 0; y < frame->height; y++)
        frame8_row(conv, frame->rgba + (size_t)y * frame->rgba_stride, frame->width,
                   rgb + (size_t)y * stride);
    ctx_free(ctx, conv);
    return SW_OK;
}
