/*
 * quality.c - how good the pictures are: each rendering mode of shearwarp,
 * and VolPack, against exact answers and against the reference ray caster.
 *
 *     quality [--out DIR]          the tables (about a minute)
 *     quality --smoke [--out DIR]  tiny sizes, a second, sanity checks
 *
 * Four measurements, every one on the luminance of 8-bit images (Rec. 709
 * weights; unshaded white material over black makes it the alpha):
 *
 *   1. Analytic objects, unshaded. A ball of radius R and a box-shaped
 *      slab, each of value 200 with an edge that falls from 1 to 0 as a
 *      raised cosine over w voxels (C1, nearly band-limited), sampled at
 *      the voxel centres. The transfer function is linear, opacity O at
 *      200, so the continuous object has extinction -ln(1 - O s(p)) per
 *      voxel length, s the edge profile. The exact alpha of a pixel is
 *      1 - exp(-integral of that along its ray): Gauss-Legendre between
 *      the points where the profile changes form, so it is exact to
 *      rounding; where s is 1 along the whole chord it is the chord
 *      formula 1 - (1 - O)^chord. PSNR and the largest error of each
 *      renderer at azimuths 0..90; the reference ray caster at a few.
 *   2. View invariance: the largest spread of any pixel of the ball over
 *      all those azimuths; on brainsmall, the change between azimuths
 *      44.75 and 45.25 (across the principal-axis switch), beside 44.25 to
 *      44.75 (the same half degree without a switch) and the reference's
 *      own change across 45 (what the half degree should change).
 *   3. Real data, shaded, against tests/reference.c (double precision,
 *      trilinear, fine steps): VolPack's brainsmall.den with the bench's
 *      classification, and the Marschner-Lobb signal at 41^3 (fM = 6,
 *      alpha = 0.25 over [-1,1]^3, its z up the screen, an opacity ramp
 *      around the 0.5 isovalue). PSNR and SSIM. The reference classifies
 *      at the voxels, so Marschner-Lobb is also measured against its exact
 *      picture (ml_exact: the continuous signal classified at every
 *      sample), which judges classification after interpolation fairly.
 *   4. Value projections (quality_project.c): MIP, MinIP, the mean, the
 *      X-ray and the iso-surface of brainsmall and the vessel phantom
 *      against the reference ray caster's, PSNR and the largest
 *      difference.
 *   5. Per mode: the mean frame time over a turn of brainsmall (one
 *      thread, each view the median of three turns, the renderers taking
 *      turns frame by frame) beside its numbers above.
 *
 * Both renderers get the same volume, ramps, minimum voxel opacity,
 * maximum ray opacity (0.999 here, so that early termination does not
 * stand between a renderer and the reference, which has none), material,
 * light and parallel view; VolPack through bench_volpack.h, which matches
 * its view conventions to sw_view (bench_vp_render_shifted moves its
 * volume half a voxel and its picture half a pixel onto shearwarp's; the
 * geometry table shows the centroids agree). A mode is one entry of
 * renderer_modes (quality_renderers.c).
 *
 * Output: the tables on standard output, DIR/quality.csv (one value a
 * line), and PNGs of every compared image with signed error maps
 * (red: too bright, blue: too dark, 8x) in DIR (default
 * build/quality-results).
 *
 * This file holds the sizes of both runs and main; quality.h lists the
 * other parts, one file each.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "quality.h"
#include "tool_util.h"

#define SMOKE_PSNR_FLOOR 15.0 /* dB; well under what the smoke sizes measure */

/* ---- the sizes, views and steps of a run ------------------------------------ */

static void config_init(config *c, int smoke)
{
    memset(c, 0, sizeof(*c));
    c->smoke = smoke;
    c->out = "build/quality-results";
    c->ball.kind = SHAPE_BALL;
    c->slab.kind = SHAPE_SLAB;
    c->ball.opacity = c->slab.opacity = 10.0 / 255; /* a whole 8-bit code */
    c->ball.edge = c->slab.edge = 3.0;
    c->ml_n = 41;
    c->vp_shift = 0.5;
    c->vp_pixel = -0.5;
    if (!smoke) {
        c->ball_n = c->slab_n = 64;
        c->ball.radius = 24.0;
        c->slab.half[0] = c->slab.half[1] = 20.0;
        c->slab.half[2] = 6.0;
        c->analytic_size = 256;
        c->real_size = 256;
        c->az_step = 5.0;
        c->az_last = 90.0;
        /* the axis, the worst azimuths of the plain kernel (5: the ball,
           90: the slab edge-on) and the diagonal */
        c->analytic_ref_az[0] = 0.0;
        c->analytic_ref_az[1] = 5.0;
        c->analytic_ref_az[2] = 45.0;
        c->analytic_ref_az[3] = 90.0;
        c->analytic_ref_count = 4;
        c->brain_views[0][0] = 0;
        c->brain_views[0][1] = 0;
        c->brain_views[1][0] = 30;
        c->brain_views[1][1] = 20;
        c->brain_views[2][0] = 60;
        c->brain_views[2][1] = -10;
        /* the rings from above, as the signal is usually shown */
        c->ml_views[0][0] = 0;
        c->ml_views[0][1] = 30;
        c->ml_views[1][0] = 30;
        c->ml_views[1][1] = 45;
        c->ml_views[2][0] = 60;
        c->ml_views[2][1] = 20;
        c->nviews = 3;
        c->ref_step = 0.1;
        c->exact_step = 0.05;
        c->timing_views = 36;
        c->warmup = 3;
    } else {
        c->ball_n = c->slab_n = 24;
        c->ball.radius = 8.0;
        c->slab.half[0] = c->slab.half[1] = 7.0;
        c->slab.half[2] = 3.0;
        c->analytic_size = 48;
        c->real_size = 48;
        c->az_step = 45.0;
        c->az_last = 90.0;
        c->analytic_ref_az[0] = 45.0;
        c->analytic_ref_count = 1;
        c->brain_views[0][0] = 30;
        c->brain_views[0][1] = 20;
        c->ml_views[0][0] = 30;
        c->ml_views[0][1] = 45;
        c->nviews = 1;
        c->ref_step = 0.25;
        c->exact_step = 0.25;
        c->timing_views = 4;
        c->warmup = 1;
    }
}

/* ---- checks of --smoke ------------------------------------------------------- */

static int sane_psnr(double v)
{
    return isfinite(v) && v >= SMOKE_PSNR_FLOOR && v <= PSNR_CAP;
}
static int sane_ssim(double v)
{
    return isfinite(v) && v >= 0.0 && v <= 1.0;
}

static int smoke_checks(const analytic_result *ball, const analytic_result *slab,
                        const jump_result *j, const real_result *brain, const real_result *ml,
                        const double ms[NRENDERERS])
{
    int bad = 0;
    size_t k;
    for (k = 0; k < R_REF; k++) {
        const char *nm = renderer_name(k);
        if (!sane_psnr(ball->worst_psnr[k]) || !sane_psnr(slab->worst_psnr[k])) {
            printf("quality: smoke FAILED: %s analytic PSNR %g / %g dB\n", nm,
                   ball->worst_psnr[k], slab->worst_psnr[k]);
            bad = 1;
        }
        if (!sane_psnr(brain->mean_psnr[k]) || !sane_psnr(ml->mean_psnr[k])) {
            printf("quality: smoke FAILED: %s reference PSNR %g / %g dB\n", nm,
                   brain->mean_psnr[k], ml->mean_psnr[k]);
            bad = 1;
        }
        if (!sane_ssim(brain->mean_ssim[k]) || !sane_ssim(ml->mean_ssim[k])) {
            printf("quality: smoke FAILED: %s SSIM %g / %g\n", nm, brain->mean_ssim[k],
                   ml->mean_ssim[k]);
            bad = 1;
        }
        if (!(ball->spread[k] >= 0.0 && ball->spread[k] <= 255.0) ||
            !(j->across_max[k] >= 0.0 && j->across_max[k] <= 255.0)) {
            printf("quality: smoke FAILED: %s view differences %g / %g\n", nm, ball->spread[k],
                   j->across_max[k]);
            bad = 1;
        }
        if (!(ms[k] > 0.0) || !isfinite(ms[k])) {
            printf("quality: smoke FAILED: %s frame time %g ms\n", nm, ms[k]);
            bad = 1;
        }
    }
    if (!sane_psnr(ball->worst_psnr[R_REF])) {
        printf("quality: smoke FAILED: reference against the exact ball %g dB\n",
               ball->worst_psnr[R_REF]);
        bad = 1;
    }
    return bad;
}

/* ---- main -------------------------------------------------------------------- */

static void usage(FILE *f)
{
    fprintf(f, "Usage: quality [--smoke] [--out DIR] [--volpack-shift V P]\n"
               "\n"
               "Image quality of each shearwarp rendering mode and of VolPack: against\n"
               "the exact alpha of a soft-edged ball and slab at azimuths 0..90, view\n"
               "invariance (the ball over all azimuths, brainsmall across the 45-degree\n"
               "axis switch), and PSNR / SSIM against the reference ray caster on\n"
               "brainsmall and the Marschner-Lobb signal; with frame times. Prints the\n"
               "tables, writes DIR/quality.csv and PNGs of every compared image and of\n"
               "the errors (default DIR build/quality-results). --smoke: tiny sizes,\n"
               "a few seconds, exits 1 unless every number is sane. --volpack-shift:\n"
               "move VolPack's volume by V voxels along each axis and its picture by P\n"
               "pixels right and down (default 0.5 -0.5, which draws its voxels where\n"
               "shearwarp draws them; the geometry table checks it).\n");
}

/* Reads the options into c. Returns -1 to go on, else the exit status. */
static int parse_args(int argc, char **argv, config *c)
{
    const char *out_dir = NULL;
    double vp_shift = NAN, vp_pixel = NAN;
    int smoke = 0, a;

    for (a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--smoke") == 0) {
            smoke = 1;
        } else if (strcmp(argv[a], "--out") == 0 && a + 1 < argc) {
            out_dir = argv[++a];
        } else if (strcmp(argv[a], "--volpack-shift") == 0 && a + 2 < argc) {
            vp_shift = strtod(argv[++a], NULL);
            vp_pixel = strtod(argv[++a], NULL);
        } else if (strcmp(argv[a], "--help") == 0 || strcmp(argv[a], "-h") == 0) {
            usage(stdout);
            return 0;
        } else {
            usage(stderr);
            return 64;
        }
    }
    config_init(c, smoke);
    if (out_dir != NULL)
        c->out = out_dir;
    if (!isnan(vp_shift)) {
        c->vp_shift = vp_shift;
        c->vp_pixel = vp_pixel;
    }
    return -1;
}

/* One run: what it measures, on what, and what it found. */
typedef struct study {
    config c;
    output out;
    scene ball, slab, brain, ml;
    ref_job jobs[REF_MAX_JOBS];
    size_t njobs;
    analytic_result ball_res, slab_res;
    jump_result jump;
    real_result brain_res, ml_res, ml_exact_res;
    double ms[NRENDERERS];
    int projections_bad;
} study;

/* The reference renders, all at once on every core, before anything is
   measured against them. */
static void make_references(study *s, double t0)
{
    s->njobs = ref_plan(&s->c, &s->ball, &s->slab, &s->brain, &s->ml, s->jobs);
    fprintf(stderr, "quality: %zu reference renders (step %g)...\n", s->njobs, s->c.ref_step);
    ref_run_all(s->jobs, s->njobs);
    fprintf(stderr, "quality: references done in %.1f s\n", (now_ms() - t0) / 1e3);
}

static void measure(study *s)
{
    run_analytic(&s->c, &s->ball, &s->c.ball, s->jobs, s->njobs, &s->out, &s->ball_res);
    run_analytic(&s->c, &s->slab, &s->c.slab, s->jobs, s->njobs, &s->out, &s->slab_res);
    if (isatty(2))
        fprintf(stderr, "\r\n");
    run_jump(&s->brain, s->jobs, s->njobs, &s->out, &s->jump);
    run_real(&s->brain, 0, s->jobs, s->njobs, &s->out, &s->brain_res);
    run_real(&s->ml, 0, s->jobs, s->njobs, &s->out, &s->ml_res);
    run_real(&s->ml, 1, s->jobs, s->njobs, &s->out, &s->ml_exact_res);
    run_timing(&s->c, &s->brain, &s->out, s->ms);
}

static void print_tables(study *s, double t0)
{
    const config *c = &s->c;
    printf("shearwarp %s image quality%s (luminance of 8-bit images; %s)\n", sw_version(),
           c->smoke ? " --smoke" : "", "VolPack through bench_volpack.c");
    print_analytic(&s->ball, &s->ball_res);
    print_analytic(&s->slab, &s->slab_res);
    print_geometry(&s->ball_res);
    print_invariance(&s->ball_res, &s->jump);
    print_real(&s->brain, 0, c->ref_step, &s->brain_res);
    print_real(&s->ml, 0, c->ref_step, &s->ml_res);
    print_real(&s->ml, 1, c->exact_step, &s->ml_exact_res);
    print_modes(&s->brain, s->ms, &s->ball_res, &s->slab_res, &s->jump, &s->brain_res,
                &s->ml_res, &s->ml_exact_res);
    s->projections_bad = run_projections(c, &s->out);
    printf("\nreference: tests/reference.c, step %g voxel; wrote %s/quality.csv and PNGs "
           "(%.0f s)\n",
           c->ref_step, c->out, (now_ms() - t0) / 1e3);
}

int main(int argc, char **argv)
{
    static study s; /* large: results of every renderer at every view */
    double t0 = now_ms();
    int status;

    tool_name = "quality";
    status = parse_args(argc, argv, &s.c);
    if (status >= 0)
        return status;
    output_open(&s.out, s.c.out);
    scene_open_all(&s.c, &s.ball, &s.slab, &s.brain, &s.ml);
    make_references(&s, t0);
    measure(&s);
    print_tables(&s, t0);

    status = 0;
    if (s.c.smoke) {
        status =
            smoke_checks(&s.ball_res, &s.slab_res, &s.jump, &s.brain_res, &s.ml_res, s.ms) ||
            s.projections_bad;
        if (!status)
            printf("quality: smoke ok\n");
    }
    ref_free(s.jobs, s.njobs);
    scene_close(&s.ball);
    scene_close(&s.slab);
    scene_close(&s.brain);
    scene_close(&s.ml);
    output_close(&s.out);
    return status ? 1 : 0;
}
