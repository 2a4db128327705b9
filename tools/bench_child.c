/*
 * bench_child.c - peak memory, measured in a forked child per renderer,
 * which starts from the loaded 8-bit volume and reports how far its
 * resident set rose above that (VmHWM after resetting it through
 * /proc/self/clear_refs).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench.h"
#include "tool_util.h"

static long status_kb(const char *field)
{
    char line[256];
    size_t n = strlen(field);
    long kb = -1;
    FILE *f = fopen("/proc/self/status", "r");
    if (f == NULL)
        return -1;
    while (fgets(line, sizeof(line), f) != NULL)
        if (strncmp(line, field, n) == 0 && line[n] == ':') {
            kb = strtol(line + n + 1, NULL, 10);
            break;
        }
    fclose(f);
    return kb;
}

child_report child_measure(int kind, unsigned threads, const volume *v, const bench_look *l,
                           uint32_t w, uint32_t h)
{
    child_report rep;
    int fd[2], status;
    pid_t pid;

    memset(&rep, 0, sizeof(rep));
    fflush(NULL);
    if (pipe(fd) != 0)
        return rep;
    pid = fork();
    if (pid < 0) {
        close(fd[0]);
        close(fd[1]);
        return rep;
    }
    if (pid == 0) {
        child_report c;
        FILE *cr = fopen("/proc/self/clear_refs", "w");
        long base;
        uint8_t *rgba = xmalloc((size_t)w * h * 4), *rgb = xmalloc((size_t)w * h * 3);

        memset(&c, 0, sizeof(c));
        close(fd[0]);
        /* "5" resets the peak resident set to the current one. */
        c.exact = cr != NULL && fputs("5", cr) >= 0 && fclose(cr) == 0;
        if (cr != NULL && !c.exact)
            cr = NULL;
        base = status_kb("VmRSS");
        if (kind == CHILD_VOLPACK) {
            bench_vp *vp;
            char err[256];
            double nm, cm;
            if (bench_vp_create(v->data, v->dims, l, w, h, &vp, &nm, &cm, err, sizeof(err)) !=
                0)
                _exit(1);
            side_vp_frame(vp, 30.0, 20.0, w, h, rgb, rgba);
            bench_vp_destroy(vp); /* the peak is kept */
        } else {
            side_sw s;
            side_options o;
            side_sw_options(l, threads, SW_COMPOSITE_RULER, &o);
            side_sw_init(&s, v, l);
            side_sw_prep(&s, &o);
            side_sw_frame(&s, 30.0, 20.0, w, h, rgba);
            side_sw_free(&s);
        }
        if (c.exact) {
            c.peak_mb = (status_kb("VmHWM") - base) / 1024.0;
        } else {
            struct rusage ru;
            getrusage(RUSAGE_SELF, &ru);
            c.peak_mb = (ru.ru_maxrss - base) / 1024.0;
        }
        c.ok = 1;
        if (write(fd[1], &c, sizeof(c)) != (ssize_t)sizeof(c))
            _exit(1);
        _exit(0);
    }
    close(fd[1]);
    if (read(fd[0], &rep, sizeof(rep)) != (ssize_t)sizeof(rep))
        memset(&rep, 0, sizeof(rep));
    close(fd[0]);
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    return rep;
}
