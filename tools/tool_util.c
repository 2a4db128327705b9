/*
 * tool_util.c - helpers shared by the measuring tools (tool_util.h).
 */
#include "tool_util.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

const char *tool_name = "tool";

double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

void die(const char *fmt, ...)
{
    va_list ap;
    fflush(stdout);
    fprintf(stderr, "%s: ", tool_name);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    exit(70);
}

void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    if (p == NULL)
        die("out of memory");
    return p;
}

void *xcalloc(size_t n, size_t size)
{
    void *p = calloc(n ? n : 1, size ? size : 1);
    if (p == NULL)
        die("out of memory");
    return p;
}

void mkdir_p(const char *dir)
{
    char buf[4096];
    size_t i, n = strlen(dir);
    if (n >= sizeof(buf))
        die("output folder name too long: %s", dir);
    memcpy(buf, dir, n + 1);
    for (i = 1; i <= n; i++)
        if (buf[i] == '/' || buf[i] == '\0') {
            char c = buf[i];
            buf[i] = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST)
                die("cannot create folder %s", buf);
            buf[i] = c;
        }
}

int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

uint8_t *load_brainsmall(uint32_t dims[3])
{
    FILE *f = fopen(BRAIN_PATH, "rb");
    size_t n = 128u * 128u * 84u;
    uint8_t *v;
    if (f == NULL)
        die("cannot open %s (Debian package libvolpack1-dev)", BRAIN_PATH);
    v = xmalloc(n);
    if (fseek(f, 62, SEEK_SET) != 0 || fread(v, 1, n, f) != n)
        die("cannot read %s", BRAIN_PATH);
    fclose(f);
    dims[0] = 128;
    dims[1] = 128;
    dims[2] = 84;
    return v;
}
