/*
 * quality_project.c - the value projections against the reference ray
 * caster: MIP, MinIP, the mean, the X-ray and the iso-surface of
 * brainsmall and of the vessel phantom (tests/vessels.c: thin bright
 * tubes in noise), at the real-data views, PSNR of the displayed grey
 * (8-bit codes of g, whose alpha and luminance are the same; iso's lit
 * grey) and the largest difference, inside
 * the volume's silhouette (the box's edge is a step the warp spreads over
 * two pixels, measured by the other tables).
 *
 * Both sides take the renderer's floor (the background level) and one
 * window: the background to the 99th percentile above it (to the largest
 * value for MIP, to a fifth of the way for the mean, which sits far below
 * the maximum); the X-ray's attenuation gives a ray through 100 voxels of
 * the window's top value an optical depth of 2; the iso-surface is at the
 * window's middle, lit by the default light (its grey is compared).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../tests/reference.h"
#include "../tests/vessels.h"
#include "quality.h"
#include "tool_util.h"

#define PROJECT_MODES 5

static const sw_projection modes[PROJECT_MODES] = {SW_PROJECTION_MIP, SW_PROJECTION_MINIP,
                                                   SW_PROJECTION_MEAN, SW_PROJECTION_XRAY,
                                                   SW_PROJECTION_ISO};

typedef struct project_scene {
    const char *name;
    sw_volume *vol;
    double floor, lo, hi, max;
} project_scene;

static void check(sw_context *ctx, sw_status st, const char *what)
{
    if (st != SW_OK)
        die("%s: %s", what, sw_context_error(ctx));
}

static void window_of(const project_scene *s, sw_projection m, double *lo, double *hi)
{
    *lo = s->lo;
    *hi = m == SW_PROJECTION_MIP    ? s->max
          : m == SW_PROJECTION_MEAN ? s->lo + (s->hi - s->lo) / 5
                                    : s->hi;
}

/* One mode at one view: PSNR and largest difference, in 8-bit codes. */
static void one(sw_context *ctx, sw_renderer *r, const project_scene *s, sw_projection m,
                double az, double el, uint32_t n, double step, output *out, double *psnr,
                double *worst)
{
    const size_t np = (size_t)n * n;
    double *ref = malloc(np * 4 * sizeof(double)), *val = malloc(np * sizeof(double));
    double *a = malloc(np * sizeof(double)), *b = malloc(np * sizeof(double));
    float *got = malloc(np * 4 * sizeof(float));
    uint8_t *png = malloc(np * 4);
    reference_projection p;
    sw_render_options o;
    sw_frame f;
    sw_view v;
    size_t i, used = 0;
    char name[128], tag[64];

    if (!ref || !val || !a || !b || !got || !png)
        die("out of memory");
    sw_render_options_init(&o);
    o.projection = m;
    window_of(s, m, &o.window_lo, &o.window_hi);
    o.xray_mu = 2.0 / 100.0;
    o.iso_value = s->lo + 0.5 * (s->hi - s->lo);
    o.threads = 1;
    check(ctx, sw_renderer_set_options(r, &o), "projection options");
    memset(&f, 0, sizeof(f));
    f.width = f.height = n;
    f.rgba = got;
    f.rgba_stride = 4 * (size_t)n;
    sw_view_init(&v);
    v.azimuth = az;
    v.elevation = el;
    check(ctx, sw_render_frame(r, &v, &f), "projection frame");
    p.mode = m;
    p.floor = s->floor;
    p.lo = o.window_lo;
    p.hi = o.window_hi;
    p.xray_mu = o.xray_mu;
    p.iso = o.iso_value;
    p.frame = &o;
    if (reference_project(s->vol, &p, &v, n, n, step, val, ref, NULL) != 0)
        die("out of memory for the reference projection");
    *worst = 0.0;
    for (i = 0; i < np; i++) {
        const uint32_t x = (uint32_t)(i % n), y = (uint32_t)(i / n);
        /* iso: the lit grey of an opaque surface; else g, the opacity */
        const unsigned ch = m == SW_PROJECTION_ISO ? 0 : 3;
        const double g = fmin(1.0, fmax(0.0, got[4 * i + ch]));
        int inside = 1, dx, dy;
        for (dy = -1; dy <= 1; dy++)
            for (dx = -1; dx <= 1; dx++) {
                const long xx = (long)x + dx, yy = (long)y + dy;
                if (xx < 0 || yy < 0 || xx >= (long)n || yy >= (long)n ||
                    isnan(val[(size_t)yy * n + (size_t)xx]))
                    inside = 0;
            }
        png[4 * i] = png[4 * i + 1] = png[4 * i + 2] = (uint8_t)lround(255.0 * g);
        png[4 * i + 3] = 255;
        if (!inside)
            continue;
        a[used] = floor(255.0 * g + 0.5);
        b[used] = floor(255.0 * fmin(1.0, ref[4 * i + ch]) + 0.5);
        *worst = fmax(*worst, fabs(a[used] - b[used]));
        used++;
    }
    *psnr = metric_psnr(a, b, used);
    view_tag(tag, sizeof(tag), az, el);
    snprintf(name, sizeof(name), "%s_%s_%s", s->name, sw_projection_name(m), tag);
    output_png(out, name, png, n, n);
    for (i = 0; i < np; i++)
        png[4 * i] = png[4 * i + 1] = png[4 * i + 2] =
            (uint8_t)lround(255.0 * fmin(1.0, ref[4 * i + (m == SW_PROJECTION_ISO ? 0 : 3)]));
    snprintf(name, sizeof(name), "%s_%s_%s_reference", s->name, sw_projection_name(m), tag);
    output_png(out, name, png, n, n);
    output_csv(out, "projection", s->name, tag, sw_projection_name(m), "psnr_db", *psnr);
    output_csv(out, "projection", s->name, tag, sw_projection_name(m), "max_diff", *worst);
    free(ref);
    free(val);
    free(a);
    free(b);
    free(got);
    free(png);
}

static void run_scene(const config *c, output *out, project_scene *s, double worst_psnr[])
{
    sw_context *ctx = out->ctx;
    sw_renderer_options ro;
    sw_default_info info;
    sw_transfer *tf;
    sw_renderer *r;
    double lo, hi;
    unsigned k, m;

    check(ctx, sw_default_analyze(s->vol, &info), "statistics");
    sw_volume_range(s->vol, &lo, &hi);
    s->floor = s->lo = info.background;
    s->hi = info.percentiles[SW_DEFAULT_PERCENTILES - 1];
    s->max = hi;
    check(ctx, sw_transfer_create(ctx, &tf), "transfer function");
    check(ctx, sw_transfer_ramp(tf, info.lo, info.hi, info.alpha), "ramp");
    sw_renderer_options_init(&ro);
    ro.values = 1;
    ro.threads = 1;
    check(ctx, sw_renderer_create(ctx, s->vol, tf, &ro, &r), "renderer with values");
    printf("%-12s %-12s", s->name, "view");
    for (m = 0; m < PROJECT_MODES; m++)
        printf("  %14s", sw_projection_name(modes[m]));
    printf("\n");
    for (m = 0; m < PROJECT_MODES; m++)
        worst_psnr[m] = PSNR_CAP;
    for (k = 0; k < c->nviews; k++) {
        char tag[64];
        view_tag(tag, sizeof(tag), c->brain_views[k][0], c->brain_views[k][1]);
        printf("%-12s %-12s", "", tag);
        for (m = 0; m < PROJECT_MODES; m++) {
            double psnr, worst;
            one(ctx, r, s, modes[m], c->brain_views[k][0], c->brain_views[k][1], c->real_size,
                c->ref_step, out, &psnr, &worst);
            printf("  %7.2f %6.0f", psnr, worst);
            worst_psnr[m] = fmin(worst_psnr[m], psnr);
        }
        printf("\n");
    }
    sw_renderer_destroy(r);
    sw_transfer_destroy(tf);
}

int run_projections(const config *c, output *out)
{
    project_scene scenes[2];
    double worst[2][PROJECT_MODES];
    uint32_t dims[3];
    uint8_t *data = load_brainsmall(dims);
    sw_volume_desc d;
    unsigned i, m;
    int bad = 0;

    printf("\nvalue projections against the reference ray caster (step %g voxel): PSNR\n"
           "(dB) / largest difference (8-bit codes) of the grey inside the silhouette\n",
           c->ref_step);
    sw_volume_desc_init(&d);
    memcpy(d.dims, dims, sizeof(d.dims));
    scenes[0].name = "brainsmall";
    check(out->ctx, sw_volume_create(out->ctx, &d, data, &scenes[0].vol), "brainsmall");
    free(data);
    scenes[1].name = "vessels";
    scenes[1].vol = vessels_volume(out->ctx, c->smoke ? 32 : 96);
    if (scenes[1].vol == NULL)
        die("cannot make the vessel phantom");
    for (i = 0; i < 2; i++) {
        run_scene(c, out, &scenes[i], worst[i]);
        for (m = 0; m < PROJECT_MODES; m++)
            if (!(worst[i][m] >= PROJECT_SMOKE_PSNR)) {
                printf("quality: projection %s of %s: PSNR %.2f dB below %g\n",
                       sw_projection_name(modes[m]), scenes[i].name, worst[i][m],
                       PROJECT_SMOKE_PSNR);
                bad = 1;
            }
        sw_volume_destroy(scenes[i].vol);
    }
    return bad;
}
