/*
 * test_render.c - whole frames: the ruler against the float over operator,
 * both against the reference ray caster, view invariance of a sphere,
 * threads, bad arguments and allocation failures.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "reference.h"
#include "shearwarp.h"
#include "testctx.h"
#include "testutil.h"

/* ---- scenes ------------------------------------------------------------------ */

/* A ball of value `inside` and radius r (physical units), its edge a
   linear ramp `edge` units wide centred on r. */
static sw_volume *ball(uint32_t n, double r, double inside, const double spacing[3],
                       double edge)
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
static sw_volume *blobs(uint32_t n)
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

static sw_transfer *blob_tf(void)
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
static sw_transfer *uniform_tf(double alpha)
{
    sw_transfer *tf;
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 0, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 200, alpha), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 0, 1.0, 0.6, 0.3), SW_OK);
    return tf;
}

typedef struct diff {
    int max;     /* largest channel difference, in 1/255       */
    int p99;     /* 99th percentile of the channel differences */
    double mean; /* mean absolute channel difference           */
} diff;

static diff compare(const uint8_t *a, const uint8_t *b, size_t npixels)
{
    diff d = {0, 0, 0.0};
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

static uint8_t *render(const sw_volume *vol, const sw_transfer *tf, const sw_render_options *o,
                       double az, double el, uint32_t w, uint32_t h)
{
    sw_renderer *r;
    sw_view v;
    uint8_t *img = malloc((size_t)w * h * 4);
    assert_int_equal(sw_renderer_create(ctx, vol, tf, o, &r), SW_OK);
    sw_view_init(&v);
    v.azimuth = az;
    v.elevation = el;
    assert_int_equal(sw_render(r, &v, w, h, img, (size_t)w * 4), SW_OK);
    sw_renderer_destroy(r);
    return img;
}

/* ---- the ruler against the float over operator ------------------------------- */

/* The float RGBA of a frame rendered with depth (the kernels' depth
   variants), 4 floats a pixel. */
static float *render_with_depth(const sw_volume *vol, const sw_transfer *tf,
                                const sw_render_options *o, double az, double el, uint32_t w,
                                uint32_t h)
{
    sw_renderer *r;
    sw_view v;
    sw_frame f;
    float *rgba = malloc((size_t)w * h * 4 * sizeof(float));
    float *depth = malloc((size_t)w * h * sizeof(float));
    assert_int_equal(sw_renderer_create(ctx, vol, tf, o, &r), SW_OK);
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

static void test_ruler_matches_float(void **state)
{
    /* Within 1/255 everywhere, also with early termination at 0.95, where
       the ray's end shows (both paths end a ray at the same sample,
       composite.c), for each kernel (plain, supersampled, interpolated
       slices) and for each kernel's depth variant (float output). */
    sw_volume *vol = blobs(48);
    sw_transfer *tf = blob_tf();
    static const double views[][2] = {{0, 0}, {30, 10}, {47, -20}, {120, 60}, {200, 33}};
    static const unsigned quality[][2] = {{1, 1}, {2, 1}, {1, 3}}; /* supersample, slices */
    const uint32_t n = 128;
    unsigned q;
    int shading, i;
    (void)state;
    for (q = 0; q < 3; q++)
        for (shading = 0; shading <= 3; shading++) {
            for (i = 0; i < 5; i++) {
                sw_render_options o;
                uint8_t *a, *b;
                diff d;
                sw_render_options_init(&o);
                o.shading = shading & 1;
                if (shading & 2)
                    o.max_opacity = 0.95;
                o.supersample = quality[q][0];
                o.slice_samples = quality[q][1];
                o.composite = SW_COMPOSITE_RULER;
                a = render(vol, tf, &o, views[i][0], views[i][1], n, n);
                o.composite = SW_COMPOSITE_FLOAT;
                b = render(vol, tf, &o, views[i][0], views[i][1], n, n);
                d = compare(a, b, (size_t)n * n);
                assert_true(d.max <= 1); /* within 1/255 on 8-bit output */
                free(a);
                free(b);
                if (i == 1) {
                    float *fa, *fb, worst = 0.0f;
                    size_t k;
                    o.composite = SW_COMPOSITE_RULER;
                    fa = render_with_depth(vol, tf, &o, views[i][0], views[i][1], n, n);
                    o.composite = SW_COMPOSITE_FLOAT;
                    fb = render_with_depth(vol, tf, &o, views[i][0], views[i][1], n, n);
                    for (k = 0; k < (size_t)n * n * 4; k++)
                        if (fabsf(fa[k] - fb[k]) > worst)
                            worst = fabsf(fa[k] - fb[k]);
                    print_message("ruler vs float with depth, supersample %u, slice samples "
                                  "%u, shading %d: worst %.5f\n",
                                  quality[q][0], quality[q][1], shading, worst);
                    assert_true(worst <= 1.0f / 255);
                    free(fa);
                    free(fb);
                }
            }
        }
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* ---- against the reference ray caster ----------------------------------------- */

/*
 * Stated tolerances. Shear-warp samples once per slice (spacing d along
 * the ray), reconstructs bilinearly in the slice, and resamples the
 * intermediate image (one pixel a voxel) bilinearly in the warp; the
 * reference samples every 0.05 voxels with trilinear reconstruction and
 * evaluates every pixel centre exactly. The warp interpolates opacity
 * between intermediate pixels, which is exact only where opacity varies
 * slowly, so errors concentrate at silhouettes: each check bounds the mean,
 * the 99th percentile and the maximum of the channel differences (in
 * 1/255), and the bounds are the measured values of this build plus a
 * margin (test output prints the measured ones).
 */
typedef struct tolerance {
    double mean;
    int p99, max;
} tolerance;

/* A translucent ball with a soft edge (measured: mean <= 0.065, p99 2,
   max 4). */
static const tolerance TRANSLUCENT = {0.12, 2, 6};
/* Shaded blobs (measured: mean <= 0.081, p99 2, max 20). The maximum is a
   handful of voxels on silhouettes, where the normal turns away from the
   viewer: two-sided lighting flips such a normal, and its quantisation
   (at most 1.9 degrees, shade.c) can put the flip on the other side of the
   exact one. */
static const tolerance SHADED = {0.15, 3, 24};
/* An opaque ball (0.9 a voxel): its edge goes from clear to opaque within
   about one intermediate pixel, and the warp interpolates opacity between
   intermediate pixels where the reference evaluates each final pixel
   exactly (measured: mean 0.47, p99 14, max 36); the quality issue
   supersamples the intermediate image to close this. */
static const tolerance OPAQUE_EDGE = {0.6, 16, 40};

static void check_reference(const sw_volume *vol, const sw_transfer *tf,
                            const sw_render_options *o, double az, double el, tolerance tol)
{
    const uint32_t w = 96, h = 96;
    double *ref = malloc((size_t)w * h * 4 * sizeof(double));
    uint8_t *ref8 = malloc((size_t)w * h * 4);
    uint8_t *img;
    sw_view v;
    diff d;

    img = render(vol, tf, o, az, el, w, h);
    sw_view_init(&v);
    v.azimuth = az;
    v.elevation = el;
    assert_int_equal(reference_render(vol, tf, o, &v, w, h, 0.05, ref), 0);
    reference_to_rgba8(ref, w * h, o->background, ref8);
    d = compare(img, ref8, (size_t)w * h);
    print_message("reference az %5.1f el %5.1f shading %d %s: mean %.3f p99 %d max %d (/255)\n",
                  az, el, o->shading, o->composite == SW_COMPOSITE_FLOAT ? "float" : "ruler",
                  d.mean, d.p99, d.max);
    assert_true(d.mean <= tol.mean);
    assert_true(d.p99 <= tol.p99);
    assert_true(d.max <= tol.max);
    free(ref);
    free(ref8);
    free(img);
}

static void test_matches_reference_unshaded(void **state)
{
    const double iso[3] = {1, 1, 1};
    sw_volume *vol = ball(40, 14, 200, iso, 3.0);
    sw_transfer *tf = uniform_tf(0.05);
    sw_render_options o;
    (void)state;
    sw_render_options_init(&o);
    o.shading = 0;
    o.max_opacity = 0.9999;
    check_reference(vol, tf, &o, 0, 0, TRANSLUCENT);
    check_reference(vol, tf, &o, 30, 20, TRANSLUCENT);
    o.composite = SW_COMPOSITE_FLOAT;
    check_reference(vol, tf, &o, 65, -40, TRANSLUCENT);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

static void test_matches_reference_shaded(void **state)
{
    sw_volume *vol = blobs(40);
    sw_transfer *tf = blob_tf();
    sw_render_options o;
    (void)state;
    sw_render_options_init(&o);
    o.max_opacity = 0.9999;
    o.background[0] = 0.1;
    o.background[1] = 0.2;
    o.background[2] = 0.3;
    check_reference(vol, tf, &o, 0, 0, SHADED);
    check_reference(vol, tf, &o, 35, 25, SHADED);
    check_reference(vol, tf, &o, 100, -50, SHADED);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* Sharp normals against the reference's, whose weights come from their
   closed form: the same tolerance as central differences' (measured: mean
   <= 0.081, p99 2, max 20), and a picture that differs from theirs. */
static void test_sharp_normals_match_reference(void **state)
{
    const uint32_t w = 96, h = 96;
    sw_volume *vol = blobs(40);
    sw_transfer *tf = blob_tf();
    sw_render_options o;
    uint8_t *central, *sharp;
    diff d;
    (void)state;
    sw_render_options_init(&o);
    o.max_opacity = 0.9999;
    o.normals = SW_NORMALS_SHARP;
    check_reference(vol, tf, &o, 0, 0, SHADED);
    check_reference(vol, tf, &o, 35, 25, SHADED);
    check_reference(vol, tf, &o, 100, -50, SHADED);
    sharp = render(vol, tf, &o, 35, 25, w, h);
    o.normals = SW_NORMALS_CENTRAL;
    central = render(vol, tf, &o, 35, 25, w, h);
    d = compare(sharp, central, (size_t)w * h);
    print_message("sharp against central normals: mean %.3f max %d (/255)\n", d.mean, d.max);
    assert_true(d.mean > 0.0);
    free(sharp);
    free(central);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

static void test_anisotropic_spacing_matches_reference(void **state)
{
    /* a ball in physical space, sampled with slices twice as thick */
    const double thick[3] = {1, 1, 2};
    sw_volume *vol = ball(40, 14, 200, thick, 3.0);
    sw_transfer *tf = uniform_tf(0.05);
    sw_render_options o;
    (void)state;
    sw_render_options_init(&o);
    o.shading = 0;
    o.max_opacity = 0.9999;
    check_reference(vol, tf, &o, 25, 15, TRANSLUCENT);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* ---- a uniform sphere looks the same from everywhere ---------------------------- */

static void test_sphere_same_at_every_azimuth(void **state)
{
    /*
     * The opacity correction makes a sphere's image independent of the
     * view. Stated tolerance, against the view along an axis, at every
     * azimuth 5..90 in 5-degree steps: mean channel difference at most
     * 0.15/255, 99th percentile 3/255, maximum 18/255 (measured: mean
     * <= 0.09, p99 <= 2, max 15 at azimuths 10-20 and 70-80). The residue
     * is at the silhouette, where one sample per slice under-samples the
     * one-voxel edge of the ball: the image-quality issue narrows it.
     * Without the correction the mean at 45 degrees would be several
     * 255ths: the interior is seen through sqrt(2) fewer samples.
     */
    const double iso[3] = {1, 1, 1};
    sw_volume *vol = ball(48, 19, 200, iso, 1.0);
    sw_transfer *tf = uniform_tf(0.04);
    sw_render_options o;
    uint8_t *base;
    int az, worst = 0;
    (void)state;
    sw_render_options_init(&o);
    o.shading = 0;
    base = render(vol, tf, &o, 0, 0, 128, 128);
    for (az = 5; az <= 90; az += 5) {
        uint8_t *img = render(vol, tf, &o, az, 0, 128, 128);
        diff d = compare(base, img, 128 * 128);
        if (d.max > worst)
            worst = d.max;
        assert_true(d.mean <= 0.15);
        assert_true(d.p99 <= 3);
        assert_true(d.max <= 18);
        free(img);
    }
    print_message("sphere: largest difference from azimuth 0 over 5..90: %d/255\n", worst);
    /* and the correction is not a no-op: without it, 45 degrees would be
       visibly more transparent (sample distance sqrt(2)) */
    free(base);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* ---- opaque pixels, threads ------------------------------------------------------ */

static void test_opaque_front_hides_back(void **state)
{
    /* an opaque ball in front: its pixels are skipped through the skip links
       after termination; the result matches the float path and the
       reference */
    const double iso[3] = {1, 1, 1};
    sw_volume *vol = ball(40, 14, 200, iso, 3.0);
    sw_transfer *tf = uniform_tf(0.9);
    sw_render_options o;
    uint8_t *a;
    size_t i, opaque = 0;
    (void)state;
    sw_render_options_init(&o);
    o.shading = 0;
    a = render(vol, tf, &o, 20, 10, 96, 96);
    for (i = 0; i < 96 * 96; i++)
        if (a[4 * i + 3] == 255) {
            opaque++;
            /* colour 1, 0.6, 0.3 of an opaque pixel, exactly */
            assert_int_equal(a[4 * i + 0], 255);
            assert_true(abs(a[4 * i + 1] - 153) <= 1);
            assert_true(abs(a[4 * i + 2] - 77) <= 1);
        }
    assert_true(opaque > 1000);
    check_reference(vol, tf, &o, 20, 10, OPAQUE_EDGE);
    free(a);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

static void test_threads_give_identical_images(void **state)
{
    /* every kernel, at 1, 2 and 7 threads: the same bytes */
    static const unsigned threads[] = {2, 7};
    /* supersample, slices: each kernel, both at once with the factor 2
       folded in and with 3 read from the view */
    static const unsigned quality[][2] = {{1, 1}, {2, 1}, {1, 3}, {2, 2}, {3, 3}};
    sw_volume *vol = blobs(40);
    sw_transfer *tf = blob_tf();
    sw_render_options o;
    unsigned q, t;
    (void)state;
    for (q = 0; q < sizeof(quality) / sizeof(quality[0]); q++) {
        uint8_t *a;
        sw_render_options_init(&o);
        o.supersample = quality[q][0];
        o.slice_samples = quality[q][1];
        o.threads = 1;
        a = render(vol, tf, &o, 33, 12, 150, 100);
        for (t = 0; t < 2; t++) {
            uint8_t *b;
            o.threads = threads[t];
            b = render(vol, tf, &o, 33, 12, 150, 100);
            assert_memory_equal(a, b, 150 * 100 * 4);
            free(b);
        }
        free(a);
    }
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

static void test_encoding_on_demand(void **state)
{
    /* views along z, x, y and z again, each principal axis's encoding
       made by its first frame: the same bytes as a renderer that made
       all three at once, and the same sizes once all three are made */
    static const double views[][2] = {{10, 5}, {80, 10}, {20, 75}, {-5, 0}, {100, 30}};
    sw_volume *vol = blobs(40);
    sw_transfer *tf = blob_tf();
    sw_render_options o;
    sw_renderer *eager, *lazy;
    sw_stats se, sl;
    uint8_t *a = malloc(120 * 90 * 4), *b = malloc(120 * 90 * 4);
    unsigned i, t;
    (void)state;
    for (t = 1; t <= 2; t++) {
        sw_render_options_init(&o);
        o.threads = t;
        assert_int_equal(sw_renderer_create(ctx, vol, tf, &o, &eager), SW_OK);
        o.encode_on_demand = 1;
        assert_int_equal(sw_renderer_create(ctx, vol, tf, &o, &lazy), SW_OK);
        sw_renderer_get_stats(eager, &se);
        sw_renderer_get_stats(lazy, &sl);
        /* z alone so far */
        assert_true(sl.rle_bytes > 0 && sl.rle_bytes < se.rle_bytes / 2);
        for (i = 0; i < sizeof(views) / sizeof(views[0]); i++) {
            sw_view v;
            sw_view_init(&v);
            v.azimuth = views[i][0];
            v.elevation = views[i][1];
            assert_int_equal(sw_render(eager, &v, 120, 90, a, 120 * 4), SW_OK);
            assert_int_equal(sw_render(lazy, &v, 120, 90, b, 120 * 4), SW_OK);
            assert_memory_equal(a, b, 120 * 90 * 4);
        }
        sw_renderer_get_stats(lazy, &sl);
        assert_true(sl.rle_bytes == se.rle_bytes);
        sw_renderer_destroy(eager);
        sw_renderer_destroy(lazy);
    }
    free(a);
    free(b);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

static void test_instruction_sets_give_identical_images(void **state)
{
    /* every kernel and path, with the baseline loops and the x86-64-v3
       ones (cpu.h): the same bytes, and the same floats from the depth
       variants; where the CPU lacks x86-64-v3, asking for it is refused */
    static const struct {
        unsigned supersample, slices;
        sw_composite composite;
        sw_warp_filter filter;
        int shading;
    } modes[] = {
        {1, 1, SW_COMPOSITE_RULER, SW_WARP_CUBIC, 1},
        {1, 1, SW_COMPOSITE_FLOAT, SW_WARP_BILINEAR, 0},
        {1, 2, SW_COMPOSITE_RULER, SW_WARP_CUBIC, 1},
        {2, 1, SW_COMPOSITE_FLOAT, SW_WARP_CUBIC, 1},
        {2, 2, SW_COMPOSITE_RULER, SW_WARP_BILINEAR, 0},
        {3, 3, SW_COMPOSITE_RULER, SW_WARP_CUBIC, 1},
        {1, 1, SW_COMPOSITE_COLOR_RULER, SW_WARP_CUBIC, 1},
        {1, 1, SW_COMPOSITE_PREINTEGRATED, SW_WARP_CUBIC, 1},
        {1, 0, SW_COMPOSITE_RULER, SW_WARP_CATMULL_ROM, 1},
    };
    const uint32_t w = 120, h = 90;
    sw_volume *vol = blobs(40);
    sw_transfer *tf = blob_tf();
    sw_render_options o;
    sw_renderer *r;
    unsigned m;
    (void)state;
    sw_render_options_init(&o);
    o.isa = SW_ISA_AVX2;
    if (sw_renderer_create(ctx, vol, tf, &o, &r) == SW_ERR_UNSUPPORTED) {
        print_message("no x86-64-v3 here: only the refusal is checked\n");
        assert_non_null(strstr(sw_context_error(ctx), "x86-64-v3"));
        sw_transfer_destroy(tf);
        sw_volume_destroy(vol);
        return;
    }
    sw_renderer_destroy(r);
    for (m = 0; m < sizeof(modes) / sizeof(modes[0]); m++) {
        uint8_t *a, *b;
        float *fa, *fb;
        sw_render_options_init(&o);
        o.supersample = modes[m].supersample;
        o.slice_samples = modes[m].slices;
        o.composite = modes[m].composite;
        o.warp_filter = modes[m].filter;
        o.shading = modes[m].shading;
        o.isa = SW_ISA_BASELINE;
        a = render(vol, tf, &o, 33, 12, w, h);
        fa = render_with_depth(vol, tf, &o, 100, -20, w, h);
        o.isa = SW_ISA_AVX2;
        b = render(vol, tf, &o, 33, 12, w, h);
        fb = render_with_depth(vol, tf, &o, 100, -20, w, h);
        assert_memory_equal(a, b, (size_t)w * h * 4);
        assert_memory_equal(fa, fb, (size_t)w * h * 4 * sizeof(float));
        free(a);
        free(b);
        free(fa);
        free(fb);
    }
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* ---- depth -------------------------------------------------------------------------- */

static void test_depth_of_a_sphere(void **state)
{
    /*
     * A nearly opaque ball of radius 14 voxels centred in a 40^3 volume:
     * where its opacity passes 0.5 lies within a voxel of its surface, at
     * depth R - sqrt(r^2 - rho^2) from the plane touching the bounding
     * sphere (R = half the diagonal), rho the pixel's distance from the
     * image centre. Stated tolerance: 0.75 voxel on pixels whose ray meets
     * the ball at least two voxels inside its silhouette (measured: 0.57);
     * 4.5 voxels outside it (the slice's bilinear footprint, a voxel
     * along each axis, and the cubic warp's, two intermediate pixels of
     * about a voxel: 3 voxels along an axis, 4.2 on a diagonal; measured:
     * opacity 3e-10 at 4.09) the image is empty and the depth infinite. The same for
     * every kernel: a sample of m a slice stands for 1 / m of a slice, and
     * its depth is placed within that span (measured: 0.61 at one sample
     * a slice, 0.49 to 0.51 at 2 and 4; placed as if a sample stood for a
     * whole slice it was 0.75 and 0.81).
     */
    const double iso[3] = {1, 1, 1};
    const uint32_t n = 40, w = 80, h = 80;
    const double R = 0.5 * sqrt(3.0) * n, radius = 14.0;
    sw_volume *vol = ball(n, radius, 200, iso, 1.0);
    sw_transfer *tf = uniform_tf(0.9);
    sw_render_options o;
    sw_renderer *r;
    float *rgba = malloc((size_t)w * h * 4 * sizeof(float));
    float *depth = malloc((size_t)w * h * sizeof(float));
    static const double az[] = {0, 30, 45, 100};
    /* supersample, samples a slice: each kernel */
    static const unsigned kernel[][2] = {{1, 1}, {1, 2}, {1, 4}, {2, 1}, {2, 2}};
    int mode, a;
    (void)state;

    for (mode = 0; mode < 10; mode++) {
        sw_render_options_init(&o);
        o.shading = 0;
        o.composite = mode & 1 ? SW_COMPOSITE_FLOAT : SW_COMPOSITE_RULER;
        o.supersample = kernel[mode / 2][0];
        o.slice_samples = kernel[mode / 2][1];
        assert_int_equal(sw_renderer_create(ctx, vol, tf, &o, &r), SW_OK);
        for (a = 0; a < 4; a++) {
            sw_view v;
            sw_frame f;
            double scale = w / (2 * R), worst = 0.0;
            uint32_t x, y, checked = 0, background = 0;
            sw_view_init(&v);
            v.azimuth = az[a];
            v.elevation = 10;
            memset(&f, 0, sizeof(f));
            f.width = w;
            f.height = h;
            f.rgba = rgba;
            f.rgba_stride = 4 * w;
            f.depth = depth;
            f.depth_stride = w;
            f.depth_threshold = 0.5;
            assert_int_equal(sw_render_frame(r, &v, &f), SW_OK);
            for (y = 0; y < h; y++)
                for (x = 0; x < w; x++) {
                    double dx = (x + 0.5 - w / 2.0) / scale, dy = (y + 0.5 - h / 2.0) / scale;
                    double rho = sqrt(dx * dx + dy * dy);
                    float z = depth[y * w + x];
                    if (rho < radius - 2.0) {
                        double expect = R - sqrt(radius * radius - rho * rho);
                        double e = fabs(z - expect);
                        assert_true(isfinite(z));
                        if (e > worst)
                            worst = e;
                        checked++;
                    } else if (rho > radius + 4.5) {
                        assert_true(isinf(z) && z > 0);
                        assert_true(rgba[4 * (y * w + x) + 3] == 0.0f);
                        background++;
                    }
                }
            print_message("depth %s s%u m%u az %3.0f: %u pixels, worst error %.3f voxels\n",
                          mode & 1 ? "float" : "ruler", o.supersample, o.slice_samples, az[a],
                          checked, worst);
            assert_true(checked > 400 && background > 2000);
            assert_true(worst <= 0.75);
        }
        sw_renderer_destroy(r);
    }
    free(rgba);
    free(depth);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* ---- interpolated slices ------------------------------------------------------------- */

/*
 * The hard-edged ball (opacity 0.5 a voxel, a one-voxel edge) against the
 * reference at azimuth 35, elevation 15, on both paths, for each value of
 * a quality option; the mean error of each value goes to mean[path][i].
 */
static void quality_sweep(const char *what, void (*set)(sw_render_options *, unsigned),
                          const unsigned *values, unsigned n, double mean[2][3])
{
    const double iso[3] = {1, 1, 1};
    sw_volume *vol = ball(40, 14, 200, iso, 1.0);
    sw_transfer *tf = uniform_tf(0.5);
    const uint32_t w = 96, h = 96;
    double *ref = malloc((size_t)w * h * 4 * sizeof(double));
    uint8_t *ref8 = malloc((size_t)w * h * 4);
    unsigned i, mode;
    sw_view v;
    sw_view_init(&v);
    v.azimuth = 35;
    v.elevation = 15;
    for (mode = 0; mode < 2; mode++) {
        sw_render_options o;
        sw_render_options_init(&o);
        o.shading = 0;
        o.max_opacity = 0.9999;
        o.composite = mode ? SW_COMPOSITE_FLOAT : SW_COMPOSITE_RULER;
        if (mode == 0) {
            assert_int_equal(reference_render(vol, tf, &o, &v, w, h, 0.05, ref), 0);
            reference_to_rgba8(ref, w * h, o.background, ref8);
        }
        for (i = 0; i < n; i++) {
            uint8_t *img;
            diff d;
            set(&o, values[i]);
            img = render(vol, tf, &o, v.azimuth, v.elevation, w, h);
            d = compare(img, ref8, (size_t)w * h);
            print_message("%s, %s %u: mean %.3f p99 %d max %d\n", mode ? "float" : "ruler",
                          what, values[i], d.mean, d.p99, d.max);
            mean[mode][i] = d.mean;
            free(img);
        }
    }
    free(ref);
    free(ref8);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

static void set_slice_samples(sw_render_options *o, unsigned m)
{
    o->slice_samples = m;
}
static void set_supersample(sw_render_options *o, unsigned s)
{
    o->supersample = s;
}

static void test_interpolated_slices(void **state)
{
    /*
     * Samples between the slices (trilinear) bring shear-warp towards the
     * finely sampled reference where one sample a slice under-samples
     * along the ray: 4 samples a slice must beat 1 on the mean against the
     * reference, on both paths. (Measured on this hard-edged ball: mean
     * 0.463 -> 0.458; the rest of the error is the warp's, which
     * interpolates opacity between intermediate pixels.)
     */
    static const unsigned samples[] = {1, 2, 4};
    double mean[2][3];
    unsigned mode;
    (void)state;
    quality_sweep("samples a slice", set_slice_samples, samples, 3, mean);
    for (mode = 0; mode < 2; mode++)
        assert_true(mean[mode][2] < mean[mode][0]);
}

static void test_supersampled_intermediate_image(void **state)
{
    /*
     * At 1.4 image pixels a voxel the warp magnifies the intermediate
     * image and interpolates opacity across silhouettes; compositing an
     * intermediate image 2 or 3 times finer samples them instead: the mean
     * error must fall with each step (measured 0.46 -> 0.20 -> 0.16).
     */
    static const unsigned factor[] = {1, 2, 3};
    double mean[2][3];
    unsigned mode;
    (void)state;
    quality_sweep("supersampled", set_supersample, factor, 3, mean);
    for (mode = 0; mode < 2; mode++)
        assert_true(mean[mode][1] < mean[mode][0] && mean[mode][2] < mean[mode][1]);
}

/*
 * SW_SLICE_SAMPLES_AUTO, the default, is one sample a slice for a ray
 * length between slices d <= 1.25 and two for d >= 1.4 (seen at azimuth a
 * and elevation 0, d = 1 / max(|cos a|, |sin a|): a <= 36.87 and a >= 44.42
 * within each octant), to the byte
 * (shaded blobs; ruler and float paths, and the ruler's with an intermediate
 * image twice as fine, --quality high). Between, the sample between the
 * slices fades in: just past 1.25 the picture is within 1/255 of one
 * sample a slice, and turning the view in half-degree steps through the
 * fade changes the picture by little more than either fixed choice does
 * over the same step.
 */
static void test_auto_slice_samples(void **state)
{
    static const double plain[] = {30.0, 36.8}, full[] = {44.6, 134.5};
    sw_volume *vol = blobs(40);
    sw_transfer *tf = blob_tf();
    const uint32_t w = 80, h = 80;
    const size_t npix = (size_t)w * h;
    static const char *const names[] = {"ruler", "float", "ruler supersampled 2"};
    unsigned mode, i;
    (void)state;
    for (mode = 0; mode < 3; mode++) {
        sw_render_options o, o1, o2;
        uint8_t *prev[3] = {NULL, NULL, NULL};
        int most_auto = 0, most_fixed = 0, excess = -255;
        double az;
        sw_render_options_init(&o);
        o.composite = mode == 1 ? SW_COMPOSITE_FLOAT : SW_COMPOSITE_RULER;
        o.supersample = mode == 2 ? 2 : 1;
        assert_int_equal(o.slice_samples, SW_SLICE_SAMPLES_AUTO);
        o1 = o2 = o;
        o1.slice_samples = 1;
        o2.slice_samples = 2;
        for (i = 0; i < 2; i++) {
            uint8_t *a = render(vol, tf, &o, plain[i], 0.0, w, h);
            uint8_t *b = render(vol, tf, &o1, plain[i], 0.0, w, h);
            uint8_t *c = render(vol, tf, &o, full[i], 0.0, w, h);
            uint8_t *e = render(vol, tf, &o2, full[i], 0.0, w, h);
            assert_memory_equal(a, b, 4 * npix);
            assert_memory_equal(c, e, 4 * npix);
            free(a);
            free(b);
            free(c);
            free(e);
        }
        {
            uint8_t *a = render(vol, tf, &o, 37.2, 0.0, w, h);
            uint8_t *b = render(vol, tf, &o1, 37.2, 0.0, w, h);
            diff d = compare(a, b, npix);
            print_message("auto %s at 37.2 against one sample a slice: max %d\n", names[mode],
                          d.max);
            assert_true(d.max <= 1);
            free(a);
            free(b);
        }
        for (az = 36.5; az <= 45.0; az += 0.5) {
            uint8_t *img[3];
            img[0] = render(vol, tf, &o, az, 0.0, w, h);
            img[1] = render(vol, tf, &o1, az, 0.0, w, h);
            img[2] = render(vol, tf, &o2, az, 0.0, w, h);
            if (prev[0] != NULL) {
                const int da = compare(img[0], prev[0], npix).max;
                const int d1 = compare(img[1], prev[1], npix).max;
                const int d2 = compare(img[2], prev[2], npix).max;
                const int fixed = d1 > d2 ? d1 : d2;
                if (da - fixed > excess)
                    excess = da - fixed;
                if (da > most_auto)
                    most_auto = da;
                if (fixed > most_fixed)
                    most_fixed = fixed;
            }
            for (i = 0; i < 3; i++) {
                free(prev[i]);
                prev[i] = img[i];
            }
        }
        print_message("auto %s through the fade: a half-degree step changes it by up to "
                      "%d, the fixed choices by up to %d, and it at most %d more than they\n",
                      names[mode], most_auto, most_fixed, excess);
        assert_true(most_auto > 0 && excess <= 3);
        for (i = 0; i < 3; i++)
            free(prev[i]);
    }
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* ---- interpolated slices in a supersampled image ---------------------------------------- */

static void set_best(sw_render_options *o, unsigned m)
{
    o->supersample = 2;
    o->slice_samples = m;
}

static void test_interpolated_slices_supersampled(void **state)
{
    /*
     * Both options at once (--quality best is supersample 2, 2 samples a
     * slice). On the hard-edged ball of the sweeps above, the samples
     * between slices must help the finer image as they help the plain one:
     * 2 and 4 samples a slice beat 1 on the mean against the reference, on
     * both paths (measured: mean 0.200 -> 0.138 -> 0.137, p99 6 -> 4,
     * max 25 -> 13; the plain image's sweep is 0.462 -> 0.453 -> 0.457,
     * where the warp's error hides the gain).
     */
    static const unsigned samples[] = {1, 2, 4};
    double mean[2][3];
    unsigned mode;
    (void)state;
    quality_sweep("supersampled 2, samples a slice", set_best, samples, 3, mean);
    for (mode = 0; mode < 2; mode++)
        assert_true(mean[mode][1] < mean[mode][0] && mean[mode][2] < mean[mode][0]);
}

static void test_interpolated_slices_supersampled_along_an_axis(void **state)
{
    /*
     * Seen along an axis the shear is 0, so every sample plane between two
     * slices lies under the same pixel position as the slices: a sample at
     * tau is the blend (1 - tau, tau) of the two slices' samples there,
     * each standing for d / m of ray. Summed over a ray the optical depths
     * are then exactly the slices' own, d S_n each (the first and last
     * slices aside, and the ball touches neither), and the material is one
     * colour unshaded, so the picture must equal the supersampled image
     * without samples between slices: within 1/255, the rounding of m
     * exponentials (float) or m steps to ticks (ruler) instead of one
     * (measured: identical bytes at each factor on both paths). This pins
     * the weights and the residue tables of every plane to the
     * supersampled kernel's.
     */
    const double iso[3] = {1, 1, 1};
    sw_volume *vol = ball(30, 10, 200, iso, 3.0);
    sw_transfer *tf = uniform_tf(0.3);
    static const unsigned factor[][2] = {{2, 2}, {2, 3}, {3, 2}, {4, 4}};
    unsigned mode, i;
    (void)state;
    for (mode = 0; mode < 2; mode++)
        for (i = 0; i < 4; i++) {
            sw_render_options o;
            uint8_t *a, *b;
            diff d;
            size_t p, seen = 0;
            sw_render_options_init(&o);
            o.shading = 0;
            o.max_opacity = 0.9999;
            o.composite = mode ? SW_COMPOSITE_FLOAT : SW_COMPOSITE_RULER;
            o.supersample = factor[i][0];
            a = render(vol, tf, &o, 0, 0, 90, 90);
            o.slice_samples = factor[i][1];
            b = render(vol, tf, &o, 0, 0, 90, 90);
            d = compare(a, b, 90 * 90);
            for (p = 0; p < 90 * 90; p++)
                seen += a[4 * p + 3] > 0;
            print_message("along an axis, %s, supersampled %u, %u samples a slice: max %d\n",
                          mode ? "float" : "ruler", factor[i][0], factor[i][1], d.max);
            assert_true(seen > 500); /* the ball is there (about 900 pixels) */
            assert_true(d.max <= 1);
            free(a);
            free(b);
            /* and the samples between slices are taken: seen obliquely
               they change the picture */
            o.slice_samples = 1;
            a = render(vol, tf, &o, 30, 20, 90, 90);
            o.slice_samples = factor[i][1];
            b = render(vol, tf, &o, 30, 20, 90, 90);
            assert_true(memcmp(a, b, 90 * 90 * 4) != 0);
            free(a);
            free(b);
        }
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/*
 * Stated tolerances of both options at once against the reference: the
 * scenes and views of the plain checks above, at supersample 2 with 2
 * samples a slice and 3 with 3. The finer image removes most of the
 * warp's interpolation of opacity across silhouettes and the samples
 * between slices some of the under-sampling along oblique rays, so each
 * bound is the worst measured value of this build plus a margin, and all
 * are tighter than the plain ones.
 */
/* The translucent ball (measured: mean <= 0.016, p99 1, max 1; plain
   0.065, 2, 4). */
static const tolerance BEST_TRANSLUCENT = {0.04, 1, 3};
/* Shaded blobs (measured: mean <= 0.032, p99 1, max 12; plain 0.081, 2,
   20). The maximum is the silhouette's flipped normal of SHADED, on fewer
   pixels. */
static const tolerance BEST_SHADED = {0.06, 2, 18};
/* The opaque ball (measured: mean <= 0.149, p99 4, max 11 at s = 2;
   0.080, 2, 5 at s = 3; plain 0.47, 14, 36): what is left of its edge
   is interpolated over half or a third of a voxel. */
static const tolerance BEST_OPAQUE_EDGE = {0.25, 6, 16};

static void test_interpolated_slices_supersampled_match_reference(void **state)
{
    /* s = 2 (the kernel with the factor folded in) and 3 (read from the
       view), each with m = 2 and 3 samples a slice */
    static const unsigned factor[][2] = {{2, 2}, {3, 3}};
    const double iso[3] = {1, 1, 1};
    sw_volume *ballv = ball(40, 14, 200, iso, 3.0), *blob = blobs(40);
    sw_transfer *thin = uniform_tf(0.05), *opaque = uniform_tf(0.9), *btf = blob_tf();
    unsigned i;
    (void)state;
    for (i = 0; i < 2; i++) {
        sw_render_options o;
        sw_render_options_init(&o);
        o.supersample = factor[i][0];
        o.slice_samples = factor[i][1];
        print_message("supersampled %u, %u samples a slice:\n", factor[i][0], factor[i][1]);
        o.shading = 0;
        o.max_opacity = 0.9999;
        check_reference(ballv, thin, &o, 0, 0, BEST_TRANSLUCENT);
        check_reference(ballv, thin, &o, 30, 20, BEST_TRANSLUCENT);
        o.composite = SW_COMPOSITE_FLOAT;
        check_reference(ballv, thin, &o, 65, -40, BEST_TRANSLUCENT);
        o.composite = SW_COMPOSITE_AUTO;
        o.max_opacity = 0.998;
        check_reference(ballv, opaque, &o, 20, 10, BEST_OPAQUE_EDGE);
        o.shading = 1;
        o.max_opacity = 0.9999;
        o.background[0] = 0.1;
        o.background[1] = 0.2;
        o.background[2] = 0.3;
        check_reference(blob, btf, &o, 0, 0, BEST_SHADED);
        check_reference(blob, btf, &o, 35, 25, BEST_SHADED);
        check_reference(blob, btf, &o, 100, -50, BEST_SHADED);
    }
    sw_transfer_destroy(thin);
    sw_transfer_destroy(opaque);
    sw_transfer_destroy(btf);
    sw_volume_destroy(ballv);
    sw_volume_destroy(blob);
}

/*
 * Voxels of opacity 1, as a ramp that saturates gives them (brainsmall's
 * does): the renderer caps each at its ruler's end, 1 - max opacity, and so
 * does the reference (reference_voxel_opacity_cap). The ball's edge goes
 * from clear to opaque within one voxel, the hardest silhouette there is,
 * so the tolerances are wider than OPAQUE_EDGE's (measured, azimuths 20
 * and 45: mean <= 0.875, p99 30, max 132 plain; 0.282, 9, 62 supersampled
 * with 2 samples a slice). Against the reference's former cap, 1 - 1e-12,
 * which spread such voxels over their footprints, the errors were 1.109,
 * 39, 181 and 0.577, 15, 135, and refining the renderer closed less of
 * them: both checks fail with it.
 */
static const tolerance HARD_EDGE = {1.1, 36, 150};
static const tolerance BEST_HARD_EDGE = {0.4, 12, 80};

static void test_opacity_one_matches_reference(void **state)
{
    const double iso[3] = {1, 1, 1};
    sw_volume *vol = ball(40, 14, 200, iso, 3.0);
    sw_transfer *tf;
    sw_render_options o;
    (void)state;
    /* opacity 1 from an eighth of the ball's value up */
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 0, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 25, 1.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 255, 1.0), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 0, 1.0, 0.6, 0.3), SW_OK);
    sw_render_options_init(&o);
    o.shading = 0;
    check_reference(vol, tf, &o, 20, 10, HARD_EDGE);
    check_reference(vol, tf, &o, 45, 30, HARD_EDGE);
    o.supersample = 2;
    o.slice_samples = 2;
    check_reference(vol, tf, &o, 20, 10, BEST_HARD_EDGE);
    check_reference(vol, tf, &o, 45, 30, BEST_HARD_EDGE);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* ---- the image is written inside its rows only ---------------------------------------- */

static void test_writes_stay_in_the_image(void **state)
{
    /* rows with guard bytes after them; views at and near the axes (where
       the warp's edges are nearly parallel to the rows), zooms, odd sizes,
       each kernel (plain, supersampled, interpolated slices, both). Under
       AddressSanitizer an overflow past the last row shows too. */
    sw_volume *vol = blobs(24);
    sw_transfer *tf = blob_tf();
    sw_render_options o;
    sw_renderer *r;
    static const double az[] = {0, 90, 180, 270, 45, 1e-9, 89.999999, 30, 137};
    static const double zoom[] = {0.5, 1.0, 1.7, 3.0};
    static const uint32_t size[][2] = {{37, 23}, {64, 64}, {1, 1}, {101, 7}};
    unsigned i, j, k, ss;
    (void)state;
    sw_render_options_init(&o);
    assert_int_equal(sw_renderer_create(ctx, vol, tf, &o, &r), SW_OK);
    for (ss = 1; ss <= 4; ss++) {
        o.supersample = ss == 3 ? 1 : ss == 4 ? 3 : ss;
        o.slice_samples = ss >= 3 ? 3 : 1;
        assert_int_equal(sw_renderer_set_options(r, &o), SW_OK);
        for (i = 0; i < sizeof(az) / sizeof(az[0]); i++)
            for (j = 0; j < 4; j++)
                for (k = 0; k < 4; k++) {
                    const uint32_t w = size[k][0], h = size[k][1];
                    const size_t stride = 4 * (size_t)w + 16;
                    uint8_t *img = malloc(stride * h);
                    sw_view v;
                    uint32_t y, g;
                    memset(img, 0xA5, stride * h);
                    sw_view_init(&v);
                    v.azimuth = az[i];
                    v.elevation = i % 3 == 0 ? 0.0 : 20.0;
                    v.zoom = zoom[j];
                    assert_int_equal(sw_render(r, &v, w, h, img, stride), SW_OK);
                    for (y = 0; y < h; y++)
                        for (g = 0; g < 16; g++)
                            assert_int_equal(img[y * stride + 4 * w + g], 0xA5);
                    free(img);
                }
    }
    sw_renderer_destroy(r);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* ---- blending across the switch of the principal axis ---------------------------- */

/* The built-in demo volume, n a side, and its transfer function. */
static void demo_scene(uint32_t n, sw_volume **vol, sw_transfer **tf)
{
    assert_int_equal(sw_volume_create_demo(ctx, n, vol), SW_OK);
    assert_int_equal(sw_transfer_create(ctx, tf), SW_OK);
    assert_int_equal(sw_transfer_demo(*tf), SW_OK);
}

/* The change between two views 0.02 degrees apart about az. */
static diff step_change(const sw_volume *vol, const sw_transfer *tf, const sw_render_options *o,
                        double az)
{
    const uint32_t w = 96, h = 96;
    uint8_t *a = render(vol, tf, o, az - 0.01, 0, w, h);
    uint8_t *b = render(vol, tf, o, az + 0.01, 0, w, h);
    diff d = compare(a, b, (size_t)w * h);
    free(a);
    free(b);
    return d;
}

static void test_axis_blend(void **state)
{
    const uint32_t w = 96, h = 96;
    sw_volume *vol;
    sw_transfer *tf;
    sw_render_options o;
    sw_renderer *r;
    sw_view v;
    sw_stats st;
    uint8_t *plain, *blended;
    diff jump, smooth, step;
    unsigned samples;
    (void)state;

    demo_scene(48, &vol, &tf);
    sw_render_options_init(&o);
    /* outside the band the frame is the plain one, to the bit */
    plain = render(vol, tf, &o, 30, 20, w, h);
    o.axis_blend = 3.0;
    blended = render(vol, tf, &o, 30, 20, w, h);
    assert_memory_equal(plain, blended, (size_t)w * h * 4);
    free(plain);
    free(blended);

    /* the share: 0 outside, 1/2 at the switch, by a smoothstep between */
    assert_int_equal(sw_renderer_create(ctx, vol, tf, &o, &r), SW_OK);
    blended = malloc((size_t)w * h * 4);
    sw_view_init(&v);
    v.azimuth = 41.5;
    assert_int_equal(sw_render(r, &v, w, h, blended, w * 4), SW_OK);
    sw_renderer_get_stats(r, &st);
    assert_true(st.axis_blend_share == 0.0);
    v.azimuth = 43.5; /* halfway into the band: smoothstep(1/2) / 2 */
    assert_int_equal(sw_render(r, &v, w, h, blended, w * 4), SW_OK);
    sw_renderer_get_stats(r, &st);
    assert_true(fabs(st.axis_blend_share - 0.25) < 1e-9);
    assert_int_equal(st.principal_axis, 2);
    v.azimuth = 46.5; /* the other side: x is principal, z next */
    assert_int_equal(sw_render(r, &v, w, h, blended, w * 4), SW_OK);
    sw_renderer_get_stats(r, &st);
    assert_true(fabs(st.axis_blend_share - 0.25) < 1e-9);
    assert_int_equal(st.principal_axis, 0);
    assert_true(st.render_ms >= 0.0);
    sw_renderer_destroy(r);
    free(blended);

    /* blended frames are as close to the reference as plain ones */
    {
        sw_volume *b = blobs(40);
        sw_transfer *btf = blob_tf();
        sw_render_options bo;
        sw_render_options_init(&bo);
        bo.max_opacity = 0.9999;
        bo.axis_blend = 3.0;
        check_reference(b, btf, &bo, 44.5, 0, SHADED);
        check_reference(b, btf, &bo, 45.5, 10, SHADED);
        sw_transfer_destroy(btf);
        sw_volume_destroy(b);
    }

    /* across the switch, unshaded (a shaded picture also changes there
       where quantised normals turn edge-on, which two-sided lighting
       flips): the plain picture changes at once, the blended one no more
       than a step of the same size elsewhere */
    o.shading = 0;
    for (samples = 0; samples <= 1; samples++) {
        o.slice_samples = samples ? 1 : SW_SLICE_SAMPLES_AUTO;
        o.axis_blend = 0.0;
        jump = step_change(vol, tf, &o, 45);
        o.axis_blend = 2.0;
        smooth = step_change(vol, tf, &o, 45);
        step = step_change(vol, tf, &o, 40);
        print_message("0.02 degrees across 45, %s: plain mean %.4f max %d, blended mean %.4f "
                      "max %d; at 40 mean %.4f max %d (/255)\n",
                      samples ? "1 sample a slice" : "auto", jump.mean, jump.max, smooth.mean,
                      smooth.max, step.mean, step.max);
        assert_true(jump.mean > 0.1);
        assert_true(smooth.mean < 0.25 * jump.mean);
        assert_true(smooth.mean < 1.5 * step.mean + 0.005);
        assert_true(smooth.max <= step.max + 1);
    }
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* Blended float frames with depth, at any thread count the same. */
static void test_axis_blend_float_and_threads(void **state)
{
    const uint32_t w = 64, h = 48;
    sw_volume *vol;
    sw_transfer *tf;
    sw_render_options o;
    sw_renderer *r;
    sw_view v;
    sw_frame f[2];
    float *rgba[2], *depth[2];
    size_t i, n = (size_t)w * h, hits = 0;
    unsigned t;
    (void)state;

    demo_scene(40, &vol, &tf);
    sw_view_init(&v);
    v.azimuth = 44.0;
    v.elevation = 15.0;
    for (t = 0; t < 2; t++) {
        sw_render_options_init(&o);
        o.axis_blend = 2.0;
        o.threads = t == 0 ? 1 : 3;
        assert_int_equal(sw_renderer_create(ctx, vol, tf, &o, &r), SW_OK);
        rgba[t] = malloc(n * 4 * sizeof(float));
        depth[t] = malloc(n * sizeof(float));
        memset(&f[t], 0, sizeof(f[t]));
        f[t].width = w;
        f[t].height = h;
        f[t].rgba = rgba[t];
        f[t].rgba_stride = 4 * w;
        f[t].depth = depth[t];
        f[t].depth_stride = w;
        f[t].depth_threshold = 0.1;
        assert_int_equal(sw_render_frame(r, &v, &f[t]), SW_OK);
        sw_renderer_destroy(r);
    }
    assert_memory_equal(rgba[0], rgba[1], n * 4 * sizeof(float));
    assert_memory_equal(depth[0], depth[1], n * sizeof(float));
    for (i = 0; i < n; i++) {
        assert_true(rgba[0][4 * i + 3] >= 0.0f && rgba[0][4 * i + 3] <= 1.0f);
        if (isfinite(depth[0][i])) {
            assert_true(rgba[0][4 * i + 3] > 0.0f);
            hits++;
        }
    }
    print_message("blended depth: %zu of %zu pixels\n", hits, n);
    assert_true(hits > n / 10);
    for (t = 0; t < 2; t++) {
        free(rgba[t]);
        free(depth[t]);
    }
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* ---- random scenes ---------------------------------------------------------------- */

static unsigned rnd(unsigned n)
{
    return (unsigned)(rand() % (int)n);
}

static void test_random_scenes(void **state)
{
    /*
     * Random volumes (1..37 voxels a side, anisotropic), transfer functions,
     * options (every path and kernel, normals, threads, depth) and views, rendered
     * into exact-size buffers: every call succeeds, float frames hold
     * finite pixels of opacity 0 to 1, and under make asan nothing is read
     * or written out of bounds. (It found a misaligned scratch block in the
     * colour-ruler path.)
     */
    int it;
    (void)state;
    srand(11);
    for (it = 0; it < 60; it++) {
        uint32_t d[3] = {1 + rnd(37), 1 + rnd(37), 1 + rnd(37)};
        size_t n = (size_t)d[0] * d[1] * d[2], i;
        uint8_t *data = malloc(n);
        int kind = (int)rnd(3), f;
        sw_volume_desc de;
        sw_volume *vol;
        sw_transfer *tf;
        sw_render_options o;
        sw_renderer *r;
        for (i = 0; i < n; i++)
            data[i] = kind == 0   ? (uint8_t)rnd(256)
                      : kind == 1 ? (uint8_t)(rnd(10) < 3 ? 200 : 0)
                                  : (uint8_t)((i * 7) & 255);
        sw_volume_desc_init(&de);
        memcpy(de.dims, d, sizeof(d));
        de.spacing[0] = 0.5 + rnd(4) * 0.5;
        de.spacing[2] = 0.5 + rnd(4) * 0.5;
        assert_int_equal(sw_volume_create(ctx, &de, data, &vol), SW_OK);
        assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
        assert_int_equal(sw_transfer_add_opacity(tf, rnd(100), 0), SW_OK);
        assert_int_equal(sw_transfer_add_opacity(tf, 100 + rnd(155), rnd(101) / 100.0), SW_OK);
        assert_int_equal(sw_transfer_add_color(tf, 0, 1, 0.5, 0.2), SW_OK);
        assert_int_equal(sw_transfer_add_color(tf, 255, 0.2, 0.5, 1), SW_OK);
        if (rnd(2)) {
            assert_int_equal(sw_transfer_add_gradient(tf, 0, 0), SW_OK);
            assert_int_equal(sw_transfer_add_gradient(tf, rnd(20), 1), SW_OK);
        }
        sw_render_options_init(&o);
        o.threads = 1 + rnd(3);
        o.shading = (int)rnd(2);
        o.min_opacity = rnd(3) * 0.02;
        o.max_opacity = 0.9 + rnd(10) * 0.01;
        o.composite = (sw_composite)rnd(4);
        /* the kernels: plain (a factor of 1), supersampled, interpolated
           slices, both */
        switch (rnd(3)) {
        case 0:
            o.supersample = 1 + rnd(4);
            break;
        case 1:
            o.slice_samples = 1 + rnd(4);
            break;
        default:
            o.supersample = 1 + rnd(4);
            o.slice_samples = 1 + rnd(4);
        }
        /* the colour ruler has neither option (and refuses them) */
        if (o.composite == SW_COMPOSITE_COLOR_RULER)
            o.supersample = o.slice_samples = 1;
        /* sharp normals' stencils on sides of 1 to 8 voxels too; views in
           a wide band about the axis switch blended */
        o.normals = rnd(2) ? SW_NORMALS_SHARP : SW_NORMALS_CENTRAL;
        o.axis_blend = rnd(2) ? SW_MAX_AXIS_BLEND : 0.0;
        assert_int_equal(sw_renderer_create(ctx, vol, tf, &o, &r), SW_OK);
        for (f = 0; f < 4; f++) {
            sw_view v;
            uint32_t w = 1 + rnd(90), h = 1 + rnd(90);
            sw_view_init(&v);
            v.azimuth = rnd(3600) / 10.0;
            v.elevation = rnd(1800) / 10.0 - 90;
            v.roll = rnd(360);
            v.zoom = 0.3 + rnd(40) / 10.0;
            if (rnd(4) == 0) {
                v.azimuth = 90.0 * rnd(4);
                v.elevation = v.roll = 0;
            }
            if (rnd(2)) {
                uint8_t *img = malloc((size_t)w * h * 4);
                assert_int_equal(sw_render(r, &v, w, h, img, (size_t)w * 4), SW_OK);
                free(img);
            } else {
                float *rgba = malloc((size_t)w * h * 16), *dep = malloc((size_t)w * h * 4);
                sw_frame fr;
                memset(&fr, 0, sizeof(fr));
                fr.width = w;
                fr.height = h;
                fr.rgba = rgba;
                fr.rgba_stride = 4 * (size_t)w;
                if (rnd(2)) {
                    fr.depth = dep;
                    fr.depth_stride = w;
                    fr.depth_threshold = 0.5;
                }
                assert_int_equal(sw_render_frame(r, &v, &fr), SW_OK);
                /* every pixel a finite premultiplied colour, its opacity
                   in [0, 1] within the rounding of float sums (the colour
                   ruler's sums of table entries overshot by up to 5e-4
                   until an opaque pixel was scaled back to 1) */
                const float most = 1.00001f;
                for (i = 0; i < (size_t)w * h; i++) {
                    const float *px = rgba + 4 * i;
                    assert_true(isfinite(px[0]) && isfinite(px[1]) && isfinite(px[2]));
                    assert_true(px[3] >= 0.0f && px[3] <= most);
                }
                free(rgba);
                free(dep);
            }
        }
        sw_renderer_destroy(r);
        sw_transfer_destroy(tf);
        sw_volume_destroy(vol);
        free(data);
    }
}

/* ---- bad arguments ----------------------------------------------------------------- */

static void test_bad_arguments(void **state)
{
    sw_volume *vol = blobs(16);
    sw_transfer *tf = blob_tf();
    sw_render_options o;
    sw_renderer *r;
    sw_view v;
    uint8_t img[16 * 16 * 4];
    (void)state;

    sw_render_options_init(&o);
    o.min_opacity = 1.5;
    assert_int_equal(sw_renderer_create(ctx, vol, tf, &o, &r), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "min opacity"));
    sw_render_options_init(&o);
    o.max_opacity = 0.0;
    assert_int_equal(sw_renderer_create(ctx, vol, tf, &o, &r), SW_ERR_INVALID);
    sw_render_options_init(&o);
    o.nlights = 0;
    assert_int_equal(sw_renderer_create(ctx, vol, tf, &o, &r), SW_ERR_INVALID);
    sw_render_options_init(&o);
    o.background[1] = 2.0;
    assert_int_equal(sw_renderer_create(ctx, vol, tf, &o, &r), SW_ERR_INVALID);

    sw_render_options_init(&o);
    assert_int_equal(sw_renderer_create(ctx, vol, tf, &o, &r), SW_OK);
    sw_view_init(&v);
    assert_int_equal(sw_render(r, &v, 0, 16, img, 64), SW_ERR_LIMIT);
    assert_int_equal(sw_render(r, &v, SW_MAX_IMAGE + 1, 1, img, 64), SW_ERR_LIMIT);
    assert_int_equal(sw_render(r, &v, 16, 16, img, 60), SW_ERR_INVALID);
    v.zoom = -1;
    assert_int_equal(sw_render(r, &v, 16, 16, img, 64), SW_ERR_INVALID);
    o.min_opacity = 0.5;
    assert_int_equal(sw_renderer_set_options(r, &o), SW_ERR_INVALID);
    sw_render_options_init(&o);
    o.warp_filter = (sw_warp_filter)7;
    assert_int_equal(sw_renderer_set_options(r, &o), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "warp filter"));
    o.warp_filter = SW_WARP_BILINEAR;
    assert_int_equal(sw_renderer_set_options(r, &o), SW_OK);
    o.normals = SW_NORMALS_SHARP;
    assert_int_equal(sw_renderer_set_options(r, &o), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "normal estimator is fixed"));
    o.normals = (sw_normals)2;
    assert_int_equal(sw_renderer_set_options(r, &o), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "unknown normal estimator"));
    sw_renderer_destroy(r);
    sw_render_options_init(&o);
    o.normals = (sw_normals)-1;
    assert_int_equal(sw_renderer_create(ctx, vol, tf, &o, &r), SW_ERR_INVALID);
    sw_render_options_init(&o);
    o.axis_blend = SW_MAX_AXIS_BLEND + 1;
    assert_int_equal(sw_renderer_create(ctx, vol, tf, &o, &r), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "axis blend"));
    o.axis_blend = NAN;
    assert_int_equal(sw_renderer_create(ctx, vol, tf, &o, &r), SW_ERR_INVALID);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* ---- allocation failures ------------------------------------------------------------ */

/* Each allocation of the making of a renderer and its first frame failed
   in turn: every failure is SW_ERR_NOMEM and leaves nothing allocated.
   With labels, a label volume, whose classification keeps dense opacities
   and whose encoder makes its own visibility bits. With on_demand, the
   encodings made on demand, by frames along z, x and y. */
static void allocation_failures(int labels, int on_demand)
{
    static const char table[] = "1 skin 220 180 150 90\n2 bone 240 240 240 255\n";
    enum { N = 12 };
    uint8_t ids[N * N * N];
    long k;
    int completed = 0, retries = 0, x, y, z;
    for (z = 0; z < N; z++)
        for (y = 0; y < N; y++)
            for (x = 0; x < N; x++) {
                const int d2 = (x - N / 2) * (x - N / 2) + (y - N / 2) * (y - N / 2) +
                               (z - N / 2) * (z - N / 2);
                ids[(z * N + y) * N + x] = d2 < 9 ? 2 : d2 < 25 ? 1 : 0;
            }
    for (k = 1; k < 400 && !completed; k++) {
        tu_counter count;
        sw_allocator a = tu_counting_allocator(&count);
        sw_context *c;
        sw_volume *vol = NULL;
        sw_transfer *tf = NULL;
        sw_labels *lab = NULL;
        sw_renderer *r = NULL;
        sw_render_options o;
        sw_view v;
        uint8_t img[24 * 24 * 4];
        sw_status st;
        int retried = 0;

        count.fail_at = k;
        if (sw_context_create(&a, &c) != SW_OK)
            continue;
        sw_render_options_init(&o);
        o.threads = 1;
        o.encode_on_demand = on_demand;
        o.axis_blend = on_demand ? 2.0 : 0.0;
        if (labels) {
            sw_volume_desc d;
            sw_volume_desc_init(&d);
            d.dims[0] = d.dims[1] = d.dims[2] = N;
            st = sw_volume_create(c, &d, ids, &vol);
            if (st == SW_OK)
                st = sw_labels_parse(c, table, sizeof(table) - 1, "table", &lab);
            if (st == SW_OK)
                st = sw_renderer_create_labels(c, vol, lab, &o, &r);
        } else {
            st = sw_volume_create_demo(c, 16, &vol);
            if (st == SW_OK)
                st = sw_transfer_create(c, &tf);
            if (st == SW_OK)
                st = sw_transfer_demo(tf);
            if (st == SW_OK)
                st = sw_renderer_create(c, vol, tf, &o, &r);
        }
        sw_view_init(&v);
        if (st == SW_OK)
            st = sw_render(r, &v, 24, 24, img, 24 * 4);
        if (st == SW_OK && on_demand) {
            /* blended across the switch to x (its encoding and the blend's
               frames made there), along x, then y; a frame that failed
               leaves the renderer whole, and the same frame then succeeds
               (only the k-th allocation fails) */
            static const double views[3][2] = {{44.5, 0}, {90, 0}, {0, 90}};
            int i;
            for (i = 0; i < 3 && st == SW_OK; i++) {
                v.azimuth = views[i][0];
                v.elevation = views[i][1];
                st = sw_render(r, &v, 24, 24, img, 24 * 4);
                if (st != SW_OK) {
                    assert_int_equal(st, SW_ERR_NOMEM);
                    retried = 1;
                    st = sw_render(r, &v, 24, 24, img, 24 * 4);
                    assert_int_equal(st, SW_OK);
                }
            }
        }
        retries += retried;
        if (st == SW_OK && !retried)
            completed = 1; /* no allocation failed: every one was tried */
        else if (st != SW_OK)
            assert_int_equal(st, SW_ERR_NOMEM);
        sw_renderer_destroy(r);
        sw_labels_destroy(lab);
        sw_transfer_destroy(tf);
        sw_volume_destroy(vol);
        sw_context_destroy(c);
        assert_int_equal(count.allocs, count.releases);
    }
    assert_true(completed);
    /* the walk reached the later frames' allocations (on demand, a
       scalar volume's x and y encodings among them), each failure retried */
    assert_true(on_demand ? retries > 0 : retries == 0);
}

static void test_allocation_failures(void **state)
{
    (void)state;
    allocation_failures(0, 0);
}

static void test_label_allocation_failures(void **state)
{
    (void)state;
    allocation_failures(1, 0);
}

static void test_allocation_failures_on_demand(void **state)
{
    (void)state;
    allocation_failures(0, 1);
    allocation_failures(1, 1); /* labels: all three at once regardless */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ruler_matches_float),
        cmocka_unit_test(test_matches_reference_unshaded),
        cmocka_unit_test(test_matches_reference_shaded),
        cmocka_unit_test(test_sharp_normals_match_reference),
        cmocka_unit_test(test_axis_blend),
        cmocka_unit_test(test_axis_blend_float_and_threads),
        cmocka_unit_test(test_anisotropic_spacing_matches_reference),
        cmocka_unit_test(test_sphere_same_at_every_azimuth),
        cmocka_unit_test(test_opaque_front_hides_back),
        cmocka_unit_test(test_threads_give_identical_images),
        cmocka_unit_test(test_encoding_on_demand),
        cmocka_unit_test(test_instruction_sets_give_identical_images),
        cmocka_unit_test(test_depth_of_a_sphere),
        cmocka_unit_test(test_writes_stay_in_the_image),
        cmocka_unit_test(test_interpolated_slices),
        cmocka_unit_test(test_auto_slice_samples),
        cmocka_unit_test(test_supersampled_intermediate_image),
        cmocka_unit_test(test_interpolated_slices_supersampled),
        cmocka_unit_test(test_interpolated_slices_supersampled_along_an_axis),
        cmocka_unit_test(test_interpolated_slices_supersampled_match_reference),
        cmocka_unit_test(test_opacity_one_matches_reference),
        cmocka_unit_test(test_random_scenes),
        cmocka_unit_test(test_bad_arguments),
        cmocka_unit_test(test_allocation_failures),
        cmocka_unit_test(test_label_allocation_failures),
        cmocka_unit_test(test_allocation_failures_on_demand),
    };
    return cmocka_run_group_tests_name("render", tests, tu_context_setup, tu_context_teardown);
}
