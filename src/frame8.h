/*
 * frame8.h - a float frame (linear, premultiplied) as 8-bit sRGB rows,
 * the one conversion the 8-bit outputs share (png.c, jpeg.c and
 * sw_frame_to_rgb8 for video). Internal.
 */
#ifndef SW_FRAME8_H
#define SW_FRAME8_H

#include <stddef.h>
#include <stdint.h>

#include "shearwarp.h"

/* FRAME8_BUCKETS equal buckets over [0, 1): at most one sRGB code
   boundary falls in each, since the closest two (at the bottom, where the
   slope is 12.92) are 1 / (255 * 12.92) = 3.0e-4 apart, more than
   1 / 4096 = 2.4e-4. */
#define FRAME8_BUCKETS 4096

typedef struct frame8 {
    double background[3];
    int with_alpha;              /* RGBA, straight alpha; else RGB over background */
    double thresholds[255];      /* code >= k + 1 exactly when v >= thresholds[k] */
    uint8_t lut[FRAME8_BUCKETS]; /* the code at each bucket's lower end        */
    uint8_t clear[4];            /* a pixel whose four floats are 0             */
} frame8;

/* The linear values at the sRGB code boundaries. */
void frame8_thresholds(double thr[255]);
/* The rounded 8-bit sRGB code of linear v by binary search of thr: the
   definition, kept as the reference the table is checked against. NaN
   and v <= 0 give 0, v >= 1 gives 255. */
unsigned frame8_code_search(const double thr[255], double v);

void frame8_init(frame8 *f, const double background[3], int with_alpha);
/* The same code as frame8_code_search, from the table. */
unsigned frame8_code(const frame8 *f, double v);
/* width pixels of src (4 floats each) into out: 3 or 4 bytes a pixel. */
void frame8_row(const frame8 *f, const float *src, uint32_t width, uint8_t *out);

#endif /* SW_FRAME8_H */
