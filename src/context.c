/*
 * context.c - contexts: the one allocation seam, the error detail of the
 * last failure, status messages and the clock.
 */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE /* MADV_HUGEPAGE */
#include "context.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

/* The large buffers (the encodings, the classified records, the volume)
   are written once, front to back, soon after they are allocated: with
   4 KB pages the first touch of each page is a fault, a large part of a
   first preparation. Where the kernel gives transparent huge pages on
   request, ask for them: one fault per 2 MB. From 2 MB up, the least a
   huge page can back (the advice covers the buffer only, so no huge page
   reaches past its end and its tail stays in 4 KB pages): a higher line
   left more buffers faulting page by page (docs/design.md). */
#define HUGE_ALIGN ((size_t)2 << 20)
#define HUGE_AT_LEAST ((size_t)2 << 20)

static void *default_alloc(void *user, size_t size)
{
    (void)user;
#ifdef MADV_HUGEPAGE
    if (size >= HUGE_AT_LEAST) {
        void *p = NULL;
        if (posix_memalign(&p, HUGE_ALIGN, size) != 0)
            return NULL;
        /* advice only: a kernel without it leaves 4 KB pages */
        (void)madvise(p, size, MADV_HUGEPAGE);
        return p;
    }
#endif
    return malloc(size ? size : 1);
}

static void default_release(void *user, void *ptr)
{
    (void)user;
    free(ptr);
}

const char *sw_strerror(sw_status status)
{
    /* No default: the compiler flags a status without a message. */
    switch (status) {
    case SW_OK:
        return "success";
    case SW_ERR_NOMEM:
        return "out of memory";
    case SW_ERR_INVALID:
        return "invalid argument";
    case SW_ERR_OPEN:
        return "cannot open input";
    case SW_ERR_CREATE:
        return "cannot create output";
    case SW_ERR_IO:
        return "input/output error";
    case SW_ERR_FORMAT:
        return "malformed data";
    case SW_ERR_LIMIT:
        return "size limit exceeded";
    case SW_ERR_UNSUPPORTED:
        return "not supported";
    case SW_ERR_THREAD:
        return "cannot start a thread";
    }
    return "unknown status";
}

const char *sw_version(void)
{
    return SW_VERSION_STRING;
}

sw_status sw_context_create(const sw_allocator *allocator, sw_context **out)
{
    sw_allocator a = {default_alloc, default_release, NULL};
    sw_context *ctx;

    if (out == NULL)
        return SW_ERR_INVALID;
    if (allocator != NULL) {
        if (allocator->alloc == NULL || allocator->release == NULL)
            return SW_ERR_INVALID;
        a = *allocator;
    }
    ctx = a.alloc(a.user, sizeof(*ctx));
    if (ctx == NULL)
        return SW_ERR_NOMEM;
    memset(ctx, 0, sizeof(*ctx));
    ctx->allocator = a;
    *out = ctx;
    return SW_OK;
}

void sw_context_destroy(sw_context *ctx)
{
    if (ctx != NULL)
        ctx->allocator.release(ctx->allocator.user, ctx);
}

const char *sw_context_error(const sw_context *ctx)
{
    return ctx != NULL ? ctx->error : "no context";
}

void sw_context_set_sync(sw_context *ctx, int sync)
{
    if (ctx != NULL)
        ctx->no_sync = !sync;
}

void *ctx_alloc(sw_context *ctx, size_t size)
{
    return ctx->allocator.alloc(ctx->allocator.user, size);
}

void *ctx_alloc_array(sw_context *ctx, size_t count, size_t size)
{
    size_t bytes;
    if (!checked_mul_size(count, size, &bytes))
        return NULL;
    return ctx_alloc(ctx, bytes);
}

void *ctx_calloc_array(sw_context *ctx, size_t count, size_t size)
{
    size_t bytes;
    void *p;
    if (!checked_mul_size(count, size, &bytes))
        return NULL;
    p = ctx_alloc(ctx, bytes);
    if (p != NULL)
        memset(p, 0, bytes);
    return p;
}

void *ctx_alloc_lines(sw_context *ctx, size_t count, size_t size, void **raw)
{
    size_t bytes;
    if (!checked_mul_size(count, size, &bytes) || bytes > SIZE_MAX - SW_CACHE_LINE)
        return *raw = NULL;
    *raw = ctx_alloc(ctx, bytes + SW_CACHE_LINE - 1);
    if (*raw == NULL)
        return NULL;
    return (void *)(((uintptr_t)*raw + SW_CACHE_LINE - 1) & ~(uintptr_t)(SW_CACHE_LINE - 1));
}

void ctx_free(sw_context *ctx, void *ptr)
{
    if (ptr != NULL)
        ctx->allocator.release(ctx->allocator.user, ptr);
}

sw_status ctx_fail(sw_context *ctx, sw_status status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ctx->error, sizeof(ctx->error), fmt, ap);
    va_end(ap);
    return status;
}

sw_status ctx_fail_nomem(sw_context *ctx, const char *what, size_t bytes)
{
    return ctx_fail(ctx, SW_ERR_NOMEM, "out of memory allocating %zu bytes for %s", bytes,
                    what);
}

sw_status ctx_check_struct_size(sw_context *ctx, size_t struct_size, size_t expected,
                                const char *type)
{
    if (struct_size == expected)
        return SW_OK;
    return ctx_fail(ctx, SW_ERR_INVALID,
                    "%s: struct_size is %zu, not %zu: initialise it with %s_init", type,
                    struct_size, expected, type);
}

double ctx_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}
