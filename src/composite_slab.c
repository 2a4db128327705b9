/*
 * composite_slab.c - a slab emptied, and its pairs of lines joined, once a
 * fill: outside the kernels' inner loops, so called rather than inlined.
 */
#include "composite_slab.h"

void composite_slab_clear(slab *sb)
{
    uint32_t l;
    for (l = 0; l < sb->nlines; l++)
        clear_line(&sb->line[l]);
    sb->nlines = 0;
}

void composite_slab_pairs(slab *sb)
{
    uint32_t l;
    for (l = 0; l + 1 < sb->nlines; l++)
        sb->npair[l] =
            merge_mapped(sb->line[l].spans, sb->line[l].nspans, sb->line[l + 1].spans,
                         sb->line[l + 1].nspans, 1, 0, 0, INT32_MIN, INT32_MAX, sb->pair[l]);
}
