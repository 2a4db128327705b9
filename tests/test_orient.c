/*
 * test_orient.c - patient space: a phantom whose asymmetry gives its
 * orientation away, stored in each of the 48 axis orders and signs (3!
 * orders times 2^3 signs) with the index-to-world matrix that says so,
 * renders the RAS copy's default picture to the byte; the default is the
 * anterior view, upright and not mirrored; each named view shows its side.
 * The phantom is phantom.h's; test_orient_files.c takes it through files.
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

#include "phantom.h"
#include "testctx.h"
#include "testutil.h"

#define SIZE PH_SIZE

static const double ras_spacing[3] = {1.0, 1.1, 0.9};
static const double ras_origin[3] = {-20.0, 31.5, -7.25};

/* The phantom stored in order k, with its matrix: every voxel at the
   world position it has in the RAS copy. */
static sw_volume *stored_phantom(unsigned k)
{
    sw_volume_desc d;
    sw_volume *v;
    uint8_t *s = ph_stored(k, ras_spacing, ras_origin, &d);
    assert_int_equal(sw_volume_create(ctx, &d, s, &v), SW_OK);
    free(s);
    return v;
}

static void test_every_storage_order_renders_the_same(void **state)
{
    sw_transfer *tf = ph_colours();
    sw_volume *ras = stored_phantom(0);
    sw_view view;
    uint8_t *want;
    unsigned k, differ = 0;
    (void)state;
    sw_view_init(&view);
    view.azimuth = 25;
    view.elevation = 15;
    want = ph_render(ras, tf, &view);
    for (k = 1; k < 48; k++) {
        sw_volume *v = stored_phantom(k);
        uint8_t *got = ph_render(v, tf, &view);
        if (memcmp(got, want, SIZE * SIZE * 4) != 0) {
            unsigned perm[3], where, worst = ph_worst(got, want, &where);
            int flip[3];
            ph_storage_order(k, perm, flip);
            print_message("order %u (axes %u%u%u, flips %d%d%d) differs: by %u at %u\n", k,
                          perm[0], perm[1], perm[2], flip[0], flip[1], flip[2], worst, where);
            differ++;
        }
        free(got);
        sw_volume_destroy(v);
    }
    assert_int_equal(differ, 0);
    free(want);
    sw_volume_destroy(ras);
    sw_transfer_destroy(tf);
}

/* Each named view from a stored order that is nothing like RAS (LSA with
   two flips): the markers stand where that side's viewer sees them. */
static void test_named_views_show_their_side(void **state)
{
    static const struct {
        sw_view_from from;
        int left_right; /* the red ball on the image's right (1), left (-1) */
        int front_up;   /* the green ball above (1) or below (-1) the centre */
        int top_up;     /* the blue ball above (1) the centre, or 0: no test */
    } cases[] = {
        {SW_VIEW_AUTO, 1, 0, 1},       {SW_VIEW_ANTERIOR, 1, 0, 1},
        {SW_VIEW_POSTERIOR, -1, 0, 1}, {SW_VIEW_SUPERIOR, -1, 1, 0},
        {SW_VIEW_INFERIOR, 1, 1, 0},   {SW_VIEW_LEFT, 0, 0, 1},
        {SW_VIEW_RIGHT, 0, 0, 1},
    };
    sw_transfer *tf = ph_colours();
    sw_volume *v = stored_phantom(8 * 3 + 5); /* axes 1 2 0, x and z flipped */
    size_t i;
    (void)state;
    for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
        sw_view view;
        uint8_t *img;
        double rx, ry, gx, gy, bx, by;
        unsigned nr, ng, nb;
        sw_view_init(&view);
        view.from = cases[i].from;
        img = ph_render(v, tf, &view);
        nr = ph_colour_at(img, 0, &rx, &ry);
        ng = ph_colour_at(img, 1, &gx, &gy);
        nb = ph_colour_at(img, 2, &bx, &by);
        print_message("%-9s red %4u at (%5.1f,%5.1f) green %4u at (%5.1f,%5.1f) blue %4u at "
                      "(%5.1f,%5.1f)\n",
                      sw_view_name(cases[i].from), nr, rx, ry, ng, gx, gy, nb, bx, by);
        if (cases[i].left_right != 0) {
            assert_true(nr > 10);
            assert_true(cases[i].left_right > 0 ? rx > SIZE / 2 + 8 : rx < SIZE / 2 - 8);
        }
        if (cases[i].front_up != 0) {
            assert_true(ng > 10);
            assert_true(cases[i].front_up > 0 ? gy < SIZE / 2 - 8 : gy > SIZE / 2 + 8);
        }
        if (cases[i].top_up != 0) {
            assert_true(nb > 5);
            assert_true(by < SIZE / 2 - 8);
        }
        /* from the left the face (green) is on the image's left, from the
           right on its right */
        if (cases[i].from == SW_VIEW_LEFT || cases[i].from == SW_VIEW_RIGHT) {
            assert_true(ng > 10);
            assert_true(cases[i].from == SW_VIEW_LEFT ? gx < SIZE / 2 - 8 : gx > SIZE / 2 + 8);
        }
        free(img);
    }
    sw_volume_destroy(v);
    sw_transfer_destroy(tf);
}

/* The world-space form: looking at the volume from in front with
   superior up is the anterior view. */
static void test_look_at_matches_the_named_view(void **state)
{
    const double from[3] = {0, 500, 0}, at[3] = {0, 0, 0}, up[3] = {0, 0, 1};
    double rot[3][3];
    sw_transfer *tf = ph_colours();
    sw_volume *v = stored_phantom(13);
    sw_view named, look;
    uint8_t *a, *b;
    unsigned i, worst = 0;
    (void)state;
    sw_view_init(&named);
    named.from = SW_VIEW_ANTERIOR;
    sw_view_init(&look);
    assert_int_equal(sw_view_look_at(&look, from, at, up), SW_OK);
    assert_int_equal(sw_view_rotation(&named, 1, rot), SW_OK);
    for (i = 0; i < 9; i++)
        assert_true(fabs(rot[i / 3][i % 3] - look.rotation[i / 3][i % 3]) < 1e-12);
    a = ph_render(v, tf, &named);
    b = ph_render(v, tf, &look);
    for (i = 0; i < SIZE * SIZE * 4; i++) {
        unsigned d = (unsigned)abs(a[i] - b[i]);
        worst = d > worst ? d : worst;
    }
    assert_true(worst <= 1);
    assert_int_equal(sw_view_look_at(&look, from, from, up), SW_ERR_INVALID);
    assert_int_equal(sw_view_look_at(&look, from, at, from), SW_ERR_INVALID);
    free(a);
    free(b);
    sw_volume_destroy(v);
    sw_transfer_destroy(tf);
}

/* A real file nobody here wrote against a rewrite of it in another
   storage order: Colin27's ch2 (mricron-data, RAS, an sform) and the same
   grid flipped left for right into LAS, written as a NIfTI-1 file whose
   sform says so. Both open through the NIfTI reader and render the same
   default picture, to the byte. */
static void put_le(uint8_t *h, size_t at, const void *v, size_t n)
{
    memcpy(h + at, v, n); /* the suites run on little-endian machines (x86-64) */
}

static void test_ch2_and_its_las_rewrite(void **state)
{
    const char *ch2 = "/usr/share/mricron/templates/ch2.nii.gz";
    const char *dir = tu_tmpdir();
    char las[4096];
    sw_volume *a = NULL, *b = NULL;
    sw_volume_desc d;
    sw_file_info info;
    sw_transfer *tf;
    sw_view view;
    uint8_t h[352], *data, *pa, *pb;
    uint32_t x, y, z;
    size_t n, i = 0;
    FILE *f;
    (void)state;
    if (!tu_exists(ch2)) {
        tu_rmtree(dir);
        skip();
    }
    assert_int_equal(sw_volume_open(ctx, ch2, NULL, &a, &info), SW_OK);
    assert_true(info.oriented);
    sw_volume_get_desc(a, &d);
    assert_int_equal(d.type, SW_UINT8);
    /* the LAS file: x counted from the patient's right */
    memset(h, 0, sizeof(h));
    {
        const int32_t size = 348;
        const int16_t dim[8] = {
            3, (int16_t)d.dims[0], (int16_t)d.dims[1], (int16_t)d.dims[2], 1, 1, 1, 1};
        const int16_t type = 2, bits = 8, scode = 2;
        const float pixdim[8] = {
            1, (float)d.spacing[0], (float)d.spacing[1], (float)d.spacing[2], 1, 1, 1, 1};
        const float offset = 352;
        float srow[3][4];
        unsigned r, c;
        for (r = 0; r < 3; r++)
            for (c = 0; c < 4; c++)
                srow[r][c] = (float)d.world_from_index[r][c];
        for (r = 0; r < 3; r++) {
            srow[r][3] += srow[r][0] * (float)(d.dims[0] - 1);
            srow[r][0] = -srow[r][0];
        }
        put_le(h, 0, &size, 4);
        put_le(h, 40, dim, sizeof(dim));
        put_le(h, 70, &type, 2);
        put_le(h, 72, &bits, 2);
        put_le(h, 76, pixdim, sizeof(pixdim));
        put_le(h, 108, &offset, 4);
        put_le(h, 254, &scode, 2);
        put_le(h, 280, srow, sizeof(srow));
        memcpy(h + 344, "n+1\0", 4);
    }
    n = (size_t)d.dims[0] * d.dims[1] * d.dims[2];
    data = malloc(n);
    assert_non_null(data);
    for (z = 0; z < d.dims[2]; z++)
        for (y = 0; y < d.dims[1]; y++)
            for (x = 0; x < d.dims[0]; x++)
                data[i++] = (uint8_t)sw_volume_sample(a, d.dims[0] - 1 - x, y, z);
    snprintf(las, sizeof(las), "%s", tu_path(dir, "ch2_las.nii"));
    f = fopen(las, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(h, 1, sizeof(h), f), sizeof(h));
    assert_int_equal(fwrite(data, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
    free(data);

    assert_int_equal(sw_volume_open(ctx, las, NULL, &b, &info), SW_OK);
    {
        char code[4];
        assert_int_equal(sw_orientation_code(info.world_from_index, code), 0);
        assert_string_equal(code, "LAS");
    }
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_ramp(tf, 40, 100, 0.5), SW_OK);
    sw_view_init(&view);
    view.azimuth = 35;
    view.elevation = 10;
    pa = ph_render(a, tf, &view);
    pb = ph_render(b, tf, &view);
    assert_memory_equal(pa, pb, SIZE * SIZE * 4);
    free(pa);
    free(pb);
    sw_transfer_destroy(tf);
    sw_volume_destroy(a);
    sw_volume_destroy(b);
    tu_rmtree(dir);
}

static void test_codes(void **state)
{
    double m[3][4] = {{-1, 0, 0, 0}, {0, 0, 1.5, 0}, {0, -2, 0, 0}}, dirs[3][3];
    char code[4];
    sw_view_from from;
    (void)state;
    assert_int_equal(sw_orientation_code(m, code), 0);
    assert_string_equal(code, "LIA");
    m[0][1] = 0.2; /* y now leans towards L */
    assert_int_equal(sw_orientation_code(m, code), 1);
    assert_string_equal(code, "LIA");
    assert_int_equal(sw_orientation_directions("lpi", dirs), SW_OK);
    assert_true(dirs[0][0] == -1 && dirs[1][1] == -1 && dirs[2][2] == -1);
    assert_int_equal(sw_orientation_directions("RAR", dirs), SW_ERR_INVALID);
    assert_int_equal(sw_orientation_directions("RA", dirs), SW_ERR_INVALID);
    assert_int_equal(sw_orientation_directions("RAX", dirs), SW_ERR_INVALID);
    assert_int_equal(sw_view_parse("inferior", &from), SW_OK);
    assert_int_equal(from, SW_VIEW_INFERIOR);
    assert_string_equal(sw_view_name(SW_VIEW_LEFT), "left");
    assert_int_equal(sw_view_parse("front", &from), SW_ERR_INVALID);
    assert_null(sw_view_name((sw_view_from)77));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_codes),
        cmocka_unit_test(test_every_storage_order_renders_the_same),
        cmocka_unit_test(test_named_views_show_their_side),
        cmocka_unit_test(test_look_at_matches_the_named_view),
        cmocka_unit_test(test_ch2_and_its_las_rewrite),
    };
    return cmocka_run_group_tests(tests, tu_context_setup, tu_context_teardown);
}
