/*
 * transfer.c - transfer functions: control points, evaluation, and the
 * text format of .tf files.
 *
 * Each of the three curves (opacity, colour, gradient factor) is a list of
 * points sorted by x. A new point goes after every point with the same x,
 * so two points at one x make a step: left of x the first rules, at and
 * right of x the second. Between points the curve is linear, beyond the
 * ends it is constant. A file's rules are collected in file order and
 * sorted once with a stable sort, which gives the same order as adding
 * them one by one; inserting each into place would cost a move of the
 * whole array per rule when a file lists them descending.
 *
 * The text format, one rule a line, '#' to the end of a line is a comment:
 *
 *     opacity  VALUE ALPHA        ALPHA in [0,1]
 *     color    VALUE R G B        R, G, B in [0,1]
 *     gradient MAGNITUDE FACTOR   MAGNITUDE >= 0, FACTOR in [0,1]
 *     shading  on|off              the frame's, unless the user chose
 *     material KA KD KS N          ambient, diffuse, specular, shininess
 *
 * The last two carry what a 3D Slicer volume property or a preset says
 * about shading, so that sw_transfer_format can write any transfer
 * function as a file that gives the same picture back.
 */
#include "transfer.h"

#include "lex.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* A transfer function is a few dozen points; a larger file is a mistake. */
#define TF_MAX_FILE_BYTES ((size_t)16 << 20)

/* ---- curves ----------------------------------------------------------- */

/* Room for `more` further points, so that inserting cannot fail. */
static sw_status curve_reserve(sw_context *ctx, tf_curve *c, size_t more)
{
    size_t need, cap, bytes;
    tf_point *p;

    if (!checked_add_size(c->count, more, &need))
        return ctx_fail(ctx, SW_ERR_LIMIT, "transfer function: too many points");
    if (need <= c->capacity)
        return SW_OK;
    cap = c->capacity ? c->capacity : 8;
    while (cap < need)
        if (!checked_mul_size(cap, 2, &cap))
            return ctx_fail(ctx, SW_ERR_LIMIT, "transfer function: too many points");
    if (!checked_mul_size(cap, sizeof(*p), &bytes))
        return ctx_fail(ctx, SW_ERR_LIMIT, "transfer function: too many points");
    p = ctx_alloc(ctx, bytes);
    if (p == NULL)
        return ctx_fail_nomem(ctx, "transfer function points", bytes);
    if (c->count)
        memcpy(p, c->points, c->count * sizeof(*p));
    ctx_free(ctx, c->points);
    c->points = p;
    c->capacity = cap;
    return SW_OK;
}

/* Index of the first point with x greater than the given x. */
static size_t curve_upper(const tf_curve *c, double x)
{
    size_t lo = 0, hi = c->count, mid;
    while (lo < hi) {
        mid = lo + (hi - lo) / 2;
        if (c->points[mid].x > x)
            hi = mid;
        else
            lo = mid + 1;
    }
    return lo;
}

/* Needs room (curve_reserve). */
static void curve_insert(tf_curve *c, const tf_point *p)
{
    size_t at = curve_upper(c, p->x);
    memmove(c->points + at + 1, c->points + at, (c->count - at) * sizeof(*c->points));
    c->points[at] = *p;
    c->count++;
}

static sw_status curve_add(sw_context *ctx, tf_curve *c, const tf_point *p)
{
    sw_status st = curve_reserve(ctx, c, 1);
    if (st == SW_OK)
        curve_insert(c, p);
    return st;
}

/* Needs room (curve_reserve): the point goes last, unsorted. */
static void curve_append(tf_curve *c, const tf_point *p)
{
    c->points[c->count++] = *p;
}

/* Sort by x, keeping equal x in their order: a bottom-up merge sort, each
   pass merging pairs of runs of width points from one buffer into the
   other. n points fit in memory, so lo + 2 * width < 3 * n cannot
   overflow. */
static sw_status curve_sort(sw_context *ctx, tf_curve *c)
{
    const size_t n = c->count;
    tf_point *from = c->points, *to, *scratch, *t;
    size_t width, lo;

    if (n < 2)
        return SW_OK;
    scratch = ctx_alloc_array(ctx, n, sizeof(*scratch));
    if (scratch == NULL)
        return ctx_fail_nomem(ctx, "sorting transfer function points", n * sizeof(*scratch));
    to = scratch;
    for (width = 1; width < n; width *= 2) {
        for (lo = 0; lo < n; lo += 2 * width) {
            const size_t mid = lo + width < n ? lo + width : n;
            const size_t hi = lo + 2 * width < n ? lo + 2 * width : n;
            size_t i = lo, j = mid, w = lo;
            /* <=: on a tie the left run, the earlier rule, goes first */
            while (i < mid && j < hi)
                to[w++] = from[i].x <= from[j].x ? from[i++] : from[j++];
            while (i < mid)
                to[w++] = from[i++];
            while (j < hi)
                to[w++] = from[j++];
        }
        t = from;
        from = to;
        to = t;
    }
    if (from != c->points)
        memcpy(c->points, from, n * sizeof(*from));
    ctx_free(ctx, scratch);
    return SW_OK;
}

static void curve_free(sw_context *ctx, tf_curve *c)
{
    ctx_free(ctx, c->points);
    c->points = NULL;
    c->count = c->capacity = 0;
}

static void curve_eval(const tf_curve *c, double x, int n, const double *dflt, double *out)
{
    size_t i;
    const tf_point *a, *b;
    double t;
    int k;

    if (c->count == 0) {
        for (k = 0; k < n; k++)
            out[k] = dflt[k];
        return;
    }
    i = curve_upper(c, x);
    if (i == 0 || i == c->count) {
        a = &c->points[i == 0 ? 0 : c->count - 1];
        for (k = 0; k < n; k++)
            out[k] = a->y[k];
        return;
    }
    /* points[i-1].x <= x < points[i].x, so the width is positive. */
    a = &c->points[i - 1];
    b = &c->points[i];
    t = (x - a->x) / (b->x - a->x);
    for (k = 0; k < n; k++)
        out[k] = a->y[k] + t * (b->y[k] - a->y[k]);
}

/* ---- the public functions --------------------------------------------- */

sw_status sw_transfer_create(sw_context *ctx, sw_transfer **out)
{
    sw_transfer *tf;
    if (ctx == NULL)
        return SW_ERR_INVALID;
    if (out == NULL)
        return ctx_fail(ctx, SW_ERR_INVALID, "sw_transfer_create: NULL argument");
    tf = ctx_alloc(ctx, sizeof(*tf));
    if (tf == NULL)
        return ctx_fail_nomem(ctx, "a transfer function", sizeof(*tf));
    memset(tf, 0, sizeof(*tf));
    tf->ctx = ctx;
    *out = tf;
    return SW_OK;
}

void sw_transfer_destroy(sw_transfer *tf)
{
    if (tf == NULL)
        return;
    curve_free(tf->ctx, &tf->opacity);
    curve_free(tf->ctx, &tf->color);
    curve_free(tf->ctx, &tf->gradient);
    ctx_free(tf->ctx, tf);
}

static int unit(double v)
{
    return v >= 0.0 && v <= 1.0;
}

/* The range checks, shared by the add functions and the parser; returns
   a message or NULL. */
static const char *check_opacity(double value, double alpha)
{
    if (!isfinite(value))
        return "value is not finite";
    if (!unit(alpha))
        return "alpha is outside [0,1]";
    return NULL;
}

static const char *check_color(double value, const double rgb[3])
{
    if (!isfinite(value))
        return "value is not finite";
    if (!unit(rgb[0]) || !unit(rgb[1]) || !unit(rgb[2]))
        return "colour component is outside [0,1]";
    return NULL;
}

static const char *check_gradient(double magnitude, double factor)
{
    if (!isfinite(magnitude))
        return "gradient magnitude is not finite";
    if (magnitude < 0)
        return "gradient magnitude is negative";
    if (!unit(factor))
        return "gradient factor is outside [0,1]";
    return NULL;
}

sw_status sw_transfer_add_opacity(sw_transfer *tf, double value, double alpha)
{
    tf_point p = {value, {alpha, 0, 0}};
    const char *why;
    if (tf == NULL)
        return SW_ERR_INVALID;
    if ((why = check_opacity(value, alpha)) != NULL)
        return ctx_fail(tf->ctx, SW_ERR_INVALID, "opacity %g %g: %s", value, alpha, why);
    return curve_add(tf->ctx, &tf->opacity, &p);
}

sw_status sw_transfer_add_color(sw_transfer *tf, double value, double r, double g, double b)
{
    tf_point p = {value, {r, g, b}};
    const char *why;
    if (tf == NULL)
        return SW_ERR_INVALID;
    if ((why = check_color(value, p.y)) != NULL)
        return ctx_fail(tf->ctx, SW_ERR_INVALID, "color %g %g %g %g: %s", value, r, g, b, why);
    return curve_add(tf->ctx, &tf->color, &p);
}

sw_status sw_transfer_add_gradient(sw_transfer *tf, double magnitude, double factor)
{
    tf_point p = {magnitude, {factor, 0, 0}};
    const char *why;
    if (tf == NULL)
        return SW_ERR_INVALID;
    if ((why = check_gradient(magnitude, factor)) != NULL)
        return ctx_fail(tf->ctx, SW_ERR_INVALID, "gradient %g %g: %s", magnitude, factor, why);
    return curve_add(tf->ctx, &tf->gradient, &p);
}

void sw_transfer_eval(const sw_transfer *tf, double value, double rgba[4])
{
    static const double zero[1] = {0.0};
    static const double white[3] = {1.0, 1.0, 1.0};
    if (tf == NULL || rgba == NULL)
        return;
    curve_eval(&tf->color, value, 3, white, rgba);
    curve_eval(&tf->opacity, value, 1, zero, rgba + 3);
}

double sw_transfer_gradient_factor(const sw_transfer *tf, double magnitude)
{
    static const double one[1] = {1.0};
    double f;
    if (tf == NULL)
        return 1.0;
    curve_eval(&tf->gradient, magnitude, 1, one, &f);
    return f;
}

void sw_transfer_counts(const sw_transfer *tf, size_t *opacity, size_t *color, size_t *gradient)
{
    if (tf == NULL)
        return;
    if (opacity != NULL)
        *opacity = tf->opacity.count;
    if (color != NULL)
        *color = tf->color.count;
    if (gradient != NULL)
        *gradient = tf->gradient.count;
}

/* Add every point of src's sorted curves to tf: all room is reserved
   first, so either everything is added or tf is as it was. The two sorted
   lists are merged from the back into dst's room; on equal x a src point
   goes after dst's, as if each had been added after them. */
static sw_status transfer_merge(sw_transfer *tf, const tf_curve src[3])
{
    tf_curve *dst[3] = {&tf->opacity, &tf->color, &tf->gradient};
    sw_status st;
    int k;

    for (k = 0; k < 3; k++)
        if ((st = curve_reserve(tf->ctx, dst[k], src[k].count)) != SW_OK)
            return st;
    for (k = 0; k < 3; k++) {
        tf_point *d = dst[k]->points;
        const tf_point *s = src[k].points;
        size_t i = dst[k]->count, j = src[k].count, w = i + j;
        while (j > 0) {
            if (i > 0 && d[i - 1].x > s[j - 1].x)
                d[--w] = d[--i];
            else
                d[--w] = s[--j];
        }
        dst[k]->count += src[k].count;
    }
    return SW_OK;
}

sw_status transfer_curve_push(sw_context *ctx, tf_curve *c, const tf_point *p)
{
    sw_status st = curve_reserve(ctx, c, 1);
    if (st == SW_OK)
        curve_append(c, p);
    return st;
}

void transfer_curve_free(sw_context *ctx, tf_curve *c)
{
    curve_free(ctx, c);
}

sw_status transfer_add_curves(sw_transfer *tf, tf_curve src[3])
{
    sw_status st = SW_OK;
    int k;
    for (k = 0; k < 3 && st == SW_OK; k++)
        st = curve_sort(tf->ctx, &src[k]);
    return st == SW_OK ? transfer_merge(tf, src) : st;
}

int sw_transfer_nan_color(const sw_transfer *tf, double rgb[3])
{
    if (tf == NULL || !tf->has_nan)
        return 0;
    if (rgb != NULL)
        memcpy(rgb, tf->nan_rgb, sizeof(tf->nan_rgb));
    return 1;
}

int sw_transfer_preset_range(const sw_transfer *tf, double range[2])
{
    if (tf == NULL || !tf->from_preset)
        return 0;
    if (range != NULL)
        memcpy(range, tf->preset_range, sizeof(tf->preset_range));
    return 1;
}

const char *sw_transfer_note(const sw_transfer *tf)
{
    return tf != NULL && tf->note[0] != '\0' ? tf->note : NULL;
}

/* x' = to_lo + (x - from_lo) * scale, an increasing map: the curves stay
   sorted and a step stays a step. */
static int curve_rescale(tf_curve *c, double from_lo, double scale, double to_lo, int apply)
{
    size_t i;
    for (i = 0; i < c->count; i++) {
        const double x = to_lo + (c->points[i].x - from_lo) * scale;
        if (!isfinite(x))
            return 0;
        if (apply)
            c->points[i].x = x;
    }
    return 1;
}

sw_status sw_transfer_rescale(sw_transfer *tf, double from_lo, double from_hi, double to_lo,
                              double to_hi)
{
    double scale;
    if (tf == NULL)
        return SW_ERR_INVALID;
    if (!isfinite(from_lo) || !isfinite(from_hi) || !isfinite(to_lo) || !isfinite(to_hi) ||
        !(from_lo < from_hi) || !(to_lo <= to_hi))
        return ctx_fail(tf->ctx, SW_ERR_INVALID,
                        "rescale %g..%g to %g..%g: needs finite ends, from_lo < from_hi "
                        "and to_lo <= to_hi",
                        from_lo, from_hi, to_lo, to_hi);
    scale = (to_hi - to_lo) / (from_hi - from_lo);
    if (!isfinite(scale))
        return ctx_fail(tf->ctx, SW_ERR_INVALID,
                        "rescale %g..%g to %g..%g: the scale overflows", from_lo, from_hi,
                        to_lo, to_hi);
    /* checked first, so that a failure leaves tf as it was */
    if (!curve_rescale(&tf->opacity, from_lo, scale, to_lo, 0) ||
        !curve_rescale(&tf->color, from_lo, scale, to_lo, 0))
        return ctx_fail(tf->ctx, SW_ERR_INVALID,
                        "rescale %g..%g to %g..%g: a point would not be finite", from_lo,
                        from_hi, to_lo, to_hi);
    curve_rescale(&tf->opacity, from_lo, scale, to_lo, 1);
    curve_rescale(&tf->color, from_lo, scale, to_lo, 1);
    if (tf->from_preset) {
        tf->preset_range[0] = to_lo + (tf->preset_range[0] - from_lo) * scale;
        tf->preset_range[1] = to_lo + (tf->preset_range[1] - from_lo) * scale;
    }
    return SW_OK;
}

sw_status tf_merge(sw_transfer *tf, const sw_transfer *src)
{
    const tf_curve curves[3] = {src->opacity, src->color, src->gradient};
    sw_status st = transfer_merge(tf, curves);
    if (st == SW_OK && src->shade.has_shading) {
        tf->shade.has_shading = 1;
        tf->shade.shading = src->shade.shading;
    }
    if (st == SW_OK && src->shade.has_material) {
        tf->shade.has_material = 1;
        memcpy(tf->shade.material, src->shade.material, sizeof(tf->shade.material));
    }
    return st;
}

int sw_transfer_get_shading(const sw_transfer *tf, int *shading, double material[4])
{
    int got = 0;
    if (tf == NULL)
        return 0;
    if (tf->shade.has_shading) {
        got |= SW_TF_SHADING;
        if (shading != NULL)
            *shading = tf->shade.shading;
    }
    if (tf->shade.has_material) {
        got |= SW_TF_MATERIAL;
        if (material != NULL)
            memcpy(material, tf->shade.material, sizeof(tf->shade.material));
    }
    return got;
}

sw_status sw_transfer_set_shading(sw_transfer *tf, int shading, const double material[4])
{
    int k;
    if (tf == NULL)
        return SW_ERR_INVALID;
    if (shading != 0 && shading != 1)
        return ctx_fail(tf->ctx, SW_ERR_INVALID, "shading %d: expected 0 or 1", shading);
    if (material != NULL)
        for (k = 0; k < 4; k++)
            if (!isfinite(material[k]) || material[k] < 0)
                return ctx_fail(tf->ctx, SW_ERR_INVALID,
                                "material %g %g %g %g: expected four finite numbers >= 0",
                                material[0], material[1], material[2], material[3]);
    tf->shade.has_shading = 1;
    tf->shade.shading = shading;
    if (material != NULL) {
        tf->shade.has_material = 1;
        memcpy(tf->shade.material, material, sizeof(tf->shade.material));
    }
    return SW_OK;
}

sw_status sw_transfer_ramp(sw_transfer *tf, double lo, double hi, double alpha)
{
    tf_point op[2] = {{lo, {0, 0, 0}}, {hi, {alpha, 0, 0}}};
    tf_point co[2] = {{lo, {0.3, 0.3, 0.3}}, {hi, {1, 1, 1}}};
    tf_curve src[3] = {{op, 2, 2}, {co, 2, 2}, {NULL, 0, 0}};

    if (tf == NULL)
        return SW_ERR_INVALID;
    if (!isfinite(lo) || !isfinite(hi) || lo > hi || !unit(alpha))
        return ctx_fail(tf->ctx, SW_ERR_INVALID,
                        "ramp %g..%g alpha %g: needs finite lo <= hi and alpha "
                        "in [0,1]",
                        lo, hi, alpha);
    return transfer_merge(tf, src);
}

/*
 * Rules for sw_volume_create_demo's volume: background 0, shell 100, knot
 * 200, core 255. The shell is a thin translucent skin, the knot an opaque
 * bluish white, the core red. Each surface ramps from 0 to its value over
 * about 1.5 voxels, so the knot's and the core's edges pass through the
 * shell's band: the bands are kept narrow so that those edges stay thin.
 */
sw_status sw_transfer_demo(sw_transfer *tf)
{
    static const char rules[] = "opacity  70 0.0\n"
                                "opacity  92 0.15\n"
                                "opacity 112 0.15\n"
                                "opacity 135 0.0\n"
                                "opacity 165 0.0\n"
                                "opacity 192 0.9\n"
                                "opacity 212 0.9\n"
                                "opacity 232 0.5\n"
                                "opacity 246 1.0\n"
                                /* linear colours (PNG output is sRGB-encoded): a warm amber
                                   shell, a pale steel-blue knot, a red core */
                                "color    80 0.80 0.36 0.14\n"
                                "color   130 0.72 0.30 0.12\n"
                                "color   170 0.30 0.45 0.80\n"
                                "color   222 0.42 0.55 0.85\n"
                                "color   240 0.85 0.03 0.02\n";
    if (tf == NULL)
        return SW_ERR_INVALID;
    return sw_transfer_parse(tf, rules, sizeof(rules) - 1, "demo transfer function");
}

/* ---- the text format -------------------------------------------------- */

#define TF_MAX_TOKENS 6   /* a keyword and up to four numbers, plus one   */
#define TF_TOKEN_CHARS 64 /* longer than any sensible number              */

typedef struct tf_token {
    const char *s;
    size_t len;
} tf_token;

typedef struct tf_parser {
    sw_context *ctx;
    const char *name;
    size_t line;
    tf_shading shade; /* the file's shading and material rules */
} tf_parser;

static int is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

static int token_is(const tf_token *t, const char *word)
{
    return t->len == strlen(word) && memcmp(t->s, word, t->len) == 0;
}

/* A token as a string for a message, cut short if it is long. */
static const char *token_show(const tf_token *t, char buf[TF_TOKEN_CHARS])
{
    size_t n = t->len < TF_TOKEN_CHARS - 1 ? t->len : TF_TOKEN_CHARS - 1;
    memcpy(buf, t->s, n);
    buf[n] = '\0';
    return buf;
}

static sw_status parse_number(tf_parser *p, const tf_token *t, const char *what, double *out)
{
    char buf[TF_TOKEN_CHARS];
    char *end;
    double v;

    if (t->len >= TF_TOKEN_CHARS)
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: %s '%.20s...' is too long", p->name,
                        p->line, what, t->s);
    token_show(t, buf);
    errno = 0;
    v = strtod(buf, &end);
    if (end == buf || *end != '\0')
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: %s '%s' is not a number", p->name,
                        p->line, what, buf);
    /* ERANGE on underflow is harmless (the value is 0 or tiny); on overflow
       the value is infinite and caught here. */
    if (!isfinite(v))
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: %s '%s' is not finite", p->name,
                        p->line, what, buf);
    *out = v;
    return SW_OK;
}

static sw_status parse_unit(tf_parser *p, const tf_token *t, const char *what, double *out)
{
    sw_status st = parse_number(p, t, what, out);
    if (st == SW_OK && !unit(*out))
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: %s %g is outside [0,1]", p->name,
                        p->line, what, *out);
    return st;
}

/* "shading on|off" or "material KA KD KS N"; a later rule replaces an
   earlier one, as a later option does on the command line. */
static sw_status parse_shading(tf_parser *p, const tf_token *tok, size_t ntok)
{
    static const char *const what[4] = {"ambient", "diffuse", "specular", "shininess"};
    char buf[TF_TOKEN_CHARS];
    double m[4];
    sw_status st;
    int k;

    if (token_is(&tok[0], "shading")) {
        if (ntok != 2 || !(token_is(&tok[1], "on") || token_is(&tok[1], "off")))
            return ctx_fail(p->ctx, SW_ERR_FORMAT,
                            "%s:%zu: expected 'shading on' or 'shading off'", p->name, p->line);
        p->shade.has_shading = 1;
        p->shade.shading = token_is(&tok[1], "on");
        return SW_OK;
    }
    if (ntok != 5)
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "%s:%zu: expected 4 numbers after '%s' (ambient, diffuse, specular, "
                        "shininess), found %zu%s",
                        p->name, p->line, token_show(&tok[0], buf), ntok - 1,
                        ntok == TF_MAX_TOKENS ? " or more" : "");
    for (k = 0; k < 4; k++) {
        if ((st = parse_number(p, &tok[k + 1], what[k], &m[k])) != SW_OK)
            return st;
        if (m[k] < 0)
            return ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: %s %g is negative", p->name,
                            p->line, what[k], m[k]);
    }
    p->shade.has_material = 1;
    memcpy(p->shade.material, m, sizeof(m));
    return SW_OK;
}

static sw_status parse_rule(tf_parser *p, const tf_token *tok, size_t ntok, tf_curve dst[3])
{
    char buf[TF_TOKEN_CHARS];
    tf_point pt = {0, {0, 0, 0}};
    size_t want;
    int which;
    sw_status st;

    if (token_is(&tok[0], "shading") || token_is(&tok[0], "material"))
        return parse_shading(p, tok, ntok);
    if (token_is(&tok[0], "opacity"))
        which = 0, want = 2;
    else if (token_is(&tok[0], "color"))
        which = 1, want = 4;
    else if (token_is(&tok[0], "gradient"))
        which = 2, want = 2;
    else
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "%s:%zu: unknown rule '%s' (expected opacity, color, "
                        "gradient, shading or material)",
                        p->name, p->line, token_show(&tok[0], buf));
    if (ntok - 1 != want) {
        /* ntok stops counting at TF_MAX_TOKENS: "found 5 or more" */
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "%s:%zu: expected %zu numbers after '%s', found %zu%s", p->name,
                        p->line, want, token_show(&tok[0], buf), ntok - 1,
                        ntok == TF_MAX_TOKENS ? " or more" : "");
    }
    switch (which) {
    case 0:
        if ((st = parse_number(p, &tok[1], "value", &pt.x)) != SW_OK ||
            (st = parse_unit(p, &tok[2], "alpha", &pt.y[0])) != SW_OK)
            return st;
        break;
    case 1:
        if ((st = parse_number(p, &tok[1], "value", &pt.x)) != SW_OK ||
            (st = parse_unit(p, &tok[2], "red", &pt.y[0])) != SW_OK ||
            (st = parse_unit(p, &tok[3], "green", &pt.y[1])) != SW_OK ||
            (st = parse_unit(p, &tok[4], "blue", &pt.y[2])) != SW_OK)
            return st;
        break;
    default:
        if ((st = parse_number(p, &tok[1], "gradient magnitude", &pt.x)) != SW_OK)
            return st;
        if (pt.x < 0)
            return ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: gradient magnitude %g is negative",
                            p->name, p->line, pt.x);
        if ((st = parse_unit(p, &tok[2], "gradient factor", &pt.y[0])) != SW_OK)
            return st;
        break;
    }
    st = curve_reserve(p->ctx, &dst[which], 1);
    if (st == SW_OK)
        curve_append(&dst[which], &pt);
    return st;
}

sw_status sw_transfer_parse(sw_transfer *tf, const char *text, size_t len, const char *name)
{
    tf_curve tmp[3] = {{NULL, 0, 0}, {NULL, 0, 0}, {NULL, 0, 0}};
    tf_parser p;
    tf_token tok[TF_MAX_TOKENS];
    size_t i = 0, ntok;
    sw_status st = SW_OK;
    int k;

    if (tf == NULL)
        return SW_ERR_INVALID;
    if (text == NULL && len > 0)
        return ctx_fail(tf->ctx, SW_ERR_INVALID, "sw_transfer_parse: NULL text");
    memset(&p, 0, sizeof(p));
    p.ctx = tf->ctx;
    p.name = name != NULL ? name : "transfer function";
    /* this project's own format: a byte-order mark an editor put first
       is no rule */
    i = lex_bom(text, len);

    while (i < len && st == SW_OK) {
        p.line++;
        ntok = 0;
        /* Split one line into tokens, stopping at '#' or the newline. */
        while (i < len && text[i] != '\n' && text[i] != '#') {
            if (is_space(text[i])) {
                i++;
                continue;
            }
            if (ntok < TF_MAX_TOKENS) {
                tok[ntok].s = text + i;
                tok[ntok].len = 0;
            }
            while (i < len && text[i] != '\n' && text[i] != '#' && !is_space(text[i])) {
                if (ntok < TF_MAX_TOKENS)
                    tok[ntok].len++;
                i++;
            }
            if (ntok < TF_MAX_TOKENS)
                ntok++;
        }
        while (i < len && text[i] != '\n')
            i++;
        if (i < len)
            i++; /* the newline */
        if (ntok > 0)
            st = parse_rule(&p, tok, ntok, tmp);
    }
    for (k = 0; k < 3 && st == SW_OK; k++)
        st = curve_sort(tf->ctx, &tmp[k]);
    if (st == SW_OK)
        st = transfer_merge(tf, tmp);
    if (st == SW_OK && p.shade.has_shading) {
        tf->shade.has_shading = 1;
        tf->shade.shading = p.shade.shading;
    }
    if (st == SW_OK && p.shade.has_material) {
        tf->shade.has_material = 1;
        memcpy(tf->shade.material, p.shade.material, sizeof(p.shade.material));
    }
    for (k = 0; k < 3; k++)
        curve_free(tf->ctx, &tmp[k]);
    return st;
}

sw_status sw_transfer_parse_paraview(sw_transfer *tf, const char *text, size_t len,
                                     const char *name, const char *preset)
{
    if (tf == NULL)
        return SW_ERR_INVALID;
    if (text == NULL && len > 0)
        return ctx_fail(tf->ctx, SW_ERR_INVALID, "sw_transfer_parse_paraview: NULL text");
    return tf_paraview_parse(tf, text, len, name != NULL ? name : "colour map", preset);
}

sw_status tf_read_file(sw_context *ctx, const char *path, char **text, size_t *len_out)
{
    char *buf = NULL, *grown;
    size_t len = 0, cap = 0, got;
    sw_status st = SW_OK;
    struct stat sb;
    FILE *f;

    f = fopen(path, "rb");
    if (f == NULL)
        return ctx_fail(ctx, SW_ERR_OPEN, "%s: cannot open: %s", path, strerror(errno));
    /* a folder opens, and fails only at the first read, as if the input
       had failed part way */
    if (fstat(fileno(f), &sb) == 0 && S_ISDIR(sb.st_mode)) {
        fclose(f);
        return ctx_fail(ctx, SW_ERR_OPEN, "%s: cannot open: is a directory", path);
    }
    /* Read to the end rather than trusting the size, so that pipes work;
       the buffer grows to one byte past the limit to detect a large file. */
    for (;;) {
        if (len == cap) {
            size_t ncap = cap ? cap * 2 : 4096;
            if (ncap > TF_MAX_FILE_BYTES + 1)
                ncap = TF_MAX_FILE_BYTES + 1;
            if (ncap == cap) {
                st = ctx_fail(ctx, SW_ERR_LIMIT,
                              "%s: transfer function file is over the limit of "
                              "%zu bytes",
                              path, TF_MAX_FILE_BYTES);
                break;
            }
            grown = ctx_alloc(ctx, ncap);
            if (grown == NULL) {
                st = ctx_fail_nomem(ctx, "a transfer function file", ncap);
                break;
            }
            if (len)
                memcpy(grown, buf, len);
            ctx_free(ctx, buf);
            buf = grown;
            cap = ncap;
        }
        got = fread(buf + len, 1, cap - len, f);
        len += got;
        if (got == 0 || len < cap) {
            if (ferror(f))
                st = ctx_fail(ctx, SW_ERR_IO, "%s: read failed: %s", path, strerror(errno));
            else if (!feof(f))
                continue;
            break;
        }
    }
    fclose(f);
    if (st == SW_OK && len > TF_MAX_FILE_BYTES)
        st = ctx_fail(ctx, SW_ERR_LIMIT,
                      "%s: transfer function file is over the limit of %zu bytes", path,
                      TF_MAX_FILE_BYTES);
    if (st != SW_OK) {
        ctx_free(ctx, buf);
        return st;
    }
    *text = buf;
    *len_out = len;
    return SW_OK;
}

sw_status sw_transfer_load(sw_transfer *tf, const char *path)
{
    return sw_transfer_import(tf, path, NULL);
}

/* ---- writing the text format ------------------------------------------ */

/* snprintf's contract over a whole text: what fits is written, the
   length it would have is counted. */
typedef struct tf_writer {
    char *buf;
    size_t size, len;
} tf_writer;

static void tf_printf(tf_writer *w, const char *fmt, ...) SW_PRINTF(2, 3);
static void tf_printf(tf_writer *w, const char *fmt, ...)
{
    va_list ap;
    int n;
    va_start(ap, fmt);
    n = vsnprintf(w->len < w->size ? w->buf + w->len : NULL,
                  w->len < w->size ? w->size - w->len : 0, fmt, ap);
    va_end(ap);
    if (n > 0)
        w->len += (size_t)n;
}

/* %.17g: every double is read back as itself, so the file's curves are
   the transfer function's, bit for bit. */
size_t sw_transfer_format(const sw_transfer *tf, char *buf, size_t size)
{
    tf_writer w = {buf, size, 0};
    size_t i;

    if (buf != NULL && size > 0)
        buf[0] = '\0';
    if (tf == NULL)
        return 0;
    if (buf == NULL)
        w.size = 0;
    tf_printf(&w, "# shearwarp transfer function (opacity VALUE ALPHA, color VALUE R G B,\n"
                  "# gradient MAGNITUDE FACTOR; colours linear)\n");
    for (i = 0; i < tf->opacity.count; i++)
        tf_printf(&w, "opacity %.17g %.17g\n", tf->opacity.points[i].x,
                  tf->opacity.points[i].y[0]);
    for (i = 0; i < tf->color.count; i++)
        tf_printf(&w, "color %.17g %.17g %.17g %.17g\n", tf->color.points[i].x,
                  tf->color.points[i].y[0], tf->color.points[i].y[1], tf->color.points[i].y[2]);
    for (i = 0; i < tf->gradient.count; i++)
        tf_printf(&w, "gradient %.17g %.17g\n", tf->gradient.points[i].x,
                  tf->gradient.points[i].y[0]);
    if (tf->shade.has_shading)
        tf_printf(&w, "shading %s\n", tf->shade.shading ? "on" : "off");
    if (tf->shade.has_material)
        tf_printf(&w, "material %.17g %.17g %.17g %.17g\n", tf->shade.material[0],
                  tf->shade.material[1], tf->shade.material[2], tf->shade.material[3]);
    return w.len;
}
