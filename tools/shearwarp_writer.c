/*
 * shearwarp_writer.c - the images written: one frame in the output's
 * format (a video's frames go to shearwarp_video.c), the signals that
 * would leave a temporary behind held off while it is written, and the
 * frame written on a thread of its own while the next one renders.
 */
#include <errno.h>
#include <string.h>

#include "shearwarp_cli.h"

/* user: an int that receives the errno of a failed write, the reason
   the message gives. */
static int stdout_write(void *user, const void *data, size_t size)
{
    if (fwrite(data, 1, size, stdout) == size)
        return 0;
    *(int *)user = errno;
    return -1;
}

/* Hold off the signals that end a batch job (SIGINT, SIGTERM, SIGHUP)
   in the calling thread; its mask before goes to old. */
static void hold_signals(sigset_t *old)
{
    sigset_t hold;
    sigemptyset(&hold);
    sigaddset(&hold, SIGINT);
    sigaddset(&hold, SIGTERM);
    sigaddset(&hold, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &hold, old);
}

/* Write one frame in the output's format. An interrupt while a file is
   being written would leave its temporary behind, so the signals that
   end a batch job are held until the write is over (the library's
   threads block every signal, parallel.c, so none of them takes it; a
   turntable's rendering thread holds them too, frame_write_start). */
int write_image(sw_context *ctx, const options *o, const char *name, const sw_frame *frame,
                const sw_image_meta *meta)
{
    sigset_t old;
    sw_png_options png;
    sw_jpeg_options jpeg;
    sw_status st;
    int out_errno = 0;

    if (o->format == OUT_VIDEO)
        return video_write(o->video, frame);
    hold_signals(&old);
    if (o->no_metadata)
        meta = NULL;
    sw_png_options_init(&png);
    png.bit_depth = o->bit_depth;
    png.alpha = o->transparent;
    png.compression = o->png_compression;
    memcpy(png.background, o->render.background, sizeof(png.background));
    sw_jpeg_options_init(&jpeg);
    if (o->jpeg_quality != 0)
        jpeg.quality = o->jpeg_quality;
    memcpy(jpeg.background, o->render.background, sizeof(jpeg.background));
    if (o->format == OUT_EXR)
        st = sw_write_exr(ctx, name, frame, meta);
    else if (o->format == OUT_JPEG)
        st = sw_write_jpeg_frame(ctx, name, frame, &jpeg, meta);
    else if (o->to_stdout)
        st = sw_encode_png_frame(ctx, frame, &png, meta, stdout_write, &out_errno);
    else
        st = sw_write_png_frame(ctx, name, frame, &png, meta);
    if (st == SW_OK && o->to_stdout && fflush(stdout) != 0) {
        pthread_sigmask(SIG_SETMASK, &old, NULL);
        say("standard output: write failed: %s", strerror(errno));
        return EXIT_IOERR;
    }
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    if (st != SW_OK) {
        if (o->to_stdout && st == SW_ERR_IO && out_errno != 0) {
            say("standard output: write failed: %s", strerror(out_errno));
            return EXIT_IOERR;
        }
        return fail_lib(ctx, st);
    }
    return 0;
}

/*
 * A frame written while the next one renders. Rendering keeps every core
 * busy, and PNG encoding one core for longer than a render takes, so a
 * turntable writes each frame on a thread of its own while the next
 * renders into a second buffer. The writer has a context of its own (the
 * renderer's reports its errors), and the frames' statistics and progress
 * are reported in order once each write is joined. The signals that
 * write_image holds off stay held in the rendering thread too while a
 * write is in flight, so that none ends the process with a temporary file
 * left behind.
 */
static void *frame_write_main(void *arg)
{
    frame_write *w = arg;
    const double t0 = now_ms();
    w->rc = write_image(w->ctx, w->o, w->name, &w->frame, w->meta);
    w->ms = now_ms() - t0;
    return NULL;
}

void frame_write_start(frame_write *w)
{
    hold_signals(&w->old_mask);
    w->active = 1;
    /* no thread to be had: the write, here and now */
    w->in_place = pthread_create(&w->thread, NULL, frame_write_main, w) != 0;
    if (w->in_place)
        frame_write_main(w);
}

int frame_write_join(frame_write *w)
{
    if (!w->active)
        return 0;
    if (!w->in_place)
        pthread_join(w->thread, NULL);
    pthread_sigmask(SIG_SETMASK, &w->old_mask, NULL);
    w->active = 0;
    return w->rc;
}

int frame_write_finish(frame_write *w, FILE *stats, progress *prog, unsigned frames_done)
{
    const int was_active = w->active, rc = frame_write_join(w);
    if (rc != 0 || !was_active)
        return rc;
    if (w->o->stats_per_frame)
        stats_write_frame(stats, w->o, &w->stats, w->index, &w->view, w->name, w->ms);
    progress_update(prog, frames_done);
    return 0;
}
