/*
 * shearwarp_pattern.c - the output name of an animation's frames: a
 * pattern with one integer conversion, checked and then formatted by
 * hand, so that the user's text is never a printf format.
 */
#include <string.h>

#include "shearwarp_cli.h"

/* Accept exactly one %d, %i or %u with flags from "-+ 0" and a width;
   "%%" is a literal percent sign. Anything else could read arguments
   that are not there, so it is refused. */
int pattern_parse(const char *s, pattern *p, const char **why)
{
    const char *c;
    int found = 0;
    memset(p, 0, sizeof(*p));
    for (c = s; *c; c++) {
        size_t nf = 0;
        if (*c != '%')
            continue;
        if (c[1] == '%') {
            c++;
            continue;
        }
        c++;
        while (*c && strchr("-+ 0", *c) != NULL) {
            if (nf < sizeof(p->flags) - 1 && strchr(p->flags, *c) == NULL)
                p->flags[nf++] = *c;
            c++;
        }
        while (*c >= '0' && *c <= '9') {
            p->width = p->width * 10 + (unsigned)(*c - '0');
            if (p->width > 64) {
                *why = "the field width is above 64";
                return 0;
            }
            c++;
        }
        if (*c != 'd' && *c != 'i' && *c != 'u') {
            *why = "only %d, %i or %u (with flags -+0 or space and a width) "
                   "may appear";
            return 0;
        }
        if (found++) {
            *why = "it has more than one conversion";
            return 0;
        }
        p->conv = *c;
    }
    if (!found) {
        *why = "it has no integer conversion such as %04d";
        return 0;
    }
    return 1;
}

/* The name of frame i: the pattern formatted by hand, so that the user's
   text is never a printf format. */
int pattern_format(const char *s, const pattern *p, unsigned i, char *out, size_t size)
{
    char digits[32], field[128];
    const char *sign = "";
    size_t o = 0, nd, len, pad;
    const char *c;
    int left = strchr(p->flags, '-') != NULL;
    int zero = !left && strchr(p->flags, '0') != NULL;

    if (p->conv != 'u') {
        if (strchr(p->flags, '+'))
            sign = "+";
        else if (strchr(p->flags, ' '))
            sign = " ";
    }
    nd = (size_t)snprintf(digits, sizeof(digits), "%u", i);
    len = strlen(sign) + nd;
    pad = p->width > len ? p->width - len : 0;
    if (left)
        snprintf(field, sizeof(field), "%s%s%*s", sign, digits, (int)pad, "");
    else if (zero)
        snprintf(field, sizeof(field), "%s%.*s%s", sign, (int)pad,
                 "0000000000000000000000000000000000000000000000000000000000000000", digits);
    else
        snprintf(field, sizeof(field), "%*s%s%s", (int)pad, "", sign, digits);

    for (c = s; *c; c++) {
        const char *piece = c;
        size_t n = 1;
        if (*c == '%' && c[1] == '%') {
            c++;
        } else if (*c == '%') {
            while (*c != 'd' && *c != 'i' && *c != 'u')
                c++;
            piece = field;
            n = strlen(field);
        }
        if (o + n >= size)
            return 0;
        memcpy(out + o, piece, n);
        o += n;
    }
    out[o] = '\0';
    return 1;
}
