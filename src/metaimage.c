/*
 * metaimage.c - the MetaImage header (ITK, VTK, ParaView): "Key = Value"
 * lines, the data in the same file (.mha, ElementDataFile = LOCAL) or in
 * another (.mhd). ElementDataFile is always the last key:
 *
 *     ObjectType = Image
 *     NDims = 3                         only 3
 *     DimSize = 256 256 128             x fastest
 *     ElementSpacing = 1 1 2.5          (ElementSize if no spacing)
 *     ElementType = MET_SHORT           MET_UCHAR ... MET_DOUBLE
 *     ElementByteOrderMSB = False       or BinaryDataByteOrderMSB
 *     HeaderSize = 0                    bytes before the data; -1 = the
 *                                       samples are the file's last bytes
 *     CompressedData = True             a zlib stream
 *     ElementDataFile = LOCAL           or a file name; the samples
 *                                       follow this line when LOCAL
 *     TransformMatrix = 1 0 0 0 1 0 0 0 1   (or Rotation, Orientation)
 *     Offset = -90 -126 72              (or Origin, Position)
 *     AnatomicalOrientation = RAI       when there is no TransformMatrix
 *
 * Keys are case-insensitive; the ones read here may appear once; keys not
 * needed (CenterOfRotation, ...) are skipped. With LOCAL, a HeaderSize
 * N > 0 skips N more bytes after the header.
 *
 * The geometry is ITK's, whose world is LPS (+x left, +y posterior, +z
 * superior): TransformMatrix's first three numbers are index axis x's
 * unit direction, the next three y's, the last three z's (ITK reads each
 * group of NDims as one axis's direction), Offset the first voxel's
 * centre, ElementSpacing the steps' lengths. AnatomicalOrientation
 * names, for each axis, the side it comes FROM: ITK writes "RAI" for the
 * identity direction, whose x runs from right to left. Both are turned
 * into RAS here; with neither, the volume has no orientation.
 */
#include "header.h"
#include "orient.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

enum {
    K_NDIMS = 1 << 0,
    K_DIMSIZE = 1 << 1,
    K_SPACING = 1 << 2,
    K_SIZE = 1 << 3,
    K_TYPE = 1 << 4,
    K_MSB = 1 << 5,
    K_HEADERSIZE = 1 << 6,
    K_COMPRESSED = 1 << 7,
    K_DATAFILE = 1 << 8,
    K_OBJECT = 1 << 9,
    K_CHANNELS = 1 << 10,
    K_BINARY = 1 << 11,
    K_MATRIX = 1 << 12,
    K_OFFSET = 1 << 13,
    K_ANATOMY = 1 << 14
};

#define META_MAX_SKIP ((uint64_t)1 << 62)

/* The parse so far: the description being filled, the keys seen (each
   may appear once) and the values that are only combined at the end. */
typedef struct meta_parser {
    sw_context *ctx;
    size_t line;
    char show[LEX_SHOW];
    header_info h;
    unsigned seen;
    int msb, compressed, to_end, local;
    uint64_t header_size;
    double size_spacing[3]; /* ElementSize, the spacing if none is given */
    double matrix[9];       /* TransformMatrix as written (LPS)       */
    char matrix_key[32];    /* its key's spelling, for the source     */
    double offset[3];       /* Offset (LPS)                           */
    char from[4];           /* AnatomicalOrientation; "" if unknown    */
} meta_parser;

static sw_status fail(meta_parser *p, sw_status st, lex_span key, const char *why,
                      lex_span what)
{
    char k[LEX_SHOW];
    return ctx_fail(p->ctx, st, "MetaImage header line %zu: %s: %s '%s'", p->line,
                    lex_show(key, k), why, lex_show(what, p->show));
}

static sw_status parse_bool(meta_parser *p, lex_span key, lex_span v, int *out)
{
    if (lex_iis(v, "true") || lex_is(v, "1"))
        *out = 1;
    else if (lex_iis(v, "false") || lex_is(v, "0"))
        *out = 0;
    else
        return fail(p, SW_ERR_FORMAT, key, "expected True or False, not", v);
    return SW_OK;
}

static sw_status parse_type(meta_parser *p, lex_span key, lex_span v)
{
    static const struct {
        const char *name;
        sw_scalar_type type;
    } types[] = {
        {"MET_UCHAR", SW_UINT8},   {"MET_CHAR", SW_INT8},      {"MET_USHORT", SW_UINT16},
        {"MET_SHORT", SW_INT16},   {"MET_UINT", SW_UINT32},    {"MET_INT", SW_INT32},
        {"MET_FLOAT", SW_FLOAT32}, {"MET_DOUBLE", SW_FLOAT64},
    };
    size_t i;
    for (i = 0; i < sizeof(types) / sizeof(types[0]); i++) {
        if (lex_iis(v, types[i].name)) {
            p->h.desc.type = types[i].type;
            return SW_OK;
        }
    }
    if (v.len > 4 && lex_iis((lex_span){v.s, 4}, "MET_"))
        return fail(p, SW_ERR_UNSUPPORTED, key,
                    "not supported (MET_UCHAR, MET_CHAR, MET_USHORT, MET_SHORT, "
                    "MET_UINT, MET_INT, MET_FLOAT, MET_DOUBLE are):",
                    v);
    return fail(p, SW_ERR_FORMAT, key, "unknown element type", v);
}

/* Exactly three numbers, after NDims: sizes into dims (whole,
   1..SW_MAX_DIM) or, when dims is NULL, spacings into spacing. */
static sw_status parse_triple(meta_parser *p, lex_span key, lex_span v, uint32_t *dims,
                              double *spacing)
{
    lex_span t, rest = v;
    size_t n = lex_count(v);
    int i = 0;
    if (!(p->seen & K_NDIMS))
        return fail(p, SW_ERR_FORMAT, key, "comes before NDims:", v);
    if (n != 3)
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "MetaImage header line %zu: %zu entries for NDims 3", p->line, n);
    while (lex_token(&rest, &t)) {
        if (dims != NULL) {
            uint64_t d;
            if (!lex_u64(t, UINT64_MAX, &d) || d == 0)
                return fail(p, SW_ERR_FORMAT, key, "expected a whole number >= 1, not", t);
            if (d > SW_MAX_DIM)
                return ctx_fail(p->ctx, SW_ERR_LIMIT,
                                "MetaImage header line %zu: DimSize %llu is "
                                "above the limit of %u voxels per axis",
                                p->line, (unsigned long long)d, SW_MAX_DIM);
            dims[i++] = (uint32_t)d;
        } else {
            double s;
            if (!lex_double(t, &s) || s == 0)
                return fail(p, SW_ERR_FORMAT, key, "expected a finite number other than 0, not",
                            t);
            spacing[i++] = fabs(s);
        }
    }
    return SW_OK;
}

/* Exactly n numbers, after NDims. */
static sw_status parse_numbers(meta_parser *p, lex_span key, lex_span v, size_t n, double *out)
{
    lex_span t, rest = v;
    size_t count = lex_count(v), i = 0;
    char k[LEX_SHOW];
    if (!(p->seen & K_NDIMS))
        return fail(p, SW_ERR_FORMAT, key, "comes before NDims:", v);
    if (count != n)
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "MetaImage header line %zu: %s: %zu numbers, NDims 3 needs %zu",
                        p->line, lex_show(key, k), count, n);
    while (lex_token(&rest, &t))
        if (!lex_double(t, &out[i++]))
            return fail(p, SW_ERR_FORMAT, key, "expected a finite number, not", t);
    return SW_OK;
}

static sw_status key_matrix(meta_parser *p, lex_span key, lex_span v)
{
    size_t n = key.len < sizeof(p->matrix_key) - 1 ? key.len : sizeof(p->matrix_key) - 1;
    memcpy(p->matrix_key, key.s, n);
    p->matrix_key[n] = '\0';
    return parse_numbers(p, key, v, 9, p->matrix);
}

static sw_status key_offset(meta_parser *p, lex_span key, lex_span v)
{
    return parse_numbers(p, key, v, 3, p->offset);
}

/* Three letters, one of R/L, A/P, S/I each; '?' (unknown, as ITK writes
   for an image it cannot name) leaves the orientation unknown. */
static sw_status key_anatomy(meta_parser *p, lex_span key, lex_span v)
{
    double directions[3][3];
    char code[4];
    if (memchr(v.s, '?', v.len) != NULL)
        return SW_OK;
    if (v.len == 3) {
        memcpy(code, v.s, 3);
        code[3] = '\0';
        if (sw_orientation_directions(code, directions) == SW_OK) {
            memcpy(p->from, code, sizeof(code));
            return SW_OK;
        }
    }
    return fail(p, SW_ERR_FORMAT, key,
                "expected three letters, one of R or L, one of A or P and one of S or I, "
                "not",
                v);
}

static sw_status key_object(meta_parser *p, lex_span key, lex_span v)
{
    if (!lex_iis(v, "Image"))
        return fail(p, SW_ERR_UNSUPPORTED, key, "only Image objects are supported, not", v);
    return SW_OK;
}

static sw_status key_ndims(meta_parser *p, lex_span key, lex_span v)
{
    uint64_t d;
    if (!lex_u64(v, UINT64_MAX, &d) || d == 0)
        return fail(p, SW_ERR_FORMAT, key, "expected a whole number >= 1, not", v);
    if (d != 3)
        return fail(p, SW_ERR_UNSUPPORTED, key, "only 3-D volumes are supported, not", v);
    return SW_OK;
}

static sw_status key_dim_size(meta_parser *p, lex_span key, lex_span v)
{
    return parse_triple(p, key, v, p->h.desc.dims, NULL);
}

static sw_status key_spacing(meta_parser *p, lex_span key, lex_span v)
{
    return parse_triple(p, key, v, NULL, p->h.desc.spacing);
}

static sw_status key_size(meta_parser *p, lex_span key, lex_span v)
{
    return parse_triple(p, key, v, NULL, p->size_spacing);
}

/* The two byte-order keys often come together and must agree. */
static sw_status key_msb(meta_parser *p, lex_span key, lex_span v)
{
    int flag = 0;
    sw_status st = parse_bool(p, key, v, &flag);
    if (st != SW_OK)
        return st;
    if ((p->seen & K_MSB) && flag != p->msb)
        return fail(p, SW_ERR_FORMAT, key, "disagrees with the byte order given before:", v);
    p->msb = flag;
    return SW_OK;
}

static sw_status key_header_size(meta_parser *p, lex_span key, lex_span v)
{
    if (lex_is(v, "-1"))
        p->to_end = 1;
    else if (!lex_u64(v, META_MAX_SKIP, &p->header_size))
        return fail(p, SW_ERR_FORMAT, key, "expected a whole number or -1, not", v);
    return SW_OK;
}

static sw_status key_compressed(meta_parser *p, lex_span key, lex_span v)
{
    return parse_bool(p, key, v, &p->compressed);
}

static sw_status key_channels(meta_parser *p, lex_span key, lex_span v)
{
    if (!lex_is(v, "1"))
        return fail(p, SW_ERR_UNSUPPORTED, key, "only one channel (scalars) is supported, not",
                    v);
    return SW_OK;
}

static sw_status key_binary(meta_parser *p, lex_span key, lex_span v)
{
    int flag = 0;
    sw_status st = parse_bool(p, key, v, &flag);
    if (st != SW_OK)
        return st;
    if (!flag)
        return fail(p, SW_ERR_UNSUPPORTED, key, "ASCII data is not supported:", v);
    return SW_OK;
}

static sw_status key_data_file(meta_parser *p, lex_span key, lex_span v)
{
    if (lex_iis(v, "LOCAL")) {
        p->local = 1;
        return SW_OK;
    }
    if (lex_iis(v, "LIST") || lex_count(v) > 1 || memchr(v.s, '%', v.len) != NULL)
        return fail(p, SW_ERR_UNSUPPORTED, key,
                    "lists and patterns of data files are not "
                    "supported:",
                    v);
    return header_set_data_file(p->ctx, "MetaImage", v, &p->h);
}

/* The keys read, each with its handler; any other key is skipped. */
static const struct meta_key {
    const char *name, *alias; /* alias: another name of the same key */
    unsigned bit;
    sw_status (*parse)(meta_parser *p, lex_span key, lex_span value);
} meta_keys[] = {
    {"NDims", NULL, K_NDIMS, key_ndims},
    {"DimSize", NULL, K_DIMSIZE, key_dim_size},
    {"ElementSpacing", NULL, K_SPACING, key_spacing},
    {"ElementSize", NULL, K_SIZE, key_size},
    {"ElementType", NULL, K_TYPE, parse_type},
    {"ElementByteOrderMSB", "BinaryDataByteOrderMSB", K_MSB, key_msb},
    {"HeaderSize", NULL, K_HEADERSIZE, key_header_size},
    {"CompressedData", NULL, K_COMPRESSED, key_compressed},
    {"ElementDataFile", NULL, K_DATAFILE, key_data_file},
    {"ObjectType", NULL, K_OBJECT, key_object},
    {"ElementNumberOfChannels", NULL, K_CHANNELS, key_channels},
    {"BinaryData", NULL, K_BINARY, key_binary},
    {"TransformMatrix", NULL, K_MATRIX, key_matrix},
    {"Rotation", NULL, K_MATRIX, key_matrix},
    {"Orientation", NULL, K_MATRIX, key_matrix},
    {"Offset", NULL, K_OFFSET, key_offset},
    {"Origin", NULL, K_OFFSET, key_offset},
    {"Position", NULL, K_OFFSET, key_offset},
    {"AnatomicalOrientation", NULL, K_ANATOMY, key_anatomy},
};

static const struct meta_key *find_key(lex_span key)
{
    size_t i;
    for (i = 0; i < sizeof(meta_keys) / sizeof(meta_keys[0]); i++)
        if (lex_iis(key, meta_keys[i].name) ||
            (meta_keys[i].alias != NULL && lex_iis(key, meta_keys[i].alias)))
            return &meta_keys[i];
    return NULL;
}

/* One trimmed line: blank, a comment or "Key = Value". */
static sw_status parse_line(meta_parser *p, lex_span line)
{
    const struct meta_key *k;
    lex_span key, value;
    sw_status st;

    if (line.len == 0 || line.s[0] == '#')
        return SW_OK;
    if (!lex_split(line, "=", &key, &value))
        return fail(p, SW_ERR_FORMAT, line, "expected 'Key = Value', not", line);
    k = find_key(key);
    if (k == NULL)
        return SW_OK;
    if ((p->seen & k->bit) && k->bit != K_MSB)
        return fail(p, SW_ERR_FORMAT, key, "appears twice:", key);
    st = k->parse(p, key, value);
    p->seen |= k->bit;
    return st;
}

/* The letter opposite another: where an axis that comes from one side
   goes. */
static char opposite(char side)
{
    static const char pairs[] = "RLLRAPPASIIS";
    const char upper = (char)(side & ~0x20);
    unsigned i;
    for (i = 0; i < sizeof(pairs) - 1; i += 2)
        if (pairs[i] == upper)
            return pairs[i + 1];
    return '?';
}

/* The index-to-world matrix from TransformMatrix (or failing it
   AnatomicalOrientation), ElementSpacing and Offset: LPS to RAS negates
   each vector's first two components. The directions are made unit
   vectors, so that the voxel's size stays ElementSpacing. */
static sw_status set_geometry(meta_parser *p)
{
    header_info *h = &p->h;
    double directions[3][3], origin[3];
    unsigned a, w;
    sw_status st;
    if (p->seen & K_MATRIX) {
        for (a = 0; a < 3; a++) {
            double len = 0;
            for (w = 0; w < 3; w++)
                len += p->matrix[3 * a + w] * p->matrix[3 * a + w];
            len = sqrt(len);
            if (!(len > 1e-6))
                return ctx_fail(p->ctx, SW_ERR_FORMAT,
                                "MetaImage header: %s: index axis %c's direction (numbers "
                                "%u to %u) has no length",
                                p->matrix_key, "xyz"[a], 3 * a + 1, 3 * a + 3);
            for (w = 0; w < 3; w++)
                directions[a][w] = (w < 2 ? -1.0 : 1.0) * p->matrix[3 * a + w] / len;
        }
        snprintf(h->orientation_source, sizeof(h->orientation_source), "%s", p->matrix_key);
    } else if (p->from[0] != '\0') {
        char to[4];
        for (a = 0; a < 3; a++)
            to[a] = opposite(p->from[a]);
        to[3] = '\0';
        if (sw_orientation_directions(to, directions) != SW_OK)
            return ctx_fail(p->ctx, SW_ERR_FORMAT,
                            "MetaImage header: AnatomicalOrientation %s names no "
                            "orientation",
                            p->from);
        snprintf(h->orientation_source, sizeof(h->orientation_source),
                 "AnatomicalOrientation %s", p->from);
    } else {
        return SW_OK;
    }
    for (w = 0; w < 3; w++)
        origin[w] = (w < 2 ? -1.0 : 1.0) * p->offset[w];
    orient_compose(directions, h->desc.spacing, origin, h->desc.world_from_index);
    h->desc.oriented = 1;
    st = orient_check(p->ctx, &h->desc,
                      (p->seen & K_MATRIX) ? "MetaImage header: TransformMatrix"
                                           : "MetaImage header: AnatomicalOrientation");
    if (st == SW_OK)
        orient_take_spacing(&h->desc);
    return st;
}

/* After ElementDataFile: the keys every header needs, and where the
   samples start (pos: the line after ElementDataFile). */
static sw_status finish(meta_parser *p, size_t pos)
{
    header_info *h = &p->h;
    sw_status st;
    if (!(p->seen & K_NDIMS))
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "MetaImage header: no NDims");
    if (!(p->seen & K_DIMSIZE))
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "MetaImage header: no DimSize");
    if (!(p->seen & K_TYPE))
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "MetaImage header: no ElementType");
    if (!(p->seen & K_DATAFILE))
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "MetaImage header: no ElementDataFile (it must be the "
                        "last key; truncated header?)");
    if (!(p->seen & K_SPACING) && (p->seen & K_SIZE))
        memcpy(h->desc.spacing, p->size_spacing, sizeof(p->size_spacing));
    if ((st = set_geometry(p)) != SW_OK)
        return st;
    if (p->to_end && p->compressed)
        return ctx_fail(p->ctx, SW_ERR_UNSUPPORTED,
                        "MetaImage header: HeaderSize -1 is only possible with "
                        "uncompressed data");
    h->desc.endian = p->msb ? SW_BIG_ENDIAN : SW_LITTLE_ENDIAN;
    h->encoding = p->compressed ? SW_ENCODING_GZIP : SW_ENCODING_RAW;
    h->skip_to_end = p->to_end;
    if (p->local) {
        if (!checked_add_u64(pos, p->header_size, &h->data_start))
            return ctx_fail(p->ctx, SW_ERR_LIMIT,
                            "MetaImage header: HeaderSize "
                            "overflows");
    } else {
        h->data_start = p->header_size;
    }
    return SW_OK;
}

sw_status metaimage_parse_header(sw_context *ctx, const char *buf, size_t len, header_info *out)
{
    meta_parser p;
    lex_span line;
    size_t pos = 0;
    sw_status st;

    if (ctx == NULL)
        return SW_ERR_INVALID;
    if ((buf == NULL && len > 0) || out == NULL)
        return ctx_fail(ctx, SW_ERR_INVALID, "metaimage_parse_header: NULL argument");
    memset(&p, 0, sizeof(p));
    header_info_init(&p.h, SW_FORMAT_METAIMAGE);
    p.ctx = ctx;
    p.size_spacing[0] = p.size_spacing[1] = p.size_spacing[2] = 1;

    /* MetaImage headers are edited by hand: a byte-order mark an editor
       put first belongs to no key */
    pos = lex_bom(buf, len);
    while (!(p.seen & K_DATAFILE) && lex_line(buf, len, &pos, &line)) {
        p.line++;
        if (memchr(line.s, '\0', line.len) != NULL)
            return ctx_fail(ctx, SW_ERR_FORMAT,
                            "MetaImage header line %zu: NUL byte (not a text "
                            "header)",
                            p.line);
        st = parse_line(&p, lex_trim(line));
        if (st != SW_OK)
            return st;
    }
    st = finish(&p, pos);
    if (st != SW_OK)
        return st;
    *out = p.h;
    return SW_OK;
}
