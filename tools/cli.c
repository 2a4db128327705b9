/*
 * cli.c - see cli.h.
 */
#include "cli.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int cli_exit_for(sw_status st)
{
    switch (st) {
    case SW_OK:
        return 0;
    case SW_ERR_FORMAT:
    case SW_ERR_INVALID:
    case SW_ERR_LIMIT:
        return EXIT_DATAERR;
    case SW_ERR_OPEN:
        return EXIT_NOINPUT;
    case SW_ERR_CREATE:
        return EXIT_CANTCREAT;
    case SW_ERR_IO:
        return EXIT_IOERR;
    case SW_ERR_UNSUPPORTED:
        return EXIT_UNAVAILABLE;
    case SW_ERR_NOMEM:
    case SW_ERR_THREAD:
        return EXIT_SOFTWARE;
    }
    return EXIT_SOFTWARE;
}

/* The visible form of the character at p into out (at most 9 bytes and
   a NUL); returns how many bytes of p it took. */
static size_t visible_char(const unsigned char *p, char out[10])
{
    if (*p < 0x20 || *p == 0x7f) {
        snprintf(out, 10, "\\x%02x", *p);
        return 1;
    }
    if (p[0] == 0xc2 && p[1] >= 0x80 && p[1] <= 0x9f) {
        snprintf(out, 10, "\\xc2\\x%02x", p[1]);
        return 2;
    }
    out[0] = (char)*p;
    out[1] = '\0';
    return 1;
}

void cli_put_visible(FILE *f, const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    char one[10];
    while (*p) {
        p += visible_char(p, one);
        fputs(one, f);
    }
}

char *cli_visible(char *out, size_t size, const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    size_t len = 0, n;
    char one[10];
    while (*p) {
        const size_t took = visible_char(p, one);
        n = strlen(one);
        if (len + n >= size)
            break;
        memcpy(out + len, one, n);
        len += n;
        p += took;
    }
    out[len] = '\0';
    return out;
}

void cli_vput_visible(FILE *f, const char *fmt, va_list ap)
{
    char small[1024], *buf = small;
    va_list again;
    int n;
    va_copy(again, ap);
    n = vsnprintf(small, sizeof(small), fmt, ap);
    if (n >= (int)sizeof(small) && (buf = malloc((size_t)n + 1)) != NULL)
        vsnprintf(buf, (size_t)n + 1, fmt, again);
    else if (buf == NULL)
        buf = small; /* cut short rather than lost */
    va_end(again);
    if (n >= 0)
        cli_put_visible(f, buf);
    if (buf != small)
        free(buf);
}

int cli_parse_double(const char *s, double *out)
{
    char *end;
    double v;
    if (*s == '\0' || isspace((unsigned char)*s))
        return 0;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(v))
        return 0;
    *out = v;
    return 1;
}

/* The reason for a failure, into of->error; returns code. */
static int outfile_failed(cli_outfile *of, int code, const char *what, int err)
{
    const char *name = strcmp(of->path, "-") == 0 ? "standard output" : of->path;
    snprintf(of->error, sizeof(of->error), "%s: %s: %s", name, what, strerror(err));
    return code;
}

#ifndef NAME_MAX
#define NAME_MAX 255
#endif
#ifndef PATH_MAX
#define PATH_MAX 4096
#endif

/*
 * The temporary an interrupt removes. SIGINT, SIGTERM or SIGHUP while an
 * output is open (the stats file is open for the whole render) would end
 * the process with the temporary left behind, so a handler removes it and
 * then ends the process by the same signal, its default action restored:
 * the exit status still says "killed by" it. A handler may touch only
 * async-signal-safe state, hence the static copy of the name and a
 * sig_atomic_t saying whether it is live.
 */
static char pending_name[PATH_MAX];
static volatile sig_atomic_t pending;

static void interrupted(int sig)
{
    const int saved = errno;
    if (pending)
        unlink(pending_name);
    /* SA_RESETHAND restored the default; blocked until the handler
       returns, the signal is then taken by it */
    raise(sig);
    errno = saved;
}

/* Register tmp for removal by an interrupt, installing the handler on the
   first call. A signal the process was started ignoring (nohup, a
   background job) stays ignored. */
static void pending_set(const char *tmp)
{
    static const int signals[] = {SIGINT, SIGTERM, SIGHUP};
    static int installed;
    const size_t n = strlen(tmp);
    size_t i;

    pending = 0;
    if (n >= sizeof(pending_name))
        return;
    memcpy(pending_name, tmp, n + 1);
    pending = 1;
    if (installed)
        return;
    installed = 1;
    for (i = 0; i < sizeof(signals) / sizeof(signals[0]); i++) {
        struct sigaction now, sa;
        if (sigaction(signals[i], NULL, &now) != 0 || now.sa_handler == SIG_IGN)
            continue;
        memset(&sa, 0, sizeof(sa));
        sa.sa_handler = interrupted;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_RESETHAND;
        sigaction(signals[i], &sa, NULL);
    }
}

/* The bytes of path the temporary keeps before its suffix: all, unless
   the last component would pass NAME_MAX with it (a target of 249 to 255
   bytes could not be written); then that component is cut, back to the
   start of a UTF-8 character. The library's image writers cut theirs the
   same way (src/outfile.c). */
static size_t tmp_prefix(const char *path, size_t suffix)
{
    const char *slash = strrchr(path, '/');
    const size_t dir = slash != NULL ? (size_t)(slash + 1 - path) : 0;
    size_t keep = strlen(path) - dir;
    if (keep + suffix > NAME_MAX) {
        keep = NAME_MAX - suffix;
        while (keep > 0 && ((unsigned char)path[dir + keep] & 0xC0) == 0x80)
            keep--;
    }
    return dir + keep;
}

int cli_outfile_open(const char *path, cli_outfile *of)
{
    static const char suffix[] = ".XXXXXX";
    const size_t n = tmp_prefix(path, sizeof(suffix) - 1);
    struct stat sb;
    mode_t mask;
    int fd, err;

    memset(of, 0, sizeof(*of));
    of->path = path;
    if (strcmp(path, "-") == 0) {
        of->f = stdout;
        return 0;
    }
    if (stat(path, &sb) == 0 && !S_ISREG(sb.st_mode)) {
        /* a rename would replace the node itself: write it as it is */
        if (S_ISDIR(sb.st_mode))
            return outfile_failed(of, EXIT_CANTCREAT, "cannot create", EISDIR);
        fd = open(path, O_WRONLY | O_NOCTTY | O_CLOEXEC);
        if (fd < 0 || (of->f = fdopen(fd, "w")) == NULL) {
            err = errno;
            if (fd >= 0)
                close(fd);
            return outfile_failed(of, EXIT_CANTCREAT, "cannot open", err);
        }
        return 0;
    }
    of->tmp = malloc(n + sizeof(suffix));
    if (of->tmp == NULL)
        return outfile_failed(of, EXIT_SOFTWARE, "cannot create", ENOMEM);
    memcpy(of->tmp, path, n);
    memcpy(of->tmp + n, suffix, sizeof(suffix));
    fd = mkstemp(of->tmp);
    if (fd < 0 || (of->f = fdopen(fd, "w")) == NULL) {
        err = errno;
        if (fd >= 0) {
            close(fd);
            unlink(of->tmp);
        }
        free(of->tmp);
        of->tmp = NULL;
        return outfile_failed(of, EXIT_CANTCREAT, "cannot create", err);
    }
    pending_set(of->tmp);
    /* mkstemp makes 0600; the file gets the mode a new file would */
    mask = umask(0);
    umask(mask);
    (void)fchmod(fd, 0666 & ~mask);
    return 0;
}

/* Make the rename into path's folder durable, as the library's image
   writers do (src/outfile.c): best effort, the file is whole already. */
static void sync_folder(const char *path)
{
    const char *slash = strrchr(path, '/');
    char dir[PATH_MAX];
    int fd;
    if (slash == NULL) {
        dir[0] = '.';
        dir[1] = '\0';
    } else {
        const size_t n = slash == path ? 1 : (size_t)(slash - path);
        if (n >= sizeof(dir))
            return;
        memcpy(dir, path, n);
        dir[n] = '\0';
    }
    fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
}

int cli_outfile_commit(cli_outfile *of)
{
    int ok, err, rc = 0;

    if (of->f == stdout) {
        of->f = NULL;
        if (fflush(stdout) != 0)
            return outfile_failed(of, EXIT_IOERR, "write failed", errno);
        return 0;
    }
    ok = fflush(of->f) == 0 && !ferror(of->f);
    err = errno;
    /* the data reaches the disk before the name does (src/outfile.c) */
    if (ok && of->tmp != NULL && !of->no_sync && fsync(fileno(of->f)) != 0) {
        ok = 0;
        err = errno;
    }
    if (fclose(of->f) != 0 && ok) {
        ok = 0;
        err = errno;
    }
    of->f = NULL;
    if (!ok)
        rc = outfile_failed(of, EXIT_IOERR, "write failed", err);
    else if (of->tmp != NULL && rename(of->tmp, of->path) != 0)
        rc = outfile_failed(of, EXIT_CANTCREAT, "cannot create", errno);
    else if (of->tmp != NULL && !of->no_sync)
        sync_folder(of->path);
    if (rc != 0 && of->tmp != NULL)
        unlink(of->tmp);
    /* after the rename or the unlink: an interrupt before them still
       removes the temporary, one after finds no such name */
    if (of->tmp != NULL)
        pending = 0;
    free(of->tmp);
    of->tmp = NULL;
    return rc;
}

void cli_outfile_abandon(cli_outfile *of)
{
    if (of->f != NULL && of->f != stdout)
        fclose(of->f);
    of->f = NULL;
    if (of->tmp != NULL) {
        unlink(of->tmp);
        pending = 0;
    }
    free(of->tmp);
    of->tmp = NULL;
}
