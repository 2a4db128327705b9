/*
 * cli.c - see cli.h.
 */
#include "cli.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>

int cli_exit_for(sw_status st)
{
    switch (st) {
    case SW_OK: return 0;
    case SW_ERR_FORMAT:
    case SW_ERR_INVALID:
    case SW_ERR_LIMIT: return EXIT_DATAERR;
    case SW_ERR_OPEN: return EXIT_NOINPUT;
    case SW_ERR_CREATE: return EXIT_CANTCREAT;
    case SW_ERR_IO: return EXIT_IOERR;
    case SW_ERR_NOMEM:
    case SW_ERR_UNSUPPORTED:
    case SW_ERR_THREAD: return EXIT_SOFTWARE;
    }
    return EXIT_SOFTWARE;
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
