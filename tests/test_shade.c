/*
 * test_shade.c - the shading table, which shade.c fills eight entries at a
 * time with the lights' tests as masks, against the obvious loop (one
 * entry at a time, branching on each test: the same float arithmetic, so
 * the same bits), and both against the Blinn-Phong formula in double
 * precision; for several lights, shininesses and views, blocks that start
 * and end anywhere (as the threads share them out), both instruction sets.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "cpu.h"
#include "shade.h"
#include "testctx.h"

/* x^n from the table as shade.c reads it: linearly between entries. */
static float table_power(const float *power, float x)
{
    float f = x * (float)SHADE_POWER;
    uint32_t i = (uint32_t)f;
    if (i >= SHADE_POWER)
        return power[SHADE_POWER];
    return power[i] + (f - (float)i) * (power[i + 1] - power[i]);
}

/* Entry i, one test at a time. */
static shade_entry obvious_entry(const shader *sh, uint32_t i)
{
    const shade_frame *fr = &sh->frame;
    shade_entry e;
    float x = sh->normal[0][i], y = sh->normal[1][i], z = sh->normal[2][i];
    unsigned l;
    if (x * fr->view[0] + y * fr->view[1] + z * fr->view[2] < -SHADE_FACING) {
        x = -1.0f * x;
        y = -1.0f * y;
        z = -1.0f * z;
    }
    e.diffuse = fr->ka;
    e.specular = 0.0f;
    for (l = 0; l < fr->nlights; l++) {
        float nd = x * fr->light[l][0] + y * fr->light[l][1] + z * fr->light[l][2];
        float nh = x * fr->half[l][0] + y * fr->half[l][1] + z * fr->half[l][2];
        if (nd > 0.0f) {
            e.diffuse += fr->kd * nd;
            if (nh > 0.0f)
                e.specular += fr->ks * table_power(sh->power, nh);
        }
    }
    return e;
}

/* The formula: two-sided Blinn-Phong of the eye-space normal. */
static void formula(const sw_render_options *o, const double to_eye[3][3], const float n[3],
                    double *diffuse, double *specular)
{
    double e[3], len;
    unsigned a, l;
    for (a = 0; a < 3; a++)
        e[a] = to_eye[a][0] * n[0] + to_eye[a][1] * n[1] + to_eye[a][2] * n[2];
    if (e[2] < -SHADE_FACING)
        for (a = 0; a < 3; a++)
            e[a] = -e[a];
    *diffuse = o->ambient;
    *specular = 0.0;
    for (l = 0; l < o->nlights; l++) {
        double li[3], h[3], nd, nh;
        len = sqrt(o->lights[l][0] * o->lights[l][0] + o->lights[l][1] * o->lights[l][1] +
                   o->lights[l][2] * o->lights[l][2]);
        for (a = 0; a < 3; a++)
            li[a] = o->lights[l][a] / len;
        h[0] = li[0];
        h[1] = li[1];
        h[2] = li[2] + 1.0;
        len = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
        nd = e[0] * li[0] + e[1] * li[1] + e[2] * li[2];
        nh = (e[0] * h[0] + e[1] * h[1] + e[2] * h[2]) / len;
        if (nd > 0.0) {
            *diffuse += o->diffuse * nd;
            if (nh > 0.0)
                *specular += o->specular * pow(nh, o->shininess);
        }
    }
}

/* A rotation by az about y, then el about x. */
static void rotation(double az, double el, double m[3][3])
{
    const double ca = cos(az), sa = sin(az), ce = cos(el), se = sin(el);
    const double r[3][3] = {{ca, 0.0, sa}, {se * sa, ce, -se * ca}, {-ce * sa, se, ce * ca}};
    memcpy(m, r, sizeof(r));
}

/* The table under test: shader_fill writes any table (each compositing
   thread has its own). */
static shade_entry table[SHADE_ENTRIES];

static void check_table(shader *sh, const sw_render_options *o, const double to_eye[3][3],
                        sw_isa isa)
{
    /* the whole table at once, as each thread fills it, and in blocks
       that end mid-vector */
    static const uint32_t block[] = {SHADE_ENTRIES, 1000, 7, 1};
    /* the table's linear interpolation: at most n (n - 1) / (8 P^2) for
       n >= 1 (shade.h); below 1 the root's steep start, h^n / 4 at most */
    const double p = SHADE_POWER, n = o->shininess;
    const double tol =
        o->specular * (n >= 1.0 ? n * (n - 1.0) / (8.0 * p * p) : pow(1.0 / p, n) / 4.0) + 1e-5;
    size_t b;
    uint32_t i;
    shader_prepare(sh, o, to_eye);
    for (b = 0; b < sizeof(block) / sizeof(block[0]); b++) {
        uint32_t first;
        memset(table, 0xff, SHADE_ENTRIES * sizeof(shade_entry));
        for (first = 0; first < SHADE_ENTRIES; first += block[b])
            shader_fill(sh, table, first, block[b], isa);
        for (i = 0; i < SHADE_NO_NORMAL; i++) {
            const shade_entry want = obvious_entry(sh, i);
            const float nrm[3] = {sh->normal[0][i], sh->normal[1][i], sh->normal[2][i]};
            double d, s;
            if (memcmp(&want, &table[i], sizeof(want)) != 0)
                fail_msg("entry %u (block %u, isa %d): %.9g %.9g, obvious loop %.9g %.9g", i,
                         block[b], (int)isa, table[i].diffuse, table[i].specular, want.diffuse,
                         want.specular);
            formula(o, to_eye, nrm, &d, &s);
            /* float dot products and the power table's interpolation */
            if (fabs(d - table[i].diffuse) > 1e-5 || fabs(s - table[i].specular) > tol)
                fail_msg("entry %u: %.7f %.7f, formula %.7f %.7f", i, table[i].diffuse,
                         table[i].specular, d, s);
        }
        assert_true(table[SHADE_NO_NORMAL].diffuse == (float)(o->ambient + o->diffuse));
        assert_true(table[SHADE_NO_NORMAL].specular == 0.0f);
    }
}

static void test_table_against_obvious_loop(void **state)
{
    static const double shininess[] = {10.0, 0.5, 64.0};
    shader sh;
    size_t s;
    int view;
    (void)state;
    assert_int_equal(shader_init(ctx, &sh), SW_OK);
    for (s = 0; s < sizeof(shininess) / sizeof(shininess[0]); s++)
        for (view = 0; view < 3; view++) {
            sw_render_options o;
            double to_eye[3][3];
            sw_render_options_init(&o);
            o.shading = 1;
            o.ambient = 0.18;
            o.diffuse = 0.35;
            o.specular = 0.39;
            o.shininess = shininess[s];
            /* one light, then three: one from behind, one not unit length */
            o.nlights = view == 0 ? 1 : 3;
            o.lights[0][0] = 0.3;
            o.lights[0][1] = 0.3;
            o.lights[0][2] = 1.0;
            o.lights[1][0] = -0.2;
            o.lights[1][1] = 0.5;
            o.lights[1][2] = -1.0;
            o.lights[2][0] = 4.0;
            o.lights[2][1] = -2.0;
            o.lights[2][2] = 1.0;
            rotation(0.4 + 1.1 * view, 0.35 - 0.5 * view, to_eye);
            check_table(&sh, &o, (const double(*)[3])to_eye, SW_ISA_BASELINE);
            if (cpu_has_avx2())
                check_table(&sh, &o, (const double(*)[3])to_eye, SW_ISA_AVX2);
        }
    shader_free(ctx, &sh);
}

/* Seen straight along an axis, many of the table's normals lie in the
   picture's plane; noise of 1e-12 in the view (a half turn's sine, a
   qform stored as float) must not flip the two-sided test for them: the
   table is the same, entry for entry, in both instruction sets. */
static void test_axis_view_ignores_rounding_noise(void **state)
{
    static const double exact[3][3] = {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}};
    static shade_entry noisy[SHADE_ENTRIES];
    double near[3][3];
    sw_render_options o;
    shader sh;
    int isa, flips_before = 0;
    uint32_t i;
    (void)state;
    memcpy(near, exact, sizeof(near));
    near[0][1] = 1e-12;
    near[2][0] = -1e-12;
    assert_int_equal(shader_init(ctx, &sh), SW_OK);
    sw_render_options_init(&o);
    for (isa = 0; isa < 2; isa++) {
        const sw_isa set = isa ? SW_ISA_AVX2 : SW_ISA_BASELINE;
        if (isa && !cpu_has_avx2())
            break;
        shader_prepare(&sh, &o, exact);
        shader_fill(&sh, table, 0, SHADE_ENTRIES, set);
        shader_prepare(&sh, &o, (const double(*)[3])near);
        shader_fill(&sh, noisy, 0, SHADE_ENTRIES, set);
        for (i = 0; i < SHADE_ENTRIES; i++)
            if (fabsf(table[i].diffuse - noisy[i].diffuse) > 1e-5f ||
                fabsf(table[i].specular - noisy[i].specular) > 1e-5f)
                fail_msg("entry %u: %g %g, with noise %g %g", i, table[i].diffuse,
                         table[i].specular, noisy[i].diffuse, noisy[i].specular);
    }
    /* and the case is real: entries whose normal is exactly in the plane */
    for (i = 0; i < SHADE_NO_NORMAL; i++)
        if (sh.normal[0][i] * exact[2][0] + sh.normal[1][i] * exact[2][1] +
                sh.normal[2][i] * exact[2][2] ==
            0.0f)
            flips_before++;
    assert_true(flips_before > 100);
    shader_free(ctx, &sh);
}

static void test_table_unshaded(void **state)
{
    sw_render_options o;
    double to_eye[3][3];
    shader sh;
    uint32_t i;
    (void)state;
    assert_int_equal(shader_init(ctx, &sh), SW_OK);
    sw_render_options_init(&o);
    o.shading = 0;
    rotation(0.3, 0.2, to_eye);
    shader_prepare(&sh, &o, (const double(*)[3])to_eye);
    memset(table, 0xff, SHADE_ENTRIES * sizeof(shade_entry));
    shader_fill(&sh, table, 0, SHADE_ENTRIES, cpu_resolve(SW_ISA_AUTO));
    for (i = 0; i < SHADE_ENTRIES; i++) {
        assert_true(table[i].diffuse == 1.0f);
        assert_true(table[i].specular == 0.0f);
    }
    shader_free(ctx, &sh);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table_against_obvious_loop),
        cmocka_unit_test(test_table_unshaded),
        cmocka_unit_test(test_axis_view_ignores_rounding_noise),
    };
    return cmocka_run_group_tests(tests, tu_context_setup, tu_context_teardown);
}
