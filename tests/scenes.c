/*
 * scenes.c - see scenes.h.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "reference.h"
#include "scenes.h"
#include "testctx.h"

/* A translucent ball with a soft edge (measured: mean <= 0.065, p99 2,
   max 4). */
const sc_tolerance SC_TRANSLUCENT = {0.12, 2, 6};
/* Shaded blobs (measured: mean <= 0.081, p99 2, max 20). The maximum is a
   handful of voxels on silhouettes, where the normal turns away from the
   viewer: two-sided lighting flips such a normal, and its quantisation
   (at most 1.9 degrees, shade.c) can put the flip on the other side of the
   exact one. */
const sc_tolerance SC_SHADED = {0.15, 3, 24};
/* An opaque ball (0.9 a voxel): its edge goes from clear to opaque within
   about one intermediate pixel, and the warp interpolates opacity between
   intermediate pixels where the reference evaluates each final pixel
   exactly (measured: mean 0.47, p99 14, max 36); the quality issue
   supersamples the intermediate image to close this. */
const sc_tolerance SC_OPAQUE_EDGE = {0.6, 16, 40};

/* A ball of value `inside` and radius r (physical units), its edge a
   linear ramp `edge` units wide centred on r. */
sw_volume *sc_ball(uint32_t n, double r, double inside, const double spacing[3], double edge)
{
    sw_volume_desc d;
    sw_volume *vol;
    uint8_t *data = malloc((size_t)n * n * n);
    uint32_t x, y, z;
    size_t i = 0;
    double c = (n - 1) * 0.5;
    for (z = 0; z < n; z++)
        for (y = 0; y < n; y++)
            for (x = 0; x < n; x++, i++) {
                double dx = (x - c) * spacing[0], dy = (y - c) * spacing[1],
                       dz = (z - c) * spacing[2];
                double t = (r + 0.5 * edge - sqrt(dx * dx + dy * dy + dz * dz)) / edge;
                t = t < 0 ? 0 : t > 1 ? 1 : t;
                data[i] = (uint8_t)lround(t * inside);
            }
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = d.dims[2] = n;
    memcpy(d.spacing, spacing, sizeof(d.spacing));
    assert_int_equal(sw_volume_create(ctx, &d, data, &vol), SW_OK);
    free(data);
    return vol;
}

/* Smooth blobs of different values: colour changes, opacity changes and
   soft surfaces, for the shaded comparisons. */
sw_volume *sc_blobs(uint32_t n)
{
    static const double centre[4][4] = {{0.35, 0.40, 0.45, 220},
                                        {0.65, 0.55, 0.40, 150},
                                        {0.50, 0.30, 0.65, 100},
                                        {0.45, 0.70, 0.60, 180}};
    sw_volume_desc d;
    sw_volume *vol;
    uint8_t *data = malloc((size_t)n * n * n);
    uint32_t x, y, z;
    size_t i = 0;
    for (z = 0; z < n; z++)
        for (y = 0; y < n; y++)
            for (x = 0; x < n; x++, i++) {
                double v = 0;
                int b;
                for (b = 0; b < 4; b++) {
                    double dx = x / (double)n - centre[b][0], dy = y / (double)n - centre[b][1],
                           dz = z / (double)n - centre[b][2];
                    v += centre[b][3] * exp(-(dx * dx + dy * dy + dz * dz) / 0.012);
                }
                data[i] = (uint8_t)(v > 255 ? 255 : v);
            }
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = d.dims[2] = n;
    assert_int_equal(sw_volume_create(ctx, &d, data, &vol), SW_OK);
    free(data);
    return vol;
}

sw_transfer *sc_blob_tf(void)
{
    sw_transfer *tf;
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 40, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 120, 0.08), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 200, 0.6), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 40, 0.2, 0.4, 1.0), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 140, 1.0, 0.8, 0.3), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 220, 1.0, 1.0, 1.0), SW_OK);
    return tf;
}

/* A uniform translucent material: value 200 has opacity `alpha`. */
sw_transfer *sc_uniform_tf(double alpha)
{
    sw_transfer *tf;
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 0, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 200, alpha), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 0, 1.0, 0.6, 0.3), SW_OK);
    return tf;
}

sc_diff sc_compare(const uint8_t *a, const uint8_t *b, size_t npixels)
{
    sc_diff d = {0, 0, 0.0};
    size_t hist[256] = {0}, i, seen = 0;
    int e;
    for (i = 0; i < 4 * npixels; i++) {
        e = abs((int)a[i] - (int)b[i]);
        hist[e]++;
        if (e > d.max)
            d.max = e;
        d.mean += e;
    }
    d.mean /= 4.0 * npixels;
    for (e = 0; e < 256; e++) {
        seen += hist[e];
        if (seen >= 0.99 * 4 * npixels) {
            d.p99 = e;
            break;
        }
    }
    return d;
}

void sc_options_init(sc_options *o)
{
    sw_renderer_options_init(&o->made_for);
    sw_render_options_init(&o->frame);
}

/* The frame options once the renderer is made. */
static sw_status set_frame(sw_status st, const sc_options *o, sw_renderer **out)
{
    if (st == SW_OK && (st = sw_renderer_set_options(*out, &o->frame)) != SW_OK) {
        sw_renderer_destroy(*out);
        *out = NULL;
    }
    return st;
}

sw_status sc_create(sw_context *c, const sw_volume *vol, const sw_transfer *tf,
                    const sc_options *o, sw_renderer **out)
{
    *out = NULL;
    return set_frame(sw_renderer_create(c, vol, tf, &o->made_for, out), o, out);
}

sw_status sc_create_labels(sw_context *c, const sw_volume *vol, const sw_labels *labels,
                           const sc_options *o, sw_renderer **out)
{
    *out = NULL;
    return set_frame(sw_renderer_create_labels(c, vol, labels, &o->made_for, out), o, out);
}

uint8_t *sc_render(const sw_volume *vol, const sw_transfer *tf, const sc_options *o, double az,
                   double el, uint32_t w, uint32_t h)
{
    sw_renderer *r;
    sw_view v;
    uint8_t *img = malloc((size_t)w * h * 4);
    assert_int_equal(sc_create(ctx, vol, tf, o, &r), SW_OK);
    sw_view_init(&v);
    v.azimuth = az;
    v.elevation = el;
    assert_int_equal(sw_render(r, &v, w, h, img, (size_t)w * 4), SW_OK);
    sw_renderer_destroy(r);
    return img;
}

/* The float RGBA of a frame rendered with depth (the kernels' depth
   variants), 4 floats a pixel. */
float *sc_render_with_depth(const sw_volume *vol, const sw_transfer *tf, const sc_options *o,
                            double az, double el, uint32_t w, uint32_t h)
{
    sw_renderer *r;
    sw_view v;
    sw_frame f;
    float *rgba = malloc((size_t)w * h * 4 * sizeof(float));
    float *depth = malloc((size_t)w * h * sizeof(float));
    assert_int_equal(sc_create(ctx, vol, tf, o, &r), SW_OK);
    sw_view_init(&v);
    v.azimuth = az;
    v.elevation = el;
    memset(&f, 0, sizeof(f));
    f.width = w;
    f.height = h;
    f.rgba = rgba;
    f.rgba_stride = 4 * (size_t)w;
    f.depth = depth;
    f.depth_stride = w;
    f.depth_threshold = 0.5;
    assert_int_equal(sw_render_frame(r, &v, &f), SW_OK);
    sw_renderer_destroy(r);
    free(depth);
    return rgba;
}

void sc_check_reference(const sw_volume *vol, const sw_transfer *tf, const sc_options *o,
                        double az, double el, sc_tolerance tol)
{
    const uint32_t w = 96, h = 96;
    double *ref = malloc((size_t)w * h * 4 * sizeof(double));
    uint8_t *ref8 = malloc((size_t)w * h * 4);
    uint8_t *img;
    sw_view v;
    sc_diff d;

    img = sc_render(vol, tf, o, az, el, w, h);
    sw_view_init(&v);
    v.azimuth = az;
    v.elevation = el;
    assert_int_equal(reference_render(vol, tf, &o->made_for, &o->frame, &v, w, h, 0.05, ref),
                     0);
    reference_to_rgba8(ref, w * h, o->frame.background, ref8);
    d = sc_compare(img, ref8, (size_t)w * h);
    print_message("reference az %5.1f el %5.1f shading %d %s: mean %.3f p99 %d max %d (/255)\n",
                  az, el, o->frame.shading,
                  o->frame.composite == SW_COMPOSITE_FLOAT ? "float" : "ruler", d.mean, d.p99,
                  d.max);
    assert_true(d.mean <= tol.mean);
    assert_true(d.p99 <= tol.p99);
    assert_true(d.max <= tol.max);
    free(ref);
    free(ref8);
    free(img);
}

sw_volume *sc_noisy_ball(uint32_t n)
{
    const double c = 0.5 * (n - 1.0), r = 0.4 * n;
    uint8_t *data = malloc((size_t)n * n * n);
    uint32_t x, y, z, state = 12345;
    size_t i = 0;
    sw_volume_desc d;
    sw_volume *vol;
    assert_non_null(data);
    for (z = 0; z < n; z++)
        for (y = 0; y < n; y++)
            for (x = 0; x < n; x++, i++) {
                const double ex = x - c, ey = y - c, ez = z - c;
                state = state * 1664525u + 1013904223u;
                data[i] = ex * ex + ey * ey + ez * ez < r * r
                              ? (uint8_t)(120 + (state >> 24) * 60 / 255)
                              : 0;
            }
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = d.dims[2] = n;
    assert_int_equal(sw_volume_create(ctx, &d, data, &vol), SW_OK);
    free(data);
    return vol;
}

sw_renderer *sc_values_renderer(const sw_volume *vol, double floor_level, unsigned threads)
{
    sw_renderer_options ro;
    sw_transfer *tf;
    sw_renderer *r = NULL;
    sw_renderer_options_init(&ro);
    ro.values = 1;
    ro.values_floor = floor_level;
    ro.threads = threads;
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_ramp(tf, 0, 255, 0.5), SW_OK);
    assert_int_equal(sw_renderer_create(ctx, vol, tf, &ro, &r), SW_OK);
    sw_transfer_destroy(tf);
    return r;
}
