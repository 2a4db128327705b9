/*
 * bench.c - shearwarp against VolPack, side by side, and the paper's
 * ruler-versus-float experiment.
 *
 *     bench [--volume NAME]... [--views N] [--out DIR]   side by side
 *     bench --smoke [--out DIR]                          a few seconds, checks
 *     bench --paper [--views N] [--out DIR]              ruler vs float
 *     bench --projections [--views N]                    MIP etc. vs composite
 *
 * Side by side: one volume, one classification (a density ramp times a
 * gradient-magnitude ramp, VolPack's minimum voxel opacity and maximum ray
 * opacity), one material and light, one image size and one turn of views,
 * given to both renderers in this process, and one warp: VolPack's
 * bilinear one, so that both do the same work (shearwarp's default cubic
 * warp is timed too, on one thread, as a fourth row). After a warm-up the
 * renderers take turns frame by frame (VolPack, shearwarp on 1 thread, on
 * 2 threads, cubic on 1, the order rotating each view) so that none gets a
 * warmer cache or a quieter machine. Preprocessing is timed in this
 * process after a first run of each renderer (the first pays for memory
 * the process has never touched, printed too as "first runs"), PREP_RUNS
 * times, VolPack's and shearwarp's on two and on one thread taking turns,
 * and the medians are reported (the last of each renders the frames). Peak
 * memory is measured in a
 * forked child per renderer, which starts from the loaded 8-bit volume
 * and reports how far its resident set rose above that (VmHWM after
 * resetting it through /proc/self/clear_refs).
 *
 * Gradients mean the same to both: VolPack's gradient field is the length
 * of the central difference ((v[x+1] - v[x-1]) / 2 per axis), rounded, in
 * 0..221 (= 255/2 * sqrt 3), zero on the faces; shearwarp's gradient ramp
 * takes the same length unrounded. So one ramp is given to both as is.
 *
 * Volumes: VolPack's brainsmall.den, and the Colin27 MRI (ch2better.nii.gz
 * from Debian's mricron-data, read here with zlib) resampled trilinearly
 * into 256^3 and 512^3 cubes, aspect kept, zero padded, windowed to 8 bits.
 *
 * Everything shearwarp is used through include/shearwarp.h only; VolPack
 * through bench_volpack.h. This file reads the options and runs the
 * experiments; bench.h lists the other parts, one file each.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bench.h"
#include "tool_util.h"

#define SMOKE_PSNR_FLOOR 24.0 /* dB; well under the worst view's PSNR */

/* What the command line asks for. */
typedef struct request {
    config c;
    const char *names[8]; /* --volume, in order */
    unsigned nnames;
    int paper, projections;
} request;

static void usage(FILE *f)
{
    fprintf(f, "Usage: bench [--volume brainsmall|mri256|mri512]... [--views N]\n"
               "             [--elevation DEG] [--min-opacity O] [--max-opacity O]\n"
               "             [--out DIR] [--no-png] [--no-children]\n"
               "       bench --smoke [--out DIR]\n"
               "       bench --paper [--views N] [--out DIR]\n"
               "       bench --projections [--views N]\n"
               "\n"
               "Side by side with VolPack (default: all three volumes, 36 views), or\n"
               "--smoke: brainsmall, 4 views at 128x128, checks both images and their\n"
               "PSNR and exits 1 if a check fails; --paper: ruler versus float on\n"
               "N x N x 40 slabs (N = 256..1280); --projections: MIP, MinIP, mean\n"
               "and X-ray against compositing on mri256 (12 views, printed only).\n"
               "Results go to DIR (default\n"
               "build/bench-results): results.csv, frames.csv, frames.gp, paper.csv\n"
               "and PNGs of both renderers' views.\n");
}

/* Reads the options into q. Returns -1 to go on, else the exit status. */
static int parse_args(int argc, char **argv, request *q)
{
    config *c = &q->c;
    unsigned i;

    memset(q, 0, sizeof(*q));
    c->out = "build/bench-results";
    c->views = 36;
    c->elevation = 20.0;
    c->write_png = 1;
    c->children = 1;
    c->min_opacity = c->max_opacity = -1.0;
    for (i = 1; i < (unsigned)argc; i++) {
        const char *a = argv[i];
        const char *val = i + 1 < (unsigned)argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--smoke") == 0) {
            c->smoke = 1;
        } else if (strcmp(a, "--paper") == 0) {
            q->paper = 1;
        } else if (strcmp(a, "--projections") == 0) {
            q->projections = 1;
        } else if (strcmp(a, "--no-png") == 0) {
            c->write_png = 0;
        } else if (strcmp(a, "--no-children") == 0) {
            c->children = 0;
        } else if (strcmp(a, "--views") == 0 && val != NULL) {
            long n = strtol(val, NULL, 10);
            if (n < 1 || n > MAX_VIEWS) {
                fprintf(stderr, "bench: --views must be 1..%d\n", MAX_VIEWS);
                return 64;
            }
            c->views = (unsigned)n;
            i++;
        } else if (strcmp(a, "--elevation") == 0 && val != NULL) {
            c->elevation = strtod(val, NULL);
            i++;
        } else if ((strcmp(a, "--min-opacity") == 0 || strcmp(a, "--max-opacity") == 0) &&
                   val != NULL) {
            double o = strtod(val, NULL);
            if (!(o >= 0.0 && o <= 1.0)) {
                fprintf(stderr, "bench: %s must be in [0,1]\n", a);
                return 64;
            }
            *(a[2] == 'm' && a[3] == 'i' ? &c->min_opacity : &c->max_opacity) = o;
            i++;
        } else if (strcmp(a, "--out") == 0 && val != NULL) {
            c->out = val;
            i++;
        } else if (strcmp(a, "--volume") == 0 && val != NULL && q->nnames < 8) {
            if (strcmp(val, "brainsmall") != 0 && strcmp(val, "mri256") != 0 &&
                strcmp(val, "mri512") != 0) {
                fprintf(stderr, "bench: unknown volume '%s'\n", val);
                return 64;
            }
            q->names[q->nnames++] = val;
            i++;
        } else if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            usage(stdout);
            return 0;
        } else {
            usage(stderr);
            return 64;
        }
    }
    return -1;
}

/* --smoke: brainsmall side by side, both pictures checked; returns 1 if a
   check fails. */
static int run_smoke(config *c)
{
    volume v;
    bench_look l = look_brainsmall();
    versus_result r;
    int failed = 0;

    c->views = 4;
    c->children = 0;
    memset(&v, 0, sizeof(v));
    volume_brainsmall(&v);
    look_override(c, &l);
    r = versus_run(c, &v, &l, 128, 128, NULL);
    versus_print(&v, &l, 128, 128, c, &r, NULL);
    if (r.coverage_vp < 0.05) {
        printf("bench: smoke FAILED: VolPack image nearly empty (%.1f%% lit)\n",
               100 * r.coverage_vp);
        failed = 1;
    }
    if (r.coverage_sw < 0.05) {
        printf("bench: smoke FAILED: shearwarp image nearly empty (%.1f%% lit)\n",
               100 * r.coverage_sw);
        failed = 1;
    }
    if (!(r.psnr_min >= SMOKE_PSNR_FLOOR)) {
        printf("bench: smoke FAILED: PSNR %.2f dB below %g dB\n", r.psnr_min, SMOKE_PSNR_FLOOR);
        failed = 1;
    }
    if (!failed)
        printf("bench: smoke ok (lit %.0f%% / %.0f%%, PSNR min %.2f dB >= %g dB)\n",
               100 * r.coverage_vp, 100 * r.coverage_sw, r.psnr_min, SMOKE_PSNR_FLOOR);
    free(v.data);
    return failed;
}

/* Each named volume side by side, into results.csv and frames.csv. */
static void run_volumes(const config *c, const char *const *names, unsigned nnames)
{
    char path[4200];
    FILE *csv, *frames;
    mri m;
    int have_mri = 0;
    unsigned i;

    memset(&m, 0, sizeof(m));
    snprintf(path, sizeof(path), "%s/results.csv", c->out);
    csv = fopen(path, "w");
    snprintf(path, sizeof(path), "%s/frames.csv", c->out);
    frames = fopen(path, "w");
    if (csv == NULL || frames == NULL)
        die("cannot create the CSV files in %s", c->out);
    fprintf(csv, "volume,nx,ny,nz,width,height,renderer,threads,prep_ms,classify_ms,"
                 "encode_ms,median_ms,min_ms,p10_ms,p90_ms,max_ms,classified_bytes,"
                 "peak_mb,psnr_mean_db,psnr_min_db\n");
    fprintf(frames, "volume,azimuth,volpack_ms,shearwarp1_ms,shearwarp2_ms,psnr_db,"
                    "shearwarp1_cubic_ms\n");
    printf("shearwarp %s against VolPack, side by side; %ld CPUs online\n", sw_version(),
           sysconf(_SC_NPROCESSORS_ONLN));
    printf("times: prep = normals + classification + encoding (shearwarp: "
           "sw_renderer_create);\nframe = shading table + compositing + warp; "
           "peak MB = resident set added by prep and one frame, in a child\n");
    for (i = 0; i < nnames; i++) {
        volume v;
        bench_look l;
        uint32_t size;
        versus_result r;
        memset(&v, 0, sizeof(v));
        if (strcmp(names[i], "brainsmall") == 0) {
            volume_brainsmall(&v);
            l = look_brainsmall();
            size = 256;
        } else {
            if (!have_mri) {
                mri_load(MRI_PATH, &m);
                have_mri = 1;
            }
            volume_mri_cube(&m, strcmp(names[i], "mri256") == 0 ? 256 : 512, &v);
            l = look_mri();
            size = 512;
        }
        look_override(c, &l);
        r = versus_run(c, &v, &l, size, size, frames);
        versus_print(&v, &l, size, size, c, &r, csv);
        fflush(csv);
        fflush(frames);
        free(v.data);
    }
    free(m.v);
    fclose(csv);
    fclose(frames);
}

/* A gnuplot script for the chart of frames.csv: one panel per volume. */
static void write_gnuplot(const config *c, const char *const *names, unsigned nnames)
{
    char path[4200];
    FILE *gp;
    unsigned i;

    snprintf(path, sizeof(path), "%s/frames.gp", c->out);
    gp = fopen(path, "w");
    if (gp == NULL)
        die("cannot create %s", path);
    fprintf(gp, "set terminal pngcairo size %u,420 noenhanced\n", 480 * nnames);
    fprintf(gp, "set output '%s/frames.png'\n", c->out);
    fprintf(gp, "set datafile separator ','\nset key below\nset grid\n");
    fprintf(gp, "set xlabel 'azimuth (degrees)'\nset ylabel 'frame time (ms)'\n");
    fprintf(gp, "set xrange [0:360]\nset yrange [0:*]\n");
    fprintf(gp, "set multiplot layout 1,%u\n", nnames);
    for (i = 0; i < nnames; i++) {
        fprintf(gp, "set title '%s'\n", names[i]);
        fprintf(gp,
                "plot '%s/frames.csv' using ($2):(strcol(1) eq '%s' ? $3 : NaN) with "
                "linespoints title 'VolPack', \\\n"
                "     '' using ($2):(strcol(1) eq '%s' ? $4 : NaN) with linespoints "
                "title 'shearwarp 1 thread', \\\n"
                "     '' using ($2):(strcol(1) eq '%s' ? $5 : NaN) with linespoints "
                "title 'shearwarp 2 threads'\n",
                c->out, names[i], names[i], names[i]);
    }
    fprintf(gp, "unset multiplot\n");
    fclose(gp);
}

int main(int argc, char **argv)
{
    static const char *const all[3] = {"brainsmall", "mri256", "mri512"};
    request q;
    config *c = &q.c;
    int status;

    tool_name = "bench";
    status = parse_args(argc, argv, &q);
    if (status >= 0)
        return status;
    mkdir_p(c->out);

    if (q.projections) {
        mri m;
        memset(&m, 0, sizeof(m));
        mri_load(MRI_PATH, &m);
        if (c->views == 36)
            c->views = 12;
        project_run(c, &m);
        free(m.v);
        return 0;
    }
    if (q.paper) {
        mri m;
        memset(&m, 0, sizeof(m));
        mri_load(MRI_PATH, &m);
        if (c->views == 36)
            c->views = 12;
        paper_run(c, &m);
        free(m.v);
        return 0;
    }
    if (c->smoke)
        return run_smoke(c);
    if (q.nnames == 0) {
        memcpy(q.names, all, sizeof(all));
        q.nnames = 3;
    }
    run_volumes(c, q.names, q.nnames);
    write_gnuplot(c, q.names, q.nnames);
    printf("\nwrote %s/results.csv, %s/frames.csv, %s/frames.gp (gnuplot draws "
           "frames.png)\n",
           c->out, c->out, c->out);
    return 0;
}
