/*
 * quality_reference.c - the renders every renderer is measured against:
 * tests/reference.c (double precision, trilinear, fine steps) and, for
 * Marschner-Lobb, its exact picture (quality_ml.c). They are slow and
 * independent, so they are all made first, one a core.
 */
#include <pthread.h>
#include <stdlib.h>
#include <unistd.h>

#include "../tests/reference.h"
#include "quality.h"
#include "tool_util.h"

typedef struct ref_queue {
    ref_job *jobs;
    size_t n, next;
    pthread_mutex_t lock;
} ref_queue;

static void ref_run(ref_job *j)
{
    size_t n = (size_t)j->s->w * j->s->h;
    double *ref = xmalloc(4 * n * sizeof(double));
    mode_options o;
    sw_view v;
    scene_options(j->s, NULL, &o);
    sw_view_init(&v);
    v.azimuth = j->az;
    v.elevation = j->el;
    if (j->exact)
        ml_exact(j->s->tf, &o, j->s->dims[0], j->az, j->el, j->s->w, j->s->h, j->step, ref);
    else if (reference_render(j->s->vol, j->s->tf, &o.made_for, &o.frame, &v, j->s->w, j->s->h,
                              j->step, ref) != 0)
        die("reference: out of memory");
    reference_to_rgba8(ref, (uint32_t)n, o.frame.background, j->rgba);
    metric_luminance(j->rgba, n, j->lum);
    free(ref);
}

static void *ref_worker(void *arg)
{
    ref_queue *q = arg;
    for (;;) {
        ref_job *j = NULL;
        pthread_mutex_lock(&q->lock);
        if (q->next < q->n)
            j = &q->jobs[q->next++];
        pthread_mutex_unlock(&q->lock);
        if (j == NULL)
            return NULL;
        ref_run(j);
    }
}

void ref_run_all(ref_job *jobs, size_t n)
{
    ref_queue q;
    pthread_t th[16];
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    size_t nth = cores < 1 ? 1 : cores > 16 ? 16 : (size_t)cores, i;
    if (nth > n)
        nth = n;
    q.jobs = jobs;
    q.n = n;
    q.next = 0;
    pthread_mutex_init(&q.lock, NULL);
    for (i = 0; i < nth; i++)
        if (pthread_create(&th[i], NULL, ref_worker, &q) != 0)
            die("cannot start a thread");
    for (i = 0; i < nth; i++)
        pthread_join(th[i], NULL);
    pthread_mutex_destroy(&q.lock);
}

ref_job *ref_find_kind(ref_job *jobs, size_t n, const scene *s, double az, double el, int exact)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (jobs[i].s == s && jobs[i].az == az && jobs[i].el == el && jobs[i].exact == exact)
            return &jobs[i];
    return NULL;
}

ref_job *ref_find(ref_job *jobs, size_t n, const scene *s, double az, double el)
{
    return ref_find_kind(jobs, n, s, az, el, 0);
}

size_t ref_plan(const config *c, const scene *ball, const scene *slab, const scene *brain,
                const scene *ml, ref_job jobs[REF_MAX_JOBS])
{
    size_t njobs = 0, i;
    for (i = 0; i < c->analytic_ref_count; i++) {
        jobs[njobs++] = (ref_job){ball, c->analytic_ref_az[i], 0.0, c->ref_step, 0, NULL, NULL};
        jobs[njobs++] = (ref_job){slab, c->analytic_ref_az[i], 0.0, c->ref_step, 0, NULL, NULL};
    }
    for (i = 0; i < c->nviews; i++) {
        jobs[njobs++] = (ref_job){
            brain, brain->views[i][0], brain->views[i][1], c->ref_step, 0, NULL, NULL};
        jobs[njobs++] =
            (ref_job){ml, ml->views[i][0], ml->views[i][1], c->ref_step, 0, NULL, NULL};
        jobs[njobs++] =
            (ref_job){ml, ml->views[i][0], ml->views[i][1], c->exact_step, 1, NULL, NULL};
    }
    jobs[njobs++] = (ref_job){brain, 44.75, 0.0, c->ref_step, 0, NULL, NULL};
    jobs[njobs++] = (ref_job){brain, 45.25, 0.0, c->ref_step, 0, NULL, NULL};
    for (i = 0; i < njobs; i++) {
        size_t n = (size_t)jobs[i].s->w * jobs[i].s->h;
        jobs[i].lum = xcalloc(n, sizeof(double));
        jobs[i].rgba = xcalloc(n, 4);
    }
    return njobs;
}

void ref_free(ref_job *jobs, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        free(jobs[i].lum);
        free(jobs[i].rgba);
    }
}
