/*
 * tf_color.c - colour spaces for ParaView's colour maps: sRGB, CIE
 * L*a*b*, Moreland's Msh and HSV, and interpolation in each.
 *
 * ParaView's RGB numbers are display values (sRGB-encoded). Lab goes
 * through linear light and CIE XYZ with the sRGB primaries and the D65
 * white (X, Y, Z) = (0.9505, 1, 1.089), the white VTK uses:
 *
 *     L* = 116 f(Y) - 16,  a* = 500 (f(X/Xw) - f(Y)),  b* = 200 (f(Y) - f(Z/Zw))
 *     f(t) = t^(1/3) above (6/29)^3, else t / (3 (6/29)^2) + 4/29
 *
 * Msh (Moreland, "Diverging Color Maps for Scientific Visualization",
 * 2009) is Lab in spherical form: M = |Lab|, s = acos(L* / M), h =
 * atan2(b*, a*). His diverging interpolation runs linearly in Msh, with
 * two rules: between two saturated colours whose hues differ by more than
 * 60 degrees it passes through an unsaturated white of M = max(M1, M2,
 * 88) halfway; and an unsaturated end takes a hue spun from the saturated
 * end's, so that the path keeps bending the same way.
 */
#include "tf_color.h"

#include <math.h>

#define TF_PI 3.14159265358979323846

static const double white_x = 0.9505, white_z = 1.089;

double tf_color_decode(double e)
{
    return e <= 0.04045 ? e / 12.92 : pow((e + 0.055) / 1.055, 2.4);
}

double tf_color_encode(double c)
{
    return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

static double lab_f(double t)
{
    const double d = 6.0 / 29.0;
    return t > d * d * d ? cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
}

static double lab_finv(double f)
{
    const double d = 6.0 / 29.0;
    return f > d ? f * f * f : 3 * d * d * (f - 4.0 / 29.0);
}

void tf_color_rgb_to_lab(const double rgb[3], double lab[3])
{
    const double r = tf_color_decode(rgb[0]), g = tf_color_decode(rgb[1]),
                 b = tf_color_decode(rgb[2]);
    const double x = 0.4124 * r + 0.3576 * g + 0.1805 * b;
    const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    const double z = 0.0193 * r + 0.1192 * g + 0.9505 * b;
    const double fx = lab_f(x / white_x), fy = lab_f(y), fz = lab_f(z / white_z);
    lab[0] = 116 * fy - 16;
    lab[1] = 500 * (fx - fy);
    lab[2] = 200 * (fy - fz);
}

void tf_color_lab_to_rgb(const double lab[3], double rgb[3])
{
    const double fy = (lab[0] + 16) / 116, fx = fy + lab[1] / 500, fz = fy - lab[2] / 200;
    const double x = white_x * lab_finv(fx), y = lab_finv(fy), z = white_z * lab_finv(fz);
    double c[3], top;
    int k;
    c[0] = 3.2406 * x - 1.5372 * y - 0.4986 * z;
    c[1] = -0.9689 * x + 1.8758 * y + 0.0415 * z;
    c[2] = 0.0557 * x - 0.2040 * y + 1.0570 * z;
    for (k = 0; k < 3; k++)
        c[k] = c[k] > 0 ? tf_color_encode(c[k]) : 12.92 * c[k];
    /* out of the display's gamut: keep the hue, lose brightness */
    top = fmax(c[0], fmax(c[1], c[2]));
    for (k = 0; k < 3; k++) {
        if (top > 1)
            c[k] /= top;
        rgb[k] = c[k] < 0 ? 0 : c[k];
    }
}

void tf_color_lab_to_msh(const double lab[3], double msh[3])
{
    const double m = sqrt(lab[0] * lab[0] + lab[1] * lab[1] + lab[2] * lab[2]);
    msh[0] = m;
    msh[1] = m > 0 ? acos(fmax(-1.0, fmin(1.0, lab[0] / m))) : 0;
    msh[2] = m > 0 ? atan2(lab[2], lab[1]) : 0;
}

void tf_color_msh_to_lab(const double msh[3], double lab[3])
{
    lab[0] = msh[0] * cos(msh[1]);
    lab[1] = msh[0] * sin(msh[1]) * cos(msh[2]);
    lab[2] = msh[0] * sin(msh[1]) * sin(msh[2]);
}

void tf_color_rgb_to_hsv(const double rgb[3], double hsv[3])
{
    const double r = rgb[0], g = rgb[1], b = rgb[2];
    const double hi = fmax(r, fmax(g, b)), lo = fmin(r, fmin(g, b)), d = hi - lo;
    double h = 0;
    if (d > 0) {
        if (hi == r)
            h = (g - b) / d;
        else if (hi == g)
            h = 2 + (b - r) / d;
        else
            h = 4 + (r - g) / d;
        h /= 6;
        if (h < 0)
            h += 1;
    }
    hsv[0] = h;
    hsv[1] = hi > 0 ? d / hi : 0;
    hsv[2] = hi;
}

void tf_color_hsv_to_rgb(const double hsv[3], double rgb[3])
{
    const double s = hsv[1], v = hsv[2];
    double h = (hsv[0] - floor(hsv[0])) * 6, f, p, q, t;
    int sector = (int)h;
    if (sector > 5)
        sector = 5;
    f = h - sector;
    p = v * (1 - s);
    q = v * (1 - s * f);
    t = v * (1 - s * (1 - f));
    switch (sector) {
    case 0:
        rgb[0] = v, rgb[1] = t, rgb[2] = p;
        break;
    case 1:
        rgb[0] = q, rgb[1] = v, rgb[2] = p;
        break;
    case 2:
        rgb[0] = p, rgb[1] = v, rgb[2] = t;
        break;
    case 3:
        rgb[0] = p, rgb[1] = q, rgb[2] = v;
        break;
    case 4:
        rgb[0] = t, rgb[1] = p, rgb[2] = v;
        break;
    default:
        rgb[0] = v, rgb[1] = p, rgb[2] = q;
        break;
    }
}

/* The angle between two hues, in [0, pi]. */
static double angle_between(double a, double b)
{
    double d = fmod(fabs(a - b), 2 * TF_PI);
    return d > TF_PI ? 2 * TF_PI - d : d;
}

/* The hue an unsaturated colour of magnitude m takes next to a saturated
   one (Moreland's section 4): spun by how far the saturated colour would
   have to travel, in the direction away from purple-red. */
static double spin_hue(const double sat[3], double m)
{
    double spin;
    if (sat[0] >= m - 0.1)
        return sat[2];
    spin = sat[1] * sqrt(m * m - sat[0] * sat[0]) / (sat[0] * sin(sat[1]));
    return sat[2] > -0.3 * TF_PI ? sat[2] + spin : sat[2] - spin;
}

static void mix_diverging(const double a[3], const double b[3], double t, double out[3])
{
    double lab[3], m1[3], m2[3], m[3];
    int k;
    tf_color_rgb_to_lab(a, lab);
    tf_color_lab_to_msh(lab, m1);
    tf_color_rgb_to_lab(b, lab);
    tf_color_lab_to_msh(lab, m2);
    if (m1[1] > 0.05 && m2[1] > 0.05 && angle_between(m1[2], m2[2]) > TF_PI / 3) {
        const double mid = fmax(88.0, fmax(m1[0], m2[0]));
        if (t < 0.5) {
            m2[0] = mid, m2[1] = 0, m2[2] = 0;
            t *= 2;
        } else {
            m1[0] = mid, m1[1] = 0, m1[2] = 0;
            t = 2 * t - 1;
        }
    }
    if (m1[1] < 0.05 && m2[1] > 0.05)
        m1[2] = spin_hue(m2, m1[0]);
    else if (m2[1] < 0.05 && m1[1] > 0.05)
        m2[2] = spin_hue(m1, m2[0]);
    for (k = 0; k < 3; k++)
        m[k] = (1 - t) * m1[k] + t * m2[k];
    tf_color_msh_to_lab(m, lab);
    tf_color_lab_to_rgb(lab, out);
}

void tf_color_mix(tf_color_space space, int hsv_wrap, const double a[3], const double b[3],
                  double t, double out[3])
{
    double p[3], q[3], r[3];
    int k;
    switch (space) {
    case TF_SPACE_HSV:
        tf_color_rgb_to_hsv(a, p);
        tf_color_rgb_to_hsv(b, q);
        if (hsv_wrap && fabs(p[0] - q[0]) > 0.5) {
            /* the short way: across 0, the lower hue lifted by a turn */
            if (p[0] < q[0])
                p[0] += 1;
            else
                q[0] += 1;
        }
        for (k = 0; k < 3; k++)
            r[k] = (1 - t) * p[k] + t * q[k];
        tf_color_hsv_to_rgb(r, out);
        return;
    case TF_SPACE_LAB:
        tf_color_rgb_to_lab(a, p);
        tf_color_rgb_to_lab(b, q);
        for (k = 0; k < 3; k++)
            r[k] = (1 - t) * p[k] + t * q[k];
        tf_color_lab_to_rgb(r, out);
        return;
    case TF_SPACE_DIVERGING:
        mix_diverging(a, b, t, out);
        return;
    case TF_SPACE_RGB:
        break;
    }
    for (k = 0; k < 3; k++)
        out[k] = (1 - t) * a[k] + t * b[k];
}
