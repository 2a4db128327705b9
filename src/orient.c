/*
 * orient.c - patient space (orient.h).
 *
 * Every header's geometry arrives here as one convention: a 3x4 matrix
 * that takes a voxel's index (x, y, z, 1) to its position in RAS world
 * space, in millimetres. Its columns are the index axes' steps in the
 * world, so their lengths are the voxel's sizes and their directions the
 * orientation; the code names each axis's nearest world direction.
 */
#include "orient.h"

#include "volume.h"

#include <ctype.h>
#include <math.h>
#include <string.h>

/* "RAS": +x right, +y anterior, +z superior; the letter of each sign. */
static const char positive_letter[3] = {'R', 'A', 'S'};
static const char negative_letter[3] = {'L', 'P', 'I'};

/* An axis is oblique when it is further than this from its nearest
   world axis: cos(0.1 degree). */
#define ALIGNED_COS 0.9999984769132877

double orient_column_length(const double m[3][4], unsigned i)
{
    return sqrt(m[0][i] * m[0][i] + m[1][i] * m[1][i] + m[2][i] * m[2][i]);
}

static double det3(const double m[3][4])
{
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

sw_status orient_check(sw_context *ctx, const sw_volume_desc *d, const char *name)
{
    double volume = 1.0;
    unsigned r, c;
    if (!d->oriented)
        return SW_OK;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 4; c++)
            if (!isfinite(d->world_from_index[r][c]) || fabs(d->world_from_index[r][c]) > 1e12)
                return ctx_fail(ctx, SW_ERR_INVALID,
                                "%s: index-to-world matrix entry (%u,%u) is %g (must be "
                                "finite, at most 1e12)",
                                name, r, c, d->world_from_index[r][c]);
    for (c = 0; c < 3; c++) {
        const double len = orient_column_length(d->world_from_index, c);
        if (!(len > 1e-9))
            return ctx_fail(ctx, SW_ERR_INVALID,
                            "%s: index axis %c has no length in the world (%g mm)", name,
                            "xyz"[c], len);
        volume *= len;
    }
    /* |det| is the voxel's volume; well below the product of its sides,
       the axes are nearly dependent and the matrix is no geometry */
    if (!(fabs(det3(d->world_from_index)) > 1e-6 * volume))
        return ctx_fail(ctx, SW_ERR_INVALID,
                        "%s: the index axes are (nearly) parallel in the world: the "
                        "index-to-world matrix cannot be inverted",
                        name);
    return SW_OK;
}

void orient_take_spacing(sw_volume_desc *d)
{
    unsigned c;
    if (!d->oriented)
        return;
    for (c = 0; c < 3; c++)
        d->spacing[c] = orient_column_length(d->world_from_index, c);
}

void orient_compose(const double directions[3][3], const double spacing[3],
                    const double origin[3], double m[3][4])
{
    unsigned r, c;
    for (r = 0; r < 3; r++) {
        for (c = 0; c < 3; c++)
            m[r][c] = directions[c][r] * spacing[c];
        m[r][3] = origin[r];
    }
}

void orient_set_directions(sw_volume_desc *d, const double directions[3][3])
{
    double spacing[3], origin[3];
    unsigned a;
    for (a = 0; a < 3; a++) {
        spacing[a] = d->oriented ? orient_column_length(d->world_from_index, a) : d->spacing[a];
        origin[a] = d->oriented ? d->world_from_index[a][3] : 0.0;
    }
    orient_compose(directions, spacing, origin, d->world_from_index);
    d->oriented = 1;
    orient_take_spacing(d);
}

/* The world axis (0 R-L, 1 A-P, 2 S-I) that index axis c points nearest. */
static unsigned nearest_world_axis(const double m[3][4], unsigned c)
{
    unsigned best = 0, r;
    for (r = 1; r < 3; r++)
        if (fabs(m[r][c]) > fabs(m[best][c]))
            best = r;
    return best;
}

int sw_orientation_code(const double world_from_index[3][4], char code[4])
{
    int used[3] = {0, 0, 0}, oblique = 0;
    unsigned c;
    if (code == NULL)
        return -1;
    strcpy(code, "???");
    if (world_from_index == NULL)
        return -1;
    for (c = 0; c < 3; c++) {
        const double len = orient_column_length(world_from_index, c);
        const unsigned best = nearest_world_axis(world_from_index, c);
        if (!isfinite(len) || !(len > 0.0))
            return -1;
        if (used[best]++) {
            strcpy(code, "???");
            return -1;
        }
        code[c] =
            world_from_index[best][c] > 0.0 ? positive_letter[best] : negative_letter[best];
        if (fabs(world_from_index[best][c]) / len < ALIGNED_COS)
            oblique = 1;
    }
    return oblique;
}

sw_status sw_orientation_directions(const char *code, double directions[3][3])
{
    int used[3] = {0, 0, 0};
    double d[3][3];
    unsigned i, w;
    if (code == NULL || directions == NULL || strlen(code) != 3)
        return SW_ERR_INVALID;
    memset(d, 0, sizeof(d));
    for (i = 0; i < 3; i++) {
        const char ch = (char)toupper((unsigned char)code[i]);
        for (w = 0; w < 3; w++)
            if (ch == positive_letter[w] || ch == negative_letter[w])
                break;
        if (w == 3 || used[w]++)
            return SW_ERR_INVALID;
        d[i][w] = ch == positive_letter[w] ? 1.0 : -1.0;
    }
    memcpy(directions, d, sizeof(d));
    return SW_OK;
}

/* For each world axis w, the index axis that points nearest it (src[w])
   and whether it points the other way (flip[w]); 0 if two index axes
   point nearest one world axis. */
static int canonical_order(const double m[3][4], unsigned src[3], int flip[3])
{
    int used[3] = {0, 0, 0};
    unsigned c;
    for (c = 0; c < 3; c++) {
        const unsigned best = nearest_world_axis(m, c);
        if (used[best]++)
            return 0;
        src[best] = c;
        flip[best] = m[best][c] < 0.0;
    }
    return 1;
}

int orient_canonical_map(const sw_volume_desc *d, unsigned src[3], int flip[3])
{
    unsigned w;
    if (d->oriented && canonical_order(d->world_from_index, src, flip))
        return !(src[0] == 0 && src[1] == 1 && src[2] == 2 && !flip[0] && !flip[1] && !flip[2]);
    for (w = 0; w < 3; w++) {
        src[w] = w;
        flip[w] = 0;
    }
    return 0;
}

sw_status orient_canonical(sw_context *ctx, const sw_volume *vol, sw_volume **out)
{
    const sw_volume_desc *d = &vol->desc;
    const size_t tsize = sw_scalar_size(d->type);
    size_t stride[3], start = 0, x, y, z;
    ptrdiff_t step[3];
    sw_volume_desc c;
    sw_volume *v;
    unsigned src[3], w, r;
    int flip[3];
    sw_status st;

    *out = NULL;
    /* no orientation, an axis-less one or RAS already: as stored */
    if (!orient_canonical_map(d, src, flip))
        return SW_OK;

    c = *d;
    stride[0] = 1;
    stride[1] = d->dims[0];
    stride[2] = (size_t)d->dims[0] * d->dims[1];
    for (w = 0; w < 3; w++) {
        const unsigned i = src[w];
        const double sign = flip[w] ? -1.0 : 1.0;
        c.dims[w] = d->dims[i];
        /* a flipped axis counts from the other end: voxel n-1-q */
        step[w] = flip[w] ? -(ptrdiff_t)stride[i] : (ptrdiff_t)stride[i];
        if (flip[w])
            start += (size_t)(d->dims[i] - 1) * stride[i];
        for (r = 0; r < 3; r++) {
            c.world_from_index[r][w] = sign * d->world_from_index[r][i];
            if (flip[w])
                c.world_from_index[r][3] += d->world_from_index[r][i] * (d->dims[i] - 1);
        }
    }
    orient_take_spacing(&c);
    if ((st = volume_alloc(ctx, &c, "the volume in RAS order", &v)) != SW_OK)
        return st;
        /* one loop a sample size: a copy of a constant size is one load and
           one store, and through bytes it reads any sample type */
#define SW_REORDER(N)                                                                          \
    do {                                                                                       \
        const uint8_t *in = (const uint8_t *)vol->samples;                                     \
        uint8_t *o = (uint8_t *)v->samples;                                                    \
        for (z = 0; z < c.dims[2]; z++)                                                        \
            for (y = 0; y < c.dims[1]; y++) {                                                  \
                const ptrdiff_t row =                                                          \
                    (ptrdiff_t)start + (ptrdiff_t)z * step[2] + (ptrdiff_t)y * step[1];        \
                for (x = 0; x < c.dims[0]; x++, o += (N))                                      \
                    memcpy(o, in + (row + (ptrdiff_t)x * step[0]) * (N), (N));                 \
            }                                                                                  \
    } while (0)
    switch (tsize) {
    case 1:
        SW_REORDER(1);
        break;
    case 2:
        SW_REORDER(2);
        break;
    case 4:
        SW_REORDER(4);
        break;
    default:
        SW_REORDER(8);
        break;
    }
#undef SW_REORDER
    v->min = vol->min;
    v->max = vol->max;
    *out = v;
    return SW_OK;
}
