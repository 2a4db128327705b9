/*
 * classify_block8.h - the interior of an 8-bit row, up to 64 voxels a
 * block: the voxels' central differences and squared gradient magnitudes,
 * exact in integers, and the mask of those that may be visible; eight
 * voxels at a time with SSE2, the rest one by one. Internal: inlined into
 * the streaming pass (classify_stream.c), whose instruction sets it
 * follows.
 */
#ifndef SW_CLASSIFY_BLOCK8_H
#define SW_CLASSIFY_BLOCK8_H

#include <stddef.h>
#include <stdint.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "context.h"

#if defined(__SSE2__)
/* Eight 8-bit samples at p as 16-bit lanes; signed ones offset by 128
   (their top bit flipped), which leaves their differences alone. */
SW_INLINE __m128i classify_block8_widen(const uint8_t *p, int is_signed)
{
    __m128i v = _mm_loadl_epi64((const __m128i *)(const void *)p);
    if (is_signed)
        v = _mm_xor_si128(v, _mm_set1_epi8((char)0x80));
    return _mm_unpacklo_epi8(v, _mm_setzero_si128());
}

/* a - b in 16-bit lanes, kept at diff, and its square: |a - b| <= 255, so
   the low 16 bits of the product are the square itself, whatever the sign. */
SW_INLINE __m128i classify_block8_square_diff(__m128i a, __m128i b, int16_t *diff)
{
    const __m128i d = _mm_sub_epi16(a, b);
    _mm_storeu_si128((__m128i *)(void *)diff, d);
    return _mm_mullo_epi16(d, d);
}
#endif

/* Voxels xb .. xe - 1 (xe - xb <= 64) of an interior 8-bit row: into
   d[0..2], the central differences (twice the gradient: integers of at
   most 255), and into sq8, 4 m2 = d0^2 + d1^2 + d2^2, exact in integers
   (m2 = sq8[x] / 4 and g = d / 2 are then classify_from's to the bit);
   returned, bit x - xb set for each voxel that may be visible: class at
   least K (the least candidate class) and 4 m2 above Z (the ramp's zero
   end). Eight voxels at a time with SSE2. */
SW_INLINE uint64_t classify_block8_squares(const void *const win[3], size_t at, uint32_t nx,
                                           uint32_t xb, uint32_t xe, int32_t Z, int32_t K,
                                           int32_t *sq8, int16_t *const d[3], sw_scalar_type t)
{
    const int sgn = t == SW_INT8;
    const uint8_t *m = (const uint8_t *)win[1] + at, *below = (const uint8_t *)win[0] + at;
    const uint8_t *above = (const uint8_t *)win[2] + at, *up = m + nx, *down = m - nx;
    uint64_t mask = 0;
    uint32_t x = xb;
#if defined(__SSE2__)
    const __m128i zero = _mm_setzero_si128(), z4 = _mm_set1_epi32(Z);
    const __m128i k = _mm_set1_epi16((short)(K - 1));
    for (; x + 8 <= xe; x += 8) {
        const __m128i a =
            classify_block8_square_diff(classify_block8_widen(m + x + 1, sgn),
                                        classify_block8_widen(m + x - 1, sgn), d[0] + x);
        const __m128i b = classify_block8_square_diff(
            classify_block8_widen(up + x, sgn), classify_block8_widen(down + x, sgn), d[1] + x);
        const __m128i e =
            classify_block8_square_diff(classify_block8_widen(above + x, sgn),
                                        classify_block8_widen(below + x, sgn), d[2] + x);
        const __m128i lo = _mm_add_epi32(
            _mm_add_epi32(_mm_unpacklo_epi16(a, zero), _mm_unpacklo_epi16(b, zero)),
            _mm_unpacklo_epi16(e, zero));
        const __m128i hi = _mm_add_epi32(
            _mm_add_epi32(_mm_unpackhi_epi16(a, zero), _mm_unpackhi_epi16(b, zero)),
            _mm_unpackhi_epi16(e, zero));
        /* widened, a signed sample is its class (value + 128) */
        const __m128i steep = _mm_packs_epi32(_mm_cmpgt_epi32(lo, z4), _mm_cmpgt_epi32(hi, z4));
        const __m128i maybe =
            _mm_and_si128(steep, _mm_cmpgt_epi16(classify_block8_widen(m + x, sgn), k));
        _mm_storeu_si128((__m128i *)(void *)(sq8 + x), lo);
        _mm_storeu_si128((__m128i *)(void *)(sq8 + x + 4), hi);
        mask |= (uint64_t)((uint32_t)_mm_movemask_epi8(_mm_packs_epi16(maybe, zero)) & 0xffu)
                << (x - xb);
    }
#endif
    for (; x < xe; x++) {
        const int32_t a = sgn ? (int8_t)m[x + 1] - (int8_t)m[x - 1] : m[x + 1] - m[x - 1];
        const int32_t b = sgn ? (int8_t)up[x] - (int8_t)down[x] : up[x] - down[x];
        const int32_t e = sgn ? (int8_t)above[x] - (int8_t)below[x] : above[x] - below[x];
        const int32_t cls = sgn ? (int8_t)m[x] + 128 : m[x];
        d[0][x] = (int16_t)a;
        d[1][x] = (int16_t)b;
        d[2][x] = (int16_t)e;
        sq8[x] = a * a + b * b + e * e;
        if (sq8[x] > Z && cls >= K)
            mask |= (uint64_t)1 << (x - xb);
    }
    return mask;
}

#endif /* SW_CLASSIFY_BLOCK8_H */
