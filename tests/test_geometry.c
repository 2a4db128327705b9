/*
 * test_geometry.c - where each header places the voxels in the patient:
 * NIfTI-1's sform and qform, NRRD's space, space directions and space
 * origin, MetaImage's TransformMatrix, Offset and AnatomicalOrientation,
 * all as one index-to-world matrix in RAS millimetres. Hand-written
 * headers with known matrices, then files from independent writers: the
 * mricron templates, teem's unu and ITK's example data (each skipped when
 * its package is not installed), and what "shearwarp info" shows.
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
#include <zlib.h>

#include "header.h"
#include "testutil.h"
#include "volfiles.h"

#define TOL 1e-9
#define TEMPLATES "/usr/share/mricron/templates/"
#define ITK_DATA "/usr/share/doc/insighttoolkit5-examples/examples/Data/"

static const double deg = 3.14159265358979323846 / 180.0;

static int setup(void **state)
{
    *state = (void *)tu_tmpdir();
    return 0;
}

static int teardown(void **state)
{
    tu_rmtree(*state);
    return 0;
}

/* The parsers' tests share nothing but need a context each. */
static int ctx_setup(void **state)
{
    sw_context *c;
    if (sw_context_create(NULL, &c) != SW_OK)
        return -1;
    *state = c;
    return 0;
}

static int ctx_teardown(void **state)
{
    sw_context_destroy(*state);
    return 0;
}

static void check_matrix(const double got[3][4], const double want[3][4], double tol,
                         const char *what)
{
    unsigned r, c;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 4; c++)
            if (!(fabs(got[r][c] - want[r][c]) <= tol))
                fail_msg("%s: entry (%u,%u) is %.12g, expected %.12g", what, r, c, got[r][c],
                         want[r][c]);
}

static void check_code(const double m[3][4], const char *want, int want_oblique)
{
    char code[4];
    int oblique = sw_orientation_code(m, code);
    if (strcmp(code, want) != 0 || oblique != want_oblique)
        fail_msg("orientation code %s (oblique %d), expected %s (%d)", code, oblique, want,
                 want_oblique);
}

/* The spacing of an oriented description is its columns' lengths. */
static void check_spacing_is_columns(const header_info *h)
{
    unsigned c;
    for (c = 0; c < 3; c++) {
        const double *m0 = h->desc.world_from_index[0], *m1 = h->desc.world_from_index[1],
                     *m2 = h->desc.world_from_index[2];
        double len = sqrt(m0[c] * m0[c] + m1[c] * m1[c] + m2[c] * m2[c]);
        assert_true(fabs(h->desc.spacing[c] - len) <= TOL);
    }
}

/* ---- NIfTI-1 ---------------------------------------------------------- */

static void put_i16(uint8_t *h, size_t at, int v, sw_endian e)
{
    int16_t x = (int16_t)v;
    vf_put_swapped(h + at, &x, sizeof(x), e);
}

static void put_f32(uint8_t *h, size_t at, double v, sw_endian e)
{
    float x = (float)v;
    vf_put_swapped(h + at, &x, sizeof(x), e);
}

/* A uint8 NIfTI header (pixdim 0.9, 1.1, 2.5) with this sform, code
   scode; the matrix as stored (float32) into stored. */
static void nifti_with_sform(uint8_t h[352], sw_endian e, int scode, const double m[3][4],
                             double stored[3][4])
{
    unsigned r, c;
    vf_nifti_header(h, 2, 8, e, 0, 0);
    put_i16(h, 254, scode, e);
    for (r = 0; r < 3; r++)
        for (c = 0; c < 4; c++) {
            put_f32(h, 280 + 16 * r + 4 * c, m[r][c], e);
            stored[r][c] = (float)m[r][c];
        }
}

static sw_status parse_nifti(sw_context *ctx, const uint8_t h[352], header_info *out)
{
    return nifti_parse_header(ctx, h, 352, out);
}

static void test_nifti_sform_aligned(void **state)
{
    /* index axes in several orders and signs; the codes name them */
    static const struct {
        double m[3][4];
        const char *code;
    } cases[] = {
        {{{0.9, 0, 0, -10}, {0, 1.1, 0, 20}, {0, 0, 2.5, -30}}, "RAS"},
        {{{-1, 0, 0, 90}, {0, -1, 0, 126}, {0, 0, -1, 72}}, "LPI"},
        {{{0, 0, -2, 10}, {1.5, 0, 0, -5}, {0, 3, 0, 7}}, "ASL"},
        {{{0, -0.5, 0, 1}, {0, 0, 0.25, 2}, {-4, 0, 0, 3}}, "ILA"},
    };
    sw_context *ctx = *state;
    size_t i;
    int e;
    for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++)
        for (e = 0; e < 2; e++) {
            uint8_t h[352];
            double stored[3][4];
            header_info hi;
            nifti_with_sform(h, (sw_endian)e, 2, cases[i].m, stored);
            if (parse_nifti(ctx, h, &hi) != SW_OK)
                fail_msg("%s", sw_context_error(ctx));
            assert_true(hi.desc.oriented);
            check_matrix(hi.desc.world_from_index, stored, TOL, cases[i].code);
            check_code(hi.desc.world_from_index, cases[i].code, 0);
            check_spacing_is_columns(&hi);
            assert_string_equal(hi.orientation_source, "sform (code 2, aligned)");
        }
}

/* Rotated about two axes: z by 35 degrees, then x by 20. */
static void test_nifti_sform_oblique(void **state)
{
    sw_context *ctx = *state;
    const double cz = cos(35 * deg), sz = sin(35 * deg), cx = cos(20 * deg), sx = sin(20 * deg);
    const double rot[3][3] = {
        {cz, -sz, 0}, {cx * sz, cx * cz, -sx}, {sx * sz, sx * cz, cx}}; /* Rx * Rz */
    const double size[3] = {0.9, 1.1, 2.5}, origin[3] = {-80.5, 12.25, 40};
    double m[3][4], stored[3][4];
    uint8_t h[352];
    header_info hi;
    unsigned r, c;
    for (r = 0; r < 3; r++) {
        for (c = 0; c < 3; c++)
            m[r][c] = rot[r][c] * size[c];
        m[r][3] = origin[r];
    }
    nifti_with_sform(h, SW_LITTLE_ENDIAN, 1, m, stored);
    if (parse_nifti(ctx, h, &hi) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    check_matrix(hi.desc.world_from_index, stored, TOL, "oblique sform");
    check_matrix(hi.desc.world_from_index, m, 1e-6, "oblique sform, as meant");
    check_code(hi.desc.world_from_index, "RAS", 1);
    check_spacing_is_columns(&hi);
    for (c = 0; c < 3; c++)
        assert_true(fabs(hi.desc.spacing[c] - size[c]) < 1e-6);
    assert_string_equal(hi.orientation_source, "sform (code 1, scanner)");
}

/* The rotation by angle about the unit axis u (Rodrigues), independent
   of the quaternion formula the parser uses. */
static void rotation(const double u[3], double angle, double rot[3][3])
{
    const double c = cos(angle), s = sin(angle), t = 1 - c;
    rot[0][0] = c + u[0] * u[0] * t;
    rot[0][1] = u[0] * u[1] * t - u[2] * s;
    rot[0][2] = u[0] * u[2] * t + u[1] * s;
    rot[1][0] = u[1] * u[0] * t + u[2] * s;
    rot[1][1] = c + u[1] * u[1] * t;
    rot[1][2] = u[1] * u[2] * t - u[0] * s;
    rot[2][0] = u[2] * u[0] * t - u[1] * s;
    rot[2][1] = u[2] * u[1] * t + u[0] * s;
    rot[2][2] = c + u[2] * u[2] * t;
}

/* A qform of quaternion (b, c, d) and pixdim[0] qfac; the expected
   matrix from the stored (float32) numbers. */
static void check_qform(sw_context *ctx, const double bcd[3], double qfac, const char *code,
                        int oblique)
{
    const double size[3] = {0.9f, 1.1f, 2.5f}, offset[3] = {-91, 126.5, -72.25};
    double v[3], len = 0, axis[3], rot[3][3], want[3][4];
    uint8_t h[352];
    header_info hi;
    unsigned i, r, c;
    vf_nifti_header(h, 2, 8, SW_BIG_ENDIAN, 0, 0);
    put_i16(h, 252, 1, SW_BIG_ENDIAN);
    put_f32(h, 76, qfac, SW_BIG_ENDIAN);
    for (i = 0; i < 3; i++) {
        put_f32(h, 256 + 4 * i, bcd[i], SW_BIG_ENDIAN);
        put_f32(h, 268 + 4 * i, offset[i], SW_BIG_ENDIAN);
        v[i] = (float)bcd[i];
        len += v[i] * v[i];
    }
    len = sqrt(len);
    for (i = 0; i < 3; i++)
        axis[i] = len > 0 ? v[i] / len : (i == 2);
    /* (b, c, d) = sin(angle / 2) * axis */
    rotation(axis, 2 * asin(len < 1 ? len : 1), rot);
    for (r = 0; r < 3; r++) {
        for (c = 0; c < 3; c++)
            want[r][c] = rot[r][c] * size[c] * (c == 2 && qfac < 0 ? -1 : 1);
        want[r][3] = offset[r];
    }
    if (parse_nifti(ctx, h, &hi) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    check_matrix(hi.desc.world_from_index, want, TOL, "qform");
    check_code(hi.desc.world_from_index, code, oblique);
    check_spacing_is_columns(&hi);
    assert_string_equal(hi.orientation_source, "qform (code 1, scanner)");
}

static void test_nifti_qform(void **state)
{
    sw_context *ctx = *state;
    /* 20 degrees about (1, 2, 2) / 3: sin(10) * axis */
    const double general[3] = {sin(10 * deg) / 3, 2 * sin(10 * deg) / 3, 2 * sin(10 * deg) / 3};
    const double quarter_z[3] = {0, 0, sqrt(0.5)}; /* 90 degrees about z */
    const double half_y[3] = {0, 1, 0};            /* 180 degrees about y, a = 0 */
    const double none[3] = {0, 0, 0};
    check_qform(ctx, general, -1, "RAI", 1);
    check_qform(ctx, general, 1, "RAS", 1);
    check_qform(ctx, quarter_z, 1, "ALS", 0);
    check_qform(ctx, quarter_z, -1, "ALI", 0);
    /* the mricron templates' qform: y flipped by the rotation's x and z
       and qfac -1 flipping z back */
    check_qform(ctx, half_y, -1, "LAS", 0);
    check_qform(ctx, none, -1, "RAI", 0);
}

/* A half turn about the diagonal between x and y: (b, c, d) = (1/sqrt(2),
   1/sqrt(2), 0), whose squares in float32 fall short of 1 by rounding.
   That is a = 0, the two axes swapped and z reversed, not a turn that
   misses the half by the rounding's square root. */
static void test_nifti_qform_rounded_half_turn(void **state)
{
    sw_context *ctx = *state;
    const double want[3][4] = {{0, 1.1f, 0, 4}, {0.9f, 0, 0, -5}, {0, 0, -2.5, 6}};
    uint8_t h[352];
    header_info hi;
    unsigned i;
    vf_nifti_header(h, 2, 8, SW_LITTLE_ENDIAN, 0, 0);
    put_i16(h, 252, 1, SW_LITTLE_ENDIAN);
    put_f32(h, 76, 1, SW_LITTLE_ENDIAN);
    for (i = 0; i < 3; i++) {
        put_f32(h, 256 + 4 * i, i < 2 ? sqrt(0.5) : 0, SW_LITTLE_ENDIAN);
        put_f32(h, 268 + 4 * i, want[i][3], SW_LITTLE_ENDIAN);
    }
    assert_true(2.0 * (double)(float)sqrt(0.5) * (float)sqrt(0.5) < 1.0);
    if (parse_nifti(ctx, h, &hi) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    check_matrix(hi.desc.world_from_index, want, 1e-7, "rounded half turn");
    check_code(hi.desc.world_from_index, "ARI", 0);
}

static void test_nifti_method_choice(void **state)
{
    sw_context *ctx = *state;
    const double m[3][4] = {{-2, 0, 0, 1}, {0, 2, 0, 2}, {0, 0, 2, 3}};
    double stored[3][4];
    uint8_t h[352];
    header_info hi;

    /* sform wins over a qform */
    nifti_with_sform(h, SW_LITTLE_ENDIAN, 4, m, stored);
    put_i16(h, 252, 1, SW_LITTLE_ENDIAN);
    assert_int_equal(parse_nifti(ctx, h, &hi), SW_OK);
    check_matrix(hi.desc.world_from_index, stored, TOL, "sform over qform");
    assert_string_equal(hi.orientation_source, "sform (code 4, MNI 152)");
    assert_true(hi.desc.spacing[0] == 2 && hi.desc.spacing[1] == 2);

    /* a code nifti1.h does not name */
    nifti_with_sform(h, SW_LITTLE_ENDIAN, 9, m, stored);
    assert_int_equal(parse_nifti(ctx, h, &hi), SW_OK);
    assert_string_equal(hi.orientation_source, "sform (code 9)");

    /* no code: pixdim only, no orientation */
    nifti_with_sform(h, SW_LITTLE_ENDIAN, 0, m, stored);
    assert_int_equal(parse_nifti(ctx, h, &hi), SW_OK);
    assert_false(hi.desc.oriented);
    assert_string_equal(hi.orientation_source, "");
    assert_true(fabs(hi.desc.spacing[0] - 0.9) < 1e-6 && fabs(hi.desc.spacing[2] - 2.5) < 1e-6);
}

/* Broken geometry is refused, naming the file and the field. */
static void test_nifti_bad_geometry(void **state)
{
    const char *dir = *state;
    const double m[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
    const double flat[3][4] = {{1, 2, 0, 0}, {2, 4, 0, 0}, {0, 0, 1, 0}};
    double stored[3][4];
    uint8_t file[352 + VF_NV];
    sw_context *ctx;
    sw_volume *v = NULL;
    header_info hi;

    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    nifti_with_sform(file, SW_LITTLE_ENDIAN, 1, m, stored);
    put_f32(file, 296 + 8, NAN, SW_LITTLE_ENDIAN); /* srow_y[2] */
    vf_put_samples(file + 352, SW_UINT8, SW_LITTLE_ENDIAN);
    vf_write_parts(dir, "x.nii", "", file, sizeof(file));
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "x.nii"), NULL, &v, NULL), SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "x.nii: "));
    assert_non_null(strstr(sw_context_error(ctx), "sform row 2"));

    nifti_with_sform(file, SW_LITTLE_ENDIAN, 1, flat, stored);
    assert_int_equal(parse_nifti(ctx, file, &hi), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "sform"));

    vf_nifti_header(file, 2, 8, SW_LITTLE_ENDIAN, 0, 0);
    put_i16(file, 252, 1, SW_LITTLE_ENDIAN);
    put_f32(file, 256, 0.9, SW_LITTLE_ENDIAN);
    put_f32(file, 260, 0.9, SW_LITTLE_ENDIAN);
    assert_int_equal(parse_nifti(ctx, file, &hi), SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "qform quaternion"));
    put_f32(file, 260, INFINITY, SW_LITTLE_ENDIAN);
    assert_int_equal(parse_nifti(ctx, file, &hi), SW_ERR_FORMAT);
    assert_non_null(strstr(sw_context_error(ctx), "quatern_c"));
    sw_context_destroy(ctx);
}

/* ---- the mricron templates (NIfTI, written by other tools) ------------- */

static void test_mricron_templates(void **state)
{
    static const struct {
        const char *name, *code;
    } files[] = {
        {"ch2.nii.gz", "RAS"},     {"ch2better.nii.gz", "RAS"},
        {"aal.nii.gz", "RAS"},     {"natbrainlab.nii.gz", "LAS"},
        {"AICHAmc.nii.gz", "LAS"}, {"HarvardOxford-cort-maxprob-thr0-1mm.nii.gz", "LAS"},
    };
    sw_context *ctx = *state;
    size_t i;
    if (!tu_exists(TEMPLATES "ch2.nii.gz"))
        skip(); /* mricron-data is not installed */
    for (i = 0; i < sizeof(files) / sizeof(files[0]); i++) {
        char path[256];
        sw_volume *v = NULL;
        sw_file_info info;
        snprintf(path, sizeof(path), TEMPLATES "%s", files[i].name);
        if (sw_volume_open(ctx, path, NULL, &v, &info) != SW_OK)
            fail_msg("%s", sw_context_error(ctx));
        assert_true(info.oriented);
        check_code(info.world_from_index, files[i].code, 0);
        assert_non_null(strstr(info.orientation_source, "sform (code "));
        sw_volume_destroy(v);
    }
}

/* natbrainlab's qform (a half turn about y, qfac -1) gives the axes its
   sform gives: read it alone by clearing sform_code. (Its qoffset is
   (78, 0, 0), not the sform's origin: only the axes are compared.) */
static void test_mricron_qform_agrees(void **state)
{
    sw_context *ctx = *state;
    uint8_t h[352];
    header_info by_s, by_q;
    gzFile f;
    if (!tu_exists(TEMPLATES "natbrainlab.nii.gz"))
        skip();
    f = gzopen(TEMPLATES "natbrainlab.nii.gz", "rb");
    assert_non_null(f);
    assert_int_equal(gzread(f, h, sizeof(h)), (int)sizeof(h));
    gzclose(f);
    assert_int_equal(parse_nifti(ctx, h, &by_s), SW_OK);
    assert_string_equal(by_s.orientation_source, "sform (code 2, aligned)");
    memset(h + 254, 0, 2);
    assert_int_equal(parse_nifti(ctx, h, &by_q), SW_OK);
    assert_string_equal(by_q.orientation_source, "qform (code 2, aligned)");
    by_q.desc.world_from_index[1][3] = by_s.desc.world_from_index[1][3];
    by_q.desc.world_from_index[2][3] = by_s.desc.world_from_index[2][3];
    check_matrix(by_q.desc.world_from_index, by_s.desc.world_from_index, TOL,
                 "natbrainlab qform");
}

/* ---- NRRD ------------------------------------------------------------- */

static sw_status parse_nrrd(sw_context *ctx, const char *space_lines, header_info *out)
{
    char text[1024];
    snprintf(text, sizeof(text),
             "NRRD0005\ntype: uchar\ndimension: 3\nsizes: 4 3 2\n%sencoding: raw\n"
             "data file: v.raw\n",
             space_lines);
    return nrrd_parse_header(ctx, text, strlen(text), out);
}

static void test_nrrd_patient_spaces(void **state)
{
    sw_context *ctx = *state;
    const char *dirs = "space directions: (0,-2,0) (1.5,0,0) (0.6,0,0.8)\n"
                       "space origin: (10,-20,30)\n";
    /* the same vectors in three spaces: RAS as written, LPS with x and y
       negated, LAS with x negated */
    const double ras[3][4] = {{0, 1.5, 0.6, 10}, {-2, 0, 0, -20}, {0, 0, 0.8, 30}};
    const double lps[3][4] = {{0, -1.5, -0.6, -10}, {2, 0, 0, 20}, {0, 0, 0.8, 30}};
    const double las[3][4] = {{0, -1.5, -0.6, -10}, {-2, 0, 0, -20}, {0, 0, 0.8, 30}};
    static const char *const spellings[3][2] = {
        {"right-anterior-superior", "RAS"},
        {"left-posterior-superior", "LPS"},
        {"left-anterior-superior", "las"},
    };
    const double(*want[3])[4] = {ras, lps, las};
    char lines[512], source[96];
    header_info h;
    unsigned i, k;
    for (i = 0; i < 3; i++)
        for (k = 0; k < 2; k++) {
            /* space after the directions: the order does not matter */
            snprintf(lines, sizeof(lines), k ? "%sspace: %s\n" : "space: %s\n%s",
                     k ? dirs : spellings[i][k], k ? spellings[i][k] : dirs);
            if (parse_nrrd(ctx, lines, &h) != SW_OK)
                fail_msg("%s", sw_context_error(ctx));
            assert_true(h.desc.oriented);
            check_matrix(h.desc.world_from_index, want[i], TOL, spellings[i][k]);
            check_spacing_is_columns(&h);
            snprintf(source, sizeof(source), "space directions (%s)", spellings[i][0]);
            assert_string_equal(h.orientation_source, source);
        }
    check_code(h.desc.world_from_index, "PLS", 1);
    assert_true(fabs(h.desc.spacing[2] - 1) < TOL);
}

/* Spaces without patient meaning, and directions without a space: no
   orientation, but the vectors' lengths are the spacing. */
static void test_nrrd_unoriented(void **state)
{
    static const char *const cases[] = {
        "space: 3D-right-handed\nspace directions: (0,2,0) (3,0,0) (0,0,4)\n",
        "space: 3D-left-handed\nspace directions: (0,2,0) (3,0,0) (0,0,4)\n",
        "space: scanner-xyz\nspace directions: (0,2,0) (3,0,0) (0,0,4)\n"
        "space origin: (1,2,3)\n",
        "space dimension: 3\nspace directions: (0,2,0) (3,0,0) (0,0,4)\n",
        "space directions: (0,2,0) (3,0,0) (0,0,4)\n",
        "space: LPS\nspacings: 2 3 4\n",
        "spacings: 2 3 4\n",
    };
    sw_context *ctx = *state;
    header_info h;
    size_t i;
    for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
        if (parse_nrrd(ctx, cases[i], &h) != SW_OK)
            fail_msg("%s: %s", cases[i], sw_context_error(ctx));
        assert_false(h.desc.oriented);
        assert_string_equal(h.orientation_source, "");
        assert_true(h.desc.spacing[0] == 2 && h.desc.spacing[1] == 3 && h.desc.spacing[2] == 4);
    }
    /* an axis without a direction: not oriented either */
    assert_int_equal(
        parse_nrrd(ctx, "space: RAS\nspace directions: (2,0,0) (0,3,0) none\n", &h), SW_OK);
    assert_false(h.desc.oriented);
}

static void test_nrrd_bad_geometry(void **state)
{
    static const struct {
        const char *lines, *says;
        sw_status st;
    } cases[] = {
        {"space: posterior-superior\n", "space: not one of NRRD's spaces", SW_ERR_FORMAT},
        {"space: LPS\nspace directions: (1,0) (0,1) (1,1)\n", "vectors of 2 components",
         SW_ERR_FORMAT},
        {"space: LPS\nspace directions: (1,0,0) (0,1,0) (0,0,1)\nspace origin: (1,2)\n",
         "space origin has 2 components", SW_ERR_FORMAT},
        {"space origin: (1,2,3)\n", "space origin without a space", SW_ERR_FORMAT},
        {"space: LPS\nspace origin: (1,2,3) (4,5,6)\n", "more than one vector", SW_ERR_FORMAT},
        {"space: LPS\nspace origin: (1,x,3)\n", "not a number", SW_ERR_FORMAT},
        {"space: RAS\nspace dimension: 2\n", "space dimension 2", SW_ERR_FORMAT},
        {"space: LPS\nspace directions: (1,0,0) (2,0,0) (0,0,1)\n", "parallel", SW_ERR_INVALID},
        {"space: LPS\nspace: RAS\n", "appears twice", SW_ERR_FORMAT},
    };
    sw_context *ctx = *state;
    header_info h;
    size_t i;
    for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
        sw_status st = parse_nrrd(ctx, cases[i].lines, &h);
        if (st != cases[i].st || strstr(sw_context_error(ctx), cases[i].says) == NULL)
            fail_msg("%s: status %d, '%s'; expected %d, '%s'", cases[i].lines, (int)st,
                     sw_context_error(ctx), (int)cases[i].st, cases[i].says);
    }
}

/* teem's own writer: unu make with a space, directions and an origin. */
static const char *find_unu(void)
{
    static const char *const names[] = {"/usr/bin/teem-unu", "/usr/bin/unu",
                                        "/usr/local/bin/unu"};
    size_t i;
    for (i = 0; i < sizeof(names) / sizeof(names[0]); i++)
        if (tu_exists(names[i]))
            return names[i];
    return NULL;
}

static void unu_make(const char *unu, const char *dir, const char *space, const char *dirs,
                     const char *orig, const char *name)
{
    char out[512];
    char *argv[] = {(char *)unu,   "make",  "-h",         "-t",    "uchar",      "-s",
                    "4",           "3",     "2",          "-e",    "raw",        "-spc",
                    (char *)space, "-dirs", (char *)dirs, "-orig", (char *)orig, "-i",
                    "v.raw",       "-o",    out,          NULL};
    char *so = NULL, *se = NULL;
    snprintf(out, sizeof(out), "%s", tu_path(dir, name));
    if (tu_run(argv, &so, &se) != 0)
        fail_msg("unu make: %s", se != NULL ? se : "");
    free(so);
    free(se);
}

static void test_unu_nrrd(void **state)
{
    const char *dir = *state, *unu = find_unu();
    const double lps[3][4] = {{0, -1.5, 0, -10}, {2, 0, 0, -20}, {0, 0, -3, 30}};
    const double ras[3][4] = {{0, 1.5, 0, 10}, {-2, 0, 0, 20}, {0, 0, -3, 30}};
    uint8_t samples[VF_NV];
    sw_context *ctx;
    unsigned k;
    if (unu == NULL)
        skip(); /* teem-apps is not installed */
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    vf_put_samples(samples, SW_UINT8, SW_LITTLE_ENDIAN);
    assert_int_equal(tu_write_file(tu_path(dir, "v.raw"), samples, sizeof(samples)), 0);
    unu_make(unu, dir, "LPS", "(0,-2,0) (1.5,0,0) (0,0,-3)", "(10,20,30)", "lps.nhdr");
    unu_make(unu, dir, "RAS", "(0,-2,0) (1.5,0,0) (0,0,-3)", "(10,20,30)", "ras.nhdr");
    for (k = 0; k < 2; k++) {
        sw_volume *v = NULL;
        sw_file_info info;
        if (sw_volume_open(ctx, tu_path(dir, k ? "ras.nhdr" : "lps.nhdr"), NULL, &v, &info) !=
            SW_OK)
            fail_msg("%s", sw_context_error(ctx));
        assert_true(info.oriented);
        check_matrix(info.world_from_index, k ? ras : lps, TOL, "unu make");
        check_code(info.world_from_index, k ? "PRI" : "ALI", 0);
        assert_string_equal(info.orientation_source, k ? "space directions (right-anterior-"
                                                         "superior)"
                                                       : "space directions (left-posterior-"
                                                         "superior)");
        assert_true(info.spacing[0] == 2 && info.spacing[1] == 1.5 && info.spacing[2] == 3);
        sw_volume_destroy(v);
    }
    sw_context_destroy(ctx);
}

/* ---- MetaImage -------------------------------------------------------- */

static sw_status parse_meta(sw_context *ctx, const char *lines, header_info *out)
{
    char text[1024];
    snprintf(text, sizeof(text),
             "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementSpacing = 2 1.5 3\n%s"
             "ElementType = MET_UCHAR\nElementDataFile = v.raw\n",
             lines);
    return metaimage_parse_header(ctx, text, strlen(text), out);
}

static void test_metaimage_geometry(void **state)
{
    /* x along LPS +y (posterior), y along LPS -x (right), z along
       (0.6, 0, 0.8); RAS negates each vector's first two components */
    const double want[3][4] = {{0, 1.5, -1.8, 10}, {-2, 0, 0, 20}, {0, 0, 2.4, 30}};
    const double rai[3][4] = {{-2, 0, 0, 0}, {0, -1.5, 0, 0}, {0, 0, 3, 0}};
    const double asr[3][4] = {{0, 0, 3, 0}, {2, 0, 0, 0}, {0, 1.5, 0, 0}};
    static const char *const keys[][2] = {
        {"TransformMatrix", "Offset"}, {"Rotation", "Origin"}, {"Orientation", "Position"}};
    sw_context *ctx = *state;
    char lines[512];
    header_info h;
    size_t i;
    for (i = 0; i < 3; i++) {
        snprintf(lines, sizeof(lines), "%s = 0 1 0  -1 0 0  0.6 0 0.8\n%s = -10 -20 30\n",
                 keys[i][0], keys[i][1]);
        if (parse_meta(ctx, lines, &h) != SW_OK)
            fail_msg("%s", sw_context_error(ctx));
        assert_true(h.desc.oriented);
        check_matrix(h.desc.world_from_index, want, TOL, keys[i][0]);
        assert_string_equal(h.orientation_source, keys[i][0]);
        assert_true(h.desc.spacing[0] == 2 && h.desc.spacing[1] == 1.5);
        assert_true(fabs(h.desc.spacing[2] - 3) < TOL);
    }
    /* ITK's identity direction: LPS, which ITK calls RAI */
    assert_int_equal(parse_meta(ctx, "TransformMatrix = 1 0 0 0 1 0 0 0 1\n", &h), SW_OK);
    check_matrix(h.desc.world_from_index, rai, TOL, "identity");
    check_code(h.desc.world_from_index, "LPS", 0);
    /* AnatomicalOrientation alone: each letter the side an axis comes from */
    assert_int_equal(parse_meta(ctx, "AnatomicalOrientation = RAI\n", &h), SW_OK);
    check_matrix(h.desc.world_from_index, rai, TOL, "RAI");
    assert_string_equal(h.orientation_source, "AnatomicalOrientation RAI");
    if (parse_meta(ctx, "AnatomicalOrientation = pil\n", &h) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    check_matrix(h.desc.world_from_index, asr, TOL, "pil");
    check_code(h.desc.world_from_index, "ASR", 0);
    /* the matrix wins over the letters */
    assert_int_equal(parse_meta(ctx,
                                "TransformMatrix = 1 0 0 0 1 0 0 0 1\n"
                                "AnatomicalOrientation = PIL\n",
                                &h),
                     SW_OK);
    check_code(h.desc.world_from_index, "LPS", 0);
    /* an unnormalised direction keeps ElementSpacing */
    assert_int_equal(parse_meta(ctx, "TransformMatrix = 2 0 0 0 2 0 0 0 2\n", &h), SW_OK);
    check_matrix(h.desc.world_from_index, rai, TOL, "scaled identity");
    /* no geometry, unknown letters, an Offset alone: no orientation */
    assert_int_equal(parse_meta(ctx, "", &h), SW_OK);
    assert_false(h.desc.oriented);
    assert_int_equal(parse_meta(ctx, "AnatomicalOrientation = ???\nOffset = 1 2 3\n", &h),
                     SW_OK);
    assert_false(h.desc.oriented);
    assert_string_equal(h.orientation_source, "");
}

static void test_metaimage_bad_geometry(void **state)
{
    static const struct {
        const char *lines, *says;
    } cases[] = {
        {"AnatomicalOrientation = RRA\n", "AnatomicalOrientation"},
        {"AnatomicalOrientation = RA\n", "AnatomicalOrientation"},
        {"TransformMatrix = 1 0 0 0 1 0 0 0\n", "8 numbers"},
        {"TransformMatrix = 1 0 0 0 1 0 0 0 nan\n", "finite number"},
        {"TransformMatrix = 1 0 0 0 0 0 0 0 1\n", "index axis y's direction"},
        {"TransformMatrix = 1 0 0 1 0 0 0 0 1\n", "parallel"},
        {"Offset = 1 2\n", "2 numbers"},
    };
    sw_context *ctx = *state;
    header_info h;
    size_t i;
    for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++)
        if (parse_meta(ctx, cases[i].lines, &h) == SW_OK ||
            strstr(sw_context_error(ctx), cases[i].says) == NULL)
            fail_msg("%s: '%s', expected '%s'", cases[i].lines, sw_context_error(ctx),
                     cases[i].says);
}

/* One image ITK wrote twice, as MetaImage and as NRRD, turned by 30
   degrees: 2-D, so lifted to 3-D here by a third axis along z. ITK's
   NRRD writer gives each axis's vector, so the MetaImage's must be read
   as the same: TransformMatrix's numbers grouped by axis. */
static void test_itk_direction_pair(void **state)
{
    const char *mhd_path = ITK_DATA "BrainProtonDensitySliceBorder20DirectionPlus30.mhd";
    const char *nhdr_path = ITK_DATA "BrainProtonDensitySliceBorder20DirectionPlus30.nhdr";
    sw_context *ctx = *state;
    char *mhd, *nhdr, *line, *save = NULL, text[2048];
    size_t len, n = 0;
    double m[4], d[2][2];
    header_info from_meta, from_nrrd;
    if (!tu_exists(mhd_path) || !tu_exists(nhdr_path))
        skip(); /* insighttoolkit5-examples is not installed */
    mhd = tu_read_file(mhd_path, &len);
    assert_non_null(mhd);
    text[0] = '\0';
    for (line = strtok_r(mhd, "\n", &save); line != NULL; line = strtok_r(NULL, "\n", &save)) {
        char lifted[256];
        if (strncmp(line, "NDims", 5) == 0)
            snprintf(lifted, sizeof(lifted), "NDims = 3");
        else if (sscanf(line, "TransformMatrix = %lf %lf %lf %lf", &m[0], &m[1], &m[2],
                        &m[3]) == 4)
            snprintf(lifted, sizeof(lifted),
                     "TransformMatrix = %.17g %.17g 0 %.17g %.17g 0 0 0 1", m[0], m[1], m[2],
                     m[3]);
        else if (strncmp(line, "Offset", 6) == 0)
            snprintf(lifted, sizeof(lifted), "%s 0", line);
        else if (strncmp(line, "ElementSpacing", 14) == 0 || strncmp(line, "DimSize", 7) == 0)
            snprintf(lifted, sizeof(lifted), "%s 1", line);
        else if (strncmp(line, "CenterOfRotation", 16) == 0 ||
                 strncmp(line, "AnatomicalOrientation", 21) == 0)
            continue;
        else
            snprintf(lifted, sizeof(lifted), "%s", line);
        n += (size_t)snprintf(text + n, sizeof(text) - n, "%s\n", lifted);
        if (strncmp(line, "ElementDataFile", 15) == 0)
            break;
    }
    free(mhd);
    if (metaimage_parse_header(ctx, text, n, &from_meta) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));

    nhdr = tu_read_file(nhdr_path, &len);
    assert_non_null(nhdr);
    line = strstr(nhdr, "space directions:");
    assert_non_null(line);
    assert_int_equal(sscanf(line, "space directions: (%lf,%lf) (%lf,%lf)", &d[0][0], &d[0][1],
                            &d[1][0], &d[1][1]),
                     4);
    free(nhdr);
    /* ITK's NRRD writer names LPS for 3-D images */
    snprintf(text, sizeof(text),
             "NRRD0004\ntype: uchar\ndimension: 3\nspace: left-posterior-superior\n"
             "sizes: 221 257 1\nspace directions: (%.17g,%.17g,0) (%.17g,%.17g,0) (0,0,1)\n"
             "encoding: raw\nspace origin: (0,0,0)\ndata file: x.raw\n",
             d[0][0], d[0][1], d[1][0], d[1][1]);
    if (nrrd_parse_header(ctx, text, strlen(text), &from_nrrd) != SW_OK)
        fail_msg("%s", sw_context_error(ctx));
    /* the NRRD's numbers have 6 digits, the MetaImage's 7 */
    check_matrix(from_meta.desc.world_from_index, from_nrrd.desc.world_from_index, 1e-6,
                 "ITK's MetaImage against its NRRD");
    /* x turned by +30 degrees from LPS +x towards +y: left and back */
    assert_true(from_meta.desc.world_from_index[0][0] < -0.8 &&
                from_meta.desc.world_from_index[1][0] < -0.4);
}

/* ---- --orientation and info ------------------------------------------- */

static void test_orientation_override(void **state)
{
    const char *dir = *state;
    const char *text = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 3 2\nspace: LPS\n"
                       "space directions: (0,-2,0) (1.5,0,0) (0,0,3)\n"
                       "space origin: (10,20,30)\nencoding: raw\n\n";
    const double ras[3][4] = {{2, 0, 0, -10}, {0, 1.5, 0, -20}, {0, 0, 3, 30}};
    uint8_t samples[VF_NV];
    sw_open_options o;
    sw_file_info info;
    sw_volume *v = NULL;
    sw_context *ctx;
    assert_int_equal(sw_context_create(NULL, &ctx), SW_OK);
    vf_put_samples(samples, SW_UINT8, SW_LITTLE_ENDIAN);
    vf_write_parts(dir, "o.nrrd", text, samples, sizeof(samples));
    sw_open_options_init(&o);
    o.orientation = "none";
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "o.nrrd"), &o, &v, &info), SW_OK);
    assert_false(info.oriented);
    assert_true(info.spacing[0] == 2 && info.spacing[1] == 1.5);
    sw_volume_destroy(v);
    o.orientation = "RAS";
    assert_int_equal(sw_volume_open(ctx, tu_path(dir, "o.nrrd"), &o, &v, &info), SW_OK);
    check_matrix(info.world_from_index, ras, TOL, "--orientation RAS");
    assert_string_equal(info.orientation_source, "--orientation RAS");
    sw_volume_destroy(v);
    sw_context_destroy(ctx);
}

static char *info_of(const char *path, const char *extra)
{
    char *argv[5], *out = NULL, *err = NULL;
    int n = 0, rc;
    argv[n++] = (char *)tu_build_path("shearwarp");
    argv[n++] = "info";
    if (extra != NULL)
        argv[n++] = (char *)extra;
    argv[n++] = (char *)path;
    argv[n] = NULL;
    rc = tu_run(argv, &out, &err);
    if (rc != 0)
        fail_msg("shearwarp info %s: exit %d: %s", path, rc, err != NULL ? err : "");
    free(err);
    return out;
}

static void test_info_shows_geometry(void **state)
{
    const char *dir = *state;
    uint8_t samples[VF_NV];
    char *out;
    vf_put_samples(samples, SW_UINT8, SW_LITTLE_ENDIAN);
    vf_write_parts(dir, "plain_4x3x2_uint8.raw", "", samples, sizeof(samples));
    out = info_of(tu_path(dir, "plain_4x3x2_uint8.raw"), NULL);
    assert_non_null(strstr(out, "\noriented:  no;"));
    assert_non_null(strstr(out, "drawn in index space"));
    assert_non_null(strstr(out, "\nspacing:   1 x 1 x 1\n"));
    free(out);
    out = info_of(tu_path(dir, "plain_4x3x2_uint8.raw"), "--orientation=LPI");
    assert_non_null(strstr(out, "\noriented:  LPI, from --orientation LPI\n"));
    free(out);
    if (!tu_exists(TEMPLATES "natbrainlab.nii.gz"))
        skip();
    out = info_of(TEMPLATES "natbrainlab.nii.gz", NULL);
    assert_non_null(strstr(out, "\noriented:  LAS, from sform (code 2, aligned)\n"
                                "origin:    78, -112, -50 mm (RAS)\n"
                                "matrix:    index to RAS world, millimetres\n"));
    assert_non_null(
        strstr(out, "\n               0              0              0              1\n"));
    free(out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_nifti_sform_aligned, ctx_setup, ctx_teardown),
        cmocka_unit_test_setup_teardown(test_nifti_sform_oblique, ctx_setup, ctx_teardown),
        cmocka_unit_test_setup_teardown(test_nifti_qform, ctx_setup, ctx_teardown),
        cmocka_unit_test_setup_teardown(test_nifti_qform_rounded_half_turn, ctx_setup,
                                        ctx_teardown),
        cmocka_unit_test_setup_teardown(test_nifti_method_choice, ctx_setup, ctx_teardown),
        cmocka_unit_test_setup_teardown(test_nifti_bad_geometry, setup, teardown),
        cmocka_unit_test_setup_teardown(test_mricron_templates, ctx_setup, ctx_teardown),
        cmocka_unit_test_setup_teardown(test_mricron_qform_agrees, ctx_setup, ctx_teardown),
        cmocka_unit_test_setup_teardown(test_nrrd_patient_spaces, ctx_setup, ctx_teardown),
        cmocka_unit_test_setup_teardown(test_nrrd_unoriented, ctx_setup, ctx_teardown),
        cmocka_unit_test_setup_teardown(test_nrrd_bad_geometry, ctx_setup, ctx_teardown),
        cmocka_unit_test_setup_teardown(test_unu_nrrd, setup, teardown),
        cmocka_unit_test_setup_teardown(test_metaimage_geometry, ctx_setup, ctx_teardown),
        cmocka_unit_test_setup_teardown(test_metaimage_bad_geometry, ctx_setup, ctx_teardown),
        cmocka_unit_test_setup_teardown(test_itk_direction_pair, ctx_setup, ctx_teardown),
        cmocka_unit_test_setup_teardown(test_orientation_override, setup, teardown),
        cmocka_unit_test_setup_teardown(test_info_shows_geometry, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
