/*
 * rulerdump.c - print the transparency ruler and the colour ruler that
 * libshearwarp builds for a transfer function, a label table or a list of
 * opacities: the base, every material's step, both tables and their worst
 * errors, as an aligned text table, CSV or JSON.
 *
 * Uses only the public headers. Exit statuses from sysexits(3).
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "shearwarp_ruler.h"

#define MAX_MATERIALS 65536

static const char usage_text[] =
    "Usage: rulerdump (--tf FILE | --labels FILE | --opacities A,B,...) [options]\n"
    "\n"
    "Print the transparency ruler and the colour ruler libshearwarp builds for\n"
    "a set of materials (Wang and Wu 1995: R[k] = b^k, C[i][j] = C_j O_j R_i).\n"
    "\n"
    "Materials:\n"
    "  --tf FILE             a transfer function: one material per integer data\n"
    "                        value in --values (colour and opacity from FILE)\n"
    "  --values A:B          the data values of --tf (default 0:255)\n"
    "  --labels FILE         a label table (INDEX NAME R G B A): one material a\n"
    "                        label, colour R G B / 255, opacity A / 255\n"
    "  --opacities A,B,...   opacity levels in [0,1], colour white\n"
    "\n"
    "Ruler parameters:\n"
    "  --method M            practical (default) or exact\n"
    "  --precision N         marks per step of the base opacity, >= 1 (default 16)\n"
    "  --min-transparency T  the ruler ends at transparency T, in (0,1)\n"
    "                        (default 1/4096)\n"
    "  --step-type N         32 (ticks of 1/256 mark, default) or 16 (whole marks)\n"
    "  --samples N           ray length for the worst errors (default 1024)\n"
    "\n"
    "Output:\n"
    "  --csv                 CSV: each row starts with its table's name\n"
    "  --json                one JSON object\n"
    "  --range A:B           only ruler marks and colour-ruler rows A..B\n"
    "  --no-color            leave out the colour ruler\n"
    "  -h, --help            print this help and exit\n"
    "\n"
    "Tables and columns:\n"
    "  summary   key, value: method, base (b = 1 - O0, transparency of a mark),\n"
    "            mark (-ln b), base_opacity (O1 the method found), precision\n"
    "            (marks per step of O1), min_transparency (T), length (L marks,\n"
    "            ceil(ln T / ln b)), entries (2L + 2: past L the ruler reads 0),\n"
    "            bytes, ticks_per_mark, iterations (exact method), materials,\n"
    "            color_rows, color_row_marks, color_bytes, samples (n),\n"
    "            step_error_marks (worst rounding of a step), ray_error_marks\n"
    "            (after n samples), ray_transparency_error (relative),\n"
    "            ray_color_error, ray_color_ruler_error (bounds on the colour\n"
    "            error of n samples against exact double compositing)\n"
    "  material  index, name (data value or label name), opacity, step_exact\n"
    "            (ln(1 - O) / ln b, marks), step (as stored, marks), step_units\n"
    "            (ticks or marks), step_opacity (1 - b^step), r, g, b\n"
    "  ruler     mark (k), transparency (R[k] as stored, float)\n"
    "  color     row (i), mark (i * color_row_marks), material (j), r, g, b\n"
    "            (C_j O_j R_i), w (O_j R_i)\n"
    "\n"
    "Exit status: 0 success, 64 usage, 65 bad data, 66 cannot open input,\n"
    "69 unsupported, 74 output error, 70 other.\n";

typedef enum { FMT_TEXT, FMT_CSV, FMT_JSON } format;

typedef struct options {
    const char *tf_path, *labels_path, *opacities;
    long values_lo, values_hi;
    sw_ruler_params params;
    uint32_t samples;
    format fmt;
    long range_lo, range_hi; /* -1: all */
    int no_color;
} options;

static int usage_error(const char *fmt, ...)
{
    va_list ap;
    fputs("rulerdump: ", stderr);
    va_start(ap, fmt);
    cli_vput_visible(stderr, fmt, ap);
    va_end(ap);
    fputs(" (see rulerdump --help)\n", stderr);
    return EXIT_USAGE;
}

/* A library failure's detail: it quotes file contents, so escaped. */
static void say_lib(const sw_context *ctx)
{
    fputs("rulerdump: ", stderr);
    cli_put_visible(stderr, sw_context_error(ctx));
    fputc('\n', stderr);
}

static int parse_long(const char *s, long lo, long hi, long *out)
{
    char *end;
    long v;
    if (!(*s == '-' || (*s >= '0' && *s <= '9')))
        return 0;
    errno = 0;
    v = strtol(s, &end, 10);
    if (*end != '\0' || errno == ERANGE || v < lo || v > hi)
        return 0;
    *out = v;
    return 1;
}

/* "A:B" with lo <= A <= B <= hi. */
static int parse_span(const char *s, long lo, long hi, long *a, long *b)
{
    char buf[64], *colon;
    if (strlen(s) >= sizeof(buf))
        return 0;
    strcpy(buf, s);
    colon = strchr(buf, ':');
    if (colon == NULL)
        return 0;
    *colon = '\0';
    return parse_long(buf, lo, hi, a) && parse_long(colon + 1, lo, hi, b) && *a <= *b;
}

static int parse_args(int argc, char **argv, options *o)
{
    int i, sources;
    memset(o, 0, sizeof(*o));
    sw_ruler_params_init(&o->params);
    o->values_lo = 0;
    o->values_hi = 255;
    o->samples = 1024;
    o->range_lo = o->range_hi = -1;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        double d;
        long l;
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            fputs(usage_text, stdout);
            return fflush(stdout) == 0 ? 0 : EXIT_IOERR;
        }
        if (strcmp(a, "--csv") == 0) {
            o->fmt = FMT_CSV;
            continue;
        }
        if (strcmp(a, "--json") == 0) {
            o->fmt = FMT_JSON;
            continue;
        }
        if (strcmp(a, "--no-color") == 0) {
            o->no_color = 1;
            continue;
        }
        if (strncmp(a, "--", 2) != 0)
            return usage_error("unexpected argument '%s'", a);
        if (!(strcmp(a, "--tf") == 0 || strcmp(a, "--labels") == 0 ||
              strcmp(a, "--opacities") == 0 || strcmp(a, "--values") == 0 ||
              strcmp(a, "--method") == 0 || strcmp(a, "--precision") == 0 ||
              strcmp(a, "--min-transparency") == 0 || strcmp(a, "--step-type") == 0 ||
              strcmp(a, "--samples") == 0 || strcmp(a, "--range") == 0))
            return usage_error("unknown option '%s'", a);
        if (i + 1 >= argc)
            return usage_error("%s needs a value", a);
        v = argv[++i];
        if (strcmp(a, "--tf") == 0) {
            o->tf_path = v;
        } else if (strcmp(a, "--labels") == 0) {
            o->labels_path = v;
        } else if (strcmp(a, "--opacities") == 0) {
            o->opacities = v;
        } else if (strcmp(a, "--values") == 0) {
            if (!parse_span(v, -2147483647L, 2147483647L, &o->values_lo, &o->values_hi) ||
                o->values_hi - o->values_lo >= MAX_MATERIALS)
                return usage_error("--values '%s': expected A:B, A <= B, at most %d "
                                   "values",
                                   v, MAX_MATERIALS);
        } else if (strcmp(a, "--method") == 0) {
            if (strcmp(v, "practical") == 0)
                o->params.method = SW_RULER_PRACTICAL;
            else if (strcmp(v, "exact") == 0)
                o->params.method = SW_RULER_EXACT;
            else
                return usage_error("--method '%s': expected practical or exact", v);
        } else if (strcmp(a, "--precision") == 0) {
            if (!cli_parse_double(v, &d) || !(d >= 1.0 && d <= 1e6))
                return usage_error("--precision '%s': expected a number in [1, 1e6]", v);
            o->params.precision = d;
        } else if (strcmp(a, "--min-transparency") == 0) {
            if (!cli_parse_double(v, &d) || !(d > 0.0 && d < 1.0))
                return usage_error("--min-transparency '%s': expected a number in "
                                   "(0,1)",
                                   v);
            o->params.min_transparency = d;
        } else if (strcmp(a, "--step-type") == 0) {
            if (strcmp(v, "32") == 0)
                o->params.step_type = SW_RULER_STEP32;
            else if (strcmp(v, "16") == 0)
                o->params.step_type = SW_RULER_STEP16;
            else
                return usage_error("--step-type '%s': expected 16 or 32", v);
        } else if (strcmp(a, "--samples") == 0) {
            if (!parse_long(v, 1, 100000000L, &l))
                return usage_error("--samples '%s': expected a whole number "
                                   "1..100000000",
                                   v);
            o->samples = (uint32_t)l;
        } else if (strcmp(a, "--range") == 0) {
            if (!parse_span(v, 0, 2147483647L, &o->range_lo, &o->range_hi))
                return usage_error("--range '%s': expected A:B, 0 <= A <= B", v);
        }
    }
    sources = (o->tf_path != NULL) + (o->labels_path != NULL) + (o->opacities != NULL);
    if (sources != 1)
        return usage_error("give exactly one of --tf, --labels and --opacities");
    return -1;
}

/* ---- materials --------------------------------------------------------------- */

typedef struct materials {
    size_t n;
    double *opacity, *rgb;
    char (*name)[SW_MAX_LABEL_NAME + 16];
} materials;

static int materials_alloc(materials *m, size_t n)
{
    m->n = n;
    m->opacity = calloc(n ? n : 1, sizeof(double));
    m->rgb = calloc(n ? n : 1, 3 * sizeof(double));
    m->name = calloc(n ? n : 1, sizeof(*m->name));
    return m->opacity && m->rgb && m->name;
}

static void materials_free(materials *m)
{
    free(m->opacity);
    free(m->rgb);
    free(m->name);
}

static int load_materials(sw_context *ctx, const options *o, materials *m)
{
    sw_status st;
    size_t i;
    memset(m, 0, sizeof(*m));
    if (o->opacities != NULL) {
        char *buf = malloc(strlen(o->opacities) + 1), *p, *q;
        size_t n = 1;
        for (p = (char *)o->opacities; *p; p++)
            n += *p == ',';
        if (buf == NULL || n > MAX_MATERIALS || !materials_alloc(m, n)) {
            free(buf);
            fputs("rulerdump: out of memory\n", stderr);
            return EXIT_SOFTWARE;
        }
        strcpy(buf, o->opacities);
        for (i = 0, p = buf; i < n; i++, p = q + 1) {
            q = strchr(p, ',');
            if (q != NULL)
                *q = '\0';
            if (!cli_parse_double(p, &m->opacity[i]) || !(m->opacity[i] >= 0.0) ||
                !(m->opacity[i] <= 1.0)) {
                /* p points into buf: report before freeing it. */
                int rc = usage_error("--opacities: '%s' is not a number in [0,1]", p);
                free(buf);
                return rc;
            }
            m->rgb[3 * i] = m->rgb[3 * i + 1] = m->rgb[3 * i + 2] = 1.0;
            snprintf(m->name[i], sizeof(m->name[i]), "%.9g", m->opacity[i]);
            if (q == NULL)
                break;
        }
        free(buf);
        return 0;
    }
    if (o->labels_path != NULL) {
        sw_labels *labels;
        st = sw_labels_load(ctx, o->labels_path, &labels);
        if (st != SW_OK) {
            say_lib(ctx);
            return cli_exit_for(st);
        }
        if (!materials_alloc(m, sw_labels_count(labels))) {
            sw_labels_destroy(labels);
            fputs("rulerdump: out of memory\n", stderr);
            return EXIT_SOFTWARE;
        }
        for (i = 0; i < m->n; i++) {
            const sw_label *l = sw_labels_at(labels, i);
            int c;
            for (c = 0; c < 3; c++)
                m->rgb[3 * i + c] = l->rgba[c] / 255.0;
            m->opacity[i] = l->rgba[3] / 255.0;
            snprintf(m->name[i], sizeof(m->name[i]), "%u:%s", (unsigned)l->index, l->name);
        }
        sw_labels_destroy(labels);
        return 0;
    } else {
        sw_transfer *tf;
        long v;
        st = sw_transfer_create(ctx, &tf);
        if (st == SW_OK)
            st = sw_transfer_load(tf, o->tf_path);
        if (st != SW_OK) {
            say_lib(ctx);
            sw_transfer_destroy(tf);
            return cli_exit_for(st);
        }
        if (!materials_alloc(m, (size_t)(o->values_hi - o->values_lo + 1))) {
            sw_transfer_destroy(tf);
            fputs("rulerdump: out of memory\n", stderr);
            return EXIT_SOFTWARE;
        }
        for (v = o->values_lo, i = 0; v <= o->values_hi; v++, i++) {
            double rgba[4];
            sw_transfer_eval(tf, (double)v, rgba);
            memcpy(&m->rgb[3 * i], rgba, 3 * sizeof(double));
            m->opacity[i] = rgba[3];
            snprintf(m->name[i], sizeof(m->name[i]), "%ld", v);
        }
        sw_transfer_destroy(tf);
        return 0;
    }
}

/* ---- output ------------------------------------------------------------------ */

static const char *method_name(sw_ruler_method m)
{
    return m == SW_RULER_EXACT ? "exact" : "practical";
}

typedef struct kv {
    const char *key;
    char value[64];
    int text; /* a word, not a number: quoted in JSON */
} kv;

/* s as a JSON string: quotes, backslashes and controls escaped. */
static void json_string(const char *s)
{
    putchar('"');
    for (; *s; s++) {
        const unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            printf("\\%c", c);
        else if (c < 0x20 || c == 0x7f)
            printf("\\u%04x", c);
        else
            putchar(c);
    }
    putchar('"');
}

/* A number in JSON: one that is not finite has no JSON form and is null
   (the exact step of an opacity of 1 is infinite). */
static void json_number(int digits, double v)
{
    if (isfinite(v))
        printf("%.*g", digits, v);
    else
        fputs("null", stdout);
}

/* A summary value: numbers as numbers ("inf" and "nan" as null). */
static void json_value(const kv *k)
{
    if (k->text)
        json_string(k->value);
    else if (strcmp(k->value, "inf") == 0 || strcmp(k->value, "-inf") == 0 ||
             strcmp(k->value, "nan") == 0 || strcmp(k->value, "-nan") == 0)
        fputs("null", stdout);
    else
        fputs(k->value, stdout);
}

/* s as one CSV field: quoted where it holds a comma, a quote or a
   space, its quotes doubled; controls escaped as on a terminal. */
static void csv_field(const char *s)
{
    char shown[4 * (SW_MAX_LABEL_NAME + 16)];
    const char *p;
    cli_visible(shown, sizeof(shown), s);
    if (strpbrk(shown, ",\" ") == NULL) {
        fputs(shown, stdout);
        return;
    }
    putchar('"');
    for (p = shown; *p; p++) {
        if (*p == '"')
            putchar('"');
        putchar(*p);
    }
    putchar('"');
}

/* The summary as key/value pairs; returns the count. */
static size_t summary(const sw_ruler_info *in, const sw_ruler_errors *e, kv *out)
{
    size_t n = 0;
#define KV(k, ...)                                                                             \
    (out[n].key = k, out[n].text = 0,                                                          \
     snprintf(out[n].value, sizeof(out[n].value), __VA_ARGS__), n++)
    KV("method", "%s", method_name(in->method));
    out[n - 1].text = 1;
    KV("step_type", "%d", in->step_type == SW_RULER_STEP32 ? 32 : 16);
    KV("base", "%.17g", in->base);
    KV("mark", "%.17g", in->mark);
    KV("base_opacity", "%.17g", in->base_opacity);
    KV("precision", "%.17g", in->precision);
    KV("min_transparency", "%.17g", in->min_transparency);
    KV("length", "%u", (unsigned)in->length);
    KV("entries", "%zu", in->entries);
    KV("bytes", "%zu", in->bytes);
    KV("ticks_per_mark", "%u", in->ticks_per_mark);
    KV("iterations", "%u", in->iterations);
    KV("materials", "%zu", in->materials);
    KV("color_rows", "%u", (unsigned)in->color_rows);
    KV("color_row_marks", "%u", (unsigned)in->color_row_marks);
    KV("color_bytes", "%zu", in->color_bytes);
    KV("samples", "%u", (unsigned)e->samples);
    KV("step_error_marks", "%.9g", e->step_marks);
    KV("ray_error_marks", "%.9g", e->ray_marks);
    KV("ray_transparency_error", "%.9g", e->ray_transparency);
    KV("ray_color_error", "%.9g", e->ray_color);
    KV("ray_color_ruler_error", "%.9g", e->ray_color_ruler);
#undef KV
    return n;
}

static int dump(const options *o, const sw_ruler *r, const materials *m)
{
    sw_ruler_info in;
    sw_ruler_errors e;
    kv kvs[32];
    size_t nk, i, j;
    const float *R = sw_ruler_table(r), *C = o->no_color ? NULL : sw_ruler_color_table(r);
    long k, lo, hi, rlo, rhi;
    const char *sep = "";

    sw_ruler_get_info(r, &in);
    sw_ruler_get_errors(r, o->samples, &e);
    nk = summary(&in, &e, kvs);
    lo = o->range_lo < 0 ? 0 : o->range_lo;
    hi =
        o->range_hi < 0 || o->range_hi >= (long)in.entries ? (long)in.entries - 1 : o->range_hi;
    rlo = lo;
    rhi = o->range_hi < 0 || o->range_hi > (long)in.color_rows ? (long)in.color_rows
                                                               : o->range_hi;

    if (o->fmt == FMT_JSON) {
        printf("{\"summary\":{");
        for (i = 0; i < nk; i++) {
            printf(i == 0 ? "\"%s\":" : ",\"%s\":", kvs[i].key);
            json_value(&kvs[i]);
        }
        printf("},\n\"materials\":[");
        for (j = 0; j < m->n; j++) {
            printf("%s\n{\"index\":%zu,\"name\":", j ? "," : "", j);
            json_string(m->name[j]);
            fputs(",\"opacity\":", stdout);
            json_number(17, m->opacity[j]);
            fputs(",\"step_exact\":", stdout);
            json_number(17, sw_ruler_step_exact(r, j));
            fputs(",\"step\":", stdout);
            json_number(17, sw_ruler_step(r, j));
            printf(",\"step_units\":%u,\"step_opacity\":", (unsigned)sw_ruler_step_units(r, j));
            json_number(17, sw_ruler_step_opacity(r, j));
            printf(",\"r\":%.17g,\"g\":%.17g,\"b\":%.17g}", m->rgb[3 * j], m->rgb[3 * j + 1],
                   m->rgb[3 * j + 2]);
        }
        printf("],\n\"ruler\":[");
        for (k = lo; k <= hi; k++) {
            printf("%s[%ld,", k > lo ? "," : "", k);
            json_number(9, (double)R[k]);
            putchar(']');
        }
        printf("]");
        if (C != NULL) {
            printf(",\n\"color\":[");
            for (k = rlo; k <= rhi; k++) {
                printf("%s\n{\"row\":%ld,\"mark\":%ld,\"entries\":[", k > rlo ? "," : "", k,
                       k * (long)in.color_row_marks);
                for (j = 0; j < m->n; j++) {
                    const float *c = C + ((size_t)k * m->n + j) * 4;
                    printf("%s[%.9g,%.9g,%.9g,%.9g]", j ? "," : "", (double)c[0], (double)c[1],
                           (double)c[2], (double)c[3]);
                }
                printf("]}");
            }
            printf("]");
        }
        printf("}\n");
    } else if (o->fmt == FMT_CSV) {
        printf("summary,key,value\n");
        for (i = 0; i < nk; i++)
            printf("summary,%s,%s\n", kvs[i].key, kvs[i].value);
        printf("material,index,name,opacity,step_exact,step,step_units,step_opacity,r,g,b\n");
        for (j = 0; j < m->n; j++) {
            printf("material,%zu,", j);
            csv_field(m->name[j]);
            printf(",%.17g,%.17g,%.17g,%u,%.17g,%.17g,%.17g,%.17g\n", m->opacity[j],
                   sw_ruler_step_exact(r, j), sw_ruler_step(r, j),
                   (unsigned)sw_ruler_step_units(r, j), sw_ruler_step_opacity(r, j),
                   m->rgb[3 * j], m->rgb[3 * j + 1], m->rgb[3 * j + 2]);
        }
        printf("ruler,mark,transparency\n");
        for (k = lo; k <= hi; k++)
            printf("ruler,%ld,%.9g\n", k, (double)R[k]);
        if (C != NULL) {
            printf("color,row,mark,material,r,g,b,w\n");
            for (k = rlo; k <= rhi; k++)
                for (j = 0; j < m->n; j++) {
                    const float *c = C + ((size_t)k * m->n + j) * 4;
                    printf("color,%ld,%ld,%zu,%.9g,%.9g,%.9g,%.9g\n", k,
                           k * (long)in.color_row_marks, j, (double)c[0], (double)c[1],
                           (double)c[2], (double)c[3]);
                }
        }
    } else {
        printf("summary\n");
        for (i = 0; i < nk; i++)
            printf("  %-24s %s\n", kvs[i].key, kvs[i].value);
        printf("\nmaterials\n  %6s %-20s %12s %14s %14s %10s %12s %8s %8s %8s\n", "index",
               "name", "opacity", "step_exact", "step", "step_units", "step_opacity", "r", "g",
               "b");
        for (j = 0; j < m->n; j++) {
            char shown[4 * (SW_MAX_LABEL_NAME + 16)];
            printf("  %6zu %-20s %12.6g %14.6f %14.6f %10u %12.6g %8.4f %8.4f %8.4f\n", j,
                   cli_visible(shown, sizeof(shown), m->name[j]), m->opacity[j],
                   sw_ruler_step_exact(r, j), sw_ruler_step(r, j),
                   (unsigned)sw_ruler_step_units(r, j), sw_ruler_step_opacity(r, j),
                   m->rgb[3 * j], m->rgb[3 * j + 1], m->rgb[3 * j + 2]);
        }
        printf("\ntransparency ruler\n  %10s %14s\n", "mark", "transparency");
        for (k = lo; k <= hi; k++)
            printf("  %10ld %14.9g\n", k, (double)R[k]);
        if (C != NULL) {
            printf("\ncolour ruler\n  %8s %10s %8s %12s %12s %12s %12s\n", "row", "mark",
                   "material", "r", "g", "b", "w");
            for (k = rlo; k <= rhi; k++)
                for (j = 0; j < m->n; j++) {
                    const float *c = C + ((size_t)k * m->n + j) * 4;
                    printf("  %8ld %10ld %8zu %12.6g %12.6g %12.6g %12.6g\n", k,
                           k * (long)in.color_row_marks, j, (double)c[0], (double)c[1],
                           (double)c[2], (double)c[3]);
                }
        }
    }
    (void)sep;
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "rulerdump: standard output: write failed: %s\n", strerror(errno));
        return EXIT_IOERR;
    }
    return 0;
}

int main(int argc, char **argv)
{
    options o;
    sw_context *ctx;
    sw_ruler *r = NULL;
    materials m;
    sw_status st;
    int rc = parse_args(argc, argv, &o);

    if (rc >= 0)
        return rc;
    if ((st = sw_context_create(NULL, &ctx)) != SW_OK) {
        fprintf(stderr, "rulerdump: %s\n", sw_strerror(st));
        return cli_exit_for(st);
    }
    rc = load_materials(ctx, &o, &m);
    if (rc == 0) {
        st = sw_ruler_create(ctx, &o.params, m.opacity, o.no_color ? NULL : m.rgb, m.n, &r);
        if (st != SW_OK) {
            say_lib(ctx);
            rc = cli_exit_for(st);
        } else {
            rc = dump(&o, r, &m);
        }
    }
    sw_ruler_destroy(r);
    materials_free(&m);
    sw_context_destroy(ctx);
    return rc;
}
