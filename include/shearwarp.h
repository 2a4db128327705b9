/*
 * shearwarp.h - the public interface of libshearwarp, a CPU volume renderer.
 *
 * libshearwarp renders 3-D scalar volumes by the shear-warp factorization
 * (Lacroute and Levoy, 1994) and composites with the transparency ruler of
 * Wang and Wu (1995): opacities become integer steps against a base
 * transparency, accumulated by integer addition and turned back into
 * transparency by a table lookup.
 *
 * Typical use (error handling shortened):
 *
 *     sw_context *ctx;  sw_context_create(NULL, &ctx);
 *     sw_volume_desc d; sw_volume_desc_init(&d);
 *     d.dims[0] = 128; d.dims[1] = 128; d.dims[2] = 84; d.offset = 62;
 *     sw_volume *vol;   sw_volume_load(ctx, "brainsmall.den", &d, &vol);
 *     sw_transfer *tf;  sw_transfer_create(ctx, &tf);
 *     sw_transfer_add_opacity(tf, 40, 0.0); sw_transfer_add_opacity(tf, 90, 1.0);
 *     sw_render_options o; sw_render_options_init(&o);
 *     sw_renderer *r;   sw_renderer_create(ctx, vol, tf, &o, &r);
 *     sw_view v;        sw_view_init(&v); v.azimuth = 30;
 *     sw_render(r, &v, 512, 512, rgba, 512 * 4);
 *
 * Conventions
 *   - Every function that can fail returns an sw_status; SW_OK is zero.
 *     On failure, sw_context_error() gives a sentence with the detail
 *     (file, line, which limit). Outputs are untouched on failure.
 *   - Objects are opaque and belong to the context that made them; destroy
 *     them before the context. Every *_destroy accepts NULL.
 *   - A context and its objects may be used by one thread at a time.
 *     sw_render() may use several threads internally (options.threads).
 *   - Buffers passed in are owned by the caller; nothing is kept after a
 *     call returns unless the contract says so.
 *   - All memory goes through the context's allocator.
 */
#ifndef SHEARWARP_H
#define SHEARWARP_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SW_VERSION_MAJOR 0
#define SW_VERSION_MINOR 1
#define SW_VERSION_PATCH 0
#define SW_VERSION_STRING "0.1.0"

/* ===================================================================== */
/*  Status codes and context                                              */
/* ===================================================================== */

typedef enum sw_status {
    SW_OK = 0,
    SW_ERR_NOMEM,       /* an allocation failed                            */
    SW_ERR_INVALID,     /* an argument is out of range or inconsistent     */
    SW_ERR_OPEN,        /* an input file could not be opened               */
    SW_ERR_CREATE,      /* an output file could not be created             */
    SW_ERR_IO,          /* reading or writing failed part way              */
    SW_ERR_FORMAT,      /* input data is malformed (size, syntax, values)  */
    SW_ERR_LIMIT,       /* a size exceeds a limit of the library           */
    SW_ERR_UNSUPPORTED, /* a valid request this build does not implement   */
    SW_ERR_THREAD       /* a worker thread could not be started            */
} sw_status;

/* A short English description of a status code; never NULL. */
const char *sw_strerror(sw_status status);

/* The library version, SW_VERSION_STRING of the build that was linked. */
const char *sw_version(void);

/*
 * The one allocation seam. alloc(user, size) returns size bytes aligned for
 * any type, or NULL; release(user, ptr) frees what alloc returned and
 * accepts NULL. Both may be called from the renderer's worker threads
 * while sw_render() runs, so they must be thread safe.
 */
typedef struct sw_allocator {
    void *(*alloc)(void *user, size_t size);
    void (*release)(void *user, void *ptr);
    void *user;
} sw_allocator;

typedef struct sw_context sw_context;

/* Create a context. allocator may be NULL (malloc/free); it is copied. */
sw_status sw_context_create(const sw_allocator *allocator, sw_context **out);
void sw_context_destroy(sw_context *ctx);

/* Detail of the last failure in this context ("" if none). The string
   lives until the next call that fails in the same context. */
const char *sw_context_error(const sw_context *ctx);

/* ===================================================================== */
/*  Volumes                                                               */
/* ===================================================================== */

typedef enum sw_scalar_type {
    SW_UINT8,
    SW_INT8,
    SW_UINT16,
    SW_INT16,
    SW_UINT32,
    SW_INT32,
    SW_FLOAT32,
    SW_FLOAT64
} sw_scalar_type;

typedef enum sw_endian { SW_LITTLE_ENDIAN, SW_BIG_ENDIAN } sw_endian;

/* Bytes of one scalar of the type, 0 for an unknown type. */
size_t sw_scalar_size(sw_scalar_type type);
/* "uint8", "int16", ...; NULL for an unknown type. */
const char *sw_scalar_name(sw_scalar_type type);
/* Parse a type name ("uint8", "int16", "float32", ...). */
sw_status sw_scalar_parse(const char *name, sw_scalar_type *out);

/* Limits on what a volume may be (SW_ERR_LIMIT beyond them). */
#define SW_MAX_DIM 32767u                /* voxels along one axis   */
#define SW_DEFAULT_MAX_VOXELS (1ull << 31) /* voxels in all, default  */

/*
 * Everything needed to read a volume: the single description that every
 * loader (raw now, headers of other formats later) fills in. Samples are
 * stored x fastest, then y, then z. Spacing is the physical size of a
 * voxel along each axis, in any unit (only ratios matter).
 */
typedef struct sw_volume_desc {
    uint32_t dims[3];    /* voxels along x, y, z; each 1..SW_MAX_DIM  */
    sw_scalar_type type;
    sw_endian endian;    /* byte order of the file                    */
    double spacing[3];   /* > 0 and finite                            */
    uint64_t offset;     /* bytes to skip before the first sample     */
    uint64_t max_voxels; /* refuse larger volumes; 0 = default        */
} sw_volume_desc;

/* dims 0 (must be set), uint8, little endian, spacing 1, offset 0. */
void sw_volume_desc_init(sw_volume_desc *desc);

typedef struct sw_volume sw_volume;

/*
 * Load a headerless (raw) file described by desc. The file must hold
 * exactly offset + dims[0]*dims[1]*dims[2]*sizeof(type) bytes; a file of
 * another size is SW_ERR_FORMAT (the message gives both sizes). Sizes are
 * checked before anything is allocated.
 */
sw_status sw_volume_load(sw_context *ctx, const char *path,
                         const sw_volume_desc *desc, sw_volume **out);

/* Make a volume from samples in memory, in desc->type and host byte
   order (desc->endian and desc->offset are ignored); the data is copied. */
sw_status sw_volume_create(sw_context *ctx, const sw_volume_desc *desc,
                           const void *samples, sw_volume **out);

/* A built-in procedural volume, n^3 uint8 voxels (n in 16..512): a
   shell with openings around a knot of tubes. sw_transfer_demo() matches. */
sw_status sw_volume_create_demo(sw_context *ctx, uint32_t n, sw_volume **out);

void sw_volume_destroy(sw_volume *vol);

/* The volume's description: dims, type, spacing (endian as loaded). */
void sw_volume_get_desc(const sw_volume *vol, sw_volume_desc *out);
/* The smallest and largest sample, in data units. */
void sw_volume_range(const sw_volume *vol, double *min, double *max);
/* The sample at (x, y, z), in data units; coordinates must be inside. */
double sw_volume_sample(const sw_volume *vol, uint32_t x, uint32_t y,
                        uint32_t z);

/* ===================================================================== */
/*  Transfer functions                                                    */
/* ===================================================================== */

typedef struct sw_transfer sw_transfer;

/*
 * A transfer function maps a scalar (data units) to colour and opacity,
 * each piecewise linear through its control points and constant beyond the
 * first and last; an optional gradient ramp (gradient magnitude in data
 * units per voxel -> factor) multiplies the opacity. With no opacity
 * points the opacity is 0; with no colour points the colour is white;
 * with no gradient points the factor is 1.
 */
sw_status sw_transfer_create(sw_context *ctx, sw_transfer **out);
void sw_transfer_destroy(sw_transfer *tf);

/* alpha in [0,1]; value finite. Points may come in any order. */
sw_status sw_transfer_add_opacity(sw_transfer *tf, double value, double alpha);
/* r, g, b in [0,1]. */
sw_status sw_transfer_add_color(sw_transfer *tf, double value, double r,
                                double g, double b);
/* magnitude >= 0, factor in [0,1]. */
sw_status sw_transfer_add_gradient(sw_transfer *tf, double magnitude,
                                   double factor);

/*
 * Parse transfer-function text, one rule a line, '#' starts a comment:
 *     opacity VALUE ALPHA
 *     color VALUE R G B
 *     gradient MAGNITUDE FACTOR
 * The rules are added to tf. name is used in messages ("skin.tf:3: ...").
 * On failure tf is unchanged.
 */
sw_status sw_transfer_parse(sw_transfer *tf, const char *text, size_t len,
                            const char *name);
/* Read and parse a transfer-function file. */
sw_status sw_transfer_load(sw_transfer *tf, const char *path);

/* Add the rules that suit the demo volume. */
sw_status sw_transfer_demo(sw_transfer *tf);
/* Add a grey ramp: opacity 0 at lo rising to alpha at hi, colour
   from dark to white. Used when no transfer function is given. */
sw_status sw_transfer_ramp(sw_transfer *tf, double lo, double hi,
                           double alpha);

/* Evaluate at a scalar: rgba[0..2] colour, rgba[3] opacity. */
void sw_transfer_eval(const sw_transfer *tf, double value, double rgba[4]);
/* The gradient factor at a gradient magnitude. */
double sw_transfer_gradient_factor(const sw_transfer *tf, double magnitude);
/* Number of opacity, colour and gradient points. */
void sw_transfer_counts(const sw_transfer *tf, size_t *opacity, size_t *color,
                        size_t *gradient);

/* ===================================================================== */
/*  Rendering                                                             */
/* ===================================================================== */

typedef enum sw_composite {
    SW_COMPOSITE_RULER, /* integer steps and the transparency ruler      */
    SW_COMPOSITE_FLOAT  /* the float over operator (the original method) */
} sw_composite;

#define SW_MAX_LIGHTS 4

typedef struct sw_render_options {
    /* classification: fixed when the renderer is created */
    double min_opacity; /* a voxel at or below this opacity is transparent */
    double max_opacity; /* a ray stops when its opacity passes this        */
    sw_composite composite;
    /* shading and output: may change between frames (sw_renderer_set_options) */
    int shading;        /* 0 or 1                                          */
    unsigned nlights;   /* 1..SW_MAX_LIGHTS when shading                   */
    double lights[SW_MAX_LIGHTS][3]; /* direction towards each light, in
                           eye space: x right, y up, z towards the viewer */
    double ambient, diffuse, specular, shininess;
    double background[3]; /* colour behind the volume, [0,1]               */
    unsigned threads;   /* worker threads, 0 = one per online processor    */
} sw_render_options;

/* The defaults: shading on, one light from the upper left front,
   material 0.2, 0.7, 0.3, 20; min opacity 1/512, max opacity 0.998;
   ruler compositing; black background; threads 0. */
void sw_render_options_init(sw_render_options *opts);

/*
 * A view, for a parallel projection. The volume's centre is the image's
 * centre. At azimuth = elevation = roll = 0 the viewer looks along +z of the
 * volume with x to the right and y down, so the volume's first slice is in
 * front and appears as an image of its rows would. Azimuth turns the
 * volume about the vertical axis of the screen, elevation about the
 * horizontal one, roll about the line of sight (degrees, applied in that
 * order). At zoom 1 the volume's bounding sphere just fits the smaller side
 * of the image, whatever the angles.
 */
typedef struct sw_view {
    double azimuth, elevation, roll; /* degrees */
    double zoom;                     /* > 0     */
} sw_view;

void sw_view_init(sw_view *view); /* all angles 0, zoom 1 */

typedef struct sw_renderer sw_renderer;

/*
 * Classify the volume with the transfer function (normals, opacities,
 * ruler steps) and run-length encode it along all three axes. The volume
 * and transfer function are not referenced afterwards.
 */
sw_status sw_renderer_create(sw_context *ctx, const sw_volume *vol,
                             const sw_transfer *tf,
                             const sw_render_options *opts,
                             sw_renderer **out);
void sw_renderer_destroy(sw_renderer *r);

/* Change the shading and output fields of the options; the
   classification fields must equal those the renderer was made with. */
sw_status sw_renderer_set_options(sw_renderer *r, const sw_render_options *opts);

/*
 * Render a view into the caller's RGBA buffer: width x height pixels of 4
 * bytes, rows stride bytes apart (stride >= 4 * width), top row first.
 * RGB is the volume composited over the background; A is the volume's
 * opacity. Sizes 1..SW_MAX_IMAGE along each side.
 */
#define SW_MAX_IMAGE 16384u
sw_status sw_render(sw_renderer *r, const sw_view *view, uint32_t width,
                    uint32_t height, uint8_t *rgba, size_t stride);

/* The same render, as linear float RGBA (4 floats a pixel, colour
   premultiplied by alpha, not composited over the background). */
sw_status sw_render_float(sw_renderer *r, const sw_view *view, uint32_t width,
                          uint32_t height, float *rgba, size_t stride_floats);

/*
 * A float frame with optional depth, for HDR outputs. rgba is linear,
 * premultiplied by alpha, not composited over the background; depth, if
 * not NULL, receives for each pixel the distance along its ray, in the
 * volume's physical (spacing) units, from the plane that touches the front
 * of the volume's bounding sphere to the point where the accumulated
 * opacity first reaches depth_threshold; +infinity where it never does.
 */
typedef struct sw_frame {
    uint32_t width, height;
    float *rgba;             /* 4 floats a pixel                         */
    size_t rgba_stride;      /* floats between rows, >= 4 * width         */
    float *depth;            /* 1 float a pixel, or NULL                  */
    size_t depth_stride;     /* floats between rows, >= width             */
    double depth_threshold;  /* in (0, 1); 0.5 is a good default          */
} sw_frame;

sw_status sw_render_frame(sw_renderer *r, const sw_view *view,
                          const sw_frame *frame);

typedef struct sw_stats {
    double classify_ms;  /* normals, opacities and ruler steps           */
    double encode_ms;    /* run-length encoding of the three axes        */
    double render_ms;    /* last frame: compositing plus warp            */
    double composite_ms; /* last frame: compositing alone                */
    double warp_ms;      /* last frame: warp alone                       */
    uint64_t voxels;
    uint64_t nontransparent_voxels;
    uint64_t rle_bytes;  /* all three encodings                          */
    unsigned threads;    /* threads used by the last frame               */
    unsigned principal_axis; /* 0, 1, 2 = x, y, z for the last frame     */
    uint32_t ruler_length;   /* marks before the ruler reads as opaque    */
    double ruler_base;       /* base transparency (1 - O0) of one mark   */
} sw_stats;

void sw_renderer_get_stats(const sw_renderer *r, sw_stats *out);

/* ===================================================================== */
/*  Images                                                                */
/* ===================================================================== */

/*
 * Write 8-bit RGBA pixels (as from sw_render) to a PNG file: RGB when
 * with_alpha is 0, RGBA otherwise. The file is written under a temporary
 * name in the same folder and renamed into place, so a failure never
 * leaves a partial file and never replaces an existing one.
 */
sw_status sw_write_png(sw_context *ctx, const char *path, const uint8_t *rgba,
                       uint32_t width, uint32_t height, size_t stride,
                       int with_alpha);

#ifdef __cplusplus
}
#endif

#endif /* SHEARWARP_H */
