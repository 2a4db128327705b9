/*
 * reference.h - a slow, obviously correct volume renderer for the tests:
 * a ray caster in double precision that shares no code with the library
 * beyond the public accessors of volumes and transfer functions.
 */
#ifndef SW_REFERENCE_H
#define SW_REFERENCE_H

#include "shearwarp.h"

/*
 * Cast one ray per pixel centre of a width x height image for the view, as
 * the public header defines it, through the volume classified by tf and
 * opts (opacity per smallest voxel spacing; at or below min_opacity a voxel
 * is transparent; shading per opts, two-sided Blinn-Phong with unquantised
 * normals from opts->normals' estimator, each voxel shaded before the
 * interpolation). Reconstruction is trilinear over extinction (-ln(1 - alpha))
 * and extinction-weighted colour, voxels outside the volume being empty;
 * samples are `step` smallest-spacings apart and the exact exponential is
 * used for each. No early termination. Writes premultiplied float RGBA,
 * 4 doubles a pixel. Returns 0 on success.
 */
int reference_render(const sw_volume *vol, const sw_transfer *tf,
                     const sw_render_options *opts, const sw_view *view,
                     uint32_t width, uint32_t height, double step, double *rgba);

/* Premultiplied float RGBA over a background, to 8-bit RGBA, as sw_render
   does. */
void reference_to_rgba8(const double *rgba, uint32_t npixels, const double bg[3],
                        uint8_t *out);

#endif
