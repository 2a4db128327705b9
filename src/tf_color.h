/*
 * tf_color.h - the colour spaces ParaView interpolates colour maps in,
 * and their interpolation. Internal.
 *
 * Colours here are ParaView's: display RGB in [0,1], sRGB-encoded, as the
 * numbers of a preset's RGBPoints. tf_color_decode turns one into the
 * linear light the renderer's transfer functions hold.
 */
#ifndef SW_TF_COLOR_H
#define SW_TF_COLOR_H

typedef enum tf_color_space {
    TF_SPACE_RGB,      /* linear in the encoded RGB numbers              */
    TF_SPACE_HSV,      /* linear in hue, saturation, value               */
    TF_SPACE_LAB,      /* linear in CIE L*a*b* (D65)                     */
    TF_SPACE_DIVERGING /* Moreland's Msh, white inserted between hues    */
} tf_color_space;

/* sRGB encoding and decoding of one component. */
double tf_color_decode(double e);
double tf_color_encode(double c);

/* CIE L*a*b* of an sRGB colour and back (the way back clipped to the
   gamut as VTK does: scaled down by the largest component above 1, then
   negative components set to 0). */
void tf_color_rgb_to_lab(const double rgb[3], double lab[3]);
void tf_color_lab_to_rgb(const double lab[3], double rgb[3]);
/* Moreland's Msh: magnitude, saturation angle and hue angle of Lab. */
void tf_color_lab_to_msh(const double lab[3], double msh[3]);
void tf_color_msh_to_lab(const double msh[3], double lab[3]);
/* Hue, saturation, value, each in [0,1]; the hue of a grey is 0. */
void tf_color_rgb_to_hsv(const double rgb[3], double hsv[3]);
void tf_color_hsv_to_rgb(const double hsv[3], double rgb[3]);

/* The colour at t in [0,1] between a and b, interpolated in space; with
   hsv_wrap the hue goes the short way round the circle. */
void tf_color_mix(tf_color_space space, int hsv_wrap, const double a[3], const double b[3],
                  double t, double out[3]);

#endif /* SW_TF_COLOR_H */
