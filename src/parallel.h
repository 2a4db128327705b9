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

sw_status parallel_pool_create(sw_context *ctx, unsigned nthreads,
                               parallel_pool **out);
void parallel_pool_destroy(parallel_pool *pool);
/* Threads that take part in a stage, the caller included. */
unsigned parallel_pool_threads(const parallel_pool *pool);

/* Call fn(arg, t) for t = 0..threads-1, t = 0 on the calling thread, and
   wait for all. Work is shared out by the callee (parallel_next), so a
   pool that got fewer threads than asked still finishes it. One stage at
   a time: not reentrant. */
void parallel_pool_run(parallel_pool *pool, void (*fn)(void *arg, unsigned thread),
                       void *arg);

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

#endif /* SW_PARALLEL_H */
