/*
 * bench_stats.c - the numbers bench reports from its raw measurements:
 * order statistics of frame times, and how far two pictures differ and
 * how much of one is lit.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "tool_util.h"

static double quantile(const double *sorted, unsigned n, double q)
{
    double pos = q * (n - 1);
    unsigned i = (unsigned)pos;
    if (i + 1 >= n)
        return sorted[n - 1];
    return sorted[i] + (pos - i) * (sorted[i + 1] - sorted[i]);
}

spread stats_spread(const double *v, unsigned n)
{
    double s[MAX_VIEWS];
    spread r;
    memcpy(s, v, n * sizeof(double));
    qsort(s, n, sizeof(double), cmp_double);
    r.min = s[0];
    r.max = s[n - 1];
    r.median = quantile(s, n, 0.5);
    r.p10 = quantile(s, n, 0.1);
    r.p90 = quantile(s, n, 0.9);
    return r;
}

double stats_median(const double *v, unsigned n)
{
    return stats_spread(v, n).median;
}

/* PSNR of two RGBA images over their RGB channels; 99 dB when equal. */
double stats_psnr_rgb(const uint8_t *a, const uint8_t *b, size_t pixels)
{
    double se = 0.0;
    size_t i;
    int c;
    for (i = 0; i < pixels; i++)
        for (c = 0; c < 3; c++) {
            double d = (double)a[4 * i + c] - b[4 * i + c];
            se += d * d;
        }
    if (se == 0.0)
        return 99.0;
    return 10.0 * log10(255.0 * 255.0 / (se / (3.0 * pixels)));
}

/* Fraction of pixels with any colour. */
double stats_coverage(const uint8_t *rgba, size_t pixels)
{
    size_t i, lit = 0;
    for (i = 0; i < pixels; i++)
        lit += (rgba[4 * i] | rgba[4 * i + 1] | rgba[4 * i + 2]) != 0;
    return (double)lit / pixels;
}
