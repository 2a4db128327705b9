/*
 * labels.c - colour tables for label volumes, in three text formats, told
 * apart by content:
 *
 * 3D Slicer's colour table (the default):
 *     # comment
 *     0   Background      0   0   0   0      INDEX NAME R G B A
 *     1   tissue        128 174 128 255      A = 0 hides the label
 *
 * FreeSurfer's FreeSurferColorLUT.txt (the FreeSurfer wiki's
 * LabelsClutsAnnotationFiles), the same lines with A a transparency,
 * read by FreeSurfer's CTABreadASCII as alpha = 255 - A, and an optional
 * seventh column, the tissue type, ignored here:
 *     #$Id: FreeSurferColorLUT.txt,v 1.38.2.1 2007/08/20 01:52:07 nicks Exp $
 *     #No. Label Name:                R   G   B   A
 *     0   Unknown                     0   0   0   0
 *     2   Left-Cerebral-White-Matter  245 245 245 0
 * It is taken to be FreeSurfer's when a comment names FreeSurfer or is
 * its "#No. Label Name" heading, or when every A is 0 (a Slicer table
 * hiding every label shows nothing; FreeSurfer's tables are all 0). Label
 * 0 is FreeSurfer's "Unknown", never drawn, so it stays transparent.
 *
 * ITK-SNAP's label description file (its own header comment):
 *     # IDX   -R-  -G-  -B-  -A--  VIS MSH  LABEL
 *         0     0    0    0     0   0   0   "Clear Label"
 *         1   255    0    0     1   1   1   "Label 1"
 * A an opacity 0..1 (ITK-SNAP calls it transparency; 1 is opaque), VIS 0
 * hides the label, MSH (mesh visibility) is not used; the label in
 * double quotes may hold spaces. It is ITK-SNAP's when a comment names
 * ITK-SNAP or a line holds a double quote.
 *
 * The table is kept sorted by index, so a lookup is a binary search.
 */
#include "context.h"
#include "lex.h"
#include "volume.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* sw_labels_default's opacity of a voxel: a few voxels of a region hide
   what is behind it, one lets it through. */
#define LABEL_DEFAULT_ALPHA 96

struct sw_labels {
    sw_context *ctx;
    size_t count;
    sw_label *items;
};

static int by_index(const void *a, const void *b)
{
    uint32_t x = ((const sw_label *)a)->index, y = ((const sw_label *)b)->index;
    return x < y ? -1 : x > y;
}

typedef enum label_format { LABELS_SLICER, LABELS_FREESURFER, LABELS_ITKSNAP } label_format;

/* Whether s holds word, ASCII case-insensitively. */
static int has_word(lex_span s, const char *word)
{
    const size_t n = strlen(word);
    size_t i, k;
    for (i = 0; i + n <= s.len; i++) {
        for (k = 0; k < n; k++) {
            char c = s.s[i + k];
            if (c >= 'A' && c <= 'Z')
                c = (char)(c - 'A' + 'a');
            if (c != word[k])
                break;
        }
        if (k == n)
            return 1;
    }
    return 0;
}

/* Whether a line has ITK-SNAP's shape: seven fields, then the label in
   double quotes to the end (a Slicer name may hold a quote too). */
static int itksnap_line(lex_span t)
{
    const char *quote = memchr(t.s, '"', t.len);
    lex_span head, tok;
    size_t n = 0;
    if (quote == NULL || t.s[t.len - 1] != '"' || quote == t.s + t.len - 1)
        return 0;
    head.s = t.s;
    head.len = (size_t)(quote - t.s);
    while (lex_token(&head, &tok))
        n++;
    return n == 7;
}

/* The format, from the comments and lines (see the top of the file);
   the all-zero rule for FreeSurfer is applied after parsing. */
static label_format labels_sniff(const char *text, size_t len, size_t pos)
{
    lex_span line, t;
    int freesurfer = 0;
    while (lex_line(text, len, &pos, &line)) {
        t = lex_trim(line);
        if (t.len > 0 && t.s[0] == '#') {
            if (has_word(t, "itk-snap"))
                return LABELS_ITKSNAP;
            if (has_word(t, "freesurfer") || has_word(t, "#no. label name"))
                freesurfer = 1;
        } else if (itksnap_line(t)) {
            return LABELS_ITKSNAP;
        }
    }
    return freesurfer ? LABELS_FREESURFER : LABELS_SLICER;
}

typedef struct label_line {
    sw_context *ctx;
    const char *name;
    size_t line_no;
    label_format format;
} label_line;

static sw_status label_index(const label_line *p, lex_span tok, sw_label *l)
{
    char show[LEX_SHOW];
    uint64_t v;
    if (!lex_u64(tok, SW_MAX_LABEL_INDEX, &v))
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: index '%s' is not a whole number 0..%u",
                        p->name, p->line_no, lex_show(tok, show), SW_MAX_LABEL_INDEX);
    l->index = (uint32_t)v;
    return SW_OK;
}

static sw_status label_name(const label_line *p, const char *s, size_t n, sw_label *l)
{
    lex_span t = {s, n};
    char show[LEX_SHOW];
    if (n == 0)
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: the label's name is empty", p->name,
                        p->line_no);
    if (n >= SW_MAX_LABEL_NAME)
        return ctx_fail(p->ctx, SW_ERR_LIMIT, "%s:%zu: name '%s...' is longer than %d bytes",
                        p->name, p->line_no, lex_show(t, show), SW_MAX_LABEL_NAME - 1);
    if (memchr(s, '\0', n) != NULL)
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: NUL byte (not a text table)", p->name,
                        p->line_no);
    memcpy(l->name, s, n);
    l->name[n] = '\0';
    return SW_OK;
}

/* INDEX NAME R G B A [TISSUE], Slicer's or FreeSurfer's. */
static sw_status parse_columns(const label_line *p, lex_span rest, sw_label *l)
{
    lex_span tok[8];
    char show[LEX_SHOW];
    size_t n = 0, i, want = p->format == LABELS_FREESURFER ? 7 : 6;
    uint64_t v;
    sw_status st;
    while (n < 8 && lex_token(&rest, &tok[n]))
        n++;
    if (n < 6 || n > want)
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: expected INDEX NAME R G B A%s, %s",
                        p->name, p->line_no,
                        p->format == LABELS_FREESURFER ? " [TISSUE-TYPE] (FreeSurfer)" : "",
                        n < 6 ? "found fewer fields" : "found more fields");
    if ((st = label_index(p, tok[0], l)) != SW_OK ||
        (st = label_name(p, tok[1].s, tok[1].len, l)) != SW_OK)
        return st;
    for (i = 0; i < 4; i++) {
        if (!lex_u64(tok[2 + i], 255, &v))
            return ctx_fail(p->ctx, SW_ERR_FORMAT,
                            "%s:%zu: %c '%s' is not a whole number 0..255", p->name, p->line_no,
                            "RGBA"[i], lex_show(tok[2 + i], show));
        l->rgba[i] = (uint8_t)v;
    }
    if (n == 7 && !lex_u64(tok[6], UINT32_MAX, &v))
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "%s:%zu: tissue type '%s' is not a whole number (FreeSurfer)", p->name,
                        p->line_no, lex_show(tok[6], show));
    return SW_OK;
}

/* IDX R G B A VIS MSH "LABEL", ITK-SNAP's. */
static sw_status parse_itksnap(const label_line *p, lex_span rest, sw_label *l)
{
    static const char *const what[] = {"IDX", "R", "G", "B", "A", "VIS", "MSH"};
    lex_span tok[7];
    char show[LEX_SHOW];
    const char *close;
    double a;
    uint64_t v;
    size_t n = 0, i;
    sw_status st;
    while (n < 7 && lex_token(&rest, &tok[n]))
        n++;
    rest = lex_trim(rest);
    if (n < 7 || rest.len < 2 || rest.s[0] != '"' ||
        (close = memchr(rest.s + 1, '"', rest.len - 1)) == NULL ||
        lex_trim((lex_span){close + 1, rest.len - (size_t)(close + 1 - rest.s)}).len != 0)
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "%s:%zu: expected IDX R G B A VIS MSH \"LABEL\" (ITK-SNAP), the label "
                        "in double quotes",
                        p->name, p->line_no);
    if ((st = label_index(p, tok[0], l)) != SW_OK ||
        (st = label_name(p, rest.s + 1, (size_t)(close - rest.s - 1), l)) != SW_OK)
        return st;
    for (i = 1; i < 7; i++) {
        if (i == 4)
            continue;
        if (!lex_u64(tok[i], i < 4 ? 255 : 1, &v))
            return ctx_fail(p->ctx, SW_ERR_FORMAT,
                            "%s:%zu: %s '%s' is not a whole number 0..%d", p->name, p->line_no,
                            what[i], lex_show(tok[i], show), i < 4 ? 255 : 1);
        if (i < 4)
            l->rgba[i - 1] = (uint8_t)v;
        else if (i == 5 && v == 0)
            l->rgba[3] = 0; /* hidden */
    }
    if (!lex_double(tok[4], &a) || a < 0 || a > 1)
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "%s:%zu: A '%s' is not a number 0..1", p->name,
                        p->line_no, lex_show(tok[4], show));
    if (!lex_u64(tok[5], 1, &v) || v != 0)
        l->rgba[3] = (uint8_t)lround(255 * a);
    return SW_OK;
}

/* A label's index and the line that gave it, for a duplicate's message. */
typedef struct label_seen {
    uint32_t index;
    size_t line;
} label_seen;

static int by_index_then_line(const void *a, const void *b)
{
    const label_seen *x = a, *y = b;
    if (x->index != y->index)
        return x->index < y->index ? -1 : 1;
    return x->line < y->line ? -1 : x->line > y->line;
}

/* SW_OK, or the first index that appears twice with both its lines. The
   items are sorted without their lines, so the pairs are sorted apart. */
static sw_status check_unique(sw_context *ctx, const char *name, const label_seen *lines,
                              size_t count)
{
    label_seen *sorted;
    size_t i;
    if (count < 2)
        return SW_OK;
    sorted = ctx_alloc_array(ctx, count, sizeof(*sorted));
    if (sorted == NULL)
        return ctx_fail_nomem(ctx, "a label table's lines", count * sizeof(*sorted));
    memcpy(sorted, lines, count * sizeof(*sorted));
    qsort(sorted, count, sizeof(*sorted), by_index_then_line);
    for (i = 1; i < count; i++)
        if (sorted[i].index == sorted[i - 1].index)
            break;
    if (i < count) {
        const sw_status st =
            ctx_fail(ctx, SW_ERR_FORMAT, "%s:%zu: index %lu appears twice, first on line %zu",
                     name, sorted[i].line, (unsigned long)sorted[i].index, sorted[i - 1].line);
        ctx_free(ctx, sorted);
        return st;
    }
    ctx_free(ctx, sorted);
    return SW_OK;
}

sw_status sw_labels_parse(sw_context *ctx, const char *text, size_t len, const char *name,
                          sw_labels **out)
{
    sw_labels *t;
    size_t pos = 0, lines = 0, cap, i;
    lex_span line;
    label_line p;
    label_seen *at;
    int all_clear = 1;
    sw_status st;

    if (ctx == NULL)
        return SW_ERR_INVALID;
    if ((text == NULL && len > 0) || out == NULL)
        return ctx_fail(ctx, SW_ERR_INVALID, "sw_labels_parse: NULL argument");
    if (name == NULL)
        name = "label table";
    /* Slicer's tables are written by editors too: a byte-order mark
       first is not part of the first line */
    pos = lex_bom(text, len);
    /* One label a line at most: count lines to size the array once. */
    for (i = 0; i < len; i++)
        lines += text[i] == '\n';
    cap = lines + 1 < SW_MAX_LABELS ? lines + 1 : SW_MAX_LABELS;
    p.ctx = ctx;
    p.name = name;
    p.line_no = 0;
    p.format = labels_sniff(text, len, pos);

    t = ctx_alloc(ctx, sizeof(*t));
    if (t == NULL)
        return ctx_fail_nomem(ctx, "a label table", sizeof(*t));
    t->ctx = ctx;
    t->count = 0;
    t->items = ctx_alloc_array(ctx, cap, sizeof(sw_label));
    at = ctx_alloc_array(ctx, cap, sizeof(*at));
    if (t->items == NULL || at == NULL) {
        ctx_free(ctx, at);
        ctx_free(ctx, t->items);
        ctx_free(ctx, t);
        return ctx_fail_nomem(ctx, "labels", cap * (sizeof(sw_label) + sizeof(*at)));
    }

    while (lex_line(text, len, &pos, &line)) {
        const char *hash, *quote;
        p.line_no++;
        if (memchr(line.s, '\0', line.len) != NULL) {
            st = ctx_fail(ctx, SW_ERR_FORMAT, "%s:%zu: NUL byte (not a text table)", name,
                          p.line_no);
            goto fail;
        }
        /* '#' starts a comment, but not inside ITK-SNAP's quoted label */
        hash = memchr(line.s, '#', line.len);
        quote = memchr(line.s, '"', line.len);
        if (hash != NULL && (quote == NULL || hash < quote))
            line.len = (size_t)(hash - line.s);
        if (lex_count(line) == 0)
            continue;
        if (t->count == SW_MAX_LABELS) {
            st = ctx_fail(ctx, SW_ERR_LIMIT, "%s:%zu: more than %u labels", name, p.line_no,
                          SW_MAX_LABELS);
            goto fail;
        }
        st = p.format == LABELS_ITKSNAP ? parse_itksnap(&p, line, &t->items[t->count])
                                        : parse_columns(&p, line, &t->items[t->count]);
        if (st != SW_OK)
            goto fail;
        all_clear &= t->items[t->count].rgba[3] == 0;
        at[t->count].index = t->items[t->count].index;
        at[t->count].line = p.line_no;
        t->count++;
    }
    if (p.format == LABELS_SLICER && all_clear && t->count > 0)
        p.format = LABELS_FREESURFER;
    for (i = 0; i < t->count && p.format == LABELS_FREESURFER; i++)
        t->items[i].rgba[3] = t->items[i].index == 0 ? 0 : (uint8_t)(255 - t->items[i].rgba[3]);

    if ((st = check_unique(ctx, name, at, t->count)) != SW_OK)
        goto fail;
    ctx_free(ctx, at);
    qsort(t->items, t->count, sizeof(sw_label), by_index);
    *out = t;
    return SW_OK;

fail:
    ctx_free(ctx, at);
    sw_labels_destroy(t);
    return st;
}

sw_status sw_labels_load(sw_context *ctx, const char *path, sw_labels **out)
{
    FILE *f;
    char *text;
    size_t len;
    uint64_t size;
    sw_status st;

    if (ctx == NULL)
        return SW_ERR_INVALID;
    if (path == NULL || out == NULL)
        return ctx_fail(ctx, SW_ERR_INVALID, "sw_labels_load: NULL argument");
    /* A table is a regular file: its size is checked before reading. */
    st = volume_open_regular(ctx, path, &f, &size);
    if (st != SW_OK)
        return st;
    /* A table of SW_MAX_LABELS lines of a few dozen bytes each. */
    if (size > 64ull * SW_MAX_LABELS) {
        fclose(f);
        return ctx_fail(ctx, SW_ERR_LIMIT,
                        "%s: %llu bytes is above the limit of "
                        "%llu for a label table",
                        path, (unsigned long long)size, 64ull * SW_MAX_LABELS);
    }
    text = ctx_alloc(ctx, (size_t)size + 1);
    if (text == NULL) {
        fclose(f);
        return ctx_fail_nomem(ctx, "a label table", (size_t)size + 1);
    }
    len = fread(text, 1, (size_t)size, f);
    if (len != (size_t)size) {
        ctx_free(ctx, text);
        fclose(f);
        return ctx_fail(ctx, SW_ERR_IO, "%s: read failed", path);
    }
    fclose(f);
    st = sw_labels_parse(ctx, text, len, path, out);
    ctx_free(ctx, text);
    return st;
}

void sw_labels_destroy(sw_labels *labels)
{
    if (labels == NULL)
        return;
    ctx_free(labels->ctx, labels->items);
    ctx_free(labels->ctx, labels);
}

size_t sw_labels_count(const sw_labels *labels)
{
    return labels != NULL ? labels->count : 0;
}

const sw_label *sw_labels_at(const sw_labels *labels, size_t i)
{
    return labels != NULL && i < labels->count ? &labels->items[i] : NULL;
}

const sw_label *sw_labels_find(const sw_labels *labels, uint32_t index)
{
    size_t lo = 0, hi;
    if (labels == NULL)
        return NULL;
    hi = labels->count;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (labels->items[mid].index < index)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < labels->count && labels->items[lo].index == index ? &labels->items[lo] : NULL;
}

/* The hue of label i: i times the golden ratio's fraction of a turn, so
   that labels near in number, often neighbours in an atlas, are far apart
   on the colour wheel however many there are. */
static void label_color(uint32_t index, uint8_t rgb[3])
{
    const double s = 0.65, v = 1.0;
    double h = fmod(index * 0.6180339887498949, 1.0) * 6.0, f, p, q, t, c[3];
    int k = (int)h;
    f = h - k;
    p = v * (1 - s);
    q = v * (1 - s * f);
    t = v * (1 - s * (1 - f));
    switch (k % 6) {
    case 0:
        c[0] = v, c[1] = t, c[2] = p;
        break;
    case 1:
        c[0] = q, c[1] = v, c[2] = p;
        break;
    case 2:
        c[0] = p, c[1] = v, c[2] = t;
        break;
    case 3:
        c[0] = p, c[1] = q, c[2] = v;
        break;
    case 4:
        c[0] = t, c[1] = p, c[2] = v;
        break;
    default:
        c[0] = v, c[1] = p, c[2] = q;
        break;
    }
    for (k = 0; k < 3; k++)
        rgb[k] = (uint8_t)lround(255 * c[k]);
}

sw_status sw_labels_default(sw_context *ctx, const sw_volume *vol, sw_labels **out)
{
    uint8_t *seen;
    size_t n, i, count = 0;
    sw_labels *t;

    if (ctx == NULL)
        return SW_ERR_INVALID;
    if (vol == NULL || out == NULL)
        return ctx_fail(ctx, SW_ERR_INVALID, "sw_labels_default: NULL argument");
    if (vol->desc.type == SW_FLOAT32 || vol->desc.type == SW_FLOAT64)
        return ctx_fail(ctx, SW_ERR_UNSUPPORTED,
                        "sw_labels_default: labels are integers (uint8, int16, ...), not %s",
                        sw_scalar_name(vol->desc.type));
    /* the census is one byte an id */
    if (vol->min < 0 || vol->max > 65535)
        return ctx_fail(ctx, SW_ERR_LIMIT,
                        "sw_labels_default: label ids must be in 0..65535; this %s volume's "
                        "run from %.0f to %.0f",
                        sw_scalar_name(vol->desc.type), vol->min, vol->max);
    seen = ctx_alloc(ctx, 65536);
    if (seen == NULL)
        return ctx_fail_nomem(ctx, "a label census", 65536);
    memset(seen, 0, 65536);
    n = volume_voxels(vol);
    for (i = 0; i < n; i++)
        seen[(uint32_t)volume_value(vol, i)] = 1;
    seen[0] = 0;
    for (i = 0; i < 65536; i++)
        count += seen[i];
    t = ctx_alloc(ctx, sizeof(*t));
    if (t == NULL) {
        ctx_free(ctx, seen);
        return ctx_fail_nomem(ctx, "a label table", sizeof(*t));
    }
    t->ctx = ctx;
    t->count = 0;
    t->items = ctx_alloc_array(ctx, count > 0 ? count : 1, sizeof(sw_label));
    if (t->items == NULL) {
        ctx_free(ctx, seen);
        ctx_free(ctx, t);
        return ctx_fail_nomem(ctx, "labels", count * sizeof(sw_label));
    }
    for (i = 1; i < 65536; i++) {
        sw_label *l;
        if (!seen[i])
            continue;
        l = &t->items[t->count++];
        l->index = (uint32_t)i;
        snprintf(l->name, sizeof(l->name), "label%zu", i);
        label_color(l->index, l->rgba);
        l->rgba[3] = LABEL_DEFAULT_ALPHA;
    }
    ctx_free(ctx, seen);
    *out = t;
    return SW_OK;
}
