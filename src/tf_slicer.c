/*
 * tf_slicer.c - 3D Slicer's volume property files (.vp) as transfer
 * functions.
 *
 * The format is vtkMRMLVolumePropertyStorageNode's (Slicer's
 * Modules/Loadable/VolumeRendering/MRML): nine lines of text, written by
 * WriteDataInternal and read back line by line by ReadDataInternal,
 *
 *     1                        interpolation type (0 nearest, 1 linear)
 *     1                        shade (0 or 1)
 *     0.9                      diffuse
 *     0.1                      ambient
 *     0.2                      specular
 *     10                       specular power
 *     8 -3024 0 -16 0 641 0.7 3071 0.7          scalar opacity: 2N numbers, x a
 *     4 0 1 255 1                               gradient opacity: 2N, |g| a
 *     16 -3024 0 0 0 -16 0.73 0.25 0.3 ...      colour: 4N, x r g b
 *
 * each curve line a count of the numbers that follow it, then the
 * numbers (vtkMRMLVolumePropertyNode::DataToString); an empty curve line
 * leaves that curve out. Slicer makes each curve's x increasing
 * (HigherAndUnique: an x below the one before it is raised to it), and
 * so does this reader; two points at one x are a step here.
 *
 * What the numbers mean in Slicer (VTK's vtkVolumeProperty) and here:
 *   - scalar opacity is the opacity of 1 mm of ray (VTK's
 *     ScalarOpacityUnitDistance, 1 by default, which the .vp file does not
 *     store and Slicer leaves alone); here it is that of the smallest voxel
 *     spacing s (in mm): a becomes 1 - (1 - a)^s;
 *   - gradient magnitudes are data units per mm there and per voxel here:
 *     g becomes g s (exact for a cubic grid; on another, s is its
 *     smallest spacing). A gradient curve whose factors are all 1, the
 *     presets' "4 0 1 255 1", changes nothing and is left out; points
 *     below magnitude 0 (US-Fetal's) are cut off at 0;
 *   - colours are what Slicer shows on screen, sRGB; here transfer
 *     functions hold linear light, which the PNG output encodes as sRGB:
 *     each component is made linear, so a region of one colour shows as
 *     the same colour;
 *   - shade and the material (ambient, diffuse, specular, specular power)
 *     become the transfer function's shading (sw_transfer_get_shading).
 *     Slicer lights the volume from the camera; the frame's lights here
 *     are its own;
 *   - the interpolation type is checked, not used (samples are always
 *     interpolated here).
 */
#include "tf_import.h"

#include <math.h>
#include <string.h>

#include "colormap.h"
#include "lex.h"

/* The lines of a volume property, in their order. */
enum {
    VP_INTERPOLATION,
    VP_SHADE,
    VP_DIFFUSE,
    VP_AMBIENT,
    VP_SPECULAR,
    VP_POWER,
    VP_OPACITY,
    VP_GRADIENT,
    VP_COLOR,
    VP_LINES
};

/* A curve has at most this many numbers: far more than any editor makes,
   small enough that the count cannot overflow anything. */
#define VP_MAX_NUMBERS ((uint64_t)1 << 22)

typedef struct vp_parser {
    sw_context *ctx;
    const char *name;
    size_t line; /* 1-based, for messages */
    double spacing;
} vp_parser;

double tf_import_spacing(const sw_volume *vol)
{
    sw_volume_desc d;
    double s;
    if (vol == NULL)
        return 1.0;
    sw_volume_get_desc(vol, &d);
    s = d.spacing[0];
    if (d.spacing[1] < s)
        s = d.spacing[1];
    if (d.spacing[2] < s)
        s = d.spacing[2];
    return s;
}

/* Line 1..6: one number, nothing else. */
static sw_status vp_scalar(vp_parser *p, lex_span line, const char *what, double *out)
{
    char buf[LEX_SHOW];
    lex_span rest = lex_trim(line), tok;
    if (!lex_token(&rest, &tok))
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: the %s is missing", p->name, p->line,
                        what);
    if (lex_count(rest) != 0)
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "%s:%zu: expected the %s alone on its line, found more", p->name,
                        p->line, what);
    if (!lex_double(tok, out))
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: %s '%s' is not a number", p->name,
                        p->line, what, lex_show(tok, buf));
    return SW_OK;
}

/* A number of a curve, checked to [0,1] when unit. */
static sw_status vp_number(vp_parser *p, lex_span *rest, const char *what, int unit,
                           double *out)
{
    char buf[LEX_SHOW];
    lex_span tok;
    if (!lex_token(rest, &tok))
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: the %s is missing", p->name, p->line,
                        what);
    if (!lex_double(tok, out))
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: %s '%s' is not a number", p->name,
                        p->line, what, lex_show(tok, buf));
    if (unit && !(*out >= 0 && *out <= 1))
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: %s %g is outside [0,1]", p->name,
                        p->line, what, *out);
    return SW_OK;
}

/* A curve line's count: the numbers that follow it, a multiple of per
   (2 or 4); 0 for an empty line. */
static sw_status vp_count(vp_parser *p, lex_span *rest, const char *curve, unsigned per,
                          size_t *points)
{
    char buf[LEX_SHOW];
    lex_span tok;
    uint64_t n;
    size_t found;

    *points = 0;
    if (!lex_token(rest, &tok))
        return SW_OK;
    if (!lex_u64(tok, VP_MAX_NUMBERS, &n))
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "%s:%zu: the %s's count '%s' is not a whole number 0..%llu", p->name,
                        p->line, curve, lex_show(tok, buf), (unsigned long long)VP_MAX_NUMBERS);
    if (n % per != 0)
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "%s:%zu: the %s's count %llu is not a multiple of %u (%s)", p->name,
                        p->line, curve, (unsigned long long)n, per,
                        per == 2 ? "x and opacity" : "x, red, green and blue");
    found = lex_count(*rest);
    if (found != n)
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "%s:%zu: the %s's count says %llu numbers, %zu follow", p->name,
                        p->line, curve, (unsigned long long)n, found);
    *points = (size_t)(n / per);
    return SW_OK;
}

/* Slicer's rule: each x at least the one before it. */
static double vp_increasing(double x, int first, double *prev)
{
    if (!first && x < *prev)
        x = *prev;
    *prev = x;
    return x;
}

static sw_status vp_opacity(vp_parser *p, lex_span rest, sw_transfer *tmp)
{
    size_t n, i;
    double x, a, prev = 0;
    sw_status st = vp_count(p, &rest, "scalar opacity", 2, &n);
    for (i = 0; i < n && st == SW_OK; i++) {
        if ((st = vp_number(p, &rest, "value", 0, &x)) != SW_OK ||
            (st = vp_number(p, &rest, "opacity", 1, &a)) != SW_OK)
            break;
        /* a of 1 mm is 1 - (1 - a)^s of s mm; pow(0, s) is 0 for s > 0 */
        st = sw_transfer_add_opacity(tmp, vp_increasing(x, i == 0, &prev),
                                     1.0 - pow(1.0 - a, p->spacing));
    }
    return st;
}

/* The gradient curve, converted to magnitudes per voxel, cut at 0 and
   left out when every factor is 1. */
static sw_status vp_gradient(vp_parser *p, lex_span rest, sw_transfer *tmp)
{
    lex_span again;
    size_t n, i;
    double g, a, prev = 0, last_g = 0, last_a = 0;
    int all_one = 1, added = 0;
    sw_status st = vp_count(p, &rest, "gradient opacity", 2, &n);

    again = rest;
    for (i = 0; i < n && st == SW_OK; i++) {
        if ((st = vp_number(p, &rest, "gradient magnitude", 0, &g)) != SW_OK ||
            (st = vp_number(p, &rest, "gradient opacity", 1, &a)) != SW_OK)
            break;
        all_one &= a == 1.0;
    }
    if (st != SW_OK || all_one)
        return st;
    rest = again;
    for (i = 0; i < n && st == SW_OK; i++) {
        vp_number(p, &rest, "gradient magnitude", 0, &g); /* checked above */
        vp_number(p, &rest, "gradient opacity", 1, &a);
        g = vp_increasing(g, i == 0, &prev);
        if (g > 0 && !added && i > 0) {
            /* the curve crosses 0 between the last point and this one */
            const double t = (0 - last_g) / (g - last_g);
            st = sw_transfer_add_gradient(tmp, 0, last_a + t * (a - last_a));
            added = 1;
        }
        if (st == SW_OK && g >= 0 && !isfinite(g * p->spacing))
            st = ctx_fail(p->ctx, SW_ERR_FORMAT,
                          "%s:%zu: gradient magnitude %g is too large for voxels of %g mm",
                          p->name, p->line, g, p->spacing);
        if (st == SW_OK && g >= 0) {
            st = sw_transfer_add_gradient(tmp, g * p->spacing, a);
            added = 1;
        }
        last_g = g;
        last_a = a;
    }
    /* every point below 0: the curve is constant from its last one on */
    if (st == SW_OK && !added && n > 0)
        st = sw_transfer_add_gradient(tmp, 0, last_a);
    return st;
}

static sw_status vp_color(vp_parser *p, lex_span rest, sw_transfer *tmp)
{
    static const char *const what[3] = {"red", "green", "blue"};
    size_t n, i;
    double x, rgb[3], prev = 0;
    int k;
    sw_status st = vp_count(p, &rest, "colour", 4, &n);
    for (i = 0; i < n && st == SW_OK; i++) {
        if ((st = vp_number(p, &rest, "value", 0, &x)) != SW_OK)
            break;
        for (k = 0; k < 3 && st == SW_OK; k++)
            if ((st = vp_number(p, &rest, what[k], 1, &rgb[k])) == SW_OK)
                rgb[k] = colormap_linear(rgb[k]);
        if (st == SW_OK)
            st = sw_transfer_add_color(tmp, vp_increasing(x, i == 0, &prev), rgb[0], rgb[1],
                                       rgb[2]);
    }
    return st;
}

static sw_status vp_parse_lines(vp_parser *p, const char *text, size_t len, sw_transfer *tmp)
{
    static const char *const what[VP_POWER + 1] = {
        "interpolation type", "shade flag", "diffuse", "ambient", "specular", "specular power"};
    double v[VP_POWER + 1];
    lex_span line;
    size_t pos = lex_bom(text, len);
    sw_status st = SW_OK;
    int k;

    for (k = 0; k < VP_LINES && st == SW_OK; k++) {
        p->line = (size_t)k + 1;
        if (!lex_line(text, len, &pos, &line))
            return ctx_fail(p->ctx, SW_ERR_FORMAT,
                            "%s:%zu: the file ends early: a 3D Slicer volume property has "
                            "%d lines",
                            p->name, p->line, VP_LINES);
        if (k <= VP_POWER) {
            st = vp_scalar(p, line, what[k], &v[k]);
            if (st == SW_OK && k <= VP_SHADE && v[k] != 0 && v[k] != 1)
                st = ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: the %s %g is neither 0 nor 1",
                              p->name, p->line, what[k], v[k]);
            if (st == SW_OK && k > VP_SHADE && v[k] < 0)
                st = ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: the %s %g is negative", p->name,
                              p->line, what[k], v[k]);
        } else if (k == VP_OPACITY)
            st = vp_opacity(p, line, tmp);
        else if (k == VP_GRADIENT)
            st = vp_gradient(p, line, tmp);
        else
            st = vp_color(p, line, tmp);
    }
    if (st != SW_OK)
        return st;
    while (lex_line(text, len, &pos, &line)) {
        p->line++;
        if (lex_trim(line).len != 0)
            return ctx_fail(p->ctx, SW_ERR_FORMAT,
                            "%s:%zu: text after the colour line (a 3D Slicer volume property "
                            "has %d lines)",
                            p->name, p->line, VP_LINES);
    }
    tmp->shade.has_shading = tmp->shade.has_material = 1;
    tmp->shade.shading = v[VP_SHADE] != 0;
    tmp->shade.material[0] = v[VP_AMBIENT];
    tmp->shade.material[1] = v[VP_DIFFUSE];
    tmp->shade.material[2] = v[VP_SPECULAR];
    tmp->shade.material[3] = v[VP_POWER];
    return SW_OK;
}

sw_status tf_slicer_parse(sw_transfer *tf, const char *text, size_t len, const char *name,
                          double spacing)
{
    sw_transfer *tmp = NULL;
    vp_parser p;
    sw_status st;

    if (tf == NULL)
        return SW_ERR_INVALID;
    if (text == NULL && len > 0)
        return ctx_fail(tf->ctx, SW_ERR_INVALID, "3D Slicer volume property: NULL text");
    if (!(spacing > 0) || !isfinite(spacing))
        return ctx_fail(tf->ctx, SW_ERR_INVALID, "3D Slicer volume property: spacing %g",
                        spacing);
    memset(&p, 0, sizeof(p));
    p.ctx = tf->ctx;
    p.name = name != NULL ? name : "3D Slicer volume property";
    p.spacing = spacing;
    /* the rules go to a transfer function of their own first, so that a
       failure halfway leaves tf as it was */
    st = sw_transfer_create(tf->ctx, &tmp);
    if (st == SW_OK)
        st = vp_parse_lines(&p, text, len, tmp);
    if (st == SW_OK)
        st = tf_merge(tf, tmp);
    sw_transfer_destroy(tmp);
    return st;
}

sw_status sw_transfer_parse_slicer(sw_transfer *tf, const char *text, size_t len,
                                   const char *name, const sw_volume *vol)
{
    if (tf == NULL)
        return SW_ERR_INVALID;
    return tf_slicer_parse(tf, text, len, name, tf_import_spacing(vol));
}

int tf_slicer_sniff(const char *text, size_t len)
{
    lex_span line, t, rest;
    size_t pos = lex_bom(text, len);
    uint64_t n;
    int k;

    for (k = 0; k < VP_OPACITY + 1; k++) {
        if (!lex_line(text, len, &pos, &line))
            return 0;
        rest = lex_trim(line);
        if (k == 0 && !(lex_is(rest, "0") || lex_is(rest, "1")))
            return 0;
    }
    /* the scalar opacity line: a count, then numbers (or nothing) */
    return rest.len == 0 || (lex_token(&rest, &t) && lex_u64(t, VP_MAX_NUMBERS, &n));
}
