/*
 * bench.h - the parts of tools/bench, whose experiments bench.c
 * describes. Each section below is one file, tools/bench_NAME.c, and the
 * names it exports start with its prefix: stats_ (numbers from raw
 * measurements), volume_ and mri_ (the volumes), look_ (classification
 * and shading), side_ (each renderer's side), child_ (peak memory),
 * versus_ (side by side with VolPack), paper_ (ruler versus float) and
 * project_ (value projections against compositing).
 */
#ifndef SW_BENCH_H
#define SW_BENCH_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "bench_volpack.h"
#include "shearwarp.h"

#define MAX_VIEWS 360
#define WARMUP_VIEWS 3

/* ---- bench.c: what to run ------------------------------------------------------ */

typedef struct config {
    const char *out;
    unsigned views;
    double elevation;
    int smoke;
    int write_png;
    int children;
    double min_opacity, max_opacity; /* overrides when >= 0 */
} config;

/* ---- bench_stats.c: numbers from raw measurements ----------------------------- */

typedef struct spread {
    double median, min, p10, p90, max;
} spread;

/* Order statistics of n <= MAX_VIEWS values, by linear interpolation. */
spread stats_spread(const double *v, unsigned n);
double stats_median(const double *v, unsigned n);
/* PSNR of two RGBA images over their RGB channels; 99 dB when equal. */
double stats_psnr_rgb(const uint8_t *a, const uint8_t *b, size_t pixels);
/* Fraction of pixels with any colour. */
double stats_coverage(const uint8_t *rgba, size_t pixels);

/* ---- bench_volume.c: the volumes ---------------------------------------------- */

#define MRI_PATH "/usr/share/mricron/templates/ch2better.nii.gz"

typedef struct volume {
    char name[32];
    char about[160];
    uint32_t dims[3];
    uint8_t *data;
} volume;

/* The source MRI as floats, with its dimensions and range. */
typedef struct mri {
    uint32_t dims[3];
    float *v;
    double lo, hi;
} mri;

void volume_brainsmall(volume *v);
/* A little-endian NIfTI-1 file, gzipped or not; dies if it cannot. */
void mri_load(const char *path, mri *m);
/* Resample into out_dims voxels, all of one physical size f source voxels,
   centres aligned; output axis a runs along source axis axes[a], reversed
   where flip[a]; window [lo, hi] -> 0..255. */
void mri_resample(const mri *m, const uint32_t out_dims[3], double f, const int axes[3],
                  const int flip[3], uint8_t *out);
/* The MRI's longest side, voxels. */
double mri_longest(const mri *m);
/* The MRI resampled into an n^3 cube, head up. */
void volume_mri_cube(const mri *m, uint32_t n, volume *v);

/* ---- bench_look.c: classification and shading per volume ---------------------- */

bench_look look_brainsmall(void);
bench_look look_mri(void);
/* The --min-opacity and --max-opacity of c, where given. */
void look_override(const config *c, bench_look *l);
/* "0:0 24:1 255:1" */
void look_describe_ramp(char *buf, size_t len, const bench_ramp *r);

/* ---- bench_side.c: each renderer's side ---------------------------------------- */

typedef struct side_sw {
    sw_context *ctx;
    sw_volume *vol;
    sw_transfer *tf;
    sw_renderer *r;
} side_sw;

/* Exits 70 with the context's message unless st is SW_OK. */
void side_check(sw_context *ctx, sw_status st, const char *what);
/* A shearwarp row's options: its renderer's and its frames'. */
typedef struct side_options {
    sw_renderer_options made_for;
    sw_render_options frame;
} side_options;

/* The look as shearwarp options, doing VolPack's work. */
void side_sw_options(const bench_look *l, unsigned threads, sw_composite mode, side_options *o);
/* Volume and transfer function; the renderer is made by side_sw_prep. */
void side_sw_init(side_sw *s, const volume *v, const bench_look *l);
/* Makes the renderer and sets its frames' options; returns the making's
   ms. */
double side_sw_prep(side_sw *s, const side_options *o);
void side_sw_free(side_sw *s);
/* One frame into RGBA; returns ms. */
double side_sw_frame(side_sw *s, double az, double el, uint32_t w, uint32_t h, uint8_t *rgba);
/* One VolPack frame into rgb, then copied into RGBA; returns ms. */
double side_vp_frame(bench_vp *vp, double az, double el, uint32_t w, uint32_t h, uint8_t *rgb,
                     uint8_t *rgba);

/* ---- bench_child.c: peak memory in a child ------------------------------------ */

typedef struct child_report {
    int ok;
    double peak_mb; /* resident set above the child's start */
    int exact;      /* VmHWM could be reset (else ru_maxrss, an upper bound) */
} child_report;

enum { CHILD_VOLPACK, CHILD_SHEARWARP };

/* Preprocess and render one frame in a fork; report the peak memory. */
child_report child_measure(int kind, unsigned threads, const volume *v, const bench_look *l,
                           uint32_t w, uint32_t h);

/* ---- bench_versus.c: side by side with VolPack --------------------------------- */

/* The side-by-side rows: VolPack, shearwarp on 1 and 2 threads with
   VolPack's bilinear warp, and on 1 thread with its default cubic warp
   (the same renderer as the second row, set to the other filter). */
#define NSIDES 4
#define SIDE_CUBIC 3

typedef struct versus_result {
    double prep_ms[NSIDES];
    double first_prep_ms[2]; /* the untimed-for-the-median first runs: VolPack, sw 1 thr */
    double classify_ms[NSIDES], encode_ms[NSIDES];
    spread frame[NSIDES];
    double peak_mb[NSIDES];
    uint64_t classified_bytes[NSIDES];
    double psnr_mean, psnr_min;
    double coverage_vp, coverage_sw;
    int threads_identical;
    sw_isa isa; /* shearwarp's hot loops (sw_stats)                */
} versus_result;

/* Both renderers on volume v with look l at w x h over c's views; one line
   a view into frames_csv unless it is NULL. */
versus_result versus_run(const config *c, const volume *v, const bench_look *l, uint32_t w,
                         uint32_t h, FILE *frames_csv);
/* The table of r, and its rows into csv unless it is NULL. */
void versus_print(const volume *v, const bench_look *l, uint32_t w, uint32_t h, const config *c,
                  const versus_result *r, FILE *csv);

/* ---- bench_paper.c: the paper's ruler-versus-float experiment ------------------ */

void paper_run(const config *c, const mri *m);

/* ---- bench_project.c: value projections against compositing ---------------------- */

/* MIP, MinIP, mean and X-ray against compositing on the MRI's 256^3 cube. */
void project_run(const config *c, const mri *m);

#endif
