/*
 * bench_side.c - each renderer's side of the comparison: shearwarp
 * through include/shearwarp.h, set to do VolPack's work, and VolPack
 * through bench_volpack.h, its picture moved onto shearwarp's grid.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "tool_util.h"

/* ---- shearwarp side ----------------------------------------------------- */

void side_check(sw_context *ctx, sw_status st, const char *what)
{
    if (st != SW_OK) {
        fprintf(stderr, "bench: shearwarp %s: %s\n", what, sw_context_error(ctx));
        exit(70);
    }
}

void side_sw_options(const bench_look *l, unsigned threads, sw_composite mode, side_options *o)
{
    sw_renderer_options_init(&o->made_for);
    sw_render_options_init(&o->frame);
    o->made_for.min_opacity = l->min_opacity;
    o->made_for.max_opacity = l->max_opacity;
    o->made_for.composite = o->frame.composite = mode;
    o->made_for.threads = o->frame.threads = threads;
    o->frame.shading = 1;
    o->frame.nlights = 1;
    memcpy(o->frame.lights[0], l->light, sizeof(l->light));
    o->frame.ambient = l->ambient;
    o->frame.diffuse = l->diffuse;
    o->frame.specular = l->specular;
    o->frame.shininess = l->shininess;
    o->frame.background[0] = o->frame.background[1] = o->frame.background[2] = 0.0;
    /* VolPack's work: one sample a slice (the default adds one between
       slices at oblique views; make quality times that) and its warp
       (versus_run times the default's cubic too); the paper's experiment
       compares compositing paths, after which the warp is the same for
       both */
    o->frame.slice_samples = 1;
    o->frame.warp_filter = SW_WARP_BILINEAR;
}

void side_sw_init(side_sw *s, const volume *v, const bench_look *l)
{
    sw_volume_desc d;
    unsigned i;

    memset(s, 0, sizeof(*s));
    if (sw_context_create(NULL, &s->ctx) != SW_OK)
        die("cannot create a shearwarp context");
    sw_volume_desc_init(&d);
    memcpy(d.dims, v->dims, sizeof(d.dims));
    side_check(s->ctx, sw_volume_create(s->ctx, &d, v->data, &s->vol), "volume");
    side_check(s->ctx, sw_transfer_create(s->ctx, &s->tf), "transfer");
    for (i = 0; i < l->density.count; i++)
        side_check(s->ctx, sw_transfer_add_opacity(s->tf, l->density.x[i], l->density.y[i]),
                   "opacity point");
    for (i = 0; i < l->gradient.count; i++)
        side_check(s->ctx, sw_transfer_add_gradient(s->tf, l->gradient.x[i], l->gradient.y[i]),
                   "gradient point");
}

double side_sw_prep(side_sw *s, const side_options *o)
{
    double t0 = now_ms(), ms;
    side_check(s->ctx, sw_renderer_create(s->ctx, s->vol, s->tf, &o->made_for, &s->r),
               "renderer");
    ms = now_ms() - t0;
    side_check(s->ctx, sw_renderer_set_options(s->r, &o->frame), "options");
    return ms;
}

void side_sw_free(side_sw *s)
{
    sw_renderer_destroy(s->r);
    sw_transfer_destroy(s->tf);
    sw_volume_destroy(s->vol);
    sw_context_destroy(s->ctx);
    memset(s, 0, sizeof(*s));
}

double side_sw_frame(side_sw *s, double az, double el, uint32_t w, uint32_t h, uint8_t *rgba)
{
    sw_view view;
    double t0;
    sw_view_init(&view);
    view.azimuth = az;
    view.elevation = el;
    t0 = now_ms();
    side_check(s->ctx, sw_render(s->r, &view, w, h, rgba, (size_t)w * 4), "render");
    return now_ms() - t0;
}

/* ---- VolPack side ------------------------------------------------------- */

double side_vp_frame(bench_vp *vp, double az, double el, uint32_t w, uint32_t h, uint8_t *rgb,
                     uint8_t *rgba)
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
