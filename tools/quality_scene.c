/*
 * quality_scene.c - the four scenes of tools/quality (the analytic ball
 * and slab, brainsmall, Marschner-Lobb): each a volume with its look,
 * picture size and views, and every renderer made for it, shearwarp's
 * modes and VolPack alike.
 */
#include <stdlib.h>
#include <string.h>

#include "quality.h"
#include "tool_util.h"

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
void scene_options(const scene *s, const mode *m, mode_options *o)
{
    const bench_look *l = &s->look;
    sw_renderer_options_init(&o->made_for);
    sw_render_options_init(&o->frame);
    o->made_for.min_opacity = l->min_opacity;
    o->made_for.max_opacity = l->max_opacity;
    o->frame.shading = s->shaded;
    o->frame.nlights = 1;
    memcpy(o->frame.lights[0], l->light, sizeof(l->light));
    o->frame.ambient = l->ambient;
    o->frame.diffuse = l->diffuse;
    o->frame.specular = l->specular;
    o->frame.shininess = l->shininess;
    o->frame.background[0] = o->frame.background[1] = o->frame.background[2] = 0.0;
    o->made_for.threads = o->frame.threads = 1;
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
        mode_options o;
        scene_options(s, &renderer_modes[k], &o);
        sw_check(s->ctx, sw_renderer_create(s->ctx, s->vol, s->tf, &o.made_for, &s->r[k]),
                 renderer_modes[k].name);
        sw_check(s->ctx, sw_renderer_set_options(s->r[k], &o.frame), renderer_modes[k].name);
    }
    if (bench_vp_create(s->data, s->dims, &s->look, s->w, s->h, &s->vp, &nm, &cm, err,
                        sizeof(err)) != 0)
        die("%s: %s", s->name, err);
}

void scene_close(scene *s)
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
double scene_render(scene *s, size_t k, double az, double el, uint8_t *rgba)
{
    double t0 = now_ms(), t;
    size_t i, n = (size_t)s->w * s->h;
    if (k < NMODES) {
        sw_view v;
        sw_view_init(&v);
        v.azimuth = az;
        v.elevation = el;
        sw_check(s->ctx, sw_render(s->r[k], &v, s->w, s->h, rgba, (size_t)s->w * 4),
                 renderer_modes[k].name);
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

static void make_ball(const config *c, scene *s)
{
    memset(s, 0, sizeof(*s));
    s->name = "ball";
    s->dims[0] = s->dims[1] = s->dims[2] = c->ball_n;
    s->data = analytic_volume(&c->ball, s->dims);
    s->look = look_unshaded(c->ball.opacity);
    snprintf(s->about, sizeof(s->about),
             "%u^3, radius %g, raised-cosine edge %g voxels, opacity %g a voxel, "
             "unshaded, %ux%u",
             c->ball_n, c->ball.radius, c->ball.edge, c->ball.opacity, c->analytic_size,
             c->analytic_size);
    s->w = s->h = c->analytic_size;
}

static void make_slab(const config *c, scene *s)
{
    memset(s, 0, sizeof(*s));
    s->name = "slab";
    s->dims[0] = s->dims[1] = s->dims[2] = c->slab_n;
    s->data = analytic_volume(&c->slab, s->dims);
    s->look = look_unshaded(c->slab.opacity);
    snprintf(s->about, sizeof(s->about),
             "%u^3, box %gx%gx%g (z the thin side, facing azimuth 0), edge %g voxels, "
             "opacity %g, unshaded, %ux%u",
             c->slab_n, 2 * c->slab.half[0], 2 * c->slab.half[1], 2 * c->slab.half[2],
             c->slab.edge, c->slab.opacity, c->analytic_size, c->analytic_size);
    s->w = s->h = c->analytic_size;
}

static void make_brain(const config *c, scene *s)
{
    memset(s, 0, sizeof(*s));
    s->name = "brainsmall";
    s->data = load_brainsmall(s->dims);
    s->look = look_shaded();
    s->look.density.count = 3;
    s->look.density.x[0] = 0;
    s->look.density.y[0] = 0.0f;
    s->look.density.x[1] = 24;
    s->look.density.y[1] = 1.0f;
    s->look.density.x[2] = 255;
    s->look.density.y[2] = 1.0f;
    s->shaded = 1;
    s->w = s->h = c->real_size;
    snprintf(s->about, sizeof(s->about),
             "128x128x84 MRI, the bench's look (density 0:0 24:1, gradient 5:0 20:1, "
             "min opacity 0.05), max opacity 0.999, shaded, %ux%u",
             c->real_size, c->real_size);
    s->views = c->brain_views;
    s->nviews = c->nviews;
}

static void make_ml(const config *c, scene *s)
{
    memset(s, 0, sizeof(*s));
    s->name = "ml";
    s->data = ml_volume(c->ml_n, s->dims);
    s->look = look_shaded();
    /* a tent on the isovalue, so that the picture is the isosurface and
       not the faces where the cube cuts the solid (whose shading hangs on
       each renderer's gradients at the faces) */
    s->look.density.count = 5;
    s->look.density.x[0] = 0;
    s->look.density.y[0] = 0.0f;
    s->look.density.x[1] = 115;
    s->look.density.y[1] = 0.0f;
    s->look.density.x[2] = 128;
    s->look.density.y[2] = 1.0f;
    s->look.density.x[3] = 140;
    s->look.density.y[3] = 0.0f;
    s->look.density.x[4] = 255;
    s->look.density.y[4] = 0.0f;
    s->look.gradient = ramp2(0, 1.0f, 221, 1.0f);
    s->shaded = 1;
    s->w = s->h = c->real_size;
    snprintf(s->about, sizeof(s->about),
             "Marschner-Lobb %u^3 (fM 6, alpha 0.25), density tent 115:0 128:1 140:0 "
             "(0.45..0.55), no gradient ramp, min opacity 0.05, shaded, %ux%u",
             c->ml_n, c->real_size, c->real_size);
    s->views = c->ml_views;
    s->nviews = c->nviews;
}

void scene_open_all(const config *c, scene *ball, scene *slab, scene *brain, scene *ml)
{
    scene *all[4] = {ball, slab, brain, ml};
    size_t i;
    make_ball(c, ball);
    make_slab(c, slab);
    make_brain(c, brain);
    make_ml(c, ml);
    for (i = 0; i < 4; i++) {
        all[i]->vp_shift[0] = all[i]->vp_shift[1] = all[i]->vp_shift[2] = c->vp_shift;
        all[i]->vp_pixel[0] = all[i]->vp_pixel[1] = c->vp_pixel;
        scene_open(all[i]);
    }
}
