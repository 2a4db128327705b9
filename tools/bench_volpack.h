/*
 * bench_volpack.h - the benchmark's view of Lacroute's VolPack: one
 * classified volume rendered as shearwarp would render it. Kept apart so
 * that volpack.h is seen by one file only (bench_volpack.c).
 */
#ifndef BENCH_VOLPACK_H
#define BENCH_VOLPACK_H

#include <stddef.h>
#include <stdint.h>

/*
 * The classification and shading both renderers are given. Ramps are
 * piecewise linear through integer points, as VolPack's vpRamp draws them:
 * density 0..255 -> opacity, gradient magnitude 0..221 (data units per
 * voxel, central differences, rounded) -> opacity factor.
 */
#define BENCH_MAX_RAMP 8
typedef struct bench_ramp {
    unsigned count;
    int x[BENCH_MAX_RAMP];
    float y[BENCH_MAX_RAMP];
} bench_ramp;

typedef struct bench_look {
    bench_ramp density, gradient;
    double min_opacity, max_opacity;
    double ambient, diffuse, specular, shininess;
    double light[3]; /* towards the light, eye space: x right, y up, z to viewer */
} bench_look;

/* VolPack's example look (examples/volume.h, rendervolume.c): material,
   light, opacity limits and gradient ramp; no density ramp yet. */
bench_look bench_example_look(void);

typedef struct bench_vp bench_vp;

/*
 * Compute normals and gradients, classify (three run-length encodings)
 * and prepare an RGB image of width x height. density holds
 * dims[0]*dims[1]*dims[2] samples, x fastest; it is not kept. Returns 0,
 * or -1 with a message in err.
 */
int bench_vp_create(const uint8_t *density, const uint32_t dims[3], const bench_look *look,
                    uint32_t width, uint32_t height, bench_vp **out, double *normals_ms,
                    double *classify_ms, char *err, size_t errlen);

/* Render one view (shearwarp's sw_view angles, zoom 1) into rgb, 3 bytes
   a pixel, top row first, width * 3 bytes a row. Includes the per-view
   shading table. Returns 0 or -1 with a message in err. */
int bench_vp_render(bench_vp *vp, double azimuth, double elevation, uint8_t *rgb, char *err,
                    size_t errlen);

/* The same view with the volume first moved by shift[a] voxels along its
   axis a, and the picture then by pixel_shift[0] pixels right and
   pixel_shift[1] down. VolPack centres the volume on voxel index n/2 (its
   prematrix, vp_view.c), where shearwarp centres it on (n - 1)/2, and its
   pixel centres lie half a pixel up and left of shearwarp's: shift 0.5 on
   every axis and pixel_shift -0.5, -0.5 draw every voxel where shearwarp
   does (tools/quality.c measures the residue on a ball). */
int bench_vp_render_shifted(bench_vp *vp, double azimuth, double elevation,
                            const double shift[3], const double pixel_shift[2], uint8_t *rgb,
                            char *err, size_t errlen);

/* Bytes of the three classified (run-length encoded) copies, as VolPack
   reports them (VP_VIEW_X_SIZE + VP_VIEW_Y_SIZE + VP_VIEW_Z_SIZE). */
uint64_t bench_vp_classified_bytes(const bench_vp *vp);

/* Bytes of VolPack's raw voxel array (normal, density, gradient). */
uint64_t bench_vp_raw_bytes(const bench_vp *vp);

void bench_vp_destroy(bench_vp *vp);

#endif
