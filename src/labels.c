/*
 * labels.c - colour tables for label volumes, in 3D Slicer's text format
 * (also FreeSurfer's LUT files):
 *
 *     # comment
 *     0   Background      0   0   0   0      INDEX NAME R G B A
 *     1   tissue        128 174 128 255      A = 0 hides the label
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

/* A label's index and the line that gave it, for a duplicate's message. */
typedef struct label_line {
    uint32_t index;
    size_t line;
} label_line;

static int by_index_then_line(const void *a, const void *b)
{
    const label_line *x = a, *y = b;
    if (x->index != y->index)
        return x->index < y->index ? -1 : 1;
    return x->line < y->line ? -1 : x->line > y->line;
}

/* SW_OK, or the first index that appears twice with both its lines. The
   items are sorted without their lines, so the pairs are sorted apart. */
static sw_status check_unique(sw_context *ctx, const char *name, const label_line *lines,
                              size_t count)
{
    label_line *sorted;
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
    size_t pos = 0, line_no = 0, lines = 0, cap, i;
    lex_span line;
    label_line *at;
    char show[LEX_SHOW];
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
        lex_span tok[7], rest;
        size_t n = 0;
        uint64_t v;
        sw_label *l;
        const char *hash;
        line_no++;
        if (memchr(line.s, '\0', line.len) != NULL) {
            st = ctx_fail(ctx, SW_ERR_FORMAT, "%s:%zu: NUL byte (not a text table)", name,
                          line_no);
            goto fail;
        }
        hash = memchr(line.s, '#', line.len);
        if (hash != NULL)
            line.len = (size_t)(hash - line.s);
        rest = line;
        while (n < 7 && lex_token(&rest, &tok[n]))
            n++;
        if (n == 0)
            continue;
        if (n != 6) {
            st = ctx_fail(ctx, SW_ERR_FORMAT, "%s:%zu: expected INDEX NAME R G B A, %s", name,
                          line_no, n < 6 ? "found fewer fields" : "found more fields");
            goto fail;
        }
        if (t->count == SW_MAX_LABELS) {
            st = ctx_fail(ctx, SW_ERR_LIMIT, "%s:%zu: more than %u labels", name, line_no,
                          SW_MAX_LABELS);
            goto fail;
        }
        l = &t->items[t->count];
        if (!lex_u64(tok[0], SW_MAX_LABEL_INDEX, &v)) {
            st = ctx_fail(ctx, SW_ERR_FORMAT, "%s:%zu: index '%s' is not a whole number 0..%u",
                          name, line_no, lex_show(tok[0], show), SW_MAX_LABEL_INDEX);
            goto fail;
        }
        l->index = (uint32_t)v;
        if (tok[1].len >= SW_MAX_LABEL_NAME) {
            st = ctx_fail(ctx, SW_ERR_LIMIT, "%s:%zu: name '%s...' is longer than %d bytes",
                          name, line_no, lex_show(tok[1], show), SW_MAX_LABEL_NAME - 1);
            goto fail;
        }
        memcpy(l->name, tok[1].s, tok[1].len);
        l->name[tok[1].len] = '\0';
        for (i = 0; i < 4; i++) {
            if (!lex_u64(tok[2 + i], 255, &v)) {
                st =
                    ctx_fail(ctx, SW_ERR_FORMAT, "%s:%zu: %c '%s' is not a whole number 0..255",
                             name, line_no, "RGBA"[i], lex_show(tok[2 + i], show));
                goto fail;
            }
            l->rgba[i] = (uint8_t)v;
        }
        at[t->count].index = l->index;
        at[t->count].line = line_no;
        t->count++;
    }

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
    if (vol->desc.type != SW_UINT8 && vol->desc.type != SW_UINT16)
        return ctx_fail(ctx, SW_ERR_UNSUPPORTED,
                        "sw_labels_default: labels are uint8 or uint16, not %s",
                        sw_scalar_name(vol->desc.type));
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
