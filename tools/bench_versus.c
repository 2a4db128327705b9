/*
 * bench_versus.c - shearwarp and VolPack side by side on one volume:
 * peak memory, preparation and frame times, and how far their pictures
 * differ; then the table.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "tool_util.h"

/* timed preparations of each renderer (after an untimed one): medians */
#define PREP_RUNS 5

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

/* One side-by-side run: the volume and look, both renderers, the option
   set of each shearwarp row and every row's picture. */
typedef struct versus {
    const config *c;
    const volume *v;
    const bench_look *l;
    uint32_t w, h;
    bench_vp *vp;
    side_sw sw;
    side_options o[NSIDES];
    uint8_t *rgb, *img[NSIDES];
} versus;

static void measure_peaks(const versus *s, versus_result *res)
{
    unsigned k;
    if (s->c->children) {
        child_report r[3];
        r[0] = child_measure(CHILD_VOLPACK, 1, s->v, s->l, s->w, s->h);
        r[1] = child_measure(CHILD_SHEARWARP, 1, s->v, s->l, s->w, s->h);
        r[2] = child_measure(CHILD_SHEARWARP, 2, s->v, s->l, s->w, s->h);
        for (k = 0; k < 3; k++)
            res->peak_mb[k] = r[k].ok ? r[k].peak_mb : NAN;
    } else {
        res->peak_mb[0] = res->peak_mb[1] = res->peak_mb[2] = NAN;
    }
    res->peak_mb[SIDE_CUBIC] = res->peak_mb[1]; /* the filter keeps no memory */
}

/* Preparation: each renderer once untimed (the process's first touch of
   its memory), then PREP_RUNS times, the medians reported; shearwarp's 1-
   and 2-thread runs alternate, and VolPack's come between them, so that a
   slow spell of the machine is shared. The last of each renders. */
static void prepare(versus *s, versus_result *res)
{
    const volume *v = s->v;
    double vp_prep[PREP_RUNS], vp_cls[PREP_RUNS], sw_prep[2][PREP_RUNS];
    double sw_cls[2][PREP_RUNS], sw_enc[2][PREP_RUNS], nm, cm;
    sw_stats st;
    char err[256];
    unsigned i, k;

    side_sw_options(s->l, 1, SW_COMPOSITE_RULER, &s->o[1]);
    side_sw_options(s->l, 2, SW_COMPOSITE_RULER, &s->o[2]);
    s->o[SIDE_CUBIC] = s->o[1];
    s->o[SIDE_CUBIC].frame.warp_filter = SW_WARP_CUBIC;
    side_sw_init(&s->sw, v, s->l);
    if (bench_vp_create(v->data, v->dims, s->l, s->w, s->h, &s->vp, &nm, &cm, err,
                        sizeof(err)) != 0)
        die("%s", err);
    res->first_prep_ms[0] = nm + cm;
    bench_vp_destroy(s->vp);
    res->first_prep_ms[1] = side_sw_prep(&s->sw, &s->o[1]);
    sw_renderer_destroy(s->sw.r);
    for (i = 0; i < PREP_RUNS; i++) {
        if (bench_vp_create(v->data, v->dims, s->l, s->w, s->h, &s->vp, &nm, &cm, err,
                            sizeof(err)) != 0)
            die("%s", err);
        vp_prep[i] = nm + cm;
        vp_cls[i] = cm;
        if (i + 1 < PREP_RUNS)
            bench_vp_destroy(s->vp);
        sw_prep[1][i] = side_sw_prep(&s->sw, &s->o[2]);
        sw_renderer_get_stats(s->sw.r, &st);
        sw_cls[1][i] = st.classify_ms;
        sw_enc[1][i] = st.encode_ms;
        sw_renderer_destroy(s->sw.r);
        sw_prep[0][i] = side_sw_prep(&s->sw, &s->o[1]);
        sw_renderer_get_stats(s->sw.r, &st);
        sw_cls[0][i] = st.classify_ms;
        sw_enc[0][i] = st.encode_ms;
        if (i + 1 < PREP_RUNS)
            sw_renderer_destroy(s->sw.r);
    }
    res->prep_ms[0] = stats_median(vp_prep, PREP_RUNS);
    res->classify_ms[0] = stats_median(vp_cls, PREP_RUNS);
    res->encode_ms[0] = NAN; /* VolPack classifies and encodes in one pass */
    res->classified_bytes[0] = bench_vp_classified_bytes(s->vp);
    res->prep_ms[1] = res->prep_ms[SIDE_CUBIC] = stats_median(sw_prep[0], PREP_RUNS);
    res->prep_ms[2] = stats_median(sw_prep[1], PREP_RUNS);
    for (k = 1; k < NSIDES; k++) {
        res->classify_ms[k] = stats_median(sw_cls[k == 2], PREP_RUNS);
        res->encode_ms[k] = stats_median(sw_enc[k == 2], PREP_RUNS);
        res->classified_bytes[k] = st.rle_bytes;
    }
}

/* Row who's frame at azimuth az into its picture; returns ms. */
static double frame(versus *s, unsigned who, double az)
{
    if (who == 0)
        return side_vp_frame(s->vp, az, s->c->elevation, s->w, s->h, s->rgb, s->img[0]);
    side_check(s->sw.ctx, sw_renderer_set_options(s->sw.r, &s->o[who].frame), "options");
    return side_sw_frame(&s->sw, az, s->c->elevation, s->w, s->h, s->img[who]);
}

/* After a warm-up the rows take turns frame by frame, the order rotating
   each view, so that none gets a warmer cache or a quieter machine. */
static void time_frames(versus *s, FILE *frames_csv, versus_result *res)
{
    const config *c = s->c;
    double times[NSIDES][MAX_VIEWS], psnr_sum = 0.0;
    size_t px = (size_t)s->w * s->h;
    unsigned i, k;

    for (i = 0; i < WARMUP_VIEWS; i++) {
        double az = 360.0 * i / WARMUP_VIEWS + 5.0;
        for (k = 0; k < NSIDES; k++)
            frame(s, k, az);
    }
    for (i = 0; i < c->views; i++) {
        double az = 360.0 * i / c->views, p;
        for (k = 0; k < NSIDES; k++) {
            unsigned who = (i + k) % NSIDES;
            times[who][i] = frame(s, who, az);
        }
        p = stats_psnr_rgb(s->img[0], s->img[1], px);
        psnr_sum += p;
        if (p < res->psnr_min)
            res->psnr_min = p;
        if (memcmp(s->img[1], s->img[2], px * 4) != 0)
            res->threads_identical = 0;
        if (i == 0 || stats_coverage(s->img[0], px) < res->coverage_vp)
            res->coverage_vp = stats_coverage(s->img[0], px);
        if (i == 0 || stats_coverage(s->img[1], px) < res->coverage_sw)
            res->coverage_sw = stats_coverage(s->img[1], px);
        if (frames_csv != NULL)
            fprintf(frames_csv, "%s,%g,%.4f,%.4f,%.4f,%.2f,%.4f\n", s->v->name, az, times[0][i],
                    times[1][i], times[2][i], p, times[SIDE_CUBIC][i]);
        if (c->write_png && (i == 0 || i * 4 % c->views == 0 || i == c->views / 12)) {
            write_pair_png(c, s->sw.ctx, s->v, "volpack", az, s->img[0], s->w, s->h);
            write_pair_png(c, s->sw.ctx, s->v, "shearwarp", az, s->img[1], s->w, s->h);
        }
    }
    res->psnr_mean = psnr_sum / c->views;
    for (k = 0; k < NSIDES; k++)
        res->frame[k] = stats_spread(times[k], c->views);
}

versus_result versus_run(const config *c, const volume *v, const bench_look *l, uint32_t w,
                         uint32_t h, FILE *frames_csv)
{
    versus_result res;
    versus s;
    sw_stats st;
    unsigned k;

    memset(&res, 0, sizeof(res));
    res.psnr_min = 99.0;
    res.threads_identical = 1;
    memset(&s, 0, sizeof(s));
    s.c = c;
    s.v = v;
    s.l = l;
    s.w = w;
    s.h = h;
    s.rgb = xmalloc((size_t)w * h * 3);
    for (k = 0; k < NSIDES; k++)
        s.img[k] = xmalloc((size_t)w * h * 4);

    measure_peaks(&s, &res);
    prepare(&s, &res);
    time_frames(&s, frames_csv, &res);
    sw_renderer_get_stats(s.sw.r, &st);
    res.isa = st.isa;

    bench_vp_destroy(s.vp);
    side_sw_free(&s.sw);
    for (k = 0; k < NSIDES; k++)
        free(s.img[k]);
    free(s.rgb);
    return res;
}

void versus_print(const volume *v, const bench_look *l, uint32_t w, uint32_t h, const config *c,
                  const versus_result *r, FILE *csv)
{
    char dr[128], gr[128];
    unsigned k;

    look_describe_ramp(dr, sizeof(dr), &l->density);
    look_describe_ramp(gr, sizeof(gr), &l->gradient);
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
