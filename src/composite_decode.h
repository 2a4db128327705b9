/*
 * composite_decode.h - a run of voxel records (classify.h: narrow,
 * packed or wide) shaded into premultiplied samples (St C, St), the
 * entries of a decoded line (composite_lines.h). Internal to the
 * transparency-ruler and float kernels, whose inner loops it runs in,
 * hence inline.
 */
#ifndef SW_COMPOSITE_DECODE_H
#define SW_COMPOSITE_DECODE_H

#include <string.h>

#include "composite.h"

/* Colour `colour` of the palette as {r, g, b, 0}. */
static inline v4f palette_colour(const composite_scene *sc, uint32_t colour)
{
    const float *p = sc->palette_rgb + 3 * (size_t)colour;
    return (v4f){p[0], p[1], p[2], 0.0f};
}

/* Shade one voxel of colour base ({r, g, b, 0}): its premultiplied sample
   (St C, St), that is (r d + s, g d + s, b d + s, 1) St for the normal's
   diffuse and specular terms, as vector operations; St in ticks. */
SW_INLINE v4f decode_one(v4f base, uint32_t code, uint32_t normal, const composite_scene *sc,
                         const shade_entry *shade, int shaded)
{
    const float st = sc->code_ticks[code];
    v4f s = base;
    if (shaded) {
        const shade_entry e = shade[normal];
        const v4f highlight = {e.specular, e.specular, e.specular, e.specular};
        s = base * e.diffuse + highlight;
    }
    s[3] = 1.0f;
    return s * st;
}

/* A narrow record's 24 bits. All but the encoding's last record are
   followed by another, so where the byte order allows they are read as
   one 4-byte word. */
static inline uint32_t narrow_record(const uint8_t *b, int whole_word)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    if (whole_word) {
        uint32_t w;
        memcpy(&w, b, sizeof(w));
        return w & 0xffffffu;
    }
#endif
    (void)whole_word;
    return (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16;
}

/* Shade voxels first .. first + n - 1 of the encoding into out[0, n) by
   the thread's table. The record format is the volume's (classify.h): one
   test a run, not a voxel. */
SW_INLINE void decode_voxels(const composite_scene *sc, const shade_entry *shade,
                             uint64_t first, int32_t n, v4f *out, int shaded)
{
    const rle_volume *rle = sc->rle;
    int32_t i;
    switch (rle->format) {
    case VOXEL_NARROW: {
        /* one colour: the palette's first */
        const v4f base = palette_colour(sc, 0);
        const uint8_t *b = (const uint8_t *)rle->voxels + 3 * first;
        const int32_t words = first + (uint64_t)n < rle->nvoxels ? n : n - 1;
        for (i = 0; i < words; i++, b += 3) {
            const uint32_t w = narrow_record(b, 1);
            out[i] = decode_one(base, w >> SHADE_NORMAL_BITS, w & VOXEL_NORMAL_MASK, sc, shade,
                                shaded);
        }
        for (; i < n; i++, b += 3) {
            const uint32_t w = narrow_record(b, 0);
            out[i] = decode_one(base, w >> SHADE_NORMAL_BITS, w & VOXEL_NORMAL_MASK, sc, shade,
                                shaded);
        }
        break;
    }
    case VOXEL_PACKED: {
        const uint32_t *vox = (const uint32_t *)rle->voxels + first;
        for (i = 0; i < n; i++) {
            const uint32_t w = vox[i];
            out[i] = decode_one(palette_colour(sc, w >> 24),
                                (w >> SHADE_NORMAL_BITS) & (VOXEL_CODES - 1),
                                w & VOXEL_NORMAL_MASK, sc, shade, shaded);
        }
        break;
    }
    case VOXEL_WIDE: {
        const uint16_t *vox = (const uint16_t *)rle->voxels + 3 * first;
        for (i = 0; i < n; i++, vox += 3)
            out[i] = decode_one(palette_colour(sc, vox[2]), vox[0], vox[1], sc, shade, shaded);
        break;
    }
    }
}

/* Capping (cut.h): of columns [x0, x1) of scanline q of slice k, decoded
   into out[0, x1 - x0) from record first, those within CUT_CAP of a
   clipping plane shaded again with its normal. Few voxels a scanline, and
   only near a plane: through the slow, general record reading. */
static inline void decode_caps(const composite_scene *sc, const shade_entry *shade, uint32_t k,
                               int32_t q, int32_t x0, int32_t x1, uint64_t first, v4f *out)
{
    const cut_frame *cut = sc->cut;
    unsigned p;
    for (p = 0; p < cut->nplanes; p++) {
        int32_t lo, hi, i;
        cut_cap_columns(cut, p, k, q, &lo, &hi);
        if (lo < x0)
            lo = x0;
        if (hi > x1)
            hi = x1;
        for (i = lo; i < hi; i++) {
            voxel_record r;
            voxel_load(sc->rle->voxels, first + (uint64_t)(i - x0), sc->rle->format, &r);
            out[i - x0] = decode_one(palette_colour(sc, r.colour), r.code, cut->cap_normal[p],
                                     sc, shade, 1);
        }
    }
}

#endif /* SW_COMPOSITE_DECODE_H */
