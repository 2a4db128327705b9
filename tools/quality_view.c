/*
 * quality_view.c - the geometry of a view as the exact answers need it:
 * sw_view's rotation and the ray of a pixel, in voxels about the volume's
 * centre; and the tag that names a view in the files.
 */
#include <math.h>
#include <stdio.h>

#include "quality.h"

void view_rotation(double az, double el, double R[3][3])
{
    double a = az * PI / 180, e = el * PI / 180;
    double ca = cos(a), sa = sin(a), ce = cos(e), se = sin(e);
    R[0][0] = ca;
    R[0][1] = 0;
    R[0][2] = sa;
    R[1][0] = se * sa;
    R[1][1] = ce;
    R[1][2] = -se * ca;
    R[2][0] = -ce * sa;
    R[2][1] = se;
    R[2][2] = ce * ca;
}

/*
 * The ray of pixel (px, py) at zoom 1, in voxel units about the volume's
 * centre: eye = ((px + 1/2 - W/2) / s, -(py + 1/2 - H/2) / s, 0), s =
 * min(W, H) / |dims| (the bounding sphere fits the smaller side); object =
 * F R^T eye with F = diag(1, -1, -1); the ray runs along eye -z. Spacing 1.
 */
void view_pixel_ray(const double R[3][3], const uint32_t dims[3], uint32_t w, uint32_t h,
                    uint32_t px, uint32_t py, double o[3], double d[3])
{
    double diag =
        sqrt((double)dims[0] * dims[0] + (double)dims[1] * dims[1] + (double)dims[2] * dims[2]);
    double s = (w < h ? w : h) / diag;
    double ex = (px + 0.5 - w * 0.5) / s, ey = -(py + 0.5 - h * 0.5) / s;
    int a;
    for (a = 0; a < 3; a++) {
        double flip = a == 0 ? 1.0 : -1.0;
        o[a] = flip * (R[0][a] * ex + R[1][a] * ey);
        d[a] = flip * -R[2][a];
    }
}

void view_tag(char *buf, size_t len, double az, double el)
{
    int n;
    if (az == floor(az))
        n = snprintf(buf, len, "az%03d", (int)az);
    else
        n = snprintf(buf, len, "az%06.2f", az);
    if (el != 0.0 && n > 0 && (size_t)n < len)
        snprintf(buf + n, len - (size_t)n, "_el%d", (int)lround(el));
}
