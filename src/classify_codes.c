/*
 * classify_codes.c - the step codes and the tables of the opacity
 * kernels (classify_codes.h): the ruler's base, the gradient ramp's
 * table, each class's code and candidacy, and the plateau table.
 */
#include "classify_codes.h"

#include <string.h>

double classify_codes_base_opacity(const classified *c, const sw_transfer *tf,
                                   double min_opacity)
{
    double smallest = 2.0;
    uint32_t k;
    for (k = 0; k < c->nclasses; k++)
        if (c->class_alpha[k] > min_opacity && c->class_alpha[k] < smallest)
            smallest = c->class_alpha[k];
    if (tf->gradient.count > 0 && smallest <= 1.0)
        smallest = min_opacity;
    if (!(smallest > 0.0) || smallest > 1.0)
        smallest = min_opacity > 0.0 ? min_opacity : 1.0 / 512;
    if (smallest < 1.0 / 65536)
        smallest = 1.0 / 65536;
    return smallest;
}

sw_status classify_codes_ramp_table(sw_context *ctx, classified *c, const tf_curve *g)
{
    size_t n = g->count, k, s;
    double x, sq;

    c->pass.ramp_entries = 0.0;
    c->pass.ramp_complete = 0;
    c->pass.ramp_flat_sq = INFINITY;
    if (n == 0)
        return SW_OK;
    /* flat from point k on, where every later point has the last value:
       classify_codes_ramp_factor gives y + (m - x_a) / (x_b - x_a) * 0 there */
    k = n - 1;
    while (k > 0 && g->points[k - 1].y[0] == g->points[n - 1].y[0])
        k--;
    x = g->points[k].x;
    c->pass.ramp_flat = g->points[n - 1].y[0];
    /* the least square whose root reaches x (sqrt rounds monotonically,
       so the squares at or above it are exactly those) */
    sq = 0.0;
    if (x > 0.0) {
        sq = x * x;
        while (sq > 0.0 && sqrt(nextafter(sq, 0.0)) >= x)
            sq = nextafter(sq, 0.0);
        while (sqrt(sq) < x)
            sq = nextafter(sq, INFINITY);
    }
    c->pass.ramp_flat_sq = sq;
    if (!c->pass.class_direct)
        return SW_OK; /* float data: squares of any value */
    /* 4 m^2 is an integer s for 8- and 16-bit data: central differences
       are halves of integers, one-sided ones integers */
    s = 4.0 * sq < CLASSIFY_RAMP_TABLE_MAX ? (size_t)ceil(4.0 * sq) : CLASSIFY_RAMP_TABLE_MAX;
    if (s == 0)
        return SW_OK;
    /* one entry more, the flat value, when the table reaches it: every s
       at or past s is at or past the flat part's square */
    c->pass.ramp_by_s = ctx_alloc_array(ctx, s + 1, sizeof(double));
    if (c->pass.ramp_by_s == NULL)
        return SW_ERR_NOMEM;
    c->pass.ramp_entries = (double)s;
    c->pass.ramp_complete = 4.0 * sq < CLASSIFY_RAMP_TABLE_MAX;
    for (k = 0; k < s; k++)
        c->pass.ramp_by_s[k] = classify_codes_ramp_factor(g, sqrt(k * 0.25));
    c->pass.ramp_by_s[s] = c->pass.ramp_flat;
    return SW_OK;
}

/*
 * The plateau table (classify.h): where a transfer function is flat over
 * many values (brainsmall's: 1 from 24 on), its voxels' codes depend on
 * the gradient alone, and classify_codes_opacity8's chain of dependent
 * reads (the ramp, the depth table, the step codes), a large part of the
 * classification, becomes one read. Filled by classify_codes_opacity8
 * itself, so the codes are the same to the bit.
 */
static sw_status classify_plateau(sw_context *ctx, classified *c)
{
    uint32_t k, j, best = 0, most = 0;
    int32_t s;
    ctx_free(ctx, c->pass.plateau_code);
    ctx_free(ctx, c->pass.on_plateau);
    c->pass.plateau_code = NULL;
    c->pass.on_plateau = NULL;
    if (!c->pass.ramp_complete || c->pass.by_range || c->nclasses > 256)
        return SW_OK;
    for (k = 0; k < c->nclasses; k++) {
        uint32_t n = 0;
        if (!c->pass.candidate[k])
            continue;
        for (j = 0; j < c->nclasses; j++)
            n += c->pass.candidate[j] && c->class_alpha[j] == c->class_alpha[k];
        if (n > most) {
            most = n;
            best = k;
        }
    }
    if (most < 2)
        return SW_OK;
    c->pass.plateau_code =
        ctx_alloc_array(ctx, (size_t)c->pass.ramp_entries + 1, sizeof(uint16_t));
    c->pass.on_plateau = ctx_alloc_array(ctx, c->nclasses, 1);
    if (c->pass.plateau_code == NULL || c->pass.on_plateau == NULL)
        return ctx_fail_nomem(ctx, "the class tables", (size_t)c->pass.ramp_entries * 2);
    for (k = 0; k < c->nclasses; k++)
        c->pass.on_plateau[k] =
            c->pass.candidate[k] && c->class_alpha[k] == c->class_alpha[best];
    for (s = 0; s <= (int32_t)c->pass.ramp_entries; s++) {
        uint16_t code;
        c->pass.plateau_code[s] =
            classify_codes_opacity8(c, c->class_alpha[best], c->pass.class_code[best], s,
                                    (int32_t)c->pass.ramp_entries, &code)
                ? code
                : (uint16_t)CLASSIFY_PLATEAU_HIDDEN;
    }
    return SW_OK;
}

/*
 * Step codes (classify.h). Codes 1 .. 511 are steps 1 .. 511; codes 512 ..
 * 1023 are round(512 (L / 512)^((code - 512) / 511)), the last one L; a
 * ruler shorter than 1024 marks needs only exact codes. Each step 0 .. L
 * takes the code of the nearest step, ties to the smaller.
 */
sw_status classify_build_codes(sw_context *ctx, classified *c)
{
    const uint32_t L = c->ruler.length;
    uint32_t code, s;

    ctx_free(ctx, c->pass.step_code);
    ctx_free(ctx, c->pass.depth_steps);
    c->pass.step_code = ctx_alloc_array(ctx, (size_t)L + 1, sizeof(uint16_t));
    c->pass.depth_steps = ctx_alloc_array(ctx, CLASSIFY_DEPTH_CELLS + 1, sizeof(double));
    if (c->pass.step_code == NULL || c->pass.depth_steps == NULL)
        return ctx_fail_nomem(ctx, "the step codes", ((size_t)L + 1) * sizeof(uint16_t));
    for (code = 0; code <= CLASSIFY_DEPTH_CELLS; code++)
        c->pass.depth_steps[code] =
            code < CLASSIFY_DEPTH_CELLS
                ? -log1p(-(double)code / CLASSIFY_DEPTH_CELLS) / c->ruler.mark
                : (double)L; /* a = 1, never interpolated to: the top is below */
    for (code = 0; code < VOXEL_CODES; code++) {
        double step;
        if (L < VOXEL_CODES || code < VOXEL_EXACT_CODES)
            step = code < L ? code : L;
        else
            step = floor(VOXEL_EXACT_CODES * pow((double)L / VOXEL_EXACT_CODES,
                                                 (double)(code - VOXEL_EXACT_CODES) /
                                                     (VOXEL_CODES - 1 - VOXEL_EXACT_CODES)) +
                         0.5);
        if (step > L)
            step = L;
        c->code_step[code] = (uint16_t)step;
        c->code_ticks[code] = (float)(step * (1u << RULER_FRAC_BITS));
    }
    /* the steps of successive codes never decrease: walk both at once */
    code = 0;
    for (s = 0; s <= L; s++) {
        while (code + 1 < VOXEL_CODES && c->code_step[code + 1] <= s)
            code++;
        if (code + 1 < VOXEL_CODES && c->code_step[code] < s &&
            (uint32_t)c->code_step[code + 1] - s < s - (uint32_t)c->code_step[code])
            c->pass.step_code[s] = (uint16_t)(code + 1);
        else
            c->pass.step_code[s] = (uint16_t)code;
    }
    /* each class at its own opacity (most visible voxels: no gradient
       ramp, or the ramp at 1) */
    ctx_free(ctx, c->pass.class_code);
    c->pass.class_code = ctx_calloc_array(ctx, c->nclasses, sizeof(uint16_t));
    if (c->pass.class_code == NULL)
        return ctx_fail_nomem(ctx, "the step codes", (size_t)c->nclasses * 2);
    for (s = 0; s < c->nclasses; s++)
        if (c->class_alpha[s] > c->pass.min_opacity)
            c->pass.class_code[s] = classify_code(c, c->class_alpha[s]);
    /* which classes can be visible: one byte, not a double compared */
    ctx_free(ctx, c->pass.candidate);
    c->pass.candidate = ctx_alloc_array(ctx, c->nclasses, 1);
    if (c->pass.candidate == NULL)
        return ctx_fail_nomem(ctx, "the class tables", (size_t)c->nclasses);
    for (s = 0; s < c->nclasses; s++)
        c->pass.candidate[s] = c->pass.by_range || c->class_alpha[s] > c->pass.min_opacity;
    /* 8- and 16-bit integers (class = value - the type's least): the
       least candidate class, at most a lane's top bit (classify_row's word
       test needs it) */
    c->pass.clear_below = 0;
    if (c->pass.class_direct) {
        const uint32_t cap = c->nclasses == 256 ? 128u : 32768u;
        while (c->pass.clear_below < cap && !c->pass.candidate[c->pass.clear_below])
            c->pass.clear_below++;
    }
    if (c->pass.by_range) {
        ctx_free(ctx, c->pass.visible_before);
        c->pass.visible_before =
            ctx_alloc_array(ctx, (size_t)c->nclasses + 1, sizeof(uint32_t));
        if (c->pass.visible_before == NULL)
            return ctx_fail_nomem(ctx, "the class tables", (size_t)c->nclasses * 4);
        c->pass.visible_before[0] = 0;
        for (s = 0; s < c->nclasses; s++)
            c->pass.visible_before[s + 1] =
                c->pass.visible_before[s] + (c->class_alpha[s] > c->pass.min_opacity);
    }
    return classify_plateau(ctx, c);
}
