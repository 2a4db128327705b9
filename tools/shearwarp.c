/*
 * shearwarp.c - the command-line renderer: read a volume (or make the
 * demo one), classify it, render one frame or a turntable, write PNGs,
 * EXRs or JPEGs, or pipe the frames to ffmpeg for a video. This file holds main and the render
 * loop; shearwarp_cli.h lists the files that do the rest.
 *
 * Uses only the public header. Every number on the command line is parsed
 * strictly; every failure is one line on stderr and an exit status from
 * sysexits(3), so that scripts can tell a typo from a bad file.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <strings.h>
#include <unistd.h>

#include "shearwarp_cli.h"

#define DEMO_SIZE 128
#define WINDOW_ALPHA 0.5 /* --window/--level: the ramp's opacity at L+W/2 */

/* The output's format and what goes with it; after the pattern check. */
static int check_output(options *o)
{
    const char *base = strrchr(o->output, '/'), *dot;
    base = base != NULL ? base + 1 : o->output;
    dot = strrchr(base, '.');

    o->to_stdout = strcmp(o->output, "-") == 0;
    if (o->to_stdout) {
        o->format = OUT_PNG;
        if (o->frames > 1)
            return usage_error("-o -: standard output takes one image, not %u "
                               "frames",
                               o->frames);
        if (o->stats_path != NULL && strcmp(o->stats_path, "-") == 0)
            return usage_error("-o - and --stats - cannot both use standard "
                               "output");
        if (o->save_tf_path != NULL && strcmp(o->save_tf_path, "-") == 0)
            return usage_error("-o - and --save-tf - cannot both use standard "
                               "output");
        if (isatty(1))
            return usage_error("-o -: standard output is a terminal; redirect "
                               "it to a file or a pipe");
    } else if (dot != NULL && strcasecmp(dot, ".png") == 0) {
        o->format = OUT_PNG;
    } else if (dot != NULL && strcasecmp(dot, ".exr") == 0) {
        o->format = OUT_EXR;
    } else if (dot != NULL && (strcasecmp(dot, ".jpg") == 0 || strcasecmp(dot, ".jpeg") == 0)) {
        o->format = OUT_JPEG;
    } else if (video_container(o->output) != NULL) {
        o->format = OUT_VIDEO;
    } else {
        return usage_error("-o '%s': the name must end in .png, .exr, .jpg, .mp4 or .webm "
                           "(or be '-' for PNG on standard output)",
                           o->output);
    }
    if (o->png_compression_given && o->format != OUT_PNG)
        return usage_error("--png-compression is for PNG (-o NAME.png)");
    if (o->jpeg_quality != 0 && o->format != OUT_JPEG)
        return usage_error("--jpeg-quality is for JPEG (-o NAME.jpg)");
    if (o->transparent && (o->format == OUT_JPEG || o->format == OUT_VIDEO))
        return usage_error("--background transparent needs PNG or EXR: JPEG and video have no "
                           "alpha");
    if (o->depth && o->format != OUT_EXR)
        return usage_error("--depth needs an EXR output (-o NAME.exr)");
    if (o->depth_threshold_given && !o->depth)
        return usage_error("--depth-threshold needs --depth");
    if (o->bit_depth_given && o->format != OUT_PNG)
        return usage_error("--bit-depth is for PNG; EXR is always half float");
    return -1;
}

/* How the voxels are classified: a transfer function or a label table,
   made once from the options or from the first volume read; a time
   series classifies every volume with it, so that its frames compare. */
typedef struct look {
    sw_transfer *tf;
    sw_labels *labels;
    sw_render_options render; /* the frames': the options', with the
                                 transfer function's shading */
} look;

/* What a run holds until it ends: the renderer, the frames' buffers (two,
   so that a frame is written while the next renders), their names, the
   writer and the statistics. */
typedef struct run_state {
    sw_context *ctx;
    sw_renderer *r;
    sw_stats stats;
    cli_outfile sf;
    sw_frame frames[2];
    char *names[2];
    size_t name_size;
    int overlap; /* frames written while the next renders */
    frame_write w;
    sw_image_meta meta;
    char software[64];
    int oriented;           /* the volume has an orientation       */
    sw_image_meta metas[2]; /* a frame's: the run's and its view   */
    char view_texts[2][512];
    progress prog;
    double *ms;        /* each frame's render time */
    look look;         /* a time series': every volume's classification */
    sw_series *series; /* a time series' INPUT, read volume after volume */
    char *tf_text;     /* --save-tf's, written once the run is over */
    size_t tf_len;
} run_state;

/* The default's lines on stderr: what was chosen when it is not plain to
   see, and how to choose otherwise. */
static void default_say(const options *o, const sw_default_info *why)
{
    if (why->nonfinite > 0 && !o->nan_value_given)
        say("%llu voxels of %s are NaN or infinite: they are read as its smallest value, "
            "transparent (--nan-value V to choose)",
            (unsigned long long)why->nonfinite, o->input);
    if (why->kind == SW_DEFAULT_EMPTY)
        say("warning: every voxel of %s is %.9g: the picture is empty", o->input, why->lo);
    else if (why->kind == SW_DEFAULT_LABELS)
        say("%s looks like labels (%u distinct values besides 0): each is drawn in its own "
            "colour, 0 transparent; --tf, --window or --labels FILE to choose",
            o->input, (unsigned)why->labels);
}

/* The voxels whose centres lie in --crop-mm's world box, as an index
   box: the box's corners taken into index space (world = M p + t, or p
   times spacing without orientation), rounded inwards. */
static int crop_from_mm(const options *o, const sw_volume_desc *d, uint32_t box[3][2])
{
    double m[3][4] = {{0}}, inv[3][3], det, lo[3], hi[3];
    unsigned a, b, corner;
    if (d->oriented)
        memcpy(m, d->world_from_index, sizeof(m));
    else
        for (a = 0; a < 3; a++)
            m[a][a] = d->spacing[a];
    det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
          m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
          m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            /* the adjugate's entry (a, b): the cofactor of m's (b, a) */
            const unsigned r0 = (b + 1) % 3, r1 = (b + 2) % 3, c0 = (a + 1) % 3,
                           c1 = (a + 2) % 3;
            inv[a][b] = (m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]) / det;
        }
    for (a = 0; a < 3; a++) {
        lo[a] = INFINITY;
        hi[a] = -INFINITY;
    }
    for (corner = 0; corner < 8; corner++) {
        double x[3];
        for (b = 0; b < 3; b++)
            x[b] = o->crop_mm[b][(corner >> b) & 1] - m[b][3];
        for (a = 0; a < 3; a++) {
            const double p = inv[a][0] * x[0] + inv[a][1] * x[1] + inv[a][2] * x[2];
            lo[a] = p < lo[a] ? p : lo[a];
            hi[a] = p > hi[a] ? p : hi[a];
        }
    }
    for (a = 0; a < 3; a++) {
        /* (a centre on the box's face counts as inside, within rounding) */
        double b0 = ceil(lo[a] - 1e-6), b1 = floor(hi[a] + 1e-6);
        const double last = (double)d->dims[a] - 1.0;
        b0 = b0 < 0.0 ? 0.0 : b0;
        b1 = b1 > last ? last : b1;
        if (!(b0 <= b1) || !isfinite(det) || det == 0.0) {
            say("--crop-mm %g:%g,%g:%g,%g:%g holds no voxel centre of %s along %c (the box "
                "spans voxels %.4g:%.4g there, the volume 0:%u)",
                o->crop_mm[0][0], o->crop_mm[0][1], o->crop_mm[1][0], o->crop_mm[1][1],
                o->crop_mm[2][0], o->crop_mm[2][1], o->demo ? "the demo volume" : o->input,
                "xyz"[a], lo[a], hi[a], d -> dims[a] - 1);
            return EXIT_USAGE;
        }
        box[a][0] = (uint32_t)b0;
        box[a][1] = (uint32_t)b1;
    }
    return 0;
}

/* The cuts for vol: --crop-mm made a voxel box, --crop checked against
   the volume's sizes (named, with the limit, as the user gave them). */
static int resolve_cuts(const options *o, const sw_volume *vol, sw_render_options *ro)
{
    sw_volume_desc d;
    unsigned a;
    int rc;
    sw_volume_get_desc(vol, &d);
    if (o->crop_mm_given) {
        if ((rc = crop_from_mm(o, &d, ro->crop_box)) != 0)
            return rc;
        ro->crop = 1;
    }
    if (o->crop_given)
        for (a = 0; a < 3; a++)
            if (ro->crop_box[a][1] >= d.dims[a]) {
                say("--crop %u:%u,%u:%u,%u:%u: %c runs 0:%u in %s (%u voxels)",
                    ro->crop_box[0][0], ro->crop_box[0][1], ro->crop_box[1][0],
                    ro->crop_box[1][1], ro->crop_box[2][0], ro->crop_box[2][1], "xyz"[a],
                    d.dims[a] - 1, o->demo ? "the demo volume" : o->input, d.dims[a]);
                return EXIT_USAGE;
            }
    return 0;
}

/* A ParaView colour map is stretched over the volume's range, as ParaView
   applies a preset to the data; what the import made up is said. */
static sw_status preset_fit(const options *o, const sw_volume *vol, sw_transfer *tf)
{
    double range[2], lo, hi;
    sw_status st = SW_OK;
    if (sw_transfer_preset_range(tf, range) && range[0] < range[1]) {
        sw_volume_range(vol, &lo, &hi);
        st = sw_transfer_rescale(tf, range[0], range[1], lo, hi);
        if (st == SW_OK && !o->quiet)
            say("%s: the colour map's range %g..%g is stretched over the volume's %g..%g, as "
                "ParaView applies a preset",
                o->tf_path, range[0], range[1], lo, hi);
    }
    if (st == SW_OK && !o->quiet && sw_transfer_note(tf) != NULL)
        say("%s", sw_transfer_note(tf));
    return st;
}

/* The frames' shading: the transfer function's (a preset's, a volume
   property's) where it has one and the user gave none. */
static void tf_shading(const sw_transfer *tf, const options *o, sw_render_options *ro)
{
    double m[4];
    int shading;
    const int got = sw_transfer_get_shading(tf, &shading, m);
    if ((got & SW_TF_SHADING) && !o->shading_given)
        ro->shading = shading;
    if ((got & SW_TF_MATERIAL) && !o->material_given) {
        ro->ambient = m[0];
        ro->diffuse = m[1];
        ro->specular = m[2];
        ro->shininess = m[3];
    }
}

/* --colormap over its range, or where the opacity rises (a projection:
   over its window): 0 or the exit status. */
static int tf_colormap(sw_context *ctx, sw_transfer *tf, const options *o,
                       const double window[2])
{
    double lo = o->colormap_range[0], hi = o->colormap_range[1];
    const size_t n = strcspn(o->colormap, ",");
    char name[32];
    sw_status st;

    memcpy(name, o->colormap, n); /* set_colormap checked n < 32 */
    name[n] = '\0';
    if (!o->colormap_range_given && o->render.projection != SW_PROJECTION_COMPOSITE &&
        window[0] < window[1]) {
        lo = window[0];
        hi = window[1];
    } else if (!o->colormap_range_given && !sw_transfer_opacity_span(tf, &lo, &hi)) {
        say("--colormap %s: the opacity never rises, so there is no range to lay the map "
            "over; give one as --colormap %s,LO,HI",
            name, name);
        return EXIT_USAGE;
    }
    st = sw_transfer_colormap(tf, name, lo, hi);
    return st == SW_OK ? 0 : fail_lib(ctx, st);
}

/* --save-tf: the transfer function as .tf text, with the frames'
   shading, into *text (malloc'ed); 0 or the exit status. */
static int format_tf(sw_transfer *tf, const sw_render_options *ro, const options *o,
                     char **text, size_t *len)
{
    const double m[4] = {ro->ambient, ro->diffuse, ro->specular, ro->shininess};

    if (sw_transfer_set_shading(tf, ro->shading != 0, m) != SW_OK) {
        say("--save-tf %s: the shading cannot be saved", o->save_tf_path);
        return EXIT_SOFTWARE;
    }
    *len = sw_transfer_format(tf, NULL, 0);
    *text = malloc(*len + 1);
    if (*text == NULL) {
        say("--save-tf %s: out of memory for %zu bytes", o->save_tf_path, *len + 1);
        return EXIT_SOFTWARE;
    }
    sw_transfer_format(tf, *text, *len + 1);
    return 0;
}

/* The saved transfer function's file, whole or not at all. Written when
   the run is over and the process has one thread again (as
   cli_outfile_open asks), so that its temporary and the --stats file's
   are never open at once: an interrupt removes the one that is. */
static int write_tf(const char *path, const char *text, size_t len)
{
    cli_outfile of;
    int rc = cli_outfile_open(path, &of);
    if (rc == 0 && fwrite(text, 1, len, of.f) != len) {
        say("--save-tf %s: write failed", path);
        cli_outfile_abandon(&of);
        return EXIT_IOERR;
    }
    if (rc == 0)
        rc = cli_outfile_commit(&of);
    if (rc != 0)
        say("%s", of.error);
    return rc;
}

/* Before the run: a --save-tf file that could not be made is found at
   once, not after the frames. A name that is not a regular file (a FIFO,
   a device) is left alone: opening it would be a write. */
static int probe_tf(const char *path)
{
    struct stat sb;
    cli_outfile of;
    int rc;

    if (strcmp(path, "-") == 0 || (stat(path, &sb) == 0 && !S_ISREG(sb.st_mode)))
        return 0;
    rc = cli_outfile_open(path, &of);
    if (rc != 0)
        say("%s", of.error);
    cli_outfile_abandon(&of);
    return rc;
}

/* A projection's window: --window/--level's, or with --colormap the
   renderer's own default made explicit, so that the map spans what the
   window shows (the renderer's rule, sw_render_options: the background
   level to the 99th percentile above it, for MIP to the largest value). */
static void projection_window(const options *o, const sw_volume *vol,
                              const sw_default_info *why, int analysed, sw_render_options *ro)
{
    sw_default_info own;
    double lo, hi, vmin, vmax;
    if (o->window_given) {
        ro->window_lo = o->level - 0.5 * o->window;
        ro->window_hi = o->level + 0.5 * o->window;
        return;
    }
    if (o->colormap == NULL)
        return; /* the renderer's default */
    if (!analysed) {
        if (sw_default_analyze(vol, &own) != SW_OK)
            return; /* out of memory: the renderer's, the map by the opacity */
        why = &own;
    }
    sw_volume_range(vol, &vmin, &vmax);
    lo = why->kind == SW_DEFAULT_EMPTY ? vmin : why->background;
    hi = o->render.projection == SW_PROJECTION_MIP
             ? vmax
             : why->percentiles[SW_DEFAULT_PERCENTILES - 1];
    if (!(hi > lo))
        hi = vmax;
    if (!(hi > lo))
        hi = lo + 1.0;
    ro->window_lo = lo;
    ro->window_hi = hi;
}

static void look_release(look *l)
{
    sw_labels_destroy(l->labels);
    sw_transfer_destroy(l->tf);
    l->labels = NULL;
    l->tf = NULL;
}

/* How the voxels are classified, and the frames' options with the
   transfer function's shading; --save-tf's text in *tf_text. Returns 0 or
   the exit status. */
static int make_look(sw_context *ctx, const options *o, const sw_volume *vol, look *l,
                     char **tf_text, size_t *tf_len)
{
    const int by_default = !o->demo && o->labels_path == NULL && o->tf_path == NULL &&
                           !o->window_given && o->preset == NULL;
    sw_default_info why;
    sw_status st = SW_OK;
    int rc = 0;

    memset(l, 0, sizeof(*l));
    memset(&why, 0, sizeof(why));
    l->render = o->render;
    if (by_default) {
        st = sw_default_analyze(vol, &why);
        if (st == SW_OK && !o->quiet)
            default_say(o, &why);
        if (st == SW_OK && why.kind == SW_DEFAULT_LABELS)
            st = sw_labels_default(ctx, vol, &l->labels);
    } else if (o->labels_path != NULL) {
        st = sw_labels_load(ctx, o->labels_path, &l->labels);
        /* the library takes an empty table; asked for by name, it is
           a mistake that would draw nothing without a word */
        if (st == SW_OK && sw_labels_count(l->labels) == 0) {
            say("%s: the label table holds no labels (only comments or blank lines)",
                o->labels_path);
            return EXIT_DATAERR;
        }
    }
    if (st != SW_OK)
        return fail_lib(ctx, st);
    if (l->labels != NULL) {
        if (o->save_tf_path == NULL && o->colormap == NULL)
            return 0;
        say("%s: %s is drawn as labels, each in its own colour, with no transfer function",
            o->save_tf_path != NULL ? "--save-tf" : "--colormap", o->input);
        return EXIT_USAGE;
    }
    st = sw_transfer_create(ctx, &l->tf);
    if (st == SW_OK) {
        if (o->preset != NULL)
            st = sw_transfer_preset(l->tf, o->preset, vol);
        else if (o->tf_path != NULL) {
            st = sw_transfer_import(l->tf, o->tf_path, vol);
            if (st == SW_OK)
                st = preset_fit(o, vol, l->tf);
        } else if (o->render.projection != SW_PROJECTION_COMPOSITE)
            ; /* a projection reads values: no opacity, nothing classified */
        else if (o->demo)
            st = sw_transfer_demo(l->tf);
        else if (o->window_given)
            st = sw_transfer_ramp(l->tf, o->level - 0.5 * o->window, o->level + 0.5 * o->window,
                                  WINDOW_ALPHA);
        else if (why.kind != SW_DEFAULT_EMPTY) /* empty: no opacity anywhere */
            st = sw_transfer_ramp(l->tf, why.lo, why.hi, why.alpha);
    }
    if (st != SW_OK)
        return fail_lib(ctx, st);
    if (o->render.projection != SW_PROJECTION_COMPOSITE)
        projection_window(o, vol, &why, by_default, &l->render);
    if (o->colormap != NULL) {
        const double window[2] = {l->render.window_lo, l->render.window_hi};
        if ((rc = tf_colormap(ctx, l->tf, o, window)) != 0)
            return rc;
    }
    tf_shading(l->tf, o, &l->render);
    if (o->render.projection != SW_PROJECTION_COMPOSITE) {
        /* a transfer function or preset asked for with a projection
           gives its colours at the window's opacity; a colour map, its
           image */
        l->render.projection_color = o->colormap != NULL                       ? 2
                                     : o->tf_path != NULL || o->preset != NULL ? 1
                                                                               : 0;
    }
    if (o->save_tf_path != NULL)
        rc = format_tf(l->tf, &l->render, o, tf_text, tf_len);
    return rc;
}

static sw_status renderer_of(sw_context *ctx, const options *o, const sw_volume *vol,
                             const look *l, sw_renderer **r)
{
    sw_status st = l->labels != NULL
                       ? sw_renderer_create_labels(ctx, vol, l->labels, &o->renderer, r)
                       : sw_renderer_create(ctx, vol, l->tf, &o->renderer, r);
    if (st == SW_OK)
        st = sw_renderer_set_options(*r, &l->render);
    return st;
}

/* The input (or the demo volume): volume k of it; for a time series
   the series is opened first, kept in *series and read from. */
static sw_status open_volume(sw_context *ctx, const options *o, uint32_t k, sw_series **series,
                             sw_volume **vol, sw_file_info *info)
{
    sw_status st;
    if (o->demo) {
        memset(info, 0, sizeof(*info));
        return sw_volume_create_demo(ctx, DEMO_SIZE, vol);
    }
    if (!o->time_series)
        return info_open_volume(ctx, o, k, vol, info);
    if (*series == NULL) {
        sw_open_options oo;
        info_open_options(o, &oo);
        if ((st = sw_series_open(ctx, o->input, &oo, series, info)) != SW_OK)
            return st;
    }
    return sw_series_read(*series, k, vol);
}

/* The renderer of o's volume (or, for a time series, of its first
   volume, with *l kept for the others, and the series opened in *series)
   and its classification; the volume is freed once the renderer keeps
   what it needs. *volumes is the input's count of volumes. Returns 0 or
   the exit status. */
static int make_renderer(sw_context *ctx, const options *o, sw_renderer **r, int *oriented,
                         look *l, sw_series **series, uint32_t *volumes, char **tf_text,
                         size_t *tf_len)
{
    sw_volume *vol = NULL;
    sw_file_info info;
    sw_status st;
    int rc = 0;

    memset(l, 0, sizeof(*l));
    memset(&info, 0, sizeof(info));
    st = open_volume(ctx, o, o->time_series ? 0 : o->volume, series, &vol, &info);
    *oriented = st == SW_OK && info.oriented;
    *volumes = info.volumes;
    if (st == SW_OK && !*oriented && o->view_given && !o->quiet)
        say("%s has no orientation: --view takes its x, y and z axes as pointing right, "
            "anterior and superior",
            o->demo ? "the demo volume" : o->input);
    if (st != SW_OK)
        rc = info_open_failed(ctx, st);
    if (rc == 0)
        rc = make_look(ctx, o, vol, l, tf_text, tf_len);
    if (rc == 0)
        rc = resolve_cuts(o, vol, &l->render);
    if (rc == 0 && (st = renderer_of(ctx, o, vol, l, r)) != SW_OK)
        rc = fail_lib(ctx, st);
    if (rc != 0 || !o->time_series)
        look_release(l);
    sw_volume_destroy(vol);
    return rc;
}

/* A time series' frame i: the renderer of its volume, in place of the
   last frame's. Returns 0 or the exit status. */
static int renderer_of_frame(sw_context *ctx, const options *o, const look *l,
                             sw_series **series, unsigned i, sw_renderer **r)
{
    const uint32_t k = (uint32_t)((uint64_t)i * o->volume_step); /* < the count */
    sw_volume *vol = NULL;
    sw_file_info info;
    sw_status st;

    if (k == 0 && *r != NULL)
        return 0; /* volume 0's, made with the look */
    sw_renderer_destroy(*r);
    *r = NULL;
    st = open_volume(ctx, o, k, series, &vol, &info);
    if (st != SW_OK)
        return info_open_failed(ctx, st);
    st = renderer_of(ctx, o, vol, l, r);
    sw_volume_destroy(vol);
    return st == SW_OK ? 0 : fail_lib(ctx, st);
}

/* The frames' buffers, names and times; the second buffer, name and the
   writer's context too when there is more than one frame. Without those
   the frames are written one after the other. Returns 0 or the exit
   status. */
static int make_buffers(run_state *s, const options *o, unsigned count)
{
    const size_t pixels = (size_t)o->width * o->height; /* <= 2^28 */
    sw_frame *frame = &s->frames[0];

    frame->width = o->width;
    frame->height = o->height;
    frame->rgba_stride = (size_t)o->width * 4;
    frame->depth_stride = o->width;
    frame->depth_threshold = o->depth_threshold;
    frame->rgba = cli_alloc(NULL, pixels * 4 * sizeof(float));
    if (o->depth)
        frame->depth = cli_alloc(NULL, pixels * sizeof(float));
    s->ms = malloc(count * sizeof(*s->ms));
    s->name_size = strlen(o->output) + 128;
    s->names[0] = malloc(s->name_size);
    if (frame->rgba == NULL || (o->depth && frame->depth == NULL) || s->ms == NULL ||
        s->names[0] == NULL) {
        say("out of memory for a %ux%u image", (unsigned)o->width, (unsigned)o->height);
        return EXIT_SOFTWARE;
    }
    s->frames[1] = *frame;
    s->frames[1].rgba = s->frames[1].depth = NULL; /* its own, or none */
    s->overlap = count > 1;
    if (s->overlap) {
        s->frames[1].rgba = cli_alloc(NULL, pixels * 4 * sizeof(float));
        s->frames[1].depth = o->depth ? cli_alloc(NULL, pixels * sizeof(float)) : NULL;
        s->names[1] = malloc(s->name_size);
        s->overlap = s->frames[1].rgba != NULL && (!o->depth || s->frames[1].depth != NULL) &&
                     s->names[1] != NULL &&
                     sw_context_create(&cli_allocator, &s->w.ctx) == SW_OK;
        if (s->overlap)
            sw_context_set_sync(s->w.ctx, !o->no_fsync);
    }
    return 0;
}

/* Frame k of the run (frame o->first + k of the sequence): rendered into a
   free buffer, then written, or its write started. Returns 0 or the exit
   status. */
static int render_one(run_state *s, const options *o, const pattern *pat, unsigned k)
{
    const unsigned i = o->first + k, b = s->overlap ? k & 1u : 0u;
    /* a time series holds the view still: its frames differ by volume */
    const unsigned turn = o->time_series ? 0 : i;
    const sw_view view = view_of_frame(o, s->oriented, turn);
    sw_status st;
    double t0;
    int rc;

    if (o->time_series &&
        (rc = renderer_of_frame(s->ctx, o, &s->look, &s->series, i, &s->r)) != 0)
        return rc;
    /* buffer b is free: the write in flight, if any, is the other's */
    st = sw_render_frame(s->r, &view, &s->frames[b]);
    if (st != SW_OK)
        return fail_lib(s->ctx, st);
    sw_renderer_get_stats(s->r, &s->stats);
    s->ms[k] = s->stats.render_ms;
    s->metas[b] = s->meta;
    view_describe(o, &view, s->oriented, turn, s->view_texts[b], sizeof(s->view_texts[b]));
    if (o->time_series) {
        /* the image says which volume it shows */
        const size_t used = strlen(s->view_texts[b]);
        snprintf(s->view_texts[b] + used, sizeof(s->view_texts[b]) - used, "; volume %llu",
                 (unsigned long long)i * o->volume_step);
    }
    if (o->render.projection != SW_PROJECTION_COMPOSITE) {
        const size_t n = strlen(s->view_texts[b]);
        /* the projection belongs with the view: both say what the pixels are */
        if (o->render.projection == SW_PROJECTION_ISO)
            snprintf(s->view_texts[b] + n, sizeof(s->view_texts[b]) - n,
                     "; projection iso, value %.9g", o->render.iso_value);
        else if (o->window_given)
            snprintf(s->view_texts[b] + n, sizeof(s->view_texts[b]) - n,
                     "; projection %s, window %.9g to %.9g",
                     sw_projection_name(o->render.projection), o->level - 0.5 * o->window,
                     o->level + 0.5 * o->window);
        else
            snprintf(s->view_texts[b] + n, sizeof(s->view_texts[b]) - n,
                     "; projection %s, the volume's window",
                     sw_projection_name(o->render.projection));
    }
    s->metas[b].view = s->view_texts[b];
    if (pat->conv == 0)
        snprintf(s->names[b], s->name_size, "%s", o->output);
    else if (!pattern_format(o->output, pat, i, s->names[b], s->name_size)) {
        say("%s: frame name too long", o->output);
        return EXIT_USAGE;
    }
    if (s->overlap) {
        /* the previous frame's write done, this one's started */
        if ((rc = frame_write_finish(&s->w, s->sf.f, &s->prog, k)) != 0)
            return rc;
        s->w.o = o;
        s->w.meta = &s->metas[b];
        s->w.frame = s->frames[b];
        s->w.name = s->names[b];
        s->w.stats = s->stats;
        s->w.view = view;
        s->w.index = i;
        frame_write_start(&s->w);
        return 0;
    }
    t0 = now_ms();
    if ((rc = write_image(s->ctx, o, s->names[b], &s->frames[b], &s->metas[b])) != 0)
        return rc;
    if (o->stats_per_frame)
        stats_write_frame(s->sf.f, o, &s->stats, i, &view, s->names[b], now_ms() - t0);
    progress_update(&s->prog, k + 1);
    return 0;
}

/* Everything a run made, released; a write still in flight is waited for.
   Returns rc, or the write's failure if rc is 0. */
static int release(run_state *s, int rc)
{
    /* a write still in flight when a frame failed: its file is whole or
       not there, and the first failure is the one reported */
    if (s->w.active) {
        const int wrc = frame_write_join(&s->w);
        if (rc == 0)
            rc = wrc;
    }
    sw_context_destroy(s->w.ctx);
    cli_outfile_abandon(&s->sf);
    free(s->names[0]);
    free(s->names[1]);
    free(s->ms);
    free(s->frames[0].rgba);
    free(s->frames[0].depth);
    free(s->frames[1].rgba);
    free(s->frames[1].depth);
    sw_renderer_destroy(s->r);
    look_release(&s->look);
    sw_series_destroy(s->series);
    sw_context_destroy(s->ctx);
    free(s->tf_text);
    return rc;
}

static int run(options *o, const pattern *pat)
{
    char *text;
    unsigned count, k;
    uint32_t volumes = 1;
    run_state s;
    sw_status st;
    double t0;
    int rc;

    memset(&s, 0, sizeof(s));
    if (o->stats_path != NULL && (rc = stats_open(o->stats_path, &s.sf)) != 0)
        return rc;
    /* after the stats file, whose interrupt handler the video's goes on to */
    if (o->format == OUT_VIDEO && (rc = video_open(o, &o->video)) != 0) {
        cli_outfile_abandon(&s.sf);
        return rc;
    }
    st = sw_context_create(&cli_allocator, &s.ctx);
    if (st != SW_OK) {
        say("cannot create a context: %s", sw_strerror(st));
        cli_outfile_abandon(&s.sf);
        return cli_exit_for(st);
    }
    sw_context_set_sync(s.ctx, !o->no_fsync);
    s.sf.no_sync = o->no_fsync;
    if (o->save_tf_path != NULL && (rc = probe_tf(o->save_tf_path)) != 0)
        return release(&s, rc);
    if ((rc = make_renderer(s.ctx, o, &s.r, &s.oriented, &s.look, &s.series, &volumes,
                            &s.tf_text, &s.tf_len)) != 0 ||
        (o->time_series && (rc = series_frames(o, volumes)) >= 0))
        return release(&s, rc);
    count = o->last - o->first + 1;
    if (o->time_series && o->first > 0) {
        /* the renderer made with the look is volume 0's, not frame 0's */
        sw_renderer_destroy(s.r);
        s.r = NULL;
    }
    if ((rc = make_buffers(&s, o, count)) != 0)
        return release(&s, rc);
    snprintf(s.software, sizeof(s.software), "shearwarp %s", sw_version());
    s.meta.software = s.software;
    s.meta.command_line = o->command_line;

    progress_start(&s.prog, count, !o->quiet && count > 1 && isatty(2));
    t0 = now_ms();
    for (k = 0; k < count; k++)
        if ((rc = render_one(&s, o, pat, k)) != 0)
            return release(&s, rc);
    if ((rc = frame_write_finish(&s.w, s.sf.f, &s.prog, count)) != 0)
        return release(&s, rc);
    if (o->video != NULL && (rc = video_finish(o->video)) != 0)
        return release(&s, rc);
    progress_end(&s.prog);
    if (o->stats_path != NULL)
        rc = stats_commit(&s.sf, o, &s.stats, s.ms, count, now_ms() - t0);
    /* the text outlives the renderer and its threads, released first */
    text = s.tf_text;
    s.tf_text = NULL;
    rc = release(&s, rc);
    if (rc == 0 && text != NULL)
        rc = write_tf(o->save_tf_path, text, s.tf_len);
    free(text);
    if (rc == 0 && pat->conv != 0 && !o->quiet)
        quote_video_hint(o);
    return rc;
}

int main(int argc, char **argv)
{
    options o;
    pattern pat;
    const char *why = "";
    int rc;

    if (argc > 1 && strcmp(argv[1], "info") == 0) {
        rc = parse_args(argc - 1, argv + 1, &o, 1);
        if (rc < 0)
            rc = info_run(&o);
        free(o.omit);
        return rc;
    }
    rc = parse_args(argc, argv, &o, 0);
    if (rc >= 0) {
        free(o.omit);
        return rc;
    }
    memset(&pat, 0, sizeof(pat));
    if (o.frames > 1 && video_container(o.output) == NULL &&
        !pattern_parse(o.output, &pat, &why)) {
        free(o.omit);
        return usage_error("-o '%s': with %u frames the name must be a "
                           "pattern, but %s",
                           o.output, o.frames, why);
    }
    if (o.time_series && !pattern_parse(o.output, &pat, &why)) {
        free(o.omit);
        return usage_error("-o '%s': --time-series writes a frame a volume, so the name "
                           "must be a pattern, but %s",
                           o.output, why);
    }
    if ((rc = check_output(&o)) >= 0) {
        free(o.omit);
        return rc;
    }
    o.command_line = quote_command_line(argc, argv, o.omit);
    rc = run(&o, &pat);
    video_abandon(o.video); /* after a failure: ffmpeg stopped, nothing left */
    free(o.command_line);
    free(o.omit);
    return rc;
}
