/*
 * tf_paraview.c - ParaView's colour maps as transfer functions: JSON
 * presets (read with jansson) and the older XML <ColorMaps> (read with
 * expat).
 *
 * A JSON preset file is an array of presets (ParaView's own
 * Remoting/Views/ColorMaps.json, and what "Export" writes); one preset is
 *
 *     { "Name": "Cool to Warm", "ColorSpace": "Diverging",
 *       "RGBPoints": [x, r, g, b,  x, r, g, b, ...],
 *       "Points":    [x, opacity, midpoint, sharpness, ...],    optional
 *       "NanColor":  [r, g, b],  "HSVWrap": 0 }                 optional
 *
 * The XML form, which ParaView converts to the same (vtkSMTransferFunction
 * Proxy::ConvertLegacyColorMapXMLToJSON), is
 *
 *     <ColorMaps>
 *       <ColorMap name="Cool to Warm" space="Diverging" indexedLookup="false">
 *         <Point x="0" o="0" r="0.23" g="0.299" b="0.754"/> ...
 *         <NaN r="1" g="1" b="0"/>
 *       </ColorMap>
 *     </ColorMaps>
 *
 * with space RGB, HSV, Lab, Diverging, Wrapped (HSV the short way round)
 * or NoChange; a lone <ColorMap> is a file too. ParaView reads only x, r,
 * g, b of a Point: its o is ignored there, and so here.
 *
 * ParaView interpolates a map's colours in its colour space (tf_color.c)
 * between display (sRGB) values; the renderer's colour points are linear
 * light, interpolated linearly. So each segment is sampled: split in
 * halves until, at a quarter, half and three quarters of every piece,
 * linear interpolation of the decoded ends, encoded again, is within
 * TF_PV_TOLERANCE of ParaView's colour on every channel. Opacity is
 * vtkPiecewiseFunction's: linear for midpoint 0.5 and sharpness 0, as
 * ParaView writes, else the curve its header describes (the midpoint the
 * fraction where the value is halfway, sharpness 0 linear to 1 a step),
 * sampled the same way. ParaView's opacity is per unit of its opacity
 * distance, about a voxel; it is used here as the opacity of a sample.
 *
 * jansson and expat allocate through functions that know no context;
 * both are pointed once at functions that allocate through the context
 * of the import running on the calling thread.
 */
#include "tf_color.h"
#include "transfer.h"

#include "lex.h"

#include <expat.h>
#include <jansson.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stdalign.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

/* Half of the 1/512 the tests hold the samples to, so that the pieces
   between the probed fractions stay inside it too. */
#define TF_PV_TOLERANCE (1.0 / 1024)
/* Halvings of one segment at most: 2^12 pieces of a segment. */
#define TF_PV_MAX_DEPTH 12
/* Control points of one map at most (ColorMaps.json's longest has 256). */
#define TF_PV_MAX_POINTS ((size_t)1 << 16)
/* Names of other maps listed in a "no preset named" message. */
#define TF_PV_LIST_CHARS 160

/* ---- the allocation bridge ---------------------------------------------- */

/* Each block carries its size in front (expat's realloc needs the old
   one), a header as wide as the strictest alignment so that the block
   after it keeps ctx_alloc's alignment. */
#define PV_HEADER                                                                              \
    ((size_t)alignof(max_align_t) > sizeof(size_t) ? alignof(max_align_t) : sizeof(size_t))

static _Thread_local sw_context *pv_ctx;
static _Thread_local int pv_nomem;
static pthread_once_t pv_once = PTHREAD_ONCE_INIT;

static void *pv_malloc(size_t size)
{
    unsigned char *p;
    if (pv_ctx == NULL || size > SIZE_MAX - PV_HEADER)
        return NULL;
    p = ctx_alloc(pv_ctx, size + PV_HEADER);
    if (p == NULL) {
        pv_nomem = 1;
        return NULL;
    }
    memcpy(p, &size, sizeof(size));
    return p + PV_HEADER;
}

static void pv_free(void *ptr)
{
    if (ptr != NULL)
        ctx_free(pv_ctx, (unsigned char *)ptr - PV_HEADER);
}

static void *pv_realloc(void *ptr, size_t size)
{
    size_t old;
    void *p;
    if (ptr == NULL)
        return pv_malloc(size);
    memcpy(&old, (unsigned char *)ptr - PV_HEADER, sizeof(old));
    p = pv_malloc(size);
    if (p == NULL)
        return NULL;
    memcpy(p, ptr, old < size ? old : size);
    pv_free(ptr);
    return p;
}

static void pv_setup(void)
{
    json_set_alloc_funcs(pv_malloc, pv_free);
}

/* ---- one colour map ------------------------------------------------------ */

typedef struct pv_list {
    double *v; /* quadruples */
    size_t count, capacity;
} pv_list;

typedef struct pv_map {
    tf_color_space space;
    int wrap;
    pv_list rgb;     /* x r g b                        */
    pv_list opacity; /* x opacity midpoint sharpness   */
    int has_nan;
    double nan[3];
    char title[96]; /* the map's name for messages     */
} pv_map;

static sw_status list_push(sw_context *ctx, pv_list *l, const double q[4], const char *what)
{
    if (l->count == l->capacity) {
        size_t cap = l->capacity ? l->capacity * 2 : 16;
        double *v;
        if (l->count >= TF_PV_MAX_POINTS)
            return ctx_fail(ctx, SW_ERR_LIMIT, "more than %zu %s points", TF_PV_MAX_POINTS,
                            what);
        v = ctx_alloc_array(ctx, cap, 4 * sizeof(double));
        if (v == NULL)
            return ctx_fail_nomem(ctx, "colour map points", cap * 4 * sizeof(double));
        if (l->count)
            memcpy(v, l->v, l->count * 4 * sizeof(double));
        ctx_free(ctx, l->v);
        l->v = v;
        l->capacity = cap;
    }
    memcpy(l->v + 4 * l->count, q, 4 * sizeof(double));
    l->count++;
    return SW_OK;
}

static void map_free(sw_context *ctx, pv_map *m)
{
    ctx_free(ctx, m->rgb.v);
    ctx_free(ctx, m->opacity.v);
    m->rgb.v = m->opacity.v = NULL;
    m->rgb.count = m->opacity.count = 0;
}

/* "RGB" and friends; NULL for a space this renderer does not draw. */
static const char *space_parse(const char *s, tf_color_space *space, int *wrap)
{
    if (strcmp(s, "RGB") == 0 || strcmp(s, "NoChange") == 0)
        *space = TF_SPACE_RGB;
    else if (strcmp(s, "HSV") == 0)
        *space = TF_SPACE_HSV;
    else if (strcmp(s, "Wrapped") == 0)
        *space = TF_SPACE_HSV, *wrap = 1;
    else if (strcmp(s, "Lab") == 0)
        *space = TF_SPACE_LAB;
    else if (strcmp(s, "Diverging") == 0)
        *space = TF_SPACE_DIVERGING;
    else
        return "expected RGB, HSV, Lab or Diverging (Lab/CIEDE2000 and Step are not "
               "supported)";
    return NULL;
}

/* Stable: equal x keep the file's order (a step). Insertion sort, as
   maps are short and nearly always sorted already. */
static void list_sort(pv_list *l)
{
    size_t i, j;
    double q[4];
    for (i = 1; i < l->count; i++) {
        memcpy(q, l->v + 4 * i, sizeof(q));
        for (j = i; j > 0 && l->v[4 * (j - 1)] > q[0]; j--)
            memcpy(l->v + 4 * j, l->v + 4 * (j - 1), sizeof(q));
        memcpy(l->v + 4 * j, q, sizeof(q));
    }
}

/* ---- sampling into the renderer's points --------------------------------- */

static double clamp01(double v)
{
    return v < 0 ? 0 : v > 1 ? 1 : v;
}

static sw_status push_color(sw_context *ctx, tf_curve *c, double x, const double rgb[3])
{
    tf_point p;
    int k;
    p.x = x;
    for (k = 0; k < 3; k++)
        p.y[k] = clamp01(tf_color_decode(clamp01(rgb[k])));
    return transfer_curve_push(ctx, c, &p);
}

typedef struct pv_segment {
    const pv_map *map;
    const double *a, *b; /* the two control points, x r g b */
} pv_segment;

static void segment_color(const pv_segment *s, double t, double rgb[3])
{
    tf_color_mix(s->map->space, s->map->wrap, s->a + 1, s->b + 1, t, rgb);
}

/* Whether linear light between the colours at t0 and t1 stays within the
   tolerance of the map's colours between them. */
static int color_close(const pv_segment *s, double t0, const double c0[3], double t1,
                       const double c1[3])
{
    static const double probe[3] = {0.25, 0.5, 0.75};
    double want[3];
    int i, k;
    for (i = 0; i < 3; i++) {
        segment_color(s, t0 + probe[i] * (t1 - t0), want);
        for (k = 0; k < 3; k++) {
            const double l0 = tf_color_decode(clamp01(c0[k])),
                         l1 = tf_color_decode(clamp01(c1[k]));
            const double got = tf_color_encode(l0 + probe[i] * (l1 - l0));
            if (fabs(got - clamp01(want[k])) > TF_PV_TOLERANCE)
                return 0;
        }
    }
    return 1;
}

/* Points at t0 (not t1) and inside (t0, t1), left to right. */
static sw_status color_pieces(sw_context *ctx, tf_curve *c, const pv_segment *s, double t0,
                              const double c0[3], double t1, const double c1[3], int depth)
{
    const double xa = s->a[0], xb = s->b[0];
    double tm, cm[3];
    sw_status st;
    if (depth >= TF_PV_MAX_DEPTH || color_close(s, t0, c0, t1, c1))
        return push_color(ctx, c, xa + t0 * (xb - xa), c0);
    tm = 0.5 * (t0 + t1);
    segment_color(s, tm, cm);
    if ((st = color_pieces(ctx, c, s, t0, c0, tm, cm, depth + 1)) != SW_OK)
        return st;
    return color_pieces(ctx, c, s, tm, cm, t1, c1, depth + 1);
}

/* vtkPiecewiseFunction between two nodes of values v1, v2: t moved so
   that the midpoint maps to 1/2, then for a sharpness between 0 and 1 a
   Hermite curve whose end slopes fall with the sharpness, on a t pushed
   towards the ends by the power 1 + 10 sharpness. */
static double opacity_at(const double *a, const double *b, double t)
{
    const double v1 = a[1], v2 = b[1], mid = a[2], sharp = a[3];
    double h1, h2, h3, h4, slope, v;
    t = t < mid ? 0.5 * t / mid : 0.5 + 0.5 * (t - mid) / (1 - mid);
    if (sharp > 0.99)
        return t < 0.5 ? v1 : v2;
    if (sharp < 0.01)
        return v1 + t * (v2 - v1);
    if (t < 0.5)
        t = 0.5 * pow(2 * t, 1 + 10 * sharp);
    else if (t > 0.5)
        t = 1 - 0.5 * pow(2 * (1 - t), 1 + 10 * sharp);
    h1 = 2 * t * t * t - 3 * t * t + 1;
    h2 = -2 * t * t * t + 3 * t * t;
    h3 = t * t * t - 2 * t * t + t;
    h4 = t * t * t - t * t;
    slope = (v2 - v1) * (1 - sharp);
    v = h1 * v1 + h2 * v2 + h3 * slope + h4 * slope;
    return fmax(fmin(v1, v2), fmin(fmax(v1, v2), v));
}

static sw_status opacity_pieces(sw_context *ctx, tf_curve *c, const double *a, const double *b,
                                double t0, double o0, double t1, double o1, int depth)
{
    static const double probe[3] = {0.25, 0.5, 0.75};
    tf_point p = {0, {0, 0, 0}};
    double tm, om;
    int i, close = 1;
    sw_status st;
    for (i = 0; i < 3 && close; i++) {
        const double t = t0 + probe[i] * (t1 - t0);
        close = fabs(o0 + probe[i] * (o1 - o0) - opacity_at(a, b, t)) <= TF_PV_TOLERANCE;
    }
    if (close || depth >= TF_PV_MAX_DEPTH) {
        p.x = a[0] + t0 * (b[0] - a[0]);
        p.y[0] = clamp01(o0);
        return transfer_curve_push(ctx, c, &p);
    }
    tm = 0.5 * (t0 + t1);
    om = opacity_at(a, b, tm);
    if ((st = opacity_pieces(ctx, c, a, b, t0, o0, tm, om, depth + 1)) != SW_OK)
        return st;
    return opacity_pieces(ctx, c, a, b, tm, om, t1, o1, depth + 1);
}

static sw_status map_sample(sw_context *ctx, const pv_map *m, tf_curve out[3])
{
    const pv_list *l = &m->rgb;
    tf_point p = {0, {0, 0, 0}};
    size_t i;
    sw_status st = SW_OK;

    for (i = 0; i + 1 < l->count && st == SW_OK; i++) {
        pv_segment s;
        s.map = m;
        s.a = l->v + 4 * i;
        s.b = l->v + 4 * (i + 1);
        if (s.a[0] == s.b[0]) { /* a step: the left colour ends here */
            st = push_color(ctx, &out[1], s.a[0], s.a + 1);
            continue;
        }
        st = color_pieces(ctx, &out[1], &s, 0, s.a + 1, 1, s.b + 1, 0);
    }
    if (st == SW_OK && l->count > 0)
        st = push_color(ctx, &out[1], l->v[4 * (l->count - 1)], l->v + 4 * (l->count - 1) + 1);

    l = &m->opacity;
    for (i = 0; i + 1 < l->count && st == SW_OK; i++) {
        const double *a = l->v + 4 * i, *b = l->v + 4 * (i + 1);
        if (a[0] == b[0] || (a[2] == 0.5 && a[3] == 0)) {
            p.x = a[0];
            p.y[0] = a[1];
            st = transfer_curve_push(ctx, &out[0], &p);
        } else {
            st = opacity_pieces(ctx, &out[0], a, b, 0, a[1], 1, b[1], 0);
        }
    }
    if (st == SW_OK && l->count > 0) {
        p.x = l->v[4 * (l->count - 1)];
        p.y[0] = l->v[4 * (l->count - 1) + 1];
        st = transfer_curve_push(ctx, &out[0], &p);
    }
    return st;
}

/* The map into tf: all its points or, on failure, none. */
static sw_status map_apply(sw_transfer *tf, pv_map *m, const char *name)
{
    tf_curve tmp[3] = {{NULL, 0, 0}, {NULL, 0, 0}, {NULL, 0, 0}};
    const double *first, *last;
    tf_point p = {0, {0, 0, 0}};
    sw_status st;
    int k, made_up = 0;

    if (m->rgb.count == 0)
        return ctx_fail(tf->ctx, SW_ERR_FORMAT, "%s: colour map \"%s\" has no colour points",
                        name, m->title);
    list_sort(&m->rgb);
    list_sort(&m->opacity);
    first = m->rgb.v;
    last = m->rgb.v + 4 * (m->rgb.count - 1);
    st = map_sample(tf->ctx, m, tmp);
    /* ParaView's own default opacity: 0 to 1 across the map's range */
    if (st == SW_OK && m->opacity.count == 0) {
        made_up = 1;
        p.x = first[0];
        st = transfer_curve_push(tf->ctx, &tmp[0], &p);
        p.x = last[0];
        p.y[0] = 1;
        if (st == SW_OK)
            st = transfer_curve_push(tf->ctx, &tmp[0], &p);
    }
    if (st == SW_OK)
        st = transfer_add_curves(tf, tmp);
    for (k = 0; k < 3; k++)
        transfer_curve_free(tf->ctx, &tmp[k]);
    if (st != SW_OK)
        return st;
    tf->from_preset = 1;
    tf->preset_range[0] = first[0];
    tf->preset_range[1] = last[0];
    tf->has_nan = m->has_nan;
    memcpy(tf->nan_rgb, m->nan, sizeof(m->nan));
    if (made_up)
        snprintf(tf->note, sizeof(tf->note),
                 "%s: colour map \"%s\" has no opacity points: opacity ramps from 0 to 1 "
                 "across the map's range, ParaView's default",
                 name, m->title);
    else
        tf->note[0] = '\0';
    return SW_OK;
}

static void title_set(pv_map *m, const char *s)
{
    snprintf(m->title, sizeof(m->title), "%s", s != NULL ? s : "");
}

/* Add a map's name to the list a "no preset named" message shows. */
static void list_name(char *list, const char *s)
{
    size_t n = strlen(list);
    if (n + 1 >= TF_PV_LIST_CHARS)
        return;
    snprintf(list + n, TF_PV_LIST_CHARS - n, "%s\"%s\"", n ? ", " : "", s);
    if (strlen(list) + 1 >= TF_PV_LIST_CHARS)
        snprintf(list + TF_PV_LIST_CHARS - 5, 5, "...");
}

/* ---- JSON ----------------------------------------------------------------- */

/* The preset's numbers under key, in groups of four, into l. */
static sw_status json_points(sw_context *ctx, json_t *preset, const char *key, pv_list *l,
                             int opacity, const char *name, const pv_map *m)
{
    json_t *a = json_object_get(preset, key), *v;
    size_t n, i;
    double q[4] = {0, 0, 0.5, 0};
    sw_status st;

    if (a == NULL)
        return SW_OK;
    if (!json_is_array(a))
        return ctx_fail(ctx, SW_ERR_FORMAT, "%s: preset \"%s\": %s is not an array", name,
                        m->title, key);
    n = json_array_size(a);
    if (n % 4 != 0)
        return ctx_fail(ctx, SW_ERR_FORMAT,
                        "%s: preset \"%s\": %s holds %zu numbers, not groups of four (%s)",
                        name, m->title, key, n,
                        opacity ? "x, opacity, midpoint, sharpness" : "x, r, g, b");
    for (i = 0; i < n; i++) {
        v = json_array_get(a, i);
        if (!json_is_number(v))
            return ctx_fail(ctx, SW_ERR_FORMAT, "%s: preset \"%s\": %s[%zu] is not a number",
                            name, m->title, key, i);
        q[i % 4] = json_number_value(v);
        if (!isfinite(q[i % 4]) || (i % 4 != 0 && (q[i % 4] < 0 || q[i % 4] > 1)))
            return ctx_fail(ctx, SW_ERR_FORMAT, "%s: preset \"%s\": %s[%zu] = %g is outside %s",
                            name, m->title, key, i, q[i % 4],
                            i % 4 == 0 ? "the finite numbers" : "[0,1]");
        if (i % 4 == 3 && (st = list_push(ctx, l, q, key)) != SW_OK)
            return st;
    }
    return SW_OK;
}

static sw_status json_preset(sw_context *ctx, json_t *p, const char *name, pv_map *m)
{
    json_t *v;
    const char *why;
    sw_status st;
    int k;

    if ((v = json_object_get(p, "ColorSpace")) != NULL) {
        if (!json_is_string(v))
            return ctx_fail(ctx, SW_ERR_FORMAT, "%s: preset \"%s\": ColorSpace is not a string",
                            name, m->title);
        if ((why = space_parse(json_string_value(v), &m->space, &m->wrap)) != NULL)
            return ctx_fail(ctx, SW_ERR_UNSUPPORTED, "%s: preset \"%s\": ColorSpace \"%s\": %s",
                            name, m->title, json_string_value(v), why);
    }
    if ((v = json_object_get(p, "HSVWrap")) != NULL) {
        if (!json_is_number(v) && !json_is_boolean(v))
            return ctx_fail(ctx, SW_ERR_FORMAT,
                            "%s: preset \"%s\": HSVWrap is not a number or true/false", name,
                            m->title);
        m->wrap = json_is_boolean(v) ? json_is_true(v) : json_number_value(v) != 0;
    }
    if ((v = json_object_get(p, "NanColor")) != NULL) {
        if (!json_is_array(v) || json_array_size(v) != 3)
            return ctx_fail(ctx, SW_ERR_FORMAT,
                            "%s: preset \"%s\": NanColor is not an array of three numbers",
                            name, m->title);
        for (k = 0; k < 3; k++) {
            json_t *c = json_array_get(v, (size_t)k);
            m->nan[k] = json_is_number(c) ? json_number_value(c) : -1;
            if (!(m->nan[k] >= 0 && m->nan[k] <= 1))
                return ctx_fail(ctx, SW_ERR_FORMAT,
                                "%s: preset \"%s\": NanColor[%d] is not a number in [0,1]",
                                name, m->title, k);
        }
        m->has_nan = 1;
    }
    if (json_object_get(p, "RGBPoints") == NULL &&
        (json_object_get(p, "IndexedColors") != NULL || json_object_get(p, "Annotations")))
        return ctx_fail(ctx, SW_ERR_UNSUPPORTED,
                        "%s: preset \"%s\" is categorical (IndexedColors): give a label table "
                        "with --labels instead",
                        name, m->title);
    if ((st = json_points(ctx, p, "RGBPoints", &m->rgb, 0, name, m)) != SW_OK)
        return st;
    return json_points(ctx, p, "Points", &m->opacity, 1, name, m);
}

static sw_status json_import(sw_transfer *tf, const char *text, size_t len, const char *name,
                             const char *want)
{
    sw_context *ctx = tf->ctx;
    json_error_t err;
    json_t *root, *p = NULL;
    pv_map m;
    char seen[TF_PV_LIST_CHARS] = "";
    size_t i, n;
    sw_status st;

    memset(&m, 0, sizeof(m));
    root = json_loadb(text, len, JSON_REJECT_DUPLICATES, &err);
    if (root == NULL) {
        if (pv_nomem)
            return ctx_fail_nomem(ctx, "a JSON colour map", len);
        return ctx_fail(ctx, SW_ERR_FORMAT, "%s:%d:%d: %s", name, err.line, err.column,
                        err.text);
    }
    n = json_is_array(root) ? json_array_size(root) : 1;
    for (i = 0; i < n && p == NULL; i++) {
        json_t *q = json_is_array(root) ? json_array_get(root, i) : root;
        json_t *nm = json_is_object(q) ? json_object_get(q, "Name") : NULL;
        const char *s = json_is_string(nm) ? json_string_value(nm) : "";
        if (!json_is_object(q)) {
            st = ctx_fail(ctx, SW_ERR_FORMAT,
                          "%s: %s %zu is not a preset object (expected [{\"Name\": ..., "
                          "\"RGBPoints\": [...]}, ...])",
                          name, json_is_array(root) ? "item" : "the file's value", i);
            json_decref(root);
            return st;
        }
        if (want == NULL || strcmp(want, s) == 0) {
            p = q;
            title_set(&m, s);
        } else {
            list_name(seen, s);
        }
    }
    if (p == NULL) {
        json_decref(root);
        if (want != NULL)
            return ctx_fail(ctx, SW_ERR_FORMAT, "%s: no preset named \"%s\" (there are %s)",
                            name, want, seen[0] ? seen : "none");
        return ctx_fail(ctx, SW_ERR_FORMAT, "%s: no presets in the file", name);
    }
    st = json_preset(ctx, p, name, &m);
    json_decref(root);
    if (st == SW_OK)
        st = map_apply(tf, &m, name);
    map_free(ctx, &m);
    return st;
}

/* ---- XML ------------------------------------------------------------------ */

typedef struct xml_state {
    sw_context *ctx;
    XML_Parser parser;
    const char *name, *want;
    int depth;     /* of the element being opened                     */
    int map_depth; /* depth of the <ColorMap> being read, or -1       */
    int taken;     /* a map was read                                  */
    int colormaps; /* the root is <ColorMaps>                         */
    sw_status st;
    pv_map map;
    char seen[TF_PV_LIST_CHARS];
} xml_state;

static const char *xml_attr(const XML_Char **attrs, const char *key)
{
    int i;
    for (i = 0; attrs[i] != NULL; i += 2)
        if (strcmp(attrs[i], key) == 0)
            return attrs[i + 1];
    return NULL;
}

static void xml_fail(xml_state *x, sw_status st, const char *what, const char *detail)
{
    x->st = ctx_fail(x->ctx, st, "%s:%lu:%lu: %s%s", x->name,
                     (unsigned long)XML_GetCurrentLineNumber(x->parser),
                     (unsigned long)XML_GetCurrentColumnNumber(x->parser) + 1, what, detail);
    XML_StopParser(x->parser, XML_FALSE);
}

/* Attribute key of the element as a number in [lo, hi]; 0 on failure
   (reported). */
static int xml_number(xml_state *x, const XML_Char **attrs, const char *element,
                      const char *key, double lo, double hi, double *out)
{
    const char *s = xml_attr(attrs, key);
    char msg[128];
    lex_span t;
    if (s == NULL) {
        snprintf(msg, sizeof(msg), "<%s> lacks the attribute %s", element, key);
        xml_fail(x, SW_ERR_FORMAT, msg, "");
        return 0;
    }
    t.s = s;
    t.len = strlen(s);
    if (!lex_double(lex_trim(t), out) || *out < lo || *out > hi) {
        snprintf(msg, sizeof(msg), "<%s %s=\"%.24s\">: expected a number", element, key, s);
        xml_fail(x, SW_ERR_FORMAT, msg, lo > -1e300 ? " in [0,1]" : "");
        return 0;
    }
    return 1;
}

static void xml_map_start(xml_state *x, const XML_Char **attrs)
{
    const char *name = xml_attr(attrs, "name"), *space = xml_attr(attrs, "space");
    const char *indexed = xml_attr(attrs, "indexedLookup"), *why;
    if (x->taken || (x->want != NULL && (name == NULL || strcmp(name, x->want) != 0))) {
        if (!x->taken)
            list_name(x->seen, name != NULL ? name : "");
        return;
    }
    x->map_depth = x->depth;
    title_set(&x->map, name);
    if (indexed != NULL && strcmp(indexed, "true") == 0) {
        xml_fail(x, SW_ERR_UNSUPPORTED,
                 "an indexedLookup (categorical) colour map: give a label table with --labels "
                 "instead",
                 "");
        return;
    }
    if (space != NULL && (why = space_parse(space, &x->map.space, &x->map.wrap)) != NULL)
        xml_fail(x, SW_ERR_UNSUPPORTED, "space: ", why);
}

static void XMLCALL xml_start(void *user, const XML_Char *element, const XML_Char **attrs)
{
    xml_state *x = user;
    double q[4] = {0, 0, 0, 0};
    sw_status st;
    if (x->st != SW_OK)
        return;
    if (x->depth == 0) {
        x->colormaps = strcmp(element, "ColorMaps") == 0;
        if (!x->colormaps && strcmp(element, "ColorMap") != 0)
            xml_fail(x, SW_ERR_FORMAT, "expected <ColorMaps> or <ColorMap> first, found <",
                     element);
        else if (!x->colormaps)
            xml_map_start(x, attrs);
    } else if (x->depth == 1 && x->colormaps && strcmp(element, "ColorMap") == 0) {
        xml_map_start(x, attrs);
    } else if (x->map_depth >= 0 && x->depth == x->map_depth + 1) {
        if (strcmp(element, "Point") == 0) {
            if (xml_number(x, attrs, element, "x", -1e308, 1e308, &q[0]) &&
                xml_number(x, attrs, element, "r", 0, 1, &q[1]) &&
                xml_number(x, attrs, element, "g", 0, 1, &q[2]) &&
                xml_number(x, attrs, element, "b", 0, 1, &q[3]) &&
                (st = list_push(x->ctx, &x->map.rgb, q, "colour")) != SW_OK) {
                x->st = st;
                XML_StopParser(x->parser, XML_FALSE);
            }
        } else if (strcmp(element, "NaN") == 0) {
            if (xml_number(x, attrs, element, "r", 0, 1, &x->map.nan[0]) &&
                xml_number(x, attrs, element, "g", 0, 1, &x->map.nan[1]) &&
                xml_number(x, attrs, element, "b", 0, 1, &x->map.nan[2]))
                x->map.has_nan = 1;
        }
    }
    x->depth++;
}

static void XMLCALL xml_end(void *user, const XML_Char *element)
{
    xml_state *x = user;
    (void)element;
    x->depth--;
    if (x->depth == x->map_depth) {
        x->map_depth = -1;
        x->taken = 1;
    }
}

/* A document type could declare entities; a colour map needs none. */
static void XMLCALL xml_doctype(void *user, const XML_Char *doctype, const XML_Char *sysid,
                                const XML_Char *pubid, int internal)
{
    xml_state *x = user;
    (void)doctype, (void)sysid, (void)pubid, (void)internal;
    if (x->st == SW_OK)
        xml_fail(x, SW_ERR_FORMAT, "a <!DOCTYPE> is not accepted in a colour map", "");
}

static sw_status xml_import(sw_transfer *tf, const char *text, size_t len, const char *name,
                            const char *want)
{
    static const XML_Memory_Handling_Suite suite = {pv_malloc, pv_realloc, pv_free};
    xml_state x;
    sw_status st;

    if (len > INT_MAX)
        return ctx_fail(tf->ctx, SW_ERR_LIMIT, "%s: over %d bytes", name, INT_MAX);
    memset(&x, 0, sizeof(x));
    x.ctx = tf->ctx;
    x.name = name;
    x.want = want;
    x.map_depth = -1;
    x.st = SW_OK;
    x.parser = XML_ParserCreate_MM(NULL, &suite, NULL);
    if (x.parser == NULL)
        return ctx_fail_nomem(tf->ctx, "an XML parser", 0);
    XML_SetUserData(x.parser, &x);
    XML_SetElementHandler(x.parser, xml_start, xml_end);
    XML_SetStartDoctypeDeclHandler(x.parser, xml_doctype);
    if (XML_Parse(x.parser, text, (int)len, XML_TRUE) == XML_STATUS_ERROR && x.st == SW_OK) {
        if (pv_nomem || XML_GetErrorCode(x.parser) == XML_ERROR_NO_MEMORY)
            x.st = ctx_fail_nomem(tf->ctx, "an XML colour map", len);
        else
            x.st = ctx_fail(tf->ctx, SW_ERR_FORMAT, "%s:%lu:%lu: %s", name,
                            (unsigned long)XML_GetCurrentLineNumber(x.parser),
                            (unsigned long)XML_GetCurrentColumnNumber(x.parser) + 1,
                            XML_ErrorString(XML_GetErrorCode(x.parser)));
    }
    XML_ParserFree(x.parser);
    st = x.st;
    if (st == SW_OK && !x.taken) {
        if (want != NULL)
            st = ctx_fail(tf->ctx, SW_ERR_FORMAT,
                          "%s: no colour map named \"%s\" (there are %s)", name, want,
                          x.seen[0] ? x.seen : "none");
        else
            st = ctx_fail(tf->ctx, SW_ERR_FORMAT, "%s: no <ColorMap> in the file", name);
    }
    if (st == SW_OK)
        st = map_apply(tf, &x.map, name);
    map_free(tf->ctx, &x.map);
    return st;
}

/* ---- the entry ------------------------------------------------------------ */

sw_status tf_paraview_parse(sw_transfer *tf, const char *text, size_t len, const char *name,
                            const char *preset)
{
    sw_context *outer = pv_ctx;
    size_t i = lex_bom(text, len);
    sw_status st;

    pthread_once(&pv_once, pv_setup);
    pv_ctx = tf->ctx;
    pv_nomem = 0;
    while (i < len && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' || text[i] == '\n'))
        i++;
    if (i < len && text[i] == '<')
        st = xml_import(tf, text, len, name, preset);
    else if (i < len && (text[i] == '[' || text[i] == '{'))
        st = json_import(tf, text + lex_bom(text, len), len - lex_bom(text, len), name, preset);
    else
        st = ctx_fail(tf->ctx, SW_ERR_FORMAT,
                      "%s: not a ParaView colour map (JSON starts with '[' or '{', XML with "
                      "'<')",
                      name);
    pv_ctx = outer;
    return st;
}
