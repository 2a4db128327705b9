/*
 * demo.c - a procedural test volume that shows what the renderer does:
 * translucency (a thin shell), opaque shaded surfaces (a knotted tube) and
 * colour (a small dense core), with openings in the shell to see inside.
 *
 * The volume is an n^3 uint8 grid over the cube [-1,1]^3:
 *
 *     0    background
 *     100  a spherical shell, radius 0.85, with four round openings
 *     200  a trefoil-knot tube around the centre
 *     255  a small sphere at the centre, inside the knot's loop
 *
 * Each object is described by a signed distance d (negative inside) and
 * its value ramps linearly from 0 to full over 1.5 voxels across d = 0.
 * The ramp is what a scanner's point spread gives a real surface; it makes
 * the gradient a good normal and keeps the silhouettes free of staircases.
 * Everything is computed in double from the voxel index alone, so the
 * volume is the same on every run.
 */
#include "volume.h"

#include <math.h>
#include <string.h>

#define DEMO_SHELL 100.0
#define DEMO_KNOT 200.0
#define DEMO_CORE 255.0

#define SHELL_RADIUS 0.85
#define SHELL_THICKNESS 0.07
#define CORE_RADIUS 0.10
#define KNOT_SCALE 0.22 /* the trefoil below spans 3 * 0.22 in x and y    */
#define KNOT_DEPTH                                                                             \
    1.5 /* z amplitude before scaling; keeps the crossings                                     \
           1.47 * 0.22 apart, over twice the tube radius  */
#define KNOT_RADIUS 0.08
#define KNOT_SEGMENTS 400
#define RAMP_VOXELS 1.5
#define DEMO_TWO_PI 6.283185307179586

/* Openings: a cylinder of the given radius along each direction, cut on
   the side of the centre the direction points to. */
static const double demo_holes[][4] = {
    {0.0, 0.0, -1.0, 0.34},    /* front: towards the viewer at azimuth 0 */
    {1.0, -0.15, 0.2, 0.28},   /* right                                  */
    {-0.45, -0.85, 0.25, 0.3}, /* upper left (y runs down)               */
    {-0.3, 0.6, 0.75, 0.26},   /* lower back                             */
};
#define DEMO_HOLES (sizeof(demo_holes) / sizeof(demo_holes[0]))

static double ramp(double d, double width, double peak)
{
    double t = 0.5 - d / width;
    if (t <= 0)
        return 0;
    if (t >= 1)
        return peak;
    return peak * t;
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* The shell and the core, which have closed-form distances. */
static double demo_shell_core(const double p[3], double width, const double holes[][4])
{
    double r = sqrt(dot3(p, p));
    double d = fabs(r - SHELL_RADIUS) - SHELL_THICKNESS / 2;
    double v;
    size_t k;

    if (d < width) {
        for (k = 0; k < DEMO_HOLES; k++) {
            double along = dot3(p, holes[k]), q[3], cut;
            if (along <= 0)
                continue;
            q[0] = p[0] - along * holes[k][0];
            q[1] = p[1] - along * holes[k][1];
            q[2] = p[2] - along * holes[k][2];
            cut = holes[k][3] - sqrt(dot3(q, q));
            if (cut > d)
                d = cut;
        }
    }
    v = ramp(d, width, DEMO_SHELL);
    if (r < CORE_RADIUS + width)
        v = fmax(v, ramp(r - CORE_RADIUS, width, DEMO_CORE));
    return v;
}

static void knot_point(double t, double out[3])
{
    out[0] = KNOT_SCALE * (sin(t) + 2 * sin(2 * t));
    out[1] = KNOT_SCALE * (cos(t) - 2 * cos(2 * t));
    out[2] = KNOT_SCALE * -KNOT_DEPTH * sin(3 * t);
}

static long clamp_index(double x, uint32_t n)
{
    if (x < 0)
        return 0;
    if (x > n - 1)
        return (long)n - 1;
    return (long)x;
}

/* The knot has no closed-form distance: draw it as a polyline of short
   segments, each touching only the voxels of its own bounding box, and
   keep the largest value (the tube is far from the shell and the core,
   so the maximum is the union). */
static void demo_knot(uint8_t *vox, uint32_t n, double width)
{
    const double h = 2.0 / n, reach = KNOT_RADIUS + width;
    double a[3], b[3], ab[3], len2;
    long lo[3], hi[3], x, y, z;
    int s, k;

    knot_point(0, a);
    for (s = 1; s <= KNOT_SEGMENTS; s++) {
        knot_point(DEMO_TWO_PI * s / KNOT_SEGMENTS, b);
        for (k = 0; k < 3; k++) {
            ab[k] = b[k] - a[k];
            /* voxel i has its centre at (i + 0.5) h - 1 */
            lo[k] = clamp_index((fmin(a[k], b[k]) - reach + 1) / h - 0.5, n);
            hi[k] = clamp_index((fmax(a[k], b[k]) + reach + 1) / h + 0.5, n);
        }
        len2 = dot3(ab, ab);
        for (z = lo[2]; z <= hi[2]; z++)
            for (y = lo[1]; y <= hi[1]; y++)
                for (x = lo[0]; x <= hi[0]; x++) {
                    double p[3] = {(x + 0.5) * h - 1, (y + 0.5) * h - 1, (z + 0.5) * h - 1};
                    double ap[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
                    double t = len2 > 0 ? dot3(ap, ab) / len2 : 0, v;
                    size_t i = ((size_t)z * n + (size_t)y) * n + (size_t)x;
                    uint8_t q;
                    t = t < 0 ? 0 : t > 1 ? 1 : t;
                    for (k = 0; k < 3; k++)
                        ap[k] -= t * ab[k];
                    v = ramp(sqrt(dot3(ap, ap)) - KNOT_RADIUS, width, DEMO_KNOT);
                    q = (uint8_t)lround(v);
                    if (q > vox[i])
                        vox[i] = q;
                }
        memcpy(a, b, sizeof(a));
    }
}

sw_status sw_volume_create_demo(sw_context *ctx, uint32_t n, sw_volume **out)
{
    double holes[DEMO_HOLES][4], width, h;
    size_t voxels, bytes, i, k;
    sw_volume_desc desc;
    sw_volume *v;
    uint8_t *vox, lo = 255, hi = 0;
    uint32_t x, y, z;
    sw_status st;

    if (ctx == NULL)
        return SW_ERR_INVALID;
    if (out == NULL)
        return ctx_fail(ctx, SW_ERR_INVALID, "sw_volume_create_demo: NULL out");
    if (n < 16 || n > 512)
        return ctx_fail(ctx, SW_ERR_INVALID, "demo volume: size %u is outside 16..512",
                        (unsigned)n);
    sw_volume_desc_init(&desc);
    desc.dims[0] = desc.dims[1] = desc.dims[2] = n;
    st = volume_check_desc(ctx, &desc, "demo volume", &voxels, &bytes);
    if (st != SW_OK)
        return st;
    v = ctx_alloc(ctx, sizeof(*v));
    if (v == NULL)
        return ctx_fail_nomem(ctx, "a volume", sizeof(*v));
    vox = ctx_alloc(ctx, bytes);
    if (vox == NULL) {
        ctx_free(ctx, v);
        return ctx_fail_nomem(ctx, "demo volume samples", bytes);
    }

    for (k = 0; k < DEMO_HOLES; k++) {
        double len = sqrt(dot3(demo_holes[k], demo_holes[k]));
        holes[k][0] = demo_holes[k][0] / len;
        holes[k][1] = demo_holes[k][1] / len;
        holes[k][2] = demo_holes[k][2] / len;
        holes[k][3] = demo_holes[k][3];
    }
    h = 2.0 / n;
    width = RAMP_VOXELS * h;
    i = 0;
    for (z = 0; z < n; z++)
        for (y = 0; y < n; y++)
            for (x = 0; x < n; x++, i++) {
                double p[3] = {(x + 0.5) * h - 1, (y + 0.5) * h - 1, (z + 0.5) * h - 1};
                vox[i] = (uint8_t)lround(demo_shell_core(p, width, (const double(*)[4])holes));
            }
    demo_knot(vox, n, width);
    for (i = 0; i < voxels; i++) {
        if (vox[i] < lo)
            lo = vox[i];
        if (vox[i] > hi)
            hi = vox[i];
    }

    v->ctx = ctx;
    v->desc = desc;
    v->samples = vox;
    v->min = lo;
    v->max = hi;
    *out = v;
    return SW_OK;
}
