/*
 * quality_analytic.c - the ball and the slab whose pictures are known
 * exactly. Each has value 200 inside and an edge that falls from 1 to 0 as
 * a raised cosine over w voxels; with opacity O at 200 the continuous
 * object has extinction -ln(1 - O s(p)) per voxel length, s the edge
 * profile, so a pixel's exact alpha is 1 - exp(-integral of that along its
 * ray), integrated here by Gauss-Legendre between the points where s
 * changes form (exact to rounding), and exactly where s is constant.
 */
#include <math.h>
#include <stdlib.h>

#include "quality.h"
#include "tool_util.h"

/* The edge profile at distance u from the middle of the edge (u < 0
   inside): 1, then 0.5 (1 - sin(pi u / w)) for |u| < w/2, then 0. */
static double edge_profile(double u, double w)
{
    if (u <= -0.5 * w)
        return 1.0;
    if (u >= 0.5 * w)
        return 0.0;
    return 0.5 * (1.0 - sin(PI * u / w));
}

/* s(p), p in voxels about the centre; *flat is set when s is the same
   all around p (1 or 0), so that a piece of a ray needs no quadrature. */
static double analytic_s(const analytic *an, const double p[3], int *flat)
{
    double s = 1.0;
    int a, edgy = 0;
    if (an->kind == SHAPE_BALL) {
        double u = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - an->radius;
        s = edge_profile(u, an->edge);
        edgy = fabs(u) < 0.5 * an->edge;
    } else {
        for (a = 0; a < 3; a++) {
            double u = fabs(p[a]) - an->half[a];
            s *= edge_profile(u, an->edge);
            edgy |= fabs(u) < 0.5 * an->edge;
        }
        if (s == 0.0)
            edgy = 0;
    }
    *flat = !edgy;
    return s;
}

/* The parameters t along o + t d (|d| = 1) where s changes form, sorted;
   the first and last bound the object. Returns how many (0: missed). */
#define MAX_BREAKS 16
static int analytic_breaks(const analytic *an, const double o[3], const double d[3],
                           double t[MAX_BREAKS])
{
    int n = 0, a, i, j;
    double lo = -1e300, hi = 1e300;
    if (an->kind == SHAPE_BALL) {
        double od = o[0] * d[0] + o[1] * d[1] + o[2] * d[2];
        double b2 = o[0] * o[0] + o[1] * o[1] + o[2] * o[2] - od * od;
        double rr[2] = {an->radius + 0.5 * an->edge, an->radius - 0.5 * an->edge};
        for (i = 0; i < 2; i++)
            if (rr[i] > 0 && rr[i] * rr[i] > b2) {
                double q = sqrt(rr[i] * rr[i] - b2);
                t[n++] = -od - q;
                t[n++] = -od + q;
            }
    } else {
        for (a = 0; a < 3; a++) {
            double outer = an->half[a] + 0.5 * an->edge, inner = an->half[a] - 0.5 * an->edge;
            if (fabs(d[a]) < 1e-12) {
                if (fabs(o[a]) >= outer)
                    return 0;
                continue;
            }
            {
                double t0 = (-outer - o[a]) / d[a], t1 = (outer - o[a]) / d[a];
                if (t0 > t1) {
                    double s = t0;
                    t0 = t1;
                    t1 = s;
                }
                lo = fmax(lo, t0);
                hi = fmin(hi, t1);
                t[n++] = t0;
                t[n++] = t1;
                t[n++] = (-inner - o[a]) / d[a];
                t[n++] = (inner - o[a]) / d[a];
            }
        }
        if (!(lo < hi))
            return 0;
        /* keep what lies inside [lo, hi] */
        for (i = j = 0; i < n; i++)
            if (t[i] >= lo && t[i] <= hi)
                t[j++] = t[i];
        n = j;
    }
    /* insertion sort: at most 12 */
    for (i = 1; i < n; i++)
        for (j = i; j > 0 && t[j - 1] > t[j]; j--) {
            double s = t[j];
            t[j] = t[j - 1];
            t[j - 1] = s;
        }
    return n;
}

/* The optical depth of one ray: 5-point Gauss-Legendre on pieces of at
   most 1/4 voxel between the breaks; constant pieces exactly. */
static double analytic_depth(const analytic *an, const double o[3], const double d[3])
{
    static const double node[5] = {0.0, -0.5384693101056831, 0.5384693101056831,
                                   -0.9061798459386640, 0.9061798459386640};
    static const double weight[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                     0.2369268850561891, 0.2369268850561891};
    double t[MAX_BREAKS], depth = 0.0;
    int n = analytic_breaks(an, o, d, t), i, k, q;

    for (i = 0; i + 1 < n; i++) {
        double a = t[i], b = t[i + 1], p[3];
        int flat, pieces, c;
        double s;
        if (!(b > a))
            continue;
        for (c = 0; c < 3; c++)
            p[c] = o[c] + 0.5 * (a + b) * d[c];
        s = analytic_s(an, p, &flat);
        if (flat) {
            depth += (b - a) * -log1p(-an->opacity * s);
            continue;
        }
        pieces = (int)ceil((b - a) / 0.25);
        for (k = 0; k < pieces; k++) {
            double pa = a + (b - a) * k / pieces, pb = a + (b - a) * (k + 1) / pieces;
            double mid = 0.5 * (pa + pb), half = 0.5 * (pb - pa), sum = 0.0;
            for (q = 0; q < 5; q++) {
                double tq = mid + half * node[q];
                for (c = 0; c < 3; c++)
                    p[c] = o[c] + tq * d[c];
                sum += weight[q] * -log1p(-an->opacity * analytic_s(an, p, &flat));
            }
            depth += half * sum;
        }
    }
    return depth;
}

void analytic_image(const analytic *an, const uint32_t dims[3], double az, double el,
                    uint32_t w, uint32_t h, double *lum)
{
    double R[3][3], o[3], d[3];
    uint32_t px, py;
    view_rotation(az, el, R);
    for (py = 0; py < h; py++)
        for (px = 0; px < w; px++) {
            view_pixel_ray(R, dims, w, h, px, py, o, d);
            lum[(size_t)py * w + px] = 255.0 * -expm1(-analytic_depth(an, o, d));
        }
}

uint8_t *analytic_volume(const analytic *an, const uint32_t dims[3])
{
    uint8_t *v = xmalloc((size_t)dims[0] * dims[1] * dims[2]);
    uint32_t x, y, z;
    size_t i = 0;
    for (z = 0; z < dims[2]; z++)
        for (y = 0; y < dims[1]; y++)
            for (x = 0; x < dims[0]; x++) {
                double p[3] = {x - (dims[0] - 1) * 0.5, y - (dims[1] - 1) * 0.5,
                               z - (dims[2] - 1) * 0.5};
                int flat;
                v[i++] = (uint8_t)lround(200.0 * analytic_s(an, p, &flat));
            }
    return v;
}
