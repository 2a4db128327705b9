/*
 * bench_volpack.c - VolPack (Lacroute, 1994), driven through its public
 * API with the classification, shading and views that the benchmark gives
 * shearwarp, so that the two render the same work.
 *
 * Voxel layout given to VolPack (4 bytes):
 *
 *     +--------+--------+--------+
 *     | normal | density| grad   |   normal: 13-bit index (VP_NORM_MAX)
 *     | 2 B    | 1 B    | 1 B    |   grad: |central difference| rounded,
 *     +--------+--------+--------+         0..VP_GRAD_MAX (221 = 255/2*sqrt 3)
 *
 * Only the normal is a shading field (one material, one lookup table), so
 * a classified voxel is the normal plus VolPack's opacity byte: the
 * smallest classified volume VolPack can make for this look.
 *
 * Views. VolPack's object space is the volume centred and scaled so its
 * longest side is 1; eye = VIEW * MODEL * object. shearwarp's eye is
 * R F (voxel - centre), F = diag(1,-1,-1), R = Rz(roll) Rx(elevation)
 * Ry(azimuth), with x right, y up, z towards the viewer and the top row
 * first. Rendering an asymmetric test volume (three spheres of different
 * sizes off centre on x, y and z) with every choice of axis signs, matrix
 * transpose, angle signs and row order, and comparing PSNR, singles out
 * one match: VolPack's eye is F times shearwarp's (y down the stored image,
 * whose first row is the top; z away from the viewer), so
 *
 *     MODEL = F R F,   VIEW = identity,   no row flip,
 *
 * and the light direction given to VolPack is -F l for shearwarp's l
 * (the light's sign differs too: of the same test with the light's axes
 * flipped one by one, -F l scores best; docs/benchmarks.md).
 * The parallel window is the bounding sphere's radius (half the diagonal,
 * in object units) on every side, which is what shearwarp's zoom 1 fits
 * to the image's smaller side.
 */
#include "bench_volpack.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wstrict-prototypes"
#pragma GCC diagnostic ignored "-Wundef"
#include <volpack.h>
#pragma GCC diagnostic pop

#define PI 3.14159265358979323846

typedef struct vp_voxel {
    uint16_t normal;
    uint8_t density;
    uint8_t gradient;
} vp_voxel;

enum { NORMAL_FIELD, DENSITY_FIELD, GRADIENT_FIELD };

struct bench_vp {
    vpContext *vpc;
    vp_voxel *voxels;
    uint64_t raw_bytes;
    uint32_t dims[3];
    uint32_t width, height;
    uint8_t *image; /* VolPack's own buffer, top row first */
    float density_table[VP_SCALAR_MAX + 1];
    float gradient_table[VP_GRAD_MAX + 1];
    float shade_table[(VP_NORM_MAX + 1) * 3];
};

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

static int vp_failed(vpContext *vpc, const char *what, char *err, size_t errlen)
{
    snprintf(err, errlen, "VolPack %s: %s", what, vpGetErrorString(vpGetError(vpc)));
    return -1;
}

/* Run one VolPack call, report which one failed. */
#define VP_TRY(call, what)                                                                     \
    do {                                                                                       \
        if ((call) != VP_OK)                                                                   \
            return vp_failed(vp->vpc, what, err, errlen);                                      \
    } while (0)

static int ramp_table(const bench_ramp *r, int max, float *table)
{
    int x[BENCH_MAX_RAMP];
    float y[BENCH_MAX_RAMP];
    unsigned i;

    if (r->count < 1 || r->count > BENCH_MAX_RAMP)
        return -1;
    memcpy(x, r->x, sizeof(x));
    memcpy(y, r->y, sizeof(y));
    if (x[0] != 0 || x[r->count - 1] != max)
        return -1; /* vpRamp fills only between the first and last point */
    for (i = 0; i <= (unsigned)max; i++)
        table[i] = 0.0f;
    return vpRamp(table, sizeof(float), (int)r->count, x, y) == VP_OK ? 0 : -1;
}

static int setup(bench_vp *vp, const uint8_t *density, const bench_look *look,
                 double *normals_ms, double *classify_ms, char *err, size_t errlen)
{
    const int nx = (int)vp->dims[0], ny = (int)vp->dims[1], nz = (int)vp->dims[2];
    const int n = nx * ny * nz, sz = (int)sizeof(vp_voxel);
    double t0;

    VP_TRY(vpSetVolumeSize(vp->vpc, nx, ny, nz), "vpSetVolumeSize");
    VP_TRY(vpSetVoxelSize(vp->vpc, sz, 3, 1, 2), "vpSetVoxelSize");
    VP_TRY(
        vpSetVoxelField(vp->vpc, NORMAL_FIELD, 2, (int)offsetof(vp_voxel, normal), VP_NORM_MAX),
        "vpSetVoxelField(normal)");
    VP_TRY(vpSetVoxelField(vp->vpc, DENSITY_FIELD, 1, (int)offsetof(vp_voxel, density),
                           VP_SCALAR_MAX),
           "vpSetVoxelField(density)");
    VP_TRY(vpSetVoxelField(vp->vpc, GRADIENT_FIELD, 1, (int)offsetof(vp_voxel, gradient),
                           VP_GRAD_MAX),
           "vpSetVoxelField(gradient)");
    VP_TRY(vpSetRawVoxels(vp->vpc, vp->voxels, (int)vp->raw_bytes, sz, nx * sz, nx * ny * sz),
           "vpSetRawVoxels");

    t0 = now_ms();
    VP_TRY(vpVolumeNormals(vp->vpc, (unsigned char *)density, n, DENSITY_FIELD, GRADIENT_FIELD,
                           NORMAL_FIELD),
           "vpVolumeNormals");
    *normals_ms = now_ms() - t0;

    if (ramp_table(&look->density, VP_SCALAR_MAX, vp->density_table) != 0 ||
        ramp_table(&look->gradient, VP_GRAD_MAX, vp->gradient_table) != 0) {
        snprintf(err, errlen, "VolPack: a ramp must run from 0 to the field's maximum");
        return -1;
    }
    VP_TRY(vpSetClassifierTable(vp->vpc, 0, DENSITY_FIELD, vp->density_table,
                                (int)sizeof(vp->density_table)),
           "vpSetClassifierTable");
    VP_TRY(vpSetClassifierTable(vp->vpc, 1, GRADIENT_FIELD, vp->gradient_table,
                                (int)sizeof(vp->gradient_table)),
           "vpSetClassifierTable");
    VP_TRY(vpSetd(vp->vpc, VP_MIN_VOXEL_OPACITY, look->min_opacity),
           "vpSetd(VP_MIN_VOXEL_OPACITY)");
    t0 = now_ms();
    VP_TRY(vpClassifyVolume(vp->vpc), "vpClassifyVolume");
    *classify_ms = now_ms() - t0;

    VP_TRY(vpSetLookupShader(vp->vpc, 3, 1, NORMAL_FIELD, vp->shade_table,
                             (int)sizeof(vp->shade_table), 0, NULL, 0),
           "vpSetLookupShader");
    VP_TRY(vpSetMaterial(vp->vpc, VP_MATERIAL0, VP_AMBIENT, VP_BOTH_SIDES, look->ambient,
                         look->ambient, look->ambient),
           "vpSetMaterial");
    VP_TRY(vpSetMaterial(vp->vpc, VP_MATERIAL0, VP_DIFFUSE, VP_BOTH_SIDES, look->diffuse,
                         look->diffuse, look->diffuse),
           "vpSetMaterial");
    VP_TRY(vpSetMaterial(vp->vpc, VP_MATERIAL0, VP_SPECULAR, VP_BOTH_SIDES, look->specular,
                         look->specular, look->specular),
           "vpSetMaterial");
    VP_TRY(vpSetMaterial(vp->vpc, VP_MATERIAL0, VP_SHINYNESS, VP_BOTH_SIDES, look->shininess,
                         0.0, 0.0),
           "vpSetMaterial");
    VP_TRY(vpSetLight(vp->vpc, VP_LIGHT0, VP_DIRECTION, -look->light[0], look->light[1],
                      look->light[2]),
           "vpSetLight");
    VP_TRY(vpSetLight(vp->vpc, VP_LIGHT0, VP_COLOR, 1.0, 1.0, 1.0), "vpSetLight");
    VP_TRY(vpEnable(vp->vpc, VP_LIGHT0, 1), "vpEnable(VP_LIGHT0)");

    {
        double ext = 0.0, longest = 0.0, r;
        int a;
        for (a = 0; a < 3; a++)
            if (vp->dims[a] > longest)
                longest = vp->dims[a];
        for (a = 0; a < 3; a++)
            ext += (vp->dims[a] / longest) * (vp->dims[a] / longest);
        r = 0.5 * sqrt(ext);
        VP_TRY(vpCurrentMatrix(vp->vpc, VP_VIEW), "vpCurrentMatrix");
        VP_TRY(vpIdentityMatrix(vp->vpc), "vpIdentityMatrix");
        VP_TRY(vpCurrentMatrix(vp->vpc, VP_PROJECT), "vpCurrentMatrix");
        VP_TRY(vpIdentityMatrix(vp->vpc), "vpIdentityMatrix");
        VP_TRY(vpWindow(vp->vpc, VP_PARALLEL, -r, r, -r, r, -r, r), "vpWindow");
        VP_TRY(vpCurrentMatrix(vp->vpc, VP_MODEL), "vpCurrentMatrix");
    }
    VP_TRY(vpSetImage(vp->vpc, vp->image, (int)vp->width, (int)vp->height, (int)vp->width * 3,
                      VP_RGB),
           "vpSetImage");
    VP_TRY(vpSetd(vp->vpc, VP_MAX_RAY_OPACITY, look->max_opacity),
           "vpSetd(VP_MAX_RAY_OPACITY)");
    return 0;
}

int bench_vp_create(const uint8_t *density, const uint32_t dims[3], const bench_look *look,
                    uint32_t width, uint32_t height, bench_vp **out, double *normals_ms,
                    double *classify_ms, char *err, size_t errlen)
{
    bench_vp *vp;
    uint64_t n = (uint64_t)dims[0] * dims[1] * dims[2];
    int a;

    *out = NULL;
    for (a = 0; a < 3; a++)
        if (dims[a] < 2 || dims[a] > VP_MAX_VOLUME_DIM) {
            snprintf(err, errlen, "VolPack: each side must be 2..%d voxels", VP_MAX_VOLUME_DIM);
            return -1;
        }
    if (n * sizeof(vp_voxel) > 0x7fffffffu) {
        snprintf(err, errlen, "VolPack: %llu voxels exceed its int-sized buffers",
                 (unsigned long long)n);
        return -1;
    }
    vp = calloc(1, sizeof(*vp));
    if (vp == NULL) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    memcpy(vp->dims, dims, sizeof(vp->dims));
    vp->width = width;
    vp->height = height;
    vp->raw_bytes = n * sizeof(vp_voxel);
    vp->voxels = malloc(vp->raw_bytes);
    vp->image = malloc((size_t)width * height * 3);
    vp->vpc = vpCreateContext();
    if (vp->voxels == NULL || vp->image == NULL || vp->vpc == NULL) {
        bench_vp_destroy(vp);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    if (setup(vp, density, look, normals_ms, classify_ms, err, errlen) != 0) {
        bench_vp_destroy(vp);
        return -1;
    }
    *out = vp;
    return 0;
}

/* MODEL = F R F with R = Rx(elevation) Ry(azimuth): conjugating by F keeps
   Rx and turns Ry(a) into Ry(-a). */
static void view_matrix(double azimuth, double elevation, vpMatrix4 m)
{
    double a = -azimuth * (PI / 180.0), e = elevation * (PI / 180.0);
    double ca = cos(a), sa = sin(a), ce = cos(e), se = sin(e);
    double ry[3][3] = {{ca, 0, sa}, {0, 1, 0}, {-sa, 0, ca}};
    double rx[3][3] = {{1, 0, 0}, {0, ce, -se}, {0, se, ce}};
    int r, c, k;

    memset(m, 0, sizeof(vpMatrix4));
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++) {
            double s = 0.0;
            for (k = 0; k < 3; k++)
                s += rx[r][k] * ry[k][c];
            m[r][c] = s;
        }
    m[3][3] = 1.0;
}

int bench_vp_render(bench_vp *vp, double azimuth, double elevation, uint8_t *rgb, char *err,
                    size_t errlen)
{
    vpMatrix4 m;

    view_matrix(azimuth, elevation, m);
    VP_TRY(vpCurrentMatrix(vp->vpc, VP_MODEL), "vpCurrentMatrix");
    VP_TRY(vpSetMatrix(vp->vpc, m), "vpSetMatrix");
    VP_TRY(vpShadeTable(vp->vpc), "vpShadeTable");
    VP_TRY(vpRenderClassifiedVolume(vp->vpc), "vpRenderClassifiedVolume");
    memcpy(rgb, vp->image, (size_t)vp->width * vp->height * 3);
    return 0;
}

int bench_vp_render_shifted(bench_vp *vp, double azimuth, double elevation,
                            const double shift[3], const double pixel_shift[2], uint8_t *rgb,
                            char *err, size_t errlen)
{
    vpMatrix4 m;
    double longest = 0.0, ext = 0.0, r;
    int row, a;

    for (a = 0; a < 3; a++)
        if (vp->dims[a] > longest)
            longest = vp->dims[a];
    for (a = 0; a < 3; a++)
        ext += (vp->dims[a] / longest) * (vp->dims[a] / longest);
    r = 0.5 * sqrt(ext); /* the window's half side, as in setup() */
    /* T_eye MODEL T_object: VIEW is the identity, so eye units are object
       units (longest side 1) and a pixel is 2r / size of them; VolPack's
       eye y runs down the image */
    view_matrix(azimuth, elevation, m);
    for (row = 0; row < 3; row++)
        for (a = 0; a < 3; a++)
            m[row][3] += m[row][a] * shift[a] / longest;
    m[0][3] += pixel_shift[0] * 2.0 * r / vp->width;
    m[1][3] += pixel_shift[1] * 2.0 * r / vp->height;
    VP_TRY(vpCurrentMatrix(vp->vpc, VP_MODEL), "vpCurrentMatrix");
    VP_TRY(vpSetMatrix(vp->vpc, m), "vpSetMatrix");
    VP_TRY(vpShadeTable(vp->vpc), "vpShadeTable");
    VP_TRY(vpRenderClassifiedVolume(vp->vpc), "vpRenderClassifiedVolume");
    memcpy(rgb, vp->image, (size_t)vp->width * vp->height * 3);
    return 0;
}

uint64_t bench_vp_classified_bytes(const bench_vp *vp)
{
    int x = 0, y = 0, z = 0;
    vpGeti(vp->vpc, VP_VIEW_X_SIZE, &x);
    vpGeti(vp->vpc, VP_VIEW_Y_SIZE, &y);
    vpGeti(vp->vpc, VP_VIEW_Z_SIZE, &z);
    return (uint64_t)(unsigned)x + (unsigned)y + (unsigned)z;
}

uint64_t bench_vp_raw_bytes(const bench_vp *vp)
{
    return vp->raw_bytes;
}

void bench_vp_destroy(bench_vp *vp)
{
    if (vp == NULL)
        return;
    if (vp->vpc != NULL)
        vpDestroyContext(vp->vpc);
    free(vp->voxels);
    free(vp->image);
    free(vp);
}

bench_look bench_example_look(void)
{
    bench_look l;
    memset(&l, 0, sizeof(l));
    l.min_opacity = 0.05;
    l.max_opacity = 0.95;
    l.ambient = 0.18;
    l.diffuse = 0.35;
    l.specular = 0.39;
    l.shininess = 10.0;
    l.light[0] = 0.3;
    l.light[1] = 0.3;
    l.light[2] = 1.0;
    l.gradient.count = 4;
    l.gradient.x[0] = 0;
    l.gradient.y[0] = 0.0f;
    l.gradient.x[1] = 5;
    l.gradient.y[1] = 0.0f;
    l.gradient.x[2] = 20;
    l.gradient.y[2] = 1.0f;
    l.gradient.x[3] = 221;
    l.gradient.y[3] = 1.0f;
    return l;
}
