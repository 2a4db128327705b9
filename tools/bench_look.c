/*
 * bench_look.c - the classification and shading bench gives both
 * renderers for each volume (bench_look, bench_volpack.h).
 */
#include <stdio.h>

#include "bench.h"

static bench_look look_base(void)
{
    return bench_example_look();
}

/* brainsmall: the examples' density ramp, 0 -> 0, 24 -> 1 (the skin). */
bench_look look_brainsmall(void)
{
    bench_look l = look_base();
    l.density.count = 3;
    l.density.x[0] = 0;
    l.density.y[0] = 0.0f;
    l.density.x[1] = 24;
    l.density.y[1] = 1.0f;
    l.density.x[2] = 255;
    l.density.y[2] = 1.0f;
    return l;
}

/* The brain-extracted MRI: grey and white matter, the cortex as surface. */
bench_look look_mri(void)
{
    bench_look l = look_base();
    l.density.count = 4;
    l.density.x[0] = 0;
    l.density.y[0] = 0.0f;
    l.density.x[1] = 110;
    l.density.y[1] = 0.0f;
    l.density.x[2] = 170;
    l.density.y[2] = 1.0f;
    l.density.x[3] = 255;
    l.density.y[3] = 1.0f;
    return l;
}

void look_describe_ramp(char *buf, size_t len, const bench_ramp *r)
{
    size_t used = 0;
    unsigned i;
    buf[0] = '\0';
    for (i = 0; i < r->count && used < len; i++)
        used +=
            (size_t)snprintf(buf + used, len - used, "%s%d:%g", i ? " " : "", r->x[i], r->y[i]);
}

void look_override(const config *c, bench_look *l)
{
    if (c->min_opacity >= 0.0)
        l->min_opacity = c->min_opacity;
    if (c->max_opacity >= 0.0)
        l->max_opacity = c->max_opacity;
}
