/*
 * lex.h - strict pieces for the header and table parsers: lines and
 * tokens of a buffer that need not end in NUL, and numbers that are
 * exactly what they look like. Internal.
 *
 * A number is refused unless the whole token is the number: no sign on a
 * count, no spaces, no trailing text, no value out of range, and no float
 * that is NaN or infinite. Every function reads only [s, s + len).
 */
#ifndef SW_LEX_H
#define SW_LEX_H

#include <stddef.h>
#include <stdint.h>

typedef struct lex_span {
    const char *s;
    size_t len;
} lex_span;

#define LEX_SHOW 48 /* a token shown in a message, cut to this */

/* The next line of buf from *pos: without its '\n' or a final '\r';
 *pos moves past the '\n'. Returns 0 when *pos is at the end. */
int lex_line(const char *buf, size_t len, size_t *pos, lex_span *line);
lex_span lex_trim(lex_span s);
/* The next token separated by spaces or tabs; 0 when none is left. */
int lex_token(lex_span *rest, lex_span *tok);
/* Number of tokens in s. */
size_t lex_count(lex_span s);
int lex_is(lex_span s, const char *word);  /* exact                     */
int lex_iis(lex_span s, const char *word); /* ASCII case-insensitive    */
/* Split "key<sep>value" at the first sep; both parts trimmed. */
int lex_split(lex_span s, const char *sep, lex_span *key, lex_span *value);

/* Plain decimal digits, at most max. */
int lex_u64(lex_span t, uint64_t max, uint64_t *out);
/* A finite decimal float ("nan", "inf", hex floats refused). */
int lex_double(lex_span t, double *out);
/* The length of a UTF-8 byte-order mark at the start of buf: 3, or 0
   when there is none. Editors on some systems write one before text. */
size_t lex_bom(const char *buf, size_t len);

/* The token as a printable C string for messages (others become '?'). */
const char *lex_show(lex_span t, char buf[LEX_SHOW]);

#endif /* SW_LEX_H */
