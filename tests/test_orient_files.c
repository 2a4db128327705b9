/*
 * test_orient_files.c - the 48 storage orders as users' files bring them:
 * phantom.h's phantom, stored in each order, is written by this suite's
 * own writers through every header that can say so, opened with
 * sw_volume_open and rendered (the default view and a turned one); each
 * picture must be the one of the RAS copy made in memory, to the byte.
 *
 *   NIfTI-1, sform     srow_x/y/z, sform_code 2; odd orders big-endian
 *   NIfTI-1, qform     quatern_b/c/d, qoffset, pixdim[0] = qfac: -1 for
 *                      the left-handed orders, which no rotation reaches
 *   NRRD, LPS          space: left-posterior-superior, space directions
 *                      and space origin in LPS
 *   NRRD, RAS          the same in space: RAS
 *   MetaImage, matrix  TransformMatrix (one axis's unit direction per
 *                      three numbers), Offset, both in ITK's LPS world;
 *                      AnatomicalOrientation too, as ITK writes it
 *   MetaImage, code    AnatomicalOrientation and Offset alone
 *
 * The spacings and the origin are exact in float32, so the sform, which
 * NIfTI stores as floats, gives back the very matrix. A qform's rotation
 * comes back from a quaternion, whose components for a turn by 90
 * degrees are 1/sqrt(2), inexact in float: those orders' matrices are
 * compared with a tolerance, their pictures to the byte (test_qform_orders).
 * Six headers times 48 orders: 288 files, each rendered twice.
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
#include "volfiles.h"

#define NV ((size_t)PH_NX * PH_NY * PH_NZ)

static const double spacing[3] = {1.0, 1.25, 0.75};
static const double origin[3] = {-20.0, 31.5, -7.25};

typedef enum {
    NIFTI_SFORM,
    NIFTI_QFORM,
    NRRD_LPS,
    NRRD_RAS,
    META_MATRIX,
    META_CODE,
    KINDS
} file_kind;

static const char *const kind_name[KINDS] = {
    "NIfTI sform", "NIfTI qform", "NRRD LPS", "NRRD RAS", "MetaImage matrix", "MetaImage code",
};

/* ---- writers -------------------------------------------------------------- */

/* An attached NRRD header, its vectors in LPS (lps) or RAS. */
static void nrrd_header(char *h, size_t size, const sw_volume_desc *d, unsigned k, int lps)
{
    const double sign = lps ? -1.0 : 1.0;
    double u[3];
    unsigned c;
    int n = snprintf(h, size,
                     "NRRD0004\n# the phantom in storage order %u\ntype: uchar\ndimension: "
                     "3\nspace: %s\nsizes: %u %u %u\nspace directions:",
                     k, lps ? "left-posterior-superior" : "RAS", d->dims[0], d->dims[1],
                     d->dims[2]);
    for (c = 0; c < 3; c++) {
        ph_direction(d, c, u);
        n += snprintf(h + n, size - (size_t)n, " (%.17g,%.17g,%.17g)",
                      sign * u[0] * d->spacing[c] + 0.0, sign * u[1] * d->spacing[c] + 0.0,
                      u[2] * d->spacing[c]);
    }
    snprintf(h + n, size - (size_t)n,
             "\nkinds: domain domain domain\nencoding: raw\nspace origin: "
             "(%.17g,%.17g,%.17g)\n\n",
             sign * d->world_from_index[0][3], sign * d->world_from_index[1][3],
             d->world_from_index[2][3]);
}

/* A MetaImage header with the data LOCAL, as ITK writes one: the
   directions and the offset in LPS, AnatomicalOrientation naming the
   side each axis comes from; with matrix 0, no TransformMatrix. */
static void meta_header(char *h, size_t size, const sw_volume_desc *d, int matrix)
{
    static const char from_plus[3] = {'L', 'P', 'I'}, from_minus[3] = {'R', 'A', 'S'};
    char code[4] = "???";
    double u[3];
    unsigned c, w;
    int n = snprintf(h, size,
                     "ObjectType = Image\nNDims = 3\nBinaryData = True\n"
                     "BinaryDataByteOrderMSB = False\nCompressedData = False\n");
    if (matrix) {
        n += snprintf(h + n, size - (size_t)n, "TransformMatrix =");
        for (c = 0; c < 3; c++) {
            ph_direction(d, c, u);
            n += snprintf(h + n, size - (size_t)n, " %.17g %.17g %.17g", -u[0] + 0.0,
                          -u[1] + 0.0, u[2]);
        }
        n += snprintf(h + n, size - (size_t)n, "\n");
    }
    for (c = 0; c < 3; c++) {
        ph_direction(d, c, u);
        for (w = 0; w < 3; w++)
            if (u[w] != 0)
                code[c] = u[w] > 0 ? from_plus[w] : from_minus[w];
    }
    snprintf(h + n, size - (size_t)n,
             "Offset = %.17g %.17g %.17g\nCenterOfRotation = 0 0 0\n"
             "AnatomicalOrientation = %s\nElementSpacing = %.17g %.17g %.17g\n"
             "DimSize = %u %u %u\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n",
             -d->world_from_index[0][3] + 0.0, -d->world_from_index[1][3] + 0.0,
             d->world_from_index[2][3], code, d->spacing[0], d->spacing[1], d->spacing[2],
             d->dims[0], d->dims[1], d->dims[2]);
}

/* The phantom in order k, written as a file of this kind; its path. */
static const char *write_phantom(const char *dir, file_kind kind, unsigned k, sw_volume_desc *d)
{
    static const char *const ext[KINDS] = {"nii", "nii", "nrrd", "nrrd", "mha", "mha"};
    uint8_t *s = ph_stored(k, spacing, origin, d), *file;
    char name[64], text[2048];
    const char *path;
    snprintf(name, sizeof(name), "k%u_o%02u.%s", (unsigned)kind, k, ext[kind]);
    if (kind == NIFTI_SFORM || kind == NIFTI_QFORM) {
        file = malloc(352 + NV);
        assert_non_null(file);
        ph_nifti_file(file, d, s, kind == NIFTI_QFORM,
                      k % 2 ? SW_BIG_ENDIAN : SW_LITTLE_ENDIAN);
        path = tu_path(dir, name);
        assert_int_equal(tu_write_file(path, file, 352 + NV), 0);
        free(file);
    } else {
        if (kind == NRRD_LPS || kind == NRRD_RAS)
            nrrd_header(text, sizeof(text), d, k, kind == NRRD_LPS);
        else
            meta_header(text, sizeof(text), d, kind == META_MATRIX);
        path = vf_write_parts(dir, name, text, s, NV);
    }
    free(s);
    return path;
}

/* ---- the comparisons ---------------------------------------------------- */

/* How every order of one kind compared with the RAS copy: the worst
   matrix entry, and for each view the worst byte and the most bytes that
   differ, over the orders whose matrix came back exact and over those it
   came back rounded. */
typedef struct comparison {
    double matrix;
    unsigned rounded_orders;
    unsigned worst[2][2]; /* [rounded][view] */
    size_t bytes[2][2];
} comparison;

static comparison check_kind(const char *dir, file_kind kind)
{
    sw_transfer *tf = ph_colours();
    sw_volume_desc rd;
    sw_volume *ras;
    sw_view views[2];
    uint8_t *want[2], *s = ph_stored(0, spacing, origin, &rd);
    comparison cmp;
    unsigned k, i;

    memset(&cmp, 0, sizeof(cmp));
    assert_int_equal(sw_volume_create(ctx, &rd, s, &ras), SW_OK);
    free(s);
    sw_view_init(&views[0]);
    sw_view_init(&views[1]);
    views[1].azimuth = 35;
    views[1].elevation = -20;
    for (i = 0; i < 2; i++)
        want[i] = ph_render(ras, tf, &views[i]);
    for (k = 0; k < 48; k++) {
        sw_volume_desc d;
        const char *path = write_phantom(dir, kind, k, &d);
        sw_file_info info;
        sw_volume *v = NULL;
        double dm = 0;
        unsigned r, c;
        int rounded;
        if (sw_volume_open(ctx, path, NULL, &v, &info) != SW_OK)
            fail_msg("%s order %u: %s", kind_name[kind], k, sw_context_error(ctx));
        assert_true(info.oriented);
        for (r = 0; r < 3; r++)
            for (c = 0; c < 4; c++)
                dm = fmax(dm, fabs(info.world_from_index[r][c] - d.world_from_index[r][c]));
        cmp.matrix = fmax(cmp.matrix, dm);
        /* a quaternion's square root and normalising round in the last
           bit of a double; float32 rounds far above that */
        rounded = dm > 1e-15;
        cmp.rounded_orders += (unsigned)rounded;
        for (i = 0; i < 2; i++) {
            uint8_t *got = ph_render(v, tf, &views[i]);
            unsigned where, worst = ph_worst(got, want[i], &where), j;
            size_t n = 0;
            for (j = 0; j < PH_SIZE * PH_SIZE * 4; j++)
                n += got[j] != want[i][j];
            if (worst > 0)
                print_message("%s order %2u view %u: matrix off by %.3g, %zu bytes by up to "
                              "%u (at %u)\n",
                              kind_name[kind], k, i, dm, n, worst, where);
            if (worst > cmp.worst[rounded][i])
                cmp.worst[rounded][i] = worst;
            if (n > cmp.bytes[rounded][i])
                cmp.bytes[rounded][i] = n;
            free(got);
        }
        sw_volume_destroy(v);
        remove(path);
    }
    for (i = 0; i < 2; i++)
        free(want[i]);
    sw_volume_destroy(ras);
    sw_transfer_destroy(tf);
    return cmp;
}

static void test_exact_orders(void **state)
{
    static const file_kind kinds[] = {NIFTI_SFORM, NRRD_LPS, NRRD_RAS, META_MATRIX, META_CODE};
    size_t i;
    for (i = 0; i < sizeof(kinds) / sizeof(kinds[0]); i++) {
        const comparison c = check_kind(*state, kinds[i]);
        if (c.matrix != 0 || c.worst[0][0] != 0 || c.worst[0][1] != 0)
            fail_msg("%s: some order differs from the RAS copy (matrix by %g, pixels by %u "
                     "and %u)",
                     kind_name[kinds[i]], c.matrix, c.worst[0][0], c.worst[0][1]);
    }
}

/* The qform orders whose quaternion has a component 1/sqrt(2) (12 of
   the 48) come back from float32 with their rotation off by a few times
   1e-8. Their pictures are the RAS copy's all the same, to the byte, also
   seen straight along an index axis (the default view), where two-sided
   shading would flip the light of normals lying in the picture's plane
   at such noise if it did not count nearly perpendicular ones as facing
   the viewer (shade.c). */
static void test_qform_orders(void **state)
{
    const comparison c = check_kind(*state, NIFTI_QFORM);
    print_message("qform: %u orders rounded, matrices within %.3g; exact orders within %u and "
                  "%u, rounded ones within %u (%zu bytes) and %u (%zu bytes)\n",
                  c.rounded_orders, c.matrix, c.worst[0][0], c.worst[0][1], c.worst[1][0],
                  c.bytes[1][0], c.worst[1][1], c.bytes[1][1]);
    assert_true(c.matrix < 1e-7);
    assert_int_equal(c.worst[0][0], 0);
    assert_int_equal(c.worst[0][1], 0);
    assert_int_equal(c.worst[1][0], 0);
    assert_int_equal(c.worst[1][1], 0);
}

/* The RAS copy's pictures are the right way round: seen from in front
   (the default), superior is up and the patient's left on the image's
   right, as a radiologist sees a patient facing them. */
static void test_ras_copy_faces_the_viewer(void **state)
{
    sw_transfer *tf = ph_colours();
    sw_volume_desc d;
    sw_volume *v;
    sw_view view;
    uint8_t *img, *s = ph_stored(0, spacing, origin, &d);
    double x, y;
    (void)state;
    assert_int_equal(sw_volume_create(ctx, &d, s, &v), SW_OK);
    free(s);
    sw_view_init(&view);
    img = ph_render(v, tf, &view);
    assert_true(ph_colour_at(img, 2, &x, &y) > 5); /* blue: superior */
    assert_true(y < PH_SIZE / 2 - 8);
    assert_true(ph_colour_at(img, 0, &x, &y) > 10); /* red: left */
    assert_true(x > PH_SIZE / 2 + 8);
    free(img);
    sw_volume_destroy(v);
    sw_transfer_destroy(tf);
}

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ras_copy_faces_the_viewer),
        cmocka_unit_test_setup_teardown(test_exact_orders, setup, teardown),
        cmocka_unit_test_setup_teardown(test_qform_orders, setup, teardown),
    };
    return cmocka_run_group_tests(tests, tu_context_setup, tu_context_teardown);
}
