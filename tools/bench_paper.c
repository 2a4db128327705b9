/*
 * bench_paper.c - the paper's experiment: the transparency ruler against
 * the float over operator on N x N x 40 slabs of the MRI, one thread,
 * beside the paper's own times.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "tool_util.h"

static const unsigned paper_sizes[5] = {256, 512, 768, 1024, 1280};
static const double paper_ruler_s[5] = {10.61, 19.81, 34.36, 53.81, 78.35};
static const double paper_float_s[5] = {13.53, 24.98, 43.19, 67.78, 99.15};

/* The results of one size. */
typedef struct paper_row {
    double ruler, flt, gain, maxdiff, over1;
} paper_row;

/* Size s: ruler and float renderers of one slab, timed in turns, their
   pictures compared; one line into csv. */
static paper_row paper_size(const config *c, const mri *m, const bench_look *l, unsigned s,
                            FILE *csv)
{
    static const int axial[3] = {0, 1, 2}, same[3] = {0, 0, 0};
    paper_row row;
    unsigned n = paper_sizes[s], i;
    volume v;
    side_sw r, f;
    side_options orl, ofl;
    double tr[MAX_VIEWS], tf[MAX_VIEWS], maxdiff = 0.0;
    size_t px = (size_t)n * n, over = 0, j;
    uint8_t *ir = xmalloc(px * 4), *iflt = xmalloc(px * 4);

    memset(&v, 0, sizeof(v));
    v.dims[0] = v.dims[1] = n;
    v.dims[2] = 40;
    v.data = xmalloc(px * 40);
    mri_resample(m, v.dims, (mri_longest(m) - 1) / (n - 1), axial, same, v.data);
    snprintf(v.name, sizeof(v.name), "%ux%ux40", n, n);

    side_sw_options(l, 1, SW_COMPOSITE_RULER, &orl);
    side_sw_options(l, 1, SW_COMPOSITE_FLOAT, &ofl);
    side_sw_init(&r, &v, l);
    side_sw_init(&f, &v, l);
    side_sw_prep(&r, &orl);
    side_sw_prep(&f, &ofl);
    for (i = 0; i < WARMUP_VIEWS; i++) {
        side_sw_frame(&r, 90.0 * i + 5, c->elevation, n, n, ir);
        side_sw_frame(&f, 90.0 * i + 5, c->elevation, n, n, iflt);
    }
    for (i = 0; i < c->views; i++) {
        double az = 360.0 * i / c->views;
        if (i % 2 == 0) {
            tr[i] = side_sw_frame(&r, az, c->elevation, n, n, ir);
            tf[i] = side_sw_frame(&f, az, c->elevation, n, n, iflt);
        } else {
            tf[i] = side_sw_frame(&f, az, c->elevation, n, n, iflt);
            tr[i] = side_sw_frame(&r, az, c->elevation, n, n, ir);
        }
        for (j = 0; j < px * 4; j++) {
            int d = abs((int)ir[j] - (int)iflt[j]);
            if (j % 4 == 3)
                continue;
            if (d > maxdiff)
                maxdiff = d;
            over += d > 1;
        }
        if (c->write_png && i == 1) {
            char p2[4200];
            snprintf(p2, sizeof(p2), "%s/paper_%u_ruler.png", c->out, n);
            sw_write_png(r.ctx, p2, ir, n, n, (size_t)n * 4, 0);
            snprintf(p2, sizeof(p2), "%s/paper_%u_float.png", c->out, n);
            sw_write_png(f.ctx, p2, iflt, n, n, (size_t)n * 4, 0);
        }
    }
    row.ruler = stats_spread(tr, c->views).median / 1e3;
    row.flt = stats_spread(tf, c->views).median / 1e3;
    row.gain = 100.0 * (row.flt - row.ruler) / row.flt;
    row.maxdiff = maxdiff;
    row.over1 = 100.0 * over / (3.0 * px * c->views);
    fprintf(csv, "%s,%.6f,%.6f,%.2f,%g,%.4f,%.2f,%.2f,%.2f\n", v.name, row.ruler, row.flt,
            row.gain, maxdiff, row.over1, paper_ruler_s[s], paper_float_s[s],
            100.0 * (paper_float_s[s] - paper_ruler_s[s]) / paper_float_s[s]);
    printf("  %ux%ux40 done: ruler %.4f s, float %.4f s\n", n, n, row.ruler, row.flt);
    fflush(stdout);
    side_sw_free(&r);
    side_sw_free(&f);
    free(v.data);
    free(ir);
    free(iflt);
    return row;
}

/* The table: each size a column, the paper's times beside ours. */
static void paper_print(const paper_row row[5], int worst_ok)
{
    unsigned s;
    printf("\n%-28s", "volume");
    for (s = 0; s < 5; s++) {
        char name[32];
        snprintf(name, sizeof(name), "%ux%ux40", paper_sizes[s], paper_sizes[s]);
        printf(" %13s", name);
    }
    printf("\n%-28s", "ruler, shearwarp (s)");
    for (s = 0; s < 5; s++)
        printf(" %13.4f", row[s].ruler);
    printf("\n%-28s", "float, shearwarp (s)");
    for (s = 0; s < 5; s++)
        printf(" %13.4f", row[s].flt);
    printf("\n%-28s", "gain, shearwarp");
    for (s = 0; s < 5; s++)
        printf(" %12.2f%%", row[s].gain);
    printf("\n%-28s", "ruler/float speed, shearwarp");
    for (s = 0; s < 5; s++)
        printf(" %12.2fx", row[s].flt / row[s].ruler);
    printf("\n%-28s", "max |ruler-float| (/255)");
    for (s = 0; s < 5; s++)
        printf(" %13g", row[s].maxdiff);
    printf("\n%-28s", "channels differing > 1 (%)");
    for (s = 0; s < 5; s++)
        printf(" %13.4f", row[s].over1);
    printf("\n%-28s", "colour-ruler, paper (s)");
    for (s = 0; s < 5; s++)
        printf(" %13.2f", paper_ruler_s[s]);
    printf("\n%-28s", "original, paper (s)");
    for (s = 0; s < 5; s++)
        printf(" %13.2f", paper_float_s[s]);
    printf("\n%-28s", "gain, paper");
    for (s = 0; s < 5; s++)
        printf(" %12.2f%%", 100.0 * (paper_float_s[s] - paper_ruler_s[s]) / paper_float_s[s]);
    printf("\n(gain = (float - ruler) / float, as the paper's numbers give it; "
           "images %s within 1/255)\n",
           worst_ok ? "ARE" : "are NOT");
}

void paper_run(const config *c, const mri *m)
{
    FILE *csv;
    char path[4200];
    unsigned s;
    bench_look l = look_mri();
    int worst_ok = 1;
    paper_row row[5];

    look_override(c, &l);
    snprintf(path, sizeof(path), "%s/paper.csv", c->out);
    csv = fopen(path, "w");
    if (csv == NULL)
        die("cannot create %s", path);
    fprintf(csv, "volume,ruler_median_s,float_median_s,gain_percent,max_diff_255,"
                 "pixels_over_1_percent,paper_ruler_s,paper_float_s,paper_gain_percent\n");
    printf("paper experiment: 40 axial slices of Colin27 (ch2better) about its middle,\n"
           "each resampled trilinearly to NxN, slices as far apart as pixels (cubic\n"
           "voxels); MRI look (min voxel opacity %g, max ray opacity %g); image NxN;\n"
           "%u views, azimuth 0..360, elevation %g; 1 thread; ruler and float\n"
           "alternate frame by frame after a warm-up.\n",
           l.min_opacity, l.max_opacity, c->views, c->elevation);
    fflush(stdout);
    for (s = 0; s < 5; s++) {
        row[s] = paper_size(c, m, &l, s, csv);
        if (row[s].maxdiff > 1.0)
            worst_ok = 0;
    }
    fclose(csv);
    paper_print(row, worst_ok);
    printf("wrote %s\n", path);
}
