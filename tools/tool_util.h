/*
 * tool_util.h - the small helpers bench and quality share: a clock, a fatal
 * error, allocation that cannot fail, a folder made with its parents, an
 * order for qsort and VolPack's brainsmall volume.
 */
#ifndef SW_TOOL_UTIL_H
#define SW_TOOL_UTIL_H

#include <stddef.h>
#include <stdint.h>

/* The program's name for messages ("bench", "quality"); set by main. */
extern const char *tool_name;

double now_ms(void);
/* "NAME: message" on standard error (standard output flushed first), exit 70. */
__attribute__((format(printf, 1, 2), noreturn)) void die(const char *fmt, ...);
void *xmalloc(size_t n);
void *xcalloc(size_t n, size_t size);
/* mkdir -p: dies if a folder cannot be made. */
void mkdir_p(const char *dir);
/* qsort's comparison of two doubles, ascending. */
int cmp_double(const void *a, const void *b);

/* VolPack's example MRI head, 128x128x84 bytes (Debian libvolpack1-dev). */
#define BRAIN_PATH "/usr/share/doc/libvolpack1-dev/examples/brainsmall.den"
/* The volume, x fastest, its dimensions in dims; dies if it cannot be read. */
uint8_t *load_brainsmall(uint32_t dims[3]);

#endif
