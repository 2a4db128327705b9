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
 * what its content is. Each format is one row of the table below.
 *
 * "presets.json:Name" names the preset Name of a ParaView file; it is
 * read so only when no file has the whole name, so that a name with a
 * colon in it still opens.
 */
#include "tf_import.h"

#include <stdio.h>
#include <sys/stat.h>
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

/* A format's reader; preset is NULL but for ParaView's files. */
typedef sw_status (*tf_reader)(sw_transfer *tf, const char *text, size_t len, const char *name,
                               const sw_volume *vol, const char *preset);

static sw_status read_native(sw_transfer *tf, const char *text, size_t len, const char *name,
                             const sw_volume *vol, const char *preset)
{
    (void)vol;
    (void)preset;
    return sw_transfer_parse(tf, text, len, name);
}

static sw_status read_slicer(sw_transfer *tf, const char *text, size_t len, const char *name,
                             const sw_volume *vol, const char *preset)
{
    (void)preset;
    return tf_slicer_parse(tf, text, len, name, tf_import_spacing(vol));
}

/* ParaView's colour maps keep their own values (sw_transfer_rescale
   stretches them), so the volume is not needed. */
static sw_status read_paraview(sw_transfer *tf, const char *text, size_t len, const char *name,
                               const sw_volume *vol, const char *preset)
{
    (void)vol;
    return tf_paraview_parse(tf, text, len, name, preset);
}

typedef struct tf_format {
    tf_kind kind;
    const char *ext;  /* with the dot; NULL: recognised, not read */
    const char *what; /* for messages                             */
    tf_reader read;
} tf_format;

/* One row a format. */
static const tf_format formats[] = {
    {TF_KIND_NATIVE, ".tf", "shearwarp transfer function", read_native},
    {TF_KIND_SLICER, ".vp", "3D Slicer volume property", read_slicer},
    {TF_KIND_JSON, ".json", "ParaView JSON colour map", read_paraview},
    {TF_KIND_XML, ".xml", "ParaView XML colour map", read_paraview},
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
                             const sw_volume *vol, const char *preset)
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
    if (by_name == NULL && by_content != NULL && by_content->read != NULL)
        by_name = by_content;
    if (preset != NULL && (by_name == NULL || by_name->read != read_paraview))
        return ctx_fail(tf->ctx, SW_ERR_INVALID,
                        "%s: a preset name (':%s') needs a ParaView .json or .xml file", path,
                        preset);
    if (by_name != NULL)
        return by_name->read(tf, text, len, path, vol, preset);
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

/* The length of path's file part when path is "FILE.json:NAME" or
   "FILE.xml:NAME" and no file has the whole name; 0 otherwise. */
static size_t preset_split(const char *path)
{
    const char *colon = strrchr(path, ':'), *ext;
    struct stat sb;
    size_t n;
    if (colon == NULL || colon[1] == '\0' || stat(path, &sb) == 0)
        return 0;
    n = (size_t)(colon - path);
    for (ext = colon; ext > path && ext[-1] != '.' && ext[-1] != '/'; ext--)
        ;
    if (ext == path || ext[-1] != '.')
        return 0;
    ext--;
    if ((colon - ext == 5 && strncasecmp(ext, ".json", 5) == 0) ||
        (colon - ext == 4 && strncasecmp(ext, ".xml", 4) == 0))
        return n;
    return 0;
}

sw_status sw_transfer_import(sw_transfer *tf, const char *path, const sw_volume *vol)
{
    char *text = NULL, *file = NULL;
    const char *preset = NULL;
    size_t len = 0, n;
    sw_status st;

    if (tf == NULL)
        return SW_ERR_INVALID;
    if (path == NULL)
        return ctx_fail(tf->ctx, SW_ERR_INVALID, "sw_transfer_import: NULL path");
    n = preset_split(path);
    if (n > 0) {
        file = ctx_alloc(tf->ctx, n + 1);
        if (file == NULL)
            return ctx_fail_nomem(tf->ctx, "a file name", n + 1);
        memcpy(file, path, n);
        file[n] = '\0';
        preset = path + n + 1;
        path = file;
    }
    st = tf_read_file(tf->ctx, path, &text, &len);
    if (st == SW_OK)
        st = import_text(tf, path, text, len, vol, preset);
    ctx_free(tf->ctx, text);
    ctx_free(tf->ctx, file);
    return st;
}
