/*
 * quality_print.c - the tables of tools/quality on standard output: one
 * column (or row) a renderer, "-" where a value was not measured.
 */
#include <math.h>
#include <stdio.h>

#include "quality.h"

/* "%*.*f" or "-" when the value was not measured. */
static void cell(double v, int width, int prec)
{
    if (isnan(v))
        printf("%*s", width, "-");
    else
        printf("%*.*f", width, prec, v);
}

void print_analytic(const scene *s, const analytic_result *r)
{
    size_t k;
    unsigned i;
    printf("\n%s: %s\n", s->name, s->about);
    printf("PSNR (dB) / largest error (1/255) of the alpha against the exact integral\n");
    printf("%6s", "az");
    for (k = 0; k < NRENDERERS; k++)
        printf("  %14s", renderer_name(k));
    printf("\n");
    for (i = 0; i < r->nrows; i++) {
        printf("%6.0f", r->rows[i].az);
        for (k = 0; k < NRENDERERS; k++) {
            printf("  ");
            if (isnan(r->rows[i].psnr[k])) {
                printf("%14s", "-");
                continue;
            }
            cell(r->rows[i].psnr[k], 7, 2);
            printf(" ");
            cell(r->rows[i].max[k], 6, 1);
        }
        printf("\n");
    }
    printf("%6s", "worst");
    for (k = 0; k < NRENDERERS; k++) {
        printf("  ");
        cell(r->worst_psnr[k], 7, 2);
        printf(" ");
        cell(r->worst_max[k], 6, 1);
    }
    printf("\n");
}

void print_geometry(const analytic_result *r)
{
    size_t k, g;
    printf("\ngeometry of the ball against the exact image: centroid offset x, y (pixels,\n"
           "y down) and size (radius of gyration) ratio, at azimuths");
    for (g = 0; g < NGEO; g++)
        printf(" %g", GEO_AZ[g]);
    printf("\n%-10s", "renderer");
    for (g = 0; g < NGEO; g++)
        printf("  %9s%-3g %5s %6s", "az ", GEO_AZ[g], "dy", "size");
    printf("\n");
    for (k = 0; k < NRENDERERS; k++) {
        printf("%-10s", renderer_name(k));
        for (g = 0; g < NGEO; g++) {
            printf("  ");
            cell(r->geo[g][k][0], 6, 3);
            printf(" ");
            cell(r->geo[g][k][1], 6, 3);
            printf(" ");
            cell(r->geo[g][k][2], 6, 4);
        }
        printf("\n");
    }
}

void print_invariance(const analytic_result *ball, const jump_result *j)
{
    size_t k;
    printf("\nview invariance (luminance, 1/255): largest per-pixel spread of the ball over\n"
           "all azimuths above; brainsmall between azimuths 0.5 degrees apart, largest and\n"
           "mean change, across the 45-degree axis switch and beside it; and across the\n"
           "switch beyond the reference's own change (per pixel, the renderer's change\n"
           "minus the reference's: what the switch adds, not what the half degree moves)\n");
    printf("%-10s  %12s  %12s %10s  %12s %10s  %12s %10s\n", "renderer", "ball spread",
           "45 jump max", "mean", "44.5 step max", "mean", "beyond max", "mean");
    for (k = 0; k < NRENDERERS; k++) {
        printf("%-10s  ", renderer_name(k));
        cell(ball->spread[k], 12, 1);
        printf("  ");
        cell(j->across_max[k], 12, 1);
        printf(" ");
        cell(j->across_mean[k], 10, 3);
        printf("  ");
        cell(j->same_max[k], 12, 1);
        printf(" ");
        cell(j->same_mean[k], 10, 3);
        printf("  ");
        cell(j->excess_max[k], 12, 1);
        printf(" ");
        cell(j->excess_mean[k], 10, 3);
        printf("\n");
    }
}

void print_real(const scene *s, int exact, double step, const real_result *r)
{
    size_t k, last = exact ? R_REF : R_REF - 1;
    unsigned v;
    char tag[64];
    if (!exact) {
        printf("\n%s: %s\n", s->name, s->about);
        printf("PSNR (dB) / SSIM of the luminance against the reference ray caster\n");
    } else {
        printf(
            "\n%s against its exact picture: the continuous signal classified at every\n"
            "sample (step %g voxel), analytic normals, the reference's shading; PSNR / SSIM\n",
            s->name, step);
    }
    printf("%-12s", "view");
    for (k = 0; k <= last; k++)
        printf("  %14s", renderer_name(k));
    printf("\n");
    for (v = 0; v <= s->nviews; v++) {
        const double *p = v < s->nviews ? r->psnr[v] : r->mean_psnr;
        const double *q = v < s->nviews ? r->ssim[v] : r->mean_ssim;
        if (v < s->nviews)
            view_tag(tag, sizeof(tag), s->views[v][0], s->views[v][1]);
        else
            snprintf(tag, sizeof(tag), "mean");
        printf("%-12s", tag);
        for (k = 0; k <= last; k++) {
            printf("  ");
            cell(p[k], 7, 2);
            printf(" ");
            cell(q[k], 6, 4);
        }
        printf("\n");
    }
}

void print_modes(const scene *timed, const double ms[NRENDERERS], const analytic_result *ball,
                 const analytic_result *slab, const jump_result *j, const real_result *brain,
                 const real_result *ml, const real_result *ml_exact)
{
    double fastest = INFINITY;
    size_t k;
    for (k = 0; k < NMODES; k++)
        fastest = fmin(fastest, ms[k]);
    printf("\nper mode: mean frame time of a turn on %s %ux%u (1 thread, elevation 20),\n"
           "the worst PSNR on the ball and the slab, the ball's spread, the 45-degree\n"
           "jump (largest change) and its mean beyond the reference's change (xjump),\n"
           "the mean PSNR / SSIM against the reference, and the mean PSNR of the\n"
           "Marschner-Lobb picture against its exact one (ml-ex: a measure of what the\n"
           "41^3 grid loses more than of the renderer; the reference ray caster scores\n"
           "lowest on it, and blur and darkness raise it; see docs/quality.md)\n",
           timed->name, timed->w, timed->h);
    printf("%-10s %8s %6s  %6s %6s  %6s %6s %6s  %6s %6s  %6s %6s  %6s\n", "renderer", "ms",
           "x", "ball", "slab", "spread", "jump", "xjump", "brain", "ssim", "ml", "ssim",
           "ml-ex");
    for (k = 0; k <= R_REF; k++) {
        printf("%-10s ", renderer_name(k));
        cell(ms[k], 8, 2);
        printf(" ");
        cell(k < NMODES ? ms[k] / fastest : NAN, 6, 2);
        printf("  ");
        cell(ball->worst_psnr[k], 6, 2);
        printf(" ");
        cell(slab->worst_psnr[k], 6, 2);
        printf("  ");
        cell(ball->spread[k], 6, 1);
        printf(" ");
        cell(j->across_max[k], 6, 1);
        printf(" ");
        cell(j->excess_mean[k], 6, 3);
        printf("  ");
        cell(brain->mean_psnr[k], 6, 2);
        printf(" ");
        cell(brain->mean_ssim[k], 6, 4);
        printf("  ");
        cell(ml->mean_psnr[k], 6, 2);
        printf(" ");
        cell(ml->mean_ssim[k], 6, 4);
        printf("  ");
        cell(ml_exact->mean_psnr[k], 6, 2);
        printf("\n");
    }
    for (k = 0; k < NMODES; k++)
        printf("  %-10s %s\n", renderer_modes[k].name, renderer_modes[k].about);
    printf("  %-10s %s\n", "volpack",
           "VolPack 1.0 (Debian libvolpack.a) through bench_volpack.c");
    printf("  %-10s %s\n", "reference",
           "tests/reference.c: classified at the voxels, trilinear, opacity capped as the "
           "renderer's");
}
