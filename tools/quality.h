/*
 * quality.h - the parts of tools/quality, whose measurements quality.c
 * describes. Each section below is one file, tools/quality_NAME.c, and
 * the names it exports start with its prefix: renderer_ (the columns of
 * every table), view_, analytic_ and ml_ (the exact answers), metric_ (the
 * measures of an image), output_ (the CSV and PNG files), scene_ (the
 * volumes and their renderers), ref_ (the reference renders), run_ (the
 * measurements) and print_ (the tables).
 */
#ifndef SW_QUALITY_H
#define SW_QUALITY_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "bench_volpack.h"
#include "shearwarp.h"

#define PI 3.14159265358979323846
#define PSNR_CAP 99.0 /* dB reported for identical images */

/* ---- quality_renderers.c: the columns --------------------------------------- */

/* A renderer's options and its frames', as a mode sets them. */
typedef struct mode_options {
    sw_renderer_options made_for;
    sw_render_options frame;
} mode_options;

/* One row of every table. apply() turns the defaults (the _init
   functions' plus the scene's look) into the mode; "default" leaves them
   alone. */
typedef struct mode {
    const char *name;
    const char *about;
    void (*apply)(mode_options *o);
} mode;

#define NMODES 16
extern const mode renderer_modes[NMODES];

/* Renderer columns: the modes, then VolPack, then the reference. */
#define R_VOLPACK NMODES
#define R_REF (NMODES + 1)
#define NRENDERERS (NMODES + 2)

const char *renderer_name(size_t k);

/* ---- quality_view.c: a view's geometry --------------------------------------- */

/* R = Rz(roll) Rx(elevation) Ry(azimuth), as include/shearwarp.h defines a
   view (roll 0 here). */
void view_rotation(double az, double el, double R[3][3]);
/* The ray (origin o, unit direction d, voxels about the volume's centre)
   of pixel (px, py) of a w x h picture at zoom 1. */
void view_pixel_ray(const double R[3][3], const uint32_t dims[3], uint32_t w, uint32_t h,
                    uint32_t px, uint32_t py, double o[3], double d[3]);
/* "az045", "az044.75", with "_el20" when the elevation is not 0. */
void view_tag(char *buf, size_t len, double az, double el);

/* ---- quality_analytic.c: the ball and the slab, exactly ---------------------- */

typedef enum shape { SHAPE_BALL, SHAPE_SLAB } shape;

typedef struct analytic {
    shape kind;
    double radius;  /* ball: R, to the middle of the edge              */
    double half[3]; /* slab: half sizes along x, y, z, to the middle   */
    double edge;    /* w: width of the raised-cosine edge, voxels      */
    double opacity; /* O: opacity of value 200 over one voxel length   */
} analytic;

/* The exact image, luminance 0..255 (white over black: 255 alpha). */
void analytic_image(const analytic *an, const uint32_t dims[3], double az, double el,
                    uint32_t w, uint32_t h, double *lum);
/* Sample the object at the voxel centres: value 200 s, rounded. */
uint8_t *analytic_volume(const analytic *an, const uint32_t dims[3]);

/* ---- quality_ml.c: the Marschner-Lobb signal, exactly ------------------------ */

/* The signal sampled at n^3 points, times 255; sets dims to n. */
uint8_t *ml_volume(uint32_t n, uint32_t dims[3]);
/* Its exact picture, premultiplied RGBA, 4 doubles a pixel. */
void ml_exact(const sw_transfer *tf, const mode_options *o, uint32_t n, double az, double el,
              uint32_t w, uint32_t h, double step, double *rgba);

/* ---- quality_metric.c: measures of luminance images -------------------------- */

/* Luminance 0..255 of 8-bit RGBA, Rec. 709 weights. */
void metric_luminance(const uint8_t *rgba, size_t npix, double *out);
/* In dB, PSNR_CAP at most (and for identical images). */
double metric_psnr(const double *a, const double *b, size_t n);
double metric_max_abs_diff(const double *a, const double *b, size_t n);
double metric_mean_abs_diff(const double *a, const double *b, size_t n);
/* Centroid x, y (pixels from the top left corner) and radius of gyration;
   NAN when the image is black. */
void metric_moments(const double *lum, uint32_t w, uint32_t h, double out[3]);
/* Mean SSIM; NAN when the image is smaller than its window. */
double metric_ssim(const double *a, const double *b, uint32_t w, uint32_t h);

/* ---- quality_output.c: DIR/quality.csv and the PNGs -------------------------- */

typedef struct output {
    const char *dir;
    sw_context *ctx; /* for sw_write_png */
    FILE *csv;
    char csv_path[4200];
} output;

/* Creates DIR/quality.csv with its header line; dies when it cannot. */
void output_open(output *out, const char *dir);
/* Closes the CSV file; dies when it cannot be written. */
void output_close(output *out);
void output_csv(output *out, const char *table, const char *scene_name, const char *view,
                const char *renderer, const char *metric, double value);
/* DIR/NAME.png of 8-bit RGBA. */
void output_png(output *out, const char *name, const uint8_t *rgba, uint32_t w, uint32_t h);
/* A luminance image 0..255 as grey. */
void output_grey(output *out, const char *name, const double *lum, uint32_t w, uint32_t h);
/* A signed map of got - want over a dim copy of want. */
void output_error(output *out, const char *name, const double *got, const double *want,
                  uint32_t w, uint32_t h);

/* ---- quality.c: sizes, views and steps ---------------------------------------- */

#define MAX_AZ 19
#define MAX_REF_VIEWS 4

typedef struct config {
    int smoke;
    const char *out;
    uint32_t ball_n, slab_n, analytic_size, real_size, ml_n;
    analytic ball, slab;
    double az_step, az_last;   /* analytic azimuths 0..az_last */
    double analytic_ref_az[4]; /* reference on the analytic objects */
    unsigned analytic_ref_count;
    double brain_views[MAX_REF_VIEWS][2]; /* (az, el) against the reference */
    double ml_views[MAX_REF_VIEWS][2];
    unsigned nviews;
    double ref_step, exact_step;
    unsigned timing_views, warmup;
    double vp_shift, vp_pixel; /* see bench_vp_render_shifted */
} config;

/* ---- quality_scene.c: the volumes and their renderers ------------------------ */

typedef struct scene {
    const char *name;
    char about[200];
    uint32_t dims[3];
    uint8_t *data;
    bench_look look; /* VolPack's; shearwarp's options follow from it */
    int shaded;
    uint32_t w, h;
    double vp_shift[3];       /* voxels: VolPack's volume onto shearwarp's */
    double vp_pixel[2];       /* pixels: VolPack's picture onto shearwarp's */
    const double (*views)[2]; /* (az, el) against the reference */
    unsigned nviews;
    /* built by scene_open */
    sw_context *ctx;
    sw_volume *vol;
    sw_transfer *tf;
    sw_renderer *r[NMODES];
    bench_vp *vp;
} scene;

/* The four scenes of config c, each with every renderer made. */
void scene_open_all(const config *c, scene *ball, scene *slab, scene *brain, scene *ml);
void scene_close(scene *s);
/* The scene's look as shearwarp options, then the mode m (none if NULL). */
void scene_options(const scene *s, const mode *m, mode_options *o);
/* Render with renderer k (a mode or VolPack) into 8-bit RGBA; returns ms. */
double scene_render(scene *s, size_t k, double az, double el, uint8_t *rgba);

/* ---- quality_reference.c: the reference renders ------------------------------ */

typedef struct ref_job {
    const scene *s;
    double az, el;
    double step;
    int exact;   /* 1: ml_exact instead of tests/reference.c */
    double *lum; /* result, luminance 0..255 of the 8-bit image */
    uint8_t *rgba;
} ref_job;

#define REF_MAX_JOBS 32

/* Every render against the truth the runs will ask for; returns how many. */
size_t ref_plan(const config *c, const scene *ball, const scene *slab, const scene *brain,
                const scene *ml, ref_job jobs[REF_MAX_JOBS]);
/* Renders them all, one a core. */
void ref_run_all(ref_job *jobs, size_t n);
void ref_free(ref_job *jobs, size_t n);
/* The job of scene s at (az, el), of tests/reference.c or (exact) of
   ml_exact; NULL if there is none. */
ref_job *ref_find_kind(ref_job *jobs, size_t n, const scene *s, double az, double el,
                       int exact);
ref_job *ref_find(ref_job *jobs, size_t n, const scene *s, double az, double el);

/* ---- quality_run.c: the measurements ------------------------------------------ */

typedef struct analytic_row {
    double az;
    double psnr[NRENDERERS], max[NRENDERERS]; /* NAN where not measured */
} analytic_row;

#define NGEO 3
static const double GEO_AZ[NGEO] = {0.0, 45.0, 90.0};

typedef struct analytic_result {
    analytic_row rows[MAX_AZ];
    unsigned nrows;
    /* at GEO_AZ: centroid offset x, y (pixels) and size ratio against the
       exact image */
    double geo[NGEO][NRENDERERS][3];
    double spread[NRENDERERS]; /* largest per-pixel range over the azimuths */
    double worst_psnr[NRENDERERS], worst_max[NRENDERERS];
} analytic_result;

typedef struct jump_result {
    double across_max[NRENDERERS], across_mean[NRENDERERS]; /* 44.75 -> 45.25 */
    double same_max[NRENDERERS], same_mean[NRENDERERS];     /* 44.25 -> 44.75 */
    /* 44.75 -> 45.25 beyond what the reference changes: per pixel, the
       renderer's change minus the reference's (0 for the reference) */
    double excess_max[NRENDERERS], excess_mean[NRENDERERS];
} jump_result;

typedef struct real_result {
    double psnr[MAX_REF_VIEWS][NRENDERERS], ssim[MAX_REF_VIEWS][NRENDERERS];
    double mean_psnr[NRENDERERS], mean_ssim[NRENDERERS];
} real_result;

/* 1 and 2: every renderer against the exact image of an analytic object. */
void run_analytic(const config *c, scene *s, const analytic *an, ref_job *jobs, size_t njobs,
                  output *out, analytic_result *res);
/* 2: the change across the 45-degree switch on brainsmall. */
void run_jump(scene *s, ref_job *jobs, size_t njobs, output *out, jump_result *res);
/* 3: every renderer against the reference, or (exact) the exact picture. */
void run_real(scene *s, int exact, ref_job *jobs, size_t njobs, output *out, real_result *res);
/* 4: each renderer's mean frame time over a turn. */
void run_timing(const config *c, scene *s, output *out, double ms[NRENDERERS]);

/* ---- quality_project.c: the value projections ---------------------------------- */

/* Every projection's worst PSNR must reach this (--smoke; the full run's
   bars are in tests/test_project.c). */
#define PROJECT_SMOKE_PSNR 15.0

/* MIP, MinIP, mean and X-ray of brainsmall and the vessel phantom
   against the reference ray caster: prints the table, returns 1 when a
   PSNR falls below PROJECT_SMOKE_PSNR. */
int run_projections(const config *c, output *out);

/* ---- quality_print.c: the tables ---------------------------------------------- */

void print_analytic(const scene *s, const analytic_result *r);
void print_geometry(const analytic_result *r);
void print_invariance(const analytic_result *ball, const jump_result *j);
void print_real(const scene *s, int exact, double step, const real_result *r);
void print_modes(const scene *timed, const double ms[NRENDERERS], const analytic_result *ball,
                 const analytic_result *slab, const jump_result *j, const real_result *brain,
                 const real_result *ml, const real_result *ml_exact);

#endif
