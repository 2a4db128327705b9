/*
 * shearwarp_ruler.h - the transparency ruler of libshearwarp, for
 * diagnostics: build a ruler from opacities and read back its base, steps,
 * tables and worst errors, or inspect the ruler a renderer composites with.
 * rulerdump(1) is built on it. Programs that only render need just
 * shearwarp.h; the conventions stated there (status codes, ownership,
 * threads, allocation) hold here too.
 */
#ifndef SHEARWARP_RULER_H
#define SHEARWARP_RULER_H

#include "shearwarp.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ===================================================================== */
/*  Rulers                                                                */
/* ===================================================================== */

/*
 * The transparency ruler of Wang and Wu (1995) for a set of materials
 * (opacities): a base transparency b = 1 - O0, each material's step
 * St = ln(1 - O) / ln(b), and the table R[k] = b^k, k = 0..L-1, L marks
 * long, reading 0 (opaque) for L <= k < 2L + 2. With colors, also the
 * color ruler C[i][j] = C_j O_j R_i (Wang and Wu's equation 15).
 */
typedef enum sw_ruler_method {
    SW_RULER_PRACTICAL, /* base: the largest transparency below 1; real
                           steps, scaled by the precision and rounded  */
    SW_RULER_EXACT      /* the Euclid-like reduction to a common base;
                           fails (SW_ERR_LIMIT) where finite precision
                           finds none                                  */
} sw_ruler_method;

typedef enum sw_ruler_step_type {
    SW_RULER_STEP32, /* 32-bit steps of 2^8 ticks a mark (the default)  */
    SW_RULER_STEP16  /* 16-bit steps in whole marks, as Wang and Wu's   */
} sw_ruler_step_type;

typedef struct sw_ruler_params {
    sw_ruler_method method;       /* SW_RULER_PRACTICAL                      */
    double precision;             /* marks per step of the base opacity, >= 1
                                     (16); a mark deeper than 1/2048 neper is
                                     refined, so the error bound holds       */
    double min_transparency;      /* T, in (0, 1): the ruler ends where the
                                     transparency falls to T (1/4096)         */
    sw_ruler_step_type step_type; /* SW_RULER_STEP32                        */
    double tolerance;             /* exact method: relative tolerance (1e-9) */
    unsigned max_iterations;      /* exact method: reduction rounds (64)     */
} sw_ruler_params;

/* The defaults, given in parentheses above. */
void sw_ruler_params_init(sw_ruler_params *params);

typedef struct sw_ruler sw_ruler;

/*
 * Build a ruler for n materials of opacity opacities[i] in [0, 1] (0 is
 * transparent, step 0; 1 is opaque in one sample, step L) and, if rgb is
 * not NULL, color rgb[3i..3i+2] in [0, 1] (then the color ruler is
 * built too, at sample distance 1). params NULL means the defaults. The
 * arrays are copied.
 */
sw_status sw_ruler_create(sw_context *ctx, const sw_ruler_params *params,
                          const double *opacities, const double *rgb, size_t n, sw_ruler **out);
void sw_ruler_destroy(sw_ruler *ruler);

/* Bounds on the errors of compositing with a ruler (derived in
   src/ruler.c): worst cases, not measurements. */
typedef struct sw_ruler_errors {
    double step_marks;        /* worst rounding of one step, in marks        */
    double step_transparency; /* as a relative transparency: b^-step - 1   */
    uint32_t samples;         /* n, the ray length the next three are for    */
    double ray_marks;         /* accumulated rounding after n samples        */
    double ray_transparency;  /* as a relative transparency                  */
    double ray_color;         /* bound on the color (0..1) error of n
                                 samples against exact double compositing,
                                 reading the transparency ruler             */
    double ray_color_ruler;   /* the same, reading the color ruler           */
} sw_ruler_errors;

typedef struct sw_ruler_info {
    sw_ruler_method method;
    sw_ruler_step_type step_type;
    double base;             /* b = 1 - O0, transparency of one mark       */
    double mark;             /* -ln b, optical depth of one mark           */
    double base_opacity;     /* O1: the method's base before the precision  */
    double precision;        /* marks per step of O1, as used               */
    double min_transparency; /* T                                          */
    uint32_t length;         /* L = ceil(ln T / ln b)                       */
    size_t entries;          /* table entries, 2L + 2                       */
    size_t bytes;            /* bytes of the table                          */
    unsigned ticks_per_mark; /* 1 for 16-bit steps                          */
    unsigned iterations;     /* exact method: rounds of the reduction       */
    size_t materials;
    uint32_t color_rows;      /* rows of the color ruler (0 without colors) */
    uint32_t color_row_marks; /* marks between its rows                      */
    size_t color_bytes;       /* bytes of the color ruler                   */
} sw_ruler_info;

void sw_ruler_get_info(const sw_ruler *ruler, sw_ruler_info *out);
/* Worst errors for rays of n samples (n >= 1). */
void sw_ruler_get_errors(const sw_ruler *ruler, uint32_t n, sw_ruler_errors *out);
/* The table R, info.entries floats, owned by the ruler. In the functions
   below i < info.materials. */
const float *sw_ruler_table(const sw_ruler *ruler);
/* Material i's step in marks: exact (real), and as stored (rounded to the
   step unit, divided back into marks). */
double sw_ruler_step_exact(const sw_ruler *ruler, size_t i);
double sw_ruler_step(const sw_ruler *ruler, size_t i);
/* Material i's step in step units (ticks, or marks for 16-bit steps). */
uint32_t sw_ruler_step_units(const sw_ruler *ruler, size_t i);
/* The opacity material i's stored step stands for: 1 - b^step. */
double sw_ruler_step_opacity(const sw_ruler *ruler, size_t i);
/* The color ruler, row-major: color_rows + 1 rows (the last reads 0) of
   materials entries of 4 floats, C_j O_j R_i (RGB) and O_j R_i, row i
   standing for b^(i * color_row_marks); owned by the ruler. NULL without
   colors. */
const float *sw_ruler_color_table(const sw_ruler *ruler);

/* ===================================================================== */
/*  A renderer's ruler                                                    */
/* ===================================================================== */

/*
 * The ruler the color-ruler path composites with: its materials are the
 * classes above the minimum opacity (in class order), 32-bit steps, T = 1
 * minus the max opacity; the color table shown is the one at sample
 * distance 1 (a frame's is rebuilt for its distance). Made on the first
 * call (SW_ERR_NOMEM is possible), owned by the renderer, valid until it
 * is destroyed. SW_ERR_INVALID if r or out is NULL.
 */
sw_status sw_renderer_get_ruler(sw_renderer *r, const sw_ruler **out);

#ifdef __cplusplus
}
#endif

#endif /* SHEARWARP_RULER_H */
