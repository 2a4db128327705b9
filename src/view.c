/*
 * view.c - where the camera is (view.h).
 *
 * Eye space has x to the right of the image, y up and z towards the
 * viewer. A named view is the rotation that takes RAS world directions
 * to eye space: its rows are the world directions of eye x, y and z.
 * Looking from anterior, the viewer faces the patient: eye z (towards the
 * viewer) is anterior, y superior, and x = y cross z the patient's left.
 * The angles then turn the camera's picture: eye = Rz(roll) Rx(elevation)
 * Ry(azimuth) V world. A volume with no orientation keeps the camera it
 * always had, the index-space one: V = diag(1, -1, -1) over the index
 * axes, so that it looks along +z with x to the right and y down.
 */
#include "view.h"

#include <math.h>
#include <string.h>

typedef struct named_view {
    const char *name;
    double eye_from_world[3][3]; /* rows: eye x, y, z in RAS */
} named_view;

static const named_view named_views[] = {
    [SW_VIEW_AUTO] = {"auto", {{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}},
    [SW_VIEW_ANTERIOR] = {"anterior", {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}}},
    [SW_VIEW_POSTERIOR] = {"posterior", {{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}},
    [SW_VIEW_LEFT] = {"left", {{0, -1, 0}, {0, 0, 1}, {-1, 0, 0}}},
    [SW_VIEW_RIGHT] = {"right", {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}},
    [SW_VIEW_SUPERIOR] = {"superior", {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
    [SW_VIEW_INFERIOR] = {"inferior", {{-1, 0, 0}, {0, 1, 0}, {0, 0, -1}}},
};
#define NAMED_VIEWS (sizeof(named_views) / sizeof(named_views[0]))

const char *sw_view_name(sw_view_from from)
{
    return (unsigned)from < NAMED_VIEWS ? named_views[from].name : NULL;
}

sw_status sw_view_parse(const char *name, sw_view_from *out)
{
    unsigned i;
    if (name == NULL || out == NULL)
        return SW_ERR_INVALID;
    for (i = 0; i < NAMED_VIEWS; i++)
        if (strcmp(name, named_views[i].name) == 0) {
            *out = (sw_view_from)i;
            return SW_OK;
        }
    return SW_ERR_INVALID;
}

void sw_view_init(sw_view *v)
{
    if (v == NULL)
        return;
    memset(v, 0, sizeof(*v));
    v->zoom = 1.0;
    v->from = SW_VIEW_AUTO;
    v->rotation[0][0] = v->rotation[1][1] = v->rotation[2][2] = 1.0;
}

void view_mat3_mul(const double a[3][3], const double b[3][3], double out[3][3])
{
    double t[3][3];
    int r, c, k;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++) {
            double sum = 0.0;
            int terms = 0;
            for (k = 0; k < 3; k++)
                if (b[k][c] != 0.0) {
                    sum = terms++ ? sum + a[r][k] * b[k][c] : a[r][k] * b[k][c];
                }
            t[r][c] = sum;
        }
    memcpy(out, t, sizeof(t));
}

static void rotation_about(int axis, double degrees, double m[3][3])
{
    double a = degrees * (SW_PI / 180.0), c = cos(a), s = sin(a);
    int i = (axis + 1) % 3, j = (axis + 2) % 3;
    memset(m, 0, 9 * sizeof(double));
    m[axis][axis] = 1.0;
    m[i][i] = c;
    m[i][j] = -s;
    m[j][i] = s;
    m[j][j] = c;
}

void view_eye_from_world(const sw_view *view, int oriented, double out[3][3])
{
    double ry[3][3], rx[3][3], rz[3][3], R[3][3];
    sw_view_from from = view->from;
    if (view->use_rotation) {
        memcpy(out, view->rotation, sizeof(view->rotation));
        return;
    }
    if (from == SW_VIEW_AUTO && oriented)
        from = SW_VIEW_ANTERIOR;
    /* Ry turns x towards -z (azimuth), Rx turns y towards z (elevation). */
    rotation_about(1, view->azimuth, ry);
    rotation_about(0, view->elevation, rx);
    rotation_about(2, view->roll, rz);
    view_mat3_mul(rx, ry, R);
    view_mat3_mul(rz, R, R);
    view_mat3_mul(R, named_views[from].eye_from_world, out);
}

/* A rotation: rows orthonormal to 1e-9 and a determinant of +1. */
static int is_rotation(const double m[3][3])
{
    double det;
    int r, c;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++) {
            const double dot = m[r][0] * m[c][0] + m[r][1] * m[c][1] + m[r][2] * m[c][2];
            if (!(fabs(dot - (r == c ? 1.0 : 0.0)) < 1e-9))
                return 0;
        }
    det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
          m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
          m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    return det > 0.0;
}

sw_status view_check(sw_context *ctx, const sw_view *view)
{
    if (!(view->zoom > 0.0) || !isfinite(view->zoom))
        return ctx_fail(ctx, SW_ERR_INVALID, "view: zoom %g must be positive and finite",
                        view->zoom);
    if (view->use_rotation) {
        if (!is_rotation(view->rotation))
            return ctx_fail(ctx, SW_ERR_INVALID,
                            "view: the rotation is not one (orthonormal rows, determinant 1)");
        return SW_OK;
    }
    if (!isfinite(view->azimuth) || !isfinite(view->elevation) || !isfinite(view->roll))
        return ctx_fail(ctx, SW_ERR_INVALID,
                        "view: angles must be finite and zoom positive (zoom %g)", view->zoom);
    if (sw_view_name(view->from) == NULL)
        return ctx_fail(ctx, SW_ERR_INVALID, "view: unknown named view %d", (int)view->from);
    return SW_OK;
}

sw_status sw_view_rotation(const sw_view *view, int oriented, double eye_from_world[3][3])
{
    sw_view v;
    if (view == NULL || eye_from_world == NULL)
        return SW_ERR_INVALID;
    v = *view;
    if ((v.use_rotation && !is_rotation(v.rotation)) ||
        (!v.use_rotation && (!isfinite(v.azimuth) || !isfinite(v.elevation) ||
                             !isfinite(v.roll) || sw_view_name(v.from) == NULL)))
        return SW_ERR_INVALID;
    view_eye_from_world(&v, oriented, eye_from_world);
    return SW_OK;
}

static int normalize(double v[3])
{
    const double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(n > 0.0) || !isfinite(n))
        return 0;
    v[0] /= n;
    v[1] /= n;
    v[2] /= n;
    return 1;
}

sw_status sw_view_look_at(sw_view *view, const double from[3], const double at[3],
                          const double up[3])
{
    double z[3], x[3], y[3];
    int a;
    if (view == NULL || from == NULL || at == NULL || up == NULL)
        return SW_ERR_INVALID;
    /* eye z points from the volume towards the viewer */
    for (a = 0; a < 3; a++)
        z[a] = from[a] - at[a];
    if (!normalize(z))
        return SW_ERR_INVALID;
    /* x = up cross z, then y = z cross x: up as near the top as it can be */
    x[0] = up[1] * z[2] - up[2] * z[1];
    x[1] = up[2] * z[0] - up[0] * z[2];
    x[2] = up[0] * z[1] - up[1] * z[0];
    if (!normalize(x)) /* up is zero or along the line of sight */
        return SW_ERR_INVALID;
    y[0] = z[1] * x[2] - z[2] * x[1];
    y[1] = z[2] * x[0] - z[0] * x[2];
    y[2] = z[0] * x[1] - z[1] * x[0];
    for (a = 0; a < 3; a++) {
        view->rotation[0][a] = x[a];
        view->rotation[1][a] = y[a];
        view->rotation[2][a] = z[a];
    }
    view->use_rotation = 1;
    return SW_OK;
}
