/*
 * phantom.h - a volume whose asymmetry gives its orientation away, for
 * the suites of patient space (test_orient, test_orient_files, the CLI's
 * views). In RAS storage (x towards the patient's right, y anterior, z
 * superior): a grey body, a red ball on the patient's left, a green one
 * in front (anterior) and a blue one on top (superior), each its own size
 * and value, so that a picture's colours say where each side went.
 */
#ifndef SW_PHANTOM_H
#define SW_PHANTOM_H

#include <stddef.h>
#include <stdint.h>

#include "shearwarp.h"

#define PH_NX 40
#define PH_NY 44
#define PH_NZ 48
#define PH_SIZE 96 /* the side of ph_render's square picture */

enum { PH_BODY = 60, PH_LEFT = 200, PH_FRONT = 140, PH_TOP = 100 };

/* The phantom's sample at RAS index (x, y, z). */
uint8_t ph_sample(double x, double y, double z);
/* Storage order k of 48 (3! orders times 2^3 signs): index axis c points
   along world axis perm[c], the other way where flip[c]. Order 0 is RAS. */
void ph_storage_order(unsigned k, unsigned perm[3], int flip[3]);
/* The phantom stored in order k, as a description (oriented, its matrix
   putting every voxel where the RAS copy with this spacing and origin
   has it) and its samples, x fastest (malloc'ed). */
uint8_t *ph_stored(unsigned k, const double spacing[3], const double origin[3],
                   sw_volume_desc *d);
/* A transfer function that shows the body grey and each ball in its
   colour (uses the suites' shared context). */
sw_transfer *ph_colours(void);
/* One thread's PH_SIZE x PH_SIZE RGBA picture (malloc'ed). */
uint8_t *ph_render(const sw_volume *v, const sw_transfer *tf, const sw_view *view);
/* Where the pixels of one colour (channel ch, 0..2, far above the other
   two) are: their count, and their centroid (-1 when there are none). */
unsigned ph_colour_at(const uint8_t *img, int ch, double *cx, double *cy);
/* Index axis c's unit direction in RAS (d's column over its spacing). */
void ph_direction(const sw_volume_desc *d, unsigned c, double u[3]);
/* A NIfTI-1 file in memory (a header of 352 bytes, then the uint8
   samples s) of the volume d, in byte order e: d's matrix as its sform,
   or (qform) as its qform alone, pixdim[0] = -1 for a left-handed grid.
   file holds 352 bytes and the samples; returns its size. */
size_t ph_nifti_file(uint8_t *file, const sw_volume_desc *d, const uint8_t *s, int qform,
                     sw_endian e);
/* The largest difference between two pictures' bytes, and where. */
unsigned ph_worst(const uint8_t *a, const uint8_t *b, unsigned *where);

#endif /* SW_PHANTOM_H */
