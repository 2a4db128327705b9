/*
 * classify.h - classification: scalar -> colour, opacity, ruler step and
 * quantised normal. Internal.
 */
#ifndef SW_CLASSIFY_H
#define SW_CLASSIFY_H

#include <string.h>

#include "context.h"
#include "ruler.h"
#include "shade.h"

/*
 * One classified, non-transparent voxel. Its ruler step at unit distance
 * is held as a 10-bit code (classified.code_step turns it into marks):
 * codes below VOXEL_EXACT_CODES are the step itself; above, the codes
 * space steps geometrically up to the ruler's length, so a step is kept
 * within half a ratio of (L / 512)^(1/511), at most 0.47% of its value
 * (L <= 65535), where an opacity that large shows the error least.
 */
#define VOXEL_CODE_BITS 10u
#define VOXEL_CODES (1u << VOXEL_CODE_BITS)
#define VOXEL_EXACT_CODES 512u

typedef struct voxel_record {
    uint16_t code;   /* step code (>= 1)                                */
    uint16_t normal; /* quantised normal (shade.h), for the shader      */
    uint32_t colour; /* row of the palette (classified.palette_rgb):
                        its base colour; the class itself when the
                        palette is the class table                      */
} voxel_record;

/*
 * How the encodings store a record: in as few bytes as the palette
 * allows, the layout fixed for a volume (one test a run in the decoder).
 *
 *   narrow  3 bytes   [ code:10 | normal:14 ]            one colour
 *   packed  uint32    [ colour:8 | code:10 | normal:14 ] <= 256 colours
 *   wide    3 uint16  [ code ] [ normal ] [ colour ]     more
 *
 * (fields high to low bit; narrow is little-endian bytes). A shaded volume
 * of one colour - a CT bone, VolPack's own look - thus takes 3 bytes a
 * voxel, as VolPack's normal and opacity byte do.
 */
typedef enum voxel_format { VOXEL_NARROW = 3, VOXEL_PACKED = 4, VOXEL_WIDE = 6 } voxel_format;
#define VOXEL_PACKED_COLOURS 256u
#define VOXEL_NORMAL_MASK ((1u << SHADE_NORMAL_BITS) - 1)

static inline size_t voxel_bytes(voxel_format f)
{
    return (size_t)f;
}

static inline void voxel_store(void *base, size_t i, voxel_format f, const voxel_record *r)
{
    const uint32_t low = (uint32_t)r->normal | (uint32_t)r->code << SHADE_NORMAL_BITS;
    if (f == VOXEL_NARROW) {
        uint8_t *b = (uint8_t *)base + 3 * i;
        b[0] = (uint8_t)low;
        b[1] = (uint8_t)(low >> 8);
        b[2] = (uint8_t)(low >> 16);
    } else if (f == VOXEL_PACKED) {
        ((uint32_t *)base)[i] = low | r->colour << 24;
    } else {
        uint16_t *w = (uint16_t *)base + 3 * i;
        w[0] = r->code;
        w[1] = r->normal;
        w[2] = (uint16_t)r->colour;
    }
}

static inline void voxel_load(const void *base, size_t i, voxel_format f, voxel_record *r)
{
    if (f == VOXEL_WIDE) {
        const uint16_t *w = (const uint16_t *)base + 3 * i;
        r->code = w[0];
        r->normal = w[1];
        r->colour = w[2];
    } else {
        uint32_t w;
        if (f == VOXEL_NARROW) {
            const uint8_t *b = (const uint8_t *)base + 3 * i;
            w = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16;
        } else {
            w = ((const uint32_t *)base)[i];
        }
        r->normal = (uint16_t)(w & VOXEL_NORMAL_MASK);
        r->code = (uint16_t)((w >> SHADE_NORMAL_BITS) & (VOXEL_CODES - 1));
        r->colour = w >> 24;
    }
}

/* One record from src[si] to dst[di]; each size a constant, so that no
   copy is a call to memcpy (one a voxel in the encoder). */
static inline void voxel_copy(void *dst, size_t di, const void *src, size_t si, voxel_format f)
{
    switch (f) {
    case VOXEL_NARROW:
        memcpy((uint8_t *)dst + 3 * di, (const uint8_t *)src + 3 * si, 3);
        break;
    case VOXEL_PACKED:
        ((uint32_t *)dst)[di] = ((const uint32_t *)src)[si];
        break;
    case VOXEL_WIDE:
        memcpy((uint8_t *)dst + 6 * di, (const uint8_t *)src + 6 * si, 6);
        break;
    }
}

/*
 * What only classification reads: the inputs and tables of the per-voxel
 * loop (classify_stream.c) and of its slow path (classify_voxel), which
 * the encoders call while they are made; nothing reads them once the
 * encodings exist.
 */
typedef struct classify_pass {
    double inv_spacing[3]; /* 1 / spacing: normals multiply        */
    /* The class table's mapping: integer types of 16 bits or fewer map
       one value to one class. */
    double class_lo, class_scale; /* class = round((value - lo) * scale) */
    int class_direct;             /* 8/16-bit integers: class = value - lo */
    double smallest_opacity;      /* the ruler's base opacity O1         */
    uint32_t *class_colour;       /* nclasses: class -> palette row      */
    uint16_t *step_code;          /* step 0 .. L -> nearest code         */
    double *depth_steps;          /* CLASSIFY_DEPTH_CELLS + 1: the ruler
                                     step, unrounded, at a = i / cells   */
    uint16_t *class_code;         /* nclasses: the code of each class's
                                     opacity (0 where it is invisible)   */
    uint8_t *candidate;           /* nclasses: opacity above the minimum
                                     (all 1 when by_range)               */
    /* 8-bit data with a complete ramp table (ramp_complete), not by_range:
       the codes of the candidate classes' most common opacity (a transfer
       function's plateau) by 4 m2, up to ramp_entries (past it, the last),
       CLASSIFY_PLATEAU_HIDDEN where the ramp hides the voxel;
       on_plateau[class] is 1 for the classes of that opacity. NULL
       otherwise. */
    uint16_t *plateau_code;
    uint8_t *on_plateau;
    uint32_t clear_below; /* 8- and 16-bit integers: classes below
                             it (at most 128 or 32768) are never
                             candidates, so classify_row skips
                             them a word at a time; 0 otherwise  */
    /* Pre-integrated classification: a voxel is stored when a class that
       can be visible lies between the values near it (near: a bit a
       voxel, as bits; classify_near.c says why and how near), since a ray
       segment integrates every value it crosses, and where the gradient
       ramp is above 0; the record keeps its class, and the ramp's factor
       where the other paths keep a step code. visible_before[k]: the
       visible classes below k (nclasses + 1 entries). */
    int by_range;
    int sharp; /* SW_NORMALS_SHARP (scalar volumes)    */
    uint32_t *visible_before;
    uint64_t *near;
    const sw_volume *vol; /* for the slow path (classify_voxel)  */
    const sw_transfer *tf;
    double min_opacity;
    double gradient_zero_sq; /* the gradient ramp is 0 at magnitudes
                                whose square is at most this (or -1) */
    /* The gradient ramp by squared magnitude, for the streaming pass
       (classify_codes_ramp_at): from ramp_flat_sq on it is ramp_flat; below, for 8- and 16-bit
       data, whose squared magnitudes are quarters of integers s, ramp_by_s[s] for s <
       ramp_entries (else computed). When the table reaches the flat part (ramp_complete,
       ramp_entries below CLASSIFY_RAMP_TABLE_MAX), ramp_by_s[ramp_entries] is
       ramp_flat too, so that ramp_by_s[min(s, ramp_entries)] is the ramp
       at any s. */
    double *ramp_by_s;
    double ramp_entries;
    int ramp_complete;
    double ramp_flat_sq;
    double ramp_flat;
} classify_pass;

/*
 * What the encoders (rle_build.c) take from classification: freed once
 * the encodings are made (classify_release_dense, classify_release_bits).
 */
typedef struct classify_scratch {
    /* Scalar volumes (classify_build): the result of one streaming pass. */
    uint64_t *bits; /* visibility, memory order: rows of
                       row_words words                     */
    size_t row_words;
    void *records;        /* the visible voxels in memory order,
                             stored (voxel_store): the z
                             encoding takes them over            */
    int records_in_place; /* the encoder took them (rle_build.c) */
    /* Label volumes (classify_build_labels): dense working arrays. */
    float *values;      /* the samples, as float               */
    float *alpha;       /* voxel opacity, 0 if transparent     */
    uint16_t *normal;   /* quantised normal of each visible
                           voxel, or NULL: computed when asked */
    const float *shape; /* the field normals come from: values,
                           or NULL for values (label volumes:
                           alpha, since label ids have no order) */
} classify_scratch;

/*
 * A classified volume. Its top level is what lives as long as the
 * renderer and is read while rendering (render.c, the compositors, the
 * encodings' records); scratch goes once the encodings are made, and pass
 * is classification's own.
 */
typedef struct classified {
    uint32_t dims[3];
    double spacing[3];
    /* The class table: the transfer function at quantised data values. */
    uint32_t nclasses;
    float *class_rgb;    /* 3 * nclasses                        */
    double *class_alpha; /* nclasses                            */
    int labels;          /* classes are labels: never interpolate */
    ruler ruler;
    /* The palette: the distinct base colours of the classes that can be
       visible, and each class's row (the class table itself when the
       colour ruler, which needs classes, may run). */
    float *palette_rgb; /* 3 * npalette                        */
    uint32_t npalette;
    int palette_is_classes;          /* palette_rgb is class_rgb            */
    voxel_format format;             /* how records are stored              */
    uint16_t code_step[VOXEL_CODES]; /* step code -> step, in marks      */
    float code_ticks[VOXEL_CODES];   /* the same in ticks, as float (2^
                                        RULER_FRAC_BITS to a mark: exact),
                                        as the compositor counts them    */
    sw_isa isa;                      /* the streaming pass's and the
                                        encoder's (cpu.h)                */
    uint64_t nontransparent;
    classify_scratch scratch;
    classify_pass pass;
} classified;

/* Slices a work item of classification's passes over the volume. */
#define CLASSIFY_BLOCK 8u

/* The class of a data value (8- and 16-bit integers: the value less the
   type's least, which this arithmetic gives exactly). */
static inline uint32_t classify_class_of(const classified *c, float value)
{
    double q = ((double)value - c->pass.class_lo) * c->pass.class_scale + 0.5;
    if (!(q > 0.0))
        return 0;
    if (q >= c->nclasses)
        return c->nclasses - 1;
    return (uint32_t)q;
}

/* The least value of a type whose class is the value less it (8- and
   16-bit integers); 0 for the others, whose class_lo is the volume's
   smallest sample and need not fit an int. */
static inline int32_t classify_least(const classified *c)
{
    return c->pass.class_direct ? (int32_t)c->pass.class_lo : 0;
}

/* Sample i of 8- or 16-bit integer samples (a volume's or a window
   slice's), as an integer. */
SW_INLINE int32_t classify_sample_int(const void *p, size_t i, sw_scalar_type t)
{
    switch (t) {
    case SW_UINT8:
        return ((const uint8_t *)p)[i];
    case SW_INT8:
        return ((const int8_t *)p)[i];
    case SW_UINT16:
        return ((const uint16_t *)p)[i];
    default:
        return ((const int16_t *)p)[i];
    }
}

/* Classify: class table, per-voxel opacity (transfer function times the
   gradient ramp, 0 at or below min_opacity) and the ruler; slices on the
   pool's threads (pool may be NULL: the calling thread alone). */
struct parallel_pool;
sw_status classify_build(sw_context *ctx, const sw_volume *vol, const sw_transfer *tf,
                         const sw_renderer_options *opts, classified *c,
                         struct parallel_pool *pool);

/* Classify a label volume (uint8 or uint16 label ids) with a label table:
   class = label, colour R G B / 255, opacity A / 255 (absent labels are
   transparent); normals from the opacity field. classify_labels.c. */
sw_status classify_build_labels(sw_context *ctx, const sw_volume *vol, const sw_labels *labels,
                                const sw_renderer_options *opts, classified *c);

/* The record of voxel (x, y, z); returns 0 (and leaves *out) if the voxel
   is transparent. Needs the dense arrays. */
int classify_voxel(const classified *c, uint32_t x, uint32_t y, uint32_t z, voxel_record *out);

/* The step codes of c->ruler: code_step, code_ticks and step_code.
   Called by both builders once the ruler exists. */
sw_status classify_build_codes(sw_context *ctx, classified *c);

/* The palette and the record format, from the class table: the classes
   themselves when by_class (labels, the colour ruler), else the distinct
   colours of the classes above min_opacity. Called by both builders. */
sw_status classify_build_palette(sw_context *ctx, classified *c, int by_class);

/* The code whose step is nearest the ruler step of an opacity (one
   logarithm a visible voxel was a sixth of the classification). Below
   CLASSIFY_DEPTH_TOP the optical depth comes from a table, linearly
   interpolated: its error, h^2 / 8 max|d''| for d(a) = -ln(1 - a),
   h = 1 / CLASSIFY_DEPTH_CELLS, is at most 4.7e-10 / (1 - a)^2 nepers,
   0.016 of a 1/2048-neper mark at the top, far below the rounding to
   whole marks. Above the top, the logarithm itself (ruler_step). */
#define CLASSIFY_DEPTH_CELLS 16384u
#define CLASSIFY_DEPTH_TOP (1.0 - 128.0 / CLASSIFY_DEPTH_CELLS)
static inline uint16_t classify_code(const classified *c, double opacity)
{
    if (opacity > 0.0 && opacity < CLASSIFY_DEPTH_TOP) {
        const double x = opacity * CLASSIFY_DEPTH_CELLS;
        const uint32_t i = (uint32_t)x;
        const double steps = c->pass.depth_steps[i] +
                             (x - i) * (c->pass.depth_steps[i + 1] - c->pass.depth_steps[i]) +
                             0.5;
        uint32_t st = steps < 1.0 ? 1u : (uint32_t)steps;
        return c->pass.step_code[st < c->ruler.length ? st : c->ruler.length];
    }
    return c->pass.step_code[ruler_step(&c->ruler, opacity)];
}

/* Free the dense arrays once the encodings are built, and the visibility
   bits once the x and y encodings are (rle_encode_axes reads them). */
void classify_release_dense(sw_context *ctx, classified *c);
void classify_release_bits(sw_context *ctx, classified *c);
void classify_free(sw_context *ctx, classified *c);

#endif /* SW_CLASSIFY_H */
