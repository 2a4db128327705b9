/*
 * shade.c - Phong shading through a lookup table indexed by a quantised
 * normal.
 *
 * A normal is stored as 14 bits: its octahedral projection. The unit
 * vector n is divided by |x|+|y|+|z| so it lies on the octahedron; the
 * lower half (z < 0) is folded over the upper one; the resulting square
 * [-1,1]^2 is cut into SHADE_GRID^2 cells. The folded square's four
 * corners are all (0, 0, -1); the last is given to the first, which frees
 * its index for "no normal". Cells are nearly uniform in
 * solid angle (at most a 2:1 ratio), so 128^2 cells keep the worst angular
 * error near one degree, below what an 8-bit image shows. The per-view
 * table turns each cell into a diffuse factor and a specular term once,
 * so a voxel is shaded by one lookup, one multiply and one add per channel.
 */
#include "shade.h"

#include "cpu.h"

#include <math.h>
#include <string.h>

static double sign_of(double v)
{
    return v < 0.0 ? -1.0 : 1.0;
}

void shade_decode_normal(uint16_t index, double n[3])
{
    double x, y, z, len;

    if (index >= SHADE_NO_NORMAL) {
        n[0] = n[1] = n[2] = 0.0;
        return;
    }
    x = (double)(index % SHADE_GRID) / (SHADE_GRID - 1) * 2.0 - 1.0;
    y = (double)(index / SHADE_GRID) / (SHADE_GRID - 1) * 2.0 - 1.0;
    z = 1.0 - fabs(x) - fabs(y);
    if (z < 0.0) {
        double ux = (1.0 - fabs(y)) * sign_of(x);
        double uy = (1.0 - fabs(x)) * sign_of(y);
        x = ux;
        y = uy;
    }
    len = sqrt(x * x + y * y + z * z);
    n[0] = x / len;
    n[1] = y / len;
    n[2] = z / len;
}

sw_status shader_init(sw_context *ctx, shader *sh)
{
    uint32_t i, a;
    for (a = 0; a < 3; a++)
        sh->normal[a] = ctx_alloc_array(ctx, SHADE_NO_NORMAL, sizeof(float));
    sh->power = ctx_alloc_array(ctx, SHADE_POWER + 2, sizeof(*sh->power));
    sh->power_of = -1.0;
    if (!sh->normal[0] || !sh->normal[1] || !sh->normal[2] || !sh->power) {
        shader_free(ctx, sh);
        return ctx_fail_nomem(ctx, "the shading tables", SHADE_ENTRIES * 3 * sizeof(float));
    }
    for (i = 0; i < SHADE_NO_NORMAL; i++) {
        double n[3];
        shade_decode_normal((uint16_t)i, n);
        for (a = 0; a < 3; a++)
            sh->normal[a][i] = (float)n[a];
    }
    return SW_OK;
}

void shader_normals_to(shader *sh, const double m[3][3])
{
    uint32_t i;
    unsigned a;
    for (i = 0; i < SHADE_NO_NORMAL; i++) {
        double n[3], t[3], len;
        shade_decode_normal((uint16_t)i, n);
        for (a = 0; a < 3; a++)
            t[a] = m[a][0] * n[0] + m[a][1] * n[1] + m[a][2] * n[2];
        len = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
        for (a = 0; a < 3; a++)
            sh->normal[a][i] = (float)(len > 0.0 ? t[a] / len : 0.0);
    }
}

void shader_free(sw_context *ctx, shader *sh)
{
    unsigned a;
    for (a = 0; a < 3; a++) {
        ctx_free(ctx, sh->normal[a]);
        sh->normal[a] = NULL;
    }
    ctx_free(ctx, sh->power);
    sh->power = NULL;
}

/* x^shininess for 0 <= x (<= 1 but for rounding) from the table, linearly
   between its entries. Past the last interval it reads 1: power[SHADE_POWER]
   and the guard power[SHADE_POWER + 1] are both 1, so the clamped index
   needs no branch and a vectorised loop can gather it. */
static inline float power_of(const float *power, float x)
{
    float f = x * (float)SHADE_POWER;
    uint32_t i = (uint32_t)f;
    i = i < SHADE_POWER ? i : SHADE_POWER;
    return power[i] + (f - (float)i) * (power[i + 1] - power[i]);
}

void shader_prepare(shader *sh, const sw_render_options *opts, const double to_eye[3][3])
{
    /* Everything moves to the volume's frame once: n . x_eye = n . M^T x
       for the rotation M = to_eye, so the viewer (0,0,1), each light and
       each half vector are turned back, and an entry is three dot products
       per light instead of a matrix product. */
    shade_frame *fr = &sh->frame;
    unsigned i, l, a;

    fr->shading = opts->shading != 0;
    fr->ka = (float)opts->ambient;
    fr->kd = (float)opts->diffuse;
    fr->ks = (float)opts->specular;
    fr->nlights = opts->nlights > SW_MAX_LIGHTS ? SW_MAX_LIGHTS : opts->nlights;
    if (!fr->shading)
        return;
    if (sh->power_of != opts->shininess) {
        for (i = 0; i <= SHADE_POWER; i++)
            sh->power[i] = (float)pow((double)i / SHADE_POWER, opts->shininess);
        sh->power[SHADE_POWER + 1] = 1.0f;
        sh->power_of = opts->shininess;
    }
    for (a = 0; a < 3; a++)
        fr->view[a] = (float)to_eye[2][a];
    for (l = 0; l < fr->nlights; l++) {
        const double *d = opts->lights[l];
        double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        double le[3], h[3], hl;
        if (!(len > 0.0))
            len = 1.0;
        /* Blinn's half vector between the light and the viewer (0,0,1). */
        for (a = 0; a < 3; a++)
            le[a] = d[a] / len;
        h[0] = le[0];
        h[1] = le[1];
        h[2] = le[2] + 1.0;
        hl = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
        if (!(hl > 0.0))
            hl = 1.0;
        for (a = 0; a < 3; a++) {
            fr->light[l][a] =
                (float)(to_eye[0][a] * le[0] + to_eye[1][a] * le[1] + to_eye[2][a] * le[2]);
            fr->half[l][a] =
                (float)((to_eye[0][a] * h[0] + to_eye[1][a] * h[1] + to_eye[2][a] * h[2]) / hl);
        }
    }
}

/* Eight entries side by side: one AVX2 register, two SSE2 ones. */
typedef float v8f __attribute__((vector_size(32)));
typedef int32_t v8i __attribute__((vector_size(32)));

/*
 * Entry i, the obvious way: what the vectorised loop below computes, lane
 * by lane, operation by operation (so the same floats), and what it runs
 * for the entries that do not fill a vector.
 */
static inline void shade_one(const shader *sh, shade_entry *table, uint32_t i)
{
    const shade_frame *fr = &sh->frame;
    const float nx = sh->normal[0][i], ny = sh->normal[1][i], nz = sh->normal[2][i];
    /* two-sided: the normal that faces the viewer */
    const float side =
        nx * fr->view[0] + ny * fr->view[1] + nz * fr->view[2] < -SHADE_FACING ? -1.0f : 1.0f;
    const float x = side * nx, y = side * ny, z = side * nz;
    float diffuse = fr->ka, specular = 0.0f;
    unsigned l;
    for (l = 0; l < fr->nlights; l++) {
        const float nd = x * fr->light[l][0] + y * fr->light[l][1] + z * fr->light[l][2];
        const float nh = x * fr->half[l][0] + y * fr->half[l][1] + z * fr->half[l][2];
        if (nd > 0.0f) {
            diffuse += fr->kd * nd;
            if (nh > 0.0f)
                specular += fr->ks * power_of(sh->power, nh);
        }
    }
    table[i].diffuse = diffuse;
    table[i].specular = specular;
}

/* (Macros, not functions: the baseline's ABI has no 32-byte registers to
   pass them in.) */
#define V8F_SPLAT(x) ((v8f){(x), (x), (x), (x), (x), (x), (x), (x)})
/* where mask (all ones or zero a lane), x; elsewhere +0 */
#define V8F_WHERE(mask, x) ((v8f)((v8i)(x) & (mask)))

/*
 * Entries [first, end) of the table (end <= SHADE_NO_NORMAL), eight at a
 * time. The tests become masks: a light adds kd (n . l) where n . l > 0
 * and ks (n . h)^shininess where also n . h > 0, and +0 elsewhere, which
 * leaves a sum as it was; the power table is read in every lane (at 0
 * where unlit). So each lane is shade_one's arithmetic, to the bit.
 */
SW_INLINE void shade_entries(const shader *sh, shade_entry *table, uint32_t first, uint32_t end)
{
    const shade_frame *fr = &sh->frame;
    const float *power = sh->power;
    const v8i sign = (v8i)V8F_SPLAT(-0.0f), one = (v8i)V8F_SPLAT(1.0f);
    const v8f zero = V8F_SPLAT(0.0f), steps = V8F_SPLAT((float)SHADE_POWER);
    const v8f facing = V8F_SPLAT(-SHADE_FACING);
    const v8i last = {SHADE_POWER, SHADE_POWER, SHADE_POWER, SHADE_POWER,
                      SHADE_POWER, SHADE_POWER, SHADE_POWER, SHADE_POWER};
    uint32_t i = first, k;
    unsigned l;

    for (; i + 8 <= end; i += 8) {
        v8f nx, ny, nz, x, y, z, side, diffuse = V8F_SPLAT(fr->ka), specular = zero;
        memcpy(&nx, sh->normal[0] + i, sizeof(nx));
        memcpy(&ny, sh->normal[1] + i, sizeof(ny));
        memcpy(&nz, sh->normal[2] + i, sizeof(nz));
        side =
            (v8f)(one | (sign & (v8i)(nx * fr->view[0] + ny * fr->view[1] + nz * fr->view[2] <
                                      facing)));
        x = side * nx;
        y = side * ny;
        z = side * nz;
        for (l = 0; l < fr->nlights; l++) {
            const v8f nd = x * fr->light[l][0] + y * fr->light[l][1] + z * fr->light[l][2];
            const v8f nh = x * fr->half[l][0] + y * fr->half[l][1] + z * fr->half[l][2];
            const v8i front = nd > zero, lit = front & (nh > zero);
            const v8f f = V8F_WHERE(lit, nh) * steps;
            v8i at = __builtin_convertvector(f, v8i), inside;
            v8f lo, hi;
            inside = at < last;
            at = (at & inside) | (last & ~inside);
            for (k = 0; k < 8; k++) {
                lo[k] = power[at[k]];
                hi[k] = power[at[k] + 1];
            }
            diffuse += V8F_WHERE(front, fr->kd * nd);
            specular += V8F_WHERE(
                lit, fr->ks * (lo + (f - __builtin_convertvector(at, v8f)) * (hi - lo)));
        }
        for (k = 0; k < 8; k++) {
            table[i + k].diffuse = diffuse[k];
            table[i + k].specular = specular[k];
        }
    }
    for (; i < end; i++)
        shade_one(sh, table, i);
}

static void shade_entries_base(const shader *sh, shade_entry *table, uint32_t first,
                               uint32_t end)
{
    shade_entries(sh, table, first, end);
}

#if SW_HAVE_V3
SW_TARGET_V3 static void shade_entries_v3(const shader *sh, shade_entry *table, uint32_t first,
                                          uint32_t end)
{
    shade_entries(sh, table, first, end);
}
#endif

void shader_fill(const shader *sh, shade_entry *table, uint32_t first, uint32_t count,
                 sw_isa isa)
{
    const shade_frame *fr = &sh->frame;
    uint32_t i, end = first + count > SHADE_ENTRIES ? SHADE_ENTRIES : first + count;

    if (!fr->shading) {
        for (i = first; i < end; i++) {
            table[i].diffuse = 1.0f;
            table[i].specular = 0.0f;
        }
        return;
    }
    {
        const uint32_t lit_end = end < SHADE_NO_NORMAL ? end : SHADE_NO_NORMAL;
#if SW_HAVE_V3
        if (isa == SW_ISA_AVX2)
            shade_entries_v3(sh, table, first, lit_end);
        else
#endif
            shade_entries_base(sh, table, first, lit_end);
        (void)isa;
    }
    /* A voxel without a gradient (inside a uniform region) has no surface
       to light: it keeps its colour, as if lit head on, without a highlight. */
    if (end == SHADE_ENTRIES) {
        table[SHADE_NO_NORMAL].diffuse = fr->ka + fr->kd;
        table[SHADE_NO_NORMAL].specular = 0.0f;
    }
}
