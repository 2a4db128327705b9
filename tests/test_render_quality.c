/*
 * test_render_quality.c - the quality options: interpolated slices, the
 * supersampled intermediate image and both at once, each closer to the
 * reference ray caster as it grows; the automatic number of slice
 * samples; and blending across the switch of the principal axis.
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
#include "scenes.h"
#include "shearwarp.h"
#include "testctx.h"

/* ---- interpolated slices ------------------------------------------------------------- */

/*
 * The hard-edged ball (opacity 0.5 a voxel, a one-voxel edge) against the
 * reference at azimuth 35, elevation 15, on both paths, for each value of
 * a quality option; the mean error of each value goes to mean[path][i].
 */
static void quality_sweep(const char *what, void (*set)(sc_options *, unsigned),
                          const unsigned *values, unsigned n, double mean[2][3])
{
    const double iso[3] = {1, 1, 1};
    sw_volume *vol = sc_ball(40, 14, 200, iso, 1.0);
    sw_transfer *tf = sc_uniform_tf(0.5);
    const uint32_t w = 96, h = 96;
    double *ref = malloc((size_t)w * h * 4 * sizeof(double));
    uint8_t *ref8 = malloc((size_t)w * h * 4);
    unsigned i, mode;
    sw_view v;
    sw_view_init(&v);
    v.azimuth = 35;
    v.elevation = 15;
    for (mode = 0; mode < 2; mode++) {
        sc_options o;
        sc_options_init(&o);
        o.frame.shading = 0;
        o.made_for.max_opacity = 0.9999;
        o.made_for.composite = o.frame.composite =
            mode ? SW_COMPOSITE_FLOAT : SW_COMPOSITE_RULER;
        if (mode == 0) {
            assert_int_equal(
                reference_render(vol, tf, &o.made_for, &o.frame, &v, w, h, 0.05, ref), 0);
            reference_to_rgba8(ref, w * h, o.frame.background, ref8);
        }
        for (i = 0; i < n; i++) {
            uint8_t *img;
            sc_diff d;
            set(&o, values[i]);
            img = sc_render(vol, tf, &o, v.azimuth, v.elevation, w, h);
            d = sc_compare(img, ref8, (size_t)w * h);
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

static void set_slice_samples(sc_options *o, unsigned m)
{
    o->frame.slice_samples = m;
}
static void set_supersample(sc_options *o, unsigned s)
{
    o->frame.supersample = s;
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
    sw_volume *vol = sc_blobs(40);
    sw_transfer *tf = sc_blob_tf();
    const uint32_t w = 80, h = 80;
    const size_t npix = (size_t)w * h;
    static const char *const names[] = {"ruler", "float", "ruler supersampled 2"};
    unsigned mode, i;
    (void)state;
    for (mode = 0; mode < 3; mode++) {
        sc_options o, o1, o2;
        uint8_t *prev[3] = {NULL, NULL, NULL};
        int most_auto = 0, most_fixed = 0, excess = -255;
        double az;
        sc_options_init(&o);
        o.made_for.composite = o.frame.composite =
            mode == 1 ? SW_COMPOSITE_FLOAT : SW_COMPOSITE_RULER;
        o.frame.supersample = mode == 2 ? 2 : 1;
        assert_int_equal(o.frame.slice_samples, SW_SLICE_SAMPLES_AUTO);
        o1 = o2 = o;
        o1.frame.slice_samples = 1;
        o2.frame.slice_samples = 2;
        for (i = 0; i < 2; i++) {
            uint8_t *a = sc_render(vol, tf, &o, plain[i], 0.0, w, h);
            uint8_t *b = sc_render(vol, tf, &o1, plain[i], 0.0, w, h);
            uint8_t *c = sc_render(vol, tf, &o, full[i], 0.0, w, h);
            uint8_t *e = sc_render(vol, tf, &o2, full[i], 0.0, w, h);
            assert_memory_equal(a, b, 4 * npix);
            assert_memory_equal(c, e, 4 * npix);
            free(a);
            free(b);
            free(c);
            free(e);
        }
        {
            uint8_t *a = sc_render(vol, tf, &o, 37.2, 0.0, w, h);
            uint8_t *b = sc_render(vol, tf, &o1, 37.2, 0.0, w, h);
            sc_diff d = sc_compare(a, b, npix);
            print_message("auto %s at 37.2 against one sample a slice: max %d\n", names[mode],
                          d.max);
            assert_true(d.max <= 1);
            free(a);
            free(b);
        }
        for (az = 36.5; az <= 45.0; az += 0.5) {
            uint8_t *img[3];
            img[0] = sc_render(vol, tf, &o, az, 0.0, w, h);
            img[1] = sc_render(vol, tf, &o1, az, 0.0, w, h);
            img[2] = sc_render(vol, tf, &o2, az, 0.0, w, h);
            if (prev[0] != NULL) {
                const int da = sc_compare(img[0], prev[0], npix).max;
                const int d1 = sc_compare(img[1], prev[1], npix).max;
                const int d2 = sc_compare(img[2], prev[2], npix).max;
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

static void set_best(sc_options *o, unsigned m)
{
    o->frame.supersample = 2;
    o->frame.slice_samples = m;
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
    sw_volume *vol = sc_ball(30, 10, 200, iso, 3.0);
    sw_transfer *tf = sc_uniform_tf(0.3);
    static const unsigned factor[][2] = {{2, 2}, {2, 3}, {3, 2}, {4, 4}};
    unsigned mode, i;
    (void)state;
    for (mode = 0; mode < 2; mode++)
        for (i = 0; i < 4; i++) {
            sc_options o;
            uint8_t *a, *b;
            sc_diff d;
            size_t p, seen = 0;
            sc_options_init(&o);
            o.frame.shading = 0;
            o.made_for.max_opacity = 0.9999;
            o.made_for.composite = o.frame.composite =
                mode ? SW_COMPOSITE_FLOAT : SW_COMPOSITE_RULER;
            o.frame.supersample = factor[i][0];
            a = sc_render(vol, tf, &o, 0, 0, 90, 90);
            o.frame.slice_samples = factor[i][1];
            b = sc_render(vol, tf, &o, 0, 0, 90, 90);
            d = sc_compare(a, b, 90 * 90);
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
            o.frame.slice_samples = 1;
            a = sc_render(vol, tf, &o, 30, 20, 90, 90);
            o.frame.slice_samples = factor[i][1];
            b = sc_render(vol, tf, &o, 30, 20, 90, 90);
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
static const sc_tolerance BEST_TRANSLUCENT = {0.04, 1, 3};
/* Shaded blobs (measured: mean <= 0.032, p99 1, max 12; plain 0.081, 2,
   20). The maximum is the silhouette's flipped normal of SC_SHADED, on fewer
   pixels. */
static const sc_tolerance BEST_SHADED = {0.06, 2, 18};
/* The opaque ball (measured: mean <= 0.149, p99 4, max 11 at s = 2;
   0.080, 2, 5 at s = 3; plain 0.47, 14, 36): what is left of its edge
   is interpolated over half or a third of a voxel. */
static const sc_tolerance BEST_OPAQUE_EDGE = {0.25, 6, 16};

static void test_interpolated_slices_supersampled_match_reference(void **state)
{
    /* s = 2 (the kernel with the factor folded in) and 3 (read from the
       view), each with m = 2 and 3 samples a slice */
    static const unsigned factor[][2] = {{2, 2}, {3, 3}};
    const double iso[3] = {1, 1, 1};
    sw_volume *ballv = sc_ball(40, 14, 200, iso, 3.0), *blob = sc_blobs(40);
    sw_transfer *thin = sc_uniform_tf(0.05), *opaque = sc_uniform_tf(0.9), *btf = sc_blob_tf();
    unsigned i;
    (void)state;
    for (i = 0; i < 2; i++) {
        sc_options o;
        sc_options_init(&o);
        o.frame.supersample = factor[i][0];
        o.frame.slice_samples = factor[i][1];
        print_message("supersampled %u, %u samples a slice:\n", factor[i][0], factor[i][1]);
        o.frame.shading = 0;
        o.made_for.max_opacity = 0.9999;
        sc_check_reference(ballv, thin, &o, 0, 0, BEST_TRANSLUCENT);
        sc_check_reference(ballv, thin, &o, 30, 20, BEST_TRANSLUCENT);
        o.made_for.composite = o.frame.composite = SW_COMPOSITE_FLOAT;
        sc_check_reference(ballv, thin, &o, 65, -40, BEST_TRANSLUCENT);
        o.made_for.composite = o.frame.composite = SW_COMPOSITE_AUTO;
        o.made_for.max_opacity = 0.998;
        sc_check_reference(ballv, opaque, &o, 20, 10, BEST_OPAQUE_EDGE);
        o.frame.shading = 1;
        o.made_for.max_opacity = 0.9999;
        o.frame.background[0] = 0.1;
        o.frame.background[1] = 0.2;
        o.frame.background[2] = 0.3;
        sc_check_reference(blob, btf, &o, 0, 0, BEST_SHADED);
        sc_check_reference(blob, btf, &o, 35, 25, BEST_SHADED);
        sc_check_reference(blob, btf, &o, 100, -50, BEST_SHADED);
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
 * so the tolerances are wider than SC_OPAQUE_EDGE's (measured, azimuths 20
 * and 45: mean <= 0.875, p99 30, max 132 plain; 0.282, 9, 62 supersampled
 * with 2 samples a slice). Against the reference's former cap, 1 - 1e-12,
 * which spread such voxels over their footprints, the errors were 1.109,
 * 39, 181 and 0.577, 15, 135, and refining the renderer closed less of
 * them: both checks fail with it.
 */
static const sc_tolerance HARD_EDGE = {1.1, 36, 150};
static const sc_tolerance BEST_HARD_EDGE = {0.4, 12, 80};

static void test_opacity_one_matches_reference(void **state)
{
    const double iso[3] = {1, 1, 1};
    sw_volume *vol = sc_ball(40, 14, 200, iso, 3.0);
    sw_transfer *tf;
    sc_options o;
    (void)state;
    /* opacity 1 from an eighth of the ball's value up */
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 0, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 25, 1.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 255, 1.0), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 0, 1.0, 0.6, 0.3), SW_OK);
    sc_options_init(&o);
    o.frame.shading = 0;
    sc_check_reference(vol, tf, &o, 20, 10, HARD_EDGE);
    sc_check_reference(vol, tf, &o, 45, 30, HARD_EDGE);
    o.frame.supersample = 2;
    o.frame.slice_samples = 2;
    sc_check_reference(vol, tf, &o, 20, 10, BEST_HARD_EDGE);
    sc_check_reference(vol, tf, &o, 45, 30, BEST_HARD_EDGE);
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
static sc_diff step_change(const sw_volume *vol, const sw_transfer *tf, const sc_options *o,
                           double az)
{
    const uint32_t w = 96, h = 96;
    uint8_t *a = sc_render(vol, tf, o, az - 0.01, 0, w, h);
    uint8_t *b = sc_render(vol, tf, o, az + 0.01, 0, w, h);
    sc_diff d = sc_compare(a, b, (size_t)w * h);
    free(a);
    free(b);
    return d;
}

static void test_axis_blend(void **state)
{
    const uint32_t w = 96, h = 96;
    sw_volume *vol;
    sw_transfer *tf;
    sc_options o;
    sw_renderer *r;
    sw_view v;
    sw_stats st;
    uint8_t *plain, *blended;
    sc_diff jump, smooth, step;
    unsigned samples;
    (void)state;

    demo_scene(48, &vol, &tf);
    sc_options_init(&o);
    /* outside the band the frame is the plain one, to the bit */
    plain = sc_render(vol, tf, &o, 30, 20, w, h);
    o.frame.axis_blend = 3.0;
    blended = sc_render(vol, tf, &o, 30, 20, w, h);
    assert_memory_equal(plain, blended, (size_t)w * h * 4);
    free(plain);
    free(blended);

    /* the share: 0 outside, 1/2 at the switch, by a smoothstep between */
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_OK);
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
        sw_volume *b = sc_blobs(40);
        sw_transfer *btf = sc_blob_tf();
        sc_options bo;
        sc_options_init(&bo);
        bo.made_for.max_opacity = 0.9999;
        bo.frame.axis_blend = 3.0;
        sc_check_reference(b, btf, &bo, 44.5, 0, SC_SHADED);
        sc_check_reference(b, btf, &bo, 45.5, 10, SC_SHADED);
        sw_transfer_destroy(btf);
        sw_volume_destroy(b);
    }

    /* across the switch, unshaded (a shaded picture also changes there
       where quantised normals turn edge-on, which two-sided lighting
       flips): the plain picture changes at once, the blended one no more
       than a step of the same size elsewhere */
    o.frame.shading = 0;
    for (samples = 0; samples <= 1; samples++) {
        o.frame.slice_samples = samples ? 1 : SW_SLICE_SAMPLES_AUTO;
        o.frame.axis_blend = 0.0;
        jump = step_change(vol, tf, &o, 45);
        o.frame.axis_blend = 2.0;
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
    sc_options o;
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
        sc_options_init(&o);
        o.frame.axis_blend = 2.0;
        o.made_for.threads = o.frame.threads = t == 0 ? 1 : 3;
        assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_OK);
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_axis_blend),
        cmocka_unit_test(test_axis_blend_float_and_threads),
        cmocka_unit_test(test_interpolated_slices),
        cmocka_unit_test(test_auto_slice_samples),
        cmocka_unit_test(test_supersampled_intermediate_image),
        cmocka_unit_test(test_interpolated_slices_supersampled),
        cmocka_unit_test(test_interpolated_slices_supersampled_along_an_axis),
        cmocka_unit_test(test_interpolated_slices_supersampled_match_reference),
        cmocka_unit_test(test_opacity_one_matches_reference),
    };
    return cmocka_run_group_tests_name("render quality", tests, tu_context_setup,
                                       tu_context_teardown);
}
