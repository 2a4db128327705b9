/*
 * test_project_cuts.c - the crop box and the clipping planes with the value
 * projections (project.c): a crop against the volume physically cut to the
 * box and read back from a file; a plane and a box against the reference
 * ray caster, which removes the same samples; a crop of the whole volume
 * and a plane beyond it changing nothing, to the byte; threads and
 * instruction sets agreeing with cuts; an iso-surface's cut face capped
 * flat with the plane's normal, at the plane.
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

#include "cutfiles.h"
#include "reference.h"
#include "scenes.h"
#include "shearwarp.h"
#include "testctx.h"
#include "testutil.h"
#include "vessels.h"

#define N 40u   /* the blobs' size */
#define W 96u   /* the frames' size */
#define SCALE 2 /* pixels a voxel of the exact comparisons */

static const sw_projection modes[] = {SW_PROJECTION_MIP, SW_PROJECTION_MINIP,
                                      SW_PROJECTION_MEAN, SW_PROJECTION_XRAY,
                                      SW_PROJECTION_ISO};

/* Projection options of mode with a fixed window, attenuation and iso
   value (defaults would follow the statistics a cut changes). */
static void options_of(sw_render_options *o, sw_projection mode)
{
    sw_render_options_init(o);
    o->projection = mode;
    o->window_lo = 10.0;
    o->window_hi = 220.0;
    o->xray_mu = 0.05;
    o->iso_value = 100.0;
    o->shading = 0;
}

/* An RGBA8 frame of r with options o at (az, el) and zoom, malloc'ed. */
static uint8_t *frame8(sw_renderer *r, const sw_render_options *o, double az, double el,
                       double zoom)
{
    sw_view v;
    uint8_t *img = malloc((size_t)W * W * 4);
    assert_non_null(img);
    assert_int_equal(sw_renderer_set_options(r, o), SW_OK);
    sw_view_init(&v);
    v.azimuth = az;
    v.elevation = el;
    v.zoom = zoom;
    assert_int_equal(sw_render(r, &v, W, W, img, (size_t)W * 4), SW_OK);
    return img;
}

/* A float frame (4 floats a pixel) and its depth plane, malloc'ed. */
static float *frame_float(sw_renderer *r, const sw_render_options *o, double az, double el,
                          float **depth)
{
    sw_frame f;
    sw_view v;
    float *rgba = malloc((size_t)W * W * 4 * sizeof(float));
    *depth = malloc((size_t)W * W * sizeof(float));
    assert_non_null(rgba);
    assert_non_null(*depth);
    assert_int_equal(sw_renderer_set_options(r, o), SW_OK);
    memset(&f, 0, sizeof(f));
    f.width = f.height = W;
    f.rgba = rgba;
    f.rgba_stride = 4 * (size_t)W;
    f.depth = *depth;
    f.depth_stride = W;
    f.depth_threshold = 0.5;
    sw_view_init(&v);
    v.azimuth = az;
    v.elevation = el;
    assert_int_equal(sw_render_frame(r, &v, &f), SW_OK);
    return rgba;
}

/* The zoom at which a volume of dims (spacing 1) is SCALE pixels a voxel:
   zoom 1 fits the box's diagonal to the frame (factor.c). */
static double zoom_for(const uint32_t dims[3])
{
    const double diag =
        sqrt((double)dims[0] * dims[0] + (double)dims[1] * dims[1] + (double)dims[2] * dims[2]);
    return SCALE * diag / W;
}

/* 255 less each voxel of vol: bright around dark blobs, for MinIP. */
static sw_volume *inverted(const sw_volume *vol)
{
    sw_volume_desc d;
    sw_volume *out;
    uint8_t *s;
    uint32_t x, y, z;
    size_t i = 0;
    sw_volume_get_desc(vol, &d);
    s = malloc((size_t)d.dims[0] * d.dims[1] * d.dims[2]);
    assert_non_null(s);
    for (z = 0; z < d.dims[2]; z++)
        for (y = 0; y < d.dims[1]; y++)
            for (x = 0; x < d.dims[0]; x++)
                s[i++] = (uint8_t)(255.0 - sw_volume_sample(vol, x, y, z));
    assert_int_equal(sw_volume_create(ctx, &d, s, &out), SW_OK);
    free(s);
    return out;
}

/*
 * The crop box against the volume physically cut to it: outside the box a
 * ray has no samples, so every mode, the mean's chord and MinIP's minimum
 * included, must show what the cut volume shows. Seen along an axis at
 * SCALE pixels a voxel, the cut volume's picture is the cropped one's
 * moved by whole pixels (test_cuts.c derives the shift), so both sample
 * the same points: within 1/255 (the values' quantisation follows each
 * volume's largest value). The crop also changes the picture: it is no
 * comparison of two uncut frames. MinIP looks at the blobs inverted (the
 * blobs' own minimum is the floor everywhere).
 */
static void test_crop_matches_cut_file(void **state)
{
    static const uint32_t box[3][2] = {{6, 29}, {9, 33}, {4, 27}};
    const char *dir = tu_tmpdir();
    sw_volume *vol[2], *cut[2];
    sw_renderer *rf[2], *rc[2];
    const uint32_t full_dims[3] = {N, N, N};
    uint32_t cut_dims[3];
    int dx, dy;
    unsigned m, a;
    (void)state;
    vol[0] = sc_blobs(N);
    vol[1] = inverted(vol[0]);
    for (a = 0; a < 2; a++) {
        cut[a] = cf_cut_through_file(ctx, vol[a], box, dir);
        rf[a] = sc_values_renderer(vol[a], 8.0, 1);
        rc[a] = sc_values_renderer(cut[a], 8.0, 1);
    }
    for (a = 0; a < 3; a++)
        cut_dims[a] = box[a][1] - box[a][0] + 1;
    dx = SCALE * (int)box[0][0] + (int)cut_dims[0] - (int)N;
    dy = SCALE * (int)box[1][0] + (int)cut_dims[1] - (int)N;
    for (m = 0; m < 4; m++) {
        const unsigned v = modes[m] == SW_PROJECTION_MINIP;
        sw_render_options o;
        uint8_t *a8, *b8, *whole;
        int worst, changed;
        options_of(&o, modes[m]);
        b8 = frame8(rc[v], &o, 0, 0, zoom_for(cut_dims));
        whole = frame8(rf[v], &o, 0, 0, zoom_for(full_dims));
        o.crop = 1;
        memcpy(o.crop_box, box, sizeof(box));
        a8 = frame8(rf[v], &o, 0, 0, zoom_for(full_dims));
        worst = cf_shifted_max(a8, b8, W, dx, dy);
        changed = cf_shifted_max(a8, whole, W, 0, 0);
        print_message("%s: crop against the cut file max %d, against no crop %d (/255)\n",
                      sw_projection_name(modes[m]), worst, changed);
        assert_true(worst <= 1);
        assert_true(changed >= 10);
        free(a8);
        free(b8);
        free(whole);
    }
    for (a = 0; a < 2; a++) {
        sw_renderer_destroy(rf[a]);
        sw_renderer_destroy(rc[a]);
        sw_volume_destroy(cut[a]);
        sw_volume_destroy(vol[a]);
    }
    tu_rmtree(dir);
}

/* PSNR (peak 1) of the frame's opacity channel against the reference's,
   over the pixels whose neighbours' rays all meet the kept box (the box's
   silhouette is a step the warp spreads); *changed the mean difference
   from the uncut frame, so that a cut that did nothing is seen. */
static double against_reference(const sw_volume *vol, sw_renderer *r, sw_projection mode,
                                const sw_render_options *cuts, double az, double el,
                                double *changed)
{
    const size_t np = (size_t)W * W;
    double *val = malloc(np * sizeof(double)), *ref = malloc(np * 4 * sizeof(double));
    double se = 0.0, moved = 0.0;
    float *depth, *depth0, *got, *uncut;
    reference_projection p;
    sw_render_options o;
    sw_view v;
    size_t i;
    assert_true(val != NULL && ref != NULL);
    options_of(&o, mode);
    uncut = frame_float(r, &o, az, el, &depth0);
    o.crop = cuts->crop;
    memcpy(o.crop_box, cuts->crop_box, sizeof(o.crop_box));
    o.nclips = cuts->nclips;
    memcpy(o.clips, cuts->clips, sizeof(o.clips));
    got = frame_float(r, &o, az, el, &depth);
    p.mode = mode;
    p.floor = 8.0;
    p.lo = o.window_lo;
    p.hi = o.window_hi;
    p.xray_mu = o.xray_mu;
    p.iso = o.iso_value;
    p.frame = &o;
    sw_view_init(&v);
    v.azimuth = az;
    v.elevation = el;
    assert_int_equal(reference_project(vol, &p, &v, W, W, 0.25, val, ref, NULL), 0);
    for (i = 0; i < np; i++) {
        const long x = (long)(i % W), y = (long)(i / W);
        long dx, dy;
        int edge = 0;
        for (dy = -1; dy <= 1; dy++)
            for (dx = -1; dx <= 1; dx++) {
                const long xx = x + dx, yy = y + dy;
                if (xx < 0 || yy < 0 || xx >= (long)W || yy >= (long)W ||
                    isnan(val[(size_t)yy * W + (size_t)xx]))
                    edge = 1;
            }
        moved += fabs(got[4 * i + 3] - uncut[4 * i + 3]);
        if (!edge)
            se += (got[4 * i + 3] - ref[4 * i + 3]) * (got[4 * i + 3] - ref[4 * i + 3]);
    }
    *changed = moved / np;
    free(val);
    free(ref);
    free(got);
    free(uncut);
    free(depth);
    free(depth0);
    return se > 0.0 ? 10.0 * log10(np / se) : 99.0;
}

/*
 * A slanted plane, then the plane, a second one and a crop box, against
 * the reference, which skips the samples the planes remove and takes the
 * box's voxel centres as the chord's box: the vessel phantom, MIP, MinIP,
 * the mean, the X-ray and the iso-surface's silhouette (unlit), from views
 * about every axis. The bars are those
 * of the uncut projections (test_project.c) less the plane's edge, where
 * one sample a slice meets the reference's every quarter voxel a sample
 * sooner or later.
 */
static void test_cuts_match_reference(void **state)
{
    static const double views[][2] = {{0, 0}, {35, 25}, {100, -50}, {200, 70}};
    /* measured 38.4, 45.2, 46.9, 52.7 and 30.3 dB at the worst */
    static const double bars[5] = {35, 42, 44, 50, 27};
    sw_volume *vol = vessels_volume(ctx, 48);
    sw_renderer *r = sc_values_renderer(vol, 8.0, 0);
    unsigned m, k, c;
    (void)state;
    assert_non_null(vol);
    for (c = 0; c < 2; c++)
        for (m = 0; m < 5; m++)
            for (k = 0; k < 4; k++) {
                sw_render_options cuts;
                double psnr, changed;
                sw_render_options_init(&cuts);
                cuts.nclips = 1;
                cuts.clips[0][0] = 1.0;
                cuts.clips[0][1] = 0.5;
                cuts.clips[0][2] = -0.3;
                cuts.clips[0][3] = 26.0;
                if (c == 1) {
                    cuts.nclips = 2;
                    cuts.clips[1][0] = -0.2;
                    cuts.clips[1][2] = 1.0;
                    cuts.clips[1][3] = 30.0;
                    cuts.crop = 1;
                    cuts.crop_box[0][0] = 3;
                    cuts.crop_box[0][1] = 44;
                    cuts.crop_box[1][0] = 5;
                    cuts.crop_box[1][1] = 40;
                    cuts.crop_box[2][0] = 0;
                    cuts.crop_box[2][1] = 36;
                }
                psnr = against_reference(vol, r, modes[m], &cuts, views[k][0], views[k][1],
                                         &changed);
                print_message("%s, %s, az %g el %g: PSNR %.1f dB against the reference; "
                              "the cut moved g by %.4f on average\n",
                              c ? "two planes and a box" : "a plane",
                              sw_projection_name(modes[m]), views[k][0], views[k][1], psnr,
                              changed);
                assert_true(psnr >= bars[m]);
                /* MinIP of the phantom is the floor nearly everywhere, and
                   the iso-surface's silhouette moves only where a vessel
                   is cut */
                if (modes[m] != SW_PROJECTION_MINIP)
                    assert_true(changed > (modes[m] == SW_PROJECTION_ISO ? 0.002 : 0.01));
            }
    sw_renderer_destroy(r);
    sw_volume_destroy(vol);
}

/* No cut is no change, to the byte, in every mode: a crop of the whole
   volume, and a plane beyond it that removes nothing; with cuts, two
   threads draw as one and the x86-64-v3 kernels as the baseline. */
static void test_no_cut_changes_nothing(void **state)
{
    sw_volume *vol = vessels_volume(ctx, 40);
    sw_renderer *one = sc_values_renderer(vol, NAN, 1), *two = sc_values_renderer(vol, NAN, 2);
    unsigned m;
    (void)state;
    for (m = 0; m < 5; m++) {
        sw_render_options o;
        float *da, *db, *a, *b;
        const size_t bytes = (size_t)W * W * 4 * sizeof(float);
        options_of(&o, modes[m]);
        o.shading = 1;
        a = frame_float(one, &o, 35, 20, &da);
        o.crop = 1;
        o.crop_box[0][1] = o.crop_box[1][1] = o.crop_box[2][1] = 39;
        b = frame_float(one, &o, 35, 20, &db);
        assert_memory_equal(a, b, bytes);
        assert_memory_equal(da, db, (size_t)W * W * sizeof(float));
        free(b);
        free(db);
        o.crop = 0;
        o.nclips = 1;
        o.clips[0][0] = 0.3;
        o.clips[0][1] = 1.0;
        o.clips[0][3] = 500.0;
        b = frame_float(one, &o, 35, 20, &db);
        assert_memory_equal(a, b, bytes);
        assert_memory_equal(da, db, (size_t)W * W * sizeof(float));
        free(a);
        free(da);
        free(b);
        free(db);
        /* cut: threads and instruction sets */
        o.crop = 1;
        o.crop_box[0][0] = 4;
        o.crop_box[2][1] = 30;
        o.clips[0][3] = 20.0;
        a = frame_float(one, &o, 35, 20, &da);
        b = frame_float(two, &o, 35, 20, &db);
        assert_memory_equal(a, b, bytes);
        assert_memory_equal(da, db, (size_t)W * W * sizeof(float));
        free(b);
        free(db);
        o.isa = SW_ISA_AVX2;
        if (sw_renderer_set_options(one, &o) == SW_OK) {
            b = frame_float(one, &o, 35, 20, &db);
            assert_memory_equal(a, b, bytes);
            free(b);
            free(db);
        }
        free(a);
        free(da);
    }
    sw_renderer_destroy(one);
    sw_renderer_destroy(two);
    sw_volume_destroy(vol);
}

/*
 * The iso-surface of a ball of noisy tissue (120 to 180, its gradients
 * pointing anywhere) behind a plane that cuts it facing the viewer: where
 * the ray enters through the plane already above the value, the surface
 * is the cut face, at the plane's depth and lit with its normal, so it
 * reads as one flat grey, the reference's, which caps alike.
 */
static void test_iso_cut_face_is_capped(void **state)
{
    sw_volume *vol;
    sw_renderer *r;
    sw_render_options o;
    double *val = malloc((size_t)W * W * sizeof(double));
    double *ref = malloc((size_t)W * W * 4 * sizeof(double));
    double *rdepth = malloc((size_t)W * W * sizeof(double));
    reference_projection p;
    sw_view v;
    float *rgba, *depth;
    double lo = 1e9, hi = -1e9, sum = 0.0, ref_sum = 0.0, dz = 0.0;
    int px, py;
    (void)state;
    assert_true(val != NULL && ref != NULL && rdepth != NULL);
    vol = sc_noisy_ball(N);
    r = sc_values_renderer(vol, 8.0, 1);
    options_of(&o, SW_PROJECTION_ISO);
    /* lit below 1, where frames clamp */
    o.shading = 1;
    o.diffuse = 0.5;
    o.specular = 0.1;
    /* the index-space camera looks along +z: remove z < 20, the near half */
    o.nclips = 1;
    o.clips[0][2] = -1.0;
    o.clips[0][3] = -20.0;
    rgba = frame_float(r, &o, 0, 0, &depth);
    p.mode = SW_PROJECTION_ISO;
    p.floor = 8.0;
    p.lo = o.window_lo;
    p.hi = o.window_hi;
    p.xray_mu = o.xray_mu;
    p.iso = o.iso_value;
    p.frame = &o;
    sw_view_init(&v);
    assert_int_equal(reference_project(vol, &p, &v, W, W, 0.25, val, ref, rdepth), 0);
    /* the face's middle: within 10 pixels of the frame's centre (the face
       is a disc of about 22 pixels' radius) */
    for (py = (int)W / 2 - 10; py < (int)W / 2 + 10; py++)
        for (px = (int)W / 2 - 10; px < (int)W / 2 + 10; px++) {
            const size_t at = (size_t)py * W + (size_t)px;
            const double g = rgba[4 * at];
            sum += g;
            ref_sum += ref[4 * at];
            lo = g < lo ? g : lo;
            hi = g > hi ? g : hi;
            dz = fmax(dz, fabs(depth[at] - rdepth[at]));
        }
    print_message("the iso-surface's cut face: lit %.4f to %.4f (mean %.4f), the reference's "
                  "mean %.4f; depth at the centre %.3f, the reference's %.3f, worst %.3f\n",
                  lo, hi, sum / 400, ref_sum / 400, depth[(W / 2) * W + W / 2],
                  rdepth[(W / 2) * W + W / 2], dz);
    assert_true(lo > 0.2);
    assert_true(hi - lo <= 0.01);
    assert_true(fabs(sum - ref_sum) / 400 <= 0.01);
    assert_true(dz <= 0.25);
    free(rgba);
    free(depth);
    free(val);
    free(ref);
    free(rdepth);
    sw_renderer_destroy(r);
    sw_volume_destroy(vol);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crop_matches_cut_file),
        cmocka_unit_test(test_cuts_match_reference),
        cmocka_unit_test(test_no_cut_changes_nothing),
        cmocka_unit_test(test_iso_cut_face_is_capped),
    };
    return cmocka_run_group_tests(tests, tu_context_setup, tu_context_teardown);
}
