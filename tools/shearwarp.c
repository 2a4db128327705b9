/*
 * shearwarp.c - the command-line renderer: read a raw volume (or make the
 * demo one), classify it, render one frame or a turntable, write PNGs.
 *
 * Uses only the public header. Every number on the command line is parsed
 * strictly; every failure is one line on stderr and an exit status from
 * sysexits(3), so that scripts can tell a typo from a bad file.
 */
#define _DEFAULT_SOURCE /* MADV_HUGEPAGE */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "shearwarp.h"

#define DEMO_SIZE 128
#define DEMO_AZIMUTH 30.0
#define DEMO_ELEVATION 20.0
#define DEMO_ZOOM 1.7 /* the shell's radius is half the bounding sphere's */
#define MAX_FRAMES 100000
#define MAX_THREADS 1024
#define PROGRESS_INTERVAL_MS 100.0 /* at most ten updates a second */
#define VIDEO_FPS 24
#define WINDOW_ALPHA 0.5 /* --window/--level: the ramp's opacity at L+W/2 */
#define INFO_BINS 32
#define INFO_BAR 40 /* characters of the longest histogram bar */

/*
 * The CLI's allocator, through the library's seam (sw_context_create):
 * the CLI makes one renderer and renders with it until it exits, so its
 * large buffers (the volume, the encodings, the frame) are written once,
 * soon after they are made, and not made again. With 4 KB pages the first
 * touch of each page is a fault (writing 4 MB of new memory here: 9 ms in
 * 4 KB pages, 0.3 ms in huge pages), so from CLI_HUGE_AT_LEAST it asks for
 * transparent huge pages, the size rounded up to whole ones (less than
 * 2 MB more a buffer, resident once touched). The library's default
 * allocator does so only from 2 MB and without rounding: a program that
 * makes renderers again and again has glibc keep its freed smaller blocks
 * for the next, where huge ones go back to the kernel and come back
 * zeroed (brainsmall's preparation in such a loop: 6.9 -> 14.0 ms).
 */
#define CLI_HUGE_PAGE ((size_t)2 << 20)
#define CLI_HUGE_AT_LEAST ((size_t)512 << 10)

static void *cli_alloc(void *user, size_t size)
{
    (void)user;
#ifdef MADV_HUGEPAGE
    if (size >= CLI_HUGE_AT_LEAST && size <= SIZE_MAX - CLI_HUGE_PAGE) {
        const size_t whole = (size + CLI_HUGE_PAGE - 1) & ~(CLI_HUGE_PAGE - 1);
        void *p = NULL;
        if (posix_memalign(&p, CLI_HUGE_PAGE, whole) != 0)
            return NULL;
        /* advice only: a kernel without it leaves 4 KB pages */
        (void)madvise(p, whole, MADV_HUGEPAGE);
        return p;
    }
#endif
    return malloc(size ? size : 1);
}

static void cli_release(void *user, void *ptr)
{
    (void)user;
    free(ptr);
}

static const sw_allocator cli_allocator = {cli_alloc, cli_release, NULL};

/* This text is also the usage section of README.md, verbatim. */
static const char usage_text[] =
    "Usage: shearwarp [options] INPUT -o OUT.png\n"
    "       shearwarp --demo [options] -o OUT.png\n"
    "       shearwarp info [input options] INPUT\n"
    "\n"
    "Render a 3-D scalar volume to a PNG or OpenEXR image on the\n"
    "CPU, by shear-warp factorization with transparency-ruler compositing.\n"
    "'info' prints the dims, type, spacing, value range and a histogram.\n"
    "\n"
    "Input: NRRD (.nrrd, .nhdr), MetaImage (.mha, .mhd), NIfTI-1 (.nii,\n"
    ".nii.gz, .hdr with its .img), or raw samples (x fastest, then y, then z)\n"
    "described by the options below or by a name such as\n"
    "skull_256x256x256_uint8.raw:\n"
    "  --dims WxHxD          voxels along x, y and z (raw INPUT; without it\n"
    "                        the name NAME_WxHxD_TYPE.raw gives dims and type)\n"
    "  --type TYPE           uint8 int8 uint16 int16 uint32 int32 float32\n"
    "                        float64 (default uint8)\n"
    "  --endian ORDER        little or big (default little)\n"
    "  --header-bytes N      bytes to skip before the first sample (default 0)\n"
    "  --spacing SX,SY,SZ    voxel size along x, y and z (default 1,1,1)\n"
    "  --max-voxels N        refuse larger volumes (default 2147483648)\n"
    "  --allow-any-data-path let a header name a data file anywhere (default:\n"
    "                        only in the header's folder, no '..')\n"
    "  --demo                render the built-in demo volume (128^3) instead\n"
    "\n"
    "Classification:\n"
    "  --tf FILE             transfer function file (format below). Default:\n"
    "                        a grey ramp, opacity 0 at 25% of the data range\n"
    "                        rising to 0.5 at 75%; with --demo, the demo's own\n"
    "  --window W --level L  instead of --tf, a grey ramp from L-W/2 to L+W/2\n"
    "                        in data units (CT: Hounsfield units)\n"
    "  --min-opacity O       voxels at or below O are skipped (default 1/512)\n"
    "  --max-opacity O       a ray stops once this opaque (default 0.998)\n"
    "  --labels FILE         INPUT is a label volume (uint8 or uint16 ids) and\n"
    "                        FILE its label table, one 'INDEX NAME R G B A' a\n"
    "                        line (0..255; A 0 hides a label), as 3D Slicer's\n"
    "  --composite MODE      ruler (integer transparency ruler), float (the\n"
    "                        classic over operator), color-ruler (one lookup\n"
    "                        a sample, classified after interpolation; labels\n"
    "                        nearest-neighbour), preintegrated (classified\n"
    "                        after interpolation, each segment between two\n"
    "                        samples integrating every value it crosses: thin\n"
    "                        transfer-function features; scalar volumes; the\n"
    "                        gradient ramp weighs voxels) or auto: color-ruler\n"
    "                        for label volumes whose table fits the caches at\n"
    "                        --quality fast or normal, else ruler (default\n"
    "                        auto);\n"
    "                        color-ruler and preintegrated not with --quality\n"
    "                        high or best\n"
    "  --quality LEVEL       fast: one sample a slice, one intermediate pixel\n"
    "                        a voxel; normal (the default): fast, with a\n"
    "                        sample between slices faded in where slices lie\n"
    "                        far apart along the ray: near the 45-degree\n"
    "                        switch of the principal axis, where fast samples\n"
    "                        sparsest and its picture jumps, and along the\n"
    "                        coarse axis of a grid whose slices are further\n"
    "                        apart than its voxels are wide (on a cubic grid\n"
    "                        about 1.2x fast's time over a turn); high:\n"
    "                        normal with an intermediate image twice as fine\n"
    "                        (sharper silhouettes at magnifications above 1;\n"
    "                        about 2.5x); best: high with 2 samples a slice at\n"
    "                        every view (about 3.6x)\n"
    "  --supersample N       intermediate pixels a voxel along each slice\n"
    "                        axis, 1..4 (fast 1, normal 1, high 2, best 2)\n"
    "  --slice-samples N     samples a ray takes per slice, 1..8, trilinear\n"
    "                        between slices, or auto: 2 where slices lie 1.25\n"
    "                        voxels apart along the ray or more (faded in up\n"
    "                        to 1.4), else 1 (fast 1, normal auto, high auto,\n"
    "                        best 2)\n"
    "  --warp-filter F       how the intermediate image is resampled into\n"
    "                        the final one: cubic (Mitchell-Netravali over\n"
    "                        4x4 pixels, the default), catmull-rom (the\n"
    "                        interpolating cubic: sharper and closer to exact\n"
    "                        images, same cost, but the 45-degree switch of\n"
    "                        axis shows more) or bilinear (2x2, as VolPack;\n"
    "                        softer at magnifications above 1)\n"
    "  --axis-blend DEG      near the 45-degree switch of the principal axis,\n"
    "                        also slice the view along the axis next in line\n"
    "                        and blend the two pictures, the second's share\n"
    "                        growing from 0 at DEG before the switch to a half\n"
    "                        at it: animations turn through the switch without\n"
    "                        the picture changing at once; such a frame costs\n"
    "                        two (0 to 10, default 0: off; 2 is plenty)\n"
    "  --normals N           how the shading's normals are estimated: central\n"
    "                        (central differences, as VolPack and the\n"
    "                        reference ray caster; the default: noise shows\n"
    "                        least) or sharp (eighth-order differences: true\n"
    "                        to smooth data sampled near its limit, such as\n"
    "                        simulations, where central ones lean the normals;\n"
    "                        noisy scans look grainier; classification reads\n"
    "                        4x the samples)\n"
    "\n"
    "View:\n"
    "  --azimuth DEG         turn about the screen's vertical axis (default 0)\n"
    "  --elevation DEG       turn about the screen's horizontal axis (default 0)\n"
    "  --roll DEG            turn about the line of sight (default 0)\n"
    "  --zoom F              magnification > 0; 1 fits the volume (default 1)\n"
    "                        (--demo: azimuth 30, elevation 20 unless an angle\n"
    "                        is given, zoom 1.7 unless --zoom is given)\n"
    "  --size WxH            image size in pixels (default 512x512)\n"
    "\n"
    "Shading:\n"
    "  --shading on|off      shade with gradient normals (default on)\n"
    "  --light X,Y,Z         direction towards a light in eye space (x right,\n"
    "                        y up, z towards the viewer); repeat for up to 4\n"
    "                        lights; the first replaces the default -0.3,0.4,1\n"
    "  --material KA,KD,KS,N ambient, diffuse, specular, shininess\n"
    "                        (default 0.2,0.7,0.3,20)\n"
    "  --background R,G,B    linear colour behind the volume, 0..1 (default\n"
    "                        0,0,0), or 'transparent': PNG with straight alpha\n"
    "\n"
    "Animation and speed:\n"
    "  --frames N            render N frames, turning --step degrees each\n"
    "                        (default 1); OUT must then be a pattern with one\n"
    "                        integer conversion, such as head_%04d.png;\n"
    "                        frames are numbered from 0\n"
    "  --step DEG            angle added per frame (default 360/N)\n"
    "  --turntable N         N frames making one full turn (360/N a frame)\n"
    "  --axis x|y|z          screen axis of the turn: y vertical (azimuth,\n"
    "                        default), x horizontal (elevation), z the line\n"
    "                        of sight (roll)\n"
    "  --frame-range A:B     render frames A to B only (inclusive; A: and :B\n"
    "                        run to the end or from 0), to resume or to split\n"
    "                        a sequence: each frame is the same either way\n"
    "  --quiet               no progress line (shown only on a terminal) and\n"
    "                        no ffmpeg command at the end\n"
    "  --threads N           worker threads, 0 = one per core (default 0)\n"
    "  --isa SET             the hot loops' instruction set: auto (the best\n"
    "                        this CPU runs, the default), baseline (SSE2) or\n"
    "                        avx2 (x86-64-v3); the same picture, to the bit\n"
    "\n"
    "Output:\n"
    "  -o, --output FILE     the image to write (required): .png or .exr by\n"
    "                        the name's extension; '-' writes PNG to standard\n"
    "                        output. Written under a temporary name and\n"
    "                        renamed, so a failure leaves nothing behind\n"
    "  --bit-depth 8|16      PNG: 8-bit sRGB (default) or 16-bit linear\n"
    "  --depth               EXR: add a float Z channel, the distance from the\n"
    "                        front of the bounding sphere at which the opacity\n"
    "                        first reaches the threshold (+inf where never)\n"
    "  --depth-threshold O   opacity for --depth, in (0,1) (default 0.5)\n"
    "  --stats FILE          write timings and sizes as one JSON object to\n"
    "                        FILE ('-' for standard output)\n"
    "  --stats-per-frame     instead, one JSON object per frame (JSON lines)\n"
    "  -h, --help            print this help and exit\n"
    "  --version             print the version and exit\n"
    "\n"
    "A transfer function file holds one rule a line; '#' starts a comment:\n"
    "  opacity VALUE ALPHA         opacity ALPHA (0..1) at data value VALUE\n"
    "  color VALUE R G B           colour (each 0..1) at data value VALUE\n"
    "  gradient MAGNITUDE FACTOR   opacity factor (0..1) at a gradient magnitude\n"
    "Values between rules are interpolated linearly; two rules at one value\n"
    "make a step.\n"
    "\n"
    "Exit status: 0 success, 64 usage, 65 bad data, 66 cannot open input,\n"
    "73 cannot create output, 74 input/output error, 70 other.\n";

typedef struct options {
    const char *input, *output, *tf_path, *stats_path, *labels_path;
    int demo, input_option; /* input_option: the first raw-only option */
    const char *input_option_name;
    sw_volume_desc desc;
    int allow_any_data_path;
    double window, level; /* --window, --level                   */
    int window_given, level_given;
    sw_render_options render;
    int lights_given;
    sw_view view;
    int angle_given, zoom_given;
    uint32_t width, height;
    unsigned frames;
    double step;
    int step_given, frames_given, turntable_given;
    char axis;            /* 'x', 'y' (default) or 'z'           */
    unsigned first, last; /* --frame-range, inclusive            */
    int range_given, first_given, last_given;
    /* output */
    enum { OUT_PNG, OUT_EXR } format;
    int to_stdout;      /* -o -                                */
    unsigned bit_depth; /* PNG: 8 (sRGB) or 16 (linear)        */
    int bit_depth_given;
    int transparent; /* --background transparent            */
    int depth;       /* EXR: a Z channel                    */
    double depth_threshold;
    int depth_threshold_given;
    int quiet, stats_per_frame;
    char *command_line;  /* for the image's metadata (malloc)   */
    unsigned char *omit; /* per argv: left out of command_line  */
} options;

/* An output name pattern: prefix, one integer conversion, suffix. */
typedef struct pattern {
    char flags[5]; /* of "-+ 0" */
    unsigned width;
    char conv; /* d, i or u; 0 when the name is used as it is */
} pattern;

#if defined(__GNUC__)
#define PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))
#else
#define PRINTF_LIKE(f, a)
#endif

static void say(const char *fmt, ...) PRINTF_LIKE(1, 2);
static int usage_error(const char *fmt, ...) PRINTF_LIKE(1, 2);

static int info_mode;      /* "shearwarp info": no output, no render options */
static int progress_shown; /* a progress line without its newline is out */

static void say(const char *fmt, ...)
{
    va_list ap;
    if (progress_shown) { /* end the progress line first */
        fputc('\n', stderr);
        progress_shown = 0;
    }
    fputs("shearwarp: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

/* A library failure: its detail, or the status's text if there is none. */
static int fail_lib(const sw_context *ctx, sw_status st)
{
    const char *detail = ctx != NULL ? sw_context_error(ctx) : "";
    say("%s", *detail ? detail : sw_strerror(st));
    return cli_exit_for(st);
}

/* ---- strict numbers --------------------------------------------------- */

static int parse_u64(const char *s, uint64_t max, uint64_t *out)
{
    char *end;
    unsigned long long v;
    /* strtoull takes "-1" and " 1"; only plain digits are a count. */
    if (*s < '0' || *s > '9')
        return 0;
    errno = 0;
    v = strtoull(s, &end, 10);
    if (*end != '\0' || errno == ERANGE || v > max)
        return 0;
    *out = v;
    return 1;
}

/* "AxBxC" (sep 'x') or "A,B,C" (sep ','): exactly n numbers. */
static int parse_list(const char *s, char sep, int n, double *out)
{
    char buf[256], *p, *q;
    int i;
    if (strlen(s) >= sizeof(buf))
        return 0;
    memcpy(buf, s, strlen(s) + 1);
    p = buf;
    for (i = 0; i < n; i++) {
        q = strchr(p, sep);
        if (i < n - 1) {
            if (q == NULL)
                return 0;
            *q = '\0';
        } else if (q != NULL) {
            return 0;
        }
        if (!cli_parse_double(p, &out[i]))
            return 0;
        p = q + 1;
    }
    return 1;
}

static int parse_size_list(const char *s, int n, uint32_t max, uint32_t *out)
{
    char buf[128], *p, *q;
    uint64_t v;
    int i;
    if (strlen(s) >= sizeof(buf))
        return 0;
    memcpy(buf, s, strlen(s) + 1);
    p = buf;
    for (i = 0; i < n; i++) {
        q = strchr(p, 'x');
        if (i < n - 1) {
            if (q == NULL)
                return 0;
            *q = '\0';
        } else if (q != NULL) {
            return 0;
        }
        if (!parse_u64(p, max, &v) || v == 0)
            return 0;
        out[i] = (uint32_t)v;
        p = q + 1;
    }
    return 1;
}

/* "A:B", "A:" or ":B" (frame numbers, inclusive); the open ends are
   filled in once the number of frames is known. */
static int parse_range(const char *s, options *o)
{
    const char *colon = strchr(s, ':');
    char a[32];
    uint64_t v;
    size_t n;

    if (colon == NULL || (n = (size_t)(colon - s)) >= sizeof(a))
        return 0;
    memcpy(a, s, n);
    a[n] = '\0';
    o->first_given = n > 0;
    o->last_given = colon[1] != '\0';
    if (!o->first_given && !o->last_given)
        return 0;
    o->first = 0;
    if (o->first_given) {
        if (!parse_u64(a, MAX_FRAMES, &v))
            return 0;
        o->first = (unsigned)v;
    }
    if (o->last_given) {
        if (!parse_u64(colon + 1, MAX_FRAMES, &v) || v < o->first)
            return 0;
        o->last = (unsigned)v;
    }
    o->range_given = 1;
    return 1;
}

/* ---- output name patterns --------------------------------------------- */

/* Accept exactly one %d, %i or %u with flags from "-+ 0" and a width;
   "%%" is a literal percent sign. Anything else could read arguments
   that are not there, so it is refused. */
static int pattern_parse(const char *s, pattern *p, const char **why)
{
    const char *c;
    int found = 0;
    memset(p, 0, sizeof(*p));
    for (c = s; *c; c++) {
        size_t nf = 0;
        if (*c != '%')
            continue;
        if (c[1] == '%') {
            c++;
            continue;
        }
        c++;
        while (*c && strchr("-+ 0", *c) != NULL) {
            if (nf < sizeof(p->flags) - 1 && strchr(p->flags, *c) == NULL)
                p->flags[nf++] = *c;
            c++;
        }
        while (*c >= '0' && *c <= '9') {
            p->width = p->width * 10 + (unsigned)(*c - '0');
            if (p->width > 64) {
                *why = "the field width is above 64";
                return 0;
            }
            c++;
        }
        if (*c != 'd' && *c != 'i' && *c != 'u') {
            *why = "only %d, %i or %u (with flags -+0 or space and a width) "
                   "may appear";
            return 0;
        }
        if (found++) {
            *why = "it has more than one conversion";
            return 0;
        }
        p->conv = *c;
    }
    if (!found) {
        *why = "it has no integer conversion such as %04d";
        return 0;
    }
    return 1;
}

/* The name of frame i: the pattern formatted by hand, so that the user's
   text is never a printf format. */
static int pattern_format(const char *s, const pattern *p, unsigned i, char *out, size_t size)
{
    char digits[32], field[128];
    const char *sign = "";
    size_t o = 0, nd, len, pad;
    const char *c;
    int left = strchr(p->flags, '-') != NULL;
    int zero = !left && strchr(p->flags, '0') != NULL;

    if (p->conv != 'u') {
        if (strchr(p->flags, '+'))
            sign = "+";
        else if (strchr(p->flags, ' '))
            sign = " ";
    }
    nd = (size_t)snprintf(digits, sizeof(digits), "%u", i);
    len = strlen(sign) + nd;
    pad = p->width > len ? p->width - len : 0;
    if (left)
        snprintf(field, sizeof(field), "%s%s%*s", sign, digits, (int)pad, "");
    else if (zero)
        snprintf(field, sizeof(field), "%s%.*s%s", sign, (int)pad,
                 "0000000000000000000000000000000000000000000000000000000000000000", digits);
    else
        snprintf(field, sizeof(field), "%*s%s%s", (int)pad, "", sign, digits);

    for (c = s; *c; c++) {
        const char *piece = c;
        size_t n = 1;
        if (*c == '%' && c[1] == '%') {
            c++;
        } else if (*c == '%') {
            while (*c != 'd' && *c != 'i' && *c != 'u')
                c++;
            piece = field;
            n = strlen(field);
        }
        if (o + n >= size)
            return 0;
        memcpy(out + o, piece, n);
        o += n;
    }
    out[o] = '\0';
    return 1;
}

/* ---- the command line ------------------------------------------------- */

/* The index of v among the n keywords of an option, or -1. */
static int keyword_index(const char *v, const char *const *keywords, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (strcmp(v, keywords[i]) == 0)
            return (int)i;
    return -1;
}
#define KEYWORD(v, keywords) keyword_index(v, keywords, sizeof(keywords) / sizeof(keywords[0]))

static int usage_error(const char *fmt, ...)
{
    va_list ap;
    fputs("shearwarp: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputs(" (see shearwarp --help)\n", stderr);
    return EXIT_USAGE;
}

/* Options that describe a raw file, meaningless with --demo. */
static const char *const raw_only[] = {"--dims",         "--type",    "--endian",
                                       "--header-bytes", "--spacing", "--max-voxels"};

/* Returns -1 to go on, or an exit status. */
static int parse_args(int argc, char **argv, options *o)
{
    int i;

    memset(o, 0, sizeof(*o));
    sw_volume_desc_init(&o->desc);
    sw_render_options_init(&o->render);
    /* an encoding only along the axes the frames look along: one for a
       single view (a turntable makes the others as it turns) */
    o->render.encode_on_demand = 1;
    sw_view_init(&o->view);
    o->width = o->height = 512;
    o->frames = 1;
    o->axis = 'y';
    o->bit_depth = 8;
    o->depth_threshold = 0.5;

    /* Options that choose which frames run or how the run reports are
       left out of the images' metadata, so that any split of a sequence
       gives the same bytes. NULL (no memory) only keeps them in. */
    o->omit = calloc((size_t)argc + 1, 1);
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v = NULL, *eq;
        char name[64];
        double d[4];
        int first_arg = i;
        uint64_t u;

        if (a[0] != '-' || a[1] == '\0') {
            if (o->input != NULL)
                return usage_error("more than one INPUT: '%s' and '%s'", o->input, a);
            o->input = a;
            continue;
        }
        if (strcmp(a, "--") == 0) {
            if (i + 1 < argc && o->input == NULL && i + 2 == argc) {
                o->input = argv[i + 1];
                break;
            }
            return usage_error("'--' must be followed by exactly one INPUT");
        }
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            fputs(usage_text, stdout);
            return fflush(stdout) == 0 ? 0 : EXIT_IOERR;
        }
        if (strcmp(a, "--version") == 0) {
            printf("shearwarp %s\n", sw_version());
            return fflush(stdout) == 0 ? 0 : EXIT_IOERR;
        }
        if (strcmp(a, "--demo") == 0) {
            o->demo = 1;
            continue;
        }
        if (strcmp(a, "--allow-any-data-path") == 0) {
            o->allow_any_data_path = 1;
            continue;
        }
        if (strcmp(a, "--depth") == 0 || strcmp(a, "--quiet") == 0 ||
            strcmp(a, "--stats-per-frame") == 0) {
            *(a[2] == 'd' ? &o->depth : a[2] == 'q' ? &o->quiet : &o->stats_per_frame) = 1;
            if (o->omit != NULL && a[2] != 'd')
                o->omit[i] = 1;
            continue;
        }
        /* Every other option takes a value: "--opt VALUE" or "--opt=VALUE". */
        eq = strncmp(a, "--", 2) == 0 ? strchr(a, '=') : NULL;
        if (eq != NULL) {
            size_t n = (size_t)(eq - a);
            if (n >= sizeof(name))
                return usage_error("unknown option '%s'", a);
            memcpy(name, a, n);
            name[n] = '\0';
            v = eq + 1;
        } else {
            if (strlen(a) >= sizeof(name))
                return usage_error("unknown option '%s'", a);
            memcpy(name, a, strlen(a) + 1);
        }

#define IS(opt) (strcmp(name, opt) == 0)
        if (!(IS("-o") || IS("--output") || IS("--dims") || IS("--type") || IS("--endian") ||
              IS("--header-bytes") || IS("--spacing") || IS("--max-voxels") || IS("--tf") ||
              IS("--labels") || IS("--window") || IS("--level") || IS("--min-opacity") ||
              IS("--max-opacity") || IS("--composite") || IS("--azimuth") || IS("--quality") ||
              IS("--supersample") || IS("--slice-samples") || IS("--warp-filter") ||
              IS("--normals") || IS("--axis-blend") || IS("--isa") || IS("--elevation") ||
              IS("--roll") || IS("--zoom") || IS("--size") || IS("--shading") ||
              IS("--light") || IS("--material") || IS("--background") || IS("--frames") ||
              IS("--step") || IS("--threads") || IS("--stats") || IS("--turntable") ||
              IS("--axis") || IS("--frame-range") || IS("--bit-depth") ||
              IS("--depth-threshold")))
            return usage_error("unknown option '%s'", name);
        if (v == NULL) {
            if (i + 1 >= argc)
                return usage_error("%s needs a value", name);
            v = argv[++i];
        }

        if (IS("-o") || IS("--output")) {
            if (*v == '\0')
                return usage_error("%s: empty file name", name);
            o->output = v;
        } else if (IS("--stats")) {
            if (*v == '\0')
                return usage_error("--stats: empty file name");
            o->stats_path = v;
        } else if (IS("--tf")) {
            o->tf_path = v;
        } else if (IS("--labels")) {
            o->labels_path = v;
        } else if (IS("--window")) {
            if (!cli_parse_double(v, &o->window) || !(o->window > 0))
                return usage_error("--window '%s': expected a width > 0 in data "
                                   "units",
                                   v);
            o->window_given = 1;
        } else if (IS("--level")) {
            if (!cli_parse_double(v, &o->level))
                return usage_error("--level '%s': expected a number (the "
                                   "window's centre, data units)",
                                   v);
            o->level_given = 1;
        } else if (IS("--dims")) {
            if (!parse_size_list(v, 3, UINT32_MAX, o->desc.dims))
                return usage_error("--dims '%s': expected WxHxD, three whole "
                                   "numbers >= 1 such as 128x128x84",
                                   v);
        } else if (IS("--type")) {
            if (sw_scalar_parse(v, &o->desc.type) != SW_OK)
                return usage_error("--type '%s': expected uint8, int8, uint16, "
                                   "int16, uint32, int32, float32 or float64",
                                   v);
        } else if (IS("--endian")) {
            static const char *const names[] = {"little", "big"};
            static const sw_endian orders[] = {SW_LITTLE_ENDIAN, SW_BIG_ENDIAN};
            const int k = KEYWORD(v, names);
            if (k < 0)
                return usage_error("--endian '%s': expected little or big", v);
            o->desc.endian = orders[k];
        } else if (IS("--header-bytes")) {
            if (!parse_u64(v, UINT64_MAX, &o->desc.offset))
                return usage_error("--header-bytes '%s': expected a whole number "
                                   ">= 0",
                                   v);
        } else if (IS("--spacing")) {
            if (!parse_list(v, ',', 3, d) || !(d[0] > 0 && d[1] > 0 && d[2] > 0))
                return usage_error("--spacing '%s': expected SX,SY,SZ, three "
                                   "numbers > 0",
                                   v);
            memcpy(o->desc.spacing, d, sizeof(o->desc.spacing));
        } else if (IS("--max-voxels")) {
            if (!parse_u64(v, UINT64_MAX, &u) || u == 0)
                return usage_error("--max-voxels '%s': expected a whole number "
                                   ">= 1",
                                   v);
            o->desc.max_voxels = u;
        } else if (IS("--min-opacity")) {
            if (!cli_parse_double(v, &d[0]) || d[0] < 0 || d[0] >= 1)
                return usage_error("--min-opacity '%s': expected a number in "
                                   "[0,1)",
                                   v);
            o->render.min_opacity = d[0];
        } else if (IS("--max-opacity")) {
            if (!cli_parse_double(v, &d[0]) || d[0] <= 0 || d[0] > 1)
                return usage_error("--max-opacity '%s': expected a number in "
                                   "(0,1]",
                                   v);
            o->render.max_opacity = d[0];
        } else if (IS("--composite")) {
            static const char *const names[] = {"ruler", "float", "color-ruler",
                                                "preintegrated", "auto"};
            static const sw_composite modes[] = {SW_COMPOSITE_RULER, SW_COMPOSITE_FLOAT,
                                                 SW_COMPOSITE_COLOR_RULER,
                                                 SW_COMPOSITE_PREINTEGRATED, SW_COMPOSITE_AUTO};
            const int k = KEYWORD(v, names);
            if (k < 0)
                return usage_error("--composite '%s': expected ruler, float, "
                                   "color-ruler, preintegrated or auto",
                                   v);
            o->render.composite = modes[k];
        } else if (IS("--quality")) {
            /* supersample and slice samples of each level */
            static const char *const names[] = {"fast", "normal", "high", "best"};
            static const unsigned super[] = {1, 1, 2, 2};
            static const unsigned slices[] = {1, SW_SLICE_SAMPLES_AUTO, SW_SLICE_SAMPLES_AUTO,
                                              2};
            const int k = KEYWORD(v, names);
            if (k < 0)
                return usage_error("--quality '%s': expected fast, normal, high or best", v);
            o->render.supersample = super[k];
            o->render.slice_samples = slices[k];
        } else if (IS("--isa")) {
            static const char *const names[] = {"auto", "baseline", "avx2"};
            static const sw_isa sets[] = {SW_ISA_AUTO, SW_ISA_BASELINE, SW_ISA_AVX2};
            const int k = KEYWORD(v, names);
            if (k < 0)
                return usage_error("--isa '%s': expected auto, baseline or avx2", v);
            o->render.isa = sets[k];
        } else if (IS("--warp-filter")) {
            static const char *const names[] = {"cubic", "catmull-rom", "bilinear"};
            static const sw_warp_filter filters[] = {SW_WARP_CUBIC, SW_WARP_CATMULL_ROM,
                                                     SW_WARP_BILINEAR};
            const int k = KEYWORD(v, names);
            if (k < 0)
                return usage_error(
                    "--warp-filter '%s': expected cubic, catmull-rom or bilinear", v);
            o->render.warp_filter = filters[k];
        } else if (IS("--axis-blend")) {
            if (!cli_parse_double(v, &d[0]) || !(d[0] >= 0.0 && d[0] <= SW_MAX_AXIS_BLEND))
                return usage_error("--axis-blend '%s': expected degrees 0..%g", v,
                                   SW_MAX_AXIS_BLEND);
            o->render.axis_blend = d[0];
        } else if (IS("--normals")) {
            static const char *const names[] = {"central", "sharp"};
            static const sw_normals estimators[] = {SW_NORMALS_CENTRAL, SW_NORMALS_SHARP};
            const int k = KEYWORD(v, names);
            if (k < 0)
                return usage_error("--normals '%s': expected central or sharp", v);
            o->render.normals = estimators[k];
        } else if (IS("--supersample") || IS("--slice-samples")) {
            const unsigned most =
                IS("--supersample") ? SW_MAX_SUPERSAMPLE : SW_MAX_SLICE_SAMPLES;
            if (IS("--slice-samples") && strcmp(v, "auto") == 0)
                d[0] = SW_SLICE_SAMPLES_AUTO;
            else if (!cli_parse_double(v, &d[0]) || d[0] != floor(d[0]) || d[0] < 1 ||
                     d[0] > most)
                return usage_error("%s '%s': expected a whole number 1..%u%s", name, v, most,
                                   IS("--slice-samples") ? " or auto" : "");
            if (IS("--supersample"))
                o->render.supersample = (unsigned)d[0];
            else
                o->render.slice_samples = (unsigned)d[0];
        } else if (IS("--azimuth") || IS("--elevation") || IS("--roll")) {
            if (!cli_parse_double(v, &d[0]) || fabs(d[0]) > 1e6)
                return usage_error("%s '%s': expected an angle in degrees", name, v);
            if (IS("--azimuth"))
                o->view.azimuth = d[0];
            else if (IS("--elevation"))
                o->view.elevation = d[0];
            else
                o->view.roll = d[0];
            o->angle_given = 1;
        } else if (IS("--zoom")) {
            if (!cli_parse_double(v, &d[0]) || !(d[0] > 0) || d[0] > 1e4)
                return usage_error("--zoom '%s': expected a number > 0 (at most "
                                   "10000)",
                                   v);
            o->view.zoom = d[0];
            o->zoom_given = 1;
        } else if (IS("--size")) {
            uint32_t wh[2];
            if (!parse_size_list(v, 2, SW_MAX_IMAGE, wh))
                return usage_error("--size '%s': expected WxH, each 1..%u", v, SW_MAX_IMAGE);
            o->width = wh[0];
            o->height = wh[1];
        } else if (IS("--shading")) {
            static const char *const names[] = {"off", "on"};
            const int k = KEYWORD(v, names);
            if (k < 0)
                return usage_error("--shading '%s': expected on or off", v);
            o->render.shading = k;
        } else if (IS("--light")) {
            double len;
            if (!parse_list(v, ',', 3, d))
                return usage_error("--light '%s': expected X,Y,Z", v);
            len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            if (!(len > 0) || !isfinite(len))
                return usage_error("--light '%s': the direction must not be 0,0,0", v);
            if (o->lights_given >= SW_MAX_LIGHTS)
                return usage_error("--light: at most %d lights", SW_MAX_LIGHTS);
            o->render.lights[o->lights_given][0] = d[0] / len;
            o->render.lights[o->lights_given][1] = d[1] / len;
            o->render.lights[o->lights_given][2] = d[2] / len;
            o->render.nlights = (unsigned)++o->lights_given;
        } else if (IS("--material")) {
            if (!parse_list(v, ',', 4, d) || d[0] < 0 || d[1] < 0 || d[2] < 0 || d[3] < 0)
                return usage_error("--material '%s': expected KA,KD,KS,SHININESS, "
                                   "four numbers >= 0",
                                   v);
            o->render.ambient = d[0];
            o->render.diffuse = d[1];
            o->render.specular = d[2];
            o->render.shininess = d[3];
        } else if (IS("--background")) {
            o->transparent = strcmp(v, "transparent") == 0;
            if (!o->transparent && (!parse_list(v, ',', 3, d) || d[0] < 0 || d[0] > 1 ||
                                    d[1] < 0 || d[1] > 1 || d[2] < 0 || d[2] > 1))
                return usage_error("--background '%s': expected R,G,B, each 0..1, "
                                   "or transparent",
                                   v);
            if (!o->transparent)
                memcpy(o->render.background, d, sizeof(o->render.background));
        } else if (IS("--frames") || IS("--turntable")) {
            if (!parse_u64(v, MAX_FRAMES, &u) || u == 0)
                return usage_error("%s '%s': expected a whole number "
                                   "1..%d",
                                   name, v, MAX_FRAMES);
            o->frames = (unsigned)u;
            *(IS("--frames") ? &o->frames_given : &o->turntable_given) = 1;
        } else if (IS("--axis")) {
            if (strcmp(v, "x") != 0 && strcmp(v, "y") != 0 && strcmp(v, "z") != 0)
                return usage_error("--axis '%s': expected x, y or z", v);
            o->axis = v[0];
        } else if (IS("--frame-range")) {
            if (!parse_range(v, o))
                return usage_error("--frame-range '%s': expected A:B, A: or :B "
                                   "with frame numbers A <= B (from 0)",
                                   v);
        } else if (IS("--bit-depth")) {
            if (strcmp(v, "8") != 0 && strcmp(v, "16") != 0)
                return usage_error("--bit-depth '%s': expected 8 or 16", v);
            o->bit_depth = (unsigned)atoi(v);
            o->bit_depth_given = 1;
        } else if (IS("--depth-threshold")) {
            if (!cli_parse_double(v, &d[0]) || !(d[0] > 0 && d[0] < 1))
                return usage_error("--depth-threshold '%s': expected a number in "
                                   "(0,1)",
                                   v);
            o->depth_threshold = d[0];
            o->depth_threshold_given = 1;
        } else if (IS("--step")) {
            if (!cli_parse_double(v, &d[0]) || fabs(d[0]) > 1e6)
                return usage_error("--step '%s': expected an angle in degrees", v);
            o->step = d[0];
            o->step_given = 1;
        } else if (IS("--threads")) {
            if (!parse_u64(v, MAX_THREADS, &u))
                return usage_error("--threads '%s': expected a whole number "
                                   "0..%d",
                                   v, MAX_THREADS);
            o->render.threads = (unsigned)u;
        }
        if (o->omit != NULL && (IS("--frame-range") || IS("--stats") || IS("--threads")))
            memset(o->omit + first_arg, 1, (size_t)(i - first_arg + 1));
        if (!o->input_option) {
            size_t k;
            for (k = 0; k < sizeof(raw_only) / sizeof(raw_only[0]); k++)
                if (IS(raw_only[k])) {
                    o->input_option = 1;
                    o->input_option_name = raw_only[k];
                }
        }
#undef IS
    }

    if (o->demo && o->input != NULL)
        return usage_error("give either INPUT or --demo, not both");
    if (o->demo && o->input_option)
        return usage_error("%s describes a raw INPUT; --demo has none", o->input_option_name);
    if (!o->demo && o->input == NULL)
        return usage_error("no INPUT (or --demo) given");
    if (o->window_given != o->level_given)
        return usage_error("--window and --level go together");
    if (o->window_given && o->tf_path != NULL)
        return usage_error("give --tf or --window/--level, not both");
    if (o->labels_path != NULL && (o->tf_path != NULL || o->window_given || o->demo))
        return usage_error("--labels classifies a label INPUT: not with --tf, "
                           "--window or --demo");
    if (info_mode)
        return o->demo ? usage_error("info needs an INPUT, not --demo") : -1;
    if (o->output == NULL)
        return usage_error("no output file: use -o OUT.png");
    if (o->demo && !o->angle_given) {
        o->view.azimuth = DEMO_AZIMUTH;
        o->view.elevation = DEMO_ELEVATION;
    }
    if (o->demo && !o->zoom_given)
        o->view.zoom = DEMO_ZOOM;
    if ((o->render.composite == SW_COMPOSITE_COLOR_RULER ||
         o->render.composite == SW_COMPOSITE_PREINTEGRATED) &&
        (o->render.supersample > 1 || o->render.slice_samples > 1))
        return usage_error("--composite %s takes one sample a slice on the voxel "
                           "grid: not with --quality high or best, --supersample or "
                           "--slice-samples above 1",
                           o->render.composite == SW_COMPOSITE_COLOR_RULER ? "color-ruler"
                                                                           : "preintegrated");
    if (o->turntable_given && (o->frames_given || o->step_given))
        return usage_error("--turntable N is a full turn in N frames; give it "
                           "or --frames N --step DEG, not both");
    if (!o->step_given)
        o->step = 360.0 / o->frames;
    if (!o->range_given || !o->last_given)
        o->last = o->frames - 1;
    if (o->first > o->last || o->last >= o->frames)
        return usage_error("--frame-range %u:%u: the sequence has frames 0..%u", o->first,
                           o->last, o->frames - 1);
    return -1;
}

/* ---- stats ------------------------------------------------------------ */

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
                             unsigned count)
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
            "\"height\":%u,\"ruler_length\":%u}\n",
            median(ms, count), (unsigned long long)st->voxels,
            (unsigned long long)st->nontransparent_voxels, (unsigned long long)st->rle_bytes,
            st->threads, count, composite_name(st->composite), isa_name(st->isa),
            (unsigned)o->width, (unsigned)o->height, (unsigned)st->ruler_length);
}

/* Like the images, the stats file appears whole or not at all (cli.h),
   and it is opened before rendering so that a stats path that cannot be
   created fails before any image is written. */
static int stats_open(const char *path, cli_outfile *sf)
{
    const int rc = cli_outfile_open(path, sf);
    if (rc != 0)
        say("%s", sf->error);
    return rc;
}

static int stats_commit(cli_outfile *sf, const options *o, const sw_stats *st, const double *ms,
                        unsigned count)
{
    int rc;
    if (!o->stats_per_frame) /* else the lines are written already */
        write_stats_json(sf->f, o, st, ms, count);
    if ((rc = cli_outfile_commit(sf)) != 0)
        say("%s", sf->error);
    return rc;
}

/* ---- frames, images, progress ----------------------------------------- */

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

/* Frame i of the sequence: the start view turned by i steps about the
   axis. Computed from i alone, so any split of the sequence into ranges
   renders the same frames. */
static sw_view frame_view(const options *o, unsigned i)
{
    sw_view v = o->view;
    double *angle = o->axis == 'x' ? &v.elevation : o->axis == 'z' ? &v.roll : &v.azimuth;
    *angle = fmod(*angle + i * o->step, 360.0);
    return v;
}

static int stdout_write(void *user, const void *data, size_t size)
{
    (void)user;
    return fwrite(data, 1, size, stdout) == size ? 0 : -1;
}

/* Hold off the signals that end a batch job (SIGINT, SIGTERM, SIGHUP)
   in the calling thread; its mask before goes to old. */
static void hold_signals(sigset_t *old)
{
    sigset_t hold;
    sigemptyset(&hold);
    sigaddset(&hold, SIGINT);
    sigaddset(&hold, SIGTERM);
    sigaddset(&hold, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &hold, old);
}

/* Write one frame in the output's format. An interrupt while a file is
   being written would leave its temporary behind, so the signals that
   end a batch job are held until the write is over (the library's
   threads block every signal, parallel.c, so none of them takes it; a
   turntable's rendering thread holds them too, frame_write_start). */
static int write_image(sw_context *ctx, const options *o, const char *name,
                       const sw_frame *frame, const sw_image_meta *meta)
{
    sigset_t old;
    sw_png_options png;
    sw_status st;

    hold_signals(&old);
    sw_png_options_init(&png);
    png.bit_depth = o->bit_depth;
    png.alpha = o->transparent;
    memcpy(png.background, o->render.background, sizeof(png.background));
    if (o->format == OUT_EXR)
        st = sw_write_exr(ctx, name, frame, meta);
    else if (o->to_stdout)
        st = sw_encode_png_frame(ctx, frame, &png, meta, stdout_write, NULL);
    else
        st = sw_write_png_frame(ctx, name, frame, &png, meta);
    if (st == SW_OK && o->to_stdout && fflush(stdout) != 0) {
        pthread_sigmask(SIG_SETMASK, &old, NULL);
        say("standard output: write failed: %s", strerror(errno));
        return EXIT_IOERR;
    }
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    if (st != SW_OK) {
        if (o->to_stdout && st == SW_ERR_IO) {
            say("standard output: write failed");
            return EXIT_IOERR;
        }
        return fail_lib(ctx, st);
    }
    return 0;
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

/* --stats-per-frame: one self-contained JSON object a line. */
static void write_frame_json(FILE *f, const options *o, const sw_stats *st, unsigned i,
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
            "\"ruler_length\":%u}\n",
            v->azimuth, v->elevation, v->roll, st->render_ms, st->composite_ms, st->warp_ms,
            write_ms, "xyz"[st->principal_axis % 3], st -> threads, st -> classify_ms,
            st -> encode_ms, (unsigned long long)st -> voxels,
            (unsigned long long)st -> nontransparent_voxels,
            (unsigned long long)st -> rle_bytes, composite_name(st->composite),
            isa_name(st->isa), (unsigned)o -> width, (unsigned)o -> height,
            (unsigned)st -> ruler_length);
}

/* The progress line: on a terminal only, rewritten in place with \r. */
typedef struct progress {
    int on;
    unsigned total;
    double start, last;
} progress;

static void progress_start(progress *p, unsigned total, int on)
{
    p->on = on;
    p->total = total;
    p->start = now_ms();
    p->last = -1e9;
}

static void format_duration(double ms, char *out, size_t size)
{
    unsigned long s = (unsigned long)(ms / 1000.0 + 0.5);
    if (s >= 3600)
        snprintf(out, size, "%lu:%02lu:%02lu", s / 3600, s / 60 % 60, s % 60);
    else
        snprintf(out, size, "%lu:%02lu", s / 60, s % 60);
}

static void progress_update(progress *p, unsigned done)
{
    double now = now_ms(), elapsed = now - p->start;
    char line[128], e[32], left[32];

    if (!p->on || (now - p->last < PROGRESS_INTERVAL_MS && done < p->total))
        return;
    p->last = now;
    format_duration(elapsed, e, sizeof(e));
    format_duration(elapsed / done * (p->total - done), left, sizeof(left));
    snprintf(line, sizeof(line), "frame %u of %u, %s elapsed, %s left", done, p->total, e,
             left);
    fprintf(stderr, "\rshearwarp: %-56s", line);
    fflush(stderr);
    progress_shown = 1;
}

static void progress_end(progress *p)
{
    if (p->on && progress_shown) {
        fputc('\n', stderr);
        progress_shown = 0;
    }
}

/* ---- command lines ---------------------------------------------------- */

/* Append s to the buffer as one shell word. */
static void shell_word(char **buf, size_t *len, size_t *cap, const char *s)
{
    static const char safe[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                               "0123456789%+,-./:=@_";
    size_t need = 4 * strlen(s) + 4, i;
    int quote = *s == '\0' || strspn(s, safe) != strlen(s);
    char *p;

    if (*buf == NULL)
        return;
    if (*len + need >= *cap) {
        *cap = 2 * (*len + need);
        p = realloc(*buf, *cap);
        if (p == NULL) {
            free(*buf);
            *buf = NULL;
            return;
        }
        *buf = p;
    }
    p = *buf + *len;
    if (*len > 0)
        *p++ = ' ';
    if (quote)
        *p++ = '\'';
    for (i = 0; s[i]; i++) {
        if (s[i] == '\'') { /* close, escaped quote, reopen */
            memcpy(p, "'\\''", 4);
            p += 4;
        } else {
            *p++ = s[i];
        }
    }
    if (quote)
        *p++ = '\'';
    *p = '\0';
    *len = (size_t)(p - *buf);
}

/* The command line for the images' metadata, less the arguments marked
   in omit; NULL without memory. */
static char *command_line(int argc, char **argv, const unsigned char *omit)
{
    size_t len = 0, cap = 256;
    char *buf = malloc(cap);
    int i;
    if (buf != NULL)
        buf[0] = '\0';
    for (i = 0; i < argc; i++)
        if (omit == NULL || !omit[i])
            shell_word(&buf, &len, &cap, i == 0 ? "shearwarp" : argv[i]);
    return buf;
}

/* The video to suggest: the pattern's text before its conversion, less
   trailing separators, plus .mp4 ("head_%04d.png" -> "head.mp4"). */
static void video_name(const char *pat_text, char *out, size_t size)
{
    const char *c = pat_text;
    size_t n;
    while (*c && !(c[0] == '%' && c[1] != '%'))
        c += c[0] == '%' ? 2 : 1;
    n = (size_t)(c - pat_text);
    while (n > 0 && strchr("_-. ", pat_text[n - 1]) != NULL)
        n--;
    if (n == 0 || pat_text[n - 1] == '/')
        snprintf(out, size, "%.*svideo.mp4", (int)n, pat_text);
    else
        snprintf(out, size, "%.*s.mp4", (int)n, pat_text);
}

/* After an animation: the ffmpeg command that makes it a video. */
static void video_hint(const options *o)
{
    size_t len = 0, cap = 512;
    char *cmd = malloc(cap), start[32], frames[32], fps[16], video[4096];
    int odd = (o->width | o->height) & 1;

    if (cmd == NULL)
        return;
    cmd[0] = '\0';
    snprintf(fps, sizeof(fps), "%d", VIDEO_FPS);
    snprintf(start, sizeof(start), "%u", o->first);
    snprintf(frames, sizeof(frames), "%u", o->last - o->first + 1);
    video_name(o->output, video, sizeof(video));
    shell_word(&cmd, &len, &cap, "ffmpeg");
    shell_word(&cmd, &len, &cap, "-framerate");
    shell_word(&cmd, &len, &cap, fps);
    if (o->format == OUT_EXR) { /* EXR is linear: show it as sRGB */
        shell_word(&cmd, &len, &cap, "-apply_trc");
        shell_word(&cmd, &len, &cap, "iec61966_2_1");
    }
    shell_word(&cmd, &len, &cap, "-start_number");
    shell_word(&cmd, &len, &cap, start);
    shell_word(&cmd, &len, &cap, "-i");
    shell_word(&cmd, &len, &cap, o->output);
    shell_word(&cmd, &len, &cap, "-frames:v");
    shell_word(&cmd, &len, &cap, frames);
    if (odd) {
        shell_word(&cmd, &len, &cap, "-vf");
        shell_word(&cmd, &len, &cap, "pad=ceil(iw/2)*2:ceil(ih/2)*2");
    }
    shell_word(&cmd, &len, &cap, "-c:v");
    shell_word(&cmd, &len, &cap, "libx264");
    shell_word(&cmd, &len, &cap, "-pix_fmt");
    shell_word(&cmd, &len, &cap, "yuv420p");
    shell_word(&cmd, &len, &cap, video);
    if (cmd == NULL)
        return;
    if (odd)
        say("warning: the size %ux%u is odd, which H.264 refuses; the command "
            "below pads it by a pixel",
            (unsigned)o->width, (unsigned)o->height);
    say("to make a video: %s", cmd);
    free(cmd);
}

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
    } else {
        return usage_error("-o '%s': the name must end in .png or .exr (or be "
                           "'-' for PNG on standard output)",
                           o->output);
    }
    if (o->depth && o->format != OUT_EXR)
        return usage_error("--depth needs an EXR output (-o NAME.exr)");
    if (o->depth_threshold_given && !o->depth)
        return usage_error("--depth-threshold needs --depth");
    if (o->bit_depth_given && o->format != OUT_PNG)
        return usage_error("--bit-depth is for PNG; EXR is always half float");
    return -1;
}

/* ---- main ------------------------------------------------------------- */

/* ---- input ------------------------------------------------------------ */

static sw_status open_input(sw_context *ctx, const options *o, sw_volume **vol,
                            sw_file_info *info)
{
    sw_open_options oo;
    sw_open_options_init(&oo);
    oo.raw = o->desc;
    oo.max_voxels = o->desc.max_voxels;
    oo.allow_any_data_path = o->allow_any_data_path;
    return sw_volume_open(ctx, o->input, &oo, vol, info);
}

/* "shearwarp info INPUT": what a user needs to write a transfer function. */
static int run_info(const options *o)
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
    st = open_input(ctx, o, &vol, &h);
    if (st != SW_OK) {
        rc = fail_lib(ctx, st);
        sw_context_destroy(ctx);
        return rc;
    }
    sw_volume_get_desc(vol, &d);
    sw_volume_range(vol, &lo, &hi);
    printf("file:      %s\n", o->input);
    printf("format:    %s%s\n", sw_format_name(h.format),
           h.encoding == SW_ENCODING_GZIP ? ", gzip" : "");
    if (h.data_file[0] != '\0')
        printf("data file: %s\n", h.data_file);
    printf("dims:      %u x %u x %u (%llu voxels)\n", (unsigned)d.dims[0], (unsigned)d.dims[1],
           (unsigned)d.dims[2], (unsigned long long)d.dims[0] * d.dims[1] * d.dims[2]);
    printf("type:      %s", sw_scalar_name(h.type));
    if (sw_scalar_size(h.type) > 1)
        printf(", %s endian", h.endian == SW_BIG_ENDIAN ? "big" : "little");
    if (h.scale != 1.0 || h.shift != 0.0)
        printf("; values = stored * %.9g + %.9g, as %s", h.scale, h.shift,
               sw_scalar_name(d.type));
    printf("\nspacing:   %.9g x %.9g x %.9g\n", d.spacing[0], d.spacing[1], d.spacing[2]);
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
    if (fflush(stdout) != 0) {
        say("standard output: write failed: %s", strerror(errno));
        rc = EXIT_IOERR;
    }
    sw_volume_destroy(vol);
    sw_context_destroy(ctx);
    return rc;
}

/*
 * A frame written while the next one renders. Rendering keeps every core
 * busy for a few milliseconds, and PNG encoding one core for longer (22 ms
 * for a 512x512 frame of Colin27 against a 10 ms render on two threads),
 * so a turntable writes each frame on a thread of its own while the next
 * renders into a second buffer. The writer has a context of its own (the
 * renderer's reports its errors), and the frames' statistics and progress
 * are reported in order once each write is joined. The signals that
 * write_image holds off stay held in the rendering thread too while a
 * write is in flight, so that none ends the process with a temporary file
 * left behind.
 */
typedef struct frame_write {
    pthread_t thread;
    int active;   /* started and not yet joined                 */
    int in_place; /* written by the rendering thread instead    */
    int rc;       /* write_image's                              */
    sw_context *ctx;
    const options *o;
    const sw_image_meta *meta;
    sw_frame frame;
    char *name;
    sw_stats stats; /* the frame's, for the per-frame statistics  */
    sw_view view;
    unsigned index;
    double ms;
    sigset_t old_mask; /* the rendering thread's before the write    */
} frame_write;

static void *frame_write_main(void *arg)
{
    frame_write *w = arg;
    const double t0 = now_ms();
    w->rc = write_image(w->ctx, w->o, w->name, &w->frame, w->meta);
    w->ms = now_ms() - t0;
    return NULL;
}

static void frame_write_start(frame_write *w)
{
    hold_signals(&w->old_mask);
    w->active = 1;
    /* no thread to be had: the write, here and now */
    w->in_place = pthread_create(&w->thread, NULL, frame_write_main, w) != 0;
    if (w->in_place)
        frame_write_main(w);
}

/* Wait for the write in flight, if any; its status. */
static int frame_write_join(frame_write *w)
{
    if (!w->active)
        return 0;
    if (!w->in_place)
        pthread_join(w->thread, NULL);
    pthread_sigmask(SIG_SETMASK, &w->old_mask, NULL);
    w->active = 0;
    return w->rc;
}

/* frame_write_join, and once a frame is written, its statistics line (to
   stats, with --stats-per-frame) and the progress: frames_done. */
static int frame_write_finish(frame_write *w, FILE *stats, progress *prog, unsigned frames_done)
{
    const int was_active = w->active, rc = frame_write_join(w);
    if (rc != 0 || !was_active)
        return rc;
    if (w->o->stats_per_frame)
        write_frame_json(stats, w->o, &w->stats, w->index, &w->view, w->name, w->ms);
    progress_update(prog, frames_done);
    return 0;
}

static int run(const options *o, const pattern *pat)
{
    sw_context *ctx = NULL;
    sw_volume *vol = NULL;
    sw_transfer *tf = NULL;
    sw_renderer *r = NULL;
    sw_stats stats;
    cli_outfile sf;
    sw_frame frame, frames[2];
    frame_write w;
    sw_image_meta meta;
    progress prog;
    char software[64];
    double *ms = NULL;
    size_t name_size = strlen(o->output) + 128;
    size_t pixels = (size_t)o->width * o->height; /* <= 2^28 */
    char *name = NULL, *names[2] = {NULL, NULL};
    sw_status st;
    int rc = 0, overlap;
    unsigned count = o->last - o->first + 1, k;

    memset(&frame, 0, sizeof(frame));
    memset(frames, 0, sizeof(frames));
    memset(&w, 0, sizeof(w));

    memset(&stats, 0, sizeof(stats));
    memset(&sf, 0, sizeof(sf));
    if (o->stats_path != NULL && (rc = stats_open(o->stats_path, &sf)) != 0)
        return rc;
    st = sw_context_create(&cli_allocator, &ctx);
    if (st != SW_OK) {
        say("cannot create a context: %s", sw_strerror(st));
        cli_outfile_abandon(&sf);
        return cli_exit_for(st);
    }
    if (o->demo)
        st = sw_volume_create_demo(ctx, DEMO_SIZE, &vol);
    else
        st = open_input(ctx, o, &vol, NULL);
    if (st == SW_OK && o->labels_path != NULL) {
        sw_labels *labels = NULL;
        st = sw_labels_load(ctx, o->labels_path, &labels);
        if (st == SW_OK)
            st = sw_renderer_create_labels(ctx, vol, labels, &o->render, &r);
        sw_labels_destroy(labels);
    } else if (st == SW_OK)
        st = sw_transfer_create(ctx, &tf);
    if (st == SW_OK && r == NULL) {
        if (o->tf_path != NULL) {
            st = sw_transfer_load(tf, o->tf_path);
        } else if (o->demo) {
            st = sw_transfer_demo(tf);
        } else if (o->window_given) {
            st = sw_transfer_ramp(tf, o->level - 0.5 * o->window, o->level + 0.5 * o->window,
                                  WINDOW_ALPHA);
        } else {
            double lo, hi;
            sw_volume_range(vol, &lo, &hi);
            st = sw_transfer_ramp(tf, lo + 0.25 * (hi - lo), lo + 0.75 * (hi - lo), 0.5);
        }
    }
    if (st == SW_OK && r == NULL)
        st = sw_renderer_create(ctx, vol, tf, &o->render, &r);
    if (st != SW_OK) {
        rc = fail_lib(ctx, st);
        goto done;
    }
    /* The renderer keeps what it needs; free the input early. */
    sw_transfer_destroy(tf);
    tf = NULL;
    sw_volume_destroy(vol);
    vol = NULL;

    frame.width = o->width;
    frame.height = o->height;
    frame.rgba_stride = (size_t)o->width * 4;
    frame.depth_stride = o->width;
    frame.depth_threshold = o->depth_threshold;
    frame.rgba = cli_alloc(NULL, pixels * 4 * sizeof(float));
    if (o->depth)
        frame.depth = cli_alloc(NULL, pixels * sizeof(float));
    ms = malloc(count * sizeof(*ms));
    name = malloc(name_size);
    if (frame.rgba == NULL || (o->depth && frame.depth == NULL) || ms == NULL || name == NULL) {
        say("out of memory for a %ux%u image", (unsigned)o->width, (unsigned)o->height);
        rc = EXIT_SOFTWARE;
        goto done;
    }
    /* frames written while the next renders: a second buffer, a second
       name and the writer's context; without them, one after the other */
    frames[0] = frames[1] = frame;
    frames[1].rgba = frames[1].depth = NULL; /* its own, or none */
    names[0] = name;
    overlap = count > 1;
    if (overlap) {
        frames[1].rgba = cli_alloc(NULL, pixels * 4 * sizeof(float));
        frames[1].depth = o->depth ? cli_alloc(NULL, pixels * sizeof(float)) : NULL;
        names[1] = malloc(name_size);
        overlap = frames[1].rgba != NULL && (!o->depth || frames[1].depth != NULL) &&
                  names[1] != NULL && sw_context_create(&cli_allocator, &w.ctx) == SW_OK;
    }
    snprintf(software, sizeof(software), "shearwarp %s", sw_version());
    meta.software = software;
    meta.command_line = o->command_line;

    progress_start(&prog, count, !o->quiet && count > 1 && isatty(2));
    for (k = 0; k < count; k++) {
        const unsigned i = o->first + k, b = overlap ? k & 1u : 0u;
        sw_view view = frame_view(o, i);
        double t0;

        /* buffer b is free: the write in flight, if any, is the other's */
        st = sw_render_frame(r, &view, &frames[b]);
        if (st != SW_OK) {
            rc = fail_lib(ctx, st);
            goto done;
        }
        sw_renderer_get_stats(r, &stats);
        ms[k] = stats.render_ms;
        if (pat->conv == 0)
            snprintf(names[b], name_size, "%s", o->output);
        else if (!pattern_format(o->output, pat, i, names[b], name_size)) {
            say("%s: frame name too long", o->output);
            rc = EXIT_USAGE;
            goto done;
        }
        if (overlap) {
            /* the previous frame's write done, this one's started */
            if ((rc = frame_write_finish(&w, sf.f, &prog, k)) != 0)
                goto done;
            w.o = o;
            w.meta = &meta;
            w.frame = frames[b];
            w.name = names[b];
            w.stats = stats;
            w.view = view;
            w.index = i;
            frame_write_start(&w);
            continue;
        }
        t0 = now_ms();
        if ((rc = write_image(ctx, o, names[b], &frames[b], &meta)) != 0)
            goto done;
        if (o->stats_per_frame)
            write_frame_json(sf.f, o, &stats, i, &view, names[b], now_ms() - t0);
        progress_update(&prog, k + 1);
    }
    if ((rc = frame_write_finish(&w, sf.f, &prog, count)) != 0)
        goto done;
    progress_end(&prog);
    if (o->stats_path != NULL)
        rc = stats_commit(&sf, o, &stats, ms, count);
    if (rc == 0 && pat->conv != 0 && !o->quiet)
        video_hint(o);

done:
    /* a write still in flight when a frame failed: its file is whole or
       not there, and the first failure is the one reported */
    if (w.active) {
        const int wrc = frame_write_join(&w);
        if (rc == 0)
            rc = wrc;
    }
    sw_context_destroy(w.ctx);
    cli_outfile_abandon(&sf);
    free(name);
    free(names[1]);
    free(ms);
    free(frame.rgba);
    free(frame.depth);
    free(frames[1].rgba);
    free(frames[1].depth);
    sw_renderer_destroy(r);
    sw_transfer_destroy(tf);
    sw_volume_destroy(vol);
    sw_context_destroy(ctx);
    return rc;
}

int main(int argc, char **argv)
{
    options o;
    pattern pat;
    const char *why = "";
    int rc;

    if (argc > 1 && strcmp(argv[1], "info") == 0) {
        info_mode = 1;
        rc = parse_args(argc - 1, argv + 1, &o);
        if (rc < 0)
            rc = run_info(&o);
        free(o.omit);
        return rc;
    }
    rc = parse_args(argc, argv, &o);
    if (rc >= 0) {
        free(o.omit);
        return rc;
    }
    memset(&pat, 0, sizeof(pat));
    if (o.frames > 1 && !pattern_parse(o.output, &pat, &why)) {
        free(o.omit);
        return usage_error("-o '%s': with %u frames the name must be a "
                           "pattern, but %s",
                           o.output, o.frames, why);
    }
    if ((rc = check_output(&o)) >= 0) {
        free(o.omit);
        return rc;
    }
    o.command_line = command_line(argc, argv, o.omit);
    rc = run(&o, &pat);
    free(o.command_line);
    free(o.omit);
    return rc;
}
