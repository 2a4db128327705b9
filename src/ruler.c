/*
 * ruler.c - the transparency ruler of Wang and Wu (1995).
 *
 * With a base transparency b = 1 - O0, every opacity O becomes a step
 * St = ln(1 - O) / ln(b), and the transparency in front of a sample after
 * steps St_1..St_j is b^(St_1 + ... + St_j) = R[St_acc]: the product of
 * transparencies becomes a sum of integers and one table lookup. A sample
 * of colour C and step St, behind accumulated steps s, contributes
 * C * (R[s] - R[s + St]), since R[s] - R[s + St] = R[s] * (1 - b^St).
 *
 * Rounding: a step rounded to an integer is off by at most half a mark, so
 * its transparency is off by a factor of at most b^(+-1/2). The precision
 * factor (marks per step of the smallest opacity) trades ruler length for
 * that error.
 */
#include "ruler.h"

#include <math.h>
#include <string.h>

sw_status ruler_build(sw_context *ctx, ruler *r, double smallest_opacity,
                      double min_transparency, double precision)
{
    double depth, mark, marks;
    uint32_t length, k;
    size_t entries;
    float *table;

    if (!(smallest_opacity > 0.0) || !(precision >= 1.0) ||
        !(min_transparency > 0.0 && min_transparency < 1.0))
        return ctx_fail(ctx, SW_ERR_INVALID,
                        "ruler: smallest opacity %g, precision %g and minimum "
                        "transparency %g must be positive, >= 1 and in (0,1)",
                        smallest_opacity, precision, min_transparency);
    if (smallest_opacity > 1.0 - 1e-12)
        smallest_opacity = 1.0 - 1e-12;

    /* The optical depth of one mark, and of the whole ruler. */
    mark = -log1p(-smallest_opacity) / precision;
    depth = -log(min_transparency);
    marks = ceil(depth / mark - 1e-9);
    if (marks > RULER_MAX_LENGTH) {
        mark = depth / RULER_MAX_LENGTH;
        marks = RULER_MAX_LENGTH;
    }
    if (marks < 1)
        marks = 1;
    length = (uint32_t)marks;

    entries = 2 * (size_t)length + 2;
    table = ctx_alloc_array(ctx, entries, sizeof(*table));
    if (table == NULL)
        return ctx_fail_nomem(ctx, "the transparency ruler", entries * sizeof(*table));
    for (k = 0; k < length; k++)
        table[k] = (float)exp(-mark * k);
    for (; k < entries; k++)
        table[k] = 0.0f;

    r->mark = mark;
    r->base = exp(-mark);
    r->length = length;
    r->table = table;
    return SW_OK;
}

void ruler_free(sw_context *ctx, ruler *r)
{
    ctx_free(ctx, r->table);
    memset(r, 0, sizeof(*r));
}

uint32_t ruler_step(const ruler *r, double opacity)
{
    double steps;
    if (!(opacity > 0.0))
        return 0;
    if (opacity >= 1.0)
        return r->length;
    steps = floor(-log1p(-opacity) / r->mark + 0.5);
    if (steps < 1.0)
        return 1;
    if (steps > r->length)
        return r->length;
    return (uint32_t)steps;
}
