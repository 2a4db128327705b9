/*
 * shearwarp_stats.c - --stats: the run's timings and sizes as one JSON
 * object, or with --stats-per-frame one object a frame (JSON lines),
 * written under the rule of the images: whole or not at all.
 */
#include <stdlib.h>
#include <string.h>

#include "shearwarp_cli.h"

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The --composite name of the path a frame took. */
static const char *composite_name(sw_composite c)
{
    switch (c) {
    case SW_COMPOSITE_RULER:
        return "ruler";
    case SW_COMPOSITE_FLOAT:
        return "float";
    case SW_COMPOSITE_COLOR_RULER:
        return "color-ruler";
    case SW_COMPOSITE_PREINTEGRATED:
        return "preintegrated";
    case SW_COMPOSITE_AUTO:
        return "auto";
    }
    return "ruler";
}

/* The --isa name of an instruction set. */
static const char *isa_name(sw_isa isa)
{
    switch (isa) {
    case SW_ISA_BASELINE:
        return "baseline";
    case SW_ISA_AVX2:
        return "avx2";
    case SW_ISA_AUTO:
        return "auto";
    }
    return "baseline";
}

static double median(const double *v, unsigned n)
{
    double *s = malloc(n * sizeof(*s)), m;
    if (s == NULL)
        return v[n - 1];
    memcpy(s, v, n * sizeof(*s));
    qsort(s, n, sizeof(*s), compare_doubles);
    m = n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
    free(s);
    return m;
}

static void write_stats_json(FILE *f, const options *o, const sw_stats *st, const double *ms,
                             unsigned count, double wall_ms)
{
    unsigned i;
    fprintf(f, "{\"classify_ms\":%.3f,\"encode_ms\":%.3f,\"render_ms\":[", st->classify_ms,
            st->encode_ms);
    for (i = 0; i < count; i++)
        fprintf(f, "%s%.3f", i ? "," : "", ms[i]);
    fprintf(f,
            "],\"render_ms_median\":%.3f,\"voxels\":%llu,"
            "\"nontransparent_voxels\":%llu,\"rle_bytes\":%llu,\"threads\":%u,"
            "\"frames\":%u,\"composite\":\"%s\",\"isa\":\"%s\",\"width\":%u,"
            "\"height\":%u,\"ruler_length\":%u,\"frames_wall_ms\":%.3f}\n",
            median(ms, count), (unsigned long long)st->voxels,
            (unsigned long long)st->nontransparent_voxels, (unsigned long long)st->rle_bytes,
            st->threads, count, composite_name(st->composite), isa_name(st->isa),
            (unsigned)o->width, (unsigned)o->height, (unsigned)st->ruler_length, wall_ms);
}

/* Like the images, the stats file appears whole or not at all (cli.h),
   and it is opened before rendering so that a stats path that cannot be
   created fails before any image is written. */
int stats_open(const char *path, cli_outfile *sf)
{
    const int rc = cli_outfile_open(path, sf);
    if (rc != 0)
        say("%s", sf->error);
    return rc;
}

int stats_commit(cli_outfile *sf, const options *o, const sw_stats *st, const double *ms,
                 unsigned count, double wall_ms)
{
    int rc;
    if (!o->stats_per_frame) /* else the lines are written already */
        write_stats_json(sf->f, o, st, ms, count, wall_ms);
    if ((rc = cli_outfile_commit(sf)) != 0)
        say("%s", sf->error);
    return rc;
}

static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c < 0x20)
            fprintf(f, "\\u%04x", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}

void stats_write_frame(FILE *f, const options *o, const sw_stats *st, unsigned i,
                       const sw_view *v, const char *name, double write_ms)
{
    fprintf(f, "{\"frame\":%u,\"file\":", i);
    json_string(f, o->to_stdout ? "-" : name);
    fprintf(f,
            ",\"azimuth\":%.6g,\"elevation\":%.6g,\"roll\":%.6g,"
            "\"render_ms\":%.3f,\"composite_ms\":%.3f,\"warp_ms\":%.3f,"
            "\"write_ms\":%.3f,\"principal_axis\":\"%c\",\"threads\":%u,"
            "\"classify_ms\":%.3f,\"encode_ms\":%.3f,\"voxels\":%llu,"
            "\"nontransparent_voxels\":%llu,\"rle_bytes\":%llu,"
            "\"composite\":\"%s\",\"isa\":\"%s\",\"width\":%u,\"height\":%u,"
            "\"ruler_length\":%u",
            v->azimuth, v->elevation, v->roll, st->render_ms, st->composite_ms, st->warp_ms,
            write_ms, "xyz"[st->principal_axis % 3], st -> threads, st -> classify_ms,
            st -> encode_ms, (unsigned long long)st -> voxels,
            (unsigned long long)st -> nontransparent_voxels,
            (unsigned long long)st -> rle_bytes, composite_name(st->composite),
            isa_name(st->isa), (unsigned)o -> width, (unsigned)o -> height,
            (unsigned)st -> ruler_length);
    /* a time series' frame: the volume it shows */
    if (o->time_series)
        fprintf(f, ",\"volume\":%llu", (unsigned long long)i * o->volume_step);
    fputs("}\n", f);
}
