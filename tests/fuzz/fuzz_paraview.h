/*
 * fuzz_paraview.h - what the two ParaView targets share: an accepted
 * colour map evaluates to colours and opacities in [0,1] everywhere, its
 * range is ordered and its NaN colour, if any, is a colour.
 */
#ifndef SW_FUZZ_PARAVIEW_H
#define SW_FUZZ_PARAVIEW_H

#include "fuzz.h"

static inline void fuzz_paraview(const uint8_t *data, size_t size, const char *preset)
{
    sw_transfer *tf;
    double rgba[4], range[2], nan[3];
    size_t colors;
    int i, k;
    if (sw_transfer_create(fuzz_context(), &tf) != SW_OK)
        abort();
    if (sw_transfer_parse_paraview(tf, (const char *)data, size, "fuzz", preset) == SW_OK) {
        static const double probe[] = {-1e300, -1, 0, 0.25, 0.5, 1, 100, 1e300};
        sw_transfer_counts(tf, NULL, &colors, NULL);
        FUZZ_ASSERT(colors > 0);
        FUZZ_ASSERT(sw_transfer_preset_range(tf, range) == 1 && range[0] <= range[1]);
        if (sw_transfer_nan_color(tf, nan))
            for (k = 0; k < 3; k++)
                FUZZ_ASSERT(nan[k] >= 0 && nan[k] <= 1);
        for (i = 0; i < 8; i++) {
            sw_transfer_eval(tf, probe[i], rgba);
            for (k = 0; k < 4; k++)
                FUZZ_ASSERT(rgba[k] >= 0 && rgba[k] <= 1);
        }
    }
    sw_transfer_destroy(tf);
}

#endif /* SW_FUZZ_PARAVIEW_H */
