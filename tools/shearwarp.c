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
    double *ms; /* each frame's render time */
} run_state;

/* The renderer of o's volume and classification: the input (or the demo
   volume) and the transfer function or label table, freed once the
   renderer keeps what it needs. Returns 0 or the exit status. */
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

static int make_renderer(sw_context *ctx, const options *o, sw_renderer **r, int *oriented)
{
    sw_volume *vol = NULL;
    sw_transfer *tf = NULL;
    sw_labels *labels = NULL;
    sw_file_info info;
    sw_default_info why;
    sw_status st;
    int rc = 0, by_default;

    *oriented = 0;
    if (o->demo)
        st = sw_volume_create_demo(ctx, DEMO_SIZE, &vol);
    else
        st = info_open_input(ctx, o, &vol, &info);
    if (st == SW_OK && !o->demo)
        *oriented = info.oriented;
    if (st == SW_OK && !*oriented && o->view_given && !o->quiet)
        say("%s has no orientation: --view takes its x, y and z axes as pointing right, "
            "anterior and superior",
            o->demo ? "the demo volume" : o->input);
    by_default = !o->demo && o->labels_path == NULL && o->tf_path == NULL && !o->window_given;
    if (st == SW_OK && by_default) {
        st = sw_default_analyze(vol, &why);
        if (st == SW_OK && !o->quiet)
            default_say(o, &why);
        if (st == SW_OK && why.kind == SW_DEFAULT_LABELS)
            st = sw_labels_default(ctx, vol, &labels);
    } else if (st == SW_OK && o->labels_path != NULL)
        st = sw_labels_load(ctx, o->labels_path, &labels);
    if (st == SW_OK && labels != NULL)
        st = sw_renderer_create_labels(ctx, vol, labels, &o->renderer, r);
    else if (st == SW_OK)
        st = sw_transfer_create(ctx, &tf);
    if (st == SW_OK && *r == NULL) {
        if (o->tf_path != NULL)
            st = sw_transfer_load(tf, o->tf_path);
        else if (o->demo)
            st = sw_transfer_demo(tf);
        else if (o->window_given)
            st = sw_transfer_ramp(tf, o->level - 0.5 * o->window, o->level + 0.5 * o->window,
                                  WINDOW_ALPHA);
        else if (why.kind != SW_DEFAULT_EMPTY) /* empty: no opacity anywhere */
            st = sw_transfer_ramp(tf, why.lo, why.hi, why.alpha);
    }
    if (st == SW_OK && *r == NULL)
        st = sw_renderer_create(ctx, vol, tf, &o->renderer, r);
    if (st == SW_OK)
        st = sw_renderer_set_options(*r, &o->render);
    if (st != SW_OK)
        rc = fail_lib(ctx, st);
    sw_labels_destroy(labels);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
    return rc;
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
    }
    return 0;
}

/* Frame k of the run (frame o->first + k of the sequence): rendered into a
   free buffer, then written, or its write started. Returns 0 or the exit
   status. */
static int render_one(run_state *s, const options *o, const pattern *pat, unsigned k)
{
    const unsigned i = o->first + k, b = s->overlap ? k & 1u : 0u;
    const sw_view view = view_of_frame(o, s->oriented, i);
    sw_status st;
    double t0;
    int rc;

    /* buffer b is free: the write in flight, if any, is the other's */
    st = sw_render_frame(s->r, &view, &s->frames[b]);
    if (st != SW_OK)
        return fail_lib(s->ctx, st);
    sw_renderer_get_stats(s->r, &s->stats);
    s->ms[k] = s->stats.render_ms;
    s->metas[b] = s->meta;
    view_describe(o, &view, s->oriented, i, s->view_texts[b], sizeof(s->view_texts[b]));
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
    sw_context_destroy(s->ctx);
    return rc;
}

static int run(options *o, const pattern *pat)
{
    const unsigned count = o->last - o->first + 1;
    run_state s;
    sw_status st;
    double t0;
    unsigned k;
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
    if ((rc = make_renderer(s.ctx, o, &s.r, &s.oriented)) != 0 ||
        (rc = make_buffers(&s, o, count)) != 0)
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
    if (rc == 0 && pat->conv != 0 && !o->quiet)
        quote_video_hint(o);
    return release(&s, rc);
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
