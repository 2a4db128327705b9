/*
 * nrrd.c - the NRRD header (teem's "nearly raw raster data"), attached
 * (.nrrd: header, a blank line, the data) or detached (.nhdr naming a
 * data file). Only what a 3-D scalar volume needs is read:
 *
 *     NRRD0004                       magic, versions 1..5
 *     # a comment
 *     type: short                    C or <stdint.h> spelling
 *     dimension: 3                   3, or 4 for a series of volumes
 *     sizes: 256 256 128             x fastest (a series': 256 256 128 20)
 *     kinds: domain domain domain    per axis; a series' last is time,
 *                                    list, ...: not space or domain
 *     spacings: 1 1 2.5              or space directions: (1,0,0) ...
 *     space: left-posterior-superior or RAS, LAS, scanner-xyz, 3D-*, ...
 *     space origin: (0,0,0)          the centre of the first voxel
 *     encoding: gzip                 raw or gzip (gz)
 *     endian: little                 required for multi-byte types
 *     byte skip: 0                   -1 = the last bytes (raw only)
 *     line skip: 0
 *     data file: ct.raw.gz           detached; LIST and patterns refused
 *     key:=value                     key/value pairs are ignored
 *     <blank line>                   the attached data follows
 *
 * Field names are case-insensitive; a field we read may appear once; per-
 * axis fields must come after "dimension" and have exactly that many
 * entries. Fields we do not need (space units, ...) are skipped.
 *
 * A 4-D file is a series of volumes along its last axis (the slowest,
 * each volume's samples after the last's): the first three are the
 * volume's. A first axis of components (kinds vector, RGB-color, list,
 * or no direction where the others have one) is a volume of vectors,
 * which is refused, as is a series along any axis but the last.
 *
 * The geometry: with a patient space (RAS, LAS, LPS) and a vector for
 * every axis, the vectors are the index axes' steps and the origin the
 * first voxel's centre, in the space's axes, which the space's signs turn
 * into RAS. Without one the volume has no orientation, and the spacing is
 * the vectors' lengths or the spacings.
 */
#include "header.h"
#include "orient.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

enum {
    F_TYPE = 1 << 0,
    F_DIMENSION = 1 << 1,
    F_SIZES = 1 << 2,
    F_SPACINGS = 1 << 3,
    F_DIRECTIONS = 1 << 4,
    F_ENCODING = 1 << 5,
    F_ENDIAN = 1 << 6,
    F_BYTESKIP = 1 << 7,
    F_LINESKIP = 1 << 8,
    F_DATAFILE = 1 << 9,
    F_SPACE = 1 << 10,
    F_SPACEDIM = 1 << 11,
    F_ORIGIN = 1 << 12,
    F_KINDS = 1 << 13
};

#define NRRD_MAX_AXES 4
#define NRRD_KIND_LEN 32

#define NRRD_MAX_SKIP ((uint64_t)1 << 62)

/* NRRD's spaces. The patient spaces name where their axes point, and
   to_ras is the sign that takes each of their axes to RAS's; the others
   have no patient meaning, and the "-time" ones a fourth axis. */
typedef struct nrrd_space {
    const char *name, *abbrev;
    unsigned dim;
    int patient;
    double to_ras[3];
} nrrd_space;

static const nrrd_space nrrd_spaces[] = {
    {"right-anterior-superior", "RAS", 3, 1, {1, 1, 1}},
    {"left-anterior-superior", "LAS", 3, 1, {-1, 1, 1}},
    {"left-posterior-superior", "LPS", 3, 1, {-1, -1, 1}},
    {"right-anterior-superior-time", "RAST", 4, 0, {0, 0, 0}},
    {"left-anterior-superior-time", "LAST", 4, 0, {0, 0, 0}},
    {"left-posterior-superior-time", "LPST", 4, 0, {0, 0, 0}},
    {"scanner-xyz", NULL, 3, 0, {0, 0, 0}},
    {"scanner-xyz-time", NULL, 4, 0, {0, 0, 0}},
    {"3D-right-handed", NULL, 3, 0, {0, 0, 0}},
    {"3D-left-handed", NULL, 3, 0, {0, 0, 0}},
    {"3D-right-handed-time", NULL, 4, 0, {0, 0, 0}},
    {"3D-left-handed-time", NULL, 4, 0, {0, 0, 0}},
};

/* The parse so far: the description being filled, the fields seen (each
   may appear once) and what later fields depend on; the geometry's parts
   are only put together at the end, since they may come in any order. */
typedef struct nrrd_parser {
    sw_context *ctx;
    size_t line;
    char show[LEX_SHOW];
    header_info h;
    unsigned seen, dim;
    int to_end;
    const nrrd_space *space; /* NULL: no space field                */
    unsigned space_dim;      /* "space dimension", 0 if not given   */
    uint32_t sizes[NRRD_MAX_AXES];
    double directions[NRRD_MAX_AXES][3];      /* [axis][component], in the space */
    unsigned direction_len;                   /* components of each, 0 if none */
    unsigned direction_none;                  /* bit a: axis a's is "none"     */
    char kinds[NRRD_MAX_AXES][NRRD_KIND_LEN]; /* "" when not given    */
    double origin[3];
    unsigned origin_len;
} nrrd_parser;

static const struct {
    const char *name;
    sw_scalar_type type;
} nrrd_types[] = {
    {"signed char", SW_INT8},
    {"int8", SW_INT8},
    {"int8_t", SW_INT8},
    {"uchar", SW_UINT8},
    {"unsigned char", SW_UINT8},
    {"uint8", SW_UINT8},
    {"uint8_t", SW_UINT8},
    {"short", SW_INT16},
    {"short int", SW_INT16},
    {"signed short", SW_INT16},
    {"signed short int", SW_INT16},
    {"int16", SW_INT16},
    {"int16_t", SW_INT16},
    {"ushort", SW_UINT16},
    {"unsigned short", SW_UINT16},
    {"unsigned short int", SW_UINT16},
    {"uint16", SW_UINT16},
    {"uint16_t", SW_UINT16},
    {"int", SW_INT32},
    {"signed int", SW_INT32},
    {"int32", SW_INT32},
    {"int32_t", SW_INT32},
    {"uint", SW_UINT32},
    {"unsigned int", SW_UINT32},
    {"uint32", SW_UINT32},
    {"uint32_t", SW_UINT32},
    {"float", SW_FLOAT32},
    {"double", SW_FLOAT64},
};

static const char *const nrrd_unsupported_types[] = {
    "longlong", "long long", "long long int", "signed long long",   "signed long long int",
    "int64",    "int64_t",   "ulonglong",     "unsigned long long", "unsigned long long int",
    "uint64",   "uint64_t",  "block"};

static sw_status fail(nrrd_parser *p, sw_status st, const char *field, const char *why,
                      lex_span what)
{
    return ctx_fail(p->ctx, st, "NRRD header line %zu: %s: %s '%s'", p->line, field, why,
                    lex_show(what, p->show));
}

static sw_status parse_type(nrrd_parser *p, lex_span v)
{
    size_t i;
    for (i = 0; i < sizeof(nrrd_types) / sizeof(nrrd_types[0]); i++) {
        if (lex_iis(v, nrrd_types[i].name)) {
            p->h.desc.type = nrrd_types[i].type;
            return SW_OK;
        }
    }
    for (i = 0; i < sizeof(nrrd_unsupported_types) / sizeof(char *); i++)
        if (lex_iis(v, nrrd_unsupported_types[i]))
            return fail(p, SW_ERR_UNSUPPORTED, "type", "not supported:", v);
    return fail(p, SW_ERR_FORMAT, "type", "unknown type", v);
}

static sw_status parse_dimension(nrrd_parser *p, lex_span v)
{
    uint64_t d;
    if (!lex_u64(v, UINT64_MAX, &d) || d == 0)
        return fail(p, SW_ERR_FORMAT, "dimension", "expected a whole number >= 1, not", v);
    if (d != 3 && d != 4)
        return fail(p, SW_ERR_UNSUPPORTED, "dimension",
                    "only 3-D scalar volumes and 4-D series of them are supported, not", v);
    p->dim = (unsigned)d;
    return SW_OK;
}

/* A per-axis list: after "dimension", exactly dim tokens. */
static sw_status check_count(nrrd_parser *p, const char *field, lex_span v)
{
    size_t n;
    if (!(p->seen & F_DIMENSION))
        return fail(p, SW_ERR_FORMAT, field, "comes before 'dimension' in", v);
    n = lex_count(v);
    if (n != p->dim)
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "NRRD header line %zu: %s: %zu entries for dimension %u", p->line,
                        field, n, p->dim);
    return SW_OK;
}

static sw_status parse_sizes(nrrd_parser *p, lex_span v)
{
    lex_span t;
    uint64_t n;
    int i = 0;
    sw_status st = check_count(p, "sizes", v);
    if (st != SW_OK)
        return st;
    while (lex_token(&v, &t)) {
        if (!lex_u64(t, UINT64_MAX, &n))
            return fail(p, SW_ERR_FORMAT, "sizes", "not a whole number:", t);
        if (n == 0)
            return fail(p, SW_ERR_FORMAT, "sizes", "a size must be >= 1, not", t);
        if (n > SW_MAX_DIM)
            return ctx_fail(p->ctx, SW_ERR_LIMIT,
                            "NRRD header line %zu: sizes: %llu is above the "
                            "limit of %u voxels per axis",
                            p->line, (unsigned long long)n, SW_MAX_DIM);
        p->sizes[i++] = (uint32_t)n;
    }
    return SW_OK;
}

/* A spacing of an axis: finite and not 0; its sign (axis direction) does
   not matter for a size. */
static sw_status set_spacing(nrrd_parser *p, const char *field, double s, lex_span t,
                             double *out)
{
    if (!isfinite(s) || s == 0)
        return fail(p, SW_ERR_FORMAT, field, "spacing must be finite and not 0:", t);
    *out = fabs(s);
    return SW_OK;
}

static sw_status parse_spacings(nrrd_parser *p, lex_span v)
{
    lex_span t;
    double s, ignored;
    int i = 0;
    sw_status st = check_count(p, "spacings", v);
    if (st != SW_OK)
        return st;
    while (lex_token(&v, &t)) {
        /* nan: this axis has no spacing; keep 1. */
        if (lex_iis(t, "nan")) {
            i++;
            continue;
        }
        if (!lex_double(t, &s))
            return fail(p, SW_ERR_FORMAT, "spacings", "not a number:", t);
        /* a series' step is not a voxel's size */
        st = set_spacing(p, "spacings", s, t, i < 3 ? &p->h.desc.spacing[i] : &ignored);
        i++;
        if (st != SW_OK)
            return st;
    }
    return SW_OK;
}

/* "(a,b,c)" at v.s[*at]: up to 3 numbers into out, their count into
 *ncomp; *at moves past the ')'. */
static sw_status parse_vector(nrrd_parser *p, const char *field, lex_span v, size_t *at,
                              double out[3], unsigned *ncomp)
{
    size_t i = *at, close = i + 1, c;
    unsigned n = 0;
    double x;
    if (i >= v.len || v.s[i] != '(')
        return fail(p, SW_ERR_FORMAT, field, "expected '(' at", (lex_span){v.s + i, v.len - i});
    while (close < v.len && v.s[close] != ')')
        close++;
    if (close == v.len)
        return fail(p, SW_ERR_FORMAT, field, "no ')' after", (lex_span){v.s + i, v.len - i});
    c = i + 1;
    while (c <= close) {
        size_t e = c;
        lex_span comp;
        while (e < close && v.s[e] != ',')
            e++;
        comp = lex_trim((lex_span){v.s + c, e - c});
        if (n == 3)
            return fail(p, SW_ERR_UNSUPPORTED, field, "more than 3 components in",
                        (lex_span){v.s + i, close + 1 - i});
        if (!lex_double(comp, &x))
            return fail(p, SW_ERR_FORMAT, field, "not a number:", comp);
        out[n++] = x;
        c = e + 1;
    }
    *ncomp = n;
    *at = close + 1;
    return SW_OK;
}

/* "(a,b,c) (d,e,f) none": one vector or "none" per axis; its length is
   the axis's spacing, and with a patient space it is the axis's step in
   the world (finish). Vectors may hold spaces, so this is not split into
   tokens first. */
static sw_status parse_directions(nrrd_parser *p, lex_span v)
{
    size_t i = 0;
    unsigned axis = 0, dim = p->dim, ncomp, k;
    sw_status st;

    if (!(p->seen & F_DIMENSION))
        return fail(p, SW_ERR_FORMAT, "space directions", "comes before 'dimension' in", v);
    while (1) {
        size_t start;
        double vec[3] = {0, 0, 0}, sum = 0;
        while (i < v.len && (v.s[i] == ' ' || v.s[i] == '\t'))
            i++;
        if (i == v.len)
            break;
        if (axis == dim)
            return fail(p, SW_ERR_FORMAT, "space directions",
                        "more vectors than the dimension at",
                        lex_trim((lex_span){v.s + i, v.len - i}));
        if (v.len - i >= 4 && lex_iis((lex_span){v.s + i, 4}, "none")) {
            i += 4;
            p->direction_none |= 1u << axis;
            axis++;
            continue;
        }
        start = i;
        st = parse_vector(p, "space directions", v, &i, vec, &ncomp);
        if (st != SW_OK)
            return st;
        if (p->direction_len == 0)
            p->direction_len = ncomp;
        else if (ncomp != p->direction_len)
            return fail(p, SW_ERR_FORMAT, "space directions", "vectors of different lengths at",
                        (lex_span){v.s + start, i - start});
        for (k = 0; k < ncomp; k++) {
            sum += vec[k] * vec[k];
            p->directions[axis][k] = vec[k];
        }
        st = set_spacing(p, "space directions", sqrt(sum), (lex_span){v.s + start, i - start},
                         axis < 3 ? &p->h.desc.spacing[axis] : &sum);
        if (st != SW_OK)
            return st;
        axis++;
    }
    if (axis != dim)
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "NRRD header line %zu: space directions: %u entries "
                        "for dimension %u",
                        p->line, axis, dim);
    return SW_OK;
}

static sw_status parse_space(nrrd_parser *p, lex_span v)
{
    size_t i;
    for (i = 0; i < sizeof(nrrd_spaces) / sizeof(nrrd_spaces[0]); i++)
        if (lex_iis(v, nrrd_spaces[i].name) ||
            (nrrd_spaces[i].abbrev != NULL && lex_iis(v, nrrd_spaces[i].abbrev))) {
            p->space = &nrrd_spaces[i];
            return SW_OK;
        }
    return fail(p, SW_ERR_FORMAT, "space", "not one of NRRD's spaces:", v);
}

static sw_status parse_space_dimension(nrrd_parser *p, lex_span v)
{
    uint64_t d;
    if (!lex_u64(v, 64, &d) || d == 0)
        return fail(p, SW_ERR_FORMAT, "space dimension", "expected a whole number >= 1, not",
                    v);
    p->space_dim = (unsigned)d;
    return SW_OK;
}

/* "(x,y,z)", in the space's own axes. */
static sw_status parse_space_origin(nrrd_parser *p, lex_span v)
{
    size_t i = 0;
    sw_status st = parse_vector(p, "space origin", v, &i, p->origin, &p->origin_len);
    if (st != SW_OK)
        return st;
    if (i != v.len)
        return fail(p, SW_ERR_FORMAT, "space origin", "more than one vector in", v);
    return SW_OK;
}

/* The index-to-world matrix, when the space is a patient's and every axis
   has a direction: each vector's components, and the origin's, turned
   from the space's axes into RAS by the signs of its axes. Spaces with
   no patient meaning (scanner-xyz, 3D-right-handed, ...) place the axes
   only up to a rotation, so the volume stays unoriented, with the
   spacing the vectors' lengths give. */
static sw_status set_geometry(nrrd_parser *p)
{
    header_info *h = &p->h;
    const unsigned space_dim = p->space != NULL ? p->space->dim : p->space_dim;
    unsigned r, c;
    sw_status st;
    if (p->space != NULL && p->space_dim != 0 && p->space_dim != p->space->dim)
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "NRRD header: space dimension %u, but space %s is %u-D", p->space_dim,
                        p->space->name, p->space->dim);
    if (space_dim != 0 && p->direction_len != 0 && p->direction_len != space_dim)
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "NRRD header: space directions has vectors of %u components in a "
                        "%u-D space",
                        p->direction_len, space_dim);
    if (space_dim != 0 && p->origin_len != 0 && p->origin_len != space_dim)
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "NRRD header: space origin has %u components in a %u-D space",
                        p->origin_len, space_dim);
    if ((p->seen & F_ORIGIN) && space_dim == 0)
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "NRRD header: space origin without a space or space dimension");
    if (p->space == NULL || !p->space->patient || !(p->seen & F_DIRECTIONS) ||
        (p->direction_none & 7u) != 0)
        return SW_OK;
    for (r = 0; r < 3; r++) {
        for (c = 0; c < 3; c++)
            h->desc.world_from_index[r][c] = p->space->to_ras[r] * p->directions[c][r];
        h->desc.world_from_index[r][3] = p->space->to_ras[r] * p->origin[r];
    }
    h->desc.oriented = 1;
    snprintf(h->orientation_source, sizeof(h->orientation_source), "space directions (%s)",
             p->space->name);
    st = orient_check(p->ctx, &h->desc, "NRRD header: space directions");
    if (st == SW_OK)
        orient_take_spacing(&h->desc);
    return st;
}

/* "kinds: domain domain domain time": one word an axis, kept for
   check_series. */
static sw_status parse_kinds(nrrd_parser *p, lex_span v)
{
    lex_span t;
    unsigned i = 0;
    sw_status st = check_count(p, "kinds", v);
    if (st != SW_OK)
        return st;
    while (lex_token(&v, &t)) {
        if (t.len >= NRRD_KIND_LEN)
            return fail(p, SW_ERR_FORMAT, "kinds", "not one of NRRD's kinds:", t);
        memcpy(p->kinds[i], t.s, t.len);
        p->kinds[i][t.len] = '\0';
        i++;
    }
    return SW_OK;
}

/* An axis of the volume itself: kind domain or space, or none said
   ("???", "none", or no kinds field). */
static int kind_is_spatial(const char *kind)
{
    return kind[0] == '\0' || strcasecmp(kind, "domain") == 0 ||
           strcasecmp(kind, "space") == 0 || strcmp(kind, "???") == 0 ||
           strcasecmp(kind, "none") == 0;
}

/* The volume's dims, and for a 4-D file the series along its last axis:
   the first three axes must be the volume's, and the first no axis of
   components (a vector a voxel). */
static sw_status check_series(nrrd_parser *p)
{
    header_info *h = &p->h;
    unsigned a;
    memcpy(h->desc.dims, p->sizes, sizeof(h->desc.dims));
    if (p->dim == 3)
        return SW_OK;
    for (a = 0; a < 3; a++) {
        if (kind_is_spatial(p->kinds[a]))
            continue;
        if (a == 0 && strcasecmp(p->kinds[a], "time") != 0)
            return ctx_fail(p->ctx, SW_ERR_UNSUPPORTED,
                            "NRRD header: axis 0 is kind %s, %u components a voxel; only "
                            "scalar voxels are supported (take one with 'unu slice -a 0 -p "
                            "0', or make them a series with 'unu permute -p 1 2 3 0')",
                            p->kinds[a], (unsigned)p->sizes[0]);
        return ctx_fail(p->ctx, SW_ERR_UNSUPPORTED,
                        "NRRD header: axis %u is kind %s; a series must run along the last "
                        "axis (axis 3), so move it there ('unu permute')",
                        a, p->kinds[a]);
    }
    if (p->kinds[3][0] != '\0' &&
        (strcasecmp(p->kinds[3], "domain") == 0 || strcasecmp(p->kinds[3], "space") == 0) &&
        (p->direction_none & 8u) == 0)
        return ctx_fail(p->ctx, SW_ERR_UNSUPPORTED,
                        "NRRD header: axis 3 is kind %s, a fourth axis of space; only "
                        "3-D volumes and series of them along a non-spatial last axis "
                        "(time, list, ...) are supported",
                        p->kinds[3]);
    if ((p->direction_none & 1u) && !(p->direction_none & 8u))
        return ctx_fail(p->ctx, SW_ERR_UNSUPPORTED,
                        "NRRD header: axis 0 has no space direction and axis 3 has one: "
                        "axis 0 holds %u components a voxel; only scalar voxels are "
                        "supported (take one component with 'unu slice -a 0 -p 0')",
                        (unsigned)p->sizes[0]);
    h->volumes = p->sizes[3];
    if (p->kinds[3][0] != '\0')
        snprintf(h->series_axis, sizeof(h->series_axis), "axis 3, kind %s", p->kinds[3]);
    else
        snprintf(h->series_axis, sizeof(h->series_axis), "axis 3");
    return SW_OK;
}

static sw_status parse_encoding(nrrd_parser *p, lex_span v)
{
    static const char *const other[] = {"ascii", "text", "txt", "hex", "bzip2", "bz2", "zrl"};
    size_t i;
    if (lex_iis(v, "raw")) {
        p->h.encoding = SW_ENCODING_RAW;
        return SW_OK;
    }
    if (lex_iis(v, "gzip") || lex_iis(v, "gz")) {
        p->h.encoding = SW_ENCODING_GZIP;
        return SW_OK;
    }
    for (i = 0; i < sizeof(other) / sizeof(other[0]); i++)
        if (lex_iis(v, other[i]))
            return fail(p, SW_ERR_UNSUPPORTED, "encoding",
                        "not supported (only raw and gzip):", v);
    return fail(p, SW_ERR_FORMAT, "encoding", "unknown encoding", v);
}

static sw_status parse_endian(nrrd_parser *p, lex_span v)
{
    if (lex_iis(v, "little"))
        p->h.desc.endian = SW_LITTLE_ENDIAN;
    else if (lex_iis(v, "big"))
        p->h.desc.endian = SW_BIG_ENDIAN;
    else
        return fail(p, SW_ERR_FORMAT, "endian", "expected little or big, not", v);
    return SW_OK;
}

/* "-1" or a count. */
static sw_status parse_skip(nrrd_parser *p, const char *field, lex_span v, int allow_minus_one,
                            uint64_t *out, int *to_end)
{
    if (allow_minus_one && lex_is(v, "-1")) {
        *to_end = 1;
        return SW_OK;
    }
    if (!lex_u64(v, NRRD_MAX_SKIP, out))
        return fail(p, SW_ERR_FORMAT, field,
                    allow_minus_one ? "expected a whole number or -1, not"
                                    : "expected a whole number, not",
                    v);
    return SW_OK;
}

static sw_status parse_byte_skip(nrrd_parser *p, lex_span v)
{
    return parse_skip(p, "byte skip", v, 1, &p->h.byte_skip, &p->to_end);
}

static sw_status parse_line_skip(nrrd_parser *p, lex_span v)
{
    return parse_skip(p, "line skip", v, 0, &p->h.line_skip, &p->to_end);
}

static sw_status parse_data_file(nrrd_parser *p, lex_span v)
{
    lex_span rest = v, t;
    if (lex_is(v, "LIST") || (lex_token(&rest, &t) && lex_is(t, "LIST")))
        return fail(p, SW_ERR_UNSUPPORTED, "data file",
                    "a list of data files is not supported:", v);
    rest = v;
    lex_token(&rest, &t);
    if (lex_count(rest) > 0)
        return fail(p, SW_ERR_UNSUPPORTED, "data file",
                    "a pattern of data files is not supported:", v);
    return header_set_data_file(p->ctx, "NRRD", v, &p->h);
}

/* The fields read, each with its handler; any other field is skipped. */
static const struct nrrd_field {
    const char *name, *alias; /* alias: the spelling without a space */
    unsigned bit;
    sw_status (*parse)(nrrd_parser *p, lex_span value);
} nrrd_fields[] = {
    {"type", NULL, F_TYPE, parse_type},
    {"dimension", NULL, F_DIMENSION, parse_dimension},
    {"sizes", NULL, F_SIZES, parse_sizes},
    {"spacings", NULL, F_SPACINGS, parse_spacings},
    {"space directions", NULL, F_DIRECTIONS, parse_directions},
    {"space", NULL, F_SPACE, parse_space},
    {"space dimension", NULL, F_SPACEDIM, parse_space_dimension},
    {"space origin", NULL, F_ORIGIN, parse_space_origin},
    {"kinds", NULL, F_KINDS, parse_kinds},
    {"encoding", NULL, F_ENCODING, parse_encoding},
    {"endian", NULL, F_ENDIAN, parse_endian},
    {"byte skip", "byteskip", F_BYTESKIP, parse_byte_skip},
    {"line skip", "lineskip", F_LINESKIP, parse_line_skip},
    {"data file", "datafile", F_DATAFILE, parse_data_file},
};

static const struct nrrd_field *find_field(lex_span key)
{
    size_t i;
    for (i = 0; i < sizeof(nrrd_fields) / sizeof(nrrd_fields[0]); i++)
        if (lex_iis(key, nrrd_fields[i].name) ||
            (nrrd_fields[i].alias != NULL && lex_iis(key, nrrd_fields[i].alias)))
            return &nrrd_fields[i];
    return NULL;
}

/* "NRRD0001" to "NRRD0005" on the first line; *pos moves past it. */
static sw_status parse_magic(nrrd_parser *p, const char *buf, size_t len, size_t *pos)
{
    lex_span line;
    if (lex_bom(buf, len) != 0)
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "NRRD header: a UTF-8 byte-order mark before the magic; the format "
                        "has the file start with NRRD000N (save the header without the mark)");
    if (len < 8 || memcmp(buf, "NRRD000", 7) != 0)
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "not a NRRD header (it does not start with NRRD000N)");
    lex_line(buf, len, pos, &line);
    if (line.len != 8 || buf[7] < '1' || buf[7] > '5')
        return fail(p, SW_ERR_UNSUPPORTED, "magic", "only NRRD0001 to NRRD0005 are known, not",
                    line);
    return SW_OK;
}

/* One trimmed, non-empty line of the header: a comment, a key/value pair
   or a field. */
static sw_status parse_line(nrrd_parser *p, lex_span line)
{
    const struct nrrd_field *f;
    const char *colon;
    lex_span key, value;

    if (line.s[0] == '#')
        return SW_OK;
    colon = memchr(line.s, ':', line.len);
    if (colon == NULL)
        return fail(p, SW_ERR_FORMAT, "line", "expected 'field: value', not", line);
    if (colon + 1 < line.s + line.len && colon[1] == '=')
        return SW_OK; /* key:=value */
    if (!lex_split(line, ":", &key, &value))
        return fail(p, SW_ERR_FORMAT, "line", "expected 'field: value', not", line);
    f = find_field(key);
    if (f == NULL)
        return SW_OK; /* a field a scalar volume does not need */
    if (p->seen & f->bit)
        return fail(p, SW_ERR_FORMAT, "field", "appears twice:", key);
    p->seen |= f->bit;
    return f->parse(p, value);
}

/* After the last line: the fields every header needs, and where the
   samples start (pos: the byte after the blank line, if ended). */
static sw_status finish(nrrd_parser *p, int ended, size_t pos)
{
    header_info *h = &p->h;
    sw_status st;
    if (!(p->seen & F_TYPE))
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "NRRD header: no 'type' field");
    if (!(p->seen & F_DIMENSION))
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "NRRD header: no 'dimension' field");
    if (!(p->seen & F_SIZES))
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "NRRD header: no 'sizes' field");
    if (!(p->seen & F_ENCODING))
        return ctx_fail(p->ctx, SW_ERR_FORMAT, "NRRD header: no 'encoding' field");
    if (!(p->seen & F_ENDIAN) && sw_scalar_size(h->desc.type) > 1)
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "NRRD header: no 'endian' field, which type %s needs",
                        sw_scalar_name(h->desc.type));
    if (p->to_end && h->encoding != SW_ENCODING_RAW)
        return ctx_fail(p->ctx, SW_ERR_UNSUPPORTED,
                        "NRRD header: byte skip -1 is only possible with raw "
                        "encoding");
    h->skip_to_end = p->to_end;
    if ((st = check_series(p)) != SW_OK)
        return st;
    if ((st = set_geometry(p)) != SW_OK)
        return st;
    if (p->seen & F_DATAFILE) {
        h->data_start = 0;
    } else if (!ended) {
        return ctx_fail(p->ctx, SW_ERR_FORMAT,
                        "NRRD header: no blank line ends the header and no "
                        "data file is named (truncated header?)");
    } else {
        h->data_start = pos;
    }
    return SW_OK;
}

sw_status nrrd_parse_header(sw_context *ctx, const char *buf, size_t len, header_info *out)
{
    nrrd_parser p;
    lex_span line;
    size_t pos = 0;
    int ended = 0;
    sw_status st;

    if (ctx == NULL)
        return SW_ERR_INVALID;
    if ((buf == NULL && len > 0) || out == NULL)
        return ctx_fail(ctx, SW_ERR_INVALID, "nrrd_parse_header: NULL argument");
    header_info_init(&p.h, SW_FORMAT_NRRD);
    p.ctx = ctx;
    p.line = 1;
    p.seen = 0;
    p.dim = 0;
    p.to_end = 0;
    p.space = NULL;
    p.space_dim = 0;
    memset(p.sizes, 0, sizeof(p.sizes));
    memset(p.kinds, 0, sizeof(p.kinds));
    memset(p.directions, 0, sizeof(p.directions));
    p.direction_len = 0;
    p.direction_none = 0;
    memset(p.origin, 0, sizeof(p.origin));
    p.origin_len = 0;

    st = parse_magic(&p, buf, len, &pos);
    if (st != SW_OK)
        return st;
    /* Only the header part must be text: an attached file's data follows. */
    while (lex_line(buf, len, &pos, &line)) {
        p.line++;
        if (memchr(line.s, '\0', line.len) != NULL)
            return ctx_fail(ctx, SW_ERR_FORMAT,
                            "NRRD header line %zu: NUL byte (not a text header)", p.line);
        line = lex_trim(line);
        if (line.len == 0) {
            ended = 1;
            break;
        }
        st = parse_line(&p, line);
        if (st != SW_OK)
            return st;
    }
    st = finish(&p, ended, pos);
    if (st != SW_OK)
        return st;
    *out = p.h;
    return SW_OK;
}
