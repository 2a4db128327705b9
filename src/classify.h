/*
 * classify.h - classification: scalar -> colour, opacity, ruler step and
 * quantised normal. Internal.
 */
#ifndef SW_CLASSIFY_H
#define SW_CLASSIFY_H

#include "context.h"
#include "ruler.h"

/* One classified, non-transparent voxel as the compositor reads it. */
typedef struct voxel_record {
    uint16_t step;     /* ruler step at unit distance (>= 1)           */
    uint16_t class_id; /* row of the class table: its base colour      */
    uint16_t normal;   /* quantised normal (shade.h), for the shader   */
} voxel_record;

typedef struct classified {
    uint32_t dims[3];
    double spacing[3];
    /* The class table: the transfer function at quantised data values.
       Integer types of 16 bits or fewer map one value to one class. */
    uint32_t nclasses;
    double class_lo, class_scale; /* class = round((value - lo) * scale) */
    float *class_rgb;             /* 3 * nclasses                        */
    double *class_alpha;          /* nclasses                            */
    ruler ruler;
    double smallest_opacity;      /* the ruler's base opacity O1         */
    uint64_t nontransparent;
    /* Scalar volumes (classify_build): the result of one streaming pass,
       needed only while encoding. */
    uint64_t *bits;               /* visibility, memory order: rows of
                                     row_words words                     */
    size_t row_words;
    voxel_record *records;        /* the visible voxels in memory order:
                                     the z encoding takes them over      */
    int records_in_place;         /* the encoder took them (rle_build.c) */
    const sw_volume *vol;         /* for the slow path (classify_voxel)  */
    const sw_transfer *tf;
    double min_opacity;
    double gradient_zero_sq;      /* the gradient ramp is 0 at magnitudes
                                     whose square is at most this (or -1) */
    /* Label volumes (classify_build_labels): dense working arrays. */
    float *values;                /* the samples, as float               */
    float *alpha;                 /* voxel opacity, 0 if transparent     */
    uint16_t *normal;             /* quantised normal of each visible
                                     voxel, or NULL: computed when asked */
    const float *shape;           /* the field normals come from: values,
                                     or NULL for values (label volumes:
                                     alpha, since label ids have no order) */
    int labels;                   /* classes are labels: never interpolate */
} classified;

/* Classify: class table, per-voxel opacity (transfer function times the
   gradient ramp, 0 at or below min_opacity) and the ruler; slices on the
   pool's threads (pool may be NULL: the calling thread alone). */
struct parallel_pool;
sw_status classify_build(sw_context *ctx, const sw_volume *vol,
                         const sw_transfer *tf, const sw_render_options *opts,
                         classified *c, struct parallel_pool *pool);

/* Classify a label volume (uint8 or uint16 label ids) with a label table:
   class = label, colour R G B / 255, opacity A / 255 (absent labels are
   transparent); normals from the opacity field. classify_labels.c. */
sw_status classify_build_labels(sw_context *ctx, const sw_volume *vol,
                                const sw_labels *labels,
                                const sw_render_options *opts, classified *c);

/* The record of voxel (x, y, z); returns 0 (and leaves *out) if the voxel
   is transparent. Needs the dense arrays. */
int classify_voxel(const classified *c, uint32_t x, uint32_t y, uint32_t z,
                   voxel_record *out);

/* Free the dense arrays once the encodings are built. */
void classify_release_dense(sw_context *ctx, classified *c);
void classify_free(sw_context *ctx, classified *c);

#endif /* SW_CLASSIFY_H */
