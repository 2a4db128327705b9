/*
 * test_cli_cuts.c - the shearwarp program's cuts, run as a user would:
 * --crop in the file's voxel indices and --crop-mm in its world give the
 * same picture on a file stored in an order nothing like RAS; --clip
 * over a turntable classifies once (--stats-per-frame); and the refusals,
 * each naming the option, the value and the limit.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_run.h"
#include "phantom.h"
#include "testutil.h"

/* axes y, z, x (order 3 of ph_storage_order's six), x and z reversed */
#define ORDER (8 * 3 + 5)

static const double spacing[3] = {1.0, 1.25, 0.75};
static const double origin[3] = {-20.0, 31.5, -7.25};

/* The phantom in ORDER as dir/phantom.nii (oriented); the path (static). */
static const char *write_phantom(const char *dir, sw_volume_desc *d)
{
    static char path[1024];
    uint8_t *s = ph_stored(ORDER, spacing, origin, d);
    const size_t n = (size_t)d->dims[0] * d->dims[1] * d->dims[2];
    uint8_t *file = malloc(352 + n);
    assert_non_null(file);
    snprintf(path, sizeof(path), "%s", tu_path(dir, "phantom.nii"));
    assert_int_equal(tu_write_file(path, file, ph_nifti_file(file, d, s, 0, SW_LITTLE_ENDIAN)),
                     0);
    free(file);
    free(s);
    return path;
}

static void run_ok(cli_result r)
{
    if (r.status != 0)
        fail_msg("status %d: %s", r.status, r.err);
    cli_done(&r);
}

/* --crop by the file's indices and --crop-mm by the world box around the
   same voxels' centres (a quarter of a voxel more each side) crop alike:
   the file's reversed and permuted axes are followed both ways. */
static void test_crop_mm_is_crop(void **state)
{
    const char *dir = *state;
    char nii[1024], a[1024], b[1024], c[1024], box[128], mm[256];
    sw_volume_desc d;
    uint32_t lo[3], hi[3];
    double wlo[3], whi[3];
    unsigned axis, corner, r;
    snprintf(nii, sizeof(nii), "%s", write_phantom(dir, &d));
    snprintf(a, sizeof(a), "%s", tu_path(dir, "crop.png"));
    snprintf(b, sizeof(b), "%s", tu_path(dir, "crop-mm.png"));
    snprintf(c, sizeof(c), "%s", tu_path(dir, "whole.png"));
    for (axis = 0; axis < 3; axis++) {
        lo[axis] = d.dims[axis] / 6;
        hi[axis] = d.dims[axis] * 2 / 3;
        wlo[axis] = 1e300;
        whi[axis] = -1e300;
    }
    for (corner = 0; corner < 8; corner++)
        for (r = 0; r < 3; r++) {
            double w = d.world_from_index[r][3];
            for (axis = 0; axis < 3; axis++)
                w += d.world_from_index[r][axis] * ((corner >> axis) & 1 ? hi[axis] : lo[axis]);
            wlo[r] = w < wlo[r] ? w : wlo[r];
            whi[r] = w > whi[r] ? w : whi[r];
        }
    snprintf(box, sizeof(box), "%u:%u,%u:%u,%u:%u", lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]);
    snprintf(mm, sizeof(mm), "%.4f:%.4f,%.4f:%.4f,%.4f:%.4f", wlo[0] - 0.19, whi[0] + 0.19,
             wlo[1] - 0.19, whi[1] + 0.19, wlo[2] - 0.19, whi[2] + 0.19);
    run_ok(cli_run(nii, "--size", "64x64", "--azimuth", "30", "--crop", box, "-o", a, NULL));
    run_ok(cli_run(nii, "--size", "64x64", "--azimuth", "30", "--crop-mm", mm, "-o", b, NULL));
    run_ok(cli_run(nii, "--size", "64x64", "--azimuth", "30", "-o", c, NULL));
    assert_true(cli_same_pixels(a, b));
    assert_false(cli_same_pixels(a, c));
}

/* A clipping plane stays with the volume over a turntable, and the
   volume is classified once: every frame's stats give the one
   classification's time. */
static void test_clip_turntable_classifies_once(void **state)
{
    const char *dir = *state;
    char pattern[1024], stats[1024], first[64];
    size_t len, lines = 0;
    char *json, *line;
    snprintf(pattern, sizeof(pattern), "%s", tu_path(dir, "turn_%02d.png"));
    snprintf(stats, sizeof(stats), "%s", tu_path(dir, "stats.jsonl"));
    run_ok(cli_run("--demo", "--quiet", "--size", "48x48", "--turntable", "36", "--clip",
                   "1,0.2,0,60", "--clip", "0,0,-1,-20", "--stats", stats, "--stats-per-frame",
                   "-o", pattern, NULL));
    json = cli_read_bytes(stats, &len);
    first[0] = '\0';
    for (line = strtok(json, "\n"); line != NULL; line = strtok(NULL, "\n")) {
        const char *at = strstr(line, "\"classify_ms\":");
        char value[64];
        size_t n;
        assert_non_null(at);
        n = strcspn(at, ",}");
        assert_true(n < sizeof(value));
        memcpy(value, at, n);
        value[n] = '\0';
        if (lines++ == 0)
            snprintf(first, sizeof(first), "%s", value);
        else
            assert_string_equal(value, first);
    }
    assert_int_equal(lines, 36);
    free(json);
    cli_check_png_size(tu_path(dir, "turn_35.png"), 48, 48);
}

/* Each refusal names the option, what it was given and the limit. */
static void test_refusals(void **state)
{
    static const char *const bad_crop[] = {"1:2,3:4",      "1:2,3:4,5:6,7:8", "5:4,0:1,0:1",
                                           "-1:3,0:1,0:1", "a:b,0:1,0:1",     "0.5:3,0:1,0:1"};
    const char *dir = *state;
    char png[1024];
    size_t i;
    cli_result r;
    snprintf(png, sizeof(png), "%s", tu_path(dir, "x.png"));
    for (i = 0; i < sizeof(bad_crop) / sizeof(bad_crop[0]); i++) {
        r = cli_run("--demo", "--crop", bad_crop[i], "-o", png, NULL);
        cli_assert_error(&r, 64, "--crop '");
        cli_done(&r);
    }
    /* past the volume: the axis, its voxels and its last index */
    r = cli_run("--demo", "--crop", "0:10,0:200,0:10", "-o", png, NULL);
    cli_assert_error(&r, 64, "y runs 0:127 in the demo volume (128 voxels)");
    cli_done(&r);
    r = cli_run("--demo", "--crop", "0:10,0:20,0:10", "--crop-mm", "0:1,0:1,0:1", "-o", png,
                NULL);
    cli_assert_error(&r, 64, "--crop-mm: not with --crop");
    cli_done(&r);
    r = cli_run("--demo", "--crop-mm", "500:600,0:10,0:10", "-o", png, NULL);
    cli_assert_error(&r, 64, "holds no voxel centre of the demo volume along x");
    cli_done(&r);
    r = cli_run("--demo", "--clip", "0,0,0,5", "-o", png, NULL);
    cli_assert_error(&r, 64, "--clip '0,0,0,5': the normal must not be 0,0,0");
    cli_done(&r);
    r = cli_run("--demo", "--clip", "1,0,0", "-o", png, NULL);
    cli_assert_error(&r, 64, "--clip '1,0,0': expected NX,NY,NZ,D");
    cli_done(&r);
    r = cli_run("--demo", "--clip", "1,0,0,1", "--clip", "1,0,0,2", "--clip", "1,0,0,3",
                "--clip", "1,0,0,4", "--clip", "1,0,0,5", "--clip", "1,0,0,6", "--clip",
                "1,0,0,7", "-o", png, NULL);
    cli_assert_error(&r, 64, "--clip '1,0,0,7': at most 6 clipping planes");
    cli_done(&r);
    assert_false(tu_exists(png)); /* nothing half-written */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_crop_mm_is_crop, cli_setup, cli_teardown),
        cmocka_unit_test_setup_teardown(test_clip_turntable_classifies_once, cli_setup,
                                        cli_teardown),
        cmocka_unit_test_setup_teardown(test_refusals, cli_setup, cli_teardown),
    };
    return cmocka_run_group_tests_name("cli_cuts", tests, NULL, NULL);
}
