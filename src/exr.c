/*
 * exr.c - OpenEXR output through the OpenEXR Core C API (OpenEXRCore).
 *
 * One scanline part, ZIP compression (16 lines a chunk). Channels:
 *     R G B A   half, linear, colour premultiplied by A (EXR's convention)
 *     Z         float, depth (optional)
 * The library stores channels sorted by name (A B G R Z), so every chunk's
 * channel list is matched to the frame by name, never by position. The
 * encoder converts the frame's floats to half itself (user_data_type FLOAT
 * against a HALF channel): it reads straight from the caller's frame with
 * its strides and nothing is copied here.
 *
 * The file goes through outfile.c (temporary name, rename) by giving the
 * library a write function on our own descriptor instead of a file name;
 * the library's messages go to the context's error detail, never to
 * stderr. OpenEXR's own buffers come from malloc: its allocator hook takes
 * no user pointer, so it cannot reach the context's allocator (libpng's
 * internals use malloc in the same way).
 */
#include "context.h"
#include "outfile.h"

#include <errno.h>
#include <limits.h>
#include <openexr.h>
#include <string.h>
#include <unistd.h>

/* What the callbacks share: our descriptor and the first message. */
typedef struct exr_sink {
    int fd;
    int saved_errno;
    char message[256];
} exr_sink;

/* The sink of the write under way in this thread. The error handler
   cannot ask the context for it (exr_get_user_data): OpenEXR reports a
   write that fails inside exr_write_header with the context locked, and
   exr_get_user_data takes that lock again and never returns. */
static _Thread_local exr_sink *current_sink;

static void on_error(exr_const_context_t exr, exr_result_t code, const char *msg)
{
    exr_sink *sink = current_sink;
    (void)exr;
    if (sink == NULL)
        return;
    if (sink->message[0] == '\0')
        snprintf(sink->message, sizeof(sink->message), "%s",
                 msg != NULL ? msg : exr_get_default_error_message(code));
}

static int64_t on_write(exr_const_context_t exr, void *user, const void *buffer, uint64_t size,
                        uint64_t offset, exr_stream_error_func_ptr_t error_cb)
{
    exr_sink *sink = user;
    const uint8_t *p = buffer;
    uint64_t done = 0;

    if (size > INT64_MAX || offset > (uint64_t)INT64_MAX - size) {
        error_cb(exr, EXR_ERR_WRITE_IO, "write past the largest offset");
        return -1;
    }
    while (done < size) {
        ssize_t n = pwrite(sink->fd, p + done, (size_t)(size - done), (off_t)(offset + done));
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            sink->saved_errno = n < 0 ? errno : ENOSPC;
            error_cb(exr, EXR_ERR_WRITE_IO, "%s", strerror(sink->saved_errno));
            return -1;
        }
        done += (uint64_t)n;
    }
    return (int64_t)done;
}

/* The frame's plane behind a channel name, or NULL for a name we did
   not add (which would be a bug). */
static const float *channel_source(const sw_frame *frame, const char *name,
                                   int32_t *pixel_bytes, int32_t *line_bytes)
{
    static const char rgba_names[] = "RGBA";
    const char *c;
    if (name[0] != '\0' && name[1] == '\0' && (c = strchr(rgba_names, name[0])) != NULL) {
        *pixel_bytes = 4 * (int32_t)sizeof(float);
        *line_bytes = (int32_t)(frame->rgba_stride * sizeof(float));
        return frame->rgba + (c - rgba_names);
    }
    if (strcmp(name, "Z") == 0 && frame->depth != NULL) {
        *pixel_bytes = (int32_t)sizeof(float);
        *line_bytes = (int32_t)(frame->depth_stride * sizeof(float));
        return frame->depth;
    }
    return NULL;
}

/* Point the encoder's channels at the rows of the chunk that starts at y. */
static int bind_channels(exr_encode_pipeline_t *enc, const sw_frame *frame, int y)
{
    int16_t i;
    for (i = 0; i < enc->channel_count; i++) {
        exr_coding_channel_info_t *ch = &enc->channels[i];
        int32_t pixel_bytes, line_bytes;
        const float *base = channel_source(frame, ch->channel_name, &pixel_bytes, &line_bytes);
        if (base == NULL)
            return 0;
        ch->user_bytes_per_element = (int16_t)sizeof(float);
        ch->user_data_type = EXR_PIXEL_FLOAT;
        ch->user_pixel_stride = pixel_bytes;
        ch->user_line_stride = line_bytes;
        ch->encode_from_ptr = (const uint8_t *)base + (size_t)y * (size_t)line_bytes;
    }
    return 1;
}

static sw_status exr_status(sw_context *ctx, const char *path, exr_result_t rv,
                            const exr_sink *sink)
{
    const char *msg = sink->message[0] ? sink->message : exr_get_default_error_message(rv);
    if (rv == EXR_ERR_OUT_OF_MEMORY)
        return ctx_fail(ctx, SW_ERR_NOMEM, "%s: out of memory in OpenEXR: %s", path, msg);
    return ctx_fail(ctx, SW_ERR_IO, "%s: write failed: %s", path, msg);
}

/* Define the part, write the header and every chunk. */
static exr_result_t encode(exr_context_t exr, const sw_frame *frame, const sw_image_meta *meta)
{
    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    exr_chunk_info_t chunk;
    int part, lines, y, started = 0;
    exr_result_t rv;
    static const char *const names[4] = {"R", "G", "B", "A"};
    int k;

    rv = exr_add_part(exr, NULL, EXR_STORAGE_SCANLINE, &part);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_initialize_required_attr_simple(exr, part, (int32_t)frame->width,
                                                 (int32_t)frame->height, EXR_COMPRESSION_ZIP);
    for (k = 0; k < 4 && rv == EXR_ERR_SUCCESS; k++)
        rv = exr_add_channel(exr, part, names[k], EXR_PIXEL_HALF,
                             k < 3 ? EXR_PERCEPTUALLY_LOGARITHMIC : EXR_PERCEPTUALLY_LINEAR, 1,
                             1);
    if (rv == EXR_ERR_SUCCESS && frame->depth != NULL)
        rv = exr_add_channel(exr, part, "Z", EXR_PIXEL_FLOAT, EXR_PERCEPTUALLY_LINEAR, 1, 1);
    if (rv == EXR_ERR_SUCCESS && meta != NULL && meta->software != NULL)
        rv = exr_attr_set_string(exr, part, "software", meta->software);
    if (rv == EXR_ERR_SUCCESS && meta != NULL && meta->command_line != NULL)
        rv = exr_attr_set_string(exr, part, "commandLine", meta->command_line);
    if (rv == EXR_ERR_SUCCESS && meta != NULL && meta->view != NULL)
        rv = exr_attr_set_string(exr, part, "view", meta->view);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_write_header(exr);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_get_scanlines_per_chunk(exr, part, &lines);
    for (y = 0; rv == EXR_ERR_SUCCESS && y < (int)frame->height; y += lines) {
        rv = exr_write_scanline_chunk_info(exr, part, y, &chunk);
        if (rv != EXR_ERR_SUCCESS)
            break;
        rv = started ? exr_encoding_update(exr, part, &chunk, &enc)
                     : exr_encoding_initialize(exr, part, &chunk, &enc);
        if (rv != EXR_ERR_SUCCESS)
            break;
        if (!bind_channels(&enc, frame, y)) {
            rv = EXR_ERR_INVALID_ARGUMENT;
            break;
        }
        if (!started) {
            rv = exr_encoding_choose_default_routines(exr, part, &enc);
            started = 1;
            if (rv != EXR_ERR_SUCCESS)
                break;
        }
        rv = exr_encoding_run(exr, part, &enc);
    }
    if (started)
        exr_encoding_destroy(exr, &enc);
    return rv;
}

sw_status sw_write_exr(sw_context *ctx, const char *path, const sw_frame *frame,
                       const sw_image_meta *meta)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_context_t exr = NULL;
    exr_sink sink;
    exr_result_t rv, fin;
    outfile of;
    sw_status st;

    if (ctx == NULL)
        return SW_ERR_INVALID;
    if (path == NULL || frame == NULL || frame->rgba == NULL)
        return ctx_fail(ctx, SW_ERR_INVALID, "sw_write_exr: NULL argument");
    if (frame->width < 1 || frame->height < 1 || frame->width > SW_MAX_IMAGE ||
        frame->height > SW_MAX_IMAGE)
        return ctx_fail(ctx,
                        frame->width < 1 || frame->height < 1 ? SW_ERR_INVALID : SW_ERR_LIMIT,
                        "%s: image size %ux%u is outside 1..%u", path, (unsigned)frame->width,
                        (unsigned)frame->height, SW_MAX_IMAGE);
    /* The encoder takes row strides in bytes as int32. */
    if (frame->rgba_stride / 4 < frame->width || frame->rgba_stride > INT32_MAX / sizeof(float))
        return ctx_fail(ctx, SW_ERR_INVALID,
                        "%s: row stride %zu floats is not in 4 * width (%u).. %zu", path,
                        frame->rgba_stride, (unsigned)frame->width,
                        (size_t)(INT32_MAX / sizeof(float)));
    if (frame->depth != NULL &&
        (frame->depth_stride < frame->width || frame->depth_stride > INT32_MAX / sizeof(float)))
        return ctx_fail(
            ctx, SW_ERR_INVALID, "%s: depth stride %zu floats is not in width (%u)..%zu", path,
            frame->depth_stride, (unsigned)frame->width, (size_t)(INT32_MAX / sizeof(float)));

    if ((st = outfile_open(ctx, path, &of)) != SW_OK)
        return st;
    memset(&sink, 0, sizeof(sink));
    sink.fd = of.fd;
    init.error_handler_fn = on_error;
    init.write_fn = on_write;
    init.user_data = &sink;
    current_sink = &sink;
    /* With a write function the name is only used in messages. */
    rv = exr_start_write(&exr, path, EXR_WRITE_FILE_DIRECTLY, &init);
    if (rv == EXR_ERR_SUCCESS)
        rv = encode(exr, frame, meta);
    /* exr_finish writes the chunk offset table, so it can fail too. */
    fin = exr != NULL ? exr_finish(&exr) : EXR_ERR_SUCCESS;
    current_sink = NULL;
    if (rv == EXR_ERR_SUCCESS)
        rv = fin;
    if (rv != EXR_ERR_SUCCESS) {
        st = exr_status(ctx, path, rv, &sink);
        outfile_abandon(ctx, &of);
        return st;
    }
    return outfile_commit(ctx, &of);
}
