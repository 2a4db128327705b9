/*
 * test_rle.c - the run-length encodings against the classified voxels they
 * encode, along every axis.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "classify.h"
#include "rle.h"
#include "testctx.h"
#include "testutil.h"
#include "shade.h"

/* A volume with runs of every kind: empty scanlines, runs that touch both
   ends, single voxels, and fully opaque rows. */
static sw_volume *make_volume_of(uint32_t nx, uint32_t ny, uint32_t nz, sw_scalar_type type)
{
    sw_volume_desc d;
    sw_volume *vol;
    uint8_t *data = malloc((size_t)nx * ny * nz);
    uint16_t *wide = NULL;
    float *real = NULL;
    uint32_t x, y, z;
    size_t i = 0;
    srand(1234);
    for (z = 0; z < nz; z++)
        for (y = 0; y < ny; y++)
            for (x = 0; x < nx; x++, i++) {
                uint8_t v;
                if (y == 1)
                    v = 0; /* an empty scanline along x */
                else if (y == 2)
                    v = 255; /* a full one */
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
    if (type == SW_UINT16) {
        /* the same values, 16-bit: 65536 classes, read in place */
        wide = malloc((size_t)nx * ny * nz * sizeof(uint16_t));
        for (i = 0; i < (size_t)nx * ny * nz; i++)
            wide[i] = data[i];
        d.type = SW_UINT16;
    } else if (type == SW_INT8) {
        /* the same values less 128, in place: the signed lanes' paths */
        for (i = 0; i < (size_t)nx * ny * nz; i++)
            data[i] = (uint8_t)(int8_t)(data[i] - 128);
        d.type = SW_INT8;
    } else if (type == SW_FLOAT32) {
        /* as float: classes over the range, slices converted to float */
        real = malloc((size_t)nx * ny * nz * sizeof(float));
        for (i = 0; i < (size_t)nx * ny * nz; i++)
            real[i] = data[i];
        d.type = SW_FLOAT32;
    }
    assert_int_equal(sw_volume_create(ctx, &d,
                                      wide   ? (void *)wide
                                      : real ? (void *)real
                                             : (void *)data,
                                      &vol),
                     SW_OK);
    free(data);
    free(wide);
    free(real);
    return vol;
}

static sw_volume *make_volume(uint32_t nx, uint32_t ny, uint32_t nz)
{
    return make_volume_of(nx, ny, nz, SW_UINT8);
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
            uint64_t vox;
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
                    assert_true(want.code >= 1);
                    assert_memory_equal(&line[i], &want, sizeof(want));
                    stored++;
                } else {
                    assert_int_equal(line[i].code, 0);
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
    sw_renderer_options o;
    classified c;
    unsigned axis;
    (void)state;

    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 30, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 200, 1.0), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 0, 1, 0, 0), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 255, 0, 0, 1), SW_OK);
    sw_renderer_options_init(&o);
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
    size_t nscan = (size_t)a->nj * a->nk;
    assert_int_equal(a->ni, b->ni);
    assert_int_equal(a->nj, b->nj);
    assert_int_equal(a->nk, b->nk);
    assert_int_equal(a->nruns, b->nruns);
    assert_int_equal(a->nvoxels, b->nvoxels);
    assert_memory_equal(a->run_start, b->run_start, (nscan + 1) * sizeof(uint32_t));
    assert_memory_equal(a->voxel_start, b->voxel_start, (nscan + 1) * sizeof(uint32_t));
    assert_memory_equal(a->extent, b->extent, nscan * 2 * sizeof(uint16_t));
    assert_memory_equal(a->slice_rows, b->slice_rows, (size_t)a->nk * 2 * sizeof(uint32_t));
    {
        /* each slice's rows: the first and last scanlines with voxels */
        uint32_t k, j;
        for (k = 0; k < a->nk; k++) {
            const uint32_t lo = a->slice_rows[2 * k], hi = a->slice_rows[2 * k + 1];
            assert_true(lo <= hi && hi <= a->nj);
            for (j = 0; j < a->nj; j++) {
                const uint16_t *e = a->extent + 2 * ((size_t)k * a->nj + j);
                if (j < lo || j >= hi)
                    assert_true(e[0] >= e[1]);
                else if (j == lo || j == hi - 1)
                    assert_true(e[0] < e[1]);
            }
        }
    }
    if (a->nruns)
        assert_memory_equal(a->runs, b->runs, a->nruns * sizeof(uint16_t));
    assert_int_equal(a->format, b->format);
    if (a->nvoxels)
        assert_memory_equal(a->voxels, b->voxels, a->nvoxels * voxel_bytes(a->format));
}

/* The three encodings of the streaming pass on `threads` threads against
   the voxel-by-voxel reference encoder's: all at once, and one by one as
   a renderer encoding on demand makes them (z alone, then x and y, in an
   order that depends on threads). */
static void assert_encodings_match_reference(classified *c, unsigned threads)
{
    rle_volume fast[3], lazy[3];
    const unsigned first = threads % 2 ? 0 : 1;
    unsigned axis;
    assert_int_equal(rle_encode_all(ctx, c, fast, NULL, threads), SW_OK);
    memset(lazy, 0, sizeof(lazy));
    assert_int_equal(rle_encode_axes(ctx, c, lazy, 4u, NULL, threads), SW_OK);
    assert_null(lazy[0].voxels);
    assert_null(lazy[1].voxels);
    assert_int_equal(rle_encode_axes(ctx, c, lazy, 1u << first, NULL, threads), SW_OK);
    assert_null(lazy[1 - first].voxels);
    assert_int_equal(rle_encode_axes(ctx, c, lazy, 1u << (1 - first), NULL, threads), SW_OK);
    /* all held: nothing more to make */
    assert_int_equal(rle_encode_axes(ctx, c, lazy, 7u, NULL, threads), SW_OK);
    for (axis = 0; axis < 3; axis++) {
        rle_volume slow;
        assert_int_equal(rle_encode(ctx, c, axis, &slow), SW_OK);
        assert_same_encoding(&slow, &fast[axis]);
        assert_same_encoding(&slow, &lazy[axis]);
        rle_free(ctx, &slow);
        rle_free(ctx, &fast[axis]);
        rle_free(ctx, &lazy[axis]);
    }
}

static void test_fast_encoder_equals_reference(void **state)
{
    /* odd sizes, one above a word of bits, so rows end mid-word */
    static const uint32_t sizes[][3] = {{23, 17, 11}, {65, 9, 14}, {1, 5, 7}, {70, 1, 3}};
    unsigned t, threads, normals;
    (void)state;
    for (t = 0; t < 8; t++) {
        /* every record format: one colour (narrow) for 0, 1, 5 and 7, a
           colour ramp over 8-bit classes (packed) for 2 and 3, over 16-bit
           ones (wide) for 4 and over a float volume's for 6; 16-bit data
           read in place for 4 and 5, float converted for 6 and 7 */
        static const voxel_format want[8] = {VOXEL_NARROW, VOXEL_NARROW, VOXEL_PACKED,
                                             VOXEL_PACKED, VOXEL_WIDE,   VOXEL_NARROW,
                                             VOXEL_WIDE,   VOXEL_NARROW};
        sw_volume *vol = t < 4   ? make_volume(sizes[t][0], sizes[t][1], sizes[t][2])
                         : t < 6 ? make_volume_of(23, 17, 11, SW_UINT16)
                                 : make_volume_of(23, 17, 11, SW_FLOAT32);
        sw_transfer *tf;
        sw_renderer_options o;
        classified c;
        assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
        assert_int_equal(sw_transfer_add_opacity(tf, 30, 0.0), SW_OK);
        assert_int_equal(sw_transfer_add_opacity(tf, 200, 1.0), SW_OK);
        assert_int_equal(sw_transfer_add_gradient(tf, 0, 0.5), SW_OK);
        assert_int_equal(sw_transfer_add_gradient(tf, 40, 1.0), SW_OK);
        if (want[t] != VOXEL_NARROW) {
            assert_int_equal(sw_transfer_add_color(tf, 0, 1, 0, 0), SW_OK);
            assert_int_equal(sw_transfer_add_color(tf, t == 4 ? 65535 : 255, 0, 0, 1), SW_OK);
            if (t == 6) /* a colour step too fine for 256 palette rows */
                assert_int_equal(sw_transfer_add_color(tf, 40, 1, 1, 1), SW_OK);
        }
        sw_renderer_options_init(&o);
        o.min_opacity = 0.05;
        /* the classification's and encoder's loops for both instruction
           sets (cpu.h), alternately */
        o.isa = t % 2 ? SW_ISA_BASELINE : SW_ISA_AUTO;
        for (normals = 0; normals < 2; normals++) {
            /* sharp normals remade after the pass, and by the slow path */
            o.normals = normals ? SW_NORMALS_SHARP : SW_NORMALS_CENTRAL;
            assert_int_equal(classify_build(ctx, vol, tf, &o, &c, NULL), SW_OK);
            assert_int_equal(c.format, want[t]);
            for (threads = 1; threads <= 3; threads += 2)
                assert_encodings_match_reference(&c, threads);
            classify_free(ctx, &c);
        }
        sw_transfer_destroy(tf);
        sw_volume_destroy(vol);
    }
}

static void test_plain_rows_equal_reference(void **state)
{
    /* Without a gradient ramp (the default look) an integer row's interior
       is classified in batches of visible voxels (classify_rest_plain):
       8- and 16-bit data, rows of more than a batch's 64 visible voxels
       (a quarter of 600 voxels are not 0), both instruction sets, central
       and sharp normals, a colour ramp (packed and wide records) or one
       colour, one and three threads, against the slow path's encoding */
    static const uint32_t sizes[][3] = {{600, 5, 4}, {23, 17, 11}, {3, 4, 5}};
    unsigned k, t, isa, normals, threads, colours;
    (void)state;
    for (k = 0; k < 3; k++)
        for (t = 0; t < 2; t++)
            for (colours = 0; colours < 2; colours++) {
                const sw_scalar_type type = t ? SW_UINT16 : SW_UINT8;
                sw_volume *vol = make_volume_of(sizes[k][0], sizes[k][1], sizes[k][2], type);
                sw_transfer *tf;
                sw_renderer_options o;
                classified c;
                assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
                assert_int_equal(sw_transfer_add_opacity(tf, 30, 0.0), SW_OK);
                assert_int_equal(sw_transfer_add_opacity(tf, 200, 0.8), SW_OK);
                if (colours) {
                    assert_int_equal(sw_transfer_add_color(tf, 0, 1, 0, 0), SW_OK);
                    assert_int_equal(sw_transfer_add_color(tf, 255, 0, 0, 1), SW_OK);
                }
                sw_renderer_options_init(&o);
                o.min_opacity = 0.05;
                for (isa = 0; isa < 2; isa++)
                    for (normals = 0; normals < 2; normals++) {
                        o.isa = isa ? SW_ISA_AUTO : SW_ISA_BASELINE;
                        o.normals = normals ? SW_NORMALS_SHARP : SW_NORMALS_CENTRAL;
                        assert_int_equal(classify_build(ctx, vol, tf, &o, &c, NULL), SW_OK);
                        assert_true(c.nontransparent > 0);
                        for (threads = 1; threads <= 3; threads += 2)
                            assert_encodings_match_reference(&c, threads);
                        classify_free(ctx, &c);
                    }
                sw_transfer_destroy(tf);
                sw_volume_destroy(vol);
            }
}

static void test_counts_past_a_byte(void **state)
{
    /* The x86-64-v3 counts add a column's bits in bytes, into totals
       every 255 rows (the x encoding: rows y of a slice; the y encoding:
       slices z of a row) and 256 columns at a time (y): columns set in
       hundreds of rows, a row wider than 256, and both instruction sets */
    static const uint32_t sizes[][3] = {{300, 600, 2}, {40, 3, 600}, {290, 2, 300}};
    size_t k;
    unsigned isa, threads;
    (void)state;
    for (k = 0; k < sizeof(sizes) / sizeof(sizes[0]); k++)
        for (isa = 0; isa < 2; isa++) {
            const uint32_t nx = sizes[k][0], ny = sizes[k][1], nz = sizes[k][2];
            uint8_t *data = malloc((size_t)nx * ny * nz);
            sw_volume_desc d;
            sw_volume *vol;
            sw_transfer *tf;
            sw_renderer_options o;
            classified c;
            uint32_t x, y, z;
            size_t i = 0;
            /* runs of six with a gap, shifted a voxel each row and slice */
            for (z = 0; z < nz; z++)
                for (y = 0; y < ny; y++)
                    for (x = 0; x < nx; x++)
                        data[i++] = (x + y + z) % 7 != 0 ? 255 : 0;
            sw_volume_desc_init(&d);
            d.dims[0] = nx;
            d.dims[1] = ny;
            d.dims[2] = nz;
            assert_int_equal(sw_volume_create(ctx, &d, data, &vol), SW_OK);
            free(data);
            assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
            assert_int_equal(sw_transfer_add_opacity(tf, 30, 0.0), SW_OK);
            assert_int_equal(sw_transfer_add_opacity(tf, 200, 1.0), SW_OK);
            sw_renderer_options_init(&o);
            o.min_opacity = 0.05;
            o.isa = isa ? SW_ISA_AUTO : SW_ISA_BASELINE;
            assert_int_equal(classify_build(ctx, vol, tf, &o, &c, NULL), SW_OK);
            for (threads = 1; threads <= 3; threads += 2)
                assert_encodings_match_reference(&c, threads);
            classify_free(ctx, &c);
            sw_transfer_destroy(tf);
            sw_volume_destroy(vol);
        }
}

static void test_gradient_ramp_table(void **state)
{
    /* The streaming pass reads the gradient ramp from a table by squared
       magnitude (8- and 16-bit data) and skips it where the ramp has gone
       flat (every type); the reference encoder evaluates it voxel by
       voxel. Ramps: flat after a rise within the table; rising beyond
       the table's reach (magnitude 150: 90000 squares, past its 8192); a
       constant; leading zeros and a step (two points at one magnitude).
       The opacity is flat from 200 on, at 1 or (odd ramps) 0.6: where the
       8-bit table reaches the ramp's flat end, those classes take their
       codes from the plateau table (classify_plateau). */
    static const struct {
        unsigned count;
        double x[5], y[5];
        int tabled_to_flat; /* the 8-bit table reaches the flat end */
    } ramps[] = {
        {4, {0, 3, 7.3, 20}, {0, 0, 0.4, 1}, 1},
        {3, {0, 50, 150}, {0.2, 0.3, 1}, 0},
        {1, {10}, {0.5}, 1},
        {5, {0, 2, 9, 9, 30}, {0, 0, 0.3, 0.7, 0.9}, 1},
    };
    static const sw_scalar_type types[] = {SW_UINT8, SW_INT8, SW_UINT16, SW_FLOAT32};
    unsigned r, t;
    (void)state;
    for (r = 0; r < sizeof(ramps) / sizeof(ramps[0]); r++)
        for (t = 0; t < 8; t++) {
            /* rows of 77: a full block of 64 voxels and a partial one, each
               in groups of 8 and a tail (classify_rest8); t >= 4: for
               pre-integration, whose near bits (words of 64 from x = 0)
               the blocks read across a word's edge */
            sw_volume *vol = make_volume_of(77, 13, 9, types[t % 4]);
            const double least = types[t % 4] == SW_INT8 ? -128.0 : 0.0;
            sw_transfer *tf;
            sw_renderer_options o;
            classified c;
            unsigned i;
            assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
            assert_int_equal(sw_transfer_add_opacity(tf, 30 + least, 0.0), SW_OK);
            assert_int_equal(sw_transfer_add_opacity(tf, 200 + least, r % 2 ? 0.6 : 1.0),
                             SW_OK);
            for (i = 0; i < ramps[r].count; i++)
                assert_int_equal(sw_transfer_add_gradient(tf, ramps[r].x[i], ramps[r].y[i]),
                                 SW_OK);
            sw_renderer_options_init(&o);
            o.min_opacity = 0.02;
            if (t >= 4)
                o.composite = SW_COMPOSITE_PREINTEGRATED;
            assert_int_equal(classify_build(ctx, vol, tf, &o, &c, NULL), SW_OK);
            assert_int_equal(c.pass.by_range, t >= 4);
            /* the fast ways are taken: a table for integers, a flat end */
            if (types[t % 4] == SW_FLOAT32) {
                assert_true(c.pass.ramp_entries == 0.0);
            } else {
                assert_true(c.pass.ramp_entries > 0.0);
                assert_int_equal(c.pass.ramp_entries >= 4.0 * c.pass.ramp_flat_sq,
                                 ramps[r].tabled_to_flat);
            }
            assert_true(c.pass.ramp_flat == ramps[r].y[ramps[r].count - 1]);
            assert_int_equal(c.pass.plateau_code != NULL,
                             types[t % 4] == SW_UINT8 || types[t % 4] == SW_INT8
                                 ? ramps[r].tabled_to_flat && t < 4
                                 : 0);
            assert_true(c.nontransparent > 0);
            assert_encodings_match_reference(&c, 1);
            classify_free(ctx, &c);
            sw_transfer_destroy(tf);
            sw_volume_destroy(vol);
        }
}

static void test_clear_runs_skipped_exactly(void **state)
{
    /* 8- and 16-bit integers, opacity a step at class K (value K + the
       type's least): the streaming pass skips runs of clear samples a word
       at a time (classify_row), which must keep every candidate; the
       reference encoder classifies voxel by voxel. Mostly clear samples
       (any class below K) with candidates (any class from K, a lane's top
       bit and more included) at every alignment of a row of 77 */
    static const struct {
        sw_scalar_type type;
        double least;
        uint32_t classes, thresholds[7];
    } cases[] = {
        {SW_UINT8, 0, 256, {1, 9, 37, 100, 128, 129, 250}},
        {SW_INT8, -128, 256, {1, 9, 37, 100, 128, 129, 250}},
        {SW_UINT16, 0, 65536, {1, 37, 300, 20000, 32768, 32769, 60000}},
        {SW_INT16, -32768, 65536, {1, 37, 300, 20000, 32768, 32769, 60000}},
    };
    const uint32_t nx = 77, ny = 6, nz = 5;
    const size_t n = (size_t)nx * ny * nz;
    uint8_t *data = malloc(n * 2);
    unsigned k, t;
    (void)state;
    assert_non_null(data);
    for (t = 0; t < sizeof(cases) / sizeof(cases[0]); t++)
        for (k = 0; k < 7; k++) {
            const uint32_t K = cases[t].thresholds[k], N = cases[t].classes;
            const size_t bytes = sw_scalar_size(cases[t].type);
            sw_volume_desc d;
            sw_volume *vol;
            sw_transfer *tf;
            sw_renderer_options o;
            classified c;
            size_t i;
            srand(77 + 7 * t + k);
            for (i = 0; i < n; i++) {
                uint32_t cls =
                    rand() % 100 < 85 ? (uint32_t)rand() % K : K + (uint32_t)rand() % (N - K);
                tu_put_sample(data + i * bytes, cases[t].type, SW_LITTLE_ENDIAN,
                              cls + cases[t].least);
            }
            sw_volume_desc_init(&d);
            d.dims[0] = nx;
            d.dims[1] = ny;
            d.dims[2] = nz;
            d.type = cases[t].type;
            assert_int_equal(sw_volume_create(ctx, &d, data, &vol), SW_OK);
            assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
            assert_int_equal(sw_transfer_add_opacity(tf, K + cases[t].least - 0.5, 0.0), SW_OK);
            assert_int_equal(sw_transfer_add_opacity(tf, K + cases[t].least - 0.5, 0.5), SW_OK);
            sw_renderer_options_init(&o);
            assert_int_equal(classify_build(ctx, vol, tf, &o, &c, NULL), SW_OK);
            assert_int_equal(c.pass.clear_below, K < N / 2 ? K : N / 2);
            assert_encodings_match_reference(&c, 1);
            classify_free(ctx, &c);
            sw_transfer_destroy(tf);
            sw_volume_destroy(vol);
        }
    free(data);
}

static void test_min_opacity_is_the_threshold(void **state)
{
    /* voxels at or below --min-opacity are transparent and not stored */
    uint8_t data[4] = {10, 20, 30, 40};
    sw_volume_desc d;
    sw_volume *vol;
    sw_transfer *tf;
    sw_renderer_options o;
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
    sw_renderer_options_init(&o);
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

/* Step codes: every step 1 .. L takes a code whose step is the nearest
   one, exact below VOXEL_EXACT_CODES and within the stated relative error
   above; codes never decrease with the step. */
static void check_codes(const classified *c)
{
    const uint32_t L = c->ruler.length;
    const double ratio = L < VOXEL_CODES ? 1.0
                                         : pow((double)L / VOXEL_EXACT_CODES,
                                               1.0 / (VOXEL_CODES - 1 - VOXEL_EXACT_CODES));
    double worst = 0.0;
    uint32_t s, k;
    assert_int_equal(c->code_step[VOXEL_CODES - 1], L);
    for (k = 1; k < VOXEL_CODES; k++)
        assert_true(c->code_step[k] >= c->code_step[k - 1]);
    for (s = 1; s <= L; s++) {
        uint16_t code = c->pass.step_code[s];
        double got = c->code_step[code], err = fabs(got - s) / s;
        assert_true(code >= 1 && code < VOXEL_CODES);
        assert_true(code == 0 || c->pass.step_code[s - 1] <= code);
        if (s < VOXEL_EXACT_CODES || L < VOXEL_CODES)
            assert_int_equal(got, s);
        /* no other code is nearer */
        if (code > 0)
            assert_true(fabs((double)c->code_step[code - 1] - s) >= fabs(got - s));
        if ((unsigned)code + 1 < VOXEL_CODES)
            assert_true(fabs((double)c->code_step[code + 1] - s) >= fabs(got - s));
        if (err > worst)
            worst = err;
    }
    /* half a ratio, and the rounding of the code's step to an integer */
    assert_true(worst <= (ratio - 1.0) / 2.0 + 0.5 / VOXEL_EXACT_CODES + 1e-12);
    assert_float_equal(c->code_ticks[VOXEL_CODES - 1], (float)L * (1u << RULER_FRAC_BITS), 0.0);
}

static void test_step_codes(void **state)
{
    /* opacities from 0.001 (a long ruler) to 0.2 (a short one) */
    static const double lows[] = {0.001, 0.01, 0.2};
    unsigned t, geometric = 0;
    (void)state;
    for (t = 0; t < 3; t++) {
        sw_volume *vol = make_volume(9, 9, 9);
        sw_transfer *tf;
        sw_renderer_options o;
        classified c;
        assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
        assert_int_equal(sw_transfer_add_opacity(tf, 0, lows[t]), SW_OK);
        assert_int_equal(sw_transfer_add_opacity(tf, 255, 1.0), SW_OK);
        sw_renderer_options_init(&o);
        o.min_opacity = 0.0;
        assert_int_equal(classify_build(ctx, vol, tf, &o, &c, NULL), SW_OK);
        check_codes(&c);
        geometric += c.ruler.length >= VOXEL_CODES;
        classify_free(ctx, &c);
        sw_transfer_destroy(tf);
        sw_volume_destroy(vol);
    }
    assert_true(geometric > 0); /* the geometric codes were tried */
}

/* The classifier's interpolated depths give the code of the exact
   logarithm, but where the exact step lies within the interpolation's
   error of a rounding boundary, and then a neighbouring code. */
static void test_interpolated_depths_give_exact_codes(void **state)
{
    sw_volume *vol = make_volume(9, 9, 9);
    sw_transfer *tf;
    sw_renderer_options o;
    classified c;
    uint32_t i, differ = 0, n = 200000;
    (void)state;
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 0, 0.001), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 255, 1.0), SW_OK);
    sw_renderer_options_init(&o);
    o.min_opacity = 0.0;
    assert_int_equal(classify_build(ctx, vol, tf, &o, &c, NULL), SW_OK);
    for (i = 0; i < n; i++) {
        /* spread over (0, 1), denser towards 1 where the steps grow */
        const double a = 1.0 - pow((i + 0.5) / n, 3.0);
        const uint16_t fast = classify_code(&c, a);
        const uint16_t exact = c.pass.step_code[ruler_step(&c.ruler, a)];
        if (fast != exact) {
            assert_true(fast + 1 == exact || exact + 1 == fast);
            differ++;
        }
    }
    print_message("interpolated depths: %u of %u codes differ from the logarithm's (by one)\n",
                  differ, n);
    assert_true(differ * 1000 < n);
    classify_free(ctx, &c);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* Records survive every layout unchanged, at the fields' limits (narrow
   keeps no colour: it reads colour 0). */
static void test_record_layouts(void **state)
{
    const voxel_record r[3] = {
        {1, 0, 0}, {VOXEL_CODES - 1, SHADE_NO_NORMAL, 255}, {VOXEL_EXACT_CODES, 8191, 77}};
    const voxel_format formats[3] = {VOXEL_NARROW, VOXEL_PACKED, VOXEL_WIDE};
    uint8_t buf[4 * VOXEL_WIDE];
    unsigned f, i;
    (void)state;
    for (f = 0; f < 3; f++)
        for (i = 0; i < 3; i++) {
            voxel_record got, expect = r[i], copied;
            if (formats[f] == VOXEL_NARROW)
                expect.colour = 0;
            memset(buf, 0xa5, sizeof(buf));
            voxel_store(buf, i, formats[f], &r[i]);
            voxel_load(buf, i, formats[f], &got);
            assert_memory_equal(&got, &expect, sizeof(got));
            /* the neighbours are untouched, and a copy is the record */
            if (i > 0)
                assert_int_equal(buf[i * voxel_bytes(formats[f]) - 1], 0xa5);
            assert_int_equal(buf[(i + 1) * voxel_bytes(formats[f])], 0xa5);
            voxel_copy(buf, 3, buf, i, formats[f]);
            voxel_load(buf, 3, formats[f], &copied);
            assert_memory_equal(&copied, &expect, sizeof(copied));
        }
    assert_int_equal(voxel_bytes(VOXEL_NARROW), 3);
    assert_int_equal(voxel_bytes(VOXEL_PACKED), 4);
}

/* Normals take 14 bits: the grid's last point, the same direction as the
   first (-z), is never produced, and marks "no normal". */
static void test_normals_fit_14_bits(void **state)
{
    double n[3], back[3];
    uint32_t i;
    (void)state;
    assert_true(SHADE_NO_NORMAL < (1u << SHADE_NORMAL_BITS));
    n[0] = n[1] = 0.0;
    n[2] = -1.0;
    assert_true(shade_encode_normal(n) < SHADE_NO_NORMAL);
    n[2] = 0.0;
    assert_int_equal(shade_encode_normal(n), SHADE_NO_NORMAL);
    for (i = 0; i < SHADE_NO_NORMAL; i++) {
        uint16_t again;
        shade_decode_normal((uint16_t)i, n);
        again = shade_encode_normal(n);
        assert_true(again < SHADE_NO_NORMAL);
        shade_decode_normal(again, back);
        /* the same direction (corners and fold edges have two indices) */
        assert_true(n[0] * back[0] + n[1] * back[1] + n[2] * back[2] > 1.0 - 1e-9);
    }
}

/* The 32-bit offsets: an encoding past their range is refused with a
   message that names it and the limit. */
static void test_encoding_size_limit(void **state)
{
    const char *msg;
    (void)state;
    assert_int_equal(rle_check_size(ctx, 1, RLE_MAX_ITEMS, RLE_MAX_ITEMS), SW_OK);
    assert_int_equal(rle_check_size(ctx, 1, 10, (uint64_t)RLE_MAX_ITEMS + 1), SW_ERR_LIMIT);
    msg = sw_context_error(ctx);
    assert_non_null(strstr(msg, "y encoding"));
    assert_non_null(strstr(msg, "4294967296 visible voxels"));
    assert_non_null(strstr(msg, "4294967295"));
    assert_int_equal(rle_check_size(ctx, 2, (uint64_t)RLE_MAX_ITEMS + 1, 0), SW_ERR_LIMIT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip_every_axis),
        cmocka_unit_test(test_fast_encoder_equals_reference),
        cmocka_unit_test(test_counts_past_a_byte),
        cmocka_unit_test(test_gradient_ramp_table),
        cmocka_unit_test(test_plain_rows_equal_reference),
        cmocka_unit_test(test_clear_runs_skipped_exactly),
        cmocka_unit_test(test_min_opacity_is_the_threshold),
        cmocka_unit_test(test_step_codes),
        cmocka_unit_test(test_interpolated_depths_give_exact_codes),
        cmocka_unit_test(test_record_layouts),
        cmocka_unit_test(test_normals_fit_14_bits),
        cmocka_unit_test(test_encoding_size_limit),
    };
    return cmocka_run_group_tests_name("rle", tests, tu_context_setup, tu_context_teardown);
}
