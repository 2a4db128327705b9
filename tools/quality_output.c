/*
 * quality_output.c - what tools/quality writes besides its tables:
 * DIR/quality.csv, one value a line, and PNGs of the compared images and
 * of their errors.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quality.h"
#include "tool_util.h"

#define ERR_GAIN 8.0 /* error maps: 32/255 of error is full red */

void output_open(output *out, const char *dir)
{
    mkdir_p(dir);
    memset(out, 0, sizeof(*out));
    out->dir = dir;
    if (sw_context_create(NULL, &out->ctx) != SW_OK)
        die("cannot create a shearwarp context");
    snprintf(out->csv_path, sizeof(out->csv_path), "%s/quality.csv", dir);
    out->csv = fopen(out->csv_path, "w");
    if (out->csv == NULL)
        die("cannot create %s", out->csv_path);
    fprintf(out->csv, "table,scene,view,renderer,metric,value\n");
}

void output_close(output *out)
{
    if (fclose(out->csv) != 0)
        die("cannot write %s", out->csv_path);
    sw_context_destroy(out->ctx);
}

void output_csv(output *out, const char *table, const char *scene_name, const char *view,
                const char *renderer, const char *metric, double value)
{
    fprintf(out->csv, "%s,%s,%s,%s,%s,%.6g\n", table, scene_name, view, renderer, metric,
            value);
}

void output_png(output *out, const char *name, const uint8_t *rgba, uint32_t w, uint32_t h)
{
    char path[4200];
    snprintf(path, sizeof(path), "%s/%s.png", out->dir, name);
    if (sw_write_png(out->ctx, path, rgba, w, h, (size_t)w * 4, 0) != SW_OK)
        die("%s", sw_context_error(out->ctx));
}

static uint8_t byte_of(double v)
{
    return v <= 0.0 ? 0 : v >= 255.0 ? 255 : (uint8_t)lround(v);
}

/* A luminance image 0..255 as grey. */
void output_grey(output *out, const char *name, const double *lum, uint32_t w, uint32_t h)
{
    size_t i, n = (size_t)w * h;
    uint8_t *img = xmalloc(4 * n);
    for (i = 0; i < n; i++) {
        img[4 * i] = img[4 * i + 1] = img[4 * i + 2] = byte_of(lum[i]);
        img[4 * i + 3] = 255;
    }
    output_png(out, name, img, w, h);
    free(img);
}

/* got - want, ERR_GAIN times: red where too bright, blue where too dark,
   over a dim copy of want so the error can be placed on the object. */
void output_error(output *out, const char *name, const double *got, const double *want,
                  uint32_t w, uint32_t h)
{
    size_t i, n = (size_t)w * h;
    uint8_t *img = xmalloc(4 * n);
    for (i = 0; i < n; i++) {
        double e = (got[i] - want[i]) * ERR_GAIN, base = 0.25 * want[i];
        img[4 * i] = byte_of(base + (e > 0 ? e : 0));
        img[4 * i + 1] = byte_of(base);
        img[4 * i + 2] = byte_of(base + (e < 0 ? -e : 0));
        img[4 * i + 3] = 255;
    }
    output_png(out, name, img, w, h);
    free(img);
}
