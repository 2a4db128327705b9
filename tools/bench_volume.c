/*
 * bench_volume.c - the volumes bench renders: VolPack's brainsmall.den,
 * and the Colin27 MRI (ch2better.nii.gz from Debian's mricron-data, read
 * here with zlib) resampled trilinearly into cubes, aspect kept, zero
 * padded, windowed to 8 bits, or into the paper's slabs.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "bench.h"
#include "tool_util.h"

void volume_brainsmall(volume *v)
{
    v->data = load_brainsmall(v->dims);
    snprintf(v->name, sizeof(v->name), "brainsmall");
    snprintf(v->about, sizeof(v->about),
             "VolPack's brainsmall.den, MRI head, 128x128x84 uint8");
}

static uint16_t le16(const uint8_t *p)
{
    return (uint16_t)(p[0] | p[1] << 8);
}
static uint32_t le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}
static float lef32(const uint8_t *p)
{
    uint32_t u = le32(p);
    float f;
    memcpy(&f, &u, sizeof(f));
    return f;
}

/*
 * A little-endian NIfTI-1 file, gzipped or not (gzread reads both). Only
 * what this file needs: sizeof_hdr (0) = 348, dim[] (40, int16 x 8),
 * datatype (70: 2 uint8, 4 int16, 512 uint16, 16 float32), vox_offset
 * (108, float), scl_slope (112) and scl_inter (116).
 */
void mri_load(const char *path, mri *m)
{
    uint8_t h[352];
    gzFile g = gzopen(path, "rb");
    unsigned type, bytes, a;
    size_t n, i, off;
    uint8_t *raw;
    float slope, inter;

    if (g == NULL)
        die("cannot open %s (Debian package mricron-data)", path);
    if (gzread(g, h, sizeof(h)) != (int)sizeof(h) || le32(h) != 348)
        die("%s: not a little-endian NIfTI-1 file", path);
    if (le16(h + 40) < 3)
        die("%s: fewer than 3 dimensions", path);
    for (a = 0; a < 3; a++) {
        unsigned d = le16(h + 42 + 2 * a);
        if (d < 2 || d > 4096)
            die("%s: a dimension is out of range", path);
        m->dims[a] = d;
    }
    type = le16(h + 70);
    bytes = type == 2 ? 1 : type == 4 || type == 512 ? 2 : type == 16 ? 4 : 0;
    if (bytes == 0)
        die("%s: data type not supported here", path);
    off = (size_t)lef32(h + 108);
    slope = lef32(h + 112);
    inter = lef32(h + 116);
    if (!(slope != 0.0f) || !isfinite(slope))
        slope = 1.0f, inter = 0.0f;
    if (off < sizeof(h) || gzseek(g, (z_off_t)off, SEEK_SET) < 0)
        die("%s: bad vox_offset", path);
    n = (size_t)m->dims[0] * m->dims[1] * m->dims[2];
    raw = xmalloc(n * bytes);
    for (i = 0; i < n * bytes;) {
        size_t want = n * bytes - i > (1u << 30) ? (1u << 30) : n * bytes - i;
        int got = gzread(g, raw + i, (unsigned)want);
        if (got <= 0)
            die("%s: truncated", path);
        i += (size_t)got;
    }
    gzclose(g);
    m->v = xmalloc(n * sizeof(float));
    m->lo = INFINITY;
    m->hi = -INFINITY;
    for (i = 0; i < n; i++) {
        const uint8_t *p = raw + i * bytes;
        float x = type == 2     ? p[0]
                  : type == 4   ? (float)(int16_t)le16(p)
                  : type == 512 ? le16(p)
                                : lef32(p);
        x = x * slope + inter;
        m->v[i] = x;
        if (x < m->lo)
            m->lo = x;
        if (x > m->hi)
            m->hi = x;
    }
    free(raw);
}

/* Trilinear sample of the MRI at continuous index p; 0 outside. */
static float mri_at(const mri *m, const double p[3])
{
    long i0[3];
    double f[3], s = 0.0;
    int a, c;
    for (a = 0; a < 3; a++) {
        if (p[a] < 0.0 || p[a] > m->dims[a] - 1.0)
            return 0.0f;
        i0[a] = (long)p[a];
        if (i0[a] > (long)m->dims[a] - 2)
            i0[a] = (long)m->dims[a] - 2;
        f[a] = p[a] - i0[a];
    }
    for (c = 0; c < 8; c++) {
        double w = 1.0;
        size_t idx;
        long q[3];
        for (a = 0; a < 3; a++) {
            int bit = c >> a & 1;
            q[a] = i0[a] + bit;
            w *= bit ? f[a] : 1.0 - f[a];
        }
        idx = ((size_t)q[2] * m->dims[1] + (size_t)q[1]) * m->dims[0] + (size_t)q[0];
        s += w * m->v[idx];
    }
    return (float)s;
}

/*
 * Resample into out_dims voxels, all of one physical size f source voxels,
 * centres aligned; output axis a runs along source axis axes[a], reversed
 * where flip[a]; window [lo, hi] -> 0..255.
 */
void mri_resample(const mri *m, const uint32_t out_dims[3], double f, const int axes[3],
                  const int flip[3], uint8_t *out)
{
    uint32_t x, y, z;
    double scale = 255.0 / (m->hi - m->lo);
    for (z = 0; z < out_dims[2]; z++)
        for (y = 0; y < out_dims[1]; y++)
            for (x = 0; x < out_dims[0]; x++) {
                const uint32_t o[3] = {x, y, z};
                double p[3], v;
                int a;
                for (a = 0; a < 3; a++) {
                    double t = (o[a] - (out_dims[a] - 1) * 0.5) * f;
                    int s = axes[a];
                    p[s] = (m->dims[s] - 1) * 0.5 + (flip[a] ? -t : t);
                }
                v = (mri_at(m, p) - m->lo) * scale;
                v = v < 0.0 ? 0.0 : v > 255.0 ? 255.0 : v;
                *out++ = (uint8_t)lround(v);
            }
}

double mri_longest(const mri *m)
{
    uint32_t l = m->dims[0];
    if (m->dims[1] > l)
        l = m->dims[1];
    if (m->dims[2] > l)
        l = m->dims[2];
    return l;
}

void volume_mri_cube(const mri *m, uint32_t n, volume *v)
{
    v->dims[0] = v->dims[1] = v->dims[2] = n;
    v->data = xmalloc((size_t)n * n * n);
    /* NIfTI's axes are left-right, back-front, down-up; turned so that up
       is the image's up (y runs down) and a turn of azimuth walks round
       the head, as with brainsmall. */
    static const int axes[3] = {0, 2, 1}, flip[3] = {0, 1, 0};
    mri_resample(m, v->dims, (mri_longest(m) - 1) / (n - 1), axes, flip, v->data);
    snprintf(v->name, sizeof(v->name), "mri%u", n);
    snprintf(v->about, sizeof(v->about),
             "Colin27 ch2better %ux%ux%u, trilinear into %u^3 (aspect kept, "
             "zero pad, head up), window %g..%g -> 0..255",
             m->dims[0], m->dims[1], m->dims[2], n, m->lo, m->hi);
}
