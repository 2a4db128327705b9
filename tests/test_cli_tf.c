/*
 * test_cli_tf.c - the shearwarp program's transfer functions from
 * elsewhere, as a user meets them: --preset (and list), a 3D Slicer .vp
 * through --tf, --colormap, and --save-tf, whose file --tf reads back to
 * the same picture.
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

#include "cli_run.h"
#include "testutil.h"

#define N 32

/* CT-Bone as 3D Slicer saves it (vtkMRMLVolumePropertyStorageNode's
   nine lines; the numbers of Slicer's presets.xml). */
static const char ct_bone_vp[] =
    "1\n1\n0.9\n0.1\n0.2\n10\n"
    "8 -3024 0 -16.4458 0 641.385 0.715686 3071 0.705882\n"
    "4 0 1 255 1\n"
    "16 -3024 0 0 0 -16.4458 0.729412 0.254902 0.301961 641.385 0.905882 0.815686 "
    "0.552941 3071 1 1 1\n";

typedef struct paths {
    char dir[512], ct[600], a[600], b[600], c[600], tf[600], vp[600];
} paths;

/* A CT of a head-like phantom in Hounsfield units, 0.8 mm voxels: air
   -1000, a ball of soft tissue 40, a shell of bone 700 inside its skin. */
static void write_phantom(const char *path)
{
    static int16_t v[N * N * N];
    char header[256];
    FILE *f;
    int x, y, z, n;

    for (z = 0; z < N; z++)
        for (y = 0; y < N; y++)
            for (x = 0; x < N; x++) {
                const double r = sqrt((x - 15.5) * (x - 15.5) + (y - 15.5) * (y - 15.5) +
                                      (z - 15.5) * (z - 15.5) * 1.3);
                v[(z * N + y) * N + x] = (int16_t)(r > 14   ? -1000
                                                   : r > 12 ? 40
                                                   : r > 10 ? 700
                                                            : 30);
            }
    n = snprintf(header, sizeof(header),
                 "NRRD0004\ntype: short\ndimension: 3\nsizes: %d %d %d\n"
                 "spacings: 0.8 0.8 0.8\nendian: little\nencoding: raw\n\n",
                 N, N, N);
    f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(header, 1, (size_t)n, f), (size_t)n);
    assert_int_equal(fwrite(v, sizeof(v), 1, f), 1);
    assert_int_equal(fclose(f), 0);
}

static void make_paths(paths *p, const char *dir)
{
    snprintf(p->dir, sizeof(p->dir), "%s", dir);
    snprintf(p->ct, sizeof(p->ct), "%s/ct.nrrd", dir);
    snprintf(p->a, sizeof(p->a), "%s/a.png", dir);
    snprintf(p->b, sizeof(p->b), "%s/b.png", dir);
    snprintf(p->c, sizeof(p->c), "%s/c.png", dir);
    snprintf(p->tf, sizeof(p->tf), "%s/saved.tf", dir);
    snprintf(p->vp, sizeof(p->vp), "%s/CT-Bone.vp", dir);
    write_phantom(p->ct);
    assert_int_equal(tu_write_file(p->vp, ct_bone_vp, strlen(ct_bone_vp)), 0);
}

static void run_ok(cli_result r)
{
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
    cli_done(&r);
}

/* A preset renders; its .vp through --tf is the same picture; saved and
   read back, too; --shading beats the preset's. */
static void test_preset_vp_and_save(void **state)
{
    paths p;
    char *saved;
    size_t len;

    make_paths(&p, *state);
    run_ok(cli_run(p.ct, "--preset", "CT-Bone", "--size", "64x64", "--azimuth", "30", "-o", p.a,
                   "--save-tf", p.tf, NULL));
    cli_check_png_size(p.a, 64, 64);
    run_ok(cli_run(p.ct, "--tf", p.vp, "--size", "64x64", "--azimuth", "30", "-o", p.b, NULL));
    assert_true(cli_same_pixels(p.a, p.b));
    run_ok(cli_run(p.ct, "--tf", p.tf, "--size", "64x64", "--azimuth", "30", "-o", p.b, NULL));
    assert_true(cli_same_pixels(p.a, p.b));
    /* the saved file: converted points, the preset's shading */
    saved = cli_read_bytes(p.tf, &len);
    assert_true(cli_contains(saved, len, "\nopacity 641.38499999999999 "));
    assert_true(cli_contains(saved, len, "\nshading on\nmaterial 0.10000000000000001 0.90000"));
    free(saved);
    /* the user's --shading and --material win over the preset's */
    run_ok(cli_run(p.ct, "--preset", "CT-Bone", "--size", "64x64", "--azimuth", "30",
                   "--shading", "off", "-o", p.b, NULL));
    assert_false(cli_same_pixels(p.a, p.b));
    run_ok(cli_run(p.ct, "--tf", p.vp, "--size", "64x64", "--azimuth", "30", "--shading", "off",
                   "-o", p.c, NULL));
    assert_true(cli_same_pixels(p.b, p.c));
    run_ok(cli_run(p.ct, "--preset", "ct-bone", "--size", "64x64", "--azimuth", "30",
                   "--material", "0.1,0.9,0.2,10", "-o", p.c, NULL));
    assert_true(cli_same_pixels(p.a, p.c));
    run_ok(cli_run(p.ct, "--preset", "CT-Bone", "--size", "64x64", "--azimuth", "30",
                   "--material", "0.5,0.5,0,1", "-o", p.c, NULL));
    assert_false(cli_same_pixels(p.a, p.c));
}

/* The defaults are saved too: the default ramp, the demo's function. */
static void test_save_defaults(void **state)
{
    paths p;
    cli_result r;
    make_paths(&p, *state);
    run_ok(cli_run(p.ct, "--size", "48x48", "-o", p.a, "--save-tf", p.tf, NULL));
    run_ok(cli_run(p.ct, "--size", "48x48", "--tf", p.tf, "-o", p.b, NULL));
    assert_true(cli_same_pixels(p.a, p.b));
    run_ok(cli_run("--demo", "--size", "48x48", "-o", p.a, "--save-tf", p.tf, NULL));
    run_ok(cli_run("--demo", "--size", "48x48", "--tf", p.tf, "-o", p.b, NULL));
    assert_true(cli_same_pixels(p.a, p.b));
    /* standard output, and a device written in place */
    r = cli_run("--demo", "--size", "16x16", "-o", p.a, "--save-tf", "-", NULL);
    assert_int_equal(r.status, 0);
    assert_true(strncmp(r.out, "# shearwarp transfer function", 29) == 0);
    assert_non_null(strstr(r.out, "\nopacity 246 1\n"));
    assert_non_null(strstr(r.out,
                           "\nshading on\nmaterial 0.20000000000000001 0.69999999999999996 "
                           "0.29999999999999999 20\n"));
    cli_done(&r);
    run_ok(cli_run("--demo", "--size", "16x16", "-o", p.a, "--save-tf", "/dev/null", NULL));
    /* --window, a colour map */
    run_ok(cli_run(p.ct, "--size", "48x48", "--window", "800", "--level", "300", "--colormap",
                   "inferno", "-o", p.a, "--save-tf", p.tf, NULL));
    run_ok(cli_run(p.ct, "--size", "48x48", "--tf", p.tf, "-o", p.b, NULL));
    assert_true(cli_same_pixels(p.a, p.b));
}

static void test_colormap(void **state)
{
    paths p;
    cli_result r;
    make_paths(&p, *state);
    run_ok(cli_run(p.ct, "--preset", "CT-Bone", "--size", "48x48", "-o", p.a, NULL));
    run_ok(cli_run(p.ct, "--preset", "CT-Bone", "--colormap", "viridis", "--size", "48x48",
                   "-o", p.b, NULL));
    assert_false(cli_same_pixels(p.a, p.b));
    /* the default range is where the opacity rises: -16.4458..641.385 */
    run_ok(cli_run(p.ct, "--preset", "CT-Bone", "--colormap", "viridis,-16.4458,641.385",
                   "--size", "48x48", "-o", p.c, NULL));
    assert_true(cli_same_pixels(p.b, p.c));
    r = cli_run("--colormap", "list", NULL);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, "grey\nviridis\nmagma\ninferno\nplasma\ncividis\nturbo\nhot\n"
                               "cool-to-warm\n");
    cli_done(&r);
    r = cli_run(p.ct, "--colormap", "jet", "-o", p.a, NULL);
    cli_assert_error(&r, 64, "--colormap 'jet': no such colour map (--colormap list names");
    cli_done(&r);
    r = cli_run(p.ct, "--colormap", "hot,5,1", "-o", p.a, NULL);
    cli_assert_error(&r, 64, "--colormap 'hot,5,1': expected NAME or NAME,LO,HI with LO < HI");
    cli_done(&r);
}

static void test_preset_list_and_errors(void **state)
{
    paths p;
    cli_result r;
    make_paths(&p, *state);
    r = cli_run("--preset", "list", NULL);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "\nCT-Bone "));
    assert_non_null(strstr(r.out, "\nMR-Default "));
    assert_true(strncmp(r.out, "CT-AAA ", 7) == 0);
    cli_done(&r);
    r = cli_run(p.ct, "--preset", "CT-Bonez", "-o", p.a, NULL);
    cli_assert_error(&r, 64, "--preset 'CT-Bonez': no such preset (--preset list names the");
    cli_done(&r);
    r = cli_run(p.ct, "--preset", "CT-Bone", "--tf", p.vp, "-o", p.a, NULL);
    cli_assert_error(&r, 64, "--preset is a transfer function: give it, --tf or");
    cli_done(&r);
    /* a .tf that is a .vp: both named, nothing written */
    snprintf(p.tf, sizeof(p.tf), "%s/bone.tf", p.dir);
    assert_int_equal(tu_write_file(p.tf, ct_bone_vp, strlen(ct_bone_vp)), 0);
    r = cli_run(p.ct, "--tf", p.tf, "-o", p.a, NULL);
    cli_assert_error(&r, 65,
                     "bone.tf: named .tf, a shearwarp transfer function, but its "
                     "content is a 3D Slicer volume property; rename it");
    cli_done(&r);
    assert_false(tu_exists(p.a));
    /* an image that cannot be written: no saved transfer function either */
    snprintf(p.c, sizeof(p.c), "%s/missing/c.png", p.dir);
    snprintf(p.tf, sizeof(p.tf), "%s/saved.tf", p.dir);
    r = cli_run(p.ct, "--preset", "CT-Bone", "-o", p.c, "--save-tf", p.tf, NULL);
    assert_int_equal(r.status, 73);
    cli_done(&r);
    assert_false(tu_exists(p.tf));
    assert_int_equal(tu_count_entries(p.dir), 3); /* ct.nrrd, CT-Bone.vp, bone.tf */
    /* --save-tf where it cannot be: no image either */
    snprintf(p.tf, sizeof(p.tf), "%s/no/such/dir/x.tf", p.dir);
    r = cli_run(p.ct, "--preset", "CT-Bone", "-o", p.a, "--save-tf", p.tf, NULL);
    assert_int_equal(r.status, 73);
    assert_non_null(strstr(r.err, "no/such/dir/x.tf"));
    cli_done(&r);
    assert_false(tu_exists(p.a));
}

/* A label atlas is drawn in its labels' colours: nothing to save or to
   colour by a map, and nothing written (--quiet: the one line of the
   refusal). */
static void test_labels_refused(void **state)
{
    static const char aal[] = "/usr/share/mricron/templates/aal.nii.gz";
    paths p;
    cli_result r;

    if (!tu_exists(aal))
        skip();
    make_paths(&p, *state);
    r = cli_run(aal, "--quiet", "--size", "32x32", "-o", p.a, "--save-tf", p.tf, NULL);
    cli_assert_error(&r, 64,
                     "--save-tf: /usr/share/mricron/templates/aal.nii.gz is drawn as "
                     "labels, each in its own colour, with no transfer function");
    cli_done(&r);
    assert_false(tu_exists(p.a));
    assert_false(tu_exists(p.tf));
    r = cli_run(aal, "--quiet", "--size", "32x32", "-o", p.a, "--colormap", "hot", NULL);
    cli_assert_error(&r, 64, "--colormap: /usr/share/mricron/templates/aal.nii.gz is drawn");
    cli_done(&r);
    assert_false(tu_exists(p.a));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_preset_vp_and_save, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_save_defaults, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_colormap, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_preset_list_and_errors, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_labels_refused, cli_setup, cli_teardown),
    };
    return cmocka_run_group_tests_name("cli_tf", tests, NULL, NULL);
}
