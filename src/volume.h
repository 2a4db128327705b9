/*
 * volume.h - the loaded volume, as the classification stage reads it.
 * Internal.
 */
#ifndef SW_VOLUME_H
#define SW_VOLUME_H

#include "context.h"

struct sw_volume {
    sw_context *ctx;
    sw_volume_desc desc; /* dims, type, spacing; endian as in the file  */
    void *samples;       /* dims[0]*dims[1]*dims[2] samples of desc.type,
                            host byte order, x fastest                  */
    double min, max;     /* sample range, data units                    */
};

/* Number of voxels (fits size_t: checked when the volume was made). */
static inline size_t volume_voxels(const sw_volume *v)
{
    return (size_t)v->desc.dims[0] * v->desc.dims[1] * v->desc.dims[2];
}

/* The sample at linear index i, in data units. */
double volume_value(const sw_volume *v, size_t i);

/* Check a description (dims, limits, spacing, type) and compute the
   sample count and byte count; records a detail message on failure. */
sw_status volume_check_desc(sw_context *ctx, const sw_volume_desc *d,
                            const char *name, size_t *voxels, size_t *bytes);

#endif /* SW_VOLUME_H */
