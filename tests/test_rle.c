/*
 * test_rle.c - the run-length encodings against the classified voxels they
 * encode, along every axis.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdlib.h>
#include <string.h>

#include "classify.h"
#include "rle.h"

static sw_context *ctx;

static int setup(void **state)
{
    (void)state;
    return sw_context_create(NULL, &ctx) == SW_OK ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    sw_context_destroy(ctx);
    return 0;
}

/* A volume with runs of every kind: empty scanlines, runs that touch both
   ends, single voxels, and fully opaque rows. */
static sw_volume *make_volume(uint32_t nx, uint32_t ny, uint32_t nz)
{
    sw_volume_desc d;
    sw_volume *vol;
    uint8_t *data = malloc((size_t)nx * ny * nz);
    uint32_t x, y, z;
    size_t i = 0;
    srand(1234);
    for (z = 0; z < nz; z++)
        for (y = 0; y < ny; y++)
            for (x = 0; x < nx; x++, i++) {
                uint8_t v;
                if (y == 1)
                    v = 0;                   /* an empty scanline along x */
                else if (y == 2)
                    v = 255;                 /* a full one */
                else if (rand() % 4 == 0)
                    v = (uint8_t)(rand() % 256);
                else
                    v = 0;
                data[i] = v;
            }
    sw_volume_desc_init(&d);
    d.dims[0] = nx;
    d.dims[1] = ny;
    d.dims[2] = nz;
    assert_int_equal(sw_volume_create(ctx, &d, data, &vol), SW_OK);
    free(data);
    return vol;
}

static void check_axis(const classified *c, const rle_volume *r, unsigned axis)
{
    unsigned ai, aj, ak;
    voxel_record *line = calloc(r->ni, sizeof(*line));
    uint64_t stored = 0;
    uint32_t i, j, k;

    rle_axes(axis, &ai, &aj, &ak);
    assert_int_equal(r->ni, c->dims[ai]);
    assert_int_equal(r->nj, c->dims[aj]);
    assert_int_equal(r->nk, c->dims[ak]);
    for (k = 0; k < r->nk; k++)
        for (j = 0; j < r->nj; j++) {
            const uint16_t *runs;
            const voxel_record *vox;
            uint32_t nruns, q, sum = 0;
            rle_scanline(r, j, k, &runs, &nruns, &vox);
            for (q = 0; q < nruns; q++) {
                sum += runs[q];
                if (q > 0)
                    assert_true(runs[q] > 0); /* only the first run may be empty */
            }
            /* pairs of transparent and visible runs; the trailing
               transparent run is implied */
            assert_true(nruns % 2 == 0);
            assert_true(sum <= r->ni);
            rle_decode_scanline(r, j, k, line);
            for (i = 0; i < r->ni; i++) {
                uint32_t p[3];
                voxel_record want;
                p[ai] = i;
                p[aj] = j;
                p[ak] = k;
                if (classify_voxel(c, p[0], p[1], p[2], &want)) {
                    assert_true(want.step >= 1);
                    assert_memory_equal(&line[i], &want, sizeof(want));
                    stored++;
                } else {
                    assert_int_equal(line[i].step, 0);
                }
            }
        }
    assert_int_equal(stored, r->nvoxels);
    assert_int_equal(stored, c->nontransparent);
    free(line);
}

static void test_round_trip_every_axis(void **state)
{
    sw_volume *vol = make_volume(23, 17, 11);
    sw_transfer *tf;
    sw_render_options o;
    classified c;
    unsigned axis;
    (void)state;

    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 30, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 200, 1.0), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 0, 1, 0, 0), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 255, 0, 0, 1), SW_OK);
    sw_render_options_init(&o);
    o.min_opacity = 0.05;
    assert_int_equal(classify_build(ctx, vol, tf, &o, &c, NULL), SW_OK);
    assert_true(c.nontransparent > 0);
    for (axis = 0; axis < 3; axis++) {
        rle_volume r;
        assert_int_equal(rle_encode(ctx, &c, axis, &r), SW_OK);
        check_axis(&c, &r, axis);
        rle_free(ctx, &r);
    }
    classify_free(ctx, &c);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

static void assert_same_encoding(const rle_volume *a, const rle_volume *b)
{
    size_t nscan = (size_t)a->nj * a->nk, s;
    assert_int_equal(a->ni, b->ni);
    assert_int_equal(a->nj, b->nj);
    assert_int_equal(a->nk, b->nk);
    assert_int_equal(a->nruns, b->nruns);
    assert_int_equal(a->nvoxels, b->nvoxels);
    assert_memory_equal(a->run_start, b->run_start, (nscan + 1) * sizeof(uint64_t));
    assert_memory_equal(a->voxel_start, b->voxel_start, (nscan + 1) * sizeof(uint64_t));
    assert_memory_equal(a->extent, b->extent, nscan * 2 * sizeof(uint16_t));
    if (a->nruns)
        assert_memory_equal(a->runs, b->runs, a->nruns * sizeof(uint16_t));
    for (s = 0; s < a->nvoxels; s++)
        assert_memory_equal(&a->voxels[s], &b->voxels[s], sizeof(voxel_record));
}

static void test_fast_encoder_equals_reference(void **state)
{
    /* odd sizes, one above a word of bits, so rows end mid-word */
    static const uint32_t sizes[][3] = {{23, 17, 11}, {65, 9, 14}, {1, 5, 7}, {70, 1, 3}};
    unsigned t, axis, threads;
    (void)state;
    for (t = 0; t < 4; t++) {
        sw_volume *vol = make_volume(sizes[t][0], sizes[t][1], sizes[t][2]);
        sw_transfer *tf;
        sw_render_options o;
        classified c;
        assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
        assert_int_equal(sw_transfer_add_opacity(tf, 30, 0.0), SW_OK);
        assert_int_equal(sw_transfer_add_opacity(tf, 200, 1.0), SW_OK);
        assert_int_equal(sw_transfer_add_gradient(tf, 0, 0.5), SW_OK);
        assert_int_equal(sw_transfer_add_gradient(tf, 40, 1.0), SW_OK);
        sw_render_options_init(&o);
        o.min_opacity = 0.05;
        assert_int_equal(classify_build(ctx, vol, tf, &o, &c, NULL), SW_OK);
        for (threads = 1; threads <= 3; threads += 2) {
            rle_volume fast[3];
            assert_int_equal(rle_encode_all(ctx, &c, fast, NULL, threads), SW_OK);
            for (axis = 0; axis < 3; axis++) {
                rle_volume slow;
                assert_int_equal(rle_encode(ctx, &c, axis, &slow), SW_OK);
                assert_same_encoding(&slow, &fast[axis]);
                rle_free(ctx, &slow);
                rle_free(ctx, &fast[axis]);
            }
        }
        classify_free(ctx, &c);
        sw_transfer_destroy(tf);
        sw_volume_destroy(vol);
    }
}

static void test_min_opacity_is_the_threshold(void **state)
{
    /* voxels at or below --min-opacity are transparent and not stored */
    uint8_t data[4] = {10, 20, 30, 40};
    sw_volume_desc d;
    sw_volume *vol;
    sw_transfer *tf;
    sw_render_options o;
    classified c;
    rle_volume r;
    (void)state;

    sw_volume_desc_init(&d);
    d.dims[0] = 4;
    d.dims[1] = d.dims[2] = 1;
    assert_int_equal(sw_volume_create(ctx, &d, data, &vol), SW_OK);
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 0, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 40, 0.4), SW_OK);
    sw_render_options_init(&o);
    o.min_opacity = 0.2; /* value 20 has opacity exactly 0.2 */
    assert_int_equal(classify_build(ctx, vol, tf, &o, &c, NULL), SW_OK);
    assert_int_equal(c.nontransparent, 2);
    assert_int_equal(rle_encode(ctx, &c, 2, &r), SW_OK);
    assert_int_equal(r.nruns, 2);
    assert_int_equal(r.runs[0], 2); /* values 10, 20: at or below 0.2 */
    assert_int_equal(r.runs[1], 2); /* values 30, 40 */
    rle_free(ctx, &r);
    classify_free(ctx, &c);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip_every_axis),
        cmocka_unit_test(test_fast_encoder_equals_reference),
        cmocka_unit_test(test_min_opacity_is_the_threshold),
    };
    return cmocka_run_group_tests_name("rle", tests, setup, teardown);
}
