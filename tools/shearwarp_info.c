/*
 * shearwarp_info.c - "shearwarp info INPUT": the header's facts, the value
 * range and a histogram, what a user needs to write a transfer function.
 */
#include <errno.h>
#include <math.h>
#include <string.h>

#include "shearwarp_cli.h"

#define INFO_BINS 32
#define INFO_BAR 40 /* characters of the longest histogram bar */

/* Where the memory limit of the last open came from; NULL: --max-memory. */
static const char *memory_source;
static uint64_t memory_limit;

sw_status info_open_input(sw_context *ctx, const options *o, sw_volume **vol,
                          sw_file_info *info)
{
    return info_open_volume(ctx, o, o->volume, vol, info);
}

void info_open_options(const options *o, sw_open_options *oo)
{
    sw_open_options_init(oo);
    memory_source = NULL;
    memory_limit = o->desc.max_memory;
    if (!o->max_memory_given)
        memory_limit = memory_room(&memory_source);
    oo->max_memory = memory_limit;
    oo->raw = o->desc;
    oo->max_voxels = o->desc.max_voxels;
    oo->allow_any_data_path = o->allow_any_data_path;
    oo->orientation = o->orientation;
    oo->replace_nonfinite = o->nan_value_given;
    oo->nonfinite_value = o->nan_value;
    oo->volume = o->volume;
}

sw_status info_open_volume(sw_context *ctx, const options *o, uint32_t k, sw_volume **vol,
                           sw_file_info *info)
{
    sw_open_options oo;
    info_open_options(o, &oo);
    oo.volume = k;
    return sw_volume_open(ctx, o->input, &oo, vol, info);
}

int info_open_failed(const sw_context *ctx, sw_status st)
{
    const char *detail = sw_context_error(ctx);
    if (st != SW_ERR_LIMIT || strstr(detail, "(max_memory)") == NULL)
        return fail_lib(ctx, st);
    say("%s; the limit is %s (%llu bytes): --max-memory SIZE or --max-memory none overrides "
        "it",
        detail, memory_source != NULL ? memory_source : "--max-memory's",
        (unsigned long long)memory_limit);
    return cli_exit_for(st);
}

/* Where the voxels are: the letters of the index axes' nearest world
   directions, the field it came from, the origin, and the index-to-world
   matrix as a 4x4, row by row. */
static void print_orientation(const sw_file_info *h)
{
    const double(*m)[4] = h->world_from_index;
    char code[4];
    int oblique;
    unsigned r;
    if (!h->oriented) {
        printf("oriented:  no; the header does not place the volume in the patient,\n"
               "           so it is drawn in index space\n");
        return;
    }
    oblique = sw_orientation_code(m, code);
    printf("oriented:  %s%s, from ", code, oblique > 0 ? " (nearest axes), oblique" : "");
    cli_put_visible(stdout, h->orientation_source);
    putchar('\n');
    /* + 0.0: a sign flipped from another space leaves -0, which is 0 */
    printf("origin:    %.9g, %.9g, %.9g mm (RAS)\n", m[0][3] + 0.0, m[1][3] + 0.0,
           m[2][3] + 0.0);
    printf("matrix:    index to RAS world, millimetres\n");
    for (r = 0; r < 3; r++)
        printf("  %14.9g %14.9g %14.9g %14.9g\n", m[r][0] + 0.0, m[r][1] + 0.0, m[r][2] + 0.0,
               m[r][3] + 0.0);
    printf("  %14d %14d %14d %14d\n", 0, 0, 0, 1);
}

/* What the picture is without --tf, --window or --labels, and the
   statistics it comes from. */
static int print_default(sw_context *ctx, const options *o, const sw_volume *vol)
{
    static const int pct[SW_DEFAULT_PERCENTILES] = {1, 5, 25, 50, 75, 95, 99};
    sw_default_info why;
    sw_status st = sw_default_analyze(vol, &why);
    unsigned i;
    if (st != SW_OK)
        return fail_lib(ctx, st);
    if (o->nan_value_given)
        printf("non-finite: %llu voxels (NaN or infinite), read as %.9g (--nan-value)\n",
               (unsigned long long)why.nonfinite, o->nan_value);
    else
        printf("non-finite: %llu voxels (NaN or infinite), read as the smallest value\n",
               (unsigned long long)why.nonfinite);
    printf("background: at or below %.6g, %.1f%% of the voxels\n", why.background,
           100.0 * why.background_share);
    printf("percentiles of the voxels above it:\n ");
    for (i = 0; i < SW_DEFAULT_PERCENTILES; i++)
        printf(" %d%% %.6g%s", pct[i], why.percentiles[i],
               i + 1 < SW_DEFAULT_PERCENTILES ? "," : "\n");
    switch (why.kind) {
    case SW_DEFAULT_RAMP:
        printf("default:   ramp %.6g .. %.6g (opacity 0 to %.2g, dark grey to white)\n", why.lo,
               why.hi, why.alpha);
        break;
    case SW_DEFAULT_LABELS:
        printf("default:   labels: %u distinct values besides 0, each its own colour\n",
               (unsigned)why.labels);
        break;
    case SW_DEFAULT_EMPTY:
        printf("default:   empty: every voxel is %.9g\n", why.lo);
        break;
    }
    return 0;
}

int info_run(const options *o)
{
    sw_context *ctx = NULL;
    sw_volume *vol = NULL;
    sw_file_info h;
    sw_volume_desc d;
    uint64_t counts[INFO_BINS], top = 0;
    double lo, hi;
    sw_status st;
    unsigned i;
    int rc = 0;

    st = sw_context_create(&cli_allocator, &ctx);
    if (st != SW_OK) {
        say("cannot create a context: %s", sw_strerror(st));
        return cli_exit_for(st);
    }
    st = info_open_input(ctx, o, &vol, &h);
    if (st != SW_OK) {
        rc = info_open_failed(ctx, st);
        sw_context_destroy(ctx);
        return rc;
    }
    sw_volume_get_desc(vol, &d);
    sw_volume_range(vol, &lo, &hi);
    /* names and fields from files are escaped (cli.h) */
    fputs("file:      ", stdout);
    cli_put_visible(stdout, o->input);
    putchar('\n');
    printf("format:    %s%s\n", sw_format_name(h.format),
           h.encoding == SW_ENCODING_GZIP ? ", gzip" : "");
    if (h.data_file[0] != '\0') {
        fputs("data file: ", stdout);
        cli_put_visible(stdout, h.data_file);
        putchar('\n');
    }
    printf("dims:      %u x %u x %u (%llu voxels)\n", (unsigned)d.dims[0], (unsigned)d.dims[1],
           (unsigned)d.dims[2], (unsigned long long)d.dims[0] * d.dims[1] * d.dims[2]);
    if (h.volumes > 1)
        printf("volumes:   %lu along %s; this is volume %lu (--volume N, --time-series)\n",
               (unsigned long)h.volumes, h.series_axis, (unsigned long)o->volume);
    printf("type:      %s", sw_scalar_name(h.type));
    if (sw_scalar_size(h.type) > 1)
        printf(", %s endian", h.endian == SW_BIG_ENDIAN ? "big" : "little");
    if (h.scale != 1.0 || h.shift != 0.0)
        printf("; values = stored * %.9g + %.9g, as %s", h.scale, h.shift,
               sw_scalar_name(d.type));
    printf("\nspacing:   %.9g x %.9g x %.9g\n", d.spacing[0], d.spacing[1], d.spacing[2]);
    print_orientation(&h);
    printf("range:     %.9g .. %.9g\n", lo, hi);
    sw_volume_histogram(vol, lo, hi, counts, INFO_BINS);
    for (i = 0; i < INFO_BINS; i++)
        if (counts[i] > top)
            top = counts[i];
    printf("histogram: %d bins from the minimum to the maximum; the bar is\n"
           "           the share of the largest bin, on a log scale\n",
           INFO_BINS);
    for (i = 0; i < INFO_BINS; i++) {
        double a = lo + (hi - lo) * i / INFO_BINS;
        double b = lo + (hi - lo) * (i + 1) / INFO_BINS;
        /* Log scale: the background bin would flatten everything else. */
        int bar = counts[i] == 0
                      ? 0
                      : (int)ceil(INFO_BAR * log1p((double)counts[i]) / log1p((double)top));
        printf("  %12.6g .. %-12.6g %12llu %.*s\n", a, b, (unsigned long long)counts[i], bar,
               "########################################");
    }
    if (rc == 0)
        rc = print_default(ctx, o, vol);
    if (fflush(stdout) != 0) {
        say("standard output: write failed: %s", strerror(errno));
        rc = EXIT_IOERR;
    }
    sw_volume_destroy(vol);
    sw_context_destroy(ctx);
    return rc;
}
