/*
 * test_nibabel.c - NIfTI geometry against an independent writer and
 * reader: nibabel (Debian's python3-nibabel) writes files from affines
 * (sforms, qforms alone, left-handed qforms with qfac -1, oblique and
 * sheared sforms) and prints the affine it reads back from each; the
 * index-to-world matrix sw_volume_open finds must be the same. nibabel
 * pulls in numpy and scipy, too heavy for the default set-up, so the test
 * is skipped where python3-nibabel is not installed
 * (`apt-get install --no-install-recommends python3-nibabel` runs it).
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

#include "testctx.h"
#include "testutil.h"

#define PYTHON "/usr/bin/python3"

/* Writes DIR/case_N.nii for each case and prints "N a00 a01 ... a23",
   the affine nibabel reads back (its best affine: sform, else qform). */
static const char script[] =
    "import sys, numpy as np, nibabel as nib\n"
    "d = sys.argv[1]\n"
    "def rot(ax, deg):\n"
    "    a = np.radians(deg); c, s = np.cos(a), np.sin(a)\n"
    "    m = np.eye(3); i, j = [(1, 2), (2, 0), (0, 1)][ax]\n"
    "    m[i, i] = c; m[i, j] = -s; m[j, i] = s; m[j, j] = c\n"
    "    return m\n"
    "cases = []\n"
    "def add(lin, org, sform, qform):\n"
    "    a = np.eye(4); a[:3, :3] = lin; a[:3, 3] = org\n"
    "    cases.append((a, sform, qform))\n"
    "S = np.diag([0.9, 1.1, 2.5])\n"
    "add(S, [10, -20, 30], 1, 0)\n"
    "add(rot(2, 20) @ rot(0, 20) @ S, [-5, 7, 3], 2, 0)\n"
    "add(rot(2, 20) @ rot(0, 20) @ S, [-5, 7, 3], 0, 1)\n"
    "add(np.diag([-1, 1, 1]) @ rot(1, 30) @ S, [1, 2, 3], 0, 1)\n"
    "add(np.array([[0, 0, -1.5], [-2, 0, 0], [0, 1, 0]]), [4, 5, 6], 0, 2)\n"
    "add(np.array([[1, 0, 0], [0, 1, 0.4], [0, 0, 1.2]]), [0, 0, 0], 1, 0)\n"
    "data = (np.arange(4 * 5 * 6) % 200).reshape((4, 5, 6), order='F').astype(np.uint8)\n"
    "for n, (a, sform, qform) in enumerate(cases):\n"
    "    img = nib.Nifti1Image(data, None)\n"
    "    if qform: img.set_qform(a, code=qform)\n"
    "    else: img.set_qform(None, code=0)\n"
    "    if sform: img.set_sform(a, code=sform)\n"
    "    else: img.set_sform(None, code=0)\n"
    "    nib.save(img, '%s/case_%d.nii' % (d, n))\n"
    "    back = nib.load('%s/case_%d.nii' % (d, n)).affine\n"
    "    print(n, ' '.join('%.9g' % v for v in back[:3].ravel()))\n";

static void test_nibabel_affines(void **state)
{
    char *out = NULL, *err = NULL, *line, *save = NULL;
    const char *dir;
    char *argv[5];
    int status, cases = 0;
    (void)state;
    argv[0] = (char *)PYTHON;
    argv[1] = (char *)"-c";
    argv[2] = (char *)"import nibabel";
    argv[3] = NULL;
    if (!tu_exists(PYTHON) || tu_run(argv, &out, &err) != 0) {
        free(out);
        free(err);
        skip(); /* no nibabel here */
    }
    free(out);
    free(err);
    dir = tu_tmpdir();
    argv[2] = (char *)script;
    argv[3] = (char *)dir;
    argv[4] = NULL;
    status = tu_run(argv, &out, &err);
    if (status != 0)
        fail_msg("nibabel's writer failed (%d): %s", status, err);
    for (line = strtok_r(out, "\n", &save); line != NULL; line = strtok_r(NULL, "\n", &save)) {
        double want[12];
        char path[4096];
        sw_volume *v;
        sw_file_info info;
        int n, k, used;
        assert_int_equal(sscanf(line, "%d%n", &n, &used), 1);
        for (k = 0; k < 12; k++) {
            int more;
            assert_int_equal(sscanf(line + used, "%lf%n", &want[k], &more), 1);
            used += more;
        }
        snprintf(path, sizeof(path), "%s/case_%d.nii", dir, n);
        assert_int_equal(sw_volume_open(ctx, path, NULL, &v, &info), SW_OK);
        assert_true(info.oriented);
        for (k = 0; k < 12; k++)
            if (fabs(info.world_from_index[k / 4][k % 4] - want[k]) >
                1e-5 * (1 + fabs(want[k])))
                fail_msg("case %d (%s): entry (%d,%d) is %.9g, nibabel reads %.9g", n,
                         info.orientation_source, k / 4, k % 4,
                         info.world_from_index[k / 4][k % 4], want[k]);
        print_message("case %d: %s agrees with nibabel\n", n, info.orientation_source);
        sw_volume_destroy(v);
        cases++;
    }
    assert_int_equal(cases, 6);
    free(out);
    free(err);
    tu_rmtree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nibabel_affines),
    };
    return cmocka_run_group_tests(tests, tu_context_setup, tu_context_teardown);
}
