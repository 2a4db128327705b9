/*
 * vessels.c - the vessel phantom (vessels.h): segments of a binary tree,
 * each voxel the larger of its noise and the brightest tube near it.
 */
#include "vessels.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define VESSEL_LEVELS 5 /* the trunk and four forks: 31 segments */
#define VESSEL_SEGMENTS ((1u << VESSEL_LEVELS) - 1)

typedef struct segment {
    double a[3], b[3], radius;
} segment;

/* v turned by angle (radians) about coordinate axis `axis`. */
static void turn(double v[3], unsigned axis, double angle)
{
    const unsigned p = (axis + 1) % 3, q = (axis + 2) % 3;
    const double c = cos(angle), s = sin(angle), x = v[p], y = v[q];
    v[p] = c * x - s * y;
    v[q] = s * x + c * y;
}

static unsigned grow(segment *out, unsigned at, const double from[3], const double dir[3],
                     double length, double radius, unsigned level)
{
    segment *s = &out[at++];
    unsigned side, k;
    for (k = 0; k < 3; k++) {
        s->a[k] = from[k];
        s->b[k] = from[k] + length * dir[k];
    }
    s->radius = radius;
    if (level + 1 == VESSEL_LEVELS)
        return at;
    for (side = 0; side < 2; side++) {
        double d[3];
        memcpy(d, dir, sizeof(d));
        /* forks alternate between the x and z axes, so the tree fills
           the volume instead of a plane */
        turn(d, level % 2 ? 0u : 2u, side ? 0.3054 : -0.3054);
        turn(d, 1, 0.6 * (level + 1));
        at = grow(out, at, s->b, d, 0.75 * length, 0.7 * radius, level + 1);
    }
    return at;
}

static double distance_to(const segment *s, const double p[3])
{
    double ab[3], ap[3], t = 0.0, len2 = 0.0, d2 = 0.0;
    unsigned k;
    for (k = 0; k < 3; k++) {
        ab[k] = s->b[k] - s->a[k];
        ap[k] = p[k] - s->a[k];
        t += ab[k] * ap[k];
        len2 += ab[k] * ab[k];
    }
    t = len2 > 0.0 ? t / len2 : 0.0;
    t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
    for (k = 0; k < 3; k++) {
        const double e = ap[k] - t * ab[k];
        d2 += e * e;
    }
    return sqrt(d2);
}

uint8_t *vessels_samples(uint32_t n)
{
    segment seg[VESSEL_SEGMENTS];
    const double from[3] = {0.5 * n, 0.08 * n, 0.5 * n}, up[3] = {0.0, 1.0, 0.0};
    uint8_t *v = malloc((size_t)n * n * n);
    uint32_t state = 12345u, x, y, z;
    size_t i = 0;
    if (v == NULL)
        return NULL;
    grow(seg, 0, from, up, 0.3 * n, n / 40.0, 0);
    for (z = 0; z < n; z++)
        for (y = 0; y < n; y++)
            for (x = 0; x < n; x++, i++) {
                const double p[3] = {x, y, z};
                double best = 0.0;
                unsigned s;
                /* a 32-bit linear congruential generator (Numerical
                   Recipes' constants): the same noise on every platform */
                state = state * 1664525u + 1013904223u;
                for (s = 0; s < VESSEL_SEGMENTS; s++) {
                    const double d = distance_to(&seg[s], p) / seg[s].radius;
                    if (d < 4.0) {
                        const double t = VESSEL_PEAK * exp(-d * d);
                        if (t > best)
                            best = t;
                    }
                }
                {
                    const double noise = (double)(state >> 8) / (1u << 24) * VESSEL_NOISE;
                    const double val = best > noise ? best : noise;
                    v[i] = (uint8_t)(val + 0.5);
                }
            }
    return v;
}

sw_volume *vessels_volume(sw_context *ctx, uint32_t n)
{
    sw_volume_desc d;
    sw_volume *vol = NULL;
    uint8_t *s = vessels_samples(n);
    if (s == NULL)
        return NULL;
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = d.dims[2] = n;
    if (sw_volume_create(ctx, &d, s, &vol) != SW_OK)
        vol = NULL;
    free(s);
    return vol;
}
