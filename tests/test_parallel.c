/*
 * test_parallel.c - the shares that hand out rows to threads: they cut
 * [0, n) into contiguous pieces, a lone thread takes its own piece in order
 * and then the others from their backs, and any number of threads racing
 * on them take every item exactly once.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

#include "parallel.h"
#include "testctx.h"

static void share_bounds(const parallel_share *s, unsigned i, uint32_t *lo, uint32_t *hi)
{
    *lo = (uint32_t)s[i].range;
    *hi = (uint32_t)(s[i].range >> 32);
}

static void test_shares_cut_the_range(void **state)
{
    static const uint32_t counts[] = {0, 1, 5, 16, 17, 1000};
    static const unsigned threads[] = {1, 2, 3, 7, 8, 9, 64};
    parallel_share s[PARALLEL_SHARES];
    size_t a, b;
    (void)state;
    for (a = 0; a < sizeof(counts) / sizeof(counts[0]); a++)
        for (b = 0; b < sizeof(threads) / sizeof(threads[0]); b++) {
            const unsigned want = threads[b] < PARALLEL_SHARES ? threads[b] : PARALLEL_SHARES;
            unsigned n = parallel_shares_init(s, threads[b], counts[a]), i;
            uint32_t next = 0, lo, hi;
            assert_int_equal(n, want);
            for (i = 0; i < n; i++) {
                share_bounds(s, i, &lo, &hi);
                /* contiguous, in order, sizes within one of each other */
                assert_int_equal(lo, next);
                assert_true(hi >= lo);
                assert_true(hi - lo <= counts[a] / n + 1);
                assert_true(hi - lo + 1 >= counts[a] / n);
                next = hi;
            }
            assert_int_equal(next, counts[a]);
        }
    /* zero threads ask for one share */
    assert_int_equal(parallel_shares_init(s, 0, 10), 1);
}

static void test_lone_thread_order(void **state)
{
    /* thread 0 of two: its half in order, then the other half from the back */
    static const uint32_t want[10] = {0, 1, 2, 3, 4, 9, 8, 7, 6, 5};
    parallel_share s[PARALLEL_SHARES];
    unsigned n = parallel_shares_init(s, 2, 10), i;
    (void)state;
    for (i = 0; i < 10; i++)
        assert_int_equal(parallel_share_next(s, n, 0), want[i]);
    assert_int_equal(parallel_share_next(s, n, 0), UINT32_MAX);
    assert_int_equal(parallel_share_next(s, n, 1), UINT32_MAX);
    /* thread 9 of 9 (more threads than shares) starts at share 9 % 8 */
    n = parallel_shares_init(s, 9, 80);
    assert_int_equal(n, PARALLEL_SHARES);
    assert_int_equal(parallel_share_next(s, n, 9), 10);
}

#define RACE_ITEMS 20000u

typedef struct race {
    parallel_share shares[PARALLEL_SHARES];
    unsigned nshares;
    unsigned taken[RACE_ITEMS];
    unsigned per_thread[PARALLEL_MAX_THREADS];
    unsigned out_of_range; /* (cmocka's asserts belong to the main thread) */
} race;

static void race_worker(void *arg, unsigned thread)
{
    race *r = arg;
    uint32_t item;
    while ((item = parallel_share_next(r->shares, r->nshares, thread)) != UINT32_MAX) {
        if (item >= RACE_ITEMS) {
            __atomic_fetch_add(&r->out_of_range, 1u, __ATOMIC_RELAXED);
            continue;
        }
        __atomic_fetch_add(&r->taken[item], 1u, __ATOMIC_RELAXED);
        r->per_thread[thread]++;
    }
}

static void test_racing_threads_take_each_item_once(void **state)
{
    static const unsigned threads[] = {1, 2, 3, 7, 13};
    static race r;
    size_t t;
    (void)state;
    for (t = 0; t < sizeof(threads) / sizeof(threads[0]); t++) {
        unsigned i, total = 0;
        memset(&r, 0, sizeof(r));
        r.nshares = parallel_shares_init(r.shares, threads[t], RACE_ITEMS);
        assert_int_equal(parallel_run(ctx, threads[t], race_worker, &r), SW_OK);
        assert_int_equal(r.out_of_range, 0);
        for (i = 0; i < RACE_ITEMS; i++)
            if (r.taken[i] != 1)
                fail_msg("%u threads: item %u taken %u times", threads[t], i, r.taken[i]);
        for (i = 0; i < threads[t]; i++)
            total += r.per_thread[i];
        assert_int_equal(total, RACE_ITEMS);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shares_cut_the_range),
        cmocka_unit_test(test_lone_thread_order),
        cmocka_unit_test(test_racing_threads_take_each_item_once),
    };
    return cmocka_run_group_tests(tests, tu_context_setup, tu_context_teardown);
}
