/*
 * shearwarp_view.c - the views of a run: frame i of a turntable, and the
 * words that record a frame's view in its image.
 *
 * A turn about a screen axis (x, y, z) adds the step to the elevation,
 * azimuth or roll, as it always has. A turn about a patient axis
 * (superior, anterior, left) turns the patient under the camera: the
 * frame's eye-from-world rotation is the start view's times the rotation
 * about that world axis, so the head spins about its own axis whatever
 * the start view looks from.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "shearwarp_cli.h"

/* The world (RAS) direction of a patient axis: superior, anterior, left. */
static void world_axis(char axis, double u[3])
{
    u[0] = axis == 'L' ? -1.0 : 0.0;
    u[1] = axis == 'A' ? 1.0 : 0.0;
    u[2] = axis == 'S' ? 1.0 : 0.0;
}

/* m = m * (the right-handed rotation by degrees about unit axis u). */
static void turn_about(double m[3][3], const double u[3], double degrees)
{
    const double a = degrees * (3.14159265358979323846 / 180.0), c = cos(a), s = sin(a);
    double r[3][3], t[3][3];
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            r[i][j] = (i == j ? c : 0.0) + (1.0 - c) * u[i] * u[j];
    r[0][1] -= s * u[2];
    r[0][2] += s * u[1];
    r[1][0] += s * u[2];
    r[1][2] -= s * u[0];
    r[2][0] -= s * u[1];
    r[2][1] += s * u[0];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            t[i][j] = 0.0;
            for (k = 0; k < 3; k++)
                t[i][j] += m[i][k] * r[k][j];
        }
    memcpy(m, t, sizeof(t));
}

char view_turn_axis(const options *o, int oriented)
{
    if (o->axis != 0)
        return o->axis;
    return oriented ? 'S' : 'y';
}

sw_view view_of_frame(const options *o, int oriented, unsigned i)
{
    sw_view v = o->view;
    const char axis = view_turn_axis(o, oriented);
    const double turn = fmod(i * o->step, 360.0);
    double u[3];
    if (axis == 'x' || axis == 'y' || axis == 'z') {
        double *angle = axis == 'x' ? &v.elevation : axis == 'z' ? &v.roll : &v.azimuth;
        *angle = fmod(*angle + i * o->step, 360.0);
        return v;
    }
    if (sw_view_rotation(&o->view, oriented, v.rotation) != SW_OK)
        return v; /* the angles were checked when parsed: not reached */
    world_axis(axis, u);
    turn_about(v.rotation, u, turn);
    v.use_rotation = 1;
    return v;
}

void view_describe(const options *o, const sw_view *v, int oriented, unsigned i, char *buf,
                   size_t size)
{
    double m[3][3];
    const char axis = view_turn_axis(o, oriented);
    const char *from = sw_view_name(o->view.from);
    int n, r, c;
    if (sw_view_rotation(v, oriented, m) != SW_OK) {
        snprintf(buf, size, "?");
        return;
    }
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++)
            m[r][c] += 0.0; /* no "-0.000000" */
    if (!oriented && o->view.from == SW_VIEW_AUTO)
        from = "index space";
    else if (o->view.from == SW_VIEW_AUTO)
        from = "anterior";
    n = snprintf(buf, size, "%s, azimuth %.6g, elevation %.6g, roll %.6g", from,
                 o->view.azimuth, o->view.elevation, o->view.roll);
    if (n > 0 && (size_t)n < size && (axis == 'S' || axis == 'A' || axis == 'L') &&
        o->frames > 1)
        n += snprintf(buf + n, size - (size_t)n, ", turned %.6g degrees about %s",
                      fmod(i * o->step, 360.0),
                      axis == 'S'   ? "superior"
                      : axis == 'A' ? "anterior"
                                    : "left");
    if (n > 0 && (size_t)n < size)
        snprintf(buf + n, size - (size_t)n,
                 "; eye x, y, z in %s: (%.6f %.6f %.6f) (%.6f %.6f %.6f) (%.6f %.6f %.6f)",
                 oriented ? "world RAS" : "index axes", m[0][0], m[0][1], m[0][2], m[1][0],
                 m[1][1], m[1][2], m[2][0], m[2][1], m[2][2]);
}
