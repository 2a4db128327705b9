/*
 * cli.h - what the command-line tools (shearwarp, rulerdump) share: the
 * sysexits(3) exit codes, a library status's exit code, strict parsing of
 * a number given as an option's value.
 */
#ifndef SW_CLI_H
#define SW_CLI_H

#include <stdarg.h>
#include <stdio.h>

#include "shearwarp.h"

/* sysexits(3) values, spelled out to need no non-standard header. */
enum {
    EXIT_USAGE = 64,
    EXIT_DATAERR = 65,
    EXIT_NOINPUT = 66,
    EXIT_UNAVAILABLE = 69,
    EXIT_SOFTWARE = 70,
    EXIT_CANTCREAT = 73,
    EXIT_IOERR = 74
};

/* Write s to f with what a terminal would act on made visible: the C0
   controls (escape, bell, carriage return, newline...), DEL and the C1
   controls in their UTF-8 form become \xHH, so a name or header field
   from a file cannot retitle the window, clear the screen or fake a line
   of output. Other bytes, UTF-8 text included, go out as they are. */
void cli_put_visible(FILE *f, const char *s);

/* The same into out (size > 0 bytes, NUL-terminated, cut short before
   an escape that would not fit); returns out. */
char *cli_visible(char *out, size_t size, const char *s);

/* cli_put_visible of a message formatted as by vfprintf. */
void cli_vput_visible(FILE *f, const char *fmt, va_list ap);

/* The exit code for a library failure: bad data 65, a missing input 66,
   a valid request this build cannot serve (a feature of a file it does
   not read, an instruction set the CPU lacks) 69, an output not made 73,
   I/O 74, the rest 70. */
int cli_exit_for(sw_status st);

/* A text output file (the CLI's --stats) under the rule the library's
   image writers keep: a regular file or a missing name is written as
   PATH.XXXXXX (its last component cut short where it would pass NAME_MAX)
   and renamed over PATH only when complete; a name that exists
   and is not a regular file (a device such as /dev/null, a FIFO) is opened
   and written as it is, never replaced; "-" is standard output. SIGINT,
   SIGTERM or SIGHUP while a temporary is open removes it before the
   signal ends the process as it would have (one output at a time: the
   one opened last). */
typedef struct cli_outfile {
    const char *path; /* borrowed from the caller */
    FILE *f;          /* NULL once committed or abandoned */
    char *tmp;        /* the temporary's name; NULL when written in place */
    char error[512];  /* why open or commit failed, naming the path */
    int no_sync;      /* set after open: commit skips the fsyncs */
} cli_outfile;

/* Open of for writing: 0, or the exit code with the reason in of->error,
   and nothing left behind. Call it while the process has one thread: the
   new file's mode is taken from the umask, which can only be read by
   setting it. */
int cli_outfile_open(const char *path, cli_outfile *of);
/* Flush and close, then rename into place: 0, or the exit code with the
   reason in of->error (the temporary removed). */
int cli_outfile_commit(cli_outfile *of);
/* Close and remove the temporary; harmless on a finished or zeroed of. */
void cli_outfile_abandon(cli_outfile *of);

/* s, all of it, as a finite number (no leading space, nothing after);
   returns 0 and leaves *out otherwise. */
int cli_parse_double(const char *s, double *out);

#endif
