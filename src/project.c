/*
 * project.c - value projections on the shear-warp pipeline.
 *
 * The slices are walked front to back as the compositors walk them
 * (factor.h): slice k lies under intermediate pixel (u, v) shifted by
 * (oi, oj) = -(trans + shear k), so its sample there is the bilinear blend
 * of voxels (i0, j0), (i0 + 1, j0), (i0, j0 + 1), (i0 + 1, j0 + 1) with
 *
 *     i0 = u + floor(oi),  a = frac(oi),  j0 = v + floor(oj),  b = frac(oj)
 *
 * and constant weights over the slice. A sample counts when it lies in
 * the box of the voxel centres, 0 <= i0 + a <= ni - 1 and likewise j, the
 * chord the reference ray caster integrates over.
 *
 * A chunk of intermediate rows is done slice after slice: the two voxel
 * scanlines under each row are spread from their spans into two rows of
 * codes (zero elsewhere, and made zero again after), and only the pixels
 * whose footprint meets a span are visited. A pixel that meets none has
 * a sample of exactly the floor: it cannot raise a maximum nor add to a
 * sum above the floor, so MIP, the mean and the X-ray never read empty
 * space; the minimum visits every pixel of the slice, since the floor is
 * what it finds there. How many samples each pixel took (the mean's
 * chord, and whether the ray met the volume at all) is counted per slice
 * as an interval, by differences. The iso-surface walks the spans as MIP
 * does, and a pixel whose ray has crossed is done.
 *
 * The cuts (cut.h) narrow the intervals the walk already has, as if the
 * volume had been cut first: the crop box's voxel centres take the place
 * of the volume's box (the slices, the rows and each row's samples
 * [c_lo, c_hi]), so that a sample inside it blends only voxels it keeps;
 * the planes narrow each row's samples to the pixels whose sample points
 * they keep (cut_row). A ray's samples outside the cuts are not there at
 * all: not the floor, but absent, so that MinIP is the smallest and the
 * mean the mean of those inside, over the chord inside (chord). Where
 * the iso-surface's ray enters through a plane already at or above the
 * value, the surface is the plane's cut face, placed where the ray
 * crosses the plane and lit with its normal (iso_cap).
 *
 * The kernel is written once, project_rows, with the mode a constant, and
 * instantiated per mode.
 */
#include "project.h"

#include <math.h>
#include <string.h>

#include "cpu.h"
#include "parallel.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

/* The code a MinIP pixel starts from: above every sample. */
#define MINIP_START 131072.0f

/* Rows a thread takes at a time from the shared counter and walks slice
   by slice: their accumulators (20 bytes a pixel) stay in the caches, and
   a slice's 17 scanlines under them are spread once each, where a row at
   a time spread each scanline twice. */
#define PROJECT_ROW_CHUNK 16u

const char *sw_projection_name(sw_projection p)
{
    switch (p) {
    case SW_PROJECTION_COMPOSITE:
        return "composite";
    case SW_PROJECTION_MIP:
        return "mip";
    case SW_PROJECTION_MINIP:
        return "minip";
    case SW_PROJECTION_MEAN:
        return "mean";
    case SW_PROJECTION_XRAY:
        return "xray";
    case SW_PROJECTION_ISO:
        return "iso";
    }
    return NULL;
}

sw_status sw_projection_parse(const char *name, sw_projection *out)
{
    unsigned p;
    if (name == NULL || out == NULL)
        return SW_ERR_INVALID;
    for (p = SW_PROJECTION_COMPOSITE; p <= SW_PROJECTION_ISO; p++)
        if (strcmp(name, sw_projection_name((sw_projection)p)) == 0) {
            *out = (sw_projection)p;
            return SW_OK;
        }
    return SW_ERR_INVALID;
}

/* One thread's rows of work: two scanlines of codes (one column of zeros
   past the end, for i0 + 1), and the row's accumulators. */
typedef struct project_scratch {
    float *row_a, *row_b, *zero; /* ni + 1 codes each (zero: always)    */
    /* PROJECT_ROW_CHUNK rows of w + 1 each: */
    float *acc;     /* max, min or sum of the codes                      */
    float *arg;     /* the slice order of the max or min (iso: crossing) */
    int32_t *count; /* samples taken, by differences                     */
    int32_t *prev;  /* iso: the slice order of acc's sample              */
    float *shade;   /* iso: the crossing's shade                         */
} project_scratch;

typedef struct project_job {
    parallel_counter next;
    const project_scene *scene;
    inter_image *img;
    project_scratch *scratch; /* one a thread */
} project_job;

/* Spread a scanline's spans into row (zero elsewhere), or back to zero. */
static void spread(const value_axis *x, size_t line, float *row, int clear)
{
    const value_span *sp = x->spans + x->line[line], *end = x->spans + x->line[line + 1];
    const uint16_t *q = x->q + x->first[line];
    if (clear) {
        /* between the spans the row is zero already */
        if (sp < end)
            memset(row + sp->lo, 0, (size_t)(end[-1].hi - sp->lo) * sizeof(float));
        return;
    }
    for (; sp < end; sp++) {
        uint32_t i = sp->lo;
#if defined(__SSE2__)
        /* eight codes widened to floats a step: the spread was a sixth of
           a MIP frame, scalar */
        for (; i + 8 <= sp->hi; i += 8, q += 8) {
            const __m128i c = _mm_loadu_si128((const __m128i *)(const void *)q);
            const __m128i z = _mm_setzero_si128();
            _mm_storeu_ps(row + i, _mm_cvtepi32_ps(_mm_unpacklo_epi16(c, z)));
            _mm_storeu_ps(row + i + 4, _mm_cvtepi32_ps(_mm_unpackhi_epi16(c, z)));
        }
#endif
        for (; i < sp->hi; i++)
            row[i] = *q++;
    }
}

/* Eight pixels a step: two SSE registers on the baseline, one AVX
   register in the x86-64-v3 build; each lane's arithmetic is the scalar
   loop's, in its order, so every build gives the same bits. */
typedef float v8f __attribute__((vector_size(32)));
typedef int32_t v8i __attribute__((vector_size(32)));

/* What the iso-surface's walk needs of a slice and a row beyond the
   samples: where the slice lies (a, b; the gradient's bilinear cell),
   the threshold in codes, and the row's previous samples' slices and
   shades. */
typedef struct iso_slice {
    const project_scene *sc;
    float t;       /* the iso value in codes                          */
    float a, b;    /* the slice's bilinear phases                     */
    int have_b;    /* the second scanline is read (b > 0)             */
    int32_t n;     /* the slice's front-to-back order                 */
    int32_t *prev; /* the row's pixels: the order of acc's sample     */
    float *shade;  /* the row's pixels: the crossing's shade          */
    /* with clipping planes (else NULL): pixel u's sample point is
       (u + at[0], at[1], at[2]) in this slice, (u + before[0], ...) in
       the slice before */
    const cut_frame *cut;
    double at[3], before[3];
} iso_slice;

/* Two-sided Blinn-Phong of the gradient g (codes per voxel along object
   x, y, z), as the classification shades a voxel's normal. */
static float iso_shade(const project_scene *sc, const double g[3])
{
    double n[3], len = 0.0, diffuse, specular = 0.0;
    unsigned a, l;
    if (!sc->shading)
        return 1.0f;
    for (a = 0; a < 3; a++) {
        n[a] = -(sc->grad_to_eye[a][0] * g[0] + sc->grad_to_eye[a][1] * g[1] +
                 sc->grad_to_eye[a][2] * g[2]);
        len += n[a] * n[a];
    }
    if (!(len > 1e-18))
        return (float)(sc->ambient + sc->diffuse);
    len = sqrt(len);
    for (a = 0; a < 3; a++)
        n[a] = n[2] < 0.0 ? -n[a] / len : n[a] / len;
    diffuse = sc->ambient;
    for (l = 0; l < sc->nlights; l++) {
        const double *L = sc->lights[l], *H = sc->halfway[l];
        const double nd = n[0] * L[0] + n[1] * L[1] + n[2] * L[2];
        const double nh = n[0] * H[0] + n[1] * H[1] + n[2] * H[2];
        if (nd > 0.0) {
            diffuse += sc->diffuse * nd;
            if (nh > 0.0)
                specular += sc->specular * pow(nh, sc->shininess);
        }
    }
    /* white, or the colour at the iso value, lit; the highlight white */
    return (float)(diffuse + specular);
}

/* A crossing at pixel u whose ray took no sample in the slice before:
   if a plane removed that sample point inside the box, the ray entered
   through the plane (the last of them it crossed), at the fraction *frac
   of the way from that slice to this one; the plane's normal in index
   units, a gradient of the same frame as the cell's, goes into g. 0: the
   ray entered through the box, or met nothing above the floor before. */
static int iso_cap(const iso_slice *is, uint32_t u, float *frac, double g[3])
{
    const cut_frame *c = is->cut;
    const unsigned ak = is->sc->view->axis, ai = (ak + 1) % 3, aj = (ak + 2) % 3;
    const double b[3] = {u + is->before[0], is->before[1], is->before[2]};
    const double p[3] = {u + is->at[0], is->at[1], is->at[2]};
    double best = -1.0;
    unsigned e, q, which = 0;
    for (e = 0; e < 3; e++)
        if (!(b[e] >= c->lo[e] && b[e] <= c->hi[e] - 1.0))
            return 0;
    for (q = 0; q < c->nplanes; q++) {
        const double *pl = c->plane[q];
        const double fb = pl[0] * b[0] + pl[1] * b[1] + pl[2] * b[2] + pl[3];
        const double fp = pl[0] * p[0] + pl[1] * p[1] + pl[2] * p[2] + pl[3];
        /* removed before, kept now: crossed in between */
        if (fb > 0.0 && fb > fp && fb / (fb - fp) > best) {
            best = fb / (fb - fp);
            which = q;
        }
    }
    if (best < 0.0)
        return 0;
    *frac = (float)(best < 1.0 ? best : 1.0);
    g[ai] = c->plane[which][0];
    g[aj] = c->plane[which][1];
    g[ak] = c->plane[which][2];
    return 1;
}

/* The iso-surface's pixels [u0, u1): the first sample at or above the
   threshold ends the ray, the crossing placed linearly between it and
   the sample before (the floor when the pixel was not visited then); its
   gradient is the bilinear cell's in the slice and, along the ray, the
   two samples' difference. */
static void iso_pixels(const iso_slice *is, const float *ra, const float *rb, const float w[4],
                       int32_t di, uint32_t u0, uint32_t u1, float *acc, float *arg)
{
    const project_scene *sc = is->sc;
    const factor_view *f = sc->view;
    const unsigned ak = f->axis, ai = (ak + 1) % 3, aj = (ak + 2) % 3;
    uint32_t u;
    for (u = u0; u < u1; u++) {
        const int32_t i0 = (int32_t)u + di;
        float smp, before;
        double g[3], gi, gj;
        if (arg[u] != INFINITY)
            continue;
        smp = w[0] * ra[i0] + w[1] * ra[i0 + 1] + w[2] * rb[i0] + w[3] * rb[i0 + 1];
        before = is->prev[u] == is->n - 1 ? acc[u] : 0.0f;
        if (smp < is->t) {
            acc[u] = smp;
            is->prev[u] = is->n;
            continue;
        }
        if (is->cut != NULL && is->prev[u] != is->n - 1) {
            float frac;
            if (iso_cap(is, u, &frac, g)) {
                arg[u] = (float)(is->n - 1) + frac;
                is->shade[u] = iso_shade(sc, g);
                continue;
            }
        }
        arg[u] = (float)(is->n - 1) + (smp > before ? (is->t - before) / (smp - before) : 1.0f);
        gi = (1.0 - is->b) * (ra[i0 + 1] - ra[i0]) + is->b * (rb[i0 + 1] - rb[i0]);
        gj = is->have_b ? (1.0 - is->a) * (rb[i0] - ra[i0]) + is->a * (rb[i0 + 1] - ra[i0 + 1])
                        : 0.0;
        /* a slice step moves (-shear_i, -shear_j, 1) k-wards along the ray */
        g[ai] = gi;
        g[aj] = gj;
        g[ak] =
            f->front_to_back_step * (double)(smp - before) + f->shear_i * gi + f->shear_j * gj;
        is->shade[u] = iso_shade(sc, g);
    }
}

/* Update pixels [u0, u1) of the row from the slice's samples: i0 = u + di
   reads row_a and row_b at i0 and i0 + 1. */
SW_INLINE void project_pixels(sw_projection mode, const float *ra, const float *rb,
                              const float w[4], int32_t di, uint32_t u0, uint32_t u1,
                              float order, float *acc, float *arg, const iso_slice *is)
{
    const v8f w0 = {w[0], w[0], w[0], w[0], w[0], w[0], w[0], w[0]};
    const v8f w1 = {w[1], w[1], w[1], w[1], w[1], w[1], w[1], w[1]};
    const v8f w2 = {w[2], w[2], w[2], w[2], w[2], w[2], w[2], w[2]};
    const v8f w3 = {w[3], w[3], w[3], w[3], w[3], w[3], w[3], w[3]};
    const v8f ord = {order, order, order, order, order, order, order, order};
    uint32_t u = u0;
    if (mode == SW_PROJECTION_ISO) {
        iso_pixels(is, ra, rb, w, di, u0, u1, acc, arg);
        return;
    }
    for (; u + 8 <= u1; u += 8) {
        const int32_t i0 = (int32_t)u + di;
        v8f a0, a1, b0, b1, old, smp;
        memcpy(&a0, ra + i0, sizeof(a0));
        memcpy(&a1, ra + i0 + 1, sizeof(a1));
        memcpy(&b0, rb + i0, sizeof(b0));
        memcpy(&b1, rb + i0 + 1, sizeof(b1));
        memcpy(&old, acc + u, sizeof(old));
        smp = w0 * a0 + w1 * a1 + w2 * b0 + w3 * b1;
        if (mode == SW_PROJECTION_MIP || mode == SW_PROJECTION_MINIP) {
            const v8i m = mode == SW_PROJECTION_MIP ? smp > old : smp < old;
            v8f was, best, where;
            memcpy(&was, arg + u, sizeof(was));
            best = (v8f)(((v8i)smp & m) | ((v8i)old & ~m));
            where = (v8f)(((v8i)ord & m) | ((v8i)was & ~m));
            memcpy(acc + u, &best, sizeof(best));
            memcpy(arg + u, &where, sizeof(where));
        } else {
            old += smp;
            memcpy(acc + u, &old, sizeof(old));
        }
    }
    for (; u < u1; u++) {
        const int32_t i0 = (int32_t)u + di;
        const float s = w[0] * ra[i0] + w[1] * ra[i0 + 1] + w[2] * rb[i0] + w[3] * rb[i0 + 1];
        if (mode == SW_PROJECTION_MIP) {
            if (s > acc[u]) {
                acc[u] = s;
                arg[u] = order;
            }
        } else if (mode == SW_PROJECTION_MINIP) {
            if (s < acc[u]) {
                acc[u] = s;
                arg[u] = order;
            }
        } else {
            acc[u] += s;
        }
    }
}

/* The pixels of [c_lo, c_hi] (left voxel columns i0) whose footprint
   meets a span of either scanline: span [lo, hi) reaches i0 in
   [lo - 1, hi - 1]. Merged from both sorted lists, so that a pixel is
   visited once. */
SW_INLINE void project_spans(sw_projection mode, const value_axis *x, size_t line_a,
                             size_t line_b, int have_b, const float *ra, const float *rb,
                             const float w[4], int32_t di, int32_t c_lo, int32_t c_hi,
                             float order, float *acc, float *arg, const iso_slice *is)
{
    const value_span *a = x->spans + x->line[line_a], *ae = x->spans + x->line[line_a + 1];
    const value_span *b = have_b ? x->spans + x->line[line_b] : NULL;
    const value_span *be = have_b ? x->spans + x->line[line_b + 1] : NULL;
    while (a < ae || b < be) {
        int32_t lo, hi;
        /* the lists are sorted: nothing later reaches [c_lo, c_hi] */
        if ((a < ae ? (int32_t)a->lo : INT32_MAX) - 1 > c_hi &&
            (b < be ? (int32_t)b->lo : INT32_MAX) - 1 > c_hi)
            break;
        /* the earlier span starts an interval, which swallows every span
           of either list that touches it */
        if (b == be || (a < ae && a->lo <= b->lo)) {
            lo = (int32_t)a->lo - 1;
            hi = (int32_t)a->hi;
            a++;
        } else {
            lo = (int32_t)b->lo - 1;
            hi = (int32_t)b->hi;
            b++;
        }
        for (;;) {
            if (a < ae && (int32_t)a->lo - 1 <= hi) {
                if ((int32_t)a->hi > hi)
                    hi = a->hi;
                a++;
            } else if (b < be && (int32_t)b->lo - 1 <= hi) {
                if ((int32_t)b->hi > hi)
                    hi = b->hi;
                b++;
            } else {
                break;
            }
        }
        /* i0 in [lo, hi - 1], clipped to the samples inside the box and
           the cuts */
        if (lo < c_lo)
            lo = c_lo;
        if (hi - 1 > c_hi)
            hi = c_hi + 1;
        if (lo < hi)
            project_pixels(mode, ra, rb, w, di, (uint32_t)(lo - di), (uint32_t)(hi - di), order,
                           acc, arg, is);
    }
}

/* The length, in slices, of the ray of intermediate pixel (u, v) inside
   the box of the kept voxels' centres (the volume's, or the crop box's):
   the k where lo_i <= u + oi(k) <= hi_i - 1, the same for v and j, and
   lo_k <= k <= hi_k - 1, each a linear bound on k; and on the kept side
   of each plane, one more. */
static double chord(const factor_view *f, const cut_frame *c, uint32_t u, uint32_t v)
{
    const double p[2] = {u - f->trans_i, v - f->trans_j}, shear[2] = {f->shear_i, f->shear_j};
    const double bottom[2] = {c->lo[0], c->lo[1]}, top[2] = {c->hi[0] - 1.0, c->hi[1] - 1.0};
    double k0 = c->lo[2], k1 = c->hi[2] - 1.0;
    unsigned a;
    for (a = 0; a < 2; a++) {
        /* bottom <= p - shear k <= top */
        if (shear[a] == 0.0) {
            if (p[a] < bottom[a] || p[a] > top[a])
                return 0.0;
        } else {
            double lo = (p[a] - top[a]) / shear[a], hi = (p[a] - bottom[a]) / shear[a];
            if (lo > hi) {
                const double t = lo;
                lo = hi;
                hi = t;
            }
            k0 = lo > k0 ? lo : k0;
            k1 = hi < k1 ? hi : k1;
        }
    }
    for (a = 0; a < c->nplanes; a++) {
        /* the sample point (p - shear k, k): slope k + base, kept <= 0 */
        const double *q = c->plane[a];
        const double slope = q[2] - q[0] * shear[0] - q[1] * shear[1];
        const double base = q[0] * p[0] + q[1] * p[1] + q[3];
        if (slope > 0.0)
            k1 = -base / slope < k1 ? -base / slope : k1;
        else if (slope < 0.0)
            k0 = -base / slope > k0 ? -base / slope : k0;
        else if (base > 0.0)
            return 0.0;
    }
    return k1 > k0 ? k1 - k0 : 0.0;
}

/* Two scanlines of codes held in turn (a slice's rows v and v + 1 share
   one): the buffer holding line j, spread into the one that does not
   hold `keep` when neither has it. */
typedef struct held_lines {
    float *buf[2];
    int64_t line[2]; /* -1: nothing spread */
} held_lines;

static const float *held_line(const value_axis *x, held_lines *h, int64_t line, int64_t keep)
{
    unsigned t;
    if (h->line[0] == line)
        return h->buf[0];
    if (h->line[1] == line)
        return h->buf[1];
    t = h->line[0] == keep ? 1u : 0u;
    if (h->line[t] >= 0)
        spread(x, (size_t)h->line[t], h->buf[t], 1);
    spread(x, (size_t)line, h->buf[t], 0);
    h->line[t] = line;
    return h->buf[t];
}

static void held_clear(const value_axis *x, held_lines *h)
{
    unsigned t;
    for (t = 0; t < 2; t++) {
        if (h->line[t] >= 0)
            spread(x, (size_t)h->line[t], h->buf[t], 1);
        h->line[t] = -1;
    }
}

/* Row v's colours (and slice orders of the depth plane) from its
   accumulators. */
SW_INLINE void project_finish(sw_projection mode, const project_scene *sc, inter_image *img,
                              float *acc, const float *arg, const int32_t *count,
                              const float *shade, uint32_t v)
{
    const factor_view *f = sc->view;
    const uint32_t w = img->w;
    float *rgba = img->rgba + 4 * (size_t)v * w;
    float *depth = img->depth != NULL ? img->depth + (size_t)v * w : NULL;
    uint32_t u, lo = w, hi = 0;
    int32_t c = 0;
    for (u = 0; u < w; u++) {
        float *p = rgba + 4 * (size_t)u;
        double value, g;
        c += count[u];
        if (mode == SW_PROJECTION_MEAN && c > 0) {
            /* the rectangle rule's integral over the chord's length (in
               slices), which ends between samples; a chord a few samples
               long stands for at least c - 1 of them */
            double len = chord(f, sc->cut, u, v);
            if (len < c - 1.0)
                len = c - 1.0;
            acc[u] /= (float)(len > 1.0 ? len : 1.0);
        }
        if (depth != NULL)
            depth[u] = INFINITY;
        if (c <= 0 || (mode == SW_PROJECTION_ISO && arg[u] == INFINITY)) {
            p[0] = p[1] = p[2] = p[3] = 0.0f;
            continue;
        }
        if (mode == SW_PROJECTION_ISO) {
            /* an opaque surface, lit */
            const float *col = sc->colors != NULL ? sc->iso_color : NULL;
            p[0] = col ? col[0] * shade[u] : shade[u];
            p[1] = col ? col[1] * shade[u] : shade[u];
            p[2] = col ? col[2] * shade[u] : shade[u];
            p[3] = 1.0f;
            if (depth != NULL)
                depth[u] = arg[u];
            lo = u < lo ? u : lo;
            hi = u + 1;
            continue;
        }
        if (mode == SW_PROJECTION_XRAY) {
            const double density = sc->hi > sc->floor ? sc->scale / (sc->hi - sc->floor) : 0.0;
            g = -expm1(-sc->xray_mu * sc->step * density * acc[u]);
            value = 0.0;
        } else {
            value = sc->floor + acc[u] * sc->scale;
            g = (value - sc->lo) / (sc->hi - sc->lo);
            /* a maximum at the floor was found nowhere in particular */
            if (depth != NULL && mode != SW_PROJECTION_MEAN &&
                (mode == SW_PROJECTION_MINIP || acc[u] > 0.0f))
                depth[u] = arg[u];
        }
        g = g < 0.0 ? 0.0 : g > 1.0 ? 1.0 : g;
        if (sc->colors != NULL && mode != SW_PROJECTION_XRAY) {
            const double span = 65535.0 * sc->scale;
            double t = span > 0.0 ? (value - sc->floor) / span * (sc->ncolors - 1) : 0.0;
            uint32_t at;
            t = t < 0.0 ? 0.0 : t > sc->ncolors - 1 ? sc->ncolors - 1 : t;
            at = (uint32_t)(t + 0.5);
            /* a colour map's image: every pixel a ray crossed the volume
               at is the map's colour there */
            if (sc->opaque_colors)
                g = 1.0;
            p[0] = (float)(g * sc->colors[3 * at]);
            p[1] = (float)(g * sc->colors[3 * at + 1]);
            p[2] = (float)(g * sc->colors[3 * at + 2]);
        } else {
            p[0] = p[1] = p[2] = (float)g;
        }
        p[3] = (float)g;
        if (g > 0.0 || (depth != NULL && depth[u] != INFINITY)) {
            lo = u < lo ? u : lo;
            hi = u + 1;
        }
    }
    /* the warp skips the footprints that read only empty pixels */
    img->span[2 * (size_t)v] = lo;
    img->span[2 * (size_t)v + 1] = hi;
}

/* Intermediate rows [v0, v1): slice after slice front to back, each
   slice's rows in order, so that a voxel scanline is spread once for the
   two rows that read it; then each row's colours. */
SW_INLINE void project_rows(sw_projection mode, const project_scene *sc, inter_image *img,
                            project_scratch *s, uint32_t v0, uint32_t v1)
{
    const factor_view *f = sc->view;
    const value_axis *x = sc->values;
    const cut_frame *cut = sc->cut;
    const size_t w = img->w, pitch = w + 1;
    const float start = mode == SW_PROJECTION_MINIP ? MINIP_START : 0.0f;
    held_lines held;
    uint32_t n, v;
    size_t u;

    held.buf[0] = s->row_a;
    held.buf[1] = s->row_b;
    held.line[0] = held.line[1] = -1;
    for (u = 0; u < pitch * (v1 - v0); u++) {
        s->acc[u] = start;
        s->arg[u] = INFINITY;
        s->count[u] = 0;
        s->prev[u] = -2;
    }
    for (n = 0; n < f->nk; n++) {
        const uint32_t k = f->front_to_back_step > 0 ? n : f->nk - 1 - n;
        const double oi = -f->trans_i - f->shear_i * (double)k;
        const double oj = -f->trans_j - f->shear_j * (double)k;
        const double fi = floor(oi), fj = floor(oj), a = oi - fi, b = oj - fj;
        const int32_t di = (int32_t)fi;
        /* the samples inside the box (the crop box's, without one the
           volume's): i0 in [c_lo, c_hi], and the rows */
        const int32_t c_lo = cut->lo[0], c_hi = cut->hi[0] - 1 - (a > 0.0);
        const int have_b = b > 0.0;
        const size_t base = (size_t)x->nj * k;
        /* the slice before along the ray, for a plane's cut face */
        const double kb = f->front_to_back_step > 0 ? (double)k - 1.0 : (double)k + 1.0;
        float wt[4];
        if (c_hi < c_lo || (int32_t)k < cut->lo[2] || (int32_t)k >= cut->hi[2])
            continue;
        wt[0] = (float)((1.0 - a) * (1.0 - b));
        wt[1] = (float)(a * (1.0 - b));
        wt[2] = (float)((1.0 - a) * b);
        wt[3] = (float)(a * b);
        for (v = v0; v < v1; v++) {
            const int32_t j0 = (int32_t)v + (int32_t)fj;
            const size_t row = (v - v0) * pitch;
            const int64_t line_a = (int64_t)base + j0, line_b = line_a + 1;
            const float *ra, *rb;
            int32_t r_lo = c_lo, r_hi = c_hi;
            iso_slice is;
            if (j0 < cut->lo[1] || j0 + have_b > cut->hi[1] - 1)
                continue;
            if (cut->nplanes > 0) {
                /* the pixels whose sample points the planes keep */
                int32_t u0, u1;
                cut_row(cut, (double)k, oi, oj, 1, (int32_t)v, (int32_t)w, &u0, &u1);
                r_lo = u0 + di > r_lo ? u0 + di : r_lo;
                r_hi = u1 - 1 + di < r_hi ? u1 - 1 + di : r_hi;
                if (r_lo > r_hi)
                    continue;
            }
            is.sc = sc;
            is.t = (float)sc->iso;
            is.a = (float)a;
            is.b = (float)b;
            is.have_b = have_b;
            is.n = (int32_t)n;
            is.prev = s->prev + row;
            is.shade = s->shade + row;
            is.cut = cut->nplanes > 0 ? cut : NULL;
            is.at[0] = oi;
            is.at[1] = (double)v + oj;
            is.at[2] = (double)k;
            is.before[0] = -f->trans_i - f->shear_i * kb;
            is.before[1] = (double)v - f->trans_j - f->shear_j * kb;
            is.before[2] = kb;
            /* every pixel's u = i0 - di lies inside the intermediate
               image: the translations leave a pixel to spare (factor.c) */
            s->count[row + (size_t)(r_lo - di)]++;
            s->count[row + (size_t)(r_hi - di + 1)]--;
            ra = held_line(x, &held, line_a, line_b);
            rb = have_b ? held_line(x, &held, line_b, line_a) : s->zero;
            if (mode == SW_PROJECTION_MINIP)
                project_pixels(mode, ra, rb, wt, di, (uint32_t)(r_lo - di),
                               (uint32_t)(r_hi - di + 1), (float)n, s->acc + row, s->arg + row,
                               &is);
            else
                project_spans(mode, x, (size_t)line_a, (size_t)line_b, have_b, ra, rb, wt, di,
                              r_lo, r_hi, (float)n, s->acc + row, s->arg + row, &is);
        }
        held_clear(x, &held);
    }
    for (v = v0; v < v1; v++) {
        const size_t row = (v - v0) * pitch;
        project_finish(mode, sc, img, s->acc + row, s->arg + row, s->count + row,
                       s->shade + row, v);
    }
}

typedef void (*rows_fn)(const project_scene *, inter_image *, project_scratch *, uint32_t,
                        uint32_t);

/* Each mode's rows, for the baseline and for x86-64-v3 (cpu.h). */
#define PROJECT_ROWS(name, mode)                                                               \
    static void name(const project_scene *sc, inter_image *img, project_scratch *s,            \
                     uint32_t v0, uint32_t v1)                                                 \
    {                                                                                          \
        project_rows(mode, sc, img, s, v0, v1);                                                \
    }                                                                                          \
    SW_TARGET_V3 static void name##_v3(const project_scene *sc, inter_image *img,              \
                                       project_scratch *s, uint32_t v0, uint32_t v1)           \
    {                                                                                          \
        project_rows(mode, sc, img, s, v0, v1);                                                \
    }

PROJECT_ROWS(rows_mip, SW_PROJECTION_MIP)
PROJECT_ROWS(rows_minip, SW_PROJECTION_MINIP)
PROJECT_ROWS(rows_mean, SW_PROJECTION_MEAN)
PROJECT_ROWS(rows_xray, SW_PROJECTION_XRAY)
PROJECT_ROWS(rows_iso, SW_PROJECTION_ISO)

/* The rows of the scene's mode in its instruction set. */
static rows_fn rows_of(const project_scene *sc)
{
    const int v3 = sc->isa == SW_ISA_AVX2;
    switch (sc->mode) {
    case SW_PROJECTION_MIP:
        return v3 ? rows_mip_v3 : rows_mip;
    case SW_PROJECTION_MINIP:
        return v3 ? rows_minip_v3 : rows_minip;
    case SW_PROJECTION_MEAN:
        return v3 ? rows_mean_v3 : rows_mean;
    case SW_PROJECTION_XRAY:
        return v3 ? rows_xray_v3 : rows_xray;
    case SW_PROJECTION_ISO:
    case SW_PROJECTION_COMPOSITE:
        break;
    }
    return v3 ? rows_iso_v3 : rows_iso;
}

static void project_worker(void *arg, unsigned thread)
{
    project_job *job = arg;
    const project_scene *sc = job->scene;
    const rows_fn rows = rows_of(sc);
    const uint32_t h = job->img->h;
    uint32_t v0;
    while ((v0 = parallel_next(&job->next, PROJECT_ROW_CHUNK)) < h) {
        const uint32_t v1 = v0 + PROJECT_ROW_CHUNK < h ? v0 + PROJECT_ROW_CHUNK : h;
        rows(sc, job->img, &job->scratch[thread], v0, v1);
        inter_image_rows_depth(job->img, sc->view, v0, v1);
    }
}

sw_status project_frame(sw_context *ctx, const project_scene *scene, inter_image *img,
                        unsigned nthreads)
{
    const size_t ni = scene->values->ni, w = img->w;
    /* per thread: three scanlines; acc, arg and the counts of a chunk */
    const size_t per = 3 * (ni + 1) + 5 * (w + 1) * PROJECT_ROW_CHUNK;
    project_job job;
    float *store;
    size_t bytes;
    unsigned t;
    sw_status st = SW_OK;

    if (scene->pool != NULL)
        nthreads = parallel_pool_threads(scene->pool);
    if (nthreads < 1)
        nthreads = 1;
    if (!checked_mul_size(per, (size_t)nthreads * sizeof(float), &bytes))
        return ctx_fail(ctx, SW_ERR_LIMIT, "the projection's rows: %zu floats a thread", per);
    store = ctx_calloc_array(ctx, per * nthreads, sizeof(float));
    job.scratch = ctx_alloc_array(ctx, nthreads, sizeof(project_scratch));
    if (store == NULL || job.scratch == NULL) {
        ctx_free(ctx, store);
        ctx_free(ctx, job.scratch);
        return ctx_fail_nomem(ctx, "the projection's rows", bytes);
    }
    for (t = 0; t < nthreads; t++) {
        float *p = store + per * t;
        job.scratch[t].row_a = p;
        job.scratch[t].row_b = p + ni + 1;
        job.scratch[t].zero = p + 2 * (ni + 1);
        job.scratch[t].acc = p + 3 * (ni + 1);
        job.scratch[t].arg = job.scratch[t].acc + (w + 1) * PROJECT_ROW_CHUNK;
        job.scratch[t].count = (int32_t *)(job.scratch[t].arg + (w + 1) * PROJECT_ROW_CHUNK);
        job.scratch[t].prev = job.scratch[t].count + (w + 1) * PROJECT_ROW_CHUNK;
        job.scratch[t].shade = (float *)(job.scratch[t].prev + (w + 1) * PROJECT_ROW_CHUNK);
    }
    job.next.next = 0;
    job.scene = scene;
    job.img = img;
    if (scene->pool != NULL)
        parallel_pool_run(scene->pool, project_worker, &job);
    else if (nthreads > 1)
        st = parallel_run(ctx, nthreads, project_worker, &job);
    else
        project_worker(&job, 0);
    if (st == SW_OK)
        inter_image_spans_done(img);
    ctx_free(ctx, store);
    ctx_free(ctx, job.scratch);
    return st;
}
