/*
 * transfer.h - the transfer function as the classification stage reads it.
 * Internal.
 */
#ifndef SW_TRANSFER_H
#define SW_TRANSFER_H

#include "context.h"

typedef struct tf_point {
    double x;    /* data value (or gradient magnitude)  */
    double y[3]; /* alpha | r,g,b | factor, unused zero */
} tf_point;

typedef struct tf_curve {
    tf_point *points; /* sorted by x, ascending; equal x kept in order of
                         insertion (a step)                              */
    size_t count, capacity;
} tf_curve;

struct sw_transfer {
    sw_context *ctx;
    tf_curve opacity, color, gradient;
};

#endif /* SW_TRANSFER_H */
