/*
 * parallel.h - run one function on several threads. Internal.
 */
#ifndef SW_PARALLEL_H
#define SW_PARALLEL_H

#include "context.h"

#define PARALLEL_MAX_THREADS 256u

/* Threads to use for a request of n (0 = one per online processor). */
unsigned parallel_threads(unsigned n);

/* A pool of nthreads - 1 sleeping workers plus the calling thread. */
typedef struct parallel_pool parallel_pool;

sw_status parallel_pool_create(sw_context *ctx, unsigned nthreads, parallel_pool **out);
void parallel_pool_destroy(parallel_pool *pool);
/* Threads that take part in a stage, the caller included. */
unsigned parallel_pool_threads(const parallel_pool *pool);

/* Call fn(arg, t) for t = 0..threads-1, t = 0 on the calling thread, and
   wait for all. Work is shared out by the callee (parallel_next), so a
   pool that got fewer threads than asked still finishes it. One stage at
   a time: not reentrant. */
void parallel_pool_run(parallel_pool *pool, void (*fn)(void *arg, unsigned thread), void *arg);

/* The same without a pool, starting nthreads - 1 threads for this one
   call. Cannot fail: threads the system refuses are done without. */
sw_status parallel_run(sw_context *ctx, unsigned nthreads,
                       void (*fn)(void *arg, unsigned thread), void *arg);

/* A shared counter handing out work items: returns the next item index,
   or a value >= count when none is left. It has its cache line to itself
   (context.h, SW_CACHE_LINE): every thread writes it, and the job fields
   beside it, which every thread reads item after item, would go with it
   from core to core. Jobs holding one live on the stack, which the
   compiler aligns. */
typedef struct parallel_counter {
    _Alignas(SW_CACHE_LINE) volatile uint32_t next;
    char line_rest[SW_CACHE_LINE - sizeof(uint32_t)];
} parallel_counter;

static inline uint32_t parallel_next(parallel_counter *c, uint32_t chunk)
{
    return __atomic_fetch_add(&c->next, chunk, __ATOMIC_RELAXED);
}

/*
 * Work items [0, n) shared out so that each thread takes a contiguous run
 * of them, the same run frame after frame, and the threads still finish
 * together: [0, n) is cut into shares, thread t takes items from the front
 * of share t % nshares, and a thread whose share is empty takes from the
 * back of the share with the most left. A frame's rows are then
 * composited and warped by the core that did them the frame before, whose
 * caches hold their encodings and pixels. From a shared counter two
 * threads took alternate chunks, each found its data in the other core's
 * cache, and together they worked much longer than one thread alone;
 * shares leave far less of that overhead (docs/design.md).
 * A share has its cache line to itself; a job keeps PARALLEL_SHARES of them
 * (more threads than that pair up on shares, which only costs contention).
 */
#define PARALLEL_SHARES 8u

typedef struct parallel_share {
    _Alignas(SW_CACHE_LINE) uint64_t range; /* items [low 32 bits, high 32 bits) */
    char line_rest[SW_CACHE_LINE - sizeof(uint64_t)];
} parallel_share;

/* Cut [0, n) into the shares for nthreads threads; returns how many
   shares (min(nthreads, PARALLEL_SHARES), at least 1). */
unsigned parallel_shares_init(parallel_share shares[PARALLEL_SHARES], unsigned nthreads,
                              uint32_t n);

/* The next item for thread t, or UINT32_MAX when none is left. */
uint32_t parallel_share_next(parallel_share *shares, unsigned nshares, unsigned t);

#endif /* SW_PARALLEL_H */
