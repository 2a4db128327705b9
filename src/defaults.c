/*
 * defaults.c - what a volume looks like when nobody says: the default
 * transfer function, from the volume's robust statistics, and the
 * default colouring of a label volume.
 *
 * The measure, for a scalar volume:
 *
 *   1. a histogram of DEFAULT_BINS bins over min..max, then one over the
 *      0.1st..99.9th percentiles found in it, so that a few outliers (a
 *      bright artefact at ten times the tissue's value) do not squeeze
 *      the data into a handful of bins;
 *   2. the background: the samples at or below Otsu's threshold of that
 *      histogram (the split that maximises the variance between the two
 *      classes), which separates air, noisy or not, from tissue; when
 *      one value at the bottom holds most samples (a skull-stripped
 *      brain's zeros), Otsu is taken over the rest, so that the spike
 *      does not pull the split into the tissue's darkest part; and at
 *      least the DEFAULT_FACE percentile of the voxels on the volume's six
 *      faces: what lies at the faces is what a viewer looks through, and
 *      a volume cut inside the tissue (no air around it) then shows its
 *      brightest parts instead of a box;
 *   3. the ramp: opacity 0 at the background's threshold rising to
 *      DEFAULT_ALPHA at the DEFAULT_TOP percentile of the samples above
 *      it, colour from dark grey to white, as sw_transfer_ramp.
 *
 * A volume whose samples are all one value is empty (opacity 0); one of
 * few whole-number values, mostly 0, that stay equal from voxel to voxel
 * is a label volume (see looks_like_labels).
 */
#include "context.h"
#include "volume.h"

#include <math.h>
#include <string.h>

#define DEFAULT_BINS 4096
#define DEFAULT_ALPHA 0.5
#define DEFAULT_TOP 95.0
#define DEFAULT_FACE 90.0
/* the percentiles reported (sw_default_info.percentiles) */
static const double reported[SW_DEFAULT_PERCENTILES] = {1, 5, 25, 50, 75, 95, 99};

/* Labels: at most this many distinct values other than 0, ... */
#define LABELS_MAX 4096
/* ... 0 the most common value, on at least this share of the voxels, ... */
#define LABELS_ZERO_SHARE 0.3
/* ... and of the pairs of x-neighbours inside the labels, at least this
   share equal: an image of whole numbers (an 8-bit MRI) changes from
   voxel to voxel, a label map only at its regions' borders. */
#define LABELS_SAME_SHARE 0.8

/* A histogram of the samples over [lo, hi], with the samples below lo and
   above hi counted apart. */
typedef struct histogram {
    double lo, hi;
    uint64_t below, above, total;
    uint64_t counts[DEFAULT_BINS];
} histogram;

/* The samples [0, n) of type t into h; inlined with t a constant in each
   case of histogram_make, so that the loop reads without a call or a
   switch a sample. */
SW_INLINE void histogram_count(histogram *h, const void *samples, size_t n, sw_scalar_type t)
{
    const double lo = h->lo, hi = h->hi, scale = hi > lo ? DEFAULT_BINS / (hi - lo) : 0.0;
    size_t i;
    for (i = 0; i < n; i++) {
        const double x = volume_sample_as(samples, i, t);
        double u;
        size_t b;
        if (x < lo) {
            h->below++;
            continue;
        }
        if (x > hi) {
            h->above++;
            continue;
        }
        u = (x - lo) * scale;
        b = u < DEFAULT_BINS ? (size_t)u : DEFAULT_BINS - 1;
        h->counts[b]++;
    }
}

static void histogram_make(const sw_volume *vol, double lo, double hi, histogram *h)
{
    const size_t n = volume_voxels(vol);
    memset(h, 0, sizeof(*h));
    h->lo = lo;
    h->hi = hi;
    h->total = n;
    switch (vol->desc.type) {
    case SW_UINT8:
        histogram_count(h, vol->samples, n, SW_UINT8);
        break;
    case SW_INT8:
        histogram_count(h, vol->samples, n, SW_INT8);
        break;
    case SW_UINT16:
        histogram_count(h, vol->samples, n, SW_UINT16);
        break;
    case SW_INT16:
        histogram_count(h, vol->samples, n, SW_INT16);
        break;
    case SW_UINT32:
        histogram_count(h, vol->samples, n, SW_UINT32);
        break;
    case SW_INT32:
        histogram_count(h, vol->samples, n, SW_INT32);
        break;
    case SW_FLOAT32:
        histogram_count(h, vol->samples, n, SW_FLOAT32);
        break;
    case SW_FLOAT64:
        histogram_count(h, vol->samples, n, SW_FLOAT64);
        break;
    }
}

static double bin_width(const histogram *h)
{
    return (h->hi - h->lo) / DEFAULT_BINS;
}

/* The value below which a share q (0..1) of the samples counted from bin
   `first` on lie, interpolated within its bin; samples below lo count
   when first is 0. */
static double histogram_quantile(const histogram *h, size_t first, double q)
{
    uint64_t all = h->above, seen;
    double want;
    size_t b;
    for (b = first; b < DEFAULT_BINS; b++)
        all += h->counts[b];
    if (first == 0)
        all += h->below;
    want = q * (double)all;
    seen = first == 0 ? h->below : 0;
    if ((double)seen >= want && seen > 0)
        return h->lo;
    for (b = first; b < DEFAULT_BINS; b++) {
        if ((double)(seen + h->counts[b]) >= want && h->counts[b] > 0) {
            double f = (want - (double)seen) / (double)h->counts[b];
            return h->lo + bin_width(h) * ((double)b + (f > 0 ? f : 0));
        }
        seen += h->counts[b];
    }
    return h->hi;
}

/* Otsu's threshold over bins first.. : the upper edge of the bin that
   ends the lower class. */
static double histogram_otsu(const histogram *h, size_t first)
{
    double sum = 0, total = 0, sum_lo = 0, w_lo = 0, best = -1;
    size_t b, best_b = first;
    for (b = first; b < DEFAULT_BINS; b++) {
        total += (double)h->counts[b];
        sum += (double)h->counts[b] * (double)b;
    }
    for (b = first; b + 1 < DEFAULT_BINS; b++) {
        double w_hi, m_lo, m_hi, between;
        w_lo += (double)h->counts[b];
        sum_lo += (double)h->counts[b] * (double)b;
        w_hi = total - w_lo;
        if (w_lo == 0 || w_hi == 0)
            continue;
        m_lo = sum_lo / w_lo;
        m_hi = (sum - sum_lo) / w_hi;
        between = w_lo * w_hi * (m_lo - m_hi) * (m_lo - m_hi);
        if (between > best) {
            best = between;
            best_b = b;
        }
    }
    return h->lo + bin_width(h) * (double)(best_b + 1);
}

/* Whole-number samples (what the label renderer takes, with ids in
   0..65535). */
static int label_type(sw_scalar_type t)
{
    return t != SW_FLOAT32 && t != SW_FLOAT64;
}

/* The label id of sample i of an integer volume. */
static uint32_t label_at(const sw_volume *vol, size_t i)
{
    switch (vol->desc.type) {
    case SW_UINT8:
        return ((const uint8_t *)vol->samples)[i];
    case SW_UINT16:
        return ((const uint16_t *)vol->samples)[i];
    default:
        return (uint32_t)volume_value(vol, i); /* in 0..65535: checked before */
    }
}

/* The distinct values other than 0 of an integer volume whose values are
   in 0..65535, marked in seen (65536 bytes), and their count. */
static uint32_t distinct_values(const sw_volume *vol, uint8_t *seen, uint64_t *zeros)
{
    size_t n = volume_voxels(vol), i;
    uint32_t count = 0;
    memset(seen, 0, 65536);
    *zeros = 0;
    for (i = 0; i < n; i++) {
        const uint32_t x = label_at(vol, i);
        if (x == 0)
            ++*zeros;
        else if (!seen[x]) {
            seen[x] = 1;
            count++;
        }
    }
    return count;
}

/* See LABELS_*. */
static int looks_like_labels(const sw_volume *vol, uint32_t *labels)
{
    uint8_t *seen;
    size_t n = volume_voxels(vol), nx = vol->desc.dims[0], i;
    uint64_t zeros, pairs = 0, same = 0;
    uint32_t count;

    *labels = 0;
    if (!label_type(vol->desc.type) || vol->max == vol->min || vol->min < 0 || vol->max > 65535)
        return 0;
    seen = ctx_alloc(vol->ctx, 65536);
    if (seen == NULL)
        return 0; /* then the ramp, which needs no memory */
    count = distinct_values(vol, seen, &zeros);
    ctx_free(vol->ctx, seen);
    if (count == 0 || count > LABELS_MAX || (double)zeros < LABELS_ZERO_SHARE * (double)n)
        return 0;
    for (i = 0; i + 1 < n; i++) {
        uint32_t a, b;
        if ((i + 1) % nx == 0)
            continue;
        a = label_at(vol, i);
        b = label_at(vol, i + 1);
        if (a == 0 || b == 0)
            continue;
        pairs++;
        same += a == b;
    }
    *labels = count;
    return pairs > 0 && (double)same >= LABELS_SAME_SHARE * (double)pairs;
}

/* The voxels on the volume's six faces, as a histogram over lo..hi. */
static void face_histogram(const sw_volume *vol, histogram *f, double lo, double hi)
{
    size_t nx = vol->desc.dims[0], ny = vol->desc.dims[1], nz = vol->desc.dims[2], x, y, z;
    const double scale = hi > lo ? DEFAULT_BINS / (hi - lo) : 0.0;
    memset(f, 0, sizeof(*f));
    f->lo = lo;
    f->hi = hi;
    for (z = 0; z < nz; z++)
        for (y = 0; y < ny; y++) {
            int inner = z > 0 && z + 1 < nz && y > 0 && y + 1 < ny;
            size_t step = inner ? (nx > 1 ? nx - 1 : 1) : 1;
            for (x = 0; x < nx; x += step) {
                double v = volume_value(vol, (z * ny + y) * nx + x), t;
                size_t b;
                f->total++;
                if (v < lo) {
                    f->below++;
                    continue;
                }
                if (v > hi) {
                    f->above++;
                    continue;
                }
                t = (v - lo) * scale;
                b = t < DEFAULT_BINS ? (size_t)t : DEFAULT_BINS - 1;
                f->counts[b]++;
            }
        }
}

sw_status sw_default_analyze(const sw_volume *vol, sw_default_info *out)
{
    histogram *h, *h2;
    double a, b, t, face;
    size_t first = 0, i;
    uint32_t labels;

    if (vol == NULL || out == NULL)
        return SW_ERR_INVALID;
    memset(out, 0, sizeof(*out));
    out->nonfinite = vol->nonfinite;
    out->alpha = DEFAULT_ALPHA;
    if (vol->max == vol->min) {
        out->kind = SW_DEFAULT_EMPTY;
        out->lo = out->hi = out->background = vol->min;
        out->background_share = 1.0;
        for (i = 0; i < SW_DEFAULT_PERCENTILES; i++)
            out->percentiles[i] = vol->min;
        return SW_OK;
    }
    h = ctx_alloc_array(vol->ctx, 2, sizeof(*h));
    if (h == NULL)
        return ctx_fail_nomem(vol->ctx, "histograms", 2 * sizeof(*h));
    h2 = h + 1;
    histogram_make(vol, vol->min, vol->max, h);
    a = histogram_quantile(h, 0, 0.001);
    b = histogram_quantile(h, 0, 0.999);
    /* whole bins around them, so that the spike at a value stays whole */
    a = a - bin_width(h) > vol->min ? a - bin_width(h) : vol->min;
    b = b + bin_width(h) < vol->max ? b + bin_width(h) : vol->max;
    if (b > a)
        histogram_make(vol, a, b, h);
    /* a spike at the bottom: Otsu over the rest */
    if (2 * (h->below + h->counts[0]) > h->total)
        first = 1;
    t = histogram_otsu(h, first);
    /* what the faces hold is what must be seen through */
    face_histogram(vol, h2, h->lo, h->hi);
    face = histogram_quantile(h2, 0, DEFAULT_FACE / 100.0);
    if (face > t)
        t = face;
    out->background = t;
    {
        /* the share at or below t, and the bin t ends */
        size_t tb = (size_t)((t - h->lo) / bin_width(h) + 0.5);
        uint64_t under = h->below;
        for (i = 0; i < tb && i < DEFAULT_BINS; i++)
            under += h->counts[i];
        out->background_share = (double)under / (double)h->total;
        if (tb >= DEFAULT_BINS)
            tb = DEFAULT_BINS - 1;
        for (i = 0; i < SW_DEFAULT_PERCENTILES; i++)
            out->percentiles[i] = histogram_quantile(h, tb, reported[i] / 100.0);
        out->lo = t;
        out->hi = histogram_quantile(h, tb, DEFAULT_TOP / 100.0);
    }
    ctx_free(vol->ctx, h);
    if (!(out->hi > out->lo))
        out->hi = vol->max;
    out->kind = looks_like_labels(vol, &labels) ? SW_DEFAULT_LABELS : SW_DEFAULT_RAMP;
    out->labels = labels;
    return SW_OK;
}

sw_status sw_transfer_default(sw_transfer *tf, const sw_volume *vol, sw_default_info *why)
{
    sw_default_info info;
    sw_status st;

    if (tf == NULL || vol == NULL)
        return SW_ERR_INVALID;
    st = sw_default_analyze(vol, &info);
    if (st != SW_OK)
        return st;
    /* empty: no opacity points, so opacity 0 everywhere */
    if (info.kind != SW_DEFAULT_EMPTY)
        st = sw_transfer_ramp(tf, info.lo, info.hi, info.alpha);
    if (st == SW_OK && why != NULL)
        *why = info;
    return st;
}
