/*
 * parallel.h - run one function on several threads. Internal.
 */
#ifndef SW_PARALLEL_H
#define SW_PARALLEL_H

#include "context.h"

/* Call fn(arg, t) for t = 0..nthreads-1, t = 0 on the calling thread, and
   wait for all. Work is shared out by the callee (parallel_next), so if the
   system refuses a thread the others still finish the work: the call
   cannot fail, and only runs slower. */
sw_status parallel_run(sw_context *ctx, unsigned nthreads,
                       void (*fn)(void *arg, unsigned thread), void *arg);

/* Threads to use for a request of n (0 = one per online processor). */
unsigned parallel_threads(unsigned n);

/* A shared counter handing out work items: returns the next item index,
   or a value >= count when none is left. */
typedef struct parallel_counter {
    volatile uint32_t next;
} parallel_counter;

static inline uint32_t parallel_next(parallel_counter *c, uint32_t chunk)
{
    return __atomic_fetch_add(&c->next, chunk, __ATOMIC_RELAXED);
}

#endif /* SW_PARALLEL_H */
