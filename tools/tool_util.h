/*
 * tool_util.h - the small helpers bench and quality share: a clock, a fatal
 * error, allocation that cannot fail, a folder made with its parents.
 */
#ifndef SW_TOOL_UTIL_H
#define SW_TOOL_UTIL_H

#include <stddef.h>

/* The program's name for messages ("bench", "quality"); set by main. */
extern const char *tool_name;

double now_ms(void);
/* "NAME: message" on standard error (standard output flushed first), exit 70. */
__attribute__((format(printf, 1, 2), noreturn)) void die(const char *fmt, ...);
void *xmalloc(size_t n);
void *xcalloc(size_t n, size_t size);
/* mkdir -p: dies if a folder cannot be made. */
void mkdir_p(const char *dir);

#endif
