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
 *
 * Keys are case-insensitive; the ones read here may appear once; keys not
 * needed (Offset, TransformMatrix, ...) are skipped. With LOCAL, a
 * HeaderSize N > 0 skips N more bytes after the header.
 */
#include "header.h"

#include <math.h>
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
    K_BINARY = 1 << 11
};

#define META_MAX_SKIP ((uint64_t)1 << 62)

typedef struct meta_parser {
    sw_context *ctx;
    size_t line;
    char show[LEX_SHOW];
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

static sw_status parse_type(meta_parser *p, lex_span key, lex_span v, sw_scalar_type *out)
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
            *out = types[i].type;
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

/* Exactly three numbers: sizes (whole, 1..SW_MAX_DIM) or spacings. */
static sw_status parse_triple(meta_parser *p, lex_span key, lex_span v, int whole,
                              header_info *h)
{
    lex_span t, rest = v;
    size_t n = lex_count(v);
    int i = 0;
    if (n != 3)
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "MetaImage header line %zu: %zu entries for NDims 3", p->line, n);
    while (lex_token(&rest, &t)) {
        if (whole) {
            uint64_t d;
            if (!lex_u64(t, UINT64_MAX, &d) || d == 0)
                return fail(p, SW_ERR_FORMAT, key, "expected a whole number >= 1, not", t);
            if (d > SW_MAX_DIM)
                return ctx_fail(p->ctx, SW_ERR_LIMIT,
                                "MetaImage header line %zu: DimSize %llu is "
                                "above the limit of %u voxels per axis",
                                p->line, (unsigned long long)d, SW_MAX_DIM);
            h->desc.dims[i++] = (uint32_t)d;
        } else {
            double s;
            if (!lex_double(t, &s) || s == 0)
                return fail(p, SW_ERR_FORMAT, key, "expected a finite number other than 0, not",
                            t);
            h->desc.spacing[i++] = fabs(s);
        }
    }
    return SW_OK;
}

sw_status metaimage_parse_header(sw_context *ctx, const char *buf, size_t len, header_info *out)
{
    header_info h;
    meta_parser p;
    lex_span line, key, value;
    size_t pos = 0;
    unsigned seen = 0;
    int msb = 0, compressed = 0, to_end = 0, local = 0, flag;
    uint64_t header_size = 0;
    double size_spacing[3] = {1, 1, 1};
    sw_status st = SW_OK;

    if (ctx == NULL)
        return SW_ERR_INVALID;
    if ((buf == NULL && len > 0) || out == NULL)
        return ctx_fail(ctx, SW_ERR_INVALID, "metaimage_parse_header: NULL argument");
    header_info_init(&h, SW_FORMAT_METAIMAGE);
    p.ctx = ctx;
    p.line = 0;

    while (!(seen & K_DATAFILE) && lex_line(buf, len, &pos, &line)) {
        unsigned k = 0;
        p.line++;
        if (memchr(line.s, '\0', line.len) != NULL)
            return ctx_fail(ctx, SW_ERR_FORMAT,
                            "MetaImage header line %zu: NUL byte (not a text "
                            "header)",
                            p.line);
        line = lex_trim(line);
        if (line.len == 0 || line.s[0] == '#')
            continue;
        if (!lex_split(line, "=", &key, &value))
            return fail(&p, SW_ERR_FORMAT, line, "expected 'Key = Value', not", line);
        if (lex_iis(key, "NDims"))
            k = K_NDIMS;
        else if (lex_iis(key, "DimSize"))
            k = K_DIMSIZE;
        else if (lex_iis(key, "ElementSpacing"))
            k = K_SPACING;
        else if (lex_iis(key, "ElementSize"))
            k = K_SIZE;
        else if (lex_iis(key, "ElementType"))
            k = K_TYPE;
        else if (lex_iis(key, "ElementByteOrderMSB") || lex_iis(key, "BinaryDataByteOrderMSB"))
            k = K_MSB;
        else if (lex_iis(key, "HeaderSize"))
            k = K_HEADERSIZE;
        else if (lex_iis(key, "CompressedData"))
            k = K_COMPRESSED;
        else if (lex_iis(key, "ElementDataFile"))
            k = K_DATAFILE;
        else if (lex_iis(key, "ObjectType"))
            k = K_OBJECT;
        else if (lex_iis(key, "ElementNumberOfChannels"))
            k = K_CHANNELS;
        else if (lex_iis(key, "BinaryData"))
            k = K_BINARY;
        else
            continue;
        /* The two byte-order keys often come together and must agree. */
        if ((seen & k) && k != K_MSB)
            return fail(&p, SW_ERR_FORMAT, key, "appears twice:", key);

        switch (k) {
        case K_OBJECT:
            if (!lex_iis(value, "Image"))
                return fail(&p, SW_ERR_UNSUPPORTED, key,
                            "only Image objects are supported, not", value);
            break;
        case K_NDIMS: {
            uint64_t d;
            if (!lex_u64(value, UINT64_MAX, &d) || d == 0)
                return fail(&p, SW_ERR_FORMAT, key, "expected a whole number >= 1, not", value);
            if (d != 3)
                return fail(&p, SW_ERR_UNSUPPORTED, key, "only 3-D volumes are supported, not",
                            value);
            break;
        }
        case K_DIMSIZE:
        case K_SPACING:
        case K_SIZE:
            if (!(seen & K_NDIMS))
                return fail(&p, SW_ERR_FORMAT, key, "comes before NDims:", value);
            if (k == K_SIZE) {
                double save[3];
                memcpy(save, h.desc.spacing, sizeof(save));
                st = parse_triple(&p, key, value, 0, &h);
                memcpy(size_spacing, h.desc.spacing, sizeof(size_spacing));
                memcpy(h.desc.spacing, save, sizeof(save));
            } else {
                st = parse_triple(&p, key, value, k == K_DIMSIZE, &h);
            }
            break;
        case K_TYPE:
            st = parse_type(&p, key, value, &h.desc.type);
            break;
        case K_MSB:
            st = parse_bool(&p, key, value, &flag);
            if (st == SW_OK && (seen & K_MSB) && flag != msb)
                return fail(&p, SW_ERR_FORMAT, key,
                            "disagrees with the byte order given before:", value);
            msb = flag;
            break;
        case K_HEADERSIZE:
            if (lex_is(value, "-1"))
                to_end = 1;
            else if (!lex_u64(value, META_MAX_SKIP, &header_size))
                return fail(&p, SW_ERR_FORMAT, key, "expected a whole number or -1, not",
                            value);
            break;
        case K_COMPRESSED:
            st = parse_bool(&p, key, value, &compressed);
            break;
        case K_CHANNELS:
            if (!lex_is(value, "1"))
                return fail(&p, SW_ERR_UNSUPPORTED, key,
                            "only one channel (scalars) is supported, not", value);
            break;
        case K_BINARY:
            st = parse_bool(&p, key, value, &flag);
            if (st == SW_OK && !flag)
                return fail(&p, SW_ERR_UNSUPPORTED, key, "ASCII data is not supported:", value);
            break;
        case K_DATAFILE:
            if (lex_iis(value, "LOCAL")) {
                local = 1;
            } else if (lex_iis(value, "LIST") || lex_count(value) > 1 ||
                       memchr(value.s, '%', value.len) != NULL) {
                return fail(&p, SW_ERR_UNSUPPORTED, key,
                            "lists and patterns of data files are not "
                            "supported:",
                            value);
            } else {
                st = header_set_data_file(ctx, "MetaImage", value, &h);
            }
            break;
        }
        seen |= k;
        if (st != SW_OK)
            return st;
    }

    if (!(seen & K_NDIMS))
        return ctx_fail(ctx, SW_ERR_FORMAT, "MetaImage header: no NDims");
    if (!(seen & K_DIMSIZE))
        return ctx_fail(ctx, SW_ERR_FORMAT, "MetaImage header: no DimSize");
    if (!(seen & K_TYPE))
        return ctx_fail(ctx, SW_ERR_FORMAT, "MetaImage header: no ElementType");
    if (!(seen & K_DATAFILE))
        return ctx_fail(ctx, SW_ERR_FORMAT,
                        "MetaImage header: no ElementDataFile (it must be the "
                        "last key; truncated header?)");
    if (!(seen & K_SPACING) && (seen & K_SIZE))
        memcpy(h.desc.spacing, size_spacing, sizeof(size_spacing));
    if (to_end && compressed)
        return ctx_fail(ctx, SW_ERR_UNSUPPORTED,
                        "MetaImage header: HeaderSize -1 is only possible with "
                        "uncompressed data");
    h.desc.endian = msb ? SW_BIG_ENDIAN : SW_LITTLE_ENDIAN;
    h.encoding = compressed ? SW_ENCODING_GZIP : SW_ENCODING_RAW;
    h.skip_to_end = to_end;
    if (local) {
        if (!checked_add_u64(pos, header_size, &h.data_start))
            return ctx_fail(ctx, SW_ERR_LIMIT,
                            "MetaImage header: HeaderSize "
                            "overflows");
    } else {
        h.data_start = header_size;
    }
    *out = h;
    return SW_OK;
}
