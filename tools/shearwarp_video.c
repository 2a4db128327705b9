/*
 * shearwarp_video.c - -o NAME.mp4 or NAME.webm: the frames piped to
 * ffmpeg as raw RGB, so that a turntable becomes a video with no images
 * written on the way.
 *
 *   shearwarp --(frames)--> pipe --> ffmpeg -f rawvideo -pix_fmt rgb24
 *             -s WxH -r 24 -i - ... -f mp4 NAME.mp4.XXXXXX --rename--> NAME.mp4
 *
 * ffmpeg writes a temporary beside the output, renamed over it only when
 * ffmpeg exits with 0 after the last frame, so a failed or interrupted
 * encode leaves nothing (the images' rule). Its messages go to an
 * unlinked temporary file, not a pipe, so that ffmpeg never blocks on
 * them while this program blocks writing frames; they are shown when it
 * fails. SIGPIPE is ignored while the video is open: ffmpeg dying shows as
 * a failed write (EPIPE), then its own words. SIGINT, SIGTERM and SIGHUP
 * kill ffmpeg, wait for it, remove the temporary and then go on to the
 * handler before (the stats file's, tools/cli.c), which ends the process
 * by the signal.
 */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "shearwarp_cli.h"

#ifndef PATH_MAX
#define PATH_MAX 4096
#endif

#define VIDEO_FPS "24" /* the rate the PNG sequence's ffmpeg hint uses */

struct video_out {
    sw_context *ctx; /* the writer thread's: one frame at a time */
    pid_t pid;       /* ffmpeg, or 0 once waited for             */
    int fd;          /* the pipe to its standard input, or -1    */
    FILE *messages;  /* its standard error                       */
    char tmp[PATH_MAX], path[PATH_MAX];
    uint8_t *rgb; /* one frame, 3 bytes a pixel */
    size_t rgb_size;
    double background[3];
    int finished;
    int in_place; /* a device or FIFO: ffmpeg writes it, no temporary */
};

/* ---- interrupts --------------------------------------------------------- */

static const int video_signals[] = {SIGINT, SIGTERM, SIGHUP};
static struct sigaction video_before[3];
static volatile sig_atomic_t video_live; /* video_tmp holds a name to remove */
static char video_tmp[PATH_MAX];
static volatile pid_t video_pid;

static void video_interrupted(int sig)
{
    const int saved = errno;
    size_t i;
    if (video_live) {
        /* ffmpeg first, and for good: one still starting up would create
           the temporary again when it opens its output */
        if (video_pid > 0 && kill(video_pid, SIGKILL) == 0)
            while (waitpid(video_pid, NULL, 0) < 0 && errno == EINTR)
                ;
        unlink(video_tmp);
    }
    for (i = 0; i < 3; i++)
        if (video_signals[i] == sig && video_before[i].sa_handler != SIG_DFL &&
            video_before[i].sa_handler != SIG_IGN) {
            video_before[i].sa_handler(sig); /* removes its own, raises sig */
            errno = saved;
            return;
        }
    /* SA_RESETHAND restored the default: the signal ends the process once
       this handler returns */
    raise(sig);
    errno = saved;
}

static void video_guard(const char *tmp)
{
    size_t i;
    memcpy(video_tmp, tmp, strlen(tmp) + 1);
    video_live = 1;
    for (i = 0; i < 3; i++) {
        struct sigaction sa;
        if (sigaction(video_signals[i], NULL, &video_before[i]) != 0 ||
            video_before[i].sa_handler == SIG_IGN)
            continue; /* nohup: still ignored */
        memset(&sa, 0, sizeof(sa));
        sa.sa_handler = video_interrupted;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_RESETHAND;
        sigaction(video_signals[i], &sa, NULL);
    }
}

/* ---- ffmpeg --------------------------------------------------------------- */

const char *video_container(const char *name)
{
    const char *base = strrchr(name, '/'), *dot;
    base = base != NULL ? base + 1 : name;
    dot = strrchr(base, '.');
    if (dot != NULL && strcasecmp(dot, ".mp4") == 0)
        return "mp4";
    if (dot != NULL && strcasecmp(dot, ".webm") == 0)
        return "webm";
    return NULL;
}

/* The first executable "ffmpeg" in a folder of PATH, into out. Found
   before fork, so that the child needs only execv. */
static int find_ffmpeg(char *out, size_t size)
{
    const char *path = getenv("PATH"), *p, *end;
    if (path == NULL || *path == '\0')
        path = "/usr/bin:/bin";
    for (p = path;; p = end + 1) {
        int n;
        end = strchr(p, ':');
        if (end == NULL)
            end = p + strlen(p);
        n = snprintf(out, size, "%.*s/ffmpeg", end > p ? (int)(end - p) : 1, end > p ? p : ".");
        if (n > 0 && (size_t)n < size && access(out, X_OK) == 0)
            return 1;
        if (*end == '\0')
            return 0;
    }
}

/* The last lines ffmpeg wrote, said one by one (at most 8). */
static void say_messages(video_out *v)
{
    char line[512], last[8][512];
    unsigned n = 0, i;
    if (v->messages == NULL)
        return;
    rewind(v->messages);
    while (fgets(line, sizeof(line), v->messages) != NULL) {
        line[strcspn(line, "\n")] = '\0';
        if (line[0] != '\0')
            snprintf(last[n++ % 8], sizeof(last[0]), "%s", line);
    }
    for (i = n > 8 ? n - 8 : 0; i < n; i++)
        say("ffmpeg: %s", last[i % 8]);
}

static void video_free(video_out *v)
{
    if (v->messages != NULL)
        fclose(v->messages);
    sw_context_destroy(v->ctx);
    free(v->rgb);
    free(v);
}

/* The child: the pipe as standard input, the messages as standard error,
   the signals as a fresh program has them. Only async-signal-safe calls. */
static void exec_ffmpeg(const char *exe, char *const argv[], int in, int err)
{
    sigset_t none;
    if (dup2(in, 0) < 0 || dup2(err, 2) < 0)
        _exit(127);
    signal(SIGPIPE, SIG_DFL);
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, NULL);
    execv(exe, argv);
    _exit(127);
}

int video_open(const options *o, video_out **out)
{
    const char *container = video_container(o->output);
    const int webm = strcmp(container, "webm") == 0;
    char exe[PATH_MAX], size[32];
    char *argv[40];
    int pipefd[2], fd, argc = 0;
    size_t pixels;
    struct stat sb;
    mode_t mask;
    video_out *v;

    *out = NULL;
    if (!find_ffmpeg(exe, sizeof(exe))) {
        say("%s: a video needs ffmpeg, which is not on the PATH (Debian package ffmpeg: "
            "apt-get install ffmpeg), or write images: -o NAME_%%04d.png",
            o->output);
        return EXIT_SOFTWARE;
    }
    v = calloc(1, sizeof(*v));
    pixels = (size_t)o->width * o->height; /* <= 2^28 */
    if (v == NULL || (v->rgb = malloc(pixels * 3)) == NULL ||
        sw_context_create(&cli_allocator, &v->ctx) != SW_OK) {
        say("out of memory for a %ux%u video", (unsigned)o->width, (unsigned)o->height);
        if (v != NULL)
            video_free(v);
        return EXIT_SOFTWARE;
    }
    v->rgb_size = pixels * 3;
    v->fd = -1;
    memcpy(v->background, o->render.background, sizeof(v->background));
    if (snprintf(v->path, sizeof(v->path), "%s", o->output) >= (int)sizeof(v->path) ||
        snprintf(v->tmp, sizeof(v->tmp), "%s.XXXXXX", o->output) >= (int)sizeof(v->tmp)) {
        say("%s: name too long", o->output);
        video_free(v);
        return EXIT_USAGE;
    }
    if (stat(o->output, &sb) == 0 && !S_ISREG(sb.st_mode)) {
        /* as for images (src/outfile.c): a rename would replace the node */
        if (S_ISDIR(sb.st_mode)) {
            say("%s: cannot create: %s", o->output, strerror(EISDIR));
            video_free(v);
            return EXIT_CANTCREAT;
        }
        v->in_place = 1;
        memcpy(v->tmp, v->path, sizeof(v->tmp));
    }
    fd = v->in_place ? -1 : mkstemp(v->tmp);
    if (fd < 0 && !v->in_place) {
        say("%s: cannot create: %s", o->output, strerror(errno));
        video_free(v);
        return EXIT_CANTCREAT;
    }
    /* mkstemp makes 0600; the video gets the mode a new file would (the
       process has one thread yet: the umask is read by setting it) */
    mask = umask(0);
    umask(mask);
    if (fd >= 0) {
        (void)fchmod(fd, 0666 & ~mask);
        close(fd);
        video_guard(v->tmp);
    }
    v->messages = tmpfile();
    if (v->messages == NULL || pipe(pipefd) != 0) {
        say("%s: cannot start ffmpeg: %s", o->output, strerror(errno));
        video_abandon(v);
        return EXIT_SOFTWARE;
    }
    /* the write end only here: ffmpeg sees the end of its input when this
       program closes it */
    fcntl(pipefd[1], F_SETFD, FD_CLOEXEC);
    snprintf(size, sizeof(size), "%ux%u", (unsigned)o->width, (unsigned)o->height);
    argv[argc++] = "ffmpeg";
    argv[argc++] = "-hide_banner";
    argv[argc++] = "-loglevel";
    argv[argc++] = "error";
    argv[argc++] = "-y";
    argv[argc++] = "-f";
    argv[argc++] = "rawvideo";
    argv[argc++] = "-pix_fmt";
    argv[argc++] = "rgb24";
    argv[argc++] = "-s";
    argv[argc++] = size;
    argv[argc++] = "-r";
    argv[argc++] = VIDEO_FPS;
    argv[argc++] = "-i";
    argv[argc++] = "-";
    /* 4:2:0 wants even sides: an odd one gets a last row or column */
    argv[argc++] = "-vf";
    argv[argc++] = "pad=ceil(iw/2)*2:ceil(ih/2)*2";
    argv[argc++] = "-pix_fmt";
    argv[argc++] = "yuv420p";
    argv[argc++] = "-c:v";
    if (webm) {
        argv[argc++] = "libvpx-vp9";
        argv[argc++] = "-crf";
        argv[argc++] = "30";
        argv[argc++] = "-b:v";
        argv[argc++] = "0";
        argv[argc++] = "-row-mt";
        argv[argc++] = "1";
    } else {
        argv[argc++] = "libx264";
        argv[argc++] = "-crf";
        argv[argc++] = "18";
        argv[argc++] = "-movflags";
        argv[argc++] = "+faststart";
    }
    argv[argc++] = "-f";
    argv[argc++] = (char *)container;
    argv[argc++] = v->tmp;
    argv[argc] = NULL;
    signal(SIGPIPE, SIG_IGN);
    v->pid = fork();
    if (v->pid == 0)
        exec_ffmpeg(exe, argv, pipefd[0], fileno(v->messages));
    close(pipefd[0]);
    if (v->pid < 0) {
        v->pid = 0;
        close(pipefd[1]);
        say("%s: cannot start ffmpeg: %s", o->output, strerror(errno));
        video_abandon(v);
        return EXIT_SOFTWARE;
    }
    video_pid = v->pid;
    v->fd = pipefd[1];
    *out = v;
    return 0;
}

/* Wait for ffmpeg; its exit status, or -1 when it did not exit by itself. */
static int reap(video_out *v)
{
    int status;
    pid_t r;
    if (v->pid == 0)
        return -1;
    do
        r = waitpid(v->pid, &status, 0);
    while (r < 0 && errno == EINTR);
    v->pid = 0;
    video_pid = 0;
    if (r < 0 || !WIFEXITED(status))
        return -1;
    return WEXITSTATUS(status);
}

/* ffmpeg is gone or broken: its reasons, and the run's failure. */
static int ffmpeg_failed(video_out *v, const char *what)
{
    int code;
    if (v->fd >= 0)
        close(v->fd);
    v->fd = -1;
    code = reap(v);
    if (code == 127)
        say("%s: ffmpeg could not be started", v->path);
    else if (code >= 0)
        say("%s: %s: ffmpeg exited with status %d", v->path, what, code);
    else
        say("%s: %s: ffmpeg was killed", v->path, what);
    say_messages(v);
    return EXIT_SOFTWARE;
}

int video_write(video_out *v, const sw_frame *frame)
{
    sw_status st =
        sw_frame_to_rgb8(v->ctx, frame, v->background, v->rgb, (size_t)frame->width * 3);
    size_t done = 0, n = (size_t)frame->width * 3 * frame->height;
    if (st != SW_OK)
        return fail_lib(v->ctx, st);
    if (v->fd < 0 || n > v->rgb_size)
        return EXIT_SOFTWARE;
    while (done < n) {
        ssize_t w = write(v->fd, v->rgb + done, n - done);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return ffmpeg_failed(v, errno == EPIPE ? "the frames' pipe closed"
                                                   : "writing the frames failed");
        done += (size_t)w;
    }
    return 0;
}

int video_finish(video_out *v)
{
    int code;
    if (v->fd < 0)
        return EXIT_SOFTWARE;
    close(v->fd);
    v->fd = -1;
    code = reap(v);
    if (code != 0) {
        if (code >= 0)
            say("%s: ffmpeg exited with status %d", v->path, code);
        else
            say("%s: ffmpeg was killed", v->path);
        say_messages(v);
        return EXIT_SOFTWARE;
    }
    if (!v->in_place && rename(v->tmp, v->path) != 0) {
        say("%s: cannot create: %s", v->path, strerror(errno));
        return EXIT_CANTCREAT;
    }
    video_live = 0; /* after the rename: an interrupt before it still removes */
    v->finished = 1;
    return 0;
}

void video_abandon(video_out *v)
{
    if (v == NULL)
        return;
    if (v->fd >= 0)
        close(v->fd);
    v->fd = -1;
    if (v->pid > 0) {
        kill(v->pid, SIGTERM);
        reap(v);
    }
    if (!v->finished && !v->in_place) {
        unlink(v->tmp);
        video_live = 0;
    }
    video_free(v);
}
