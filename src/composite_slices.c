/*
 * composite_slices.c - each slice's resampling: where the slice lies under
 * the intermediate image (composite.c's comment derives it) and its
 * bilinear weights.
 */
#include "composite_slices.h"

#include <math.h>

void composite_slice_setups(const factor_view *f, const rle_volume *rle, const cut_frame *cut,
                            slice_setup *out)
{
    const double d = f->sample_distance;
    uint32_t n;
    for (n = 0; n < f->nk; n++) {
        slice_setup *sl = &out[n];
        uint32_t k = f->front_to_back_step > 0 ? n : f->nk - 1 - n;
        double oj, a, b, oi = -f->trans_i - f->shear_i * (double)k;
        sl->q_lo = (int32_t)rle->slice_rows[2 * k];
        sl->q_hi = (int32_t)rle->slice_rows[2 * k + 1];
        if (sl->q_lo < cut->lo[1])
            sl->q_lo = cut->lo[1];
        if (sl->q_hi > cut->hi[1])
            sl->q_hi = cut->hi[1];
        if (sl->q_lo >= sl->q_hi || (int32_t)k < cut->lo[2] || (int32_t)k >= cut->hi[2])
            sl->q_lo = sl->q_hi = 0;
        oj = -f->trans_j - f->shear_j * (double)k;
        sl->k = k;
        sl->oi = oi;
        sl->oj = oj;
        sl->order = (float)n;
        sl->di = (int32_t)floor(oi);
        sl->dj = (int32_t)floor(oj);
        a = oi - sl->di;
        b = oj - sl->dj;
        sl->w[0] = (float)(d * (1.0 - a) * (1.0 - b));
        sl->w[1] = (float)(d * a * (1.0 - b));
        sl->w[2] = (float)(d * (1.0 - a) * b);
        sl->w[3] = (float)(d * a * b);
    }
}
