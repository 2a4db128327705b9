/*
 * colormap.h - the named colour maps' tables (colormap_data.c, made by
 * scripts/colormap-tables.py) and what colormap.c shares with the
 * importers. Internal.
 */
#ifndef SW_COLORMAP_H
#define SW_COLORMAP_H

#define COLORMAP_ENTRIES 256

extern const float colormap_viridis[COLORMAP_ENTRIES][3];
extern const float colormap_magma[COLORMAP_ENTRIES][3];
extern const float colormap_inferno[COLORMAP_ENTRIES][3];
extern const float colormap_plasma[COLORMAP_ENTRIES][3];
extern const float colormap_cividis[COLORMAP_ENTRIES][3];
extern const float colormap_turbo[COLORMAP_ENTRIES][3];
extern const float colormap_hot[COLORMAP_ENTRIES][3];
extern const float colormap_cool_to_warm[COLORMAP_ENTRIES][3];

/* An sRGB-encoded component in [0,1] as linear light: colours other
   programs show on screen (colour maps, 3D Slicer's) become the linear
   colours of transfer functions, which the PNG output encodes back. */
double colormap_linear(double srgb);

#endif /* SW_COLORMAP_H */
