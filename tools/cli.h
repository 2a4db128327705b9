/*
 * cli.h - what the command-line tools (shearwarp, rulerdump) share: the
 * sysexits(3) exit codes, a library status's exit code, strict parsing of
 * a number given as an option's value.
 */
#ifndef SW_CLI_H
#define SW_CLI_H

#include "shearwarp.h"

/* sysexits(3) values, spelled out to need no non-standard header. */
enum {
    EXIT_USAGE = 64,
    EXIT_DATAERR = 65,
    EXIT_NOINPUT = 66,
    EXIT_SOFTWARE = 70,
    EXIT_CANTCREAT = 73,
    EXIT_IOERR = 74
};

/* The exit code for a library failure: bad data 65, a missing input 66,
   an output not made 73, I/O 74, the rest 70. */
int cli_exit_for(sw_status st);

/* s, all of it, as a finite number (no leading space, nothing after);
   returns 0 and leaves *out otherwise. */
int cli_parse_double(const char *s, double *out);

#endif
