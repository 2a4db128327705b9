/*
 * classify_codes.h - a voxel's opacity as a ruler step code, and the
 * tables that make it cheap. Internal.
 *
 * A visible voxel's opacity is its class's times the gradient ramp at its
 * gradient magnitude; the record keeps it as a step code (classify.h).
 * Most of the arithmetic is done once, in tables: each class's own code
 * (class_code), the ramp by squared magnitude (ramp_by_s), the codes of
 * a transfer function's plateau (plateau_code). The kernels below are
 * inlined into the streaming pass (classify_stream.c), whose instruction
 * sets they follow, and into the table builders, so both agree to the bit.
 */
#ifndef SW_CLASSIFY_CODES_H
#define SW_CLASSIFY_CODES_H

#include <math.h>

#include "classify.h"
#include "transfer.h"

/* The largest table of the gradient ramp (classify_codes_ramp_at): 64 KB,
   in the second level cache beside the volume's rows. A ramp that rises
   up to magnitude m needs (2 m)^2 entries: 1600 for VolPack's examples
   (20). */
#define CLASSIFY_RAMP_TABLE_MAX 8192u

/* plateau_code's entry where the ramp hides the voxel: above every code */
#define CLASSIFY_PLATEAU_HIDDEN 0xffffu

/* The gradient ramp at magnitude m: sw_transfer_gradient_factor's
   piecewise-linear curve (first point above m found by a scan: ramps have
   a handful of points), inlined for the per-voxel loop. */
static inline double classify_codes_ramp_factor(const tf_curve *g, double m)
{
    size_t n = g->count, i = 0;
    const tf_point *a, *b;
    if (n == 0)
        return 1.0;
    while (i < n && g->points[i].x <= m)
        i++;
    if (i == 0)
        return g->points[0].y[0];
    if (i == n)
        return g->points[n - 1].y[0];
    a = &g->points[i - 1];
    b = &g->points[i];
    return a->y[0] + (m - a->x) / (b->x - a->x) * (b->y[0] - a->y[0]);
}

/* The gradient ramp at squared magnitude m2, as
   classify_codes_ramp_factor(grad, sqrt(m2)) to the bit: where the ramp is
   flat from a magnitude on, and from the table of the values at the
   squares 8- and 16-bit data can have (classify_codes_ramp_table), neither
   a square root nor a scan. tabled is 0 on the slow path
   (classify_voxel), which thus checks the table. */
SW_INLINE double classify_codes_ramp_at(const classified *c, const tf_curve *grad, double m2,
                                        int tabled)
{
    if (tabled) {
        const double s = m2 * 4.0; /* exact; an integer for tabled data */
        if (s < c->pass.ramp_entries)
            return c->pass.ramp_by_s[(size_t)s];
        if (m2 >= c->pass.ramp_flat_sq)
            return c->pass.ramp_flat;
    }
    return classify_codes_ramp_factor(grad, sqrt(m2));
}

/* The code of a voxel whose class has opacity alpha (and code
   alpha_code) where the gradient ramp is f: the class's own code where the
   ramp is 1 (no logarithm), else the scaled opacity's; 0 (and no code) if
   that is at or below the minimum. */
SW_INLINE int classify_codes_ramped(const classified *c, double alpha, uint16_t alpha_code,
                                    double f, uint16_t *code)
{
    double a;
    if (f == 1.0) {
        *code = alpha_code;
        return 1;
    }
    a = alpha * f;
    if (!(a > c->pass.min_opacity))
        return 0;
    *code = classify_code(c, a);
    return 1;
}

/* The step code (or, for pre-integration, the ramp's factor) of a voxel
   of class cls that passed its class's test, from its squared gradient
   magnitude m2 (read only when the ramp has points); 0 if the voxel is
   transparent. */
SW_INLINE int classify_codes_opacity(const classified *c, const tf_curve *grad, uint32_t cls,
                                     double m2, int tabled, uint16_t *code)
{
    double f;
    if (c->pass.by_range) {
        /* the compositor classifies the samples: the record holds the
           class, the normal and, in place of a step code, the gradient
           ramp's factor in 1/(VOXEL_CODES - 1) (0: not stored) */
        uint32_t q;
        f = 1.0;
        if (grad->count > 0)
            f = m2 <= c->pass.gradient_zero_sq ? 0.0
                                               : classify_codes_ramp_at(c, grad, m2, tabled);
        q = (uint32_t)(f * (VOXEL_CODES - 1) + 0.5);
        if (q == 0)
            return 0;
        *code = (uint16_t)(q < VOXEL_CODES ? q : VOXEL_CODES - 1);
        return 1;
    }
    if (grad->count > 0) {
        /* below the ramp's leading zeros no square root is needed */
        if (m2 <= c->pass.gradient_zero_sq)
            return 0;
        f = classify_codes_ramp_at(c, grad, m2, tabled);
        return classify_codes_ramped(c, c->class_alpha[cls], c->pass.class_code[cls], f, code);
    }
    /* the class's own opacity: its code is known (no logarithm) */
    *code = c->pass.class_code[cls];
    return 1;
}

/*
 * classify_codes_opacity for classify_rest8's voxels (not
 * pre-integration) of a class of opacity alpha and code alpha_code, whose
 * 4 m2 = s4 is an integer above the ramp's zero end, with the ramp's table complete
 * (e = ramp_entries): the same code to the bit, without the ramp's tests
 * (the zero end's, and whether the table or the flat value or the curve
 * itself applies). The plateau table (classify_codes.c) holds its results
 * for one alpha.
 */
SW_INLINE int classify_codes_opacity8(const classified *c, double alpha, uint16_t alpha_code,
                                      int32_t s4, int32_t e, uint16_t *code)
{
    return classify_codes_ramped(c, alpha, alpha_code, c->pass.ramp_by_s[s4 < e ? s4 : e],
                                 code);
}

/* The ruler's base from the transfer function alone, so that one pass over
   the voxels suffices: the smallest class opacity above the minimum or,
   since a gradient ramp can scale any opacity down to the minimum, the
   minimum itself when the function has one. */
double classify_codes_base_opacity(const classified *c, const sw_transfer *tf,
                                   double min_opacity);

/* Where the gradient ramp g becomes flat, and its table for 8- and 16-bit
   data (classify_codes_ramp_at): ramp_flat, ramp_flat_sq, ramp_by_s,
   ramp_entries, ramp_complete. SW_ERR_NOMEM, without a message, if the
   table cannot be allocated. */
sw_status classify_codes_ramp_table(sw_context *ctx, classified *c, const tf_curve *g);

#endif /* SW_CLASSIFY_CODES_H */
