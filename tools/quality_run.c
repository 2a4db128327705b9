/*
 * quality_run.c - the measurements of tools/quality, each over every
 * renderer: 1 the analytic objects against their exact images (with the
 * geometry and, 2, the spread over the azimuths), 2 the change across the
 * 45-degree switch on brainsmall, 3 real data against the reference ray
 * caster or an exact picture, 4 the frame time over a turn. Each writes
 * its values to the CSV file and its images to PNGs as it goes.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "quality.h"
#include "tool_util.h"

static double median(double *v, size_t n)
{
    qsort(v, n, sizeof(double), cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* ---- 1 and 2: analytic objects -------------------------------------------- */

void run_analytic(const config *c, scene *s, const analytic *an, ref_job *jobs, size_t njobs,
                  output *out, analytic_result *res)
{
    size_t n = (size_t)s->w * s->h, k, i;
    double *exact = xmalloc(n * sizeof(double)), *lum = xmalloc(n * sizeof(double));
    double *lo[NRENDERERS], *hi[NRENDERERS];
    uint8_t *rgba = xmalloc(4 * n);
    double az;
    char tag[64], name[160];
    size_t g;

    for (g = 0; g < NGEO; g++)
        for (k = 0; k < NRENDERERS; k++)
            res->geo[g][k][0] = res->geo[g][k][1] = res->geo[g][k][2] = NAN;
    for (k = 0; k < NRENDERERS; k++) {
        lo[k] = xmalloc(n * sizeof(double));
        hi[k] = xmalloc(n * sizeof(double));
        for (i = 0; i < n; i++) {
            lo[k][i] = INFINITY;
            hi[k][i] = -INFINITY;
        }
        res->worst_psnr[k] = INFINITY;
        res->worst_max[k] = 0.0;
        res->spread[k] = NAN;
    }
    res->nrows = 0;
    /* the ball's exact image is the same at every azimuth */
    if (an->kind == SHAPE_BALL)
        analytic_image(an, s->dims, 0.0, 0.0, s->w, s->h, exact);
    for (az = 0.0; az <= c->az_last + 1e-9 && res->nrows < MAX_AZ; az += c->az_step) {
        analytic_row *row = &res->rows[res->nrows++];
        row->az = az;
        view_tag(tag, sizeof(tag), az, 0.0);
        if (isatty(2))
            fprintf(stderr, "\r%s %s  ", s->name, tag);
        if (an->kind != SHAPE_BALL)
            analytic_image(an, s->dims, az, 0.0, s->w, s->h, exact);
        snprintf(name, sizeof(name), "%s_%s_exact", s->name, tag);
        output_grey(out, name, exact, s->w, s->h);
        for (k = 0; k < NRENDERERS; k++) {
            row->psnr[k] = row->max[k] = NAN;
            if (k == R_REF) {
                ref_job *j = ref_find(jobs, njobs, s, az, 0.0);
                if (j == NULL)
                    continue;
                memcpy(lum, j->lum, n * sizeof(double));
                memcpy(rgba, j->rgba, 4 * n);
            } else {
                scene_render(s, k, az, 0.0, rgba);
                metric_luminance(rgba, n, lum);
            }
            row->psnr[k] = metric_psnr(lum, exact, n);
            row->max[k] = metric_max_abs_diff(lum, exact, n);
            for (g = 0; g < NGEO; g++)
                if (az == GEO_AZ[g]) {
                    double mine[3], want[3];
                    metric_moments(lum, s->w, s->h, mine);
                    metric_moments(exact, s->w, s->h, want);
                    res->geo[g][k][0] = mine[0] - want[0];
                    res->geo[g][k][1] = mine[1] - want[1];
                    res->geo[g][k][2] = mine[2] / want[2];
                }
            res->worst_psnr[k] = fmin(res->worst_psnr[k], row->psnr[k]);
            res->worst_max[k] = fmax(res->worst_max[k], row->max[k]);
            output_csv(out, "analytic", s->name, tag, renderer_name(k), "psnr", row->psnr[k]);
            output_csv(out, "analytic", s->name, tag, renderer_name(k), "max", row->max[k]);
            snprintf(name, sizeof(name), "%s_%s_%s", s->name, tag, renderer_name(k));
            output_png(out, name, rgba, s->w, s->h);
            snprintf(name, sizeof(name), "%s_%s_%s_err", s->name, tag, renderer_name(k));
            output_error(out, name, lum, exact, s->w, s->h);
            if (k != R_REF)
                for (i = 0; i < n; i++) {
                    lo[k][i] = fmin(lo[k][i], lum[i]);
                    hi[k][i] = fmax(hi[k][i], lum[i]);
                }
        }
    }
    for (k = 0; k < NRENDERERS; k++) {
        if (k != R_REF) {
            double m = 0.0;
            for (i = 0; i < n; i++)
                m = fmax(m, hi[k][i] - lo[k][i]);
            res->spread[k] = m;
            output_csv(out, "invariance", s->name, "all", renderer_name(k), "spread_max", m);
        }
        if (!isfinite(res->worst_psnr[k]))
            res->worst_psnr[k] = res->worst_max[k] = NAN;
        free(lo[k]);
        free(hi[k]);
    }
    if (an->kind == SHAPE_BALL)
        res->spread[R_REF] = NAN; /* the exact image does not turn */
    free(exact);
    free(lum);
    free(rgba);
}

/* ---- 2: the 45-degree switch on brainsmall -------------------------------- */

void run_jump(scene *s, ref_job *jobs, size_t njobs, output *out, jump_result *res)
{
    static const double az[3] = {44.25, 44.75, 45.25};
    size_t n = (size_t)s->w * s->h, k, v, i;
    double *lum[3];
    uint8_t *rgba = xmalloc(4 * n);
    char tag[64], name[160];
    const ref_job *ref_before = ref_find(jobs, njobs, s, az[1], 0.0);
    const ref_job *ref_after = ref_find(jobs, njobs, s, az[2], 0.0);

    for (v = 0; v < 3; v++)
        lum[v] = xmalloc(n * sizeof(double));
    for (k = 0; k < NRENDERERS; k++) {
        int have[3] = {0, 0, 0};
        for (v = 0; v < 3; v++) {
            view_tag(tag, sizeof(tag), az[v], 0.0);
            if (k == R_REF) {
                /* the reference renders only the pair across 45 */
                ref_job *j = ref_find(jobs, njobs, s, az[v], 0.0);
                if (j == NULL)
                    continue;
                memcpy(lum[v], j->lum, n * sizeof(double));
                memcpy(rgba, j->rgba, 4 * n);
            } else {
                scene_render(s, k, az[v], 0.0, rgba);
                metric_luminance(rgba, n, lum[v]);
            }
            have[v] = 1;
            snprintf(name, sizeof(name), "%s_%s_%s", s->name, tag, renderer_name(k));
            output_png(out, name, rgba, s->w, s->h);
        }
        res->same_max[k] = res->same_mean[k] = NAN;
        res->across_max[k] = res->across_mean[k] = NAN;
        res->excess_max[k] = res->excess_mean[k] = NAN;
        if (have[0] && have[1]) {
            res->same_max[k] = metric_max_abs_diff(lum[0], lum[1], n);
            res->same_mean[k] = metric_mean_abs_diff(lum[0], lum[1], n);
            output_csv(out, "invariance", s->name, "44.25-44.75", renderer_name(k), "max",
                       res->same_max[k]);
            output_csv(out, "invariance", s->name, "44.25-44.75", renderer_name(k), "mean",
                       res->same_mean[k]);
        }
        if (have[1] && have[2]) {
            res->across_max[k] = metric_max_abs_diff(lum[1], lum[2], n);
            res->across_mean[k] = metric_mean_abs_diff(lum[1], lum[2], n);
            output_csv(out, "invariance", s->name, "44.75-45.25", renderer_name(k), "max",
                       res->across_max[k]);
            output_csv(out, "invariance", s->name, "44.75-45.25", renderer_name(k), "mean",
                       res->across_mean[k]);
            snprintf(name, sizeof(name), "%s_jump45_%s", s->name, renderer_name(k));
            output_error(out, name, lum[2], lum[1], s->w, s->h);
        }
        if (have[1] && have[2] && ref_before != NULL && ref_after != NULL) {
            double worst = 0.0, sum = 0.0;
            for (i = 0; i < n; i++) {
                double d =
                    fabs((lum[2][i] - lum[1][i]) - (ref_after->lum[i] - ref_before->lum[i]));
                worst = fmax(worst, d);
                sum += d;
            }
            res->excess_max[k] = worst;
            res->excess_mean[k] = sum / (double)n;
            output_csv(out, "invariance", s->name, "44.75-45.25 beyond reference",
                       renderer_name(k), "max", worst);
            output_csv(out, "invariance", s->name, "44.75-45.25 beyond reference",
                       renderer_name(k), "mean", res->excess_mean[k]);
        }
    }
    for (v = 0; v < 3; v++)
        free(lum[v]);
    free(rgba);
}

/* ---- 3: real data against the reference ----------------------------------- */

/* Every renderer against the truth: the reference ray caster, or with
   exact set the exact picture (ml_exact), against which the reference is
   measured too. */
void run_real(scene *s, int exact, ref_job *jobs, size_t njobs, output *out, real_result *res)
{
    const char *table = exact ? "exact" : "reference";
    size_t last = exact ? R_REF : R_REF - 1;
    size_t n = (size_t)s->w * s->h, k;
    double *lum = xmalloc(n * sizeof(double));
    uint8_t *rgba = xmalloc(4 * n);
    unsigned v;
    char tag[64], name[160];

    for (k = 0; k < NRENDERERS; k++)
        res->mean_psnr[k] = res->mean_ssim[k] = 0.0;
    for (v = 0; v < s->nviews; v++) {
        double az = s->views[v][0], el = s->views[v][1];
        ref_job *j = ref_find_kind(jobs, njobs, s, az, el, exact), *ref;
        ref = ref_find(jobs, njobs, s, az, el);
        if (j == NULL || ref == NULL)
            die("internal: no %s render of %s at %g, %g", table, s->name, az, el);
        view_tag(tag, sizeof(tag), az, el);
        snprintf(name, sizeof(name), "%s_%s_%s", s->name, tag, table);
        output_png(out, name, j->rgba, s->w, s->h);
        for (k = 0; k <= last; k++) {
            if (k == R_REF) {
                memcpy(lum, ref->lum, n * sizeof(double));
                memcpy(rgba, ref->rgba, 4 * n);
            } else {
                scene_render(s, k, az, el, rgba);
                metric_luminance(rgba, n, lum);
            }
            res->psnr[v][k] = metric_psnr(lum, j->lum, n);
            res->ssim[v][k] = metric_ssim(lum, j->lum, s->w, s->h);
            res->mean_psnr[k] += res->psnr[v][k] / s->nviews;
            res->mean_ssim[k] += res->ssim[v][k] / s->nviews;
            output_csv(out, table, s->name, tag, renderer_name(k), "psnr", res->psnr[v][k]);
            output_csv(out, table, s->name, tag, renderer_name(k), "ssim", res->ssim[v][k]);
            if (k != R_REF) {
                snprintf(name, sizeof(name), "%s_%s_%s", s->name, tag, renderer_name(k));
                output_png(out, name, rgba, s->w, s->h);
            }
            snprintf(name, sizeof(name), "%s_%s_%s_%serr", s->name, tag, renderer_name(k),
                     exact ? "exact" : "");
            output_error(out, name, lum, j->lum, s->w, s->h);
        }
        if (!exact)
            res->psnr[v][R_REF] = res->ssim[v][R_REF] = NAN;
    }
    if (!exact)
        res->mean_psnr[R_REF] = res->mean_ssim[R_REF] = NAN;
    free(lum);
    free(rgba);
}

/* ---- 4: frame times ------------------------------------------------------- */

/* Each renderer's mean frame time over a turn (azimuth 360 i / views,
   elevation 20): the time a turn takes, which a median would misstate for
   the default, whose cost depends on the view (samples between slices at
   oblique views only). Each view's time is the median of TIMING_TURNS
   turns, against the machine's noise; the renderers take turns frame by
   frame, the order rotating. */
#define TIMING_TURNS 3
void run_timing(const config *c, scene *s, output *out, double ms[NRENDERERS])
{
    const size_t nr = R_REF, nv = c->timing_views; /* every mode and VolPack */
    double *t = xmalloc(nr * nv * TIMING_TURNS * sizeof(double));
    uint8_t *rgba = xmalloc(4 * (size_t)s->w * s->h);
    unsigned v, turn;
    size_t k;

    for (v = 0; v < c->warmup; v++)
        for (k = 0; k < nr; k++)
            scene_render(s, k, 7.0 + v, 20.0, rgba);
    for (turn = 0; turn < TIMING_TURNS; turn++)
        for (v = 0; v < nv; v++) {
            double az = 360.0 * v / nv;
            for (k = 0; k < nr; k++) {
                size_t r = (k + v + turn) % nr;
                t[(r * nv + v) * TIMING_TURNS + turn] = scene_render(s, r, az, 20.0, rgba);
            }
        }
    for (k = 0; k < nr; k++) {
        double sum = 0.0;
        for (v = 0; v < nv; v++)
            sum += median(t + (k * nv + v) * TIMING_TURNS, TIMING_TURNS);
        ms[k] = sum / nv;
        output_csv(out, "time", s->name, "turn", renderer_name(k), "mean_ms", ms[k]);
    }
    ms[R_REF] = NAN;
    free(t);
    free(rgba);
}
