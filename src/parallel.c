/*
 * parallel.c - a fork-join of POSIX threads for one render stage. Threads
 * are started per stage: a few tens of microseconds against frames of
 * milliseconds, and no state is left behind between calls.
 */
#include "parallel.h"

#include <pthread.h>
#include <unistd.h>

#define PARALLEL_MAX_THREADS 256u

typedef struct worker {
    void (*fn)(void *arg, unsigned thread);
    void *arg;
    unsigned thread;
} worker;

static void *worker_main(void *p)
{
    worker *w = p;
    w->fn(w->arg, w->thread);
    return NULL;
}

unsigned parallel_threads(unsigned n)
{
    if (n == 0) {
        long online = sysconf(_SC_NPROCESSORS_ONLN);
        n = online > 0 ? (unsigned)online : 1u;
    }
    return n > PARALLEL_MAX_THREADS ? PARALLEL_MAX_THREADS : n;
}

sw_status parallel_run(sw_context *ctx, unsigned nthreads,
                       void (*fn)(void *arg, unsigned thread), void *arg)
{
    pthread_t tid[PARALLEL_MAX_THREADS];
    worker w[PARALLEL_MAX_THREADS];
    unsigned started = 0, t;

    if (nthreads > PARALLEL_MAX_THREADS)
        nthreads = PARALLEL_MAX_THREADS;
    for (t = 1; t < nthreads; t++) {
        w[t].fn = fn;
        w[t].arg = arg;
        w[t].thread = t;
        /* Work is handed out by a shared counter, so the threads that
           did start finish it all if the system refuses more. */
        if (pthread_create(&tid[t], NULL, worker_main, &w[t]) != 0)
            break;
        started = t;
    }
    fn(arg, 0);
    for (t = 1; t <= started; t++)
        pthread_join(tid[t], NULL);
    (void)ctx;
    return SW_OK;
}
