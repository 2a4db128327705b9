/*
 * shearwarp_options.c - the option table: every option of shearwarp once,
 * with its name, its value's name, its help and the setter that checks
 * and stores its value. parse_args, --help, the man page's OPTIONS and
 * the README's usage block are all made from it (shearwarp_usage.c,
 * shearwarp_docs.c), so that none of them can drift from the others.
 *
 * A setter returns -1 to go on, or an exit status; each message names the
 * option and the value it refused. The checks that involve several options
 * are made once all are read (parse_args).
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "shearwarp_cli.h"

/* The field of o that spec->field names, as a type *. */
#define FIELD(type, o, spec) ((type *)(void *)((char *)(o) + (spec)->field))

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

/* ---- setters shared by several options -------------------------------- */

static int set_flag(options *o, const option_spec *spec, const char *as, const char *v)
{
    (void)as;
    (void)v;
    *FIELD(int, o, spec) = 1;
    return -1;
}

static int set_path(options *o, const option_spec *spec, const char *as, const char *v)
{
    (void)as;
    *FIELD(const char *, o, spec) = v;
    return -1;
}

/* An output's name: never empty. */
static int set_output_path(options *o, const option_spec *spec, const char *as, const char *v)
{
    if (*v == '\0')
        return usage_error("%s: empty file name", as);
    *FIELD(const char *, o, spec) = v;
    return -1;
}

static int set_angle(options *o, const option_spec *spec, const char *as, const char *v)
{
    double d;
    if (!cli_parse_double(v, &d) || fabs(d) > 1e6)
        return usage_error("%s '%s': expected an angle in degrees", as, v);
    *FIELD(double, o, spec) = d;
    o->angle_given = 1;
    return -1;
}

/* --frames and --turntable: the count, and which of the two gave it. */
static int set_frame_count(options *o, const option_spec *spec, const char *as, const char *v)
{
    uint64_t u;
    if (!parse_u64(v, MAX_FRAMES, &u) || u == 0)
        return usage_error("%s '%s': expected a whole number "
                           "1..%d",
                           as, v, MAX_FRAMES);
    o->frames = (unsigned)u;
    *FIELD(int, o, spec) = 1;
    return -1;
}

/* A whole number 1..most (--supersample, --slice-samples). */
static int parse_whole(const char *v, unsigned most, double *d)
{
    return cli_parse_double(v, d) && *d == floor(*d) && *d >= 1 && *d <= most;
}

static int print_help(options *o, const option_spec *spec, const char *as, const char *v)
{
    (void)o;
    (void)spec;
    (void)as;
    (void)v;
    options_print_help(stdout);
    return fflush(stdout) == 0 ? 0 : EXIT_IOERR;
}

static int print_version(options *o, const option_spec *spec, const char *as, const char *v)
{
    (void)o;
    (void)spec;
    (void)as;
    (void)v;
    printf("shearwarp %s\n", sw_version());
    return fflush(stdout) == 0 ? 0 : EXIT_IOERR;
}

/* ---- input ------------------------------------------------------------ */

static int set_dims(options *o, const option_spec *spec, const char *as, const char *v)
{
    (void)spec;
    (void)as;
    if (!parse_size_list(v, 3, UINT32_MAX, o->desc.dims))
        return usage_error("--dims '%s': expected WxHxD, three whole "
                           "numbers >= 1 such as 128x128x84",
                           v);
    return -1;
}

static int set_type(options *o, const option_spec *spec, const char *as, const char *v)
{
    (void)spec;
    (void)as;
    if (sw_scalar_parse(v, &o->desc.type) != SW_OK)
        return usage_error("--type '%s': expected uint8, int8, uint16, "
                           "int16, uint32, int32, float32 or float64",
                           v);
    return -1;
}

static int set_endian(options *o, const option_spec *spec, const char *as, const char *v)
{
    static const char *const names[] = {"little", "big"};
    static const sw_endian orders[] = {SW_LITTLE_ENDIAN, SW_BIG_ENDIAN};
    const int k = KEYWORD(v, names);
    (void)spec;
    (void)as;
    if (k < 0)
        return usage_error("--endian '%s': expected little or big", v);
    o->desc.endian = orders[k];
    return -1;
}

static int set_header_bytes(options *o, const option_spec *spec, const char *as, const char *v)
{
    (void)spec;
    (void)as;
    if (!parse_u64(v, UINT64_MAX, &o->desc.offset))
        return usage_error("--header-bytes '%s': expected a whole number "
                           ">= 0",
                           v);
    return -1;
}

static int set_spacing(options *o, const option_spec *spec, const char *as, const char *v)
{
    double d[3];
    (void)spec;
    (void)as;
    if (!parse_list(v, ',', 3, d) || !(d[0] > 0 && d[1] > 0 && d[2] > 0))
        return usage_error("--spacing '%s': expected SX,SY,SZ, three "
                           "numbers > 0",
                           v);
    memcpy(o->desc.spacing, d, sizeof(o->desc.spacing));
    return -1;
}

/* A size: a whole number of bytes, or with K, M, G or T (powers of
   1024); 1 on success. */
static int parse_size(const char *s, uint64_t *out)
{
    char *end;
    unsigned long long v;
    uint64_t unit = 1;
    if (*s < '0' || *s > '9')
        return 0;
    errno = 0;
    v = strtoull(s, &end, 10);
    if (errno != 0)
        return 0;
    if (strcmp(end, "K") == 0)
        unit = 1ull << 10;
    else if (strcmp(end, "M") == 0)
        unit = 1ull << 20;
    else if (strcmp(end, "G") == 0)
        unit = 1ull << 30;
    else if (strcmp(end, "T") == 0)
        unit = 1ull << 40;
    else if (*end != '\0')
        return 0;
    if (v == 0 || v > UINT64_MAX / unit)
        return 0;
    *out = (uint64_t)v * unit;
    return 1;
}

static int set_max_memory(options *o, const option_spec *spec, const char *as, const char *v)
{
    (void)spec;
    (void)as;
    o->max_memory_given = 1;
    if (strcmp(v, "none") == 0) {
        o->desc.max_memory = 0;
        return -1;
    }
    if (!parse_size(v, &o->desc.max_memory))
        return usage_error("--max-memory '%s': expected none or a size such as 1500M or 8G "
                           "(K, M, G, T: powers of 1024)",
                           v);
    return -1;
}

static int set_max_voxels(options *o, const option_spec *spec, const char *as, const char *v)
{
    uint64_t u;
    (void)spec;
    (void)as;
    if (!parse_u64(v, UINT64_MAX, &u) || u == 0)
        return usage_error("--max-voxels '%s': expected a whole number "
                           ">= 1",
                           v);
    o->desc.max_voxels = u;
    return -1;
}

/* "none" or three letters naming the world axes once each (the library
   checks the same; refusing here names the option) */
static int set_orientation(options *o, const option_spec *spec, const char *as, const char *v)
{
    double directions[3][3];
    (void)spec;
    (void)as;
    if (strcmp(v, "none") != 0 && sw_orientation_directions(v, directions) != SW_OK)
        return usage_error("--orientation '%s': expected none or three letters, one of R or "
                           "L, one of A or P and one of S or I, such as RAS or LPS",
                           v);
    o->orientation = v;
    return -1;
}

static int set_nan_value(options *o, const option_spec *spec, const char *as, const char *v)
{
    (void)spec;
    (void)as;
    if (!cli_parse_double(v, &o->nan_value) || !isfinite(o->nan_value))
        return usage_error("--nan-value '%s': expected a finite number (data units)", v);
    o->nan_value_given = 1;
    return -1;
}

/* --volume and --volume-step: a whole number, the volume 0..MAX_VOLUME,
   the step 1..MAX_VOLUME (the file's count is checked when it is read). */
static int set_volume_number(options *o, const option_spec *spec, const char *as, const char *v)
{
    const int step = strcmp(spec->name, "--volume-step") == 0;
    uint64_t u;
    if (!parse_u64(v, MAX_VOLUME, &u) || (step && u == 0))
        return usage_error("%s '%s': expected a whole number %d..%lu", as, v, step ? 1 : 0,
                           (unsigned long)MAX_VOLUME);
    if (step)
        o->volume_step = (uint32_t)u;
    else
        o->volume = (uint32_t)u;
    *FIELD(int, o, spec) = 1;
    return -1;
}

/* ---- classification --------------------------------------------------- */

static int set_window(options *o, const option_spec *spec, const char *as, const char *v)
{
    (void)spec;
    (void)as;
    if (!cli_parse_double(v, &o->window) || !(o->window > 0))
        return usage_error("--window '%s': expected a width > 0 in data "
                           "units",
                           v);
    o->window_given = 1;
    return -1;
}

static int set_level(options *o, const option_spec *spec, const char *as, const char *v)
{
    (void)spec;
    (void)as;
    if (!cli_parse_double(v, &o->level))
        return usage_error("--level '%s': expected a number (the "
                           "window's centre, data units)",
                           v);
    o->level_given = 1;
    return -1;
}

static int set_min_opacity(options *o, const option_spec *spec, const char *as, const char *v)
{
    double d;
    (void)spec;
    (void)as;
    if (!cli_parse_double(v, &d) || d < 0 || d >= 1)
        return usage_error("--min-opacity '%s': expected a number in "
                           "[0,1)",
                           v);
    o->renderer.min_opacity = d;
    return -1;
}

static int set_max_opacity(options *o, const option_spec *spec, const char *as, const char *v)
{
    double d;
    (void)spec;
    (void)as;
    if (!cli_parse_double(v, &d) || d <= 0 || d > 1)
        return usage_error("--max-opacity '%s': expected a number in "
                           "(0,1]",
                           v);
    o->renderer.max_opacity = d;
    return -1;
}

static int set_composite(options *o, const option_spec *spec, const char *as, const char *v)
{
    static const char *const names[] = {"ruler", "float", "color-ruler", "preintegrated",
                                        "auto"};
    static const sw_composite modes[] = {SW_COMPOSITE_RULER, SW_COMPOSITE_FLOAT,
                                         SW_COMPOSITE_COLOR_RULER, SW_COMPOSITE_PREINTEGRATED,
                                         SW_COMPOSITE_AUTO};
    const int k = KEYWORD(v, names);
    (void)spec;
    (void)as;
    if (k < 0)
        return usage_error("--composite '%s': expected ruler, float, "
                           "color-ruler, preintegrated or auto",
                           v);
    o->renderer.composite = o->render.composite = modes[k];
    return -1;
}

static int set_projection(options *o, const option_spec *spec, const char *as, const char *v)
{
    static const char *const names[] = {"composite", "mip",  "minip", "mean",
                                        "average",   "xray", "iso"};
    static const sw_projection modes[] = {
        SW_PROJECTION_COMPOSITE, SW_PROJECTION_MIP,  SW_PROJECTION_MINIP, SW_PROJECTION_MEAN,
        SW_PROJECTION_MEAN,      SW_PROJECTION_XRAY, SW_PROJECTION_ISO};
    const char *colon = strchr(v, ':');
    char name[16];
    int k = -1;
    (void)spec;
    (void)as;
    if ((colon == NULL ? strlen(v) : (size_t)(colon - v)) < sizeof(name)) {
        snprintf(name, sizeof(name), "%.*s", colon == NULL ? (int)strlen(v) : (int)(colon - v),
                 v);
        k = KEYWORD(name, names);
    }
    if (k < 0 ||
        (colon != NULL && modes[k] != SW_PROJECTION_XRAY && modes[k] != SW_PROJECTION_ISO) ||
        (colon == NULL && modes[k] == SW_PROJECTION_ISO))
        return usage_error("--projection '%s': expected composite, mip, minip, mean (or "
                           "average), xray[:MU] or iso:VALUE",
                           v);
    if (modes[k] == SW_PROJECTION_XRAY && colon != NULL &&
        (!cli_parse_double(colon + 1, &o->render.xray_mu) || !(o->render.xray_mu > 0) ||
         !isfinite(o->render.xray_mu)))
        return usage_error("--projection '%s': expected an attenuation MU > 0 per unit of "
                           "spacing after xray:",
                           v);
    if (modes[k] == SW_PROJECTION_ISO &&
        (!cli_parse_double(colon + 1, &o->render.iso_value) || !isfinite(o->render.iso_value)))
        return usage_error("--projection '%s': expected a value (data units) after iso:", v);
    o->render.projection = modes[k];
    /* the projections read values, which the renderer keeps only when
       asked */
    o->renderer.values = modes[k] != SW_PROJECTION_COMPOSITE;
    return -1;
}

static int set_quality(options *o, const option_spec *spec, const char *as, const char *v)
{
    /* supersample and slice samples of each level */
    static const char *const names[] = {"fast", "normal", "high", "best"};
    static const unsigned super[] = {1, 1, 2, 2};
    static const unsigned slices[] = {1, SW_SLICE_SAMPLES_AUTO, SW_SLICE_SAMPLES_AUTO, 2};
    const int k = KEYWORD(v, names);
    (void)spec;
    (void)as;
    if (k < 0)
        return usage_error("--quality '%s': expected fast, normal, high or best", v);
    o->render.supersample = super[k];
    o->render.slice_samples = slices[k];
    return -1;
}

static int set_supersample(options *o, const option_spec *spec, const char *as, const char *v)
{
    double d;
    (void)spec;
    if (!parse_whole(v, SW_MAX_SUPERSAMPLE, &d))
        return usage_error("%s '%s': expected a whole number 1..%u%s", as, v,
                           SW_MAX_SUPERSAMPLE, "");
    o->render.supersample = (unsigned)d;
    return -1;
}

static int set_slice_samples(options *o, const option_spec *spec, const char *as, const char *v)
{
    double d;
    (void)spec;
    if (strcmp(v, "auto") == 0)
        d = SW_SLICE_SAMPLES_AUTO;
    else if (!parse_whole(v, SW_MAX_SLICE_SAMPLES, &d))
        return usage_error("%s '%s': expected a whole number 1..%u%s", as, v,
                           SW_MAX_SLICE_SAMPLES, " or auto");
    o->render.slice_samples = (unsigned)d;
    return -1;
}

static int set_warp_filter(options *o, const option_spec *spec, const char *as, const char *v)
{
    static const char *const names[] = {"cubic", "catmull-rom", "bilinear"};
    static const sw_warp_filter filters[] = {SW_WARP_CUBIC, SW_WARP_CATMULL_ROM,
                                             SW_WARP_BILINEAR};
    const int k = KEYWORD(v, names);
    (void)spec;
    (void)as;
    if (k < 0)
        return usage_error("--warp-filter '%s': expected cubic, catmull-rom or bilinear", v);
    o->render.warp_filter = filters[k];
    return -1;
}

static int set_axis_blend(options *o, const option_spec *spec, const char *as, const char *v)
{
    double d;
    (void)spec;
    (void)as;
    if (!cli_parse_double(v, &d) || !(d >= 0.0 && d <= SW_MAX_AXIS_BLEND))
        return usage_error("--axis-blend '%s': expected degrees 0..%g", v, SW_MAX_AXIS_BLEND);
    o->render.axis_blend = d;
    return -1;
}

static int set_normals(options *o, const option_spec *spec, const char *as, const char *v)
{
    static const char *const names[] = {"central", "sharp"};
    static const sw_normals estimators[] = {SW_NORMALS_CENTRAL, SW_NORMALS_SHARP};
    const int k = KEYWORD(v, names);
    (void)spec;
    (void)as;
    if (k < 0)
        return usage_error("--normals '%s': expected central or sharp", v);
    o->renderer.normals = estimators[k];
    return -1;
}

/* --preset NAME, or list: each name and its line, then exit. */
static int set_preset(options *o, const option_spec *spec, const char *as, const char *v)
{
    size_t i;
    (void)spec;
    if (strcmp(v, "list") == 0) {
        for (i = 0; i < sw_preset_count(); i++)
            printf("%-28s %s\n", sw_preset_name(i), sw_preset_description(i));
        return fflush(stdout) == 0 ? 0 : EXIT_IOERR;
    }
    for (i = 0; i < sw_preset_count(); i++)
        if (strcasecmp(v, sw_preset_name(i)) == 0) {
            o->preset = v;
            return -1;
        }
    return usage_error("%s '%s': no such preset (--preset list names the %zu there are)", as, v,
                       sw_preset_count());
}

/* --colormap NAME or NAME,LO,HI, or list. */
static int set_colormap(options *o, const option_spec *spec, const char *as, const char *v)
{
    const char *comma = strchr(v, ',');
    const size_t n = comma != NULL ? (size_t)(comma - v) : strlen(v);
    double rgb[3];
    char name[32];
    size_t i;
    (void)spec;

    if (strcmp(v, "list") == 0) {
        for (i = 0; i < sw_colormap_count(); i++)
            printf("%s\n", sw_colormap_name(i));
        return fflush(stdout) == 0 ? 0 : EXIT_IOERR;
    }
    if (n >= sizeof(name))
        return usage_error("%s '%s': no such colour map (--colormap list names them)", as, v);
    memcpy(name, v, n);
    name[n] = '\0';
    if (!sw_colormap_eval(name, 0, rgb))
        return usage_error("%s '%s': no such colour map (--colormap list names them)", as,
                           name);
    if (comma != NULL) {
        if (!parse_list(comma + 1, ',', 2, o->colormap_range) ||
            !(o->colormap_range[0] < o->colormap_range[1]))
            return usage_error("%s '%s': expected NAME or NAME,LO,HI with LO < HI (data "
                               "units)",
                               as, v);
        o->colormap_range_given = 1;
    }
    o->colormap = v;
    return -1;
}

/* ---- view and shading ------------------------------------------------- */

static int set_zoom(options *o, const option_spec *spec, const char *as, const char *v)
{
    double d;
    (void)spec;
    (void)as;
    if (!cli_parse_double(v, &d) || !(d > 0) || d > 1e4)
        return usage_error("--zoom '%s': expected a number > 0 (at most "
                           "10000)",
                           v);
    o->view.zoom = d;
    o->zoom_given = 1;
    return -1;
}

static int set_size(options *o, const option_spec *spec, const char *as, const char *v)
{
    uint32_t wh[2];
    (void)spec;
    (void)as;
    if (!parse_size_list(v, 2, SW_MAX_IMAGE, wh))
        return usage_error("--size '%s': expected WxH, each 1..%u", v, SW_MAX_IMAGE);
    o->width = wh[0];
    o->height = wh[1];
    return -1;
}

static int set_shading(options *o, const option_spec *spec, const char *as, const char *v)
{
    static const char *const names[] = {"off", "on"};
    const int k = KEYWORD(v, names);
    (void)spec;
    (void)as;
    if (k < 0)
        return usage_error("--shading '%s': expected on or off", v);
    o->render.shading = k;
    o->shading_given = 1;
    return -1;
}

static int set_light(options *o, const option_spec *spec, const char *as, const char *v)
{
    double d[3], len;
    (void)spec;
    (void)as;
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
    return -1;
}

static int set_material(options *o, const option_spec *spec, const char *as, const char *v)
{
    double d[4];
    (void)spec;
    (void)as;
    if (!parse_list(v, ',', 4, d) || d[0] < 0 || d[1] < 0 || d[2] < 0 || d[3] < 0)
        return usage_error("--material '%s': expected KA,KD,KS,SHININESS, "
                           "four numbers >= 0",
                           v);
    o->render.ambient = d[0];
    o->render.diffuse = d[1];
    o->render.specular = d[2];
    o->render.shininess = d[3];
    o->material_given = 1;
    return -1;
}

/* "A:B,C:D,E:F": three ranges, each lower <= upper. */
static int parse_box(const char *v, double box[3][2])
{
    char buf[256], *p = buf;
    unsigned a;
    if (strlen(v) >= sizeof(buf))
        return 0;
    memcpy(buf, v, strlen(v) + 1);
    for (a = 0; a < 3; a++) {
        char *comma = strchr(p, ','), *colon;
        if ((a < 2) != (comma != NULL))
            return 0;
        if (comma != NULL)
            *comma = '\0';
        if ((colon = strchr(p, ':')) == NULL)
            return 0;
        *colon = '\0';
        if (!cli_parse_double(p, &box[a][0]) || !cli_parse_double(colon + 1, &box[a][1]) ||
            !(box[a][0] <= box[a][1]) || fabs(box[a][0]) > 1e12 || fabs(box[a][1]) > 1e12)
            return 0;
        if (comma != NULL) /* after the last box, comma is NULL */
            p = comma + 1;
    }
    return 1;
}

static int set_crop(options *o, const option_spec *spec, const char *as, const char *v)
{
    double box[3][2];
    unsigned a, e;
    (void)spec;
    (void)as;
    if (o->crop_mm_given)
        return usage_error("--crop: not with --crop-mm");
    if (!parse_box(v, box))
        return usage_error("--crop '%s': expected X0:X1,Y0:Y1,Z0:Z1, voxel indices from 0, "
                           "each lower at most upper",
                           v);
    for (a = 0; a < 3; a++)
        for (e = 0; e < 2; e++) {
            if (box[a][e] != floor(box[a][e]) || box[a][e] < 0 || box[a][e] >= SW_MAX_DIM)
                return usage_error("--crop '%s': %c's bounds must be whole numbers 0..%u", v,
                                   "xyz"[a], SW_MAX_DIM - 1);
            o->render.crop_box[a][e] = (uint32_t)box[a][e];
        }
    o->render.crop = 1;
    o->crop_given = 1;
    return -1;
}

static int set_crop_mm(options *o, const option_spec *spec, const char *as, const char *v)
{
    (void)spec;
    (void)as;
    if (o->crop_given)
        return usage_error("--crop-mm: not with --crop");
    if (!parse_box(v, o->crop_mm))
        return usage_error("--crop-mm '%s': expected X0:X1,Y0:Y1,Z0:Z1 in millimetres, "
                           "each lower at most upper",
                           v);
    o->crop_mm_given = 1;
    return -1;
}

static int set_clip(options *o, const option_spec *spec, const char *as, const char *v)
{
    double d[4];
    (void)spec;
    (void)as;
    if (!parse_list(v, ',', 4, d) || fabs(d[3]) > 1e12)
        return usage_error("--clip '%s': expected NX,NY,NZ,D", v);
    if (!(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > 0.0) ||
        !isfinite(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]))
        return usage_error("--clip '%s': the normal must not be 0,0,0", v);
    if (o->render.nclips >= SW_MAX_CLIPS)
        return usage_error("--clip '%s': at most %d clipping planes", v, SW_MAX_CLIPS);
    memcpy(o->render.clips[o->render.nclips++], d, sizeof(d));
    return -1;
}

static int set_background(options *o, const option_spec *spec, const char *as, const char *v)
{
    double d[3];
    (void)spec;
    (void)as;
    o->transparent = strcmp(v, "transparent") == 0;
    if (!o->transparent && (!parse_list(v, ',', 3, d) || d[0] < 0 || d[0] > 1 || d[1] < 0 ||
                            d[1] > 1 || d[2] < 0 || d[2] > 1))
        return usage_error("--background '%s': expected R,G,B, each 0..1, "
                           "or transparent",
                           v);
    if (!o->transparent)
        memcpy(o->render.background, d, sizeof(o->render.background));
    return -1;
}

/* ---- animation and speed ---------------------------------------------- */

static int set_step(options *o, const option_spec *spec, const char *as, const char *v)
{
    double d;
    (void)spec;
    (void)as;
    if (!cli_parse_double(v, &d) || fabs(d) > 1e6)
        return usage_error("--step '%s': expected an angle in degrees", v);
    o->step = d;
    o->step_given = 1;
    return -1;
}

static int set_axis(options *o, const option_spec *spec, const char *as, const char *v)
{
    static const char *const names[] = {"x", "y", "z", "superior", "anterior", "left"};
    static const char axes[] = {'x', 'y', 'z', 'S', 'A', 'L'};
    const int k = KEYWORD(v, names);
    (void)spec;
    (void)as;
    if (k < 0)
        return usage_error("--axis '%s': expected x, y, z, superior, anterior or left", v);
    o->axis = axes[k];
    return -1;
}

static int set_view(options *o, const option_spec *spec, const char *as, const char *v)
{
    (void)spec;
    (void)as;
    if (sw_view_parse(v, &o->view.from) != SW_OK || o->view.from == SW_VIEW_AUTO)
        return usage_error("--view '%s': expected anterior, posterior, left, right, superior "
                           "or inferior",
                           v);
    o->view_given = 1;
    return -1;
}

static int set_frame_range(options *o, const option_spec *spec, const char *as, const char *v)
{
    (void)spec;
    (void)as;
    if (!parse_range(v, o))
        return usage_error("--frame-range '%s': expected A:B, A: or :B "
                           "with frame numbers A <= B (from 0)",
                           v);
    return -1;
}

static int set_threads(options *o, const option_spec *spec, const char *as, const char *v)
{
    uint64_t u;
    (void)spec;
    (void)as;
    if (!parse_u64(v, MAX_THREADS, &u))
        return usage_error("--threads '%s': expected a whole number "
                           "0..%d",
                           v, MAX_THREADS);
    o->renderer.threads = o->render.threads = (unsigned)u;
    return -1;
}

static int set_isa(options *o, const option_spec *spec, const char *as, const char *v)
{
    static const char *const names[] = {"auto", "baseline", "avx2"};
    static const sw_isa sets[] = {SW_ISA_AUTO, SW_ISA_BASELINE, SW_ISA_AVX2};
    const int k = KEYWORD(v, names);
    (void)spec;
    (void)as;
    if (k < 0)
        return usage_error("--isa '%s': expected auto, baseline or avx2", v);
    o->renderer.isa = o->render.isa = sets[k];
    return -1;
}

/* ---- output ----------------------------------------------------------- */

static int set_bit_depth(options *o, const option_spec *spec, const char *as, const char *v)
{
    (void)spec;
    (void)as;
    if (strcmp(v, "8") != 0 && strcmp(v, "16") != 0)
        return usage_error("--bit-depth '%s': expected 8 or 16", v);
    o->bit_depth = (unsigned)atoi(v);
    o->bit_depth_given = 1;
    return -1;
}

static int set_png_compression(options *o, const option_spec *spec, const char *as,
                               const char *v)
{
    static const char *const names[] = {"fast", "default", "small"};
    static const sw_png_compression levels[] = {
        SW_PNG_COMPRESSION_FAST, SW_PNG_COMPRESSION_DEFAULT, SW_PNG_COMPRESSION_SMALL};
    const int k = KEYWORD(v, names);
    (void)spec;
    (void)as;
    if (k < 0)
        return usage_error("--png-compression '%s': expected fast, default or small", v);
    o->png_compression = levels[k];
    o->png_compression_given = 1;
    return -1;
}

static int set_jpeg_quality(options *o, const option_spec *spec, const char *as, const char *v)
{
    uint64_t q;
    (void)spec;
    (void)as;
    if (!parse_u64(v, 100, &q) || q < 1)
        return usage_error("--jpeg-quality '%s': expected a whole number from 1 to 100", v);
    o->jpeg_quality = (int)q;
    return -1;
}

static int set_depth_threshold(options *o, const option_spec *spec, const char *as,
                               const char *v)
{
    double d;
    (void)spec;
    (void)as;
    if (!cli_parse_double(v, &d) || !(d > 0 && d < 1))
        return usage_error("--depth-threshold '%s': expected a number in "
                           "(0,1)",
                           v);
    o->depth_threshold = d;
    o->depth_threshold_given = 1;
    return -1;
}

/* ---- the table -------------------------------------------------------- */

#define AT(member) offsetof(options, member)

const section_text option_sections[SECTION_COUNT] = {
    [SECTION_INPUT] =
        {"Input", "Input: NRRD (.nrrd, .nhdr), MetaImage (.mha, .mhd), NIfTI-1 (.nii,\n"
                  ".nii.gz, .hdr with its .img), or raw samples (x fastest, then y, then z)\n"
                  "described by the options below or by a name such as\n"
                  "skull_256x256x256_uint8.raw:"},
    [SECTION_CLASSIFICATION] = {"Classification", "Classification:"},
    [SECTION_VIEW] = {"View", "View:"},
    [SECTION_SHADING] = {"Shading", "Shading:"},
    [SECTION_ANIMATION] = {"Animation and speed", "Animation and speed:"},
    [SECTION_OUTPUT] = {"Output", "Output:"},
};

const char help_synopsis[] = "Usage: shearwarp [options] INPUT -o OUT.png\n"
                             "       shearwarp --demo [options] -o OUT.png\n"
                             "       shearwarp info [input options] INPUT\n";

const char help_description[] =
    "Render a 3-D scalar volume to a PNG, OpenEXR or JPEG image, or a\n"
    "turntable to a video, on the CPU, by shear-warp factorization with\n"
    "transparency-ruler compositing.\n"
    "'info' prints the dims, type, spacing, value range and a histogram.\n";

const char help_tail[] =
    "A transfer function file holds one rule a line; '#' starts a comment:\n"
    "  opacity VALUE ALPHA         opacity ALPHA (0..1) at data value VALUE\n"
    "  color VALUE R G B           colour (each 0..1) at data value VALUE\n"
    "  gradient MAGNITUDE FACTOR   opacity factor (0..1) at a gradient magnitude\n"
    "  shading on|off              the frames' shading, unless --shading\n"
    "  material KA KD KS N         the frames' material, unless --material\n"
    "Values between rules are interpolated linearly; two rules at one value\n"
    "make a step. --save-tf writes such a file.\n"
    "\n"
    "Exit status: 0 success, 64 usage, 65 bad data, 66 cannot open input,\n"
    "69 unsupported feature, 73 cannot create output, 74 input/output error,\n"
    "70 other.\n";

/* One entry an option, in --help's order: name, alias, argument, section,
   flags, setter, field (for a shared setter), README summary, help. */
const option_spec option_table[] = {
    /* input */
    {"--dims", NULL, "WxHxD", SECTION_INPUT, OPT_RAW_INPUT, set_dims, 0,
     "voxels along x, y and z of a raw INPUT",
     "voxels along x, y and z (raw INPUT; without it\n"
     "the name NAME_WxHxD_TYPE.raw gives dims and type)"},
    {"--type", NULL, "TYPE", SECTION_INPUT, OPT_RAW_INPUT, set_type, 0,
     "the samples' type, such as uint8 or int16",
     "uint8 int8 uint16 int16 uint32 int32 float32\n"
     "float64 (default uint8)"},
    {"--endian", NULL, "ORDER", SECTION_INPUT, OPT_RAW_INPUT | OPT_README_NAME, set_endian, 0,
     "little or big", "little or big (default little)"},
    {"--header-bytes", NULL, "N", SECTION_INPUT, OPT_RAW_INPUT | OPT_README_NAME,
     set_header_bytes, 0, "bytes to skip before the first sample",
     "bytes to skip before the first sample (default 0)"},
    {"--spacing", NULL, "SX,SY,SZ", SECTION_INPUT, OPT_RAW_INPUT, set_spacing, 0,
     "voxel size along x, y and z", "voxel size along x, y and z (default 1,1,1)"},
    {"--max-voxels", NULL, "N", SECTION_INPUT, OPT_RAW_INPUT | OPT_README_NAME, set_max_voxels,
     0, "refuse larger volumes", "refuse larger volumes (default 2147483648)"},
    {"--max-memory", NULL, "SIZE|none", SECTION_INPUT, OPT_README_NAME, set_max_memory, 0,
     "refuse a volume that needs more memory to render",
     "refuse, before reading it, a volume that needs\n"
     "more memory to render (8G, 1500M; default: the\n"
     "available memory, or the cgroup's limit if less)"},
    {"--allow-any-data-path", NULL, NULL, SECTION_INPUT, OPT_README_NAME, set_flag,
     AT(allow_any_data_path), "let a header name a data file anywhere",
     "let a header name a data file anywhere (default:\n"
     "only in the header's folder, no '..')"},
    {"--orientation", NULL, "CODE|none", SECTION_INPUT, 0, set_orientation, 0,
     "where INPUT's index axes point, or none",
     "where INPUT's index axes point in the patient,\n"
     "replacing its header's: RAS (x to the right, y\n"
     "anterior, z superior), LPS, ...; the voxel's\n"
     "size and the origin are kept. none: ignore the\n"
     "header's orientation (draw in index space)"},
    {"--nan-value", NULL, "V", SECTION_INPUT, OPT_README_NAME, set_nan_value, 0,
     "NaN and infinite voxels become V",
     "NaN and infinite voxels of a float INPUT become V\n"
     "(data units); default: its smallest finite value,\n"
     "which the default transfer function leaves\n"
     "transparent"},
    {"--volume", NULL, "N", SECTION_INPUT, 0, set_volume_number, AT(volume_given),
     "volume N of a 4-D INPUT (from 0)",
     "render volume N of a 4-D INPUT (a time series,\n"
     "diffusion directions), counted from 0 (default 0);\n"
     "'shearwarp info' tells how many there are"},
    {"--demo", NULL, NULL, SECTION_INPUT, 0, set_flag, AT(demo),
     "render the built-in demo volume instead",
     "render the built-in demo volume (128^3) instead"},

    /* classification */
    {"--tf", NULL, "FILE", SECTION_CLASSIFICATION, 0, set_path, AT(tf_path),
     "transfer function: .tf, .vp (Slicer), .json or .xml (ParaView)",
     "transfer function file: .tf (format below), a\n"
     "3D Slicer volume property, .vp (its opacity per\n"
     "mm and colours converted, its shading used\n"
     "unless --shading or --material is given), or a\n"
     "ParaView colour map (.json, FILE.json:NAME,\n"
     ".xml), by the name's extension, checked against\n"
     "the content; another or none: by the content.\n"
     "Default:\n"
     "a grey ramp from the background's threshold to\n"
     "the 95th percentile of the voxels above it (info\n"
     "shows both); a label volume's own colours; with\n"
     "--demo, the demo's own"},
    {"--preset", NULL, "NAME", SECTION_CLASSIFICATION, 0, set_preset, 0,
     "a built-in transfer function: 3D Slicer's presets",
     "instead of --tf, a built-in transfer function:\n"
     "3D Slicer's presets with Slicer's values\n"
     "(CT-Bone, CT-AAA, CT-Lung, MR-Default, ...) and\n"
     "their shading, unless --shading or --material\n"
     "is given; 'list' prints them"},
    {"--colormap", NULL, "NAME[,LO,HI]", SECTION_CLASSIFICATION, 0, set_colormap, 0,
     "colour by a named colour map over LO..HI",
     "colour by a named map: grey, viridis, magma,\n"
     "inferno, plasma, cividis, turbo, hot or\n"
     "cool-to-warm, laid from LO to HI (data units;\n"
     "default: where the opacity rises, from its last\n"
     "lowest point to its first highest; with\n"
     "--projection, its window), replacing the\n"
     "transfer function's colours; 'list' prints them"},
    {"--window", NULL, "W", SECTION_CLASSIFICATION, 0, set_window, 0,
     "instead of --tf, a grey ramp from L-W/2 to L+W/2",
     "instead of --tf, a grey ramp from L-W/2 to L+W/2\n"
     "in data units (CT: Hounsfield units)"},
    {"--level", NULL, "L", SECTION_CLASSIFICATION, OPT_JOINS_PREVIOUS, set_level, 0, NULL,
     NULL},
    {"--projection", NULL, "MODE", SECTION_CLASSIFICATION, 0, set_projection, 0,
     "composite, mip, minip, mean, xray[:MU], iso:V",
     "what a ray shows: composite (the transfer\n"
     "function, the default), or a value projection:\n"
     "mip (the largest value), minip (the smallest),\n"
     "mean (or average; over the ray's chord) or xray\n"
     "(1 - exp(-sum of mu ds), a DRR; xray:MU sets mu\n"
     "per unit of spacing of a value at the window's\n"
     "top, proportional above the background, default\n"
     "4 over the volume's diagonal). Values at or\n"
     "below the background count as the background;\n"
     "shown through --window/--level (default:\n"
     "background to the 99th percentile above it; for\n"
     "mip to the largest value), white, with --tf or\n"
     "--preset in its colour at the value, or with\n"
     "--colormap as the map's image over the window.\n"
     "iso:V: the first crossing of value V, lit by\n"
     "the gradient there"},
    {"--min-opacity", NULL, "O", SECTION_CLASSIFICATION, OPT_README_NAME, set_min_opacity, 0,
     "voxels at or below O are skipped", "voxels at or below O are skipped (default 1/512)"},
    {"--max-opacity", NULL, "O", SECTION_CLASSIFICATION, OPT_README_NAME, set_max_opacity, 0,
     "a ray stops once this opaque", "a ray stops once this opaque (default 0.998)"},
    {"--labels", NULL, "FILE", SECTION_CLASSIFICATION, 0, set_path, AT(labels_path),
     "INPUT is a label volume, FILE its label table",
     "INPUT is a label volume (uint8 or uint16 ids) and\n"
     "FILE its label table, one 'INDEX NAME R G B A' a\n"
     "line (0..255; A 0 hides a label), as 3D Slicer's;\n"
     "FreeSurfer's LUT and ITK-SNAP's label files too"},
    {"--composite", NULL, "MODE", SECTION_CLASSIFICATION, OPT_README_NAME, set_composite, 0,
     "ruler, float, color-ruler, preintegrated or auto",
     "ruler (integer transparency ruler), float (the\n"
     "classic over operator), color-ruler (one lookup\n"
     "a sample, classified after interpolation; labels\n"
     "nearest-neighbour), preintegrated (classified\n"
     "after interpolation, each segment between two\n"
     "samples integrating every value it crosses: thin\n"
     "transfer-function features; scalar volumes; the\n"
     "gradient ramp weighs voxels) or auto: color-ruler\n"
     "for label volumes whose table fits the caches at\n"
     "--quality fast or normal, else ruler (default\n"
     "auto);\n"
     "color-ruler and preintegrated not with --quality\n"
     "high or best"},
    {"--quality", NULL, "LEVEL", SECTION_CLASSIFICATION, 0, set_quality, 0,
     "fast, normal (the default), high or best",
     "fast: one sample a slice, one intermediate pixel\n"
     "a voxel; normal (the default): fast, with a\n"
     "sample between slices faded in where slices lie\n"
     "far apart along the ray: near the 45-degree\n"
     "switch of the principal axis, where fast samples\n"
     "sparsest and its picture jumps, and along the\n"
     "coarse axis of a grid whose slices are further\n"
     "apart than its voxels are wide (on a cubic grid\n"
     "about 1.2x fast's time over a turn); high:\n"
     "normal with an intermediate image twice as fine\n"
     "(sharper silhouettes at magnifications above 1;\n"
     "about 2.5x); best: high with 2 samples a slice at\n"
     "every view (about 3.6x)"},
    {"--supersample", NULL, "N", SECTION_CLASSIFICATION, OPT_README_NAME, set_supersample, 0,
     "intermediate pixels a voxel along each axis, 1..4",
     "intermediate pixels a voxel along each slice\n"
     "axis, 1..4 (fast 1, normal 1, high 2, best 2)"},
    {"--slice-samples", NULL, "N", SECTION_CLASSIFICATION, OPT_README_NAME, set_slice_samples,
     0, "samples a ray takes per slice, 1..8 or auto",
     "samples a ray takes per slice, 1..8, trilinear\n"
     "between slices, or auto: 2 where slices lie 1.25\n"
     "voxels apart along the ray or more (faded in up\n"
     "to 1.4), else 1 (fast 1, normal auto, high auto,\n"
     "best 2)"},
    {"--warp-filter", NULL, "F", SECTION_CLASSIFICATION, OPT_README_NAME, set_warp_filter, 0,
     "cubic (the default), catmull-rom or bilinear",
     "how the intermediate image is resampled into\n"
     "the final one: cubic (Mitchell-Netravali over\n"
     "4x4 pixels, the default), catmull-rom (the\n"
     "interpolating cubic: sharper and closer to exact\n"
     "images, same cost, but the 45-degree switch of\n"
     "axis shows more) or bilinear (2x2, as VolPack;\n"
     "softer at magnifications above 1)"},
    {"--axis-blend", NULL, "DEG", SECTION_CLASSIFICATION, OPT_README_NAME, set_axis_blend, 0,
     "blend two slicings near the 45-degree switch",
     "near the 45-degree switch of the principal axis,\n"
     "also slice the view along the axis next in line\n"
     "and blend the two pictures, the second's share\n"
     "growing from 0 at DEG before the switch to a half\n"
     "at it: animations turn through the switch without\n"
     "the picture changing at once; such a frame costs\n"
     "two (0 to 10, default 0: off; 2 is plenty)"},
    {"--normals", NULL, "N", SECTION_CLASSIFICATION, OPT_README_NAME, set_normals, 0,
     "the shading's normals: central (the default) or sharp",
     "how the shading's normals are estimated: central\n"
     "(central differences, as VolPack and the\n"
     "reference ray caster; the default: noise shows\n"
     "least) or sharp (eighth-order differences: true\n"
     "to smooth data sampled near its limit, such as\n"
     "simulations, where central ones lean the normals;\n"
     "noisy scans look grainier; classification reads\n"
     "4x the samples)"},

    /* view */
    {"--view", NULL, "SIDE", SECTION_VIEW, 0, set_view, 0,
     "look from anterior, posterior, left, right, ...",
     "look from that side of the patient: anterior,\n"
     "posterior, left or right (superior up; anterior\n"
     "shows the patient's left on the image's right),\n"
     "superior or inferior (anterior up). Default:\n"
     "anterior for a file with an orientation; for one\n"
     "without, along +z with x right and y down"},
    {"--azimuth", NULL, "DEG", SECTION_VIEW, 0, set_angle, AT(view.azimuth),
     "turn about the screen's vertical axis",
     "turn about the screen's vertical axis (default 0)"},
    {"--elevation", NULL, "DEG", SECTION_VIEW, 0, set_angle, AT(view.elevation),
     "turn about the screen's horizontal axis",
     "turn about the screen's horizontal axis (default 0)"},
    {"--roll", NULL, "DEG", SECTION_VIEW, OPT_README_NAME, set_angle, AT(view.roll),
     "turn about the line of sight", "turn about the line of sight (default 0)"},
    {"--zoom", NULL, "F", SECTION_VIEW, 0, set_zoom, 0, "magnification; 1 fits the volume",
     "magnification > 0; 1 fits the volume (default 1)\n"
     "(--demo: azimuth 30, elevation 20 unless an angle\n"
     "is given, zoom 1.7 unless --zoom is given)"},
    {"--size", NULL, "WxH", SECTION_VIEW, 0, set_size, 0, "image size in pixels",
     "image size in pixels (default 512x512)"},
    {"--crop", NULL, "BOX", SECTION_VIEW, 0, set_crop, 0,
     "cut the volume to a box, or by planes (up to 6)",
     "BOX is X0:X1,Y0:Y1,Z0:Z1, PLANE NX,NY,NZ,D. --crop\n"
     "keeps only the voxels of the box, inclusive\n"
     "indices from 0 as the file stores them (as\n"
     "--frame-range): the others are transparent, as if\n"
     "the file had been cut to the box. --crop-mm takes\n"
     "the box in world coordinates (RAS millimetres of a\n"
     "file with an orientation, else index times\n"
     "spacing): the voxels whose centres lie in it (an\n"
     "oblique volume: the index box around it). --clip\n"
     "removes the points x with N . x > D, on the\n"
     "normal's side of the plane N . x = D (world\n"
     "coordinates as --crop-mm), sample by sample, and\n"
     "shades the face it cuts with its normal; repeat it\n"
     "for up to 6 planes. The cuts turn with the volume\n"
     "and cost no classification"},
    {"--crop-mm", NULL, "BOX", SECTION_VIEW, OPT_JOINS_PREVIOUS, set_crop_mm, 0, NULL, NULL},
    {"--clip", NULL, "PLANE", SECTION_VIEW, OPT_JOINS_PREVIOUS, set_clip, 0, NULL, NULL},

    /* shading */
    {"--shading", NULL, "on|off", SECTION_SHADING, 0, set_shading, 0,
     "shade with gradient normals", "shade with gradient normals (default on)"},
    {"--light", NULL, "X,Y,Z", SECTION_SHADING, OPT_README_NAME, set_light, 0,
     "direction towards a light; up to 4 of them",
     "direction towards a light in eye space (x right,\n"
     "y up, z towards the viewer); repeat for up to 4\n"
     "lights; the first replaces the default -0.3,0.4,1"},
    {"--material", NULL, "KA,KD,KS,N", SECTION_SHADING, OPT_README_NAME, set_material, 0,
     "ambient, diffuse, specular, shininess",
     "ambient, diffuse, specular, shininess\n"
     "(default 0.2,0.7,0.3,20)"},
    {"--background", NULL, "R,G,B", SECTION_SHADING, 0, set_background, 0,
     "linear colour behind the volume, or transparent",
     "linear colour behind the volume, 0..1 (default\n"
     "0,0,0), or 'transparent': PNG with straight alpha"},

    /* animation and speed */
    {"--frames", NULL, "N", SECTION_ANIMATION, 0, set_frame_count, AT(frames_given),
     "render N frames, turning --step degrees each",
     "render N frames, turning --step degrees each\n"
     "(default 1); OUT must then be a pattern with one\n"
     "integer conversion, such as head_%04d.png;\n"
     "frames are numbered from 0"},
    {"--step", NULL, "DEG", SECTION_ANIMATION, 0, set_step, 0, "angle added per frame",
     "angle added per frame (default 360/N)"},
    {"--turntable", NULL, "N", SECTION_ANIMATION, 0, set_frame_count, AT(turntable_given),
     "N frames making one full turn", "N frames making one full turn (360/N a frame)"},
    {"--axis", NULL, "AXIS", SECTION_ANIMATION, 0, set_axis, 0,
     "axis of the turn: superior, anterior, left, x, y, z",
     "axis of the turn: the patient's superior (the\n"
     "default for a file with an orientation), anterior\n"
     "or left, which turn the patient under the camera;\n"
     "or a screen axis: y vertical (azimuth; the\n"
     "default without orientation), x horizontal\n"
     "(elevation), z the line of sight (roll)"},
    {"--time-series", NULL, NULL, SECTION_ANIMATION, 0, set_flag, AT(time_series),
     "a frame per volume (per Nth) of a 4-D INPUT",
     "one frame a volume of a 4-D INPUT:\n"
     "frame i from volume i (i*N with --volume-step N,\n"
     "default 1), each with the same view and the\n"
     "transfer function of volume 0 (given or default);\n"
     "OUT must be a pattern as with --frames"},
    {"--volume-step", NULL, "N", SECTION_ANIMATION, OPT_JOINS_PREVIOUS, set_volume_number,
     AT(volume_step_given), NULL, NULL},
    {"--frame-range", NULL, "A:B", SECTION_ANIMATION, OPT_OMIT | OPT_README_NAME,
     set_frame_range, 0, "render frames A to B only",
     "render frames A to B only (inclusive; A: and :B\n"
     "run to the end or from 0), to resume or to split\n"
     "a sequence: each frame is the same either way"},
    {"--quiet", NULL, NULL, SECTION_ANIMATION, OPT_OMIT | OPT_README_NAME, set_flag, AT(quiet),
     "no progress line, no ffmpeg command",
     "no progress line (shown only on a terminal) and\n"
     "no ffmpeg command at the end"},
    {"--threads", NULL, "N", SECTION_ANIMATION, OPT_OMIT | OPT_README_NAME, set_threads, 0,
     "worker threads, 0 = one per core", "worker threads, 0 = one per core (default 0)"},
    {"--isa", NULL, "SET", SECTION_ANIMATION, OPT_README_NAME, set_isa, 0,
     "the hot loops' instructions: auto, baseline or avx2",
     "the hot loops' instruction set: auto (the best\n"
     "this CPU runs, the default), baseline (SSE2) or\n"
     "avx2 (x86-64-v3); the same picture, to the bit"},

    /* output */
    {"--output", "-o", "FILE", SECTION_OUTPUT, 0, set_output_path, AT(output),
     "the image: .png .exr .jpg .mp4 .webm, - for stdout",
     "the image to write (required): .png, .exr or .jpg\n"
     "by the name's extension; '-' writes PNG to\n"
     "standard output; .mp4 or .webm: all the frames as\n"
     "one video, through ffmpeg (H.264 or VP9, 24 fps).\n"
     "Written under a temporary name and renamed, so a\n"
     "failure leaves nothing behind"},
    {"--bit-depth", NULL, "8|16", SECTION_OUTPUT, 0, set_bit_depth, 0,
     "PNG: 8-bit sRGB or 16-bit linear", "PNG: 8-bit sRGB (default) or 16-bit linear"},
    {"--png-compression", NULL, "L", SECTION_OUTPUT, OPT_OMIT, set_png_compression, 0,
     "PNG files: fast (~10% larger), default, small (~12% less)",
     "PNG: fast, default or small files; the pixels\n"
     "are the same. fast makes files 5-20% larger than\n"
     "default's, small 10-15% smaller, in 50-100 times\n"
     "default's time (default: default)"},
    {"--jpeg-quality", NULL, "N", SECTION_OUTPUT, 0, set_jpeg_quality, 0,
     "JPEG: quality 1 to 100 (default 90)",
     "JPEG (-o NAME.jpg): quality from 1 to 100\n"
     "(default 90); 4:2:0 chroma below 90, else 4:4:4"},
    {"--depth", NULL, NULL, SECTION_OUTPUT, 0, set_flag, AT(depth),
     "EXR: add a float Z channel",
     "EXR: add a float Z channel, the distance from the\n"
     "front of the bounding sphere at which the opacity\n"
     "first reaches the threshold (+inf where never);\n"
     "with --projection mip or minip, the distance to\n"
     "the maximum or minimum"},
    {"--depth-threshold", NULL, "O", SECTION_OUTPUT, OPT_README_NAME, set_depth_threshold, 0,
     "opacity for --depth, in (0,1)", "opacity for --depth, in (0,1) (default 0.5)"},
    {"--save-tf", NULL, "FILE", SECTION_OUTPUT, OPT_OMIT, set_output_path, AT(save_tf_path),
     "write the transfer function used as a .tf file",
     "write the transfer function the picture used,\n"
     "defaults, presets and shading included, as a .tf\n"
     "file that --tf reads back to the same picture"},
    {"--no-fsync", NULL, NULL, SECTION_OUTPUT, OPT_OMIT | OPT_README_NAME, set_flag,
     AT(no_fsync), "skip the fsyncs that make each output durable",
     "do not sync each output before and after its\n"
     "rename (faster; after a crash a file may be empty)"},
    {"--no-metadata", NULL, NULL, SECTION_OUTPUT, OPT_README_NAME, set_flag, AT(no_metadata),
     "write no text (version, command line, view) into the image",
     "write no text into the image; by default it\n"
     "holds the version, the view and the command line,\n"
     "file names without their folders"},
    {"--stats", NULL, "FILE", SECTION_OUTPUT, OPT_OMIT, set_output_path, AT(stats_path),
     "write timings and sizes as JSON to FILE",
     "write timings and sizes as one JSON object to\n"
     "FILE ('-' for standard output)"},
    {"--stats-per-frame", NULL, NULL, SECTION_OUTPUT, OPT_OMIT | OPT_README_NAME, set_flag,
     AT(stats_per_frame), "instead, one JSON line a frame",
     "instead, one JSON object per frame (JSON lines)"},
    {"--help", "-h", NULL, SECTION_OUTPUT, 0, print_help, 0, "print the full help and exit",
     "print this help and exit"},
    {"--version", NULL, NULL, SECTION_OUTPUT, OPT_README_NAME, print_version, 0,
     "print the version and exit", "print the version and exit"},
};

const size_t option_count = sizeof(option_table) / sizeof(option_table[0]);
