/*
 * phantom.c - see phantom.h.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "phantom.h"
#include "testctx.h"
#include "volfiles.h"

static const uint32_t ras_dims[3] = {PH_NX, PH_NY, PH_NZ};

uint8_t ph_sample(double x, double y, double z)
{
    const double cx = (PH_NX - 1) / 2.0, cy = (PH_NY - 1) / 2.0, cz = (PH_NZ - 1) / 2.0;
    const double bx = (x - cx) / 11, by = (y - cy) / 12, bz = (z - cz) / 14;
    if ((x - 6) * (x - 6) + (y - cy) * (y - cy) + (z - cz) * (z - cz) < 5.5 * 5.5)
        return PH_LEFT; /* low x: the patient's left */
    if ((x - cx) * (x - cx) + (y - (PH_NY - 7)) * (y - (PH_NY - 7)) + (z - cz) * (z - cz) <
        4.5 * 4.5)
        return PH_FRONT;
    if ((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - (PH_NZ - 6)) * (z - (PH_NZ - 6)) <
        3.5 * 3.5)
        return PH_TOP;
    return bx * bx + by * by + bz * bz < 1.0 ? PH_BODY : 0;
}

void ph_storage_order(unsigned k, unsigned perm[3], int flip[3])
{
    static const unsigned perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                         {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    unsigned c;
    for (c = 0; c < 3; c++) {
        perm[c] = perms[k / 8][c];
        flip[c] = (k >> c) & 1;
    }
}

uint8_t *ph_stored(unsigned k, const double spacing[3], const double origin[3],
                   sw_volume_desc *d)
{
    unsigned perm[3], c, r;
    int flip[3];
    uint32_t p[3];
    uint8_t *s;
    size_t i = 0;

    ph_storage_order(k, perm, flip);
    sw_volume_desc_init(d);
    for (c = 0; c < 3; c++)
        d->dims[c] = ras_dims[perm[c]];
    d->oriented = 1;
    memset(d->world_from_index, 0, sizeof(d->world_from_index));
    for (r = 0; r < 3; r++)
        d->world_from_index[r][3] = origin[r];
    for (c = 0; c < 3; c++) {
        const unsigned w = perm[c];
        d->spacing[c] = spacing[w];
        d->world_from_index[w][c] = (flip[c] ? -1.0 : 1.0) * spacing[w];
        /* a flipped axis starts at the RAS copy's far end */
        if (flip[c])
            d->world_from_index[w][3] += spacing[w] * (ras_dims[w] - 1);
    }
    s = malloc((size_t)PH_NX * PH_NY * PH_NZ);
    assert_non_null(s);
    for (p[2] = 0; p[2] < d->dims[2]; p[2]++)
        for (p[1] = 0; p[1] < d->dims[1]; p[1]++)
            for (p[0] = 0; p[0] < d->dims[0]; p[0]++) {
                double q[3];
                for (c = 0; c < 3; c++)
                    q[perm[c]] = flip[c] ? ras_dims[perm[c]] - 1 - p[c] : p[c];
                s[i++] = ph_sample(q[0], q[1], q[2]);
            }
    return s;
}

sw_transfer *ph_colours(void)
{
    sw_transfer *tf;
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 0, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 40, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 60, 0.08), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 80, 0.9), SW_OK);
    assert_int_equal(sw_transfer_add_opacity(tf, 255, 0.9), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, PH_BODY, 0.6, 0.6, 0.6), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, PH_TOP - 10, 0.0, 0.0, 1.0), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, PH_TOP + 10, 0.0, 0.0, 1.0), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, PH_FRONT - 10, 0.0, 1.0, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, PH_FRONT + 10, 0.0, 1.0, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, PH_LEFT - 10, 1.0, 0.0, 0.0), SW_OK);
    assert_int_equal(sw_transfer_add_color(tf, 255, 1.0, 0.0, 0.0), SW_OK);
    return tf;
}

uint8_t *ph_render(const sw_volume *v, const sw_transfer *tf, const sw_view *view)
{
    sw_renderer_options o;
    sw_renderer *r;
    uint8_t *img = malloc(PH_SIZE * PH_SIZE * 4);
    assert_non_null(img);
    sw_renderer_options_init(&o);
    o.threads = 1;
    assert_int_equal(sw_renderer_create(ctx, v, tf, &o, &r), SW_OK);
    assert_int_equal(sw_render(r, view, PH_SIZE, PH_SIZE, img, PH_SIZE * 4), SW_OK);
    sw_renderer_destroy(r);
    return img;
}

unsigned ph_colour_at(const uint8_t *img, int ch, double *cx, double *cy)
{
    unsigned n = 0, x, y;
    double sx = 0, sy = 0;
    for (y = 0; y < PH_SIZE; y++)
        for (x = 0; x < PH_SIZE; x++) {
            const uint8_t *p = img + 4 * (y * PH_SIZE + x);
            if (p[ch] > 60 && p[ch] > 2 * p[(ch + 1) % 3] + 20 &&
                p[ch] > 2 * p[(ch + 2) % 3] + 20) {
                n++;
                sx += x + 0.5;
                sy += y + 0.5;
            }
        }
    *cx = n ? sx / n : -1;
    *cy = n ? sy / n : -1;
    return n;
}

void ph_direction(const sw_volume_desc *d, unsigned c, double u[3])
{
    unsigned w;
    for (w = 0; w < 3; w++)
        u[w] = d->world_from_index[w][c] / d->spacing[c] + 0.0; /* no -0 */
}

/* The unit quaternion (a, b, c, d), a >= 0, of rotation r, as NIfTI-1
   reads it back (nifti.c): from the trace when that is safe, else from
   the largest diagonal entry, so that no square root is of a tiny
   number. */
static void quaternion(const double r[3][3], double q[4])
{
    const double t = r[0][0] + r[1][1] + r[2][2];
    unsigned i;
    if (t > -0.5) {
        q[0] = 0.5 * sqrt(1.0 + t);
        q[1] = (r[2][1] - r[1][2]) / (4 * q[0]);
        q[2] = (r[0][2] - r[2][0]) / (4 * q[0]);
        q[3] = (r[1][0] - r[0][1]) / (4 * q[0]);
    } else if (r[0][0] >= r[1][1] && r[0][0] >= r[2][2]) {
        q[1] = 0.5 * sqrt(1.0 + r[0][0] - r[1][1] - r[2][2]);
        q[0] = (r[2][1] - r[1][2]) / (4 * q[1]);
        q[2] = (r[0][1] + r[1][0]) / (4 * q[1]);
        q[3] = (r[0][2] + r[2][0]) / (4 * q[1]);
    } else if (r[1][1] >= r[2][2]) {
        q[2] = 0.5 * sqrt(1.0 - r[0][0] + r[1][1] - r[2][2]);
        q[0] = (r[0][2] - r[2][0]) / (4 * q[2]);
        q[1] = (r[0][1] + r[1][0]) / (4 * q[2]);
        q[3] = (r[1][2] + r[2][1]) / (4 * q[2]);
    } else {
        q[3] = 0.5 * sqrt(1.0 - r[0][0] - r[1][1] + r[2][2]);
        q[0] = (r[1][0] - r[0][1]) / (4 * q[3]);
        q[1] = (r[0][2] + r[2][0]) / (4 * q[3]);
        q[2] = (r[1][2] + r[2][1]) / (4 * q[3]);
    }
    if (q[0] < 0)
        for (i = 0; i < 4; i++)
            q[i] = -q[i];
}

size_t ph_nifti_file(uint8_t *file, const sw_volume_desc *d, const uint8_t *s, int qform,
                     sw_endian e)
{
    const size_t n = (size_t)d->dims[0] * d->dims[1] * d->dims[2];
    unsigned r, c;
#define PUT(at, var) vf_put_swapped(file + (at), &(var), sizeof(var), e)
    vf_nifti_header(file, 2, 8, e, 0, 0);
    for (c = 0; c < 3; c++) {
        const int16_t dim = (int16_t)d->dims[c];
        const float size = (float)d->spacing[c];
        PUT(42 + 2 * c, dim);
        PUT(80 + 4 * c, size);
    }
    if (!qform) {
        const int16_t code = 2; /* aligned to another scan */
        PUT(254, code);
        for (r = 0; r < 3; r++)
            for (c = 0; c < 4; c++) {
                const float m = (float)d->world_from_index[r][c];
                PUT(280 + 16 * r + 4 * c, m);
            }
    } else {
        const int16_t code = 1; /* scanner */
        double rot[3][3], q[4], u[3][3], det;
        float qfac;
        for (c = 0; c < 3; c++)
            ph_direction(d, c, u[c]);
        det = u[0][0] * (u[1][1] * u[2][2] - u[1][2] * u[2][1]) -
              u[1][0] * (u[0][1] * u[2][2] - u[0][2] * u[2][1]) +
              u[2][0] * (u[0][1] * u[1][2] - u[0][2] * u[1][1]);
        /* a left-handed grid: the rotation takes x, y and -z */
        qfac = det < 0 ? -1.0f : 1.0f;
        for (r = 0; r < 3; r++)
            for (c = 0; c < 3; c++)
                rot[r][c] = u[c][r] * (c == 2 ? qfac : 1.0);
        quaternion(rot, q);
        PUT(252, code);
        PUT(76, qfac);
        for (r = 0; r < 3; r++) {
            const float b = (float)q[r + 1], o = (float)d->world_from_index[r][3];
            PUT(256 + 4 * r, b);
            PUT(268 + 4 * r, o);
        }
    }
#undef PUT
    memcpy(file + 352, s, n);
    return 352 + n;
}

unsigned ph_worst(const uint8_t *a, const uint8_t *b, unsigned *where)
{
    unsigned i, worst = 0;
    *where = 0;
    for (i = 0; i < PH_SIZE * PH_SIZE * 4; i++)
        if ((unsigned)abs(a[i] - b[i]) > worst) {
            worst = (unsigned)abs(a[i] - b[i]);
            *where = i;
        }
    return worst;
}
