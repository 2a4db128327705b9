/*
 * cli_run.h - what the suites of the shearwarp program (test_cli*.c)
 * share: running it as a user would, checking its one-line errors, and
 * reading the pictures it writes. The binary is $SW_BUILD/shearwarp
 * (SW_BUILD defaults to "build").
 */
#ifndef SW_CLI_RUN_H
#define SW_CLI_RUN_H

#include <stddef.h>
#include <stdint.h>

typedef struct cli_result {
    int status;
    char *out, *err; /* malloc'ed, NUL-terminated */
} cli_result;

/* Run shearwarp with up to 31 arguments, NULL-terminated. */
cli_result cli_run(const char *first, ...);
void cli_done(cli_result *r);
/* An error is one line starting "shearwarp: " that contains want. */
void cli_assert_error(const cli_result *r, int status, const char *want);

/* cmocka set-up and tear-down: *state is a fresh scratch folder. */
int cli_setup(void **state);
int cli_teardown(void **state);

/* The pixels of a PNG as 8-bit RGBA (malloc'ed), *n their bytes. */
uint8_t *cli_png_pixels(const char *path, size_t *n);
/* Whether two PNGs of one size hold the same pixels. */
int cli_same_pixels(const char *a, const char *b);
/* path is a PNG of w x h pixels, or the test fails. */
void cli_check_png_size(const char *path, uint32_t w, uint32_t h);
/* The whole file, or the test fails. */
char *cli_read_bytes(const char *path, size_t *len);
/* Whether want occurs in the len bytes of data. */
int cli_contains(const char *data, size_t len, const char *want);

#endif
