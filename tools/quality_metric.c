/*
 * quality_metric.c - how far one luminance image (0..255, a double a
 * pixel) is from another: PSNR, the largest and the mean difference, SSIM,
 * and where an image's weight sits (to check that two renderers draw the
 * same geometry).
 */
#include <math.h>
#include <stdlib.h>

#include "quality.h"
#include "tool_util.h"

void metric_luminance(const uint8_t *rgba, size_t npix, double *out)
{
    size_t i;
    for (i = 0; i < npix; i++)
        out[i] = 0.2126 * rgba[4 * i] + 0.7152 * rgba[4 * i + 1] + 0.0722 * rgba[4 * i + 2];
}

double metric_psnr(const double *a, const double *b, size_t n)
{
    double se = 0.0;
    size_t i;
    for (i = 0; i < n; i++)
        se += (a[i] - b[i]) * (a[i] - b[i]);
    if (se == 0.0)
        return PSNR_CAP;
    return fmin(PSNR_CAP, 10.0 * log10(255.0 * 255.0 / (se / (double)n)));
}

double metric_max_abs_diff(const double *a, const double *b, size_t n)
{
    double m = 0.0;
    size_t i;
    for (i = 0; i < n; i++)
        m = fmax(m, fabs(a[i] - b[i]));
    return m;
}

double metric_mean_abs_diff(const double *a, const double *b, size_t n)
{
    double s = 0.0;
    size_t i;
    for (i = 0; i < n; i++)
        s += fabs(a[i] - b[i]);
    return s / (double)n;
}

/* Where the image's weight sits: centroid (pixels from the top left
   corner) and radius of gyration, for checking that two renderers draw
   the same geometry. */
void metric_moments(const double *lum, uint32_t w, uint32_t h, double out[3])
{
    double m0 = 0, mx = 0, my = 0, mr = 0;
    uint32_t x, y;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            double v = lum[(size_t)y * w + x];
            m0 += v;
            mx += v * (x + 0.5);
            my += v * (y + 0.5);
        }
    if (!(m0 > 0)) {
        out[0] = out[1] = out[2] = NAN;
        return;
    }
    mx /= m0;
    my /= m0;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            double dx = x + 0.5 - mx, dy = y + 0.5 - my;
            mr += lum[(size_t)y * w + x] * (dx * dx + dy * dy);
        }
    out[0] = mx;
    out[1] = my;
    out[2] = sqrt(mr / m0);
}

/*
 * Mean SSIM (Wang, Bovik, Sheikh, Simoncelli 2004) of two luminance images
 * 0..255: 11x11 Gaussian windows of sigma 1.5, C1 = (0.01 * 255)^2,
 * C2 = (0.03 * 255)^2, averaged over the windows that fit inside the image
 * ("valid"); the filter is separable, so it is applied along x then y.
 */
#define SSIM_RADIUS 5
double metric_ssim(const double *a, const double *b, uint32_t w, uint32_t h)
{
    const double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
    double g[2 * SSIM_RADIUS + 1], gsum = 0.0, total = 0.0;
    double *rows[5];
    uint32_t x, y, vw, vh;
    int k, m;

    if (w < 2 * SSIM_RADIUS + 1 || h < 2 * SSIM_RADIUS + 1)
        return NAN;
    for (k = -SSIM_RADIUS; k <= SSIM_RADIUS; k++)
        gsum += g[k + SSIM_RADIUS] = exp(-(k * k) / (2.0 * 1.5 * 1.5));
    for (k = 0; k <= 2 * SSIM_RADIUS; k++)
        g[k] /= gsum;
    vw = w - 2 * SSIM_RADIUS;
    vh = h - 2 * SSIM_RADIUS;
    /* the five moments a, b, a^2, b^2, ab, filtered along x (vw x h) */
    for (m = 0; m < 5; m++)
        rows[m] = xmalloc((size_t)vw * h * sizeof(double));
    for (y = 0; y < h; y++)
        for (x = 0; x < vw; x++) {
            double s[5] = {0, 0, 0, 0, 0};
            for (k = 0; k <= 2 * SSIM_RADIUS; k++) {
                size_t i = (size_t)y * w + x + (size_t)k;
                s[0] += g[k] * a[i];
                s[1] += g[k] * b[i];
                s[2] += g[k] * a[i] * a[i];
                s[3] += g[k] * b[i] * b[i];
                s[4] += g[k] * a[i] * b[i];
            }
            for (m = 0; m < 5; m++)
                rows[m][(size_t)y * vw + x] = s[m];
        }
    for (y = 0; y < vh; y++)
        for (x = 0; x < vw; x++) {
            double mu_a = 0, mu_b = 0, aa = 0, bb = 0, ab = 0, va, vb, cov;
            for (k = 0; k <= 2 * SSIM_RADIUS; k++) {
                size_t i = (size_t)(y + (uint32_t)k) * vw + x;
                mu_a += g[k] * rows[0][i];
                mu_b += g[k] * rows[1][i];
                aa += g[k] * rows[2][i];
                bb += g[k] * rows[3][i];
                ab += g[k] * rows[4][i];
            }
            va = aa - mu_a * mu_a;
            vb = bb - mu_b * mu_b;
            cov = ab - mu_a * mu_b;
            total += ((2 * mu_a * mu_b + c1) * (2 * cov + c2)) /
                     ((mu_a * mu_a + mu_b * mu_b + c1) * (va + vb + c2));
        }
    for (m = 0; m < 5; m++)
        free(rows[m]);
    return total / ((double)vw * vh);
}
