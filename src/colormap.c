/*
 * colormap.c - named colour maps: grey, viridis, magma, inferno, plasma,
 * cividis, turbo, hot and cool-to-warm, looked up by name, evaluated at
 * t in [0,1], and laid over a range of data values as a transfer
 * function's colour curve.
 *
 * Each map but grey is its published table of 256 sRGB entries
 * (colormap_data.c), evenly spaced: entry i is t = i / 255, and between
 * entries the colour is linear. The tables are sRGB because that is how
 * they were designed (perceptually even on screen); as a colour curve
 * each entry is made linear light, so that the PNG output, which encodes
 * linear light as sRGB, shows the published colour at each entry.
 */
#include "colormap.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "transfer.h"

typedef struct colormap {
    const char *name;
    const float (*table)[3]; /* COLORMAP_ENTRIES entries; NULL: grey */
} colormap;

static const colormap maps[] = {
    {"grey", NULL},
    {"viridis", colormap_viridis},
    {"magma", colormap_magma},
    {"inferno", colormap_inferno},
    {"plasma", colormap_plasma},
    {"cividis", colormap_cividis},
    {"turbo", colormap_turbo},
    {"hot", colormap_hot},
    {"cool-to-warm", colormap_cool_to_warm},
};

#define NMAPS (sizeof(maps) / sizeof(maps[0]))

double colormap_linear(double srgb)
{
    return srgb <= 0.04045 ? srgb / 12.92 : pow((srgb + 0.055) / 1.055, 2.4);
}

/* "gray" is the other spelling of the same map, not a map of its own:
   sw_colormap_name lists each map once. */
static const colormap *colormap_find(const char *name)
{
    size_t i;
    if (name == NULL)
        return NULL;
    if (strcmp(name, "gray") == 0)
        return &maps[0];
    for (i = 0; i < NMAPS; i++)
        if (strcmp(name, maps[i].name) == 0)
            return &maps[i];
    return NULL;
}

static void colormap_at(const colormap *m, double t, double rgb[3])
{
    double x, f;
    size_t i;
    int k;

    if (!(t > 0)) /* NaN too */
        t = 0;
    if (t > 1)
        t = 1;
    if (m->table == NULL) {
        rgb[0] = rgb[1] = rgb[2] = t;
        return;
    }
    x = t * (COLORMAP_ENTRIES - 1);
    i = (size_t)x;
    if (i >= COLORMAP_ENTRIES - 1)
        i = COLORMAP_ENTRIES - 2;
    f = x - (double)i;
    for (k = 0; k < 3; k++)
        rgb[k] = m->table[i][k] + f * (m->table[i + 1][k] - m->table[i][k]);
}

size_t sw_colormap_count(void)
{
    return NMAPS;
}

const char *sw_colormap_name(size_t i)
{
    return i < NMAPS ? maps[i].name : NULL;
}

int sw_colormap_eval(const char *name, double t, double rgb[3])
{
    const colormap *m = colormap_find(name);
    if (m == NULL || rgb == NULL)
        return 0;
    colormap_at(m, t, rgb);
    return 1;
}

/* The names for a message: "grey, viridis, ...". */
static void colormap_names(char *buf, size_t size)
{
    size_t i, n = 0;
    buf[0] = '\0';
    for (i = 0; i < NMAPS && n < size; i++) {
        int w = snprintf(buf + n, size - n, "%s%s", i ? ", " : "", maps[i].name);
        if (w < 0)
            break;
        n += (size_t)w;
    }
}

sw_status sw_transfer_colormap(sw_transfer *tf, const char *name, double lo, double hi)
{
    const colormap *m;
    const size_t n = COLORMAP_ENTRIES;
    tf_point *p;
    char names[160];
    size_t i;
    int k;

    if (tf == NULL)
        return SW_ERR_INVALID;
    m = colormap_find(name);
    if (m == NULL) {
        colormap_names(names, sizeof(names));
        return ctx_fail(tf->ctx, SW_ERR_INVALID, "colour map '%.40s' is unknown (known: %s)",
                        name != NULL ? name : "(null)", names);
    }
    if (!isfinite(lo) || !isfinite(hi) || !(lo < hi))
        return ctx_fail(tf->ctx, SW_ERR_INVALID,
                        "colour map %s over %g..%g: needs finite values, the first "
                        "below the second",
                        m->name, lo, hi);
    p = ctx_alloc_array(tf->ctx, n, sizeof(*p));
    if (p == NULL)
        return ctx_fail_nomem(tf->ctx, "a colour map's points", n * sizeof(*p));
    for (i = 0; i < n; i++) {
        const double t = (double)i / (double)(n - 1);
        double rgb[3];
        colormap_at(m, t, rgb);
        /* the last point exactly at hi, whatever the rounding of lo + d */
        p[i].x = i == n - 1 ? hi : lo + t * (hi - lo);
        for (k = 0; k < 3; k++)
            p[i].y[k] = colormap_linear(rgb[k]);
    }
    ctx_free(tf->ctx, tf->color.points);
    tf->color.points = p;
    tf->color.count = tf->color.capacity = n;
    return SW_OK;
}

int sw_transfer_opacity_span(const sw_transfer *tf, double *lo, double *hi)
{
    const tf_curve *c;
    size_t i, top = 0, bottom;
    double least;

    if (tf == NULL || tf->opacity.count < 2)
        return 0;
    c = &tf->opacity;
    for (i = 1; i < c->count; i++)
        if (c->points[i].y[0] > c->points[top].y[0])
            top = i;
    least = c->points[0].y[0];
    for (i = 1; i <= top; i++)
        if (c->points[i].y[0] < least)
            least = c->points[i].y[0];
    bottom = 0;
    for (i = 0; i < top; i++)
        if (c->points[i].y[0] == least)
            bottom = i;
    if (!(c->points[bottom].x < c->points[top].x))
        return 0;
    if (lo != NULL)
        *lo = c->points[bottom].x;
    if (hi != NULL)
        *hi = c->points[top].x;
    return 1;
}
