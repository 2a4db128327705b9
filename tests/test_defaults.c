/*
 * test_defaults.c - the default look of a volume (src/defaults.c): on
 * the real volumes this machine has (each skipped when absent), the
 * picture must cover part of the image and show contrast, not a fog or
 * a flat box; label atlases are told from images; a constant volume
 * draws nothing; a volume with NaN voxels draws a finite picture.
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

#include "testutil.h"

#define SIDE 128
/* A pixel is covered above this alpha (of 255). */
#define COVER_ALPHA 13
/* At least this share of the image covered, ... */
#define MIN_COVERAGE 0.05
/* ... and this standard deviation of the covered pixels' luminance (of
   255): a fog or a box face is nearly uniform, structure is not. */
#define MIN_CONTRAST 12.0

#define MRICRON "/usr/share/mricron/templates/"
#define ITK "/usr/share/doc/insighttoolkit5-examples/examples/Data/"

typedef struct picture_stats {
    double coverage, contrast;
} picture_stats;

static picture_stats measure(const uint8_t *rgba)
{
    double sum = 0, sum2 = 0, n = 0;
    picture_stats s;
    size_t i;
    for (i = 0; i < (size_t)SIDE * SIDE; i++) {
        const uint8_t *p = rgba + 4 * i;
        double y;
        if (p[3] <= COVER_ALPHA)
            continue;
        y = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
        sum += y;
        sum2 += y * y;
        n++;
    }
    s.coverage = n / (SIDE * SIDE);
    s.contrast = n > 1 ? sqrt(fmax(0, sum2 / n - (sum / n) * (sum / n))) : 0;
    return s;
}

/* The default picture of a volume, as the CLI draws it. */
static void render_default(sw_context *ctx, const sw_volume *vol, sw_default_info *why,
                           uint8_t *rgba)
{
    sw_transfer *tf = NULL;
    sw_labels *labels = NULL;
    sw_renderer *r = NULL;
    sw_view v;

    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_default(tf, vol, why), SW_OK);
    if (why->kind == SW_DEFAULT_LABELS) {
        assert_int_equal(sw_labels_default(ctx, vol, &labels), SW_OK);
        assert_int_equal(sw_labels_count(labels), why->labels);
        assert_int_equal(sw_renderer_create_labels(ctx, vol, labels, NULL, &r), SW_OK);
    } else {
        assert_int_equal(sw_renderer_create(ctx, vol, tf, NULL, &r), SW_OK);
    }
    sw_view_init(&v);
    assert_int_equal(sw_render(r, &v, SIDE, SIDE, rgba, SIDE * 4), SW_OK);
    sw_renderer_destroy(r);
    sw_labels_destroy(labels);
    sw_transfer_destroy(tf);
}

#define DIPY "/usr/lib/python3/dist-packages/dipy/data/files/"

static const struct real_file {
    const char *path;
    int labels; /* expected to be taken for labels */
} real_files[] = {
    {MRICRON "ch2.nii.gz", 0},
    {MRICRON "ch2better.nii.gz", 0},
    {MRICRON "ch2bet.nii.gz", 0},
    {MRICRON "inia19-t1-brain.nii.gz", 0},
    {"/usr/lib/python3/dist-packages/nibabel/tests/data/anatomical.nii", 0},
    {ITK "KmeansTest_T1UCharRaw.nii.gz", 0},
    {MRICRON "aal.nii.gz", 1},
    {MRICRON "natbrainlab.nii.gz", 1},
    {MRICRON "AICHAmc.nii.gz", 1},
    {MRICRON "HarvardOxford-cort-maxprob-thr0-1mm.nii.gz", 1},
    {MRICRON "JHU-WhiteMatter-labels-1mm.nii.gz", 1},
    {MRICRON "brodmann.nii.gz", 1},
    {MRICRON "jhu189.nii.gz", 1},
    /* int16, 724 labels, one hemisphere's ids from 1000 up */
    {MRICRON "inia19-NeuroMaps.nii.gz", 1},
    {DIPY "small_101D.nii.gz", 0},
    {DIPY "aniso_vox.nii.gz", 0},
};

static void test_real_files(void **state)
{
    uint8_t *rgba = malloc((size_t)SIDE * SIDE * 4);
    sw_context *ctx;
    size_t i, tried = 0;
    (void)state;
    assert_non_null(rgba);
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    for (i = 0; i < sizeof(real_files) / sizeof(real_files[0]); i++) {
        sw_volume *vol = NULL;
        sw_default_info why;
        picture_stats s;
        if (!tu_exists(real_files[i].path))
            continue;
        tried++;
        assert_int_equal(sw_volume_open(ctx, real_files[i].path, NULL, &vol, NULL), SW_OK);
        render_default(ctx, vol, &why, rgba);
        s = measure(rgba);
        printf("  %-70s %s coverage %.3f contrast %.1f\n", real_files[i].path,
               why.kind == SW_DEFAULT_LABELS ? "labels" : "ramp  ", s.coverage, s.contrast);
        assert_int_equal(why.kind == SW_DEFAULT_LABELS, real_files[i].labels);
        assert_true(s.coverage >= MIN_COVERAGE);
        assert_true(s.contrast >= MIN_CONTRAST);
        sw_volume_destroy(vol);
    }
    if (tried == 0)
        printf("  no real volumes on this machine: skipped\n");
    sw_context_destroy(ctx);
    free(rgba);
}

/* The AAL atlas: 116 labels, each in the default table with its own
   colour; the background left out. */
static void test_aal_labels(void **state)
{
    const char *aal = MRICRON "aal.nii.gz";
    sw_context *ctx;
    sw_volume *vol = NULL;
    sw_labels *labels = NULL;
    sw_default_info why;
    size_t i, j;
    (void)state;
    if (!tu_exists(aal)) {
        skip();
        return;
    }
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    assert_int_equal(sw_volume_open(ctx, aal, NULL, &vol, NULL), SW_OK);
    assert_int_equal(sw_default_analyze(vol, &why), SW_OK);
    assert_int_equal(why.kind, SW_DEFAULT_LABELS);
    assert_int_equal(why.labels, 116);
    assert_int_equal(sw_labels_default(ctx, vol, &labels), SW_OK);
    assert_int_equal(sw_labels_count(labels), 116);
    assert_null(sw_labels_find(labels, 0));
    for (i = 0; i < 116; i++) {
        const sw_label *a = sw_labels_at(labels, i);
        assert_true(a->rgba[3] > 0);
        for (j = 0; j < i; j++) {
            const sw_label *b = sw_labels_at(labels, j);
            assert_true(memcmp(a->rgba, b->rgba, 3) != 0);
        }
    }
    sw_labels_destroy(labels);
    sw_volume_destroy(vol);
    sw_context_destroy(ctx);
}

/* An image of whole numbers that changes from voxel to voxel is not
   labels, however few its values. */
static void test_noise_is_not_labels(void **state)
{
    const uint32_t n = 32;
    uint8_t *s = malloc((size_t)n * n * n);
    sw_context *ctx;
    sw_volume *vol;
    sw_volume_desc d;
    sw_default_info why;
    size_t i;
    uint32_t seed = 12345;
    (void)state;
    assert_non_null(s);
    for (i = 0; i < (size_t)n * n * n; i++) {
        seed = seed * 1664525u + 1013904223u;
        /* half the volume 0, the rest noise on 1..40 */
        s[i] = i < (size_t)n * n * n / 2 ? 0 : (uint8_t)(1 + (seed >> 24) % 40);
    }
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = d.dims[2] = n;
    assert_int_equal(sw_volume_create(ctx, &d, s, &vol), SW_OK);
    assert_int_equal(sw_default_analyze(vol, &why), SW_OK);
    assert_int_equal(why.kind, SW_DEFAULT_RAMP);
    assert_true(why.lo < why.hi);
    sw_volume_destroy(vol);
    sw_context_destroy(ctx);
    free(s);
}

/* All zeros: no opacity anywhere, an empty picture (not a cube). */
static void test_constant_is_empty(void **state)
{
    const uint32_t n = 64;
    uint8_t *s = calloc((size_t)n * n * n, 1), *rgba = malloc((size_t)SIDE * SIDE * 4);
    sw_context *ctx;
    sw_volume *vol;
    sw_volume_desc d;
    sw_default_info why;
    size_t i, opacity, color, gradient;
    sw_transfer *tf;
    (void)state;
    assert_non_null(s);
    assert_non_null(rgba);
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = d.dims[2] = n;
    assert_int_equal(sw_volume_create(ctx, &d, s, &vol), SW_OK);
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_default(tf, vol, &why), SW_OK);
    assert_int_equal(why.kind, SW_DEFAULT_EMPTY);
    sw_transfer_counts(tf, &opacity, &color, &gradient);
    assert_int_equal(opacity, 0);
    sw_transfer_destroy(tf);
    render_default(ctx, vol, &why, rgba);
    for (i = 0; i < (size_t)SIDE * SIDE; i++)
        assert_int_equal(rgba[4 * i + 3], 0);
    sw_volume_destroy(vol);
    sw_context_destroy(ctx);
    free(s);
    free(rgba);
}

/* A float32 NIfTI of a ball in NaN: it opens, info's count is right, the
   default draws the ball and every float of the picture is finite. */
static void test_nan_volume(void **state)
{
    const uint32_t n = 24;
    const size_t voxels = (size_t)n * n * n;
    const char *dir = *state;
    uint8_t *file = calloc(352 + voxels * 4, 1);
    float *frame = malloc((size_t)SIDE * SIDE * 4 * sizeof(float));
    uint8_t *rgba = malloc((size_t)SIDE * SIDE * 4);
    int16_t i16;
    float f32;
    int32_t i32 = 348;
    sw_context *ctx;
    sw_volume *vol;
    sw_default_info why;
    sw_transfer *tf;
    sw_renderer *r;
    sw_view v;
    uint64_t nan_count = 0;
    size_t i;
    (void)state;
    assert_non_null(file);
    assert_non_null(frame);
    assert_non_null(rgba);
    memcpy(file, &i32, 4); /* sizeof_hdr */
    for (i = 0; i < 4; i++) {
        i16 = (int16_t)(i == 0 ? 3 : n);
        memcpy(file + 40 + 2 * i, &i16, 2); /* dim[0..3] */
    }
    i16 = 16; /* DT_FLOAT32 */
    memcpy(file + 70, &i16, 2);
    i16 = 32;
    memcpy(file + 72, &i16, 2); /* bitpix */
    for (i = 1; i < 4; i++) {
        f32 = 1;
        memcpy(file + 76 + 4 * i, &f32, 4); /* pixdim */
    }
    f32 = 352;
    memcpy(file + 108, &f32, 4); /* vox_offset */
    memcpy(file + 344, "n+1", 4);
    for (i = 0; i < voxels; i++) {
        double x = (double)(i % n) - 11.5, y = (double)(i / n % n) - 11.5,
               z = (double)(i / n / n) - 11.5;
        float val = x * x + y * y + z * z < 64 ? 100.0f : 10.0f;
        if (x * x + y * y + z * z > 110) {
            val = i % 7 == 0 ? INFINITY : NAN;
            nan_count++;
        }
        memcpy(file + 352 + 4 * i, &val, 4);
    }
    assert_int_equal(tu_write_file(tu_path(dir, "nan.nii"), file, 352 + voxels * 4), 0);
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "nan.nii"), NULL, &vol, NULL), SW_OK);
    assert_int_equal(sw_volume_nonfinite(vol), nan_count);
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_default(tf, vol, &why), SW_OK);
    assert_int_equal(why.nonfinite, nan_count);
    assert_int_equal(why.kind, SW_DEFAULT_RAMP);
    assert_true(why.lo >= 10 && why.hi <= 100);
    assert_int_equal(sw_renderer_create(ctx, vol, tf, NULL, &r), SW_OK);
    sw_view_init(&v);
    v.azimuth = 30;
    assert_int_equal(sw_render_float(r, &v, SIDE, SIDE, frame, SIDE * 4), SW_OK);
    for (i = 0; i < (size_t)SIDE * SIDE * 4; i++)
        assert_true(isfinite(frame[i]));
    assert_int_equal(sw_render(r, &v, SIDE, SIDE, rgba, SIDE * 4), SW_OK);
    assert_true(measure(rgba).coverage >= MIN_COVERAGE);
    sw_renderer_destroy(r);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
    sw_context_destroy(ctx);
    free(file);
    free(frame);
    free(rgba);
}

static int setup(void **state)
{
    *state = (void *)tu_tmpdir();
    return *state == NULL;
}

static int teardown(void **state)
{
    tu_rmtree(*state);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_real_files),
        cmocka_unit_test(test_aal_labels),
        cmocka_unit_test(test_noise_is_not_labels),
        cmocka_unit_test(test_constant_is_empty),
        cmocka_unit_test_setup_teardown(test_nan_volume, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
