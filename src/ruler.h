/*
 * ruler.h - the transparency ruler (Wang and Wu, 1995). Internal.
 */
#ifndef SW_RULER_H
#define SW_RULER_H

#include "context.h"

/* Longest ruler: steps are stored in 16 bits. */
#define RULER_MAX_LENGTH 65535u
/* Default precision factor: marks per step of the smallest opacity. */
#define RULER_DEFAULT_PRECISION 16.0

typedef struct ruler {
    double mark;      /* -ln(1 - O0): optical depth of one mark          */
    double base;      /* 1 - O0: transparency of one mark               */
    uint32_t length;  /* L: R[k] = base^k for k < L, 0 (opaque) beyond  */
    float *table;     /* 2L + 2 entries, so R[s + S] needs no bounds test
                         for any s < L and S <= L                        */
} ruler;

/*
 * Build the ruler by the paper's practical method: the base is the largest
 * transparency below 1 (1 - smallest_opacity) raised to 1/precision, so the
 * smallest opacity is `precision` marks. The ruler ends where the
 * accumulated transparency falls to min_transparency (early ray
 * termination); if that would take more than RULER_MAX_LENGTH marks, the
 * marks are widened until it fits.
 */
sw_status ruler_build(sw_context *ctx, ruler *r, double smallest_opacity,
                      double min_transparency, double precision);
void ruler_free(sw_context *ctx, ruler *r);

/* The integer step of an opacity: round(ln(1 - opacity) / ln(base)),
   at least 1 for any opacity > 0 and at most L (opaque in one). */
uint32_t ruler_step(const ruler *r, double opacity);

/* The transparency a real-valued step stands for, exactly: base^step. */
static inline double ruler_transparency(const ruler *r, double step)
{
    return step >= r->length ? 0.0 : __builtin_exp(-r->mark * step);
}

#endif /* SW_RULER_H */
