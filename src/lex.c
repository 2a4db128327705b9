/*
 * lex.c - see lex.h.
 */
#include "lex.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int is_blank(char c)
{
    return c == ' ' || c == '\t';
}

int lex_line(const char *buf, size_t len, size_t *pos, lex_span *line)
{
    size_t i = *pos, start = i;
    if (i >= len)
        return 0;
    while (i < len && buf[i] != '\n')
        i++;
    line->s = buf + start;
    line->len = i - start;
    if (line->len > 0 && line->s[line->len - 1] == '\r')
        line->len--;
    *pos = i < len ? i + 1 : i;
    return 1;
}

lex_span lex_trim(lex_span s)
{
    while (s.len > 0 && (is_blank(s.s[0]) || s.s[0] == '\r')) {
        s.s++;
        s.len--;
    }
    while (s.len > 0 && (is_blank(s.s[s.len - 1]) || s.s[s.len - 1] == '\r'))
        s.len--;
    return s;
}

int lex_token(lex_span *rest, lex_span *tok)
{
    size_t i = 0, start;
    while (i < rest->len && is_blank(rest->s[i]))
        i++;
    if (i == rest->len) {
        rest->s += i;
        rest->len = 0;
        return 0;
    }
    start = i;
    while (i < rest->len && !is_blank(rest->s[i]))
        i++;
    tok->s = rest->s + start;
    tok->len = i - start;
    rest->s += i;
    rest->len -= i;
    return 1;
}

size_t lex_count(lex_span s)
{
    lex_span t;
    size_t n = 0;
    while (lex_token(&s, &t))
        n++;
    return n;
}

int lex_is(lex_span s, const char *word)
{
    return s.len == strlen(word) && memcmp(s.s, word, s.len) == 0;
}

int lex_iis(lex_span s, const char *word)
{
    size_t i;
    if (s.len != strlen(word))
        return 0;
    for (i = 0; i < s.len; i++) {
        char a = s.s[i], b = word[i];
        if (a >= 'A' && a <= 'Z')
            a = (char)(a - 'A' + 'a');
        if (b >= 'A' && b <= 'Z')
            b = (char)(b - 'A' + 'a');
        if (a != b)
            return 0;
    }
    return 1;
}

int lex_split(lex_span s, const char *sep, lex_span *key, lex_span *value)
{
    size_t n = strlen(sep), i;
    if (n == 0 || s.len < n)
        return 0;
    for (i = 0; i + n <= s.len; i++) {
        if (memcmp(s.s + i, sep, n) == 0) {
            key->s = s.s;
            key->len = i;
            value->s = s.s + i + n;
            value->len = s.len - i - n;
            *key = lex_trim(*key);
            *value = lex_trim(*value);
            return 1;
        }
    }
    return 0;
}

int lex_u64(lex_span t, uint64_t max, uint64_t *out)
{
    uint64_t v = 0;
    size_t i;
    if (t.len == 0)
        return 0;
    for (i = 0; i < t.len; i++) {
        unsigned d;
        if (t.s[i] < '0' || t.s[i] > '9')
            return 0;
        d = (unsigned)(t.s[i] - '0');
        if (v > (UINT64_MAX - d) / 10)
            return 0;
        v = v * 10 + d;
    }
    if (v > max)
        return 0;
    *out = v;
    return 1;
}

int lex_double(lex_span t, double *out)
{
    char buf[LEX_SHOW + 16];
    char *end;
    double v;
    size_t i;

    if (t.len == 0 || t.len >= sizeof(buf))
        return 0;
    /* Only what a decimal number is made of: this keeps strtod away from
       "nan", "inf", hex floats and locale surprises. */
    for (i = 0; i < t.len; i++)
        if (strchr("0123456789+-.eE", t.s[i]) == NULL || t.s[i] == '\0')
            return 0;
    memcpy(buf, t.s, t.len);
    buf[t.len] = '\0';
    v = strtod(buf, &end);
    if (end != buf + t.len || !isfinite(v))
        return 0;
    *out = v;
    return 1;
}

const char *lex_show(lex_span t, char buf[LEX_SHOW])
{
    size_t n = t.len < LEX_SHOW - 1 ? t.len : LEX_SHOW - 1, i;
    for (i = 0; i < n; i++) {
        unsigned char c = (unsigned char)t.s[i];
        buf[i] = c >= 0x20 && c < 0x7f ? (char)c : '?';
    }
    buf[n] = '\0';
    return buf;
}

size_t lex_bom(const char *buf, size_t len)
{
    return len >= 3 && (unsigned char)buf[0] == 0xef && (unsigned char)buf[1] == 0xbb &&
                   (unsigned char)buf[2] == 0xbf
               ? 3
               : 0;
}
