/*
 * quality.c - how good the pictures are: each rendering mode of shearwarp,
 * and VolPack, against exact answers and against the reference ray caster
 * (issue 7).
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
 *   4. Per mode: the mean frame time over a turn of brainsmall (one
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
 * MODES below.
 *
 * Output: the tables on standard output, DIR/quality.csv (one value a
 * line), and PNGs of every compared image with signed error maps
 * (red: too bright, blue: too dark, 8x) in DIR (default
 * build/quality-results).
 */
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "../tests/reference.h"
#include "bench_volpack.h"
#include "tool_util.h"
#include "shearwarp.h"

#define BRAIN_PATH "/usr/share/doc/libvolpack1-dev/examples/brainsmall.den"
#define PI 3.14159265358979323846
#define PSNR_CAP 99.0         /* dB reported for identical images         */
#define ERR_GAIN 8.0          /* error maps: 32/255 of error is full red  */
#define SMOKE_PSNR_FLOOR 15.0 /* dB; the smoke sizes measure above 20     */

/* ---- rendering modes of shearwarp ---------------------------------------- */

/* One row of every table. apply() turns the defaults (sw_render_options_init
   plus the scene's look) into the mode; "default" leaves them alone. */
typedef struct mode {
    const char *name;
    const char *about;
    void (*apply)(sw_render_options *o);
} mode;

static void mode_default(sw_render_options *o)
{
    (void)o;
}
/* --quality fast; the other "fast, ..." modes start from it */
static void mode_fast(sw_render_options *o)
{
    o->slice_samples = 1;
}
static void mode_ruler(sw_render_options *o)
{
    mode_fast(o);
    o->composite = SW_COMPOSITE_RULER;
}

static void mode_float(sw_render_options *o)
{
    mode_fast(o);
    o->composite = SW_COMPOSITE_FLOAT;
}

static void mode_color_ruler(sw_render_options *o)
{
    o->composite = SW_COMPOSITE_COLOR_RULER;
}

static void mode_preint(sw_render_options *o)
{
    o->composite = SW_COMPOSITE_PREINTEGRATED;
}
static void mode_bilinear(sw_render_options *o)
{
    mode_fast(o);
    o->warp_filter = SW_WARP_BILINEAR;
}
static void mode_catmull_rom(sw_render_options *o)
{
    o->warp_filter = SW_WARP_CATMULL_ROM;
}
static void mode_slices2(sw_render_options *o)
{
    o->slice_samples = 2;
}
static void mode_slices4(sw_render_options *o)
{
    o->slice_samples = 4;
}
static void mode_super2(sw_render_options *o)
{
    o->supersample = 2;
}
static void mode_super2_fast(sw_render_options *o)
{
    mode_fast(o);
    o->supersample = 2;
}

static void mode_super3(sw_render_options *o)
{
    mode_fast(o);
    o->supersample = 3;
}
static void mode_sharp(sw_render_options *o)
{
    o->normals = SW_NORMALS_SHARP;
}
static void mode_blend(sw_render_options *o)
{
    o->axis_blend = 2.0;
}
static void mode_best(sw_render_options *o)
{
    o->supersample = 2;
    o->slice_samples = 2;
}

static const mode MODES[] = {
    {"default", "sw_render_options_init (samples between slices at oblique views)",
     mode_default},
    {"fast", "one sample a slice (--quality fast)", mode_fast},
    {"ruler", "fast, transparency ruler, classified at the voxels", mode_ruler},
    {"float", "fast, float over operator, classified at the voxels", mode_float},
    {"colruler", "colour ruler, classified after interpolation", mode_color_ruler},
    {"preint", "pre-integrated, classified after interpolation", mode_preint},
    {"bilinear", "fast with a bilinear warp (as VolPack's)", mode_bilinear},
    {"catrom", "default with the Catmull-Rom warp (--warp-filter catmull-rom)",
     mode_catmull_rom},
    {"slices2", "2 samples a slice (one interpolated between)", mode_slices2},
    {"slices4", "4 samples a slice (three interpolated between)", mode_slices4},
    {"super2", "default, intermediate image twice as fine (--quality high)", mode_super2},
    {"super2f", "fast, intermediate image twice as fine", mode_super2_fast},
    {"super3", "fast, intermediate image three times as fine", mode_super3},
    {"best", "super2 and slices2 at once (--quality best)", mode_best},
    {"sharp",
     "default, eighth-order normals (--normals sharp; the references' "
     "are central differences)",
     mode_sharp},
    {"blend", "default, blended across the axis switch (--axis-blend 2)", mode_blend},
};
#define NMODES (sizeof(MODES) / sizeof(MODES[0]))

/* Renderer columns: the modes, then VolPack, then the reference. */
#define R_VOLPACK NMODES
#define R_REF (NMODES + 1)
#define NRENDERERS (NMODES + 2)

static const char *renderer_name(size_t k)
{
    return k < NMODES ? MODES[k].name : k == R_VOLPACK ? "volpack" : "reference";
}

/* ---- small helpers -------------------------------------------------------- */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, size_t n)
{
    qsort(v, n, sizeof(double), cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* "az045", "az044.75", with "_el20" when the elevation is not 0. */
static void view_tag(char *buf, size_t len, double az, double el)
{
    int n;
    if (az == floor(az))
        n = snprintf(buf, len, "az%03d", (int)az);
    else
        n = snprintf(buf, len, "az%06.2f", az);
    if (el != 0.0 && n > 0 && (size_t)n < len)
        snprintf(buf + n, len - (size_t)n, "_el%d", (int)lround(el));
}

/* ---- image measures -------------------------------------------------------- */

/* Luminance 0..255 of 8-bit RGBA, Rec. 709 weights. */
static void luminance(const uint8_t *rgba, size_t npix, double *out)
{
    size_t i;
    for (i = 0; i < npix; i++)
        out[i] = 0.2126 * rgba[4 * i] + 0.7152 * rgba[4 * i + 1] + 0.0722 * rgba[4 * i + 2];
}

static double psnr(const double *a, const double *b, size_t n)
{
    double se = 0.0;
    size_t i;
    for (i = 0; i < n; i++)
        se += (a[i] - b[i]) * (a[i] - b[i]);
    if (se == 0.0)
        return PSNR_CAP;
    return fmin(PSNR_CAP, 10.0 * log10(255.0 * 255.0 / (se / (double)n)));
}

static double max_abs_diff(const double *a, const double *b, size_t n)
{
    double m = 0.0;
    size_t i;
    for (i = 0; i < n; i++)
        m = fmax(m, fabs(a[i] - b[i]));
    return m;
}

static double mean_abs_diff(const double *a, const double *b, size_t n)
{
    double s = 0.0;
    size_t i;
    for (i = 0; i < n; i++)
        s += fabs(a[i] - b[i]);
    return s / (double)n;
}

/* Where the image's weight sits: centroid (pixels from the top left
   corner) and radius of gyration, for checking that two renderers draw
   the same geometry. */
static void moments(const double *lum, uint32_t w, uint32_t h, double out[3])
{
    double m0 = 0, mx = 0, my = 0, mr = 0;
    uint32_t x, y;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            double v = lum[(size_t)y * w + x];
            m0 += v;
            mx += v * (x + 0.5);
            my += v * (y + 0.5);
        }
    if (!(m0 > 0)) {
        out[0] = out[1] = out[2] = NAN;
        return;
    }
    mx /= m0;
    my /= m0;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            double dx = x + 0.5 - mx, dy = y + 0.5 - my;
            mr += lum[(size_t)y * w + x] * (dx * dx + dy * dy);
        }
    out[0] = mx;
    out[1] = my;
    out[2] = sqrt(mr / m0);
}

/*
 * Mean SSIM (Wang, Bovik, Sheikh, Simoncelli 2004) of two luminance images
 * 0..255: 11x11 Gaussian windows of sigma 1.5, C1 = (0.01 * 255)^2,
 * C2 = (0.03 * 255)^2, averaged over the windows that fit inside the image
 * ("valid"); the filter is separable, so it is applied along x then y.
 */
#define SSIM_RADIUS 5
static double ssim(const double *a, const double *b, uint32_t w, uint32_t h)
{
    const double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
    double g[2 * SSIM_RADIUS + 1], gsum = 0.0, total = 0.0;
    double *rows[5];
    uint32_t x, y, vw, vh;
    int k, m;

    if (w < 2 * SSIM_RADIUS + 1 || h < 2 * SSIM_RADIUS + 1)
        return NAN;
    for (k = -SSIM_RADIUS; k <= SSIM_RADIUS; k++)
        gsum += g[k + SSIM_RADIUS] = exp(-(k * k) / (2.0 * 1.5 * 1.5));
    for (k = 0; k <= 2 * SSIM_RADIUS; k++)
        g[k] /= gsum;
    vw = w - 2 * SSIM_RADIUS;
    vh = h - 2 * SSIM_RADIUS;
    /* the five moments a, b, a^2, b^2, ab, filtered along x (vw x h) */
    for (m = 0; m < 5; m++)
        rows[m] = xmalloc((size_t)vw * h * sizeof(double));
    for (y = 0; y < h; y++)
        for (x = 0; x < vw; x++) {
            double s[5] = {0, 0, 0, 0, 0};
            for (k = 0; k <= 2 * SSIM_RADIUS; k++) {
                size_t i = (size_t)y * w + x + (size_t)k;
                s[0] += g[k] * a[i];
                s[1] += g[k] * b[i];
                s[2] += g[k] * a[i] * a[i];
                s[3] += g[k] * b[i] * b[i];
                s[4] += g[k] * a[i] * b[i];
            }
            for (m = 0; m < 5; m++)
                rows[m][(size_t)y * vw + x] = s[m];
        }
    for (y = 0; y < vh; y++)
        for (x = 0; x < vw; x++) {
            double mu_a = 0, mu_b = 0, aa = 0, bb = 0, ab = 0, va, vb, cov;
            for (k = 0; k <= 2 * SSIM_RADIUS; k++) {
                size_t i = (size_t)(y + (uint32_t)k) * vw + x;
                mu_a += g[k] * rows[0][i];
                mu_b += g[k] * rows[1][i];
                aa += g[k] * rows[2][i];
                bb += g[k] * rows[3][i];
                ab += g[k] * rows[4][i];
            }
            va = aa - mu_a * mu_a;
            vb = bb - mu_b * mu_b;
            cov = ab - mu_a * mu_b;
            total += ((2 * mu_a * mu_b + c1) * (2 * cov + c2)) /
                     ((mu_a * mu_a + mu_b * mu_b + c1) * (va + vb + c2));
        }
    for (m = 0; m < 5; m++)
        free(rows[m]);
    return total / ((double)vw * vh);
}

/* ---- output files -------------------------------------------------------- */

typedef struct output {
    const char *dir;
    sw_context *ctx; /* for sw_write_png */
    FILE *csv;
} output;

static void csv_value(output *out, const char *table, const char *scene, const char *view,
                      const char *renderer, const char *metric, double value)
{
    fprintf(out->csv, "%s,%s,%s,%s,%s,%.6g\n", table, scene, view, renderer, metric, value);
}

static void write_png(output *out, const char *name, const uint8_t *rgba, uint32_t w,
                      uint32_t h)
{
    char path[4200];
    snprintf(path, sizeof(path), "%s/%s.png", out->dir, name);
    if (sw_write_png(out->ctx, path, rgba, w, h, (size_t)w * 4, 0) != SW_OK)
        die("%s", sw_context_error(out->ctx));
}

static uint8_t byte_of(double v)
{
    return v <= 0.0 ? 0 : v >= 255.0 ? 255 : (uint8_t)lround(v);
}

/* A luminance image 0..255 as grey. */
static void write_grey(output *out, const char *name, const double *lum, uint32_t w, uint32_t h)
{
    size_t i, n = (size_t)w * h;
    uint8_t *img = xmalloc(4 * n);
    for (i = 0; i < n; i++) {
        img[4 * i] = img[4 * i + 1] = img[4 * i + 2] = byte_of(lum[i]);
        img[4 * i + 3] = 255;
    }
    write_png(out, name, img, w, h);
    free(img);
}

/* got - want, ERR_GAIN times: red where too bright, blue where too dark,
   over a dim copy of want so the error can be placed on the object. */
static void write_error(output *out, const char *name, const double *got, const double *want,
                        uint32_t w, uint32_t h)
{
    size_t i, n = (size_t)w * h;
    uint8_t *img = xmalloc(4 * n);
    for (i = 0; i < n; i++) {
        double e = (got[i] - want[i]) * ERR_GAIN, base = 0.25 * want[i];
        img[4 * i] = byte_of(base + (e > 0 ? e : 0));
        img[4 * i + 1] = byte_of(base);
        img[4 * i + 2] = byte_of(base + (e < 0 ? -e : 0));
        img[4 * i + 3] = 255;
    }
    write_png(out, name, img, w, h);
    free(img);
}

/* ---- views ---------------------------------------------------------------- */

/* R = Rz(roll) Rx(elevation) Ry(azimuth), as include/shearwarp.h defines a
   view (roll 0 here). */
static void rotation(double az, double el, double R[3][3])
{
    double a = az * PI / 180, e = el * PI / 180;
    double ca = cos(a), sa = sin(a), ce = cos(e), se = sin(e);
    R[0][0] = ca;
    R[0][1] = 0;
    R[0][2] = sa;
    R[1][0] = se * sa;
    R[1][1] = ce;
    R[1][2] = -se * ca;
    R[2][0] = -ce * sa;
    R[2][1] = se;
    R[2][2] = ce * ca;
}

/*
 * The ray of pixel (px, py) at zoom 1, in voxel units about the volume's
 * centre: eye = ((px + 1/2 - W/2) / s, -(py + 1/2 - H/2) / s, 0), s =
 * min(W, H) / |dims| (the bounding sphere fits the smaller side); object =
 * F R^T eye with F = diag(1, -1, -1); the ray runs along eye -z. Spacing 1.
 */
static void pixel_ray(const double R[3][3], const uint32_t dims[3], uint32_t w, uint32_t h,
                      uint32_t px, uint32_t py, double o[3], double d[3])
{
    double diag =
        sqrt((double)dims[0] * dims[0] + (double)dims[1] * dims[1] + (double)dims[2] * dims[2]);
    double s = (w < h ? w : h) / diag;
    double ex = (px + 0.5 - w * 0.5) / s, ey = -(py + 0.5 - h * 0.5) / s;
    int a;
    for (a = 0; a < 3; a++) {
        double flip = a == 0 ? 1.0 : -1.0;
        o[a] = flip * (R[0][a] * ex + R[1][a] * ey);
        d[a] = flip * -R[2][a];
    }
}

/* ---- analytic objects -------------------------------------------------------- */

typedef enum shape { SHAPE_BALL, SHAPE_SLAB } shape;

typedef struct analytic {
    shape kind;
    double radius;  /* ball: R, to the middle of the edge              */
    double half[3]; /* slab: half sizes along x, y, z, to the middle   */
    double edge;    /* w: width of the raised-cosine edge, voxels      */
    double opacity; /* O: opacity of value 200 over one voxel length   */
} analytic;

/* The edge profile at distance u from the middle of the edge (u < 0
   inside): 1, then 0.5 (1 - sin(pi u / w)) for |u| < w/2, then 0. */
static double edge_profile(double u, double w)
{
    if (u <= -0.5 * w)
        return 1.0;
    if (u >= 0.5 * w)
        return 0.0;
    return 0.5 * (1.0 - sin(PI * u / w));
}

/* s(p), p in voxels about the centre; *flat is set when s is the same
   all around p (1 or 0), so that a piece of a ray needs no quadrature. */
static double analytic_s(const analytic *an, const double p[3], int *flat)
{
    double s = 1.0;
    int a, edgy = 0;
    if (an->kind == SHAPE_BALL) {
        double u = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - an->radius;
        s = edge_profile(u, an->edge);
        edgy = fabs(u) < 0.5 * an->edge;
    } else {
        for (a = 0; a < 3; a++) {
            double u = fabs(p[a]) - an->half[a];
            s *= edge_profile(u, an->edge);
            edgy |= fabs(u) < 0.5 * an->edge;
        }
        if (s == 0.0)
            edgy = 0;
    }
    *flat = !edgy;
    return s;
}

/* The parameters t along o + t d (|d| = 1) where s changes form, sorted;
   the first and last bound the object. Returns how many (0: missed). */
#define MAX_BREAKS 16
static int analytic_breaks(const analytic *an, const double o[3], const double d[3],
                           double t[MAX_BREAKS])
{
    int n = 0, a, i, j;
    double lo = -1e300, hi = 1e300;
    if (an->kind == SHAPE_BALL) {
        double od = o[0] * d[0] + o[1] * d[1] + o[2] * d[2];
        double b2 = o[0] * o[0] + o[1] * o[1] + o[2] * o[2] - od * od;
        double rr[2] = {an->radius + 0.5 * an->edge, an->radius - 0.5 * an->edge};
        for (i = 0; i < 2; i++)
            if (rr[i] > 0 && rr[i] * rr[i] > b2) {
                double q = sqrt(rr[i] * rr[i] - b2);
                t[n++] = -od - q;
                t[n++] = -od + q;
            }
    } else {
        for (a = 0; a < 3; a++) {
            double outer = an->half[a] + 0.5 * an->edge, inner = an->half[a] - 0.5 * an->edge;
            if (fabs(d[a]) < 1e-12) {
                if (fabs(o[a]) >= outer)
                    return 0;
                continue;
            }
            {
                double t0 = (-outer - o[a]) / d[a], t1 = (outer - o[a]) / d[a];
                if (t0 > t1) {
                    double s = t0;
                    t0 = t1;
                    t1 = s;
                }
                lo = fmax(lo, t0);
                hi = fmin(hi, t1);
                t[n++] = t0;
                t[n++] = t1;
                t[n++] = (-inner - o[a]) / d[a];
                t[n++] = (inner - o[a]) / d[a];
            }
        }
        if (!(lo < hi))
            return 0;
        /* keep what lies inside [lo, hi] */
        for (i = j = 0; i < n; i++)
            if (t[i] >= lo && t[i] <= hi)
                t[j++] = t[i];
        n = j;
    }
    /* insertion sort: at most 12 */
    for (i = 1; i < n; i++)
        for (j = i; j > 0 && t[j - 1] > t[j]; j--) {
            double s = t[j];
            t[j] = t[j - 1];
            t[j - 1] = s;
        }
    return n;
}

/* The optical depth of one ray: 5-point Gauss-Legendre on pieces of at
   most 1/4 voxel between the breaks; constant pieces exactly. */
static double analytic_depth(const analytic *an, const double o[3], const double d[3])
{
    static const double node[5] = {0.0, -0.5384693101056831, 0.5384693101056831,
                                   -0.9061798459386640, 0.9061798459386640};
    static const double weight[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                     0.2369268850561891, 0.2369268850561891};
    double t[MAX_BREAKS], depth = 0.0;
    int n = analytic_breaks(an, o, d, t), i, k, q;

    for (i = 0; i + 1 < n; i++) {
        double a = t[i], b = t[i + 1], p[3];
        int flat, pieces, c;
        double s;
        if (!(b > a))
            continue;
        for (c = 0; c < 3; c++)
            p[c] = o[c] + 0.5 * (a + b) * d[c];
        s = analytic_s(an, p, &flat);
        if (flat) {
            depth += (b - a) * -log1p(-an->opacity * s);
            continue;
        }
        pieces = (int)ceil((b - a) / 0.25);
        for (k = 0; k < pieces; k++) {
            double pa = a + (b - a) * k / pieces, pb = a + (b - a) * (k + 1) / pieces;
            double mid = 0.5 * (pa + pb), half = 0.5 * (pb - pa), sum = 0.0;
            for (q = 0; q < 5; q++) {
                double tq = mid + half * node[q];
                for (c = 0; c < 3; c++)
                    p[c] = o[c] + tq * d[c];
                sum += weight[q] * -log1p(-an->opacity * analytic_s(an, p, &flat));
            }
            depth += half * sum;
        }
    }
    return depth;
}

/* The exact image, luminance 0..255 (white over black: 255 alpha). */
static void analytic_image(const analytic *an, const uint32_t dims[3], double az, double el,
                           uint32_t w, uint32_t h, double *lum)
{
    double R[3][3], o[3], d[3];
    uint32_t px, py;
    rotation(az, el, R);
    for (py = 0; py < h; py++)
        for (px = 0; px < w; px++) {
            pixel_ray(R, dims, w, h, px, py, o, d);
            lum[(size_t)py * w + px] = 255.0 * -expm1(-analytic_depth(an, o, d));
        }
}

/* Sample the object at the voxel centres: value 200 s, rounded. */
static uint8_t *analytic_volume(const analytic *an, const uint32_t dims[3])
{
    uint8_t *v = xmalloc((size_t)dims[0] * dims[1] * dims[2]);
    uint32_t x, y, z;
    size_t i = 0;
    for (z = 0; z < dims[2]; z++)
        for (y = 0; y < dims[1]; y++)
            for (x = 0; x < dims[0]; x++) {
                double p[3] = {x - (dims[0] - 1) * 0.5, y - (dims[1] - 1) * 0.5,
                               z - (dims[2] - 1) * 0.5};
                int flat;
                v[i++] = (uint8_t)lround(200.0 * analytic_s(an, p, &flat));
            }
    return v;
}

/* ---- real volumes ---------------------------------------------------------- */

static uint8_t *load_brainsmall(uint32_t dims[3])
{
    FILE *f = fopen(BRAIN_PATH, "rb");
    size_t n = 128u * 128u * 84u;
    uint8_t *v;
    if (f == NULL)
        die("cannot open %s (Debian package libvolpack1-dev)", BRAIN_PATH);
    v = xmalloc(n);
    if (fseek(f, 62, SEEK_SET) != 0 || fread(v, 1, n, f) != n)
        die("cannot read %s", BRAIN_PATH);
    fclose(f);
    dims[0] = 128;
    dims[1] = 128;
    dims[2] = 84;
    return v;
}

/*
 * The Marschner-Lobb signal (1994), fM = 6, alpha = 0.25:
 *     rho(x, y, z) = (1 - sin(pi z / 2) + alpha (1 + rho_r(sqrt(x^2 + y^2))))
 *                    / (2 (1 + alpha)),   rho_r(r) = cos(2 pi fM cos(pi r / 2)),
 * in [0, 1] over [-1, 1]^3, sampled at n^3 points including the faces,
 * times 255. Its z runs up the screen (against the volume's y, which runs
 * down) and its y away from the viewer at azimuth 0.
 */
static uint8_t *marschner_lobb(uint32_t n, uint32_t dims[3])
{
    const double fm = 6.0, alpha = 0.25;
    uint8_t *v = xmalloc((size_t)n * n * n);
    uint32_t i, j, k;
    size_t idx = 0;
    for (k = 0; k < n; k++)
        for (j = 0; j < n; j++)
            for (i = 0; i < n; i++) {
                double x = -1.0 + 2.0 * i / (n - 1), y = -1.0 + 2.0 * k / (n - 1),
                       z = 1.0 - 2.0 * j / (n - 1);
                double rr = cos(2 * PI * fm * cos(PI * sqrt(x * x + y * y) / 2));
                double rho = (1 - sin(PI * z / 2) + alpha * (1 + rr)) / (2 * (1 + alpha));
                v[idx++] = (uint8_t)lround(255.0 * fmin(1.0, fmax(0.0, rho)));
            }
    dims[0] = dims[1] = dims[2] = n;
    return v;
}

/* rho and its gradient (per unit of x, y, z) at a point of [-1, 1]^3. */
static double ml_rho(const double q[3], double g[3])
{
    const double fm = 6.0, alpha = 0.25, k = 1.0 / (2 * (1 + alpha));
    double r = sqrt(q[0] * q[0] + q[1] * q[1]);
    double inner = 2 * PI * fm * cos(PI * r / 2);
    double drho_dr = k * alpha * sin(inner) * 2 * PI * fm * sin(PI * r / 2) * (PI / 2);
    g[0] = r > 0 ? drho_dr * q[0] / r : 0.0;
    g[1] = r > 0 ? drho_dr * q[1] / r : 0.0;
    g[2] = -k * (PI / 2) * cos(PI * q[2] / 2);
    return k * (1 - sin(PI * q[2] / 2) + alpha * (1 + cos(inner)));
}

/*
 * The exact picture of the Marschner-Lobb volume: rays through the
 * continuous signal (cut at the cube), the transfer function applied to
 * 255 rho at every sample (classification after interpolation, without
 * interpolation), normals from the analytic gradient, the shading and
 * compositing of tests/reference.c (two-sided Blinn-Phong, its cap on a
 * sample's opacity, the exact exponential of each step, no early
 * termination). Writes premultiplied RGBA, 4 doubles a pixel.
 */
static void ml_exact(const sw_transfer *tf, const sw_render_options *o, uint32_t n, double az,
                     double el, uint32_t w, uint32_t h, double step, double *rgba)
{
    const uint32_t dims[3] = {n, n, n};
    const double half = (n - 1) * 0.5; /* voxels from the centre to a face */
    const double cap = reference_voxel_opacity_cap(o);
    double R[3][3], light[3], hv[3], len;
    uint32_t px, py;
    int a;

    rotation(az, el, R);
    len = sqrt(o->lights[0][0] * o->lights[0][0] + o->lights[0][1] * o->lights[0][1] +
               o->lights[0][2] * o->lights[0][2]);
    for (a = 0; a < 3; a++)
        light[a] = o->lights[0][a] / len;
    hv[0] = light[0];
    hv[1] = light[1];
    hv[2] = light[2] + 1.0;
    len = sqrt(hv[0] * hv[0] + hv[1] * hv[1] + hv[2] * hv[2]);
    for (a = 0; a < 3; a++)
        hv[a] /= len;
    for (py = 0; py < h; py++)
        for (px = 0; px < w; px++) {
            double org[3], d[3], t0 = -1e300, t1 = 1e300, t, T = 1.0, col = 0.0;
            double *out = rgba + 4 * ((size_t)py * w + px);
            pixel_ray(R, dims, w, h, px, py, org, d);
            for (a = 0; a < 3; a++) {
                if (fabs(d[a]) < 1e-15) {
                    if (fabs(org[a]) > half)
                        t0 = 1e300;
                    continue;
                }
                {
                    double ta = (-half - org[a]) / d[a], tb = (half - org[a]) / d[a];
                    if (ta > tb) {
                        double sw = ta;
                        ta = tb;
                        tb = sw;
                    }
                    t0 = fmax(t0, ta);
                    t1 = fmin(t1, tb);
                }
            }
            for (t = t0 + 0.5 * step; t < t1; t += step) {
                /* volume (x, y down, z away) -> signal (x, y away, z up) */
                double q[3], g[3], gi[3], rgba_tf[4], alpha, sigma, tau, shade;
                double nw[3], ne[3], nl;
                q[0] = (org[0] + t * d[0]) / half;
                q[1] = (org[2] + t * d[2]) / half;
                q[2] = -(org[1] + t * d[1]) / half;
                {
                    double rho = ml_rho(q, g);
                    /* gradient in data units per voxel along x, y, z of the volume */
                    gi[0] = 255.0 * g[0] / half;
                    gi[1] = -255.0 * g[2] / half;
                    gi[2] = 255.0 * g[1] / half;
                    sw_transfer_eval(tf, 255.0 * rho, rgba_tf);
                }
                alpha =
                    rgba_tf[3] * sw_transfer_gradient_factor(
                                     tf, sqrt(gi[0] * gi[0] + gi[1] * gi[1] + gi[2] * gi[2]));
                if (!(alpha > o->min_opacity))
                    continue;
                alpha = fmin(alpha, cap);
                sigma = -log(1.0 - alpha);
                /* the outward normal, as the reference takes it */
                nw[0] = -gi[0];
                nw[1] = gi[1];
                nw[2] = gi[2];
                for (a = 0; a < 3; a++)
                    ne[a] = R[a][0] * nw[0] + R[a][1] * nw[1] + R[a][2] * nw[2];
                len = sqrt(ne[0] * ne[0] + ne[1] * ne[1] + ne[2] * ne[2]);
                if (o->shading && len > 1e-9) {
                    double nd, nh;
                    for (a = 0; a < 3; a++)
                        ne[a] /= ne[2] < 0 ? -len : len;
                    nd = ne[0] * light[0] + ne[1] * light[1] + ne[2] * light[2];
                    nh = ne[0] * hv[0] + ne[1] * hv[1] + ne[2] * hv[2];
                    shade = o->ambient;
                    nl = 0.0;
                    if (nd > 0) {
                        shade += o->diffuse * nd;
                        if (nh > 0)
                            nl = o->specular * pow(nh, o->shininess);
                    }
                    shade = rgba_tf[0] * shade + nl; /* white: one channel does */
                } else {
                    shade = rgba_tf[0] * (o->shading ? o->ambient + o->diffuse : 1.0);
                }
                tau = exp(-sigma * step);
                col += T * (1.0 - tau) * shade;
                T *= tau;
            }
            out[0] = out[1] = out[2] = col;
            out[3] = 1.0 - T;
        }
}

/* ---- scenes and their renderers -------------------------------------------- */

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

static bench_ramp ramp2(int x0, float y0, int x1, float y1)
{
    bench_ramp r;
    memset(&r, 0, sizeof(r));
    r.count = 2;
    r.x[0] = x0;
    r.y[0] = y0;
    r.x[1] = x1;
    r.y[1] = y1;
    return r;
}

/* VolPack's example material, light and gradient ramp, as the bench. */
static bench_look look_shaded(void)
{
    bench_look l = bench_example_look();
    l.max_opacity = 0.999; /* early termination not counted against either */
    return l;
}

/* Unshaded for VolPack: ambient 1, nothing else, so its colour is the
   material's white and its image the alpha. */
static bench_look look_unshaded(double opacity)
{
    bench_look l;
    memset(&l, 0, sizeof(l));
    l.min_opacity = 0.001;
    l.max_opacity = 0.999;
    l.ambient = 1.0;
    l.shininess = 1.0;
    l.light[2] = 1.0;
    l.density.count = 3;
    l.density.x[0] = 0;
    l.density.y[0] = 0.0f;
    l.density.x[1] = 200;
    l.density.y[1] = (float)opacity;
    l.density.x[2] = 255;
    l.density.y[2] = (float)opacity;
    l.gradient = ramp2(0, 1.0f, 221, 1.0f);
    return l;
}

static void sw_check(sw_context *ctx, sw_status st, const char *what)
{
    if (st != SW_OK)
        die("shearwarp %s: %s", what, sw_context_error(ctx));
}

/* The scene's look as shearwarp options, then the mode. One thread: the
   images do not depend on it and the times compare like with like. */
static void scene_options(const scene *s, const mode *m, sw_render_options *o)
{
    const bench_look *l = &s->look;
    sw_render_options_init(o);
    o->min_opacity = l->min_opacity;
    o->max_opacity = l->max_opacity;
    o->shading = s->shaded;
    o->nlights = 1;
    memcpy(o->lights[0], l->light, sizeof(l->light));
    o->ambient = l->ambient;
    o->diffuse = l->diffuse;
    o->specular = l->specular;
    o->shininess = l->shininess;
    o->background[0] = o->background[1] = o->background[2] = 0.0;
    o->threads = 1;
    if (m != NULL)
        m->apply(o);
}

static void scene_open(scene *s)
{
    sw_volume_desc d;
    char err[256];
    double nm, cm;
    unsigned i;
    size_t k;

    if (sw_context_create(NULL, &s->ctx) != SW_OK)
        die("cannot create a shearwarp context");
    sw_volume_desc_init(&d);
    memcpy(d.dims, s->dims, sizeof(d.dims));
    sw_check(s->ctx, sw_volume_create(s->ctx, &d, s->data, &s->vol), "volume");
    sw_check(s->ctx, sw_transfer_create(s->ctx, &s->tf), "transfer");
    for (i = 0; i < s->look.density.count; i++)
        sw_check(s->ctx,
                 sw_transfer_add_opacity(s->tf, s->look.density.x[i], s->look.density.y[i]),
                 "opacity");
    for (i = 0; i < s->look.gradient.count; i++)
        sw_check(s->ctx,
                 sw_transfer_add_gradient(s->tf, s->look.gradient.x[i], s->look.gradient.y[i]),
                 "gradient");
    for (k = 0; k < NMODES; k++) {
        sw_render_options o;
        scene_options(s, &MODES[k], &o);
        sw_check(s->ctx, sw_renderer_create(s->ctx, s->vol, s->tf, &o, &s->r[k]),
                 MODES[k].name);
    }
    if (bench_vp_create(s->data, s->dims, &s->look, s->w, s->h, &s->vp, &nm, &cm, err,
                        sizeof(err)) != 0)
        die("%s: %s", s->name, err);
}

static void scene_close(scene *s)
{
    size_t k;
    bench_vp_destroy(s->vp);
    for (k = 0; k < NMODES; k++)
        sw_renderer_destroy(s->r[k]);
    sw_transfer_destroy(s->tf);
    sw_volume_destroy(s->vol);
    sw_context_destroy(s->ctx);
    free(s->data);
    s->data = NULL;
}

/* Render with renderer k (a mode or VolPack) into 8-bit RGBA; returns ms. */
static double scene_render(scene *s, size_t k, double az, double el, uint8_t *rgba)
{
    double t0 = now_ms(), t;
    size_t i, n = (size_t)s->w * s->h;
    if (k < NMODES) {
        sw_view v;
        sw_view_init(&v);
        v.azimuth = az;
        v.elevation = el;
        sw_check(s->ctx, sw_render(s->r[k], &v, s->w, s->h, rgba, (size_t)s->w * 4),
                 MODES[k].name);
        return now_ms() - t0;
    }
    {
        char err[256];
        /* VolPack writes RGB; spread it in place from the back */
        if (bench_vp_render_shifted(s->vp, az, el, s->vp_shift, s->vp_pixel, rgba, err,
                                    sizeof(err)) != 0)
            die("%s", err);
        t = now_ms() - t0;
        for (i = n; i-- > 0;) {
            uint8_t r = rgba[3 * i], g = rgba[3 * i + 1], b = rgba[3 * i + 2];
            rgba[4 * i] = r;
            rgba[4 * i + 1] = g;
            rgba[4 * i + 2] = b;
            rgba[4 * i + 3] = 255;
        }
    }
    return t;
}

/* ---- reference renders, two at a time or one a core -------------------------- */

typedef struct ref_job {
    const scene *s;
    double az, el;
    double step;
    int exact;   /* 1: ml_exact instead of tests/reference.c */
    double *lum; /* result, luminance 0..255 of the 8-bit image */
    uint8_t *rgba;
} ref_job;

typedef struct ref_queue {
    ref_job *jobs;
    size_t n, next;
    pthread_mutex_t lock;
} ref_queue;

static void ref_run(ref_job *j)
{
    size_t n = (size_t)j->s->w * j->s->h;
    double *ref = xmalloc(4 * n * sizeof(double));
    sw_render_options o;
    sw_view v;
    scene_options(j->s, NULL, &o);
    sw_view_init(&v);
    v.azimuth = j->az;
    v.elevation = j->el;
    if (j->exact)
        ml_exact(j->s->tf, &o, j->s->dims[0], j->az, j->el, j->s->w, j->s->h, j->step, ref);
    else if (reference_render(j->s->vol, j->s->tf, &o, &v, j->s->w, j->s->h, j->step, ref) != 0)
        die("reference: out of memory");
    reference_to_rgba8(ref, (uint32_t)n, o.background, j->rgba);
    luminance(j->rgba, n, j->lum);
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

static void ref_run_all(ref_job *jobs, size_t n)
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

static ref_job *ref_find_kind(ref_job *jobs, size_t n, const scene *s, double az, double el,
                              int exact)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (jobs[i].s == s && jobs[i].az == az && jobs[i].el == el && jobs[i].exact == exact)
            return &jobs[i];
    return NULL;
}

static ref_job *ref_find(ref_job *jobs, size_t n, const scene *s, double az, double el)
{
    return ref_find_kind(jobs, n, s, az, el, 0);
}

/* ---- configuration ------------------------------------------------------------ */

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

/* ---- results --------------------------------------------------------------------- */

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

/* ---- 1 and 2: analytic objects ---------------------------------------------------- */

static void run_analytic(const config *c, scene *s, const analytic *an, ref_job *jobs,
                         size_t njobs, output *out, analytic_result *res)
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
        write_grey(out, name, exact, s->w, s->h);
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
                luminance(rgba, n, lum);
            }
            row->psnr[k] = psnr(lum, exact, n);
            row->max[k] = max_abs_diff(lum, exact, n);
            for (g = 0; g < NGEO; g++)
                if (az == GEO_AZ[g]) {
                    double mine[3], want[3];
                    moments(lum, s->w, s->h, mine);
                    moments(exact, s->w, s->h, want);
                    res->geo[g][k][0] = mine[0] - want[0];
                    res->geo[g][k][1] = mine[1] - want[1];
                    res->geo[g][k][2] = mine[2] / want[2];
                }
            res->worst_psnr[k] = fmin(res->worst_psnr[k], row->psnr[k]);
            res->worst_max[k] = fmax(res->worst_max[k], row->max[k]);
            csv_value(out, "analytic", s->name, tag, renderer_name(k), "psnr", row->psnr[k]);
            csv_value(out, "analytic", s->name, tag, renderer_name(k), "max", row->max[k]);
            snprintf(name, sizeof(name), "%s_%s_%s", s->name, tag, renderer_name(k));
            write_png(out, name, rgba, s->w, s->h);
            snprintf(name, sizeof(name), "%s_%s_%s_err", s->name, tag, renderer_name(k));
            write_error(out, name, lum, exact, s->w, s->h);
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
            csv_value(out, "invariance", s->name, "all", renderer_name(k), "spread_max", m);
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

/* ---- 2: the 45-degree switch on brainsmall ------------------------------------------- */

static void run_jump(scene *s, ref_job *jobs, size_t njobs, output *out, jump_result *res)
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
                luminance(rgba, n, lum[v]);
            }
            have[v] = 1;
            snprintf(name, sizeof(name), "%s_%s_%s", s->name, tag, renderer_name(k));
            write_png(out, name, rgba, s->w, s->h);
        }
        res->same_max[k] = res->same_mean[k] = NAN;
        res->across_max[k] = res->across_mean[k] = NAN;
        res->excess_max[k] = res->excess_mean[k] = NAN;
        if (have[0] && have[1]) {
            res->same_max[k] = max_abs_diff(lum[0], lum[1], n);
            res->same_mean[k] = mean_abs_diff(lum[0], lum[1], n);
            csv_value(out, "invariance", s->name, "44.25-44.75", renderer_name(k), "max",
                      res->same_max[k]);
            csv_value(out, "invariance", s->name, "44.25-44.75", renderer_name(k), "mean",
                      res->same_mean[k]);
        }
        if (have[1] && have[2]) {
            res->across_max[k] = max_abs_diff(lum[1], lum[2], n);
            res->across_mean[k] = mean_abs_diff(lum[1], lum[2], n);
            csv_value(out, "invariance", s->name, "44.75-45.25", renderer_name(k), "max",
                      res->across_max[k]);
            csv_value(out, "invariance", s->name, "44.75-45.25", renderer_name(k), "mean",
                      res->across_mean[k]);
            snprintf(name, sizeof(name), "%s_jump45_%s", s->name, renderer_name(k));
            write_error(out, name, lum[2], lum[1], s->w, s->h);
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
            csv_value(out, "invariance", s->name, "44.75-45.25 beyond reference",
                      renderer_name(k), "max", worst);
            csv_value(out, "invariance", s->name, "44.75-45.25 beyond reference",
                      renderer_name(k), "mean", res->excess_mean[k]);
        }
    }
    for (v = 0; v < 3; v++)
        free(lum[v]);
    free(rgba);
}

/* ---- 3: real data against the reference -------------------------------------------------- */

/* Every renderer against the truth: the reference ray caster, or with
   exact set the exact picture (ml_exact), against which the reference is
   measured too. */
static void run_real(scene *s, int exact, ref_job *jobs, size_t njobs, output *out,
                     real_result *res)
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
        write_png(out, name, j->rgba, s->w, s->h);
        for (k = 0; k <= last; k++) {
            if (k == R_REF) {
                memcpy(lum, ref->lum, n * sizeof(double));
                memcpy(rgba, ref->rgba, 4 * n);
            } else {
                scene_render(s, k, az, el, rgba);
                luminance(rgba, n, lum);
            }
            res->psnr[v][k] = psnr(lum, j->lum, n);
            res->ssim[v][k] = ssim(lum, j->lum, s->w, s->h);
            res->mean_psnr[k] += res->psnr[v][k] / s->nviews;
            res->mean_ssim[k] += res->ssim[v][k] / s->nviews;
            csv_value(out, table, s->name, tag, renderer_name(k), "psnr", res->psnr[v][k]);
            csv_value(out, table, s->name, tag, renderer_name(k), "ssim", res->ssim[v][k]);
            if (k != R_REF) {
                snprintf(name, sizeof(name), "%s_%s_%s", s->name, tag, renderer_name(k));
                write_png(out, name, rgba, s->w, s->h);
            }
            snprintf(name, sizeof(name), "%s_%s_%s_%serr", s->name, tag, renderer_name(k),
                     exact ? "exact" : "");
            write_error(out, name, lum, j->lum, s->w, s->h);
        }
        if (!exact)
            res->psnr[v][R_REF] = res->ssim[v][R_REF] = NAN;
    }
    if (!exact)
        res->mean_psnr[R_REF] = res->mean_ssim[R_REF] = NAN;
    free(lum);
    free(rgba);
}

/* ---- 4: frame times -------------------------------------------------------------------------
 */

/* Each renderer's mean frame time over a turn (azimuth 360 i / views,
   elevation 20): the time a turn takes, which a median would misstate for
   the default, whose cost depends on the view (samples between slices at
   oblique views only). Each view's time is the median of TIMING_TURNS
   turns, against the machine's noise; the renderers take turns frame by
   frame, the order rotating. */
#define TIMING_TURNS 3
static void run_timing(const config *c, scene *s, output *out, double ms[NRENDERERS])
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
        csv_value(out, "time", s->name, "turn", renderer_name(k), "mean_ms", ms[k]);
    }
    ms[R_REF] = NAN;
    free(t);
    free(rgba);
}

/* ---- printing
 * ---------------------------------------------------------------------------------- */

/* "%*.*f" or "-" when the value was not measured. */
static void cell(double v, int width, int prec)
{
    if (isnan(v))
        printf("%*s", width, "-");
    else
        printf("%*.*f", width, prec, v);
}

static void print_analytic(const scene *s, const analytic *an, const analytic_result *r)
{
    size_t k;
    unsigned i;
    (void)an;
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

static void print_geometry(const analytic_result *r)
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

static void print_invariance(const analytic_result *ball, const jump_result *j)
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

static void print_real(const scene *s, int exact, double step, const real_result *r)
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

static void print_modes(const scene *timed, const double ms[NRENDERERS],
                        const analytic_result *ball, const analytic_result *slab,
                        const jump_result *j, const real_result *brain, const real_result *ml,
                        const real_result *ml_exact)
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
           "lowest on it, and blur and darkness raise it; see README.md)\n",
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
        printf("  %-10s %s\n", MODES[k].name, MODES[k].about);
    printf("  %-10s %s\n", "volpack",
           "VolPack 1.0 (Debian libvolpack.a) through bench_volpack.c");
    printf("  %-10s %s\n", "reference",
           "tests/reference.c: classified at the voxels, trilinear, opacity capped as the "
           "renderer's");
}

/* ---- checks of --smoke
 * --------------------------------------------------------------------------- */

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

/* ---- main
 * ----------------------------------------------------------------------------------------- */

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

int main(int argc, char **argv)
{
    config c;
    scene ball, slab, brain, ml;
    scene *all[4] = {&ball, &slab, &brain, &ml};
    analytic_result ball_res, slab_res;
    jump_result jump;
    real_result brain_res, ml_res, ml_exact_res;
    double ms[NRENDERERS], t0 = now_ms();
    ref_job jobs[32];
    size_t njobs = 0, i;
    const char *out_dir = NULL;
    double vp_shift = NAN, vp_pixel = NAN;
    int smoke = 0, a;
    output out;
    char path[4200];

    tool_name = "quality";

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
    config_init(&c, smoke);
    if (out_dir != NULL)
        c.out = out_dir;
    if (!isnan(vp_shift)) {
        c.vp_shift = vp_shift;
        c.vp_pixel = vp_pixel;
    }
    mkdir_p(c.out);
    memset(&out, 0, sizeof(out));
    out.dir = c.out;
    if (sw_context_create(NULL, &out.ctx) != SW_OK)
        die("cannot create a shearwarp context");
    snprintf(path, sizeof(path), "%s/quality.csv", c.out);
    out.csv = fopen(path, "w");
    if (out.csv == NULL)
        die("cannot create %s", path);
    fprintf(out.csv, "table,scene,view,renderer,metric,value\n");

    /* scenes */
    memset(all[0], 0, sizeof(scene));
    memset(all[1], 0, sizeof(scene));
    memset(all[2], 0, sizeof(scene));
    memset(all[3], 0, sizeof(scene));
    ball.name = "ball";
    ball.dims[0] = ball.dims[1] = ball.dims[2] = c.ball_n;
    ball.data = analytic_volume(&c.ball, ball.dims);
    ball.look = look_unshaded(c.ball.opacity);
    snprintf(ball.about, sizeof(ball.about),
             "%u^3, radius %g, raised-cosine edge %g voxels, opacity %g a voxel, "
             "unshaded, %ux%u",
             c.ball_n, c.ball.radius, c.ball.edge, c.ball.opacity, c.analytic_size,
             c.analytic_size);
    slab.name = "slab";
    slab.dims[0] = slab.dims[1] = slab.dims[2] = c.slab_n;
    slab.data = analytic_volume(&c.slab, slab.dims);
    slab.look = look_unshaded(c.slab.opacity);
    snprintf(slab.about, sizeof(slab.about),
             "%u^3, box %gx%gx%g (z the thin side, facing azimuth 0), edge %g voxels, "
             "opacity %g, unshaded, %ux%u",
             c.slab_n, 2 * c.slab.half[0], 2 * c.slab.half[1], 2 * c.slab.half[2], c.slab.edge,
             c.slab.opacity, c.analytic_size, c.analytic_size);
    ball.w = ball.h = slab.w = slab.h = c.analytic_size;
    brain.name = "brainsmall";
    brain.data = load_brainsmall(brain.dims);
    brain.look = look_shaded();
    brain.look.density.count = 3;
    brain.look.density.x[0] = 0;
    brain.look.density.y[0] = 0.0f;
    brain.look.density.x[1] = 24;
    brain.look.density.y[1] = 1.0f;
    brain.look.density.x[2] = 255;
    brain.look.density.y[2] = 1.0f;
    brain.shaded = 1;
    brain.w = brain.h = c.real_size;
    snprintf(brain.about, sizeof(brain.about),
             "128x128x84 MRI, the bench's look (density 0:0 24:1, gradient 5:0 20:1, "
             "min opacity 0.05), max opacity 0.999, shaded, %ux%u",
             c.real_size, c.real_size);
    ml.name = "ml";
    ml.data = marschner_lobb(c.ml_n, ml.dims);
    ml.look = look_shaded();
    /* a tent on the isovalue, so that the picture is the isosurface and
       not the faces where the cube cuts the solid (whose shading hangs on
       each renderer's gradients at the faces) */
    ml.look.density.count = 5;
    ml.look.density.x[0] = 0;
    ml.look.density.y[0] = 0.0f;
    ml.look.density.x[1] = 115;
    ml.look.density.y[1] = 0.0f;
    ml.look.density.x[2] = 128;
    ml.look.density.y[2] = 1.0f;
    ml.look.density.x[3] = 140;
    ml.look.density.y[3] = 0.0f;
    ml.look.density.x[4] = 255;
    ml.look.density.y[4] = 0.0f;
    ml.look.gradient = ramp2(0, 1.0f, 221, 1.0f);
    ml.shaded = 1;
    ml.w = ml.h = c.real_size;
    snprintf(ml.about, sizeof(ml.about),
             "Marschner-Lobb %u^3 (fM 6, alpha 0.25), density tent 115:0 128:1 140:0 "
             "(0.45..0.55), no gradient ramp, min opacity 0.05, shaded, %ux%u",
             c.ml_n, c.real_size, c.real_size);
    for (i = 0; i < 4; i++) {
        all[i]->vp_shift[0] = all[i]->vp_shift[1] = all[i]->vp_shift[2] = c.vp_shift;
        all[i]->vp_pixel[0] = all[i]->vp_pixel[1] = c.vp_pixel;
        scene_open(all[i]);
    }

    /* the reference renders, all at once on every core */
    for (i = 0; i < c.analytic_ref_count; i++) {
        jobs[njobs++] = (ref_job){&ball, c.analytic_ref_az[i], 0.0, c.ref_step, 0, NULL, NULL};
        jobs[njobs++] = (ref_job){&slab, c.analytic_ref_az[i], 0.0, c.ref_step, 0, NULL, NULL};
    }
    brain.views = c.brain_views;
    ml.views = c.ml_views;
    brain.nviews = ml.nviews = c.nviews;
    for (i = 0; i < c.nviews; i++) {
        jobs[njobs++] =
            (ref_job){&brain, brain.views[i][0], brain.views[i][1], c.ref_step, 0, NULL, NULL};
        jobs[njobs++] =
            (ref_job){&ml, ml.views[i][0], ml.views[i][1], c.ref_step, 0, NULL, NULL};
        jobs[njobs++] =
            (ref_job){&ml, ml.views[i][0], ml.views[i][1], c.exact_step, 1, NULL, NULL};
    }
    jobs[njobs++] = (ref_job){&brain, 44.75, 0.0, c.ref_step, 0, NULL, NULL};
    jobs[njobs++] = (ref_job){&brain, 45.25, 0.0, c.ref_step, 0, NULL, NULL};
    for (i = 0; i < njobs; i++) {
        size_t n = (size_t)jobs[i].s->w * jobs[i].s->h;
        jobs[i].lum = xcalloc(n, sizeof(double));
        jobs[i].rgba = xcalloc(n, 4);
    }
    fprintf(stderr, "quality: %zu reference renders (step %g)...\n", njobs, c.ref_step);
    ref_run_all(jobs, njobs);
    fprintf(stderr, "quality: references done in %.1f s\n", (now_ms() - t0) / 1e3);

    run_analytic(&c, &ball, &c.ball, jobs, njobs, &out, &ball_res);
    run_analytic(&c, &slab, &c.slab, jobs, njobs, &out, &slab_res);
    if (isatty(2))
        fprintf(stderr, "\r\n");
    run_jump(&brain, jobs, njobs, &out, &jump);
    run_real(&brain, 0, jobs, njobs, &out, &brain_res);
    run_real(&ml, 0, jobs, njobs, &out, &ml_res);
    run_real(&ml, 1, jobs, njobs, &out, &ml_exact_res);
    run_timing(&c, &brain, &out, ms);

    printf("shearwarp %s image quality%s (luminance of 8-bit images; %s)\n", sw_version(),
           smoke ? " --smoke" : "", "VolPack through bench_volpack.c");
    print_analytic(&ball, &c.ball, &ball_res);
    print_analytic(&slab, &c.slab, &slab_res);
    print_geometry(&ball_res);
    print_invariance(&ball_res, &jump);
    print_real(&brain, 0, c.ref_step, &brain_res);
    print_real(&ml, 0, c.ref_step, &ml_res);
    print_real(&ml, 1, c.exact_step, &ml_exact_res);
    print_modes(&brain, ms, &ball_res, &slab_res, &jump, &brain_res, &ml_res, &ml_exact_res);
    printf("\nreference: tests/reference.c, step %g voxel; wrote %s/quality.csv and PNGs "
           "(%.0f s)\n",
           c.ref_step, c.out, (now_ms() - t0) / 1e3);

    a = 0;
    if (smoke) {
        a = smoke_checks(&ball_res, &slab_res, &jump, &brain_res, &ml_res, ms);
        if (!a)
            printf("quality: smoke ok\n");
    }
    for (i = 0; i < njobs; i++) {
        free(jobs[i].lum);
        free(jobs[i].rgba);
    }
    for (i = 0; i < 4; i++)
        scene_close(all[i]);
    if (fclose(out.csv) != 0)
        die("cannot write %s", path);
    sw_context_destroy(out.ctx);
    return a ? 1 : 0;
}
