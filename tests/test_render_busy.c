/*
 * test_render_busy.c - a renderer asked for a frame while another thread's
 * frame is being drawn refuses it (SW_ERR_INVALID, saying why) instead of
 * deadlocking in its pool, and the frame in flight comes out as if alone.
 *
 * Deterministic: the renderer's context allocates through a gate that,
 * once armed, holds the first allocation made inside a frame (the first
 * frame starts the worker pool, so it always allocates) until the test has
 * made its second call. The second call therefore meets a frame in flight
 * every time, not by the luck of the scheduler.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <errno.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "scenes.h"
#include "shearwarp.h"
#include "testctx.h"

#define SIDE 32u

typedef struct gate {
    pthread_mutex_t lock;
    pthread_cond_t changed;
    int armed;    /* the next allocation waits          */
    int inside;   /* an allocation is waiting           */
    int released; /* the waiting allocation may go on   */
} gate;

static void *gate_alloc(void *user, size_t size)
{
    gate *g = user;
    pthread_mutex_lock(&g->lock);
    if (g->armed) {
        g->armed = 0;
        g->inside = 1;
        pthread_cond_broadcast(&g->changed);
        while (!g->released)
            pthread_cond_wait(&g->changed, &g->lock);
    }
    pthread_mutex_unlock(&g->lock);
    return malloc(size ? size : 1);
}

static void gate_release(void *user, void *ptr)
{
    (void)user;
    free(ptr);
}

typedef struct frame_job {
    sw_renderer *r;
    uint8_t *rgba;
    sw_status status;
} frame_job;

static void *draw(void *arg)
{
    frame_job *job = arg;
    sw_view v;
    sw_view_init(&v);
    v.azimuth = 30.0;
    job->status = sw_render(job->r, &v, SIDE, SIDE, job->rgba, SIDE * 4);
    return NULL;
}

/* Wait until the frame in the other thread holds the gate; 0 if it never
   came (the frame allocated nothing), after a few seconds. */
static int wait_inside(gate *g)
{
    struct timespec until;
    int rc = 0;
    clock_gettime(CLOCK_REALTIME, &until);
    until.tv_sec += 10;
    pthread_mutex_lock(&g->lock);
    while (!g->inside && rc != ETIMEDOUT)
        rc = pthread_cond_timedwait(&g->changed, &g->lock, &until);
    rc = g->inside;
    pthread_mutex_unlock(&g->lock);
    return rc;
}

static void test_second_frame_refused(void **state)
{
    gate g = {PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER, 0, 0, 0};
    sw_allocator a = {gate_alloc, gate_release, &g};
    sw_volume *vol = sc_blobs(SIDE);
    sw_transfer *tf = sc_blob_tf();
    uint8_t first[SIDE * SIDE * 4], alone[SIDE * SIDE * 4], other[SIDE * SIDE * 4];
    float other_f[SIDE * SIDE * 4];
    frame_job job;
    sw_context *c;
    sc_options o;
    sw_view v;
    pthread_t t;
    (void)state;

    assert_int_equal(sw_context_create(&a, &c), SW_OK);
    sc_options_init(&o);
    o.made_for.threads = 2;
    o.frame.threads = 2;
    assert_int_equal(sc_create(c, vol, tf, &o, &job.r), SW_OK);
    job.rgba = first;
    job.status = SW_ERR_IO;

    g.armed = 1;
    assert_int_equal(pthread_create(&t, NULL, draw, &job), 0);
    if (!wait_inside(&g)) {
        pthread_mutex_lock(&g.lock);
        g.released = 1;
        pthread_cond_broadcast(&g.changed);
        pthread_mutex_unlock(&g.lock);
        pthread_join(t, NULL);
        fail_msg("the first frame made no allocation to hold it by");
    }
    /* the first frame is in flight: every kind of frame is refused */
    sw_view_init(&v);
    assert_int_equal(sw_render(job.r, &v, SIDE, SIDE, other, SIDE * 4), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(c), "one frame at a time"));
    assert_int_equal(sw_render_float(job.r, &v, SIDE, SIDE, other_f, SIDE * 4), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(c), "one frame at a time"));

    pthread_mutex_lock(&g.lock);
    g.released = 1;
    pthread_cond_broadcast(&g.changed);
    pthread_mutex_unlock(&g.lock);
    assert_int_equal(pthread_join(t, NULL), 0);
    assert_int_equal(job.status, SW_OK);

    /* the refusals disturbed nothing: the same view drawn alone now,
       once the flag is down, is the same picture to the byte */
    v.azimuth = 30.0;
    assert_int_equal(sw_render(job.r, &v, SIDE, SIDE, alone, SIDE * 4), SW_OK);
    assert_memory_equal(first, alone, sizeof(first));

    /* a frame that fails lowers the flag too */
    v.zoom = -1.0;
    assert_int_equal(sw_render(job.r, &v, SIDE, SIDE, other, SIDE * 4), SW_ERR_INVALID);
    assert_null(strstr(sw_context_error(c), "one frame at a time"));
    v.zoom = 1.0;
    assert_int_equal(sw_render(job.r, &v, SIDE, SIDE, other, SIDE * 4), SW_OK);
    assert_memory_equal(first, other, sizeof(first));

    sw_renderer_destroy(job.r);
    sw_context_destroy(c);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_second_frame_refused),
    };
    return cmocka_run_group_tests(tests, tu_context_setup, tu_context_teardown);
}
