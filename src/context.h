/*
 * context.h - the allocation seam, error details and checked arithmetic
 * shared by every stage. Internal: not part of the public interface.
 */
#ifndef SW_CONTEXT_H
#define SW_CONTEXT_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include "shearwarp.h"

#if defined(__GNUC__)
#define SW_PRINTF(f, a) __attribute__((format(printf, f, a)))
#define SW_LIKELY(x) __builtin_expect(!!(x), 1)
#define SW_UNLIKELY(x) __builtin_expect(!!(x), 0)
#define SW_INLINE static inline __attribute__((always_inline))
#else
#define SW_PRINTF(f, a)
#define SW_LIKELY(x) (x)
#define SW_UNLIKELY(x) (x)
#define SW_INLINE static inline
#endif

#define SW_PI 3.14159265358979323846

#define SW_ERROR_DETAIL 512

struct sw_context {
    sw_allocator allocator;
    char error[SW_ERROR_DETAIL];
    int no_sync; /* sw_context_set_sync(ctx, 0): outputs not fsync'ed */
};

/* Memory: every allocation in the library goes through these. The array
   forms check count * size for overflow and return NULL on it. None of
   them records an error: the caller says what it was allocating. */
void *ctx_alloc(sw_context *ctx, size_t size);
void *ctx_alloc_array(sw_context *ctx, size_t count, size_t size);
void *ctx_calloc_array(sw_context *ctx, size_t count, size_t size);
void ctx_free(sw_context *ctx, void *ptr);

/* What threads write must not share a cache line with what other threads
   read or write: a line written by one core is taken from every other
   core's cache, and the next read there waits for it. */
#define SW_CACHE_LINE 64u

/* count entries of size bytes (a multiple of SW_CACHE_LINE) from a cache
   line's start, one per thread; *raw is what to ctx_free. */
void *ctx_alloc_lines(sw_context *ctx, size_t count, size_t size, void **raw);

/* Record a failure and return its status, so that a caller can write
   `return ctx_fail(ctx, SW_ERR_FORMAT, "%s: ...", path);`. */
sw_status ctx_fail(sw_context *ctx, sw_status status, const char *fmt, ...) SW_PRINTF(3, 4);
sw_status ctx_fail_nomem(sw_context *ctx, const char *what, size_t bytes);

/* An options struct starts with its size, set by its _init function: one
   from another version of the header, or never initialised, has another
   and is refused (SW_ERR_INVALID) before any other field is read. type is
   the struct's name; the message names its _init function. */
sw_status ctx_check_struct_size(sw_context *ctx, size_t struct_size, size_t expected,
                                const char *type);

/* Checked arithmetic: return 0 and leave *out alone on overflow. */
static inline int checked_mul_size(size_t a, size_t b, size_t *out)
{
    if (a != 0 && b > SIZE_MAX / a)
        return 0;
    *out = a * b;
    return 1;
}

static inline int checked_add_size(size_t a, size_t b, size_t *out)
{
    if (b > SIZE_MAX - a)
        return 0;
    *out = a + b;
    return 1;
}

static inline int checked_mul_u64(uint64_t a, uint64_t b, uint64_t *out)
{
    if (a != 0 && b > UINT64_MAX / a)
        return 0;
    *out = a * b;
    return 1;
}

static inline int checked_add_u64(uint64_t a, uint64_t b, uint64_t *out)
{
    if (b > UINT64_MAX - a)
        return 0;
    *out = a + b;
    return 1;
}

/* Monotonic wall-clock time in milliseconds. */
double ctx_now_ms(void);

#endif /* SW_CONTEXT_H */
