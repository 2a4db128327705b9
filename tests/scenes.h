/*
 * scenes.h - what the render suites (test_render_*.c) share: test volumes
 * and transfer functions, a frame rendered in one call, the difference of
 * two images, and the check of a frame against the reference ray caster
 * within a stated tolerance. Everything uses the suites' one context
 * (testctx.h) and fails the test on an error.
 */
#ifndef SW_SCENES_H
#define SW_SCENES_H

#include <stddef.h>
#include <stdint.h>

#include "shearwarp.h"

/* A ball of value `inside` and radius r (physical units), its edge a
   linear ramp `edge` units wide centred on r; n voxels a side. */
sw_volume *sc_ball(uint32_t n, double r, double inside, const double spacing[3], double edge);
/* Smooth blobs of different values: colour changes, opacity changes and
   soft surfaces, for the shaded comparisons. */
sw_volume *sc_blobs(uint32_t n);
/* The blobs' transfer function. */
sw_transfer *sc_blob_tf(void);
/* A uniform translucent material: value 200 has opacity `alpha`. */
sw_transfer *sc_uniform_tf(double alpha);
/* Noisy tissue: a ball of radius 0.4 n about the centre of an n^3 uint8
   volume, its voxels 120..180 by a fixed pseudo-random sequence, 0
   outside; what a clipping plane cuts through in the capping tests. */
sw_volume *sc_noisy_ball(uint32_t n);
/* A renderer of vol for value projections: it keeps the values above
   floor_level (NaN: the background level), on `threads` threads. */
sw_renderer *sc_values_renderer(const sw_volume *vol, double floor_level, unsigned threads);

/* A renderer's options and its frames', as the suites set them together. */
typedef struct sc_options {
    sw_renderer_options made_for;
    sw_render_options frame;
} sc_options;

/* Both at their _init defaults. */
void sc_options_init(sc_options *o);

/* A renderer of vol made for o->made_for and drawing with o->frame (tf
   or labels, the other NULL); the status of the first call that fails,
   with *out NULL. */
sw_status sc_create(sw_context *c, const sw_volume *vol, const sw_transfer *tf,
                    const sc_options *o, sw_renderer **out);
sw_status sc_create_labels(sw_context *c, const sw_volume *vol, const sw_labels *labels,
                           const sc_options *o, sw_renderer **out);

/* A frame of w x h RGBA8 pixels of the view (az, el); malloc'ed. */
uint8_t *sc_render(const sw_volume *vol, const sw_transfer *tf, const sc_options *o, double az,
                   double el, uint32_t w, uint32_t h);
/* The float RGBA of a frame rendered with depth (the kernels' depth
   variants), 4 floats a pixel; malloc'ed. */
float *sc_render_with_depth(const sw_volume *vol, const sw_transfer *tf, const sc_options *o,
                            double az, double el, uint32_t w, uint32_t h);

typedef struct sc_diff {
    int max;     /* largest channel difference, in 1/255       */
    int p99;     /* 99th percentile of the channel differences */
    double mean; /* mean absolute channel difference           */
} sc_diff;

/* The channel differences of two RGBA8 images of npixels pixels. */
sc_diff sc_compare(const uint8_t *a, const uint8_t *b, size_t npixels);

/*
 * Stated tolerances. Shear-warp samples once per slice (spacing d along
 * the ray), reconstructs bilinearly in the slice, and resamples the
 * intermediate image (one pixel a voxel) bilinearly in the warp; the
 * reference samples every 0.05 voxels with trilinear reconstruction and
 * evaluates every pixel centre exactly. The warp interpolates opacity
 * between intermediate pixels, which is exact only where opacity varies
 * slowly, so errors concentrate at silhouettes: each check bounds the mean,
 * the 99th percentile and the maximum of the channel differences (in
 * 1/255), and the bounds are the measured values of this build plus a
 * margin (test output prints the measured ones).
 */
typedef struct sc_tolerance {
    double mean;
    int p99, max;
} sc_tolerance;

extern const sc_tolerance SC_TRANSLUCENT; /* a translucent ball, soft edge */
extern const sc_tolerance SC_SHADED;      /* shaded blobs                  */
extern const sc_tolerance SC_OPAQUE_EDGE; /* an opaque ball                */

/* A 96 x 96 frame of the view (az, el) against the reference ray caster
   (0.05 voxel steps): its mean, 99th percentile and maximum difference
   within tol; the measured ones are printed. */
void sc_check_reference(const sw_volume *vol, const sw_transfer *tf, const sc_options *o,
                        double az, double el, sc_tolerance tol);

#endif /* SW_SCENES_H */
