/*
 * bench_project.c - bench --projections: the value projections' frame
 * times against compositing on the same renderer, views and image.
 *
 * One renderer of the MRI's 256^3 cube, made with its values and the
 * bench's look, draws a turn of views at 512x512 in each mode: composite
 * as the bench's shearwarp row draws it (one sample a slice, bilinear
 * warp), composite with the library's default frame options, and MIP,
 * MinIP, the mean and the X-ray with the same defaults. The modes take
 * turns view by view, the order rotating, so that none gets a warmer
 * cache or a quieter spell; each row is the median over the views, and
 * the ratio of MIP to each composite row is the median of the per-view
 * ratios. On one thread and on two.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "tool_util.h"

#define PROJECT_MODES 6
#define PROJECT_SIZE 512

static const char *const mode_names[PROJECT_MODES] = {
    "composite (bench)", "composite (default)", "mip", "minip", "mean", "xray"};

static void frame_options(const side_options *bench_row, unsigned m, unsigned threads,
                          sw_render_options *o)
{
    if (m == 0) {
        *o = bench_row->frame;
    } else {
        sw_render_options_init(o);
        o->projection = m == 1   ? SW_PROJECTION_COMPOSITE
                        : m == 2 ? SW_PROJECTION_MIP
                        : m == 3 ? SW_PROJECTION_MINIP
                        : m == 4 ? SW_PROJECTION_MEAN
                                 : SW_PROJECTION_XRAY;
    }
    o->threads = threads;
}

void project_run(const config *c, const mri *m)
{
    static double ms[PROJECT_MODES][MAX_VIEWS], ratio[2][MAX_VIEWS];
    const size_t pixels = (size_t)PROJECT_SIZE * PROJECT_SIZE;
    uint8_t *rgba = malloc(pixels * 4);
    bench_look l = look_mri();
    side_options so;
    side_sw s;
    volume v;
    unsigned threads, i, k;
    double prep;

    if (rgba == NULL)
        die("out of memory");
    memset(&v, 0, sizeof(v));
    volume_mri_cube(m, 256, &v);
    look_override(c, &l);
    side_sw_init(&s, &v, &l);
    side_sw_options(&l, 0, SW_COMPOSITE_AUTO, &so);
    so.made_for.values = 1;
    prep = side_sw_prep(&s, &so);
    printf("value projections against compositing: %s, %ux%u, %u views at elevation %g; "
           "prep with values %.0f ms\n",
           v.name, PROJECT_SIZE, PROJECT_SIZE, c->views, c->elevation, prep);
    printf("%-22s %8s %10s %10s %10s\n", "mode", "threads", "median ms", "p10 ms", "p90 ms");
    for (threads = 1; threads <= 2; threads++) {
        for (i = 0; i < WARMUP_VIEWS + c->views; i++) {
            const double az = 360.0 * (i % c->views) / c->views;
            for (k = 0; k < PROJECT_MODES; k++) {
                const unsigned mode = (k + i) % PROJECT_MODES;
                sw_render_options o;
                double t;
                frame_options(&so, mode, threads, &o);
                side_check(s.ctx, sw_renderer_set_options(s.r, &o), "options");
                t = side_sw_frame(&s, az, c->elevation, PROJECT_SIZE, PROJECT_SIZE, rgba);
                if (i >= WARMUP_VIEWS)
                    ms[mode][i - WARMUP_VIEWS] = t;
            }
        }
        for (i = 0; i < c->views; i++) {
            ratio[0][i] = ms[2][i] / ms[0][i];
            ratio[1][i] = ms[2][i] / ms[1][i];
        }
        for (k = 0; k < PROJECT_MODES; k++) {
            const spread sp = stats_spread(ms[k], c->views);
            printf("%-22s %8u %10.2f %10.2f %10.2f\n", mode_names[k], threads, sp.median,
                   sp.p10, sp.p90);
        }
        printf("mip / composite (bench) %.2f, mip / composite (default) %.2f (medians of "
               "per-view ratios, %u thread%s)\n",
               stats_median(ratio[0], c->views), stats_median(ratio[1], c->views), threads,
               threads > 1 ? "s" : "");
    }
    side_sw_free(&s);
    free(v.data);
    free(rgba);
}
