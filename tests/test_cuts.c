/*
 * test_cuts.c - the crop box and the clipping planes (cut.c and the
 * compositing loops): a crop against the volume physically cut to the box
 * and read back from a file; crops and planes against the reference ray
 * caster, also through an orientation that reorders the voxels; a crop of
 * the whole volume against no crop, to the byte, on every kernel; the
 * three compositing paths and the axis blend cut alike; a cut face through
 * noisy tissue shaded flat (capping); a plane moved over 36 frames of one
 * renderer with no classification between; the options' refusals.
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

#define N 40u   /* the blobs' size */
#define W 96u   /* the frames' size */
#define SCALE 2 /* pixels a voxel of the exact comparisons */

/* Cut volumes against the reference: the cuts are sharp edges, where one
   sample a slice meets the reference's every 0.05 voxel one sample
   sooner or later, as at an opaque edge (measured over the suite's
   scenes: mean <= 0.073, p99 2, max 23). */
static const sc_tolerance CUT_EDGES = {0.12, 3, 30};

/* A frame of vol at (az, el) and zoom, RGBA8, malloc'ed. */
static uint8_t *render_zoomed(const sw_volume *vol, const sw_transfer *tf, const sc_options *o,
                              double az, double el, double zoom)
{
    sw_renderer *r;
    sw_view v;
    uint8_t *img = malloc((size_t)W * W * 4);
    assert_non_null(img);
    assert_int_equal(sc_create(ctx, vol, tf, o, &r), SW_OK);
    sw_view_init(&v);
    v.azimuth = az;
    v.elevation = el;
    v.zoom = zoom;
    assert_int_equal(sw_render(r, &v, W, W, img, (size_t)W * 4), SW_OK);
    sw_renderer_destroy(r);
    return img;
}

/* The zoom at which a volume of dims (spacing 1) is SCALE pixels a voxel:
   zoom 1 fits the box's diagonal to the frame (factor.c). */
static double zoom_for(const uint32_t dims[3])
{
    const double diag =
        sqrt((double)dims[0] * dims[0] + (double)dims[1] * dims[1] + (double)dims[2] * dims[2]);
    return SCALE * diag / W;
}

/*
 * The crop box against the volume physically cut to it, written as its
 * own file and read back: unshaded, identical within 1/255 on the ruler,
 * float and colour-ruler paths. Seen along an axis at SCALE pixels a
 * voxel, the cut volume's picture is the cropped one's moved by a whole
 * number of pixels (the frames centre each volume's own box: the shift is
 * SCALE b + n_cut - n_full along x and y, b the box's first voxel), so
 * both sample the voxels at the same points. With a fixed transfer
 * function: a default one would follow the statistics the cut changes.
 * Shaded, the gradients at the box's faces differ (the file's edge takes
 * one-sided differences where the crop keeps the volume's neighbours, as
 * the ghost layers of a brick would): a stated tolerance, measured.
 */
static void test_crop_matches_cut_file(void **state)
{
    static const uint32_t box[3][2] = {{6, 29}, {9, 33}, {4, 27}};
    static const sw_composite modes[] = {SW_COMPOSITE_RULER, SW_COMPOSITE_FLOAT,
                                         SW_COMPOSITE_COLOR_RULER};
    const char *dir = tu_tmpdir();
    sw_volume *vol = sc_blobs(N), *cut = cf_cut_through_file(ctx, vol, box, dir);
    sw_transfer *tf = sc_blob_tf();
    const uint32_t full_dims[3] = {N, N, N};
    uint32_t cut_dims[3];
    int dx, dy, shading;
    unsigned m;
    (void)state;
    for (m = 0; m < 3; m++)
        cut_dims[m] = box[m][1] - box[m][0] + 1;
    dx = SCALE * (int)box[0][0] + (int)cut_dims[0] - (int)N;
    dy = SCALE * (int)box[1][0] + (int)cut_dims[1] - (int)N;
    for (m = 0; m < 3; m++)
        for (shading = 0; shading <= 1; shading++) {
            sc_options o;
            uint8_t *a, *b;
            int worst;
            sc_options_init(&o);
            o.made_for.composite = o.frame.composite = modes[m];
            o.frame.shading = shading;
            o.frame.slice_samples = 1;
            b = render_zoomed(cut, tf, &o, 0, 0, zoom_for(cut_dims));
            o.frame.crop = 1;
            memcpy(o.frame.crop_box, box, sizeof(box));
            a = render_zoomed(vol, tf, &o, 0, 0, zoom_for(full_dims));
            worst = cf_shifted_max(a, b, W, dx, dy);
            print_message("crop against the cut file, mode %d, shading %d: max %d (/255)\n",
                          (int)modes[m], shading, worst);
            /* shaded: measured 31 (the faces' normals), a margin over it */
            assert_true(worst <= (shading ? 40 : 1));
            free(a);
            free(b);
        }
    sw_transfer_destroy(tf);
    sw_volume_destroy(cut);
    sw_volume_destroy(vol);
    tu_rmtree(dir);
}

/* A crop of the whole volume, and no plane, is no cut: every kernel and
   path gives the picture without one, to the byte. */
static void test_whole_crop_changes_nothing(void **state)
{
    static const unsigned quality[][2] = {{1, 1}, {1, 3}, {2, 1}, {2, 2}};
    sw_volume *vol = sc_blobs(N);
    sw_transfer *tf = sc_blob_tf();
    unsigned q;
    (void)state;
    for (q = 0; q < 4; q++) {
        sc_options o;
        uint8_t *a, *b;
        sc_options_init(&o);
        o.frame.supersample = quality[q][0];
        o.frame.slice_samples = quality[q][1];
        o.frame.axis_blend = 5;
        a = sc_render(vol, tf, &o, 43, 20, W, W);
        o.frame.crop = 1;
        o.frame.crop_box[0][1] = o.frame.crop_box[1][1] = o.frame.crop_box[2][1] = N - 1;
        b = sc_render(vol, tf, &o, 43, 20, W, W);
        assert_memory_equal(a, b, (size_t)W * W * 4);
        free(a);
        free(b);
    }
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* Crops and planes against the reference ray caster, which removes the
   same voxels and samples (reference.c), on every kernel, from views
   about every axis: the cuts turn with the volume. */
static void test_cuts_match_reference(void **state)
{
    static const double views[][2] = {{0, 0}, {35, 25}, {100, -50}, {200, 70}};
    static const unsigned quality[][2] = {{1, 1}, {1, 2}, {2, 1}};
    sw_volume *vol = sc_blobs(N);
    sw_transfer *tf = sc_blob_tf();
    unsigned v, q;
    (void)state;
    for (q = 0; q < 3; q++)
        for (v = 0; v < 4; v++) {
            sc_options o;
            sc_options_init(&o);
            o.made_for.max_opacity = 0.9999;
            o.frame.supersample = quality[q][0];
            o.frame.slice_samples = quality[q][1];
            o.frame.shading = 0;
            /* one plane through the middle, at a slant */
            o.frame.nclips = 1;
            o.frame.clips[0][0] = 1.0;
            o.frame.clips[0][1] = 0.5;
            o.frame.clips[0][2] = -0.3;
            o.frame.clips[0][3] = 22.0;
            sc_check_reference(vol, tf, &o, views[v][0], views[v][1], CUT_EDGES);
            if (q == 0) {
                /* the plane removes much more than the tolerance */
                uint8_t *cut = sc_render(vol, tf, &o, views[v][0], views[v][1], W, W), *whole;
                sc_diff d;
                o.frame.nclips = 0;
                whole = sc_render(vol, tf, &o, views[v][0], views[v][1], W, W);
                d = sc_compare(cut, whole, (size_t)W * W);
                assert_true(d.mean > 10 * CUT_EDGES.mean);
                free(cut);
                free(whole);
            }
            /* three planes and a box, shaded (the cut faces capped) */
            o.frame.shading = 1;
            o.frame.nclips = 3;
            o.frame.clips[1][0] = -0.2;
            o.frame.clips[1][1] = 0.0;
            o.frame.clips[1][2] = 1.0;
            o.frame.clips[1][3] = 26.0;
            o.frame.clips[2][0] = 0.0;
            o.frame.clips[2][1] = -1.0;
            o.frame.clips[2][2] = 0.0;
            o.frame.clips[2][3] = -8.0;
            o.frame.crop = 1;
            o.frame.crop_box[0][0] = 3;
            o.frame.crop_box[0][1] = 35;
            o.frame.crop_box[1][0] = 0;
            o.frame.crop_box[1][1] = 30;
            o.frame.crop_box[2][0] = 10;
            o.frame.crop_box[2][1] = 39;
            sc_check_reference(vol, tf, &o, views[v][0], views[v][1], CUT_EDGES);
        }
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* The three compositing paths, cut alike: with three planes and a box,
   the colour ruler and the float path stay as close to the transparency
   ruler as they are without cuts (test_colorruler.c: they sample the same
   points, the colour ruler classifying after the interpolation), and the
   axis blend's two slicings take the cuts too. */
static void test_paths_agree_with_cuts(void **state)
{
    static const sw_composite modes[] = {SW_COMPOSITE_RULER, SW_COMPOSITE_FLOAT,
                                         SW_COMPOSITE_COLOR_RULER};
    static const double views[][2] = {{30, 10}, {44, -20}, {120, 60}};
    sw_volume *vol = sc_blobs(N);
    sw_transfer *tf = sc_blob_tf();
    unsigned v, m, cut;
    int shading;
    (void)state;
    for (v = 0; v < 3; v++)
        for (shading = 0; shading <= 1; shading++) {
            int worst[2][3] = {{0}};
            for (cut = 0; cut <= 1; cut++) {
                uint8_t *img[3];
                for (m = 0; m < 3; m++) {
                    sc_options o;
                    sc_options_init(&o);
                    o.made_for.composite = o.frame.composite = modes[m];
                    o.frame.shading = shading;
                    o.frame.slice_samples = 1;
                    o.frame.axis_blend = 3;
                    if (cut) {
                        o.frame.nclips = 2;
                        o.frame.clips[0][0] = 1.0;
                        o.frame.clips[0][1] = 0.5;
                        o.frame.clips[0][2] = -0.3;
                        o.frame.clips[0][3] = 22.0;
                        o.frame.clips[1][2] = 1.0;
                        o.frame.clips[1][3] = 25.0;
                        o.frame.crop = 1;
                        o.frame.crop_box[0][1] = 35;
                        o.frame.crop_box[1][0] = 6;
                        o.frame.crop_box[1][1] = N - 1;
                        o.frame.crop_box[2][1] = 32;
                    }
                    img[m] = sc_render(vol, tf, &o, views[v][0], views[v][1], W, W);
                }
                for (m = 1; m < 3; m++)
                    worst[cut][m] = sc_compare(img[0], img[m], (size_t)W * W).max;
                for (m = 0; m < 3; m++)
                    free(img[m]);
            }
            print_message("az %5.1f shading %d: float %d -> %d, colour ruler %d -> %d (/255, "
                          "uncut -> cut)\n",
                          views[v][0], shading, worst[0][1], worst[1][1], worst[0][2],
                          worst[1][2]);
            assert_true(worst[1][1] <= 1);
            assert_true(worst[1][2] <= worst[0][2] + 1);
        }
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* An oriented volume stored LPS with its slices reversed: the renderer
   reorders it to RAS (orient.c), and the crop, given in the file's
   indices, and the planes, in the world, must follow. The reference
   renders the file as stored. */
static void test_cuts_follow_the_orientation(void **state)
{
    static const double m[3][4] = {{-1.0, 0, 0, 20}, {0, -1.2, 0, 30}, {0, 0, -0.9, 12}};
    sw_volume *plain = sc_blobs(N), *vol;
    sw_transfer *tf = sc_blob_tf();
    sw_volume_desc d;
    sc_options o;
    uint8_t *s = malloc((size_t)N * N * N);
    uint32_t x, y, z;
    size_t i = 0;
    (void)state;
    assert_non_null(s);
    sw_volume_get_desc(plain, &d);
    for (z = 0; z < N; z++)
        for (y = 0; y < N; y++)
            for (x = 0; x < N; x++)
                s[i++] = (uint8_t)sw_volume_sample(plain, x, y, z);
    d.oriented = 1;
    memcpy(d.world_from_index, m, sizeof(m));
    assert_int_equal(sw_volume_create(ctx, &d, s, &vol), SW_OK);
    free(s);
    sc_options_init(&o);
    o.made_for.max_opacity = 0.9999;
    o.frame.crop = 1;
    o.frame.crop_box[0][0] = 2;
    o.frame.crop_box[0][1] = 24;
    o.frame.crop_box[1][0] = 12;
    o.frame.crop_box[1][1] = 39;
    o.frame.crop_box[2][0] = 0;
    o.frame.crop_box[2][1] = 31;
    o.frame.nclips = 1;
    o.frame.clips[0][0] = 0.3;
    o.frame.clips[0][1] = 1.0;
    o.frame.clips[0][2] = 0.2;
    o.frame.clips[0][3] = 8.0;
    sc_check_reference(vol, tf, &o, 0, 0, CUT_EDGES);
    sc_check_reference(vol, tf, &o, 60, 30, CUT_EDGES);
    o.frame.shading = 0;
    sc_check_reference(vol, tf, &o, 150, -20, CUT_EDGES);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
    sw_volume_destroy(plain);
}

/* A ball of noisy tissue (150 +- 30, so its gradients point anywhere)
   behind a plane that cuts it facing the viewer: capped, the cut face is
   shaded with the plane's normal and reads as one flat grey, the
   reference's, which caps alike. Uncapped, the noise's gradients
   made the same face mottled (grey 56 to 184 where capped it is 211 to 213). */
static void test_cut_face_is_capped(void **state)
{
    sw_volume *vol = sc_noisy_ball(N);
    sw_transfer *tf;
    sc_options o;
    uint8_t *img;
    int lo = 255, hi = 0, ref_lo = 255, ref_hi = 0, px, py;
    double sum = 0.0, ref_sum = 0.0;
    (void)state;
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 60, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 100, 0.9), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 0, 0.8, 0.8, 0.8), SW_OK);
    sc_options_init(&o);
    o.made_for.max_opacity = 0.9999;
    /* the index-space camera looks along +z: remove z < 20, the near half */
    o.frame.nclips = 1;
    o.frame.clips[0][2] = -1.0;
    o.frame.clips[0][3] = -20.0;
    img = sc_render(vol, tf, &o, 0, 0, W, W);
    {
        /* the reference's picture of the same, capped alike (its noisy
           sphere beyond the face is no measure: shading noise sampled two
           ways) */
        double *ref = malloc((size_t)W * W * 4 * sizeof(double));
        uint8_t *ref8 = malloc((size_t)W * W * 4);
        sw_view v;
        assert_true(ref != NULL && ref8 != NULL);
        sw_view_init(&v);
        assert_int_equal(reference_render(vol, tf, &o.made_for, &o.frame, &v, W, W, 0.05, ref),
                         0);
        reference_to_rgba8(ref, W * W, o.frame.background, ref8);
        /* the face's middle: within 10 pixels of the frame's centre (the
           face is a disc of about 22) */
        for (py = (int)W / 2 - 10; py < (int)W / 2 + 10; py++)
            for (px = (int)W / 2 - 10; px < (int)W / 2 + 10; px++) {
                const size_t at = 4 * ((size_t)py * W + (size_t)px);
                const int g = img[at];
                sum += g;
                ref_sum += ref8[at];
                lo = g < lo ? g : lo;
                hi = g > hi ? g : hi;
                ref_lo = ref8[at] < ref_lo ? ref8[at] : ref_lo;
                ref_hi = ref8[at] > ref_hi ? ref8[at] : ref_hi;
            }
        free(ref);
        free(ref8);
    }
    print_message("the cut face's middle: grey %d to %d (mean %.1f), the reference's %d to %d "
                  "(mean %.1f) (/255)\n",
                  lo, hi, sum / 400, ref_lo, ref_hi, ref_sum / 400);
    assert_true(lo > 60);
    assert_true(hi - lo <= 3);
    /* the reference's face: about as flat and as bright (measured 207 to
       213, 3 darker on average: sampling every 0.05 voxel, it reads the
       uncapped tissue 1.5 voxels behind the plane through the last few
       hundredths of transparency, where shear-warp's samples on the
       slices read capped voxels) */
    assert_true(ref_hi - ref_lo <= 8);
    assert_true(fabs(sum - ref_sum) / 400 <= 4.0);
    free(img);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* A plane swept through the volume over 36 frames of one renderer, as an
   interactive program moves it: the classification is done once, with the
   renderer, and never again; the frames show the plane where it is now
   (all but those before it reaches the blobs differ from the last). */
static void test_plane_moves_without_classification(void **state)
{
    sw_volume *vol = sc_blobs(N);
    sw_transfer *tf = sc_blob_tf();
    sw_renderer *r;
    sw_stats st0, st;
    sw_view v;
    sc_options o;
    uint8_t *prev = malloc((size_t)W * W * 4), *img = malloc((size_t)W * W * 4);
    unsigned f, changed = 0;
    (void)state;
    assert_true(prev != NULL && img != NULL);
    sc_options_init(&o);
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_OK);
    sw_renderer_get_stats(r, &st0);
    sw_view_init(&v);
    v.azimuth = 30;
    v.elevation = 15;
    assert_int_equal(sw_render(r, &v, W, W, prev, (size_t)W * 4), SW_OK);
    for (f = 0; f < 36; f++) {
        o.frame.nclips = 1;
        o.frame.clips[0][0] = 0.6;
        o.frame.clips[0][1] = 0.0;
        o.frame.clips[0][2] = 0.8;
        o.frame.clips[0][3] = 41.0 - 0.7 * f; /* through the blobs */
        assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_OK);
        assert_int_equal(sw_render(r, &v, W, W, img, (size_t)W * 4), SW_OK);
        sw_renderer_get_stats(r, &st);
        assert_true(st.classify_ms == st0.classify_ms);
        changed += memcmp(img, prev, (size_t)W * W * 4) != 0;
        memcpy(prev, img, (size_t)W * W * 4);
    }
    print_message("%u of 36 frames differ from the one before\n", changed);
    assert_true(changed >= 30);
    sw_renderer_destroy(r);
    free(prev);
    free(img);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* What the options refuse, each named: a box past the volume (the axis
   and its last voxel), a box upside down, a seventh plane, a plane
   without a normal; the renderer keeps its former options. */
static void test_refusals(void **state)
{
    sw_volume *vol = sc_blobs(N);
    sw_transfer *tf = sc_blob_tf();
    sw_renderer *r;
    sc_options o;
    sw_render_options kept;
    (void)state;
    sc_options_init(&o);
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_OK);
    o.frame.crop = 1;
    o.frame.crop_box[1][1] = N;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "along y"));
    assert_non_null(strstr(sw_context_error(ctx), "0:39"));
    o.frame.crop_box[1][1] = 3;
    o.frame.crop_box[1][0] = 4;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_ERR_INVALID);
    o.frame.crop = 0;
    o.frame.nclips = SW_MAX_CLIPS + 1;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_ERR_LIMIT);
    assert_non_null(strstr(sw_context_error(ctx), "at most 6"));
    o.frame.nclips = 2;
    o.frame.clips[0][0] = 1.0;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "plane 2"));
    o.frame.clips[1][2] = NAN;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_ERR_INVALID);
    sw_render_options_init(&kept);
    assert_int_equal(sw_renderer_get_options(r, &kept), SW_OK);
    assert_int_equal(kept.nclips, 0);
    assert_int_equal(kept.crop, 0);
    sw_renderer_destroy(r);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crop_matches_cut_file),
        cmocka_unit_test(test_whole_crop_changes_nothing),
        cmocka_unit_test(test_cuts_match_reference),
        cmocka_unit_test(test_paths_agree_with_cuts),
        cmocka_unit_test(test_cuts_follow_the_orientation),
        cmocka_unit_test(test_cut_face_is_capped),
        cmocka_unit_test(test_plane_moves_without_classification),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, tu_context_setup, tu_context_teardown);
}
