/*
 * shearwarp.c - the command-line renderer: read a raw volume (or make the
 * demo one), classify it, render one frame or a turntable, write PNGs.
 *
 * Uses only the public header. Every number on the command line is parsed
 * strictly; every failure is one line on stderr and an exit status from
 * sysexits(3), so that scripts can tell a typo from a bad file.
 */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "shearwarp.h"

/* sysexits(3) values, spelled out to need no non-standard header. */
enum {
    EXIT_USAGE = 64,
    EXIT_DATAERR = 65,
    EXIT_NOINPUT = 66,
    EXIT_SOFTWARE = 70,
    EXIT_CANTCREAT = 73,
    EXIT_IOERR = 74
};

#define DEMO_SIZE 128
#define DEMO_AZIMUTH 30.0
#define DEMO_ELEVATION 20.0
#define DEMO_ZOOM 1.7 /* the shell's radius is half the bounding sphere's */
#define MAX_FRAMES 100000
#define MAX_THREADS 1024

/* This text is also the usage section of README.md, verbatim. */
static const char usage_text[] =
    "Usage: shearwarp [options] INPUT -o OUT.png\n"
    "       shearwarp --demo [options] -o OUT.png\n"
    "\n"
    "Render a 3-D scalar volume (a headerless raw file) to a PNG image on the\n"
    "CPU, by shear-warp factorization with transparency-ruler compositing.\n"
    "\n"
    "Input (samples x fastest, then y, then z):\n"
    "  --dims WxHxD          voxels along x, y and z (required with INPUT)\n"
    "  --type TYPE           uint8 int8 uint16 int16 uint32 int32 float32\n"
    "                        float64 (default uint8)\n"
    "  --endian ORDER        little or big (default little)\n"
    "  --header-bytes N      bytes to skip before the first sample (default 0)\n"
    "  --spacing SX,SY,SZ    voxel size along x, y and z (default 1,1,1)\n"
    "  --max-voxels N        refuse larger volumes (default 2147483648)\n"
    "  --demo                render the built-in demo volume (128^3) instead\n"
    "\n"
    "Classification:\n"
    "  --tf FILE             transfer function file (format below). Default:\n"
    "                        a grey ramp, opacity 0 at 25% of the data range\n"
    "                        rising to 0.5 at 75%; with --demo, the demo's own\n"
    "  --min-opacity O       voxels at or below O are skipped (default 1/512)\n"
    "  --max-opacity O       a ray stops once this opaque (default 0.998)\n"
    "  --composite MODE      ruler (integer transparency ruler) or float (the\n"
    "                        classic over operator) (default ruler)\n"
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
    "  --background R,G,B    colour behind the volume, 0..1 (default 0,0,0)\n"
    "\n"
    "Animation and speed:\n"
    "  --frames N            render N frames turning about the vertical axis\n"
    "                        (default 1); OUT must then be a pattern with one\n"
    "                        integer conversion, such as head_%04d.png\n"
    "  --step DEG            azimuth added per frame (default 360/N)\n"
    "  --threads N           worker threads, 0 = one per core (default 0)\n"
    "\n"
    "Output:\n"
    "  -o, --output FILE     the PNG to write (required)\n"
    "  --stats FILE          write timings and sizes as one JSON object to\n"
    "                        FILE ('-' for standard output)\n"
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
    const char *input, *output, *tf_path, *stats_path;
    int demo, input_option; /* input_option: the first raw-only option */
    const char *input_option_name;
    sw_volume_desc desc;
    sw_render_options render;
    int lights_given;
    sw_view view;
    int angle_given, zoom_given;
    uint32_t width, height;
    unsigned frames;
    double step;
    int step_given;
} options;

/* An output name pattern: prefix, one integer conversion, suffix. */
typedef struct pattern {
    char flags[5]; /* of "-+ 0" */
    unsigned width;
    char conv;     /* d, i or u; 0 when the name is used as it is */
} pattern;

#if defined(__GNUC__)
#define PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))
#else
#define PRINTF_LIKE(f, a)
#endif

static void say(const char *fmt, ...) PRINTF_LIKE(1, 2);
static int usage_error(const char *fmt, ...) PRINTF_LIKE(1, 2);

static void say(const char *fmt, ...)
{
    va_list ap;
    fputs("shearwarp: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

static int exit_for(sw_status st)
{
    switch (st) {
    case SW_OK: return 0;
    case SW_ERR_FORMAT:
    case SW_ERR_INVALID:
    case SW_ERR_LIMIT: return EXIT_DATAERR;
    case SW_ERR_OPEN: return EXIT_NOINPUT;
    case SW_ERR_CREATE: return EXIT_CANTCREAT;
    case SW_ERR_IO: return EXIT_IOERR;
    case SW_ERR_NOMEM:
    case SW_ERR_UNSUPPORTED:
    case SW_ERR_THREAD: return EXIT_SOFTWARE;
    }
    return EXIT_SOFTWARE;
}

/* A library failure: its detail, or the status's text if there is none. */
static int fail_lib(const sw_context *ctx, sw_status st)
{
    const char *detail = ctx != NULL ? sw_context_error(ctx) : "";
    say("%s", *detail ? detail : sw_strerror(st));
    return exit_for(st);
}

/* ---- strict numbers --------------------------------------------------- */

static int parse_double(const char *s, double *out)
{
    char *end;
    double v;
    if (*s == '\0' || isspace((unsigned char)*s))
        return 0;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(v))
        return 0;
    *out = v;
    return 1;
}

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
        if (!parse_double(p, &out[i]))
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
static int pattern_format(const char *s, const pattern *p, unsigned i, char *out,
                          size_t size)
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
                 "0000000000000000000000000000000000000000000000000000000000000000",
                 digits);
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
static const char *const raw_only[] = {"--dims",    "--type",
                                       "--endian",  "--header-bytes",
                                       "--spacing", "--max-voxels"};

/* Returns -1 to go on, or an exit status. */
static int parse_args(int argc, char **argv, options *o)
{
    int i;

    memset(o, 0, sizeof(*o));
    sw_volume_desc_init(&o->desc);
    sw_render_options_init(&o->render);
    sw_view_init(&o->view);
    o->width = o->height = 512;
    o->frames = 1;

    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v = NULL, *eq;
        char name[64];
        double d[4];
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
        if (!(IS("-o") || IS("--output") || IS("--dims") || IS("--type") ||
              IS("--endian") || IS("--header-bytes") || IS("--spacing") ||
              IS("--max-voxels") || IS("--tf") || IS("--min-opacity") ||
              IS("--max-opacity") || IS("--composite") || IS("--azimuth") ||
              IS("--elevation") || IS("--roll") || IS("--zoom") || IS("--size") ||
              IS("--shading") || IS("--light") || IS("--material") ||
              IS("--background") || IS("--frames") || IS("--step") ||
              IS("--threads") || IS("--stats")))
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
        } else if (IS("--dims")) {
            if (!parse_size_list(v, 3, UINT32_MAX, o->desc.dims))
                return usage_error("--dims '%s': expected WxHxD, three whole "
                                   "numbers >= 1 such as 128x128x84", v);
        } else if (IS("--type")) {
            if (sw_scalar_parse(v, &o->desc.type) != SW_OK)
                return usage_error("--type '%s': expected uint8, int8, uint16, "
                                   "int16, uint32, int32, float32 or float64", v);
        } else if (IS("--endian")) {
            if (strcmp(v, "little") == 0)
                o->desc.endian = SW_LITTLE_ENDIAN;
            else if (strcmp(v, "big") == 0)
                o->desc.endian = SW_BIG_ENDIAN;
            else
                return usage_error("--endian '%s': expected little or big", v);
        } else if (IS("--header-bytes")) {
            if (!parse_u64(v, UINT64_MAX, &o->desc.offset))
                return usage_error("--header-bytes '%s': expected a whole number "
                                   ">= 0", v);
        } else if (IS("--spacing")) {
            if (!parse_list(v, ',', 3, d) || !(d[0] > 0 && d[1] > 0 && d[2] > 0))
                return usage_error("--spacing '%s': expected SX,SY,SZ, three "
                                   "numbers > 0", v);
            memcpy(o->desc.spacing, d, sizeof(o->desc.spacing));
        } else if (IS("--max-voxels")) {
            if (!parse_u64(v, UINT64_MAX, &u) || u == 0)
                return usage_error("--max-voxels '%s': expected a whole number "
                                   ">= 1", v);
            o->desc.max_voxels = u;
        } else if (IS("--min-opacity")) {
            if (!parse_double(v, &d[0]) || d[0] < 0 || d[0] >= 1)
                return usage_error("--min-opacity '%s': expected a number in "
                                   "[0,1)", v);
            o->render.min_opacity = d[0];
        } else if (IS("--max-opacity")) {
            if (!parse_double(v, &d[0]) || d[0] <= 0 || d[0] > 1)
                return usage_error("--max-opacity '%s': expected a number in "
                                   "(0,1]", v);
            o->render.max_opacity = d[0];
        } else if (IS("--composite")) {
            if (strcmp(v, "ruler") == 0)
                o->render.composite = SW_COMPOSITE_RULER;
            else if (strcmp(v, "float") == 0)
                o->render.composite = SW_COMPOSITE_FLOAT;
            else
                return usage_error("--composite '%s': expected ruler or float", v);
        } else if (IS("--azimuth") || IS("--elevation") || IS("--roll")) {
            if (!parse_double(v, &d[0]) || fabs(d[0]) > 1e6)
                return usage_error("%s '%s': expected an angle in degrees", name, v);
            if (IS("--azimuth"))
                o->view.azimuth = d[0];
            else if (IS("--elevation"))
                o->view.elevation = d[0];
            else
                o->view.roll = d[0];
            o->angle_given = 1;
        } else if (IS("--zoom")) {
            if (!parse_double(v, &d[0]) || !(d[0] > 0) || d[0] > 1e4)
                return usage_error("--zoom '%s': expected a number > 0 (at most "
                                   "10000)", v);
            o->view.zoom = d[0];
            o->zoom_given = 1;
        } else if (IS("--size")) {
            uint32_t wh[2];
            if (!parse_size_list(v, 2, SW_MAX_IMAGE, wh))
                return usage_error("--size '%s': expected WxH, each 1..%u", v,
                                   SW_MAX_IMAGE);
            o->width = wh[0];
            o->height = wh[1];
        } else if (IS("--shading")) {
            if (strcmp(v, "on") == 0)
                o->render.shading = 1;
            else if (strcmp(v, "off") == 0)
                o->render.shading = 0;
            else
                return usage_error("--shading '%s': expected on or off", v);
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
            if (!parse_list(v, ',', 4, d) || d[0] < 0 || d[1] < 0 || d[2] < 0 ||
                d[3] < 0)
                return usage_error("--material '%s': expected KA,KD,KS,SHININESS, "
                                   "four numbers >= 0", v);
            o->render.ambient = d[0];
            o->render.diffuse = d[1];
            o->render.specular = d[2];
            o->render.shininess = d[3];
        } else if (IS("--background")) {
            if (!parse_list(v, ',', 3, d) || d[0] < 0 || d[0] > 1 || d[1] < 0 ||
                d[1] > 1 || d[2] < 0 || d[2] > 1)
                return usage_error("--background '%s': expected R,G,B, each 0..1", v);
            memcpy(o->render.background, d, sizeof(o->render.background));
        } else if (IS("--frames")) {
            if (!parse_u64(v, MAX_FRAMES, &u) || u == 0)
                return usage_error("--frames '%s': expected a whole number "
                                   "1..%d", v, MAX_FRAMES);
            o->frames = (unsigned)u;
        } else if (IS("--step")) {
            if (!parse_double(v, &d[0]) || fabs(d[0]) > 1e6)
                return usage_error("--step '%s': expected an angle in degrees", v);
            o->step = d[0];
            o->step_given = 1;
        } else if (IS("--threads")) {
            if (!parse_u64(v, MAX_THREADS, &u))
                return usage_error("--threads '%s': expected a whole number "
                                   "0..%d", v, MAX_THREADS);
            o->render.threads = (unsigned)u;
        }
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
        return usage_error("%s describes a raw INPUT; --demo has none",
                           o->input_option_name);
    if (!o->demo && o->input == NULL)
        return usage_error("no INPUT (or --demo) given");
    if (!o->demo && o->desc.dims[0] == 0)
        return usage_error("%s: --dims WxHxD is required for a raw INPUT",
                           o->input);
    if (o->output == NULL)
        return usage_error("no output file: use -o OUT.png");
    if (o->demo && !o->angle_given) {
        o->view.azimuth = DEMO_AZIMUTH;
        o->view.elevation = DEMO_ELEVATION;
    }
    if (o->demo && !o->zoom_given)
        o->view.zoom = DEMO_ZOOM;
    if (!o->step_given)
        o->step = 360.0 / o->frames;
    return -1;
}

/* ---- stats ------------------------------------------------------------ */

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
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

static void write_stats_json(FILE *f, const options *o, const sw_stats *st,
                             const double *ms)
{
    unsigned i;
    fprintf(f, "{\"classify_ms\":%.3f,\"encode_ms\":%.3f,\"render_ms\":[",
            st->classify_ms, st->encode_ms);
    for (i = 0; i < o->frames; i++)
        fprintf(f, "%s%.3f", i ? "," : "", ms[i]);
    fprintf(f,
            "],\"render_ms_median\":%.3f,\"voxels\":%llu,"
            "\"nontransparent_voxels\":%llu,\"rle_bytes\":%llu,\"threads\":%u,"
            "\"frames\":%u,\"composite\":\"%s\",\"width\":%u,\"height\":%u,"
            "\"ruler_length\":%u}\n",
            median(ms, o->frames), (unsigned long long)st->voxels,
            (unsigned long long)st->nontransparent_voxels,
            (unsigned long long)st->rle_bytes, st->threads, o->frames,
            o->render.composite == SW_COMPOSITE_FLOAT ? "float" : "ruler",
            (unsigned)o->width, (unsigned)o->height, (unsigned)st->ruler_length);
}

/* Like the images, the stats file appears whole or not at all: it is
   written under a temporary name, made before rendering so that a stats
   path that cannot be created fails before any image is written. */
typedef struct stats_file {
    FILE *f;
    char *tmp; /* NULL for standard output */
} stats_file;

static int stats_open(const char *path, stats_file *sf)
{
    static const char suffix[] = ".XXXXXX";
    size_t n = strlen(path);
    int fd;

    sf->f = NULL;
    sf->tmp = NULL;
    if (strcmp(path, "-") == 0) {
        sf->f = stdout;
        return 0;
    }
    sf->tmp = malloc(n + sizeof(suffix));
    if (sf->tmp == NULL) {
        say("out of memory");
        return EXIT_SOFTWARE;
    }
    memcpy(sf->tmp, path, n);
    memcpy(sf->tmp + n, suffix, sizeof(suffix));
    fd = mkstemp(sf->tmp);
    if (fd < 0 || (sf->f = fdopen(fd, "w")) == NULL) {
        say("%s: cannot create: %s", path, strerror(errno));
        if (fd >= 0) {
            close(fd);
            unlink(sf->tmp);
        }
        free(sf->tmp);
        sf->tmp = NULL;
        return EXIT_CANTCREAT;
    }
    return 0;
}

/* Drop an unfinished stats file. */
static void stats_abandon(stats_file *sf)
{
    if (sf->tmp != NULL) {
        fclose(sf->f);
        unlink(sf->tmp);
        free(sf->tmp);
    }
    sf->f = NULL;
    sf->tmp = NULL;
}

static int stats_commit(const char *path, stats_file *sf, const options *o,
                        const sw_stats *st, const double *ms)
{
    int ok;
    write_stats_json(sf->f, o, st, ms);
    if (sf->tmp == NULL) {
        if (fflush(stdout) != 0) {
            say("standard output: write failed: %s", strerror(errno));
            return EXIT_IOERR;
        }
        return 0;
    }
    ok = fflush(sf->f) == 0 && !ferror(sf->f);
    ok = fclose(sf->f) == 0 && ok;
    sf->f = NULL;
    if (!ok) {
        say("%s: write failed: %s", path, strerror(errno));
        unlink(sf->tmp);
        free(sf->tmp);
        sf->tmp = NULL;
        return EXIT_IOERR;
    }
    if (rename(sf->tmp, path) != 0) {
        say("%s: cannot create: %s", path, strerror(errno));
        unlink(sf->tmp);
        free(sf->tmp);
        sf->tmp = NULL;
        return EXIT_CANTCREAT;
    }
    free(sf->tmp);
    sf->tmp = NULL;
    return 0;
}

/* ---- main ------------------------------------------------------------- */

static int run(const options *o, const pattern *pat)
{
    sw_context *ctx = NULL;
    sw_volume *vol = NULL;
    sw_transfer *tf = NULL;
    sw_renderer *r = NULL;
    sw_stats stats;
    stats_file sf;
    uint8_t *rgba = NULL;
    double *ms = NULL;
    size_t name_size = strlen(o->output) + 128;
    char *name = NULL;
    sw_status st;
    int rc = 0;
    unsigned i;

    memset(&stats, 0, sizeof(stats));
    sf.f = NULL;
    sf.tmp = NULL;
    if (o->stats_path != NULL && (rc = stats_open(o->stats_path, &sf)) != 0)
        return rc;
    st = sw_context_create(NULL, &ctx);
    if (st != SW_OK) {
        say("cannot create a context: %s", sw_strerror(st));
        stats_abandon(&sf);
        return exit_for(st);
    }
    if (o->demo)
        st = sw_volume_create_demo(ctx, DEMO_SIZE, &vol);
    else
        st = sw_volume_load(ctx, o->input, &o->desc, &vol);
    if (st == SW_OK)
        st = sw_transfer_create(ctx, &tf);
    if (st == SW_OK) {
        if (o->tf_path != NULL) {
            st = sw_transfer_load(tf, o->tf_path);
        } else if (o->demo) {
            st = sw_transfer_demo(tf);
        } else {
            double lo, hi;
            sw_volume_range(vol, &lo, &hi);
            st = sw_transfer_ramp(tf, lo + 0.25 * (hi - lo), lo + 0.75 * (hi - lo),
                                  0.5);
        }
    }
    if (st == SW_OK)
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

    rgba = malloc((size_t)o->width * o->height * 4); /* <= 2^30 bytes */
    ms = malloc(o->frames * sizeof(*ms));
    name = malloc(name_size);
    if (rgba == NULL || ms == NULL || name == NULL) {
        say("out of memory for a %ux%u image", (unsigned)o->width,
            (unsigned)o->height);
        rc = EXIT_SOFTWARE;
        goto done;
    }
    for (i = 0; i < o->frames; i++) {
        sw_view view = o->view;
        view.azimuth = fmod(o->view.azimuth + i * o->step, 360.0);
        st = sw_render(r, &view, o->width, o->height, rgba, (size_t)o->width * 4);
        if (st != SW_OK) {
            rc = fail_lib(ctx, st);
            goto done;
        }
        sw_renderer_get_stats(r, &stats);
        ms[i] = stats.render_ms;
        if (pat->conv == 0)
            snprintf(name, name_size, "%s", o->output);
        else if (!pattern_format(o->output, pat, i, name, name_size)) {
            say("%s: frame name too long", o->output);
            rc = EXIT_USAGE;
            goto done;
        }
        st = sw_write_png(ctx, name, rgba, o->width, o->height,
                          (size_t)o->width * 4, 0);
        if (st != SW_OK) {
            rc = fail_lib(ctx, st);
            goto done;
        }
    }
    if (o->stats_path != NULL)
        rc = stats_commit(o->stats_path, &sf, o, &stats, ms);

done:
    stats_abandon(&sf);
    free(name);
    free(ms);
    free(rgba);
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
    int rc = parse_args(argc, argv, &o);

    if (rc >= 0)
        return rc;
    memset(&pat, 0, sizeof(pat));
    if (o.frames > 1 && !pattern_parse(o.output, &pat, &why))
        return usage_error("-o '%s': with --frames %u the name must be a "
                           "pattern, but %s",
                           o.output, o.frames, why);
    return run(&o, &pat);
}
