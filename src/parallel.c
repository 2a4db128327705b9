/*
 * parallel.c - a pool of worker threads for the stages of a frame.
 *
 * A frame runs two short parallel stages (compositing, its threads first
 * filling their shading tables, and the warp) of a millisecond or less
 * each, and preparation a few more, so starting threads per stage
 * (tens of microseconds each) would cost a visible share of the frame.
 * The pool's threads are started once and sleep on a condition variable
 * between stages: a stage is published by bumping a generation counter,
 * and the caller works as thread 0 and then waits until every worker has
 * reported the generation done.
 *
 * Every thread started here blocks every signal it can: a signal sent to
 * the process then goes to one of the program's own threads, as if the
 * library had none. (A worker that took them would end the process while
 * the program holds a signal off: the CLI holds SIGTERM while a frame's
 * temporary file is written, and left the temporary behind in 17 of 20
 * turntables stopped by SIGTERM.)
 */
#define _GNU_SOURCE /* sched_getaffinity, CPU_COUNT */
#include "parallel.h"

#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <string.h>
#include <unistd.h>

/* pthread_create with every signal blocked in the new thread (it
   inherits the creator's mask, which is put back). */
static int start_thread(pthread_t *tid, void *(*fn)(void *), void *arg)
{
    sigset_t all, old;
    int rc;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &old);
    rc = pthread_create(tid, NULL, fn, arg);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    return rc;
}

typedef struct pool_worker {
    parallel_pool *pool;
    unsigned index;
    pthread_t tid;
} pool_worker;

struct parallel_pool {
    sw_context *ctx;
    pthread_mutex_t lock;
    pthread_cond_t wake; /* a new stage, or stop                   */
    pthread_cond_t done; /* a worker finished the current stage    */
    void (*fn)(void *arg, unsigned thread);
    void *arg;
    uint64_t generation; /* stages published so far                */
    unsigned pending;    /* workers still running the current one  */
    int stop;
    unsigned nworkers; /* threads besides the caller             */
    pool_worker worker[PARALLEL_MAX_THREADS];
};

unsigned parallel_threads(unsigned n)
{
    if (n == 0) {
        /* the processors this process may run on, which a container or
           taskset can make fewer than those online */
#if defined(__linux__) && defined(CPU_COUNT)
        cpu_set_t set;
        if (sched_getaffinity(0, sizeof(set), &set) == 0 && CPU_COUNT(&set) > 0) {
            n = (unsigned)CPU_COUNT(&set);
        } else
#endif
        {
            long online = sysconf(_SC_NPROCESSORS_ONLN);
            n = online > 0 ? (unsigned)online : 1u;
        }
    }
    return n > PARALLEL_MAX_THREADS ? PARALLEL_MAX_THREADS : n;
}

/* How long a thread spins before it sleeps: the stages of a frame follow
   one another within microseconds, and a condition variable's wake-up
   costs tens of them; about 40 us of pause instructions. */
#define PARALLEL_SPIN 4000

static inline void cpu_relax(void)
{
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

static void *worker_main(void *p)
{
    pool_worker *w = p;
    parallel_pool *pool = w->pool;
    uint64_t seen = 0;
    int i;

    pthread_mutex_lock(&pool->lock);
    for (;;) {
        if (!pool->stop && pool->generation == seen) {
            /* spin a while without the lock before sleeping on it: the
               fields are written under the lock, read here atomically */
            pthread_mutex_unlock(&pool->lock);
            for (i = 0; i < PARALLEL_SPIN &&
                        __atomic_load_n(&pool->generation, __ATOMIC_ACQUIRE) == seen &&
                        !__atomic_load_n(&pool->stop, __ATOMIC_ACQUIRE);
                 i++)
                cpu_relax();
            pthread_mutex_lock(&pool->lock);
            while (!pool->stop && pool->generation == seen)
                pthread_cond_wait(&pool->wake, &pool->lock);
        }
        if (pool->stop)
            break;
        seen = pool->generation;
        pthread_mutex_unlock(&pool->lock);
        pool->fn(pool->arg, w->index);
        pthread_mutex_lock(&pool->lock);
        if (__atomic_sub_fetch(&pool->pending, 1, __ATOMIC_RELEASE) == 0)
            pthread_cond_signal(&pool->done);
    }
    pthread_mutex_unlock(&pool->lock);
    return NULL;
}

sw_status parallel_pool_create(sw_context *ctx, unsigned nthreads, parallel_pool **out)
{
    parallel_pool *pool = ctx_alloc(ctx, sizeof(*pool));
    unsigned t;

    if (pool == NULL)
        return ctx_fail_nomem(ctx, "the thread pool", sizeof(*pool));
    memset(pool, 0, sizeof(*pool));
    pool->ctx = ctx;
    if (pthread_mutex_init(&pool->lock, NULL) != 0) {
        ctx_free(ctx, pool);
        return ctx_fail(ctx, SW_ERR_THREAD, "cannot create the thread pool's lock");
    }
    if (pthread_cond_init(&pool->wake, NULL) != 0) {
        pthread_mutex_destroy(&pool->lock);
        ctx_free(ctx, pool);
        return ctx_fail(ctx, SW_ERR_THREAD, "cannot create the thread pool's condition");
    }
    if (pthread_cond_init(&pool->done, NULL) != 0) {
        pthread_cond_destroy(&pool->wake);
        pthread_mutex_destroy(&pool->lock);
        ctx_free(ctx, pool);
        return ctx_fail(ctx, SW_ERR_THREAD, "cannot create the thread pool's condition");
    }
    nthreads = parallel_threads(nthreads);
    /* Work is handed out through shared counters, so if the system refuses
       some threads the pool runs with those it got, only slower. */
    for (t = 1; t < nthreads; t++) {
        pool_worker *w = &pool->worker[pool->nworkers];
        w->pool = pool;
        w->index = t;
        if (start_thread(&w->tid, worker_main, w) != 0)
            break;
        pool->nworkers++;
    }
    *out = pool;
    return SW_OK;
}

void parallel_pool_destroy(parallel_pool *pool)
{
    unsigned t;
    if (pool == NULL)
        return;
    pthread_mutex_lock(&pool->lock);
    __atomic_store_n(&pool->stop, 1, __ATOMIC_RELEASE);
    pthread_cond_broadcast(&pool->wake);
    pthread_mutex_unlock(&pool->lock);
    for (t = 0; t < pool->nworkers; t++)
        pthread_join(pool->worker[t].tid, NULL);
    pthread_cond_destroy(&pool->done);
    pthread_cond_destroy(&pool->wake);
    pthread_mutex_destroy(&pool->lock);
    ctx_free(pool->ctx, pool);
}

unsigned parallel_pool_threads(const parallel_pool *pool)
{
    return pool->nworkers + 1;
}

void parallel_pool_run(parallel_pool *pool, void (*fn)(void *arg, unsigned thread), void *arg)
{
    int i;
    if (pool->nworkers == 0) {
        fn(arg, 0);
        return;
    }
    pthread_mutex_lock(&pool->lock);
    pool->fn = fn;
    pool->arg = arg;
    __atomic_store_n(&pool->pending, pool->nworkers, __ATOMIC_RELAXED);
    __atomic_store_n(&pool->generation, pool->generation + 1, __ATOMIC_RELEASE);
    pthread_cond_broadcast(&pool->wake);
    pthread_mutex_unlock(&pool->lock);

    fn(arg, 0);

    /* the workers usually finish within microseconds of the caller */
    for (i = 0; i < PARALLEL_SPIN && __atomic_load_n(&pool->pending, __ATOMIC_ACQUIRE) > 0; i++)
        cpu_relax();
    pthread_mutex_lock(&pool->lock);
    while (pool->pending > 0)
        pthread_cond_wait(&pool->done, &pool->lock);
    pthread_mutex_unlock(&pool->lock);
}

/* Without a pool: threads started for this one stage. */
typedef struct once_worker {
    void (*fn)(void *arg, unsigned thread);
    void *arg;
    unsigned thread;
} once_worker;

static void *once_main(void *p)
{
    once_worker *w = p;
    w->fn(w->arg, w->thread);
    return NULL;
}

sw_status parallel_run(sw_context *ctx, unsigned nthreads,
                       void (*fn)(void *arg, unsigned thread), void *arg)
{
    pthread_t tid[PARALLEL_MAX_THREADS];
    once_worker w[PARALLEL_MAX_THREADS];
    unsigned started = 0, t;
    (void)ctx;
    if (nthreads > PARALLEL_MAX_THREADS)
        nthreads = PARALLEL_MAX_THREADS;
    for (t = 1; t < nthreads; t++) {
        w[t].fn = fn;
        w[t].arg = arg;
        w[t].thread = t;
        if (start_thread(&tid[t], once_main, &w[t]) != 0)
            break;
        started = t;
    }
    fn(arg, 0);
    for (t = 1; t <= started; t++)
        pthread_join(tid[t], NULL);
    return SW_OK;
}

unsigned parallel_shares_init(parallel_share shares[PARALLEL_SHARES], unsigned nthreads,
                              uint32_t n)
{
    const unsigned nshares = nthreads < 1                 ? 1
                             : nthreads > PARALLEL_SHARES ? PARALLEL_SHARES
                                                          : nthreads;
    unsigned i;
    for (i = 0; i < nshares; i++) {
        const uint64_t lo = (uint64_t)n * i / nshares, hi = (uint64_t)n * (i + 1) / nshares;
        __atomic_store_n(&shares[i].range, lo | hi << 32, __ATOMIC_RELAXED);
    }
    return nshares;
}

/* Take the front (own share) or back (another's) item of a share. */
static int share_take(parallel_share *sh, int from_front, uint32_t *item)
{
    uint64_t r = __atomic_load_n(&sh->range, __ATOMIC_RELAXED);
    for (;;) {
        const uint32_t lo = (uint32_t)r, hi = (uint32_t)(r >> 32);
        uint64_t next;
        if (lo >= hi)
            return 0;
        next = from_front ? (uint64_t)(lo + 1) | (uint64_t)hi << 32
                          : (uint64_t)lo | (uint64_t)(hi - 1) << 32;
        /* the items are independent: the stage's end orders their results */
        if (__atomic_compare_exchange_n(&sh->range, &r, next, 1, __ATOMIC_RELAXED,
                                        __ATOMIC_RELAXED)) {
            *item = from_front ? lo : hi - 1;
            return 1;
        }
    }
}

uint32_t parallel_share_next(parallel_share *shares, unsigned nshares, unsigned t)
{
    uint32_t item;
    if (share_take(&shares[t % nshares], 1, &item))
        return item;
    for (;;) {
        unsigned i, most = 0;
        uint32_t most_left = 0;
        for (i = 0; i < nshares; i++) {
            const uint64_t r = __atomic_load_n(&shares[i].range, __ATOMIC_RELAXED);
            const uint32_t lo = (uint32_t)r, hi = (uint32_t)(r >> 32);
            if (hi > lo && hi - lo > most_left) {
                most_left = hi - lo;
                most = i;
            }
        }
        if (most_left == 0)
            return UINT32_MAX;
        if (share_take(&shares[most], 0, &item))
            return item;
    }
}
