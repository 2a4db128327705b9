/*
 * tf_load.c - sw_transfer_import: a transfer function file of any format
 * the library reads, chosen by the name's extension and checked against
 * the content.
 *
 * The extension decides, because a user names a file for what it is; the
 * content is then sniffed, and a file whose content is plainly another
 * format's is refused with both named, instead of failing on line 1 with
 * a message about the wrong format. A name with no extension or an
 * unknown one (a pipe, Slicer's other name for a .vp, .txt) is read as
 * what its content is. Each format is one row of the table below; a new
 * reader (ParaView's .json and .xml colour maps) is a row and a reader.
 */
#include "tf_import.h"

#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "lex.h"

typedef enum tf_kind {
    TF_KIND_UNKNOWN,
    TF_KIND_NATIVE, /* this project's .tf                */
    TF_KIND_SLICER, /* 3D Slicer's volume property, .vp  */
    TF_KIND_JSON,   /* JSON (ParaView's colour maps)     */
    TF_KIND_XML     /* XML (ParaView's colour maps)      */
} tf_kind;

typedef sw_status (*tf_reader)(sw_transfer *tf, const char *text, size_t len, const char *name,
                               const sw_volume *vol);

static sw_status read_native(sw_transfer *tf, const char *text, size_t len, const char *name,
                             const sw_volume *vol)
{
    (void)vol;
    return sw_transfer_parse(tf, text, len, name);
}

static sw_status read_slicer(sw_transfer *tf, const char *text, size_t len, const char *name,
                             const sw_volume *vol)
{
    return tf_slicer_parse(tf, text, len, name, tf_import_spacing(vol));
}

typedef struct tf_format {
    tf_kind kind;
    const char *ext;  /* with the dot; NULL: recognised, not read */
    const char *what; /* for messages                             */
    tf_reader read;
} tf_format;

/* One row a format. JSON and XML are recognised, so that a ParaView
   file gets a message that says what it is; their readers plug in as
   rows with an extension and a reader. */
static const tf_format formats[] = {
    {TF_KIND_NATIVE, ".tf", "shearwarp transfer function", read_native},
    {TF_KIND_SLICER, ".vp", "3D Slicer volume property", read_slicer},
    {TF_KIND_JSON, NULL, "JSON file", NULL},
    {TF_KIND_XML, NULL, "XML file", NULL},
};

#define NFORMATS (sizeof(formats) / sizeof(formats[0]))

static const tf_format *format_of_kind(tf_kind kind)
{
    size_t i;
    for (i = 0; i < NFORMATS; i++)
        if (formats[i].kind == kind)
            return &formats[i];
    return NULL;
}

/* The extension of path's last component ("x.d/y" has none), or NULL. */
static const char *path_ext(const char *path)
{
    const char *base = strrchr(path, '/'), *dot;
    base = base != NULL ? base + 1 : path;
    dot = strrchr(base, '.');
    return dot != NULL && dot != base ? dot : NULL;
}

/* The first line that is not blank or only a '#' comment, trimmed. */
static int first_rule_line(const char *text, size_t len, lex_span *out)
{
    size_t pos = lex_bom(text, len);
    lex_span line;
    while (lex_line(text, len, &pos, &line)) {
        line = lex_trim(line);
        if (line.len > 0 && line.s[0] != '#') {
            *out = line;
            return 1;
        }
    }
    return 0;
}

/* What the content looks like; TF_KIND_UNKNOWN when it is nothing known,
   or blank and comments only (which every format but .vp may be). */
static tf_kind sniff(const char *text, size_t len)
{
    static const char *const rules[] = {"opacity", "color", "gradient", "shading", "material"};
    lex_span line, tok;
    size_t i;

    if (!first_rule_line(text, len, &line))
        return TF_KIND_UNKNOWN;
    if (line.s[0] == '{' || line.s[0] == '[')
        return TF_KIND_JSON;
    if (line.s[0] == '<')
        return TF_KIND_XML;
    if (tf_slicer_sniff(text, len))
        return TF_KIND_SLICER;
    if (lex_token(&line, &tok))
        for (i = 0; i < sizeof(rules) / sizeof(rules[0]); i++)
            if (lex_is(tok, rules[i]))
                return TF_KIND_NATIVE;
    return TF_KIND_UNKNOWN;
}

/* The known extensions for a message: ".tf, .vp". */
static void known_exts(char *buf, size_t size)
{
    size_t i, n = 0;
    buf[0] = '\0';
    for (i = 0; i < NFORMATS && n < size; i++) {
        int w;
        if (formats[i].ext == NULL)
            continue;
        w = snprintf(buf + n, size - n, "%s%s", n ? ", " : "", formats[i].ext);
        if (w < 0)
            break;
        n += (size_t)w;
    }
}

static sw_status import_text(sw_transfer *tf, const char *path, const char *text, size_t len,
                             const sw_volume *vol)
{
    const char *ext = path_ext(path);
    const tf_format *by_name = NULL, *by_content = format_of_kind(sniff(text, len));
    lex_span rule;
    char exts[64];
    size_t i;

    for (i = 0; ext != NULL && i < NFORMATS; i++)
        if (formats[i].ext != NULL && strcasecmp(ext, formats[i].ext) == 0)
            by_name = &formats[i];
    known_exts(exts, sizeof(exts));
    if (by_name != NULL && by_content != NULL && by_content != by_name)
        return ctx_fail(tf->ctx, SW_ERR_FORMAT, "%s: named %s, a %s, but its content is a %s%s",
                        path, by_name->ext, by_name->what, by_content->what,
                        by_content->read != NULL ? "; rename it" : "");
    if (by_name != NULL)
        return by_name->read(tf, text, len, path, vol);
    if (by_content != NULL && by_content->read != NULL)
        return by_content->read(tf, text, len, path, vol);
    if (by_content != NULL)
        return ctx_fail(tf->ctx, SW_ERR_FORMAT,
                        "%s: a %s, which is not a transfer function format this library "
                        "reads (it reads %s)",
                        path, by_content->what, exts);
    /* nothing but blank lines and comments: an empty .tf */
    if (!first_rule_line(text, len, &rule))
        return sw_transfer_parse(tf, text, len, path);
    if (ext != NULL)
        return ctx_fail(tf->ctx, SW_ERR_FORMAT,
                        "%s: the extension %s is none of the transfer function formats' "
                        "(%s), and the content is none of theirs either",
                        path, ext, exts);
    return ctx_fail(tf->ctx, SW_ERR_FORMAT,
                    "%s: no extension, and the content is none of the transfer function "
                    "formats' (%s)",
                    path, exts);
}

sw_status sw_transfer_import(sw_transfer *tf, const char *path, const sw_volume *vol)
{
    char *text = NULL;
    size_t len = 0;
    sw_status st;

    if (tf == NULL)
        return SW_ERR_INVALID;
    if (path == NULL)
        return ctx_fail(tf->ctx, SW_ERR_INVALID, "sw_transfer_import: NULL path");
    st = tf_read_file(tf->ctx, path, &text, &len);
    if (st == SW_OK)
        st = import_text(tf, path, text, len, vol);
    ctx_free(tf->ctx, text);
    return st;
}
