/*
 * bench.c - shearwarp against VolPack, side by side, and the paper's
 * ruler-versus-float experiment (issue 6).
 *
 *     bench [--volume NAME]... [--views N] [--out DIR]   side by side
 *     bench --smoke [--out DIR]                          a few seconds, checks
 *     bench --paper [--views N] [--out DIR]              ruler vs float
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
 * through bench_volpack.h.
 */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include <zlib.h>

#include "bench_volpack.h"
#include "tool_util.h"
#include "shearwarp.h"

#define MRI_PATH "/usr/share/mricron/templates/ch2better.nii.gz"
#define MAX_VIEWS 360
#define WARMUP_VIEWS 3
/* timed preparations of each renderer (after an untimed one): medians */
#define PREP_RUNS 5
#define SMOKE_PSNR_FLOOR 24.0 /* dB; measured 28.9 at the worst view */

/* ---- small helpers ------------------------------------------------------ */

typedef struct spread {
    double median, min, p10, p90, max;
} spread;

/* Quantiles by linear interpolation between order statistics. */
static double quantile(const double *sorted, unsigned n, double q)
{
    double pos = q * (n - 1);
    unsigned i = (unsigned)pos;
    if (i + 1 >= n)
        return sorted[n - 1];
    return sorted[i] + (pos - i) * (sorted[i + 1] - sorted[i]);
}

static spread spread_of(const double *v, unsigned n)
{
    double s[MAX_VIEWS];
    spread r;
    memcpy(s, v, n * sizeof(double));
    qsort(s, n, sizeof(double), cmp_double);
    r.min = s[0];
    r.max = s[n - 1];
    r.median = quantile(s, n, 0.5);
    r.p10 = quantile(s, n, 0.1);
    r.p90 = quantile(s, n, 0.9);
    return r;
}

static double median_of(const double *v, unsigned n)
{
    return spread_of(v, n).median;
}

/* PSNR of two RGBA images over their RGB channels; 99 dB when equal. */
static double psnr_rgb(const uint8_t *a, const uint8_t *b, size_t pixels)
{
    double se = 0.0;
    size_t i;
    int c;
    for (i = 0; i < pixels; i++)
        for (c = 0; c < 3; c++) {
            double d = (double)a[4 * i + c] - b[4 * i + c];
            se += d * d;
        }
    if (se == 0.0)
        return 99.0;
    return 10.0 * log10(255.0 * 255.0 / (se / (3.0 * pixels)));
}

/* Fraction of pixels with any colour. */
static double coverage(const uint8_t *rgba, size_t pixels)
{
    size_t i, lit = 0;
    for (i = 0; i < pixels; i++)
        lit += (rgba[4 * i] | rgba[4 * i + 1] | rgba[4 * i + 2]) != 0;
    return (double)lit / pixels;
}

/* ---- volumes ------------------------------------------------------------ */

typedef struct volume {
    char name[32];
    char about[160];
    uint32_t dims[3];
    uint8_t *data;
} volume;

static void load_brainsmall_volume(volume *v)
{
    v->data = load_brainsmall(v->dims);
    snprintf(v->name, sizeof(v->name), "brainsmall");
    snprintf(v->about, sizeof(v->about),
             "VolPack's brainsmall.den, MRI head, 128x128x84 uint8");
}

/* The source MRI as floats, with its dimensions and range. */
typedef struct mri {
    uint32_t dims[3];
    float *v;
    double lo, hi;
} mri;

static uint16_t le16(const uint8_t *p)
{
    return (uint16_t)(p[0] | p[1] << 8);
}
static uint32_t le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}
static float lef32(const uint8_t *p)
{
    uint32_t u = le32(p);
    float f;
    memcpy(&f, &u, sizeof(f));
    return f;
}

/*
 * A little-endian NIfTI-1 file, gzipped or not (gzread reads both). Only
 * what this file needs: sizeof_hdr (0) = 348, dim[] (40, int16 x 8),
 * datatype (70: 2 uint8, 4 int16, 512 uint16, 16 float32), vox_offset
 * (108, float), scl_slope (112) and scl_inter (116).
 */
static void load_nifti(const char *path, mri *m)
{
    uint8_t h[352];
    gzFile g = gzopen(path, "rb");
    unsigned type, bytes, a;
    size_t n, i, off;
    uint8_t *raw;
    float slope, inter;

    if (g == NULL)
        die("cannot open %s (Debian package mricron-data)", path);
    if (gzread(g, h, sizeof(h)) != (int)sizeof(h) || le32(h) != 348)
        die("%s: not a little-endian NIfTI-1 file", path);
    if (le16(h + 40) < 3)
        die("%s: fewer than 3 dimensions", path);
    for (a = 0; a < 3; a++) {
        unsigned d = le16(h + 42 + 2 * a);
        if (d < 2 || d > 4096)
            die("%s: a dimension is out of range", path);
        m->dims[a] = d;
    }
    type = le16(h + 70);
    bytes = type == 2 ? 1 : type == 4 || type == 512 ? 2 : type == 16 ? 4 : 0;
    if (bytes == 0)
        die("%s: data type not supported here", path);
    off = (size_t)lef32(h + 108);
    slope = lef32(h + 112);
    inter = lef32(h + 116);
    if (!(slope != 0.0f) || !isfinite(slope))
        slope = 1.0f, inter = 0.0f;
    if (off < sizeof(h) || gzseek(g, (z_off_t)off, SEEK_SET) < 0)
        die("%s: bad vox_offset", path);
    n = (size_t)m->dims[0] * m->dims[1] * m->dims[2];
    raw = xmalloc(n * bytes);
    for (i = 0; i < n * bytes;) {
        size_t want = n * bytes - i > (1u << 30) ? (1u << 30) : n * bytes - i;
        int got = gzread(g, raw + i, (unsigned)want);
        if (got <= 0)
            die("%s: truncated", path);
        i += (size_t)got;
    }
    gzclose(g);
    m->v = xmalloc(n * sizeof(float));
    m->lo = INFINITY;
    m->hi = -INFINITY;
    for (i = 0; i < n; i++) {
        const uint8_t *p = raw + i * bytes;
        float x = type == 2     ? p[0]
                  : type == 4   ? (float)(int16_t)le16(p)
                  : type == 512 ? le16(p)
                                : lef32(p);
        x = x * slope + inter;
        m->v[i] = x;
        if (x < m->lo)
            m->lo = x;
        if (x > m->hi)
            m->hi = x;
    }
    free(raw);
}

/* Trilinear sample of the MRI at continuous index p; 0 outside. */
static float mri_at(const mri *m, const double p[3])
{
    long i0[3];
    double f[3], s = 0.0;
    int a, c;
    for (a = 0; a < 3; a++) {
        if (p[a] < 0.0 || p[a] > m->dims[a] - 1.0)
            return 0.0f;
        i0[a] = (long)p[a];
        if (i0[a] > (long)m->dims[a] - 2)
            i0[a] = (long)m->dims[a] - 2;
        f[a] = p[a] - i0[a];
    }
    for (c = 0; c < 8; c++) {
        double w = 1.0;
        size_t idx;
        long q[3];
        for (a = 0; a < 3; a++) {
            int bit = c >> a & 1;
            q[a] = i0[a] + bit;
            w *= bit ? f[a] : 1.0 - f[a];
        }
        idx = ((size_t)q[2] * m->dims[1] + (size_t)q[1]) * m->dims[0] + (size_t)q[0];
        s += w * m->v[idx];
    }
    return (float)s;
}

/*
 * Resample into out_dims voxels, all of one physical size f source voxels,
 * centres aligned; output axis a runs along source axis axes[a], reversed
 * where flip[a]; window [lo, hi] -> 0..255.
 */
static void mri_resample(const mri *m, const uint32_t out_dims[3], double f, const int axes[3],
                         const int flip[3], uint8_t *out)
{
    uint32_t x, y, z;
    double scale = 255.0 / (m->hi - m->lo);
    for (z = 0; z < out_dims[2]; z++)
        for (y = 0; y < out_dims[1]; y++)
            for (x = 0; x < out_dims[0]; x++) {
                const uint32_t o[3] = {x, y, z};
                double p[3], v;
                int a;
                for (a = 0; a < 3; a++) {
                    double t = (o[a] - (out_dims[a] - 1) * 0.5) * f;
                    int s = axes[a];
                    p[s] = (m->dims[s] - 1) * 0.5 + (flip[a] ? -t : t);
                }
                v = (mri_at(m, p) - m->lo) * scale;
                v = v < 0.0 ? 0.0 : v > 255.0 ? 255.0 : v;
                *out++ = (uint8_t)lround(v);
            }
}

static double mri_longest(const mri *m)
{
    uint32_t l = m->dims[0];
    if (m->dims[1] > l)
        l = m->dims[1];
    if (m->dims[2] > l)
        l = m->dims[2];
    return l;
}

static void make_mri_cube(const mri *m, uint32_t n, volume *v)
{
    v->dims[0] = v->dims[1] = v->dims[2] = n;
    v->data = xmalloc((size_t)n * n * n);
    /* NIfTI's axes are left-right, back-front, down-up; turned so that up
       is the image's up (y runs down) and a turn of azimuth walks round
       the head, as with brainsmall. */
    static const int axes[3] = {0, 2, 1}, flip[3] = {0, 1, 0};
    mri_resample(m, v->dims, (mri_longest(m) - 1) / (n - 1), axes, flip, v->data);
    snprintf(v->name, sizeof(v->name), "mri%u", n);
    snprintf(v->about, sizeof(v->about),
             "Colin27 ch2better %ux%ux%u, trilinear into %u^3 (aspect kept, "
             "zero pad, head up), window %g..%g -> 0..255",
             m->dims[0], m->dims[1], m->dims[2], n, m->lo, m->hi);
}

/* ---- looks: classification and shading per volume ----------------------- */

static bench_look look_base(void)
{
    return bench_example_look();
}

/* brainsmall: the examples' density ramp, 0 -> 0, 24 -> 1 (the skin). */
static bench_look look_brainsmall(void)
{
    bench_look l = look_base();
    l.density.count = 3;
    l.density.x[0] = 0;
    l.density.y[0] = 0.0f;
    l.density.x[1] = 24;
    l.density.y[1] = 1.0f;
    l.density.x[2] = 255;
    l.density.y[2] = 1.0f;
    return l;
}

/* The brain-extracted MRI: grey and white matter, the cortex as surface. */
static bench_look look_mri(void)
{
    bench_look l = look_base();
    l.density.count = 4;
    l.density.x[0] = 0;
    l.density.y[0] = 0.0f;
    l.density.x[1] = 110;
    l.density.y[1] = 0.0f;
    l.density.x[2] = 170;
    l.density.y[2] = 1.0f;
    l.density.x[3] = 255;
    l.density.y[3] = 1.0f;
    return l;
}

static void describe_ramp(char *buf, size_t len, const bench_ramp *r)
{
    size_t used = 0;
    unsigned i;
    buf[0] = '\0';
    for (i = 0; i < r->count && used < len; i++)
        used +=
            (size_t)snprintf(buf + used, len - used, "%s%d:%g", i ? " " : "", r->x[i], r->y[i]);
}

/* ---- shearwarp side ----------------------------------------------------- */

static void sw_check(sw_context *ctx, sw_status st, const char *what)
{
    if (st != SW_OK) {
        fprintf(stderr, "bench: shearwarp %s: %s\n", what, sw_context_error(ctx));
        exit(70);
    }
}

static void sw_options_for(const bench_look *l, unsigned threads, sw_composite mode,
                           sw_render_options *o)
{
    sw_render_options_init(o);
    o->min_opacity = l->min_opacity;
    o->max_opacity = l->max_opacity;
    o->composite = mode;
    o->shading = 1;
    o->nlights = 1;
    memcpy(o->lights[0], l->light, sizeof(l->light));
    o->ambient = l->ambient;
    o->diffuse = l->diffuse;
    o->specular = l->specular;
    o->shininess = l->shininess;
    o->background[0] = o->background[1] = o->background[2] = 0.0;
    o->threads = threads;
    /* VolPack's work: one sample a slice (the default adds one between
       slices at oblique views; make quality times that) and its warp
       (side_by_side times the default's cubic too); the paper's experiment
       compares compositing paths, after which the warp is the same for
       both */
    o->slice_samples = 1;
    o->warp_filter = SW_WARP_BILINEAR;
}

typedef struct sw_side {
    sw_context *ctx;
    sw_volume *vol;
    sw_transfer *tf;
    sw_renderer *r;
} sw_side;

/* Volume and transfer function; the renderer is made by sw_side_prep. */
static void sw_side_init(sw_side *s, const volume *v, const bench_look *l)
{
    sw_volume_desc d;
    unsigned i;

    memset(s, 0, sizeof(*s));
    if (sw_context_create(NULL, &s->ctx) != SW_OK)
        die("cannot create a shearwarp context");
    sw_volume_desc_init(&d);
    memcpy(d.dims, v->dims, sizeof(d.dims));
    sw_check(s->ctx, sw_volume_create(s->ctx, &d, v->data, &s->vol), "volume");
    sw_check(s->ctx, sw_transfer_create(s->ctx, &s->tf), "transfer");
    for (i = 0; i < l->density.count; i++)
        sw_check(s->ctx, sw_transfer_add_opacity(s->tf, l->density.x[i], l->density.y[i]),
                 "opacity point");
    for (i = 0; i < l->gradient.count; i++)
        sw_check(s->ctx, sw_transfer_add_gradient(s->tf, l->gradient.x[i], l->gradient.y[i]),
                 "gradient point");
}

static double sw_side_prep(sw_side *s, const sw_render_options *o)
{
    double t0 = now_ms();
    sw_check(s->ctx, sw_renderer_create(s->ctx, s->vol, s->tf, o, &s->r), "renderer");
    return now_ms() - t0;
}

static void sw_side_free(sw_side *s)
{
    sw_renderer_destroy(s->r);
    sw_transfer_destroy(s->tf);
    sw_volume_destroy(s->vol);
    sw_context_destroy(s->ctx);
    memset(s, 0, sizeof(*s));
}

static double sw_side_frame(sw_side *s, double az, double el, uint32_t w, uint32_t h,
                            uint8_t *rgba)
{
    sw_view view;
    double t0;
    sw_view_init(&view);
    view.azimuth = az;
    view.elevation = el;
    t0 = now_ms();
    sw_check(s->ctx, sw_render(s->r, &view, w, h, rgba, (size_t)w * 4), "render");
    return now_ms() - t0;
}

/* ---- VolPack side ------------------------------------------------------- */

static double vp_side_frame(bench_vp *vp, double az, double el, uint32_t w, uint32_t h,
                            uint8_t *rgb, uint8_t *rgba)
{
    char err[256];
    double t0 = now_ms(), t;
    size_t i;
    /* VolPack's picture moved onto shearwarp's grid (bench_volpack.h), so
       that the PSNR between the two measures the pictures, not a shift */
    static const double shift[3] = {0.5, 0.5, 0.5}, pixel[2] = {-0.5, -0.5};
    if (bench_vp_render_shifted(vp, az, el, shift, pixel, rgb, err, sizeof(err)) != 0)
        die("%s", err);
    t = now_ms() - t0;
    for (i = 0; i < (size_t)w * h; i++) {
        rgba[4 * i] = rgb[3 * i];
        rgba[4 * i + 1] = rgb[3 * i + 1];
        rgba[4 * i + 2] = rgb[3 * i + 2];
        rgba[4 * i + 3] = 255;
    }
    return t;
}

/* ---- peak memory in a child --------------------------------------------- */

static long status_kb(const char *field)
{
    char line[256];
    size_t n = strlen(field);
    long kb = -1;
    FILE *f = fopen("/proc/self/status", "r");
    if (f == NULL)
        return -1;
    while (fgets(line, sizeof(line), f) != NULL)
        if (strncmp(line, field, n) == 0 && line[n] == ':') {
            kb = strtol(line + n + 1, NULL, 10);
            break;
        }
    fclose(f);
    return kb;
}

typedef struct child_report {
    int ok;
    double peak_mb; /* resident set above the child's start */
    int exact;      /* VmHWM could be reset (else ru_maxrss, an upper bound) */
} child_report;

enum { CHILD_VOLPACK, CHILD_SHEARWARP };

/* Preprocess and render one frame in a fork; report the peak memory. */
static child_report measure_child(int kind, unsigned threads, const volume *v,
                                  const bench_look *l, uint32_t w, uint32_t h)
{
    child_report rep;
    int fd[2], status;
    pid_t pid;

    memset(&rep, 0, sizeof(rep));
    fflush(NULL);
    if (pipe(fd) != 0)
        return rep;
    pid = fork();
    if (pid < 0) {
        close(fd[0]);
        close(fd[1]);
        return rep;
    }
    if (pid == 0) {
        child_report c;
        FILE *cr = fopen("/proc/self/clear_refs", "w");
        long base;
        uint8_t *rgba = xmalloc((size_t)w * h * 4), *rgb = xmalloc((size_t)w * h * 3);

        memset(&c, 0, sizeof(c));
        close(fd[0]);
        /* "5" resets the peak resident set to the current one. */
        c.exact = cr != NULL && fputs("5", cr) >= 0 && fclose(cr) == 0;
        if (cr != NULL && !c.exact)
            cr = NULL;
        base = status_kb("VmRSS");
        if (kind == CHILD_VOLPACK) {
            bench_vp *vp;
            char err[256];
            double nm, cm;
            if (bench_vp_create(v->data, v->dims, l, w, h, &vp, &nm, &cm, err, sizeof(err)) !=
                0)
                _exit(1);
            vp_side_frame(vp, 30.0, 20.0, w, h, rgb, rgba);
            bench_vp_destroy(vp); /* the peak is kept */
        } else {
            sw_side s;
            sw_render_options o;
            sw_options_for(l, threads, SW_COMPOSITE_RULER, &o);
            sw_side_init(&s, v, l);
            sw_side_prep(&s, &o);
            sw_side_frame(&s, 30.0, 20.0, w, h, rgba);
            sw_side_free(&s);
        }
        if (c.exact) {
            c.peak_mb = (status_kb("VmHWM") - base) / 1024.0;
        } else {
            struct rusage ru;
            getrusage(RUSAGE_SELF, &ru);
            c.peak_mb = (ru.ru_maxrss - base) / 1024.0;
        }
        c.ok = 1;
        if (write(fd[1], &c, sizeof(c)) != (ssize_t)sizeof(c))
            _exit(1);
        _exit(0);
    }
    close(fd[1]);
    if (read(fd[0], &rep, sizeof(rep)) != (ssize_t)sizeof(rep))
        memset(&rep, 0, sizeof(rep));
    close(fd[0]);
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    return rep;
}

/* ---- side by side ------------------------------------------------------- */

typedef struct config {
    const char *out;
    unsigned views;
    double elevation;
    int smoke;
    int write_png;
    int children;
    double min_opacity, max_opacity; /* overrides when >= 0 */
} config;

/* The side-by-side rows: VolPack, shearwarp on 1 and 2 threads with
   VolPack's bilinear warp, and on 1 thread with its default cubic warp
   (the same renderer as the second row, set to the other filter). */
#define NSIDES 4
#define SIDE_CUBIC 3

typedef struct result {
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
} result;

static void look_override(const config *c, bench_look *l)
{
    if (c->min_opacity >= 0.0)
        l->min_opacity = c->min_opacity;
    if (c->max_opacity >= 0.0)
        l->max_opacity = c->max_opacity;
}

static const char *const renderer_name[NSIDES] = {"volpack", "shearwarp", "shearwarp",
                                                  "sw cubic"};
static const unsigned renderer_threads[NSIDES] = {1, 1, 2, 1};

static void write_pair_png(const config *c, sw_context *ctx, const volume *v, const char *who,
                           double az, const uint8_t *rgba, uint32_t w, uint32_t h)
{
    char path[4200];
    snprintf(path, sizeof(path), "%s/%s_%s_az%03d.png", c->out, v->name, who, (int)az);
    if (sw_write_png(ctx, path, rgba, w, h, (size_t)w * 4, 0) != SW_OK)
        fprintf(stderr, "bench: %s\n", sw_context_error(ctx));
}

static result side_by_side(const config *c, const volume *v, const bench_look *l, uint32_t w,
                           uint32_t h, FILE *frames_csv)
{
    result res;
    bench_vp *vp;
    sw_side sw;
    sw_render_options o[NSIDES];
    sw_stats st;
    char err[256];
    double times[NSIDES][MAX_VIEWS], psnr_sum = 0.0, nm, cm;
    size_t px = (size_t)w * h;
    uint8_t *rgb = xmalloc(px * 3), *img[NSIDES];
    unsigned i, k;

    memset(&res, 0, sizeof(res));
    res.psnr_min = 99.0;
    res.threads_identical = 1;
    for (k = 0; k < NSIDES; k++)
        img[k] = xmalloc(px * 4);

    if (c->children) {
        child_report r[3];
        r[0] = measure_child(CHILD_VOLPACK, 1, v, l, w, h);
        r[1] = measure_child(CHILD_SHEARWARP, 1, v, l, w, h);
        r[2] = measure_child(CHILD_SHEARWARP, 2, v, l, w, h);
        for (k = 0; k < 3; k++)
            res.peak_mb[k] = r[k].ok ? r[k].peak_mb : NAN;
    } else {
        res.peak_mb[0] = res.peak_mb[1] = res.peak_mb[2] = NAN;
    }
    res.peak_mb[SIDE_CUBIC] = res.peak_mb[1]; /* the filter keeps no memory */

    /* Preparation: each renderer once untimed (the process's first touch
       of its memory), then PREP_RUNS times, the medians reported;
       shearwarp's 1- and 2-thread runs alternate, and VolPack's come
       between them, so that a slow spell of the machine is shared. */
    sw_options_for(l, 1, SW_COMPOSITE_RULER, &o[1]);
    sw_options_for(l, 2, SW_COMPOSITE_RULER, &o[2]);
    o[SIDE_CUBIC] = o[1];
    o[SIDE_CUBIC].warp_filter = SW_WARP_CUBIC;
    sw_side_init(&sw, v, l);
    if (bench_vp_create(v->data, v->dims, l, w, h, &vp, &nm, &cm, err, sizeof(err)) != 0)
        die("%s", err);
    res.first_prep_ms[0] = nm + cm;
    bench_vp_destroy(vp);
    res.first_prep_ms[1] = sw_side_prep(&sw, &o[1]);
    sw_renderer_destroy(sw.r);
    {
        double vp_prep[PREP_RUNS], vp_cls[PREP_RUNS], sw_prep[2][PREP_RUNS];
        double sw_cls[2][PREP_RUNS], sw_enc[2][PREP_RUNS];
        for (i = 0; i < PREP_RUNS; i++) {
            if (bench_vp_create(v->data, v->dims, l, w, h, &vp, &nm, &cm, err, sizeof(err)) !=
                0)
                die("%s", err);
            vp_prep[i] = nm + cm;
            vp_cls[i] = cm;
            if (i + 1 < PREP_RUNS)
                bench_vp_destroy(vp); /* the last one renders */
            sw_prep[1][i] = sw_side_prep(&sw, &o[2]);
            sw_renderer_get_stats(sw.r, &st);
            sw_cls[1][i] = st.classify_ms;
            sw_enc[1][i] = st.encode_ms;
            sw_renderer_destroy(sw.r);
            sw_prep[0][i] = sw_side_prep(&sw, &o[1]);
            sw_renderer_get_stats(sw.r, &st);
            sw_cls[0][i] = st.classify_ms;
            sw_enc[0][i] = st.encode_ms;
            if (i + 1 < PREP_RUNS)
                sw_renderer_destroy(sw.r); /* the last one renders */
        }
        res.prep_ms[0] = median_of(vp_prep, PREP_RUNS);
        res.classify_ms[0] = median_of(vp_cls, PREP_RUNS);
        res.encode_ms[0] = NAN; /* VolPack classifies and encodes in one pass */
        res.classified_bytes[0] = bench_vp_classified_bytes(vp);
        res.prep_ms[1] = res.prep_ms[SIDE_CUBIC] = median_of(sw_prep[0], PREP_RUNS);
        res.prep_ms[2] = median_of(sw_prep[1], PREP_RUNS);
        for (k = 1; k < NSIDES; k++) {
            res.classify_ms[k] = median_of(sw_cls[k == 2], PREP_RUNS);
            res.encode_ms[k] = median_of(sw_enc[k == 2], PREP_RUNS);
            res.classified_bytes[k] = st.rle_bytes;
        }
    }

    for (i = 0; i < WARMUP_VIEWS; i++) {
        double az = 360.0 * i / WARMUP_VIEWS + 5.0;
        vp_side_frame(vp, az, c->elevation, w, h, rgb, img[0]);
        for (k = 1; k < NSIDES; k++) {
            sw_check(sw.ctx, sw_renderer_set_options(sw.r, &o[k]), "options");
            sw_side_frame(&sw, az, c->elevation, w, h, img[k]);
        }
    }

    for (i = 0; i < c->views; i++) {
        double az = 360.0 * i / c->views, p;
        for (k = 0; k < NSIDES; k++) {
            unsigned who = (i + k) % NSIDES; /* rotate the order */
            if (who == 0) {
                times[0][i] = vp_side_frame(vp, az, c->elevation, w, h, rgb, img[0]);
            } else {
                sw_check(sw.ctx, sw_renderer_set_options(sw.r, &o[who]), "options");
                times[who][i] = sw_side_frame(&sw, az, c->elevation, w, h, img[who]);
            }
        }
        p = psnr_rgb(img[0], img[1], px);
        psnr_sum += p;
        if (p < res.psnr_min)
            res.psnr_min = p;
        if (memcmp(img[1], img[2], px * 4) != 0)
            res.threads_identical = 0;
        if (i == 0 || coverage(img[0], px) < res.coverage_vp)
            res.coverage_vp = coverage(img[0], px);
        if (i == 0 || coverage(img[1], px) < res.coverage_sw)
            res.coverage_sw = coverage(img[1], px);
        if (frames_csv != NULL)
            fprintf(frames_csv, "%s,%g,%.4f,%.4f,%.4f,%.2f,%.4f\n", v->name, az, times[0][i],
                    times[1][i], times[2][i], p, times[SIDE_CUBIC][i]);
        if (c->write_png && (i == 0 || i * 4 % c->views == 0 || i == c->views / 12)) {
            write_pair_png(c, sw.ctx, v, "volpack", az, img[0], w, h);
            write_pair_png(c, sw.ctx, v, "shearwarp", az, img[1], w, h);
        }
    }
    res.psnr_mean = psnr_sum / c->views;
    for (k = 0; k < NSIDES; k++)
        res.frame[k] = spread_of(times[k], c->views);
    sw_renderer_get_stats(sw.r, &st);
    res.isa = st.isa;

    bench_vp_destroy(vp);
    sw_side_free(&sw);
    for (k = 0; k < NSIDES; k++)
        free(img[k]);
    free(rgb);
    return res;
}

static void print_result(const volume *v, const bench_look *l, uint32_t w, uint32_t h,
                         const config *c, const result *r, FILE *csv)
{
    char dr[128], gr[128];
    unsigned k;

    describe_ramp(dr, sizeof(dr), &l->density);
    describe_ramp(gr, sizeof(gr), &l->gradient);
    printf("\n== %s: %s\n", v->name, v->about);
    printf("   image %ux%u RGB, %u views, azimuth 0..360 step %g, elevation %g\n", w, h,
           c->views, 360.0 / c->views, c->elevation);
    printf("   density ramp {%s} x gradient ramp {%s}; min voxel opacity %g, "
           "max ray opacity %g\n",
           dr, gr, l->min_opacity, l->max_opacity);
    printf("   material %g/%g/%g/%g, light (%g,%g,%g)\n", l->ambient, l->diffuse, l->specular,
           l->shininess, l->light[0], l->light[1], l->light[2]);
    printf("   %-10s %3s %9s %9s %8s %8s %8s %8s %8s %11s %9s\n", "renderer", "thr", "prep ms",
           "median", "min", "p10", "p90", "max", "(ms)", "classified", "peak MB");
    for (k = 0; k < NSIDES; k++) {
        const spread *s = &r->frame[k];
        printf("   %-10s %3u %9.1f %9.2f %8.2f %8.2f %8.2f %8.2f %8s %11llu %9.1f\n",
               renderer_name[k], renderer_threads[k], r->prep_ms[k], s->median, s->min, s->p10,
               s->p90, s->max, "", (unsigned long long)r->classified_bytes[k], r->peak_mb[k]);
        if (csv != NULL)
            fprintf(csv,
                    "%s,%u,%u,%u,%u,%u,%s,%u,%.2f,%.2f,%.2f,%.4f,%.4f,%.4f,%.4f,%.4f,"
                    "%llu,%.1f,%.2f,%.2f\n",
                    v->name, v->dims[0], v->dims[1], v->dims[2], w, h, renderer_name[k],
                    renderer_threads[k], r->prep_ms[k], r->classify_ms[k], r->encode_ms[k],
                    s->median, s->min, s->p10, s->p90, s->max,
                    (unsigned long long)r->classified_bytes[k], r->peak_mb[k], r->psnr_mean,
                    r->psnr_min);
    }
    printf("   VolPack median / shearwarp median: %.2fx (1 thread), %.2fx (2 threads); "
           "with the cubic warp %.2fx (1 thread)\n",
           r->frame[0].median / r->frame[1].median, r->frame[0].median / r->frame[2].median,
           r->frame[0].median / r->frame[SIDE_CUBIC].median);
    printf("   VolPack prep / shearwarp prep:     %.2fx (1 thread), %.2fx (2 threads); "
           "first runs %.1f / %.1f ms (%.2fx)\n",
           r->prep_ms[0] / r->prep_ms[1], r->prep_ms[0] / r->prep_ms[2], r->first_prep_ms[0],
           r->first_prep_ms[1], r->first_prep_ms[0] / r->first_prep_ms[1]);
    printf("   shearwarp prep split (1 / 2 threads): classify %.1f / %.1f ms, encode %.1f / "
           "%.1f ms; VolPack: normals %.1f ms, classify+encode %.1f ms\n",
           r->classify_ms[1], r->classify_ms[2], r->encode_ms[1], r->encode_ms[2],
           r->prep_ms[0] - r->classify_ms[0], r->classify_ms[0]);
    printf("   classified bytes shearwarp / VolPack: %.2f; shearwarp's hot loops: %s\n",
           (double)r->classified_bytes[1] / (double)r->classified_bytes[0],
           r->isa == SW_ISA_AVX2 ? "x86-64-v3 (AVX2)" : "baseline");
    printf("   image difference VolPack vs shearwarp: PSNR mean %.2f dB, min %.2f dB; "
           "1 vs 2 threads %s\n",
           r->psnr_mean, r->psnr_min, r->threads_identical ? "bit-identical" : "DIFFER");
    fflush(stdout);
}

/* ---- the paper's experiment --------------------------------------------- */

static const unsigned paper_sizes[5] = {256, 512, 768, 1024, 1280};
static const double paper_ruler_s[5] = {10.61, 19.81, 34.36, 53.81, 78.35};
static const double paper_float_s[5] = {13.53, 24.98, 43.19, 67.78, 99.15};

static int run_paper(const config *c, const mri *m)
{
    FILE *csv;
    char path[4200];
    unsigned s, i;
    bench_look l = look_mri();
    int worst_ok = 1;
    static const int axial[3] = {0, 1, 2}, same[3] = {0, 0, 0};
    struct {
        double ruler, flt, gain, maxdiff, over1;
    } row[5];

    look_override(c, &l);
    snprintf(path, sizeof(path), "%s/paper.csv", c->out);
    csv = fopen(path, "w");
    if (csv == NULL)
        die("cannot create %s", path);
    fprintf(csv, "volume,ruler_median_s,float_median_s,gain_percent,max_diff_255,"
                 "pixels_over_1_percent,paper_ruler_s,paper_float_s,paper_gain_percent\n");
    printf("paper experiment: 40 axial slices of Colin27 (ch2better) about its middle,\n"
           "each resampled trilinearly to NxN, slices as far apart as pixels (cubic\n"
           "voxels); MRI look (min voxel opacity %g, max ray opacity %g); image NxN;\n"
           "%u views, azimuth 0..360, elevation %g; 1 thread; ruler and float\n"
           "alternate frame by frame after a warm-up.\n",
           l.min_opacity, l.max_opacity, c->views, c->elevation);
    fflush(stdout);
    for (s = 0; s < 5; s++) {
        unsigned n = paper_sizes[s];
        volume v;
        sw_side r, f;
        sw_render_options orl, ofl;
        double tr[MAX_VIEWS], tf[MAX_VIEWS], maxdiff = 0.0;
        size_t px = (size_t)n * n, over = 0, j;
        uint8_t *ir = xmalloc(px * 4), *iflt = xmalloc(px * 4);

        memset(&v, 0, sizeof(v));
        v.dims[0] = v.dims[1] = n;
        v.dims[2] = 40;
        v.data = xmalloc(px * 40);
        mri_resample(m, v.dims, (mri_longest(m) - 1) / (n - 1), axial, same, v.data);
        snprintf(v.name, sizeof(v.name), "%ux%ux40", n, n);

        sw_options_for(&l, 1, SW_COMPOSITE_RULER, &orl);
        sw_options_for(&l, 1, SW_COMPOSITE_FLOAT, &ofl);
        sw_side_init(&r, &v, &l);
        sw_side_init(&f, &v, &l);
        sw_side_prep(&r, &orl);
        sw_side_prep(&f, &ofl);
        for (i = 0; i < WARMUP_VIEWS; i++) {
            sw_side_frame(&r, 90.0 * i + 5, c->elevation, n, n, ir);
            sw_side_frame(&f, 90.0 * i + 5, c->elevation, n, n, iflt);
        }
        for (i = 0; i < c->views; i++) {
            double az = 360.0 * i / c->views;
            if (i % 2 == 0) {
                tr[i] = sw_side_frame(&r, az, c->elevation, n, n, ir);
                tf[i] = sw_side_frame(&f, az, c->elevation, n, n, iflt);
            } else {
                tf[i] = sw_side_frame(&f, az, c->elevation, n, n, iflt);
                tr[i] = sw_side_frame(&r, az, c->elevation, n, n, ir);
            }
            for (j = 0; j < px * 4; j++) {
                int d = abs((int)ir[j] - (int)iflt[j]);
                if (j % 4 == 3)
                    continue;
                if (d > maxdiff)
                    maxdiff = d;
                over += d > 1;
            }
            if (c->write_png && i == 1) {
                char p2[4200];
                snprintf(p2, sizeof(p2), "%s/paper_%u_ruler.png", c->out, n);
                sw_write_png(r.ctx, p2, ir, n, n, (size_t)n * 4, 0);
                snprintf(p2, sizeof(p2), "%s/paper_%u_float.png", c->out, n);
                sw_write_png(f.ctx, p2, iflt, n, n, (size_t)n * 4, 0);
            }
        }
        row[s].ruler = spread_of(tr, c->views).median / 1e3;
        row[s].flt = spread_of(tf, c->views).median / 1e3;
        row[s].gain = 100.0 * (row[s].flt - row[s].ruler) / row[s].flt;
        row[s].maxdiff = maxdiff;
        row[s].over1 = 100.0 * over / (3.0 * px * c->views);
        if (maxdiff > 1.0)
            worst_ok = 0;
        fprintf(csv, "%s,%.6f,%.6f,%.2f,%g,%.4f,%.2f,%.2f,%.2f\n", v.name, row[s].ruler,
                row[s].flt, row[s].gain, maxdiff, row[s].over1, paper_ruler_s[s],
                paper_float_s[s],
                100.0 * (paper_float_s[s] - paper_ruler_s[s]) / paper_float_s[s]);
        printf("  %ux%ux40 done: ruler %.4f s, float %.4f s\n", n, n, row[s].ruler, row[s].flt);
        fflush(stdout);
        sw_side_free(&r);
        sw_side_free(&f);
        free(v.data);
        free(ir);
        free(iflt);
    }
    fclose(csv);

    printf("\n%-28s", "volume");
    for (s = 0; s < 5; s++) {
        char name[32];
        snprintf(name, sizeof(name), "%ux%ux40", paper_sizes[s], paper_sizes[s]);
        printf(" %13s", name);
    }
    printf("\n%-28s", "ruler, shearwarp (s)");
    for (s = 0; s < 5; s++)
        printf(" %13.4f", row[s].ruler);
    printf("\n%-28s", "float, shearwarp (s)");
    for (s = 0; s < 5; s++)
        printf(" %13.4f", row[s].flt);
    printf("\n%-28s", "gain, shearwarp");
    for (s = 0; s < 5; s++)
        printf(" %12.2f%%", row[s].gain);
    printf("\n%-28s", "ruler/float speed, shearwarp");
    for (s = 0; s < 5; s++)
        printf(" %12.2fx", row[s].flt / row[s].ruler);
    printf("\n%-28s", "max |ruler-float| (/255)");
    for (s = 0; s < 5; s++)
        printf(" %13g", row[s].maxdiff);
    printf("\n%-28s", "channels differing > 1 (%)");
    for (s = 0; s < 5; s++)
        printf(" %13.4f", row[s].over1);
    printf("\n%-28s", "colour-ruler, paper (s)");
    for (s = 0; s < 5; s++)
        printf(" %13.2f", paper_ruler_s[s]);
    printf("\n%-28s", "original, paper (s)");
    for (s = 0; s < 5; s++)
        printf(" %13.2f", paper_float_s[s]);
    printf("\n%-28s", "gain, paper");
    for (s = 0; s < 5; s++)
        printf(" %12.2f%%", 100.0 * (paper_float_s[s] - paper_ruler_s[s]) / paper_float_s[s]);
    printf("\n(gain = (float - ruler) / float, as the paper's numbers give it; "
           "images %s within 1/255)\n",
           worst_ok ? "ARE" : "are NOT");
    printf("wrote %s\n", path);
    return 0;
}

/* ---- main --------------------------------------------------------------- */

static void usage(FILE *f)
{
    fprintf(f, "Usage: bench [--volume brainsmall|mri256|mri512]... [--views N]\n"
               "             [--elevation DEG] [--min-opacity O] [--max-opacity O]\n"
               "             [--out DIR] [--no-png] [--no-children]\n"
               "       bench --smoke [--out DIR]\n"
               "       bench --paper [--views N] [--out DIR]\n"
               "\n"
               "Side by side with VolPack (default: all three volumes, 36 views), or\n"
               "--smoke: brainsmall, 4 views at 128x128, checks both images and their\n"
               "PSNR and exits 1 if a check fails; --paper: ruler versus float on\n"
               "N x N x 40 slabs (N = 256..1280). Results go to DIR (default\n"
               "build/bench-results): results.csv, frames.csv, frames.gp, paper.csv\n"
               "and PNGs of both renderers' views.\n");
}

int main(int argc, char **argv)
{
    config c;
    const char *names[8];
    unsigned nnames = 0, i;
    int paper = 0, failed = 0, have_mri = 0;
    mri m;
    char path[4200];
    FILE *csv, *frames, *gp;

    tool_name = "bench";

    memset(&c, 0, sizeof(c));
    memset(&m, 0, sizeof(m));
    c.out = "build/bench-results";
    c.views = 36;
    c.elevation = 20.0;
    c.write_png = 1;
    c.children = 1;
    c.min_opacity = c.max_opacity = -1.0;
    for (i = 1; i < (unsigned)argc; i++) {
        const char *a = argv[i];
        const char *val = i + 1 < (unsigned)argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--smoke") == 0) {
            c.smoke = 1;
        } else if (strcmp(a, "--paper") == 0) {
            paper = 1;
        } else if (strcmp(a, "--no-png") == 0) {
            c.write_png = 0;
        } else if (strcmp(a, "--no-children") == 0) {
            c.children = 0;
        } else if (strcmp(a, "--views") == 0 && val != NULL) {
            long n = strtol(val, NULL, 10);
            if (n < 1 || n > MAX_VIEWS) {
                fprintf(stderr, "bench: --views must be 1..%d\n", MAX_VIEWS);
                return 64;
            }
            c.views = (unsigned)n;
            i++;
        } else if (strcmp(a, "--elevation") == 0 && val != NULL) {
            c.elevation = strtod(val, NULL);
            i++;
        } else if ((strcmp(a, "--min-opacity") == 0 || strcmp(a, "--max-opacity") == 0) &&
                   val != NULL) {
            double o = strtod(val, NULL);
            if (!(o >= 0.0 && o <= 1.0)) {
                fprintf(stderr, "bench: %s must be in [0,1]\n", a);
                return 64;
            }
            *(a[2] == 'm' && a[3] == 'i' ? &c.min_opacity : &c.max_opacity) = o;
            i++;
        } else if (strcmp(a, "--out") == 0 && val != NULL) {
            c.out = val;
            i++;
        } else if (strcmp(a, "--volume") == 0 && val != NULL && nnames < 8) {
            if (strcmp(val, "brainsmall") != 0 && strcmp(val, "mri256") != 0 &&
                strcmp(val, "mri512") != 0) {
                fprintf(stderr, "bench: unknown volume '%s'\n", val);
                return 64;
            }
            names[nnames++] = val;
            i++;
        } else if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            usage(stdout);
            return 0;
        } else {
            usage(stderr);
            return 64;
        }
    }
    mkdir_p(c.out);

    if (paper) {
        load_nifti(MRI_PATH, &m);
        if (c.views == 36)
            c.views = 12;
        run_paper(&c, &m);
        free(m.v);
        return 0;
    }

    if (c.smoke) {
        volume v;
        bench_look l = look_brainsmall();
        result r;
        c.views = 4;
        c.children = 0;
        memset(&v, 0, sizeof(v));
        load_brainsmall_volume(&v);
        look_override(&c, &l);
        r = side_by_side(&c, &v, &l, 128, 128, NULL);
        print_result(&v, &l, 128, 128, &c, &r, NULL);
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
            printf("bench: smoke FAILED: PSNR %.2f dB below %g dB\n", r.psnr_min,
                   SMOKE_PSNR_FLOOR);
            failed = 1;
        }
        if (!failed)
            printf("bench: smoke ok (lit %.0f%% / %.0f%%, PSNR min %.2f dB >= %g dB)\n",
                   100 * r.coverage_vp, 100 * r.coverage_sw, r.psnr_min, SMOKE_PSNR_FLOOR);
        free(v.data);
        return failed;
    }

    if (nnames == 0) {
        names[0] = "brainsmall";
        names[1] = "mri256";
        names[2] = "mri512";
        nnames = 3;
    }
    snprintf(path, sizeof(path), "%s/results.csv", c.out);
    csv = fopen(path, "w");
    snprintf(path, sizeof(path), "%s/frames.csv", c.out);
    frames = fopen(path, "w");
    if (csv == NULL || frames == NULL)
        die("cannot create the CSV files in %s", c.out);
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
        result r;
        memset(&v, 0, sizeof(v));
        if (strcmp(names[i], "brainsmall") == 0) {
            load_brainsmall_volume(&v);
            l = look_brainsmall();
            size = 256;
        } else {
            if (!have_mri) {
                load_nifti(MRI_PATH, &m);
                have_mri = 1;
            }
            make_mri_cube(&m, strcmp(names[i], "mri256") == 0 ? 256 : 512, &v);
            l = look_mri();
            size = 512;
        }
        look_override(&c, &l);
        r = side_by_side(&c, &v, &l, size, size, frames);
        print_result(&v, &l, size, size, &c, &r, csv);
        fflush(csv);
        fflush(frames);
        free(v.data);
    }
    free(m.v);
    fclose(csv);
    fclose(frames);

    /* A gnuplot script for the chart: one panel per volume. */
    snprintf(path, sizeof(path), "%s/frames.gp", c.out);
    gp = fopen(path, "w");
    if (gp == NULL)
        die("cannot create %s", path);
    fprintf(gp, "set terminal pngcairo size %u,420 noenhanced\n", 480 * nnames);
    fprintf(gp, "set output '%s/frames.png'\n", c.out);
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
                c.out, names[i], names[i], names[i]);
    }
    fprintf(gp, "unset multiplot\n");
    fclose(gp);
    printf("\nwrote %s/results.csv, %s/frames.csv, %s/frames.gp (gnuplot draws "
           "frames.png)\n",
           c.out, c.out, c.out);
    return 0;
}
