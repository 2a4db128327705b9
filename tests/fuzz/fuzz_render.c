/*
 * fuzz_render.c - a hostile tiny render through the public API: a volume
 * of at most 8^3 voxels of any type (or a label volume with its default
 * table), a transfer function, renderer and frame options, a view and an
 * image of at most 48x48 pixels, all read from the input, each value
 * within its documented range so that a refusal is the library's own.
 * Every picture drawn must be finite, premultiplied and within [0, 1],
 * its depths finite or +infinity.
 */
#include "fuzz.h"

#define MAX_SIDE 8u
#define MAX_IMAGE_SIDE 48u

/* The input read front to back; zeros once it is used up. */
typedef struct reader {
    const uint8_t *p;
    size_t left;
} reader;

static unsigned byte(reader *r)
{
    if (r->left == 0)
        return 0;
    r->left--;
    return *r->p++;
}

static int sbyte(reader *r)
{
    return (int)byte(r) - 128;
}

/* A double from 8 raw bytes: any bit pattern, NaN and infinities too. */
static double raw_double(reader *r)
{
    uint8_t b[8];
    double d;
    int i;
    for (i = 0; i < 8; i++)
        b[i] = (uint8_t)byte(r);
    memcpy(&d, b, sizeof(d));
    return d;
}

/* A data value: mostly near the samples' range, sometimes anything. */
static double value(reader *r, double lo, double hi)
{
    const unsigned b = byte(r);
    if (b == 255)
        return raw_double(r);
    return lo + (hi - lo) * (b / 254.0);
}

static sw_volume *make_volume(reader *r, int *labels)
{
    static uint8_t samples[MAX_SIDE * MAX_SIDE * MAX_SIDE * 8];
    sw_volume_desc d;
    sw_volume *vol = NULL;
    size_t n, i, size;
    int k;

    sw_volume_desc_init(&d);
    for (k = 0; k < 3; k++)
        d.dims[k] = byte(r) % MAX_SIDE + 1;
    d.type = (sw_scalar_type)(byte(r) % 8);
    *labels = (byte(r) & 1) && d.type != SW_FLOAT32 && d.type != SW_FLOAT64;
    for (k = 0; k < 3; k++)
        d.spacing[k] = 0.25 + byte(r) / 32.0;
    if (byte(r) & 1) {
        /* an orientation: the axes permuted and flipped, scaled by the
           spacing, anywhere */
        static const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                       {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
        const unsigned b = byte(r);
        const int *p = perm[b % 6];
        memset(d.world_from_index, 0, sizeof(d.world_from_index));
        for (k = 0; k < 3; k++) {
            d.world_from_index[p[k]][k] = ((b >> (3 + k)) & 1 ? -1 : 1) * d.spacing[k];
            d.world_from_index[k][3] = sbyte(r) * 4.0;
        }
        d.oriented = 1;
    }
    size = sw_scalar_size(d.type);
    n = (size_t)d.dims[0] * d.dims[1] * d.dims[2] * size;
    for (i = 0; i < n; i++)
        samples[i] = (uint8_t)byte(r);
    if (sw_volume_create(fuzz_context(), &d, samples, &vol) != SW_OK)
        return NULL;
    return vol;
}

static sw_transfer *make_transfer(reader *r, double lo, double hi)
{
    sw_transfer *tf;
    unsigned k, n;
    if (sw_transfer_create(fuzz_context(), &tf) != SW_OK)
        abort();
    n = byte(r) % 6;
    /* each number read into its own variable: the order a call's
       arguments are evaluated in is the compiler's */
    for (k = 0; k < n; k++) {
        const double v = value(r, lo, hi), a = byte(r) / 255.0;
        sw_transfer_add_opacity(tf, v, a);
    }
    n = byte(r) % 4;
    for (k = 0; k < n; k++) {
        const double v = value(r, lo, hi), red = byte(r) / 255.0, green = byte(r) / 255.0,
                     blue = byte(r) / 255.0;
        sw_transfer_add_color(tf, v, red, green, blue);
    }
    n = byte(r) % 3;
    for (k = 0; k < n; k++) {
        const double m = value(r, 0, hi - lo), f = byte(r) / 255.0;
        sw_transfer_add_gradient(tf, m, f);
    }
    return tf;
}

static void frame_options(reader *r, const sw_volume_desc *d, double lo, double hi,
                          sw_render_options *o)
{
    unsigned k, a;
    sw_render_options_init(o);
    o->threads = 1;
    o->composite = (sw_composite)(byte(r) % 5);
    o->shading = byte(r) & 1;
    o->nlights = byte(r) % SW_MAX_LIGHTS + 1;
    for (k = 0; k < o->nlights; k++)
        for (a = 0; a < 3; a++)
            o->lights[k][a] = sbyte(r) / 16.0;
    o->ambient = byte(r) / 255.0;
    o->diffuse = byte(r) / 255.0;
    o->specular = byte(r) / 255.0;
    o->shininess = 1 + byte(r);
    o->slice_samples = byte(r) % (SW_MAX_SLICE_SAMPLES + 1);
    o->supersample = byte(r) % SW_MAX_SUPERSAMPLE + 1;
    o->warp_filter = (sw_warp_filter)(byte(r) % 3);
    o->axis_blend = byte(r) * (SW_MAX_AXIS_BLEND / 255.0);
    o->isa = (sw_isa)(byte(r) % 2);
    if ((o->crop = byte(r) & 1) != 0) {
        for (a = 0; a < 3; a++) {
            const uint32_t x = byte(r) % d->dims[a], y = byte(r) % d->dims[a];
            o->crop_box[a][0] = x < y ? x : y;
            o->crop_box[a][1] = x < y ? y : x;
        }
    }
    o->nclips = byte(r) % (SW_MAX_CLIPS + 1);
    for (k = 0; k < o->nclips; k++) {
        for (a = 0; a < 3; a++)
            o->clips[k][a] = sbyte(r) / 8.0;
        if (o->clips[k][0] == 0 && o->clips[k][1] == 0 && o->clips[k][2] == 0)
            o->clips[k][2] = 1;
        o->clips[k][3] = sbyte(r) / 8.0;
    }
    o->projection = (sw_projection)(byte(r) % 6);
    if (byte(r) & 1) {
        const double w0 = value(r, lo, hi), w1 = value(r, lo, hi);
        /* lo below hi, as documented (equal: the renderer's window) */
        o->window_lo = w0 < w1 ? w0 : w1 == w0 ? 0 : w1;
        o->window_hi = w0 < w1 ? w1 : w1 == w0 ? 0 : w0;
    }
    o->projection_color = byte(r) & 1;
    o->xray_mu = byte(r) / 16.0;
    o->iso_value = value(r, lo, hi);
}

static void make_view(reader *r, sw_view *v)
{
    sw_view_init(v);
    v->azimuth = sbyte(r) * 3.0;
    v->azimuth += byte(r) / 256.0;
    v->elevation = sbyte(r) * 3.0;
    v->elevation += byte(r) / 256.0;
    v->roll = sbyte(r) * 3.0;
    v->zoom = 0.05 + byte(r) / 32.0;
    v->from = (sw_view_from)(byte(r) % 7);
    if (byte(r) % 4 == 0) {
        /* one at a time: the order an initializer list is evaluated in
           is the compiler's */
        double from[3], up[3];
        const double at[3] = {0, 0, 0};
        int k;
        for (k = 0; k < 3; k++)
            from[k] = sbyte(r);
        for (k = 0; k < 3; k++)
            up[k] = sbyte(r);
        sw_view_look_at(v, from, at, up); /* leaves v as it was on failure */
    }
}

static void check_frame(const sw_frame *f)
{
    uint32_t x, y;
    const double eps = 1e-4;
    for (y = 0; y < f->height; y++) {
        for (x = 0; x < f->width; x++) {
            const float *p = f->rgba + y * f->rgba_stride + 4 * x;
            const float z = f->depth[y * f->depth_stride + x];
            int c;
            FUZZ_ASSERT(p[3] >= -eps && p[3] <= 1 + eps);
            for (c = 0; c < 3; c++)
                FUZZ_ASSERT(p[c] >= -eps && p[c] <= p[3] + eps);
            FUZZ_ASSERT(z == z && z >= 0);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static float rgba[MAX_IMAGE_SIDE * MAX_IMAGE_SIDE * 4],
        depth[MAX_IMAGE_SIDE * MAX_IMAGE_SIDE];
    static uint8_t rgba8[MAX_IMAGE_SIDE * MAX_IMAGE_SIDE * 4];
    sw_context *ctx = fuzz_context();
    reader r = {data, size};
    sw_renderer_options ro;
    sw_render_options fo;
    sw_volume_desc d;
    sw_renderer *rend = NULL;
    sw_frame frame;
    sw_view view;
    sw_volume *vol;
    double lo, hi;
    int labels;

    vol = make_volume(&r, &labels);
    if (vol == NULL)
        return 0;
    sw_volume_get_desc(vol, &d);
    sw_volume_range(vol, &lo, &hi);
    sw_renderer_options_init(&ro);
    ro.threads = 1;
    ro.min_opacity = byte(&r) / 1024.0;
    ro.max_opacity = ro.min_opacity + (1 - ro.min_opacity) * ((byte(&r) + 1) / 256.0);
    ro.composite = (sw_composite)(byte(&r) % 5);
    ro.normals = (sw_normals)(byte(&r) % 2);
    ro.encode_on_demand = byte(&r) & 1;
    ro.isa = (sw_isa)(byte(&r) % 2);
    ro.values = byte(&r) & 1;
    if (byte(&r) & 1)
        ro.values_floor = value(&r, lo, hi);
    if (labels) {
        sw_labels *table;
        if (sw_labels_default(ctx, vol, &table) == SW_OK) {
            sw_renderer_create_labels(ctx, vol, table, &ro, &rend);
            sw_labels_destroy(table);
        }
    } else {
        sw_transfer *tf = make_transfer(&r, lo, hi);
        sw_renderer_create(ctx, vol, tf, &ro, &rend);
        sw_transfer_destroy(tf);
    }
    sw_volume_destroy(vol);
    if (rend == NULL)
        return 0;

    frame_options(&r, &d, lo, hi, &fo);
    /* a refused set leaves the renderer's options: render with those */
    sw_renderer_set_options(rend, &fo);
    make_view(&r, &view);
    memset(&frame, 0, sizeof(frame));
    frame.width = byte(&r) % MAX_IMAGE_SIDE + 1;
    frame.height = byte(&r) % MAX_IMAGE_SIDE + 1;
    frame.rgba = rgba;
    frame.rgba_stride = 4 * (size_t)frame.width;
    frame.depth = depth;
    frame.depth_stride = frame.width;
    frame.depth_threshold = (byte(&r) + 1) / 257.0;
    if (sw_render_frame(rend, &view, &frame) == SW_OK) {
        check_frame(&frame);
        /* the 8-bit path of the same frame */
        FUZZ_ASSERT(sw_render(rend, &view, frame.width, frame.height, rgba8,
                              4 * (size_t)frame.width) == SW_OK);
    }
    sw_renderer_destroy(rend);
    return 0;
}
