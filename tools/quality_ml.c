/*
 * quality_ml.c - the Marschner-Lobb test signal: its volume, and its exact
 * picture, against which classification after interpolation is judged
 * fairly (the reference ray caster classifies at the voxels).
 */
#include <math.h>
#include <stdlib.h>

#include "../tests/reference.h"
#include "quality.h"
#include "tool_util.h"

/*
 * The Marschner-Lobb signal (1994), fM = 6, alpha = 0.25:
 *     rho(x, y, z) = (1 - sin(pi z / 2) + alpha (1 + rho_r(sqrt(x^2 + y^2))))
 *                    / (2 (1 + alpha)),   rho_r(r) = cos(2 pi fM cos(pi r / 2)),
 * in [0, 1] over [-1, 1]^3, sampled at n^3 points including the faces,
 * times 255. Its z runs up the screen (against the volume's y, which runs
 * down) and its y away from the viewer at azimuth 0.
 */
uint8_t *ml_volume(uint32_t n, uint32_t dims[3])
{
    const double fm = 6.0, alpha = 0.25;
    uint8_t *v = xmalloc((size_t)n * n * n);
    uint32_t i, j, k;
    size_t idx = 0;
    for (k = 0; k < n; k++)
        for (j = 0; j < n; j++)
            for (i = 0; i < n; i++) {
                double x = -1.0 + 2.0 * i / (n - 1), y = -1.0 + 2.0 * k / (n - 1),
                       z = 1.0 - 2.0 * j / (n - 1);
                double rr = cos(2 * PI * fm * cos(PI * sqrt(x * x + y * y) / 2));
                double rho = (1 - sin(PI * z / 2) + alpha * (1 + rr)) / (2 * (1 + alpha));
                v[idx++] = (uint8_t)lround(255.0 * fmin(1.0, fmax(0.0, rho)));
            }
    dims[0] = dims[1] = dims[2] = n;
    return v;
}

/* rho and its gradient (per unit of x, y, z) at a point of [-1, 1]^3. */
static double ml_rho(const double q[3], double g[3])
{
    const double fm = 6.0, alpha = 0.25, k = 1.0 / (2 * (1 + alpha));
    double r = sqrt(q[0] * q[0] + q[1] * q[1]);
    double inner = 2 * PI * fm * cos(PI * r / 2);
    double drho_dr = k * alpha * sin(inner) * 2 * PI * fm * sin(PI * r / 2) * (PI / 2);
    g[0] = r > 0 ? drho_dr * q[0] / r : 0.0;
    g[1] = r > 0 ? drho_dr * q[1] / r : 0.0;
    g[2] = -k * (PI / 2) * cos(PI * q[2] / 2);
    return k * (1 - sin(PI * q[2] / 2) + alpha * (1 + cos(inner)));
}

/*
 * The exact picture of the Marschner-Lobb volume: rays through the
 * continuous signal (cut at the cube), the transfer function applied to
 * 255 rho at every sample (classification after interpolation, without
 * interpolation), normals from the analytic gradient, the shading and
 * compositing of tests/reference.c (two-sided Blinn-Phong, its cap on a
 * sample's opacity, the exact exponential of each step, no early
 * termination). Writes premultiplied RGBA, 4 doubles a pixel.
 */
void ml_exact(const sw_transfer *tf, const mode_options *o, uint32_t n, double az, double el,
              uint32_t w, uint32_t h, double step, double *rgba)
{
    const uint32_t dims[3] = {n, n, n};
    const double half = (n - 1) * 0.5; /* voxels from the centre to a face */
    const double cap = reference_voxel_opacity_cap(&o->made_for);
    double R[3][3], light[3], hv[3], len;
    uint32_t px, py;
    int a;

    view_rotation(az, el, R);
    len = sqrt(o->frame.lights[0][0] * o->frame.lights[0][0] +
               o->frame.lights[0][1] * o->frame.lights[0][1] +
               o->frame.lights[0][2] * o->frame.lights[0][2]);
    for (a = 0; a < 3; a++)
        light[a] = o->frame.lights[0][a] / len;
    hv[0] = light[0];
    hv[1] = light[1];
    hv[2] = light[2] + 1.0;
    len = sqrt(hv[0] * hv[0] + hv[1] * hv[1] + hv[2] * hv[2]);
    for (a = 0; a < 3; a++)
        hv[a] /= len;
    for (py = 0; py < h; py++)
        for (px = 0; px < w; px++) {
            double org[3], d[3], t0 = -1e300, t1 = 1e300, t, T = 1.0, col = 0.0;
            double *out = rgba + 4 * ((size_t)py * w + px);
            view_pixel_ray(R, dims, w, h, px, py, org, d);
            for (a = 0; a < 3; a++) {
                if (fabs(d[a]) < 1e-15) {
                    if (fabs(org[a]) > half)
                        t0 = 1e300;
                    continue;
                }
                {
                    double ta = (-half - org[a]) / d[a], tb = (half - org[a]) / d[a];
                    if (ta > tb) {
                        double sw = ta;
                        ta = tb;
                        tb = sw;
                    }
                    t0 = fmax(t0, ta);
                    t1 = fmin(t1, tb);
                }
            }
            for (t = t0 + 0.5 * step; t < t1; t += step) {
                /* volume (x, y down, z away) -> signal (x, y away, z up) */
                double q[3], g[3], gi[3], rgba_tf[4], alpha, sigma, tau, shade;
                double nw[3], ne[3], nl;
                q[0] = (org[0] + t * d[0]) / half;
                q[1] = (org[2] + t * d[2]) / half;
                q[2] = -(org[1] + t * d[1]) / half;
                {
                    double rho = ml_rho(q, g);
                    /* gradient in data units per voxel along x, y, z of the volume */
                    gi[0] = 255.0 * g[0] / half;
                    gi[1] = -255.0 * g[2] / half;
                    gi[2] = 255.0 * g[1] / half;
                    sw_transfer_eval(tf, 255.0 * rho, rgba_tf);
                }
                alpha =
                    rgba_tf[3] * sw_transfer_gradient_factor(
                                     tf, sqrt(gi[0] * gi[0] + gi[1] * gi[1] + gi[2] * gi[2]));
                if (!(alpha > o->made_for.min_opacity))
                    continue;
                alpha = fmin(alpha, cap);
                sigma = -log(1.0 - alpha);
                /* the outward normal, as the reference takes it */
                nw[0] = -gi[0];
                nw[1] = gi[1];
                nw[2] = gi[2];
                for (a = 0; a < 3; a++)
                    ne[a] = R[a][0] * nw[0] + R[a][1] * nw[1] + R[a][2] * nw[2];
                len = sqrt(ne[0] * ne[0] + ne[1] * ne[1] + ne[2] * ne[2]);
                if (o->frame.shading && len > 1e-9) {
                    double nd, nh;
                    for (a = 0; a < 3; a++)
                        ne[a] /= ne[2] < 0 ? -len : len;
                    nd = ne[0] * light[0] + ne[1] * light[1] + ne[2] * light[2];
                    nh = ne[0] * hv[0] + ne[1] * hv[1] + ne[2] * hv[2];
                    shade = o->frame.ambient;
                    nl = 0.0;
                    if (nd > 0) {
                        shade += o->frame.diffuse * nd;
                        if (nh > 0)
                            nl = o->frame.specular * pow(nh, o->frame.shininess);
                    }
                    shade = rgba_tf[0] * shade + nl; /* white: one channel does */
                } else {
                    shade = rgba_tf[0] *
                            (o->frame.shading ? o->frame.ambient + o->frame.diffuse : 1.0);
                }
                tau = exp(-sigma * step);
                col += T * (1.0 - tau) * shade;
                T *= tau;
            }
            out[0] = out[1] = out[2] = col;
            out[3] = 1.0 - T;
        }
}
