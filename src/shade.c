/*
 * shade.c - Phong shading through a lookup table indexed by a quantised
 * normal.
 *
 * A normal is stored as 14 bits: its octahedral projection. The unit
 * vector n is divided by |x|+|y|+|z| so it lies on the octahedron; the
 * lower half (z < 0) is folded over the upper one; the resulting square
 * [-1,1]^2 is cut into SHADE_GRID^2 cells. Cells are nearly uniform in
 * solid angle (at most a 2:1 ratio), so 128^2 cells keep the worst angular
 * error near one degree, below what an 8-bit image shows. The per-view
 * table turns each cell into a diffuse factor and a specular term once,
 * so a voxel is shaded by one lookup, one multiply and one add per channel.
 */
#include "shade.h"

#include <math.h>

static double sign_of(double v) { return v < 0.0 ? -1.0 : 1.0; }

uint16_t shade_encode_normal(const double n[3])
{
    double l1 = fabs(n[0]) + fabs(n[1]) + fabs(n[2]);
    double x, y;
    long ix, iy;

    if (!(l1 > 1e-12))
        return SHADE_NO_NORMAL;
    x = n[0] / l1;
    y = n[1] / l1;
    if (n[2] < 0.0) {
        double fx = (1.0 - fabs(y)) * sign_of(x);
        double fy = (1.0 - fabs(x)) * sign_of(y);
        x = fx;
        y = fy;
    }
    ix = lround((x + 1.0) * 0.5 * (SHADE_GRID - 1));
    iy = lround((y + 1.0) * 0.5 * (SHADE_GRID - 1));
    if (ix < 0) ix = 0;
    if (iy < 0) iy = 0;
    if (ix > (long)SHADE_GRID - 1) ix = SHADE_GRID - 1;
    if (iy > (long)SHADE_GRID - 1) iy = SHADE_GRID - 1;
    return (uint16_t)(iy * SHADE_GRID + ix);
}

void shade_decode_normal(uint16_t index, double n[3])
{
    double x, y, z, len;

    if (index >= SHADE_NO_NORMAL) {
        n[0] = n[1] = n[2] = 0.0;
        return;
    }
    x = (double)(index % SHADE_GRID) / (SHADE_GRID - 1) * 2.0 - 1.0;
    y = (double)(index / SHADE_GRID) / (SHADE_GRID - 1) * 2.0 - 1.0;
    z = 1.0 - fabs(x) - fabs(y);
    if (z < 0.0) {
        double ux = (1.0 - fabs(y)) * sign_of(x);
        double uy = (1.0 - fabs(x)) * sign_of(y);
        x = ux;
        y = uy;
    }
    len = sqrt(x * x + y * y + z * z);
    n[0] = x / len;
    n[1] = y / len;
    n[2] = z / len;
}

void shade_build_table(const sw_render_options *opts, const double to_eye[3][3],
                       shade_entry *table)
{
    double light[SW_MAX_LIGHTS][3], half[SW_MAX_LIGHTS][3];
    unsigned nl = opts->nlights, i, l;

    if (!opts->shading) {
        for (i = 0; i < SHADE_ENTRIES; i++) {
            table[i].diffuse = 1.0f;
            table[i].specular = 0.0f;
        }
        return;
    }
    if (nl > SW_MAX_LIGHTS)
        nl = SW_MAX_LIGHTS;
    for (l = 0; l < nl; l++) {
        const double *d = opts->lights[l];
        double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        double hl;
        if (!(len > 0.0))
            len = 1.0;
        light[l][0] = d[0] / len;
        light[l][1] = d[1] / len;
        light[l][2] = d[2] / len;
        /* Blinn's half vector between the light and the viewer (0,0,1). */
        half[l][0] = light[l][0];
        half[l][1] = light[l][1];
        half[l][2] = light[l][2] + 1.0;
        hl = sqrt(half[l][0] * half[l][0] + half[l][1] * half[l][1] +
                  half[l][2] * half[l][2]);
        if (hl > 0.0) {
            half[l][0] /= hl;
            half[l][1] /= hl;
            half[l][2] /= hl;
        }
    }

    for (i = 0; i < SHADE_NO_NORMAL; i++) {
        double n[3], e[3], diffuse = opts->ambient, specular = 0.0;
        shade_decode_normal((uint16_t)i, n);
        for (l = 0; l < 3; l++)
            e[l] = to_eye[l][0] * n[0] + to_eye[l][1] * n[1] + to_eye[l][2] * n[2];
        if (e[2] < 0.0) {
            e[0] = -e[0];
            e[1] = -e[1];
            e[2] = -e[2];
        }
        for (l = 0; l < nl; l++) {
            double nd = e[0] * light[l][0] + e[1] * light[l][1] + e[2] * light[l][2];
            double nh = e[0] * half[l][0] + e[1] * half[l][1] + e[2] * half[l][2];
            if (nd > 0.0)
                diffuse += opts->diffuse * nd;
            if (nh > 0.0 && nd > 0.0)
                specular += opts->specular * pow(nh, opts->shininess);
        }
        table[i].diffuse = (float)diffuse;
        table[i].specular = (float)specular;
    }
    /* A voxel without a gradient (inside a uniform region) has no surface
       to light: it keeps its colour, as if lit head on, without a highlight. */
    table[SHADE_NO_NORMAL].diffuse = (float)(opts->ambient + opts->diffuse);
    table[SHADE_NO_NORMAL].specular = 0.0f;
}
