/*
 * inter_image.c - the intermediate image's buffers, kept and grown between
 * frames, and what is done to its rows before and after compositing.
 */
#include "inter_image.h"

#include <math.h>
#include <string.h>

/* A buffer of at least count elements of size bytes, kept between frames:
   replaced (contents not kept) only when it is too small. The new block,
   or NULL with *failed set; *buf and *capacity change only on success. */
static void *grown(sw_context *ctx, void *buf, size_t *capacity, size_t count, size_t size,
                   int *failed)
{
    void *p;
    if (count <= *capacity)
        return buf;
    p = ctx_alloc_array(ctx, count, size);
    if (p == NULL) {
        *failed = 1;
        return buf;
    }
    ctx_free(ctx, buf);
    *capacity = count;
    return p;
}

sw_status inter_image_reserve(sw_context *ctx, inter_image *img, uint32_t w, uint32_t h,
                              int with_depth)
{
    /* a row of opaque bits is a whole number of cache lines, from a line's
       start: the threads composite rows side by side and write these bits
       as pixels turn opaque, and a line shared between two rows would go
       from core to core */
    const size_t line_words = SW_CACHE_LINE / sizeof(uint64_t);
    size_t npix, words = ((size_t)w + 63) / 64, nwords;
    words = (words + line_words - 1) / line_words * line_words;
    int failed = 0;
    if (!checked_mul_size(w, h, &npix) || npix > SIZE_MAX / 16 ||
        !checked_mul_size(words, h, &nwords))
        return ctx_fail(ctx, SW_ERR_LIMIT, "intermediate image %ux%u is too large", w, h);
    img->rgba = grown(ctx, img->rgba, &img->capacity, npix, 4 * sizeof(float), &failed);
    img->acc = grown(ctx, img->acc, &img->acc_capacity, npix, sizeof(uint32_t), &failed);
    /* one row more, all opaque: what a row that does not count reads */
    img->opaque_store = grown(ctx, img->opaque_store, &img->opaque_capacity,
                              nwords + words + line_words, sizeof(uint64_t), &failed);
    img->span =
        grown(ctx, img->span, &img->span_capacity, 4 * (size_t)h, sizeof(uint32_t), &failed);
    if (with_depth)
        img->depth_store =
            grown(ctx, img->depth_store, &img->depth_capacity, npix, sizeof(float), &failed);
    if (failed)
        return ctx_fail_nomem(ctx, "the intermediate image", npix * 24);
    img->opaque = (uint64_t *)(((uintptr_t)img->opaque_store + SW_CACHE_LINE - 1) &
                               ~(uintptr_t)(SW_CACHE_LINE - 1));
    img->opaque_words = (uint32_t)words;
    memset(img->opaque + nwords, 0xff, words * sizeof(uint64_t));
    img->depth = with_depth ? img->depth_store : NULL;
    img->w = w;
    img->h = h;
    img->content_u0 = img->content_v0 = 0;
    img->content_u1 = w;
    img->content_v1 = h;
    img->reach = img->span + 2 * (size_t)h;
    img->spans_known = 0;
    return SW_OK;
}

void inter_image_free(sw_context *ctx, inter_image *img)
{
    ctx_free(ctx, img->rgba);
    ctx_free(ctx, img->acc);
    ctx_free(ctx, img->opaque_store);
    ctx_free(ctx, img->depth_store);
    ctx_free(ctx, img->span);
    memset(img, 0, sizeof(*img));
}

void inter_image_rows_begin(inter_image *img, uint32_t v0, uint32_t v1, uint32_t acc_init)
{
    size_t first = (size_t)v0 * img->w, count = (size_t)(v1 - v0) * img->w, u;
    memset(img->rgba + 4 * first, 0, count * 4 * sizeof(float));
    for (u = 0; u < count; u++)
        img->acc[first + u] = acc_init;
    memset(img->opaque + (size_t)v0 * img->opaque_words, 0,
           (size_t)(v1 - v0) * img->opaque_words * sizeof(uint64_t));
    for (u = v0; u < v1; u++) {
        img->span[2 * u] = img->w;
        img->span[2 * u + 1] = 0;
    }
    if (img->depth != NULL)
        for (u = 0; u < count; u++)
            img->depth[first + u] = INFINITY;
}

void inter_image_rows_depth(inter_image *img, const factor_view *f, uint32_t v0, uint32_t v1)
{
    uint32_t v, u;
    if (img->depth == NULL)
        return;
    /* slice order -> slice index -> physical depth */
    for (v = v0; v < v1; v++) {
        float *z = img->depth + (size_t)v * img->w;
        for (u = 0; u < img->w; u++) {
            double k;
            if (z[u] == INFINITY)
                continue;
            k = f->front_to_back_step > 0 ? z[u] : (double)(f->nk - 1) - z[u];
            z[u] = (float)(f->depth_of[0] * u + f->depth_of[1] * v + f->depth_of[2] * k +
                           f->depth_of[3]);
        }
    }
}

void inter_image_spans_done(inter_image *img)
{
    const uint32_t h = img->h;
    uint32_t v;
    img->content_u0 = img->content_v0 = UINT32_MAX;
    img->content_u1 = img->content_v1 = 0;
    for (v = 0; v < h; v++) {
        const uint32_t *span = img->span + 2 * (size_t)v;
        uint32_t lo = img->w, hi = 0, r;
        if (span[0] < span[1]) {
            if (span[0] < img->content_u0)
                img->content_u0 = span[0];
            if (span[1] > img->content_u1)
                img->content_u1 = span[1];
            if (v < img->content_v0)
                img->content_v0 = v;
            img->content_v1 = v + 1;
        }
        for (r = v > 0 ? v - 1 : 0; r <= v + 2 && r < h; r++) {
            if (img->span[2 * r] < lo)
                lo = img->span[2 * r];
            if (img->span[2 * r + 1] > hi)
                hi = img->span[2 * r + 1];
        }
        img->reach[2 * v] = lo;
        img->reach[2 * v + 1] = hi;
    }
    if (img->content_u0 >= img->content_u1 || img->content_v0 >= img->content_v1)
        img->content_u0 = img->content_u1 = img->content_v0 = img->content_v1 = 0;
    img->spans_known = 1;
}
