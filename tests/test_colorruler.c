/*
 * test_colorruler.c - the colour ruler (equation 15): its arithmetic on
 * long rays against double-precision compositing within the bound of
 * ruler.c, whole frames against the transparency-ruler and float paths,
 * label volumes, and rulerdump's tables read back.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ruler.h"
#include "scenes.h"
#include "shearwarp_ruler.h"
#include "testctx.h"
#include "testutil.h"

/* ---- rays ------------------------------------------------------------------------ */

static int to8(double v)
{
    v = v < 0 ? 0 : v > 1 ? 1 : v;
    return (int)floor(v * 255.0 + 0.5);
}

/* Composite a ray of materials m[0..n-1] at distance d three ways: exactly
   in double, with the colour ruler's arithmetic as composite_color.c does
   it, and with the transparency ruler read at the nearest mark. Returns
   the largest colour error of each (0..1) and checks the 8-bit outputs. */
static void ray(const double *alpha, const float *rgb, uint32_t nm, const uint32_t *m,
                uint32_t n, double d, double *err_color, double *err_ruler)
{
    sw_ruler_params p;
    ruler r;
    color_ruler cr;
    double exact[3] = {0, 0, 0}, T = 1.0;
    float col[4] = {0, 0, 0, 0}, tr[4] = {0, 0, 0, 0};
    uint32_t a = 0, b = 0, i, c, opaque;
    int done_c = 0, done_t = 0;

    sw_ruler_params_init(&p);
    p.min_transparency = 1.0 / 4096;
    assert_int_equal(ruler_build_params(ctx, &r, &p, alpha, nm), SW_OK);
    memset(&cr, 0, sizeof(cr));
    assert_int_equal(color_ruler_build(ctx, &r, rgb, alpha, nm, d, &cr), SW_OK);
    opaque = ruler_opaque_ticks(&r);
    for (i = 0; i < n; i++) {
        uint32_t j = m[i], S = cr.ticks[j];
        double o = -expm1(d * log1p(-alpha[j]));
        for (c = 0; c < 3; c++)
            exact[c] += rgb[3 * j + c] * T * o;
        T *= 1.0 - o;
        if (!done_c) {
            const float *e =
                cr.table +
                ((size_t)((a + (1u << (cr.row_shift - 1))) >> cr.row_shift) * nm + j) * 4;
            for (c = 0; c < 4; c++)
                col[c] += e[c];
            a += S;
            if (a >= opaque) {
                float rest = 1.0f - col[3];
                for (c = 0; c < 3; c++)
                    col[c] += rgb[3 * j + c] * rest;
                done_c = 1;
            }
        }
        if (!done_t) {
            float w =
                ruler_at_ticks(&r, b) *
                (S >= opaque ? 1.0f : (float)-expm1(-r.mark * ldexp(S, -(int)r.frac_bits)));
            for (c = 0; c < 3; c++)
                tr[c] += rgb[3 * j + c] * w;
            b += S;
            if (b >= opaque)
                done_t = 1;
        }
    }
    *err_color = *err_ruler = 0;
    for (c = 0; c < 3; c++) {
        double e1 = fabs(col[c] - exact[c]), e2 = fabs(tr[c] - exact[c]);
        if (e1 > *err_color)
            *err_color = e1;
        if (e2 > *err_ruler)
            *err_ruler = e2;
        assert_true(abs(to8(col[c]) - to8(exact[c])) <= 1);
        assert_true(abs(to8(tr[c]) - to8(exact[c])) <= 1);
    }
    color_ruler_free(ctx, &cr);
    ruler_free(ctx, &r);
}

static void test_long_rays_within_the_bound(void **state)
{
    /* 1024 samples, the default parameters: random materials and
       distances, and the worst patterns for accumulation (one faint
       material all along the ray, whose step sits near half a tick) */
    enum { NM = 12, N = 1024 };
    double alpha[NM], worst_c = 0, worst_t = 0, bound_c, bound_t;
    float rgb[3 * NM];
    uint32_t m[N], i, trial;
    sw_ruler_params p;
    sw_ruler_errors e;
    ruler r;
    (void)state;
    srand(11);
    for (trial = 0; trial < 300; trial++) {
        double d = 1.0 + 0.8 * rand() / (double)RAND_MAX, ec, et;
        uint32_t k;
        for (k = 0; k < NM; k++) {
            alpha[k] = k == 0 ? 0.0005 + 0.004 * rand() / (double)RAND_MAX
                              : pow(rand() / (double)RAND_MAX, 3.0) * 0.6 + 1e-4;
            rgb[3 * k] = (float)(rand() / (double)RAND_MAX);
            rgb[3 * k + 1] = (float)(rand() / (double)RAND_MAX);
            rgb[3 * k + 2] = (float)(rand() / (double)RAND_MAX);
        }
        for (i = 0; i < N; i++)
            m[i] = trial % 3 == 0   ? 0
                   : trial % 3 == 1 ? (uint32_t)rand() % NM
                                    : (i % 7 ? 0 : (uint32_t)rand() % NM);
        ray(alpha, rgb, NM, m, N, d, &ec, &et);
        if (ec > worst_c)
            worst_c = ec;
        if (et > worst_t)
            worst_t = et;
        sw_ruler_params_init(&p);
        assert_int_equal(ruler_build_params(ctx, &r, &p, alpha, NM), SW_OK);
        ruler_errors(&r, N, ruler_color_rows(&r), &e);
        assert_true(ec <= e.ray_color_ruler);
        assert_true(et <= e.ray_color);
        ruler_free(ctx, &r);
    }
    /* and the bound itself is below 1/255 for the coarsest mark allowed */
    memset(&r, 0, sizeof(r));
    r.mark = RULER_MAX_MARK;
    r.frac_bits = RULER_FRAC_BITS;
    r.min_transparency = 1.0 / 4096;
    ruler_errors(&r, N, ruler_color_rows(&r), &e);
    bound_c = e.ray_color_ruler;
    bound_t = e.ray_color;
    print_message("1024-sample rays: colour ruler worst %.2e (bound %.2e), transparency "
                  "ruler worst %.2e (bound %.2e), in 0..1\n",
                  worst_c, bound_c, worst_t, bound_t);
    assert_true(bound_c < 1.0 / 255 && bound_t < 1.0 / 255);
}

/* ---- frames ------------------------------------------------------------------------- */

typedef struct diff {
    int max;
    double mean;
} diff;

static diff compare(const uint8_t *a, const uint8_t *b, size_t n)
{
    diff d = {0, 0.0};
    size_t i;
    for (i = 0; i < 4 * n; i++) {
        int e = abs((int)a[i] - (int)b[i]);
        if (e > d.max)
            d.max = e;
        d.mean += e;
    }
    d.mean /= 4.0 * n;
    return d;
}

/* Separate balls of constant value (or label) 1..3 with hard edges: the
   classes never mix, so classification before and after interpolation
   agree and the paths differ by their arithmetic only. */
static sw_volume *balls(uint32_t n, int scale)
{
    static const double b[3][4] = {
        {0.3, 0.35, 0.4, 0.18}, {0.72, 0.6, 0.45, 0.16}, {0.45, 0.75, 0.7, 0.12}};
    sw_volume_desc d;
    sw_volume *vol;
    uint8_t *data = calloc((size_t)n * n * n, 1);
    uint32_t x, y, z, k;
    size_t i = 0;
    for (z = 0; z < n; z++)
        for (y = 0; y < n; y++)
            for (x = 0; x < n; x++, i++)
                for (k = 0; k < 3; k++) {
                    double dx = x / (double)n - b[k][0], dy = y / (double)n - b[k][1],
                           dz = z / (double)n - b[k][2];
                    if (dx * dx + dy * dy + dz * dz < b[k][3] * b[k][3])
                        data[i] = (uint8_t)((k + 1) * scale);
                }
    sw_volume_desc_init(&d);
    d.dims[0] = d.dims[1] = d.dims[2] = n;
    assert_int_equal(sw_volume_create(ctx, &d, data, &vol), SW_OK);
    free(data);
    return vol;
}

static uint8_t *frame(sw_renderer *r, double az, double el, uint32_t w)
{
    sw_view v;
    uint8_t *img = malloc((size_t)w * w * 4);
    sw_view_init(&v);
    v.azimuth = az;
    v.elevation = el;
    assert_int_equal(sw_render(r, &v, w, w, img, (size_t)w * 4), SW_OK);
    return img;
}

/* Render a frame and check which path ran. */
static void check_path(sw_renderer *r, uint32_t w, sw_composite want)
{
    sw_stats st;
    free(frame(r, 20, 10, w));
    sw_renderer_get_stats(r, &st);
    assert_int_equal(st.composite, want);
}

static void three_paths(const sw_volume *vol, const sw_transfer *tf, const sw_labels *lab,
                        int shading, double az, double el, int max_ruler, int max_float)
{
    static const sw_composite modes[3] = {SW_COMPOSITE_COLOR_RULER, SW_COMPOSITE_RULER,
                                          SW_COMPOSITE_FLOAT};
    uint8_t *img[3];
    sw_stats st;
    diff d1, d2, d3;
    int i;
    for (i = 0; i < 3; i++) {
        sc_options o;
        sw_renderer *r;
        sc_options_init(&o);
        o.frame.shading = shading;
        o.made_for.composite = o.frame.composite = modes[i];
        /* the colour ruler samples once a slice: the others too, so that
           the paths alone differ */
        o.frame.slice_samples = 1;
        if (lab)
            assert_int_equal(sc_create_labels(ctx, vol, lab, &o, &r), SW_OK);
        else
            assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_OK);
        img[i] = frame(r, az, el, 112);
        sw_renderer_get_stats(r, &st);
        assert_int_equal(st.composite, modes[i]);
        sw_renderer_destroy(r);
    }
    d1 = compare(img[0], img[1], 112 * 112);
    d2 = compare(img[0], img[2], 112 * 112);
    d3 = compare(img[1], img[2], 112 * 112);
    print_message("%s shading %d az %5.1f el %5.1f: colour ruler vs ruler max %d mean %.3f, "
                  "vs float max %d mean %.3f; ruler vs float max %d (/255)\n",
                  lab ? "labels" : "scalar", shading, az, el, d1.max, d1.mean, d2.max, d2.mean,
                  d3.max);
    assert_true(d1.max <= max_ruler);
    assert_true(d2.max <= max_float);
    /* labels: at their edges only (measured mean 0.17-0.18 along an axis,
       0.20 oblique) */
    if (lab != NULL)
        assert_true(d1.mean <= 0.5 && d2.mean <= 0.5);
    /* the two paths that blend the same samples: within 1/255 always */
    assert_true(d3.max <= 1);
    for (i = 0; i < 3; i++)
        free(img[i]);
}

static sw_transfer *balls_tf(void)
{
    sw_transfer *tf;
    assert_int_equal(sw_transfer_create(ctx, &tf), SW_OK);
    assert_int_equal(sw_transfer_parse(tf,
                                       "opacity 0 0\nopacity 60 0.05\nopacity 120 0.3\n"
                                       "opacity 180 0.02\ncolor 60 1 0.5 0.2\n"
                                       "color 120 0.3 0.8 1\ncolor 180 0.9 0.9 0.3\n",
                                       strlen("opacity 0 0\nopacity 60 0.05\n"
                                              "opacity 120 0.3\nopacity 180 0.02\n"
                                              "color 60 1 0.5 0.2\ncolor 120 0.3 0.8 1\n"
                                              "color 180 0.9 0.9 0.3\n"),
                                       "balls.tf"),
                     SW_OK);
    return tf;
}

static void test_scalar_paths_agree(void **state)
{
    sw_volume *vol = balls(64, 60);
    sw_transfer *tf = balls_tf();
    static const double views[][2] = {{0, 0}, {30, 10}, {47, -20}, {120, 60}};
    int s, i;
    (void)state;
    /* all three paths within 1/255 of each other: the transparency ruler
       accumulates in ticks (composite.c), so its rounding no longer adds
       up along a ray */
    for (s = 0; s <= 1; s++)
        for (i = 0; i < 4; i++)
            three_paths(vol, tf, NULL, s, views[i][0], views[i][1], 1, 1);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

static void test_label_paths(void **state)
{
    static const char lut[] = "0 clear 0 0 0 0\n1 a 255 128 50 20\n2 b 70 200 255 80\n"
                              "3 c 230 230 80 5\n";
    sw_volume *vol = balls(64, 1);
    sw_labels *lab;
    (void)state;
    assert_int_equal(sw_labels_parse(ctx, lut, strlen(lut), "lut", &lab), SW_OK);
    /* nearest-neighbour labels against blended ones: they differ where
       labels meet. Along an axis too, since the intermediate pixels sit
       0.08 voxel off the grid (factor.c: SAMPLE_PHASE), so the blend
       takes 0.08 of each neighbour; elsewhere within 1/255 (the mean) */
    three_paths(vol, NULL, lab, 0, 0, 0, 255, 255);
    three_paths(vol, NULL, lab, 1, 0, 0, 255, 255);
    three_paths(vol, NULL, lab, 0, 35, 20, 255, 255);
    sw_labels_destroy(lab);
    sw_volume_destroy(vol);
}

static void test_auto_picks_the_colour_ruler_for_labels(void **state)
{
    static const char lut[] = "1 a 255 128 50 60\n2 b 70 200 255 80\n";
    sw_volume *vol = balls(32, 1);
    sw_transfer *tf = balls_tf();
    sw_labels *lab;
    sc_options o;
    sw_renderer *r;
    const sw_ruler *ru;
    sw_ruler_info in;
    sw_stats st;
    uint8_t *img;
    (void)state;
    assert_int_equal(sw_labels_parse(ctx, lut, strlen(lut), "lut", &lab), SW_OK);
    sc_options_init(&o);
    assert_int_equal(o.frame.composite, SW_COMPOSITE_AUTO);
    assert_int_equal(sc_create_labels(ctx, vol, lab, &o, &r), SW_OK);
    free(frame(r, 20, 10, 64));
    sw_renderer_get_stats(r, &st);
    assert_int_equal(st.composite, SW_COMPOSITE_COLOR_RULER);
    assert_int_equal(sw_renderer_get_ruler(r, &ru), SW_OK);
    sw_ruler_get_info(ru, &in);
    assert_int_equal(in.materials, 2);
    assert_true(in.color_rows > 0 && sw_ruler_color_table(ru) != NULL);
    sw_renderer_destroy(r);
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_OK);
    img = frame(r, 20, 10, 64);
    free(img);
    sw_renderer_get_stats(r, &st);
    assert_int_equal(st.composite, SW_COMPOSITE_RULER);
    sw_renderer_destroy(r);
    sw_labels_destroy(lab);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* A scalar renderer made for another path stores palette rows, not
   classes, so it refuses to switch to the colour ruler later, and says so;
   one made with the colour ruler switches both ways and renders alike. */
static void test_colour_ruler_is_chosen_at_creation(void **state)
{
    sw_volume *vol = balls(32, 60);
    sw_transfer *tf = balls_tf();
    sc_options o;
    sw_renderer *r;
    sw_stats st;
    uint8_t *a, *b;
    (void)state;
    sc_options_init(&o);
    o.made_for.composite = o.frame.composite = SW_COMPOSITE_RULER;
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_OK);
    o.frame.composite = SW_COMPOSITE_COLOR_RULER;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_ERR_INVALID);
    assert_non_null(strstr(sw_context_error(ctx), "colour ruler"));
    o.frame.composite = SW_COMPOSITE_FLOAT;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_OK);
    a = frame(r, 20, 10, 64);
    sw_renderer_destroy(r);

    o.made_for.composite = o.frame.composite = SW_COMPOSITE_COLOR_RULER;
    assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_OK);
    o.frame.composite = SW_COMPOSITE_FLOAT;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_OK);
    b = frame(r, 20, 10, 64);
    sw_renderer_get_stats(r, &st);
    assert_int_equal(st.composite, SW_COMPOSITE_FLOAT);
    /* classes as the palette, or the distinct colours: the same picture */
    assert_memory_equal(a, b, 64 * 64 * 4);
    o.frame.composite = SW_COMPOSITE_COLOR_RULER;
    assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_OK);
    check_path(r, 64, SW_COMPOSITE_COLOR_RULER);
    free(a);
    free(b);
    sw_renderer_destroy(r);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* The colour ruler has one sample a slice on the voxel grid: asked for
   with either quality option it is refused, and auto takes the
   transparency ruler instead, for labels too. */
static void test_colour_ruler_and_quality_options(void **state)
{
    static const char lut[] = "1 a 255 128 50 60\n2 b 70 200 255 80\n";
    sw_volume *vol = balls(32, 1);
    sw_transfer *tf = balls_tf();
    sw_labels *lab;
    sc_options o;
    sw_renderer *r;
    unsigned q;
    (void)state;
    assert_int_equal(sw_labels_parse(ctx, lut, strlen(lut), "lut", &lab), SW_OK);
    for (q = 0; q < 2; q++) {
        sc_options_init(&o);
        o.made_for.composite = o.frame.composite = SW_COMPOSITE_COLOR_RULER;
        o.frame.supersample = q == 0 ? 2 : 1;
        o.frame.slice_samples = q == 1 ? 2 : 1;
        assert_int_equal(sc_create(ctx, vol, tf, &o, &r), SW_ERR_UNSUPPORTED);
        assert_non_null(strstr(sw_context_error(ctx), "colour ruler"));
        o.made_for.composite = o.frame.composite = SW_COMPOSITE_AUTO;
        assert_int_equal(sc_create_labels(ctx, vol, lab, &o, &r), SW_OK);
        check_path(r, 48, SW_COMPOSITE_RULER);
        /* back to one sample a slice: auto is the colour ruler again */
        o.frame.supersample = o.frame.slice_samples = 1;
        assert_int_equal(sw_renderer_set_options(r, &o.frame), SW_OK);
        check_path(r, 48, SW_COMPOSITE_COLOR_RULER);
        sw_renderer_destroy(r);
    }
    sw_labels_destroy(lab);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
}

/* ---- rulerdump ------------------------------------------------------------------------ */

static char *dump(const char *fmt, const char *range)
{
    static char bin[4096];
    char *argv[12], *out, *err;
    int n = 0;
    snprintf(bin, sizeof(bin), "%s", tu_build_path("rulerdump"));
    argv[n++] = bin;
    argv[n++] = (char *)"--opacities";
    argv[n++] = (char *)"0.01,0.2,0.5,1";
    argv[n++] = (char *)fmt;
    argv[n++] = (char *)"--range";
    argv[n++] = (char *)range;
    argv[n] = NULL;
    assert_int_equal(tu_run(argv, &out, &err), 0);
    free(err);
    return out;
}

static void test_rulerdump_reads_back(void **state)
{
    static const double op[4] = {0.01, 0.2, 0.5, 1.0};
    static const double white[12] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
    sw_ruler *r;
    sw_ruler_info in;
    const float *R, *C;
    char *csv, *json, *line, *p;
    long rows = 0, marks = 0, mats = 0, cells = 0;
    (void)state;
    assert_int_equal(sw_ruler_create(ctx, NULL, op, white, 4, &r), SW_OK);
    sw_ruler_get_info(r, &in);
    R = sw_ruler_table(r);
    C = sw_ruler_color_table(r);

    csv = dump("--csv", "0:40");
    for (line = strtok(csv, "\n"); line; line = strtok(NULL, "\n")) {
        long k, row, mark, j;
        double v, e[4], opacity, se, s, so, rgb[3];
        unsigned units;
        char name[64];
        if (sscanf(line, "ruler,%ld,%lf", &k, &v) == 2) {
            assert_true((float)v == R[k]);
            marks++;
        } else if (sscanf(line, "color,%ld,%ld,%ld,%lf,%lf,%lf,%lf", &row, &mark, &j, &e[0],
                          &e[1], &e[2], &e[3]) == 7) {
            int c;
            for (c = 0; c < 4; c++)
                assert_true((float)e[c] == C[((size_t)row * 4 + j) * 4 + c]);
            assert_int_equal(mark, row * (long)in.color_row_marks);
            cells++;
        } else if (sscanf(line, "material,%ld,%63[^,],%lf,%lf,%lf,%u,%lf,%lf,%lf,%lf", &j, name,
                          &opacity, &se, &s, &units, &so, &rgb[0], &rgb[1], &rgb[2]) == 10) {
            assert_true(opacity == op[j]);
            assert_true(s == sw_ruler_step(r, (size_t)j));
            assert_int_equal(units, sw_ruler_step_units(r, (size_t)j));
            mats++;
        } else if (strncmp(line, "summary,length,", 15) == 0) {
            assert_int_equal(atol(line + 15), in.length);
        }
    }
    assert_int_equal(marks, 41);
    assert_int_equal(mats, 4);
    assert_int_equal(cells, 41 * 4);
    free(csv);

    json = dump("--json", "3:9");
    p = strstr(json, "\"ruler\":[");
    assert_non_null(p);
    p += 9;
    while (*p == '[') {
        long k;
        double v;
        int used;
        assert_int_equal(sscanf(p, "[%ld,%lf]%n", &k, &v, &used), 2);
        assert_true((float)v == R[k]);
        rows++;
        p += used;
        if (*p == ',')
            p++;
    }
    assert_int_equal(rows, 7);
    p = strstr(json, "\"row\":5,");
    assert_non_null(p);
    p = strstr(p, "\"entries\":[[");
    assert_non_null(p);
    {
        double e[4];
        assert_int_equal(sscanf(p + 12, "%lf,%lf,%lf,%lf", &e[0], &e[1], &e[2], &e[3]), 4);
        assert_true((float)e[0] == C[(5 * 4 + 0) * 4 + 0] && (float)e[3] == C[(5 * 4) * 4 + 3]);
    }
    free(json);
    sw_ruler_destroy(r);
}

/* A bad item is named in the message: the message is printed from the
   copy of the argument that load_materials splits, so it must still be
   alive when the error is written. */
static void test_rulerdump_names_a_bad_opacity(void **state)
{
    static const char *const cases[][2] = {
        {"nan", "'nan' is not a number"},   {"1.5", "'1.5' is not a number"},
        {"-0.1", "'-0.1' is not a number"}, {"0.25,-0.1", "'-0.1' is not a number"},
        {"0.5,,1", "'' is not a number"},   {"0.5,1,", "'' is not a number"},
    };
    static char bin[4096];
    size_t i;
    (void)state;
    snprintf(bin, sizeof(bin), "%s", tu_build_path("rulerdump"));
    for (i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
        char *argv[4], *out, *err;
        argv[0] = bin;
        argv[1] = (char *)"--opacities";
        argv[2] = (char *)cases[i][0];
        argv[3] = NULL;
        assert_int_equal(tu_run(argv, &out, &err), 64);
        if (strstr(err, cases[i][1]) == NULL)
            fail_msg("--opacities %s: want \"%s\" in:\n%s", cases[i][0], cases[i][1], err);
        free(out);
        free(err);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_long_rays_within_the_bound),
        cmocka_unit_test(test_scalar_paths_agree),
        cmocka_unit_test(test_label_paths),
        cmocka_unit_test(test_auto_picks_the_colour_ruler_for_labels),
        cmocka_unit_test(test_colour_ruler_is_chosen_at_creation),
        cmocka_unit_test(test_colour_ruler_and_quality_options),
        cmocka_unit_test(test_rulerdump_reads_back),
        cmocka_unit_test(test_rulerdump_names_a_bad_opacity),
    };
    return cmocka_run_group_tests_name("colorruler", tests, tu_context_setup,
                                       tu_context_teardown);
}
