/*
 * quality_renderers.c - the columns of every table of tools/quality: each
 * rendering mode of shearwarp (a few options changed from the defaults),
 * then VolPack, then the reference ray caster.
 */
#include "quality.h"

static void mode_default(mode_options *o)
{
    (void)o;
}
/* --quality fast; the other "fast, ..." modes start from it */
static void mode_fast(mode_options *o)
{
    o->frame.slice_samples = 1;
}
static void mode_ruler(mode_options *o)
{
    mode_fast(o);
    o->made_for.composite = o->frame.composite = SW_COMPOSITE_RULER;
}

static void mode_float(mode_options *o)
{
    mode_fast(o);
    o->made_for.composite = o->frame.composite = SW_COMPOSITE_FLOAT;
}

static void mode_color_ruler(mode_options *o)
{
    o->made_for.composite = o->frame.composite = SW_COMPOSITE_COLOR_RULER;
}

static void mode_preint(mode_options *o)
{
    o->made_for.composite = o->frame.composite = SW_COMPOSITE_PREINTEGRATED;
}
static void mode_bilinear(mode_options *o)
{
    mode_fast(o);
    o->frame.warp_filter = SW_WARP_BILINEAR;
}
static void mode_catmull_rom(mode_options *o)
{
    o->frame.warp_filter = SW_WARP_CATMULL_ROM;
}
static void mode_slices2(mode_options *o)
{
    o->frame.slice_samples = 2;
}
static void mode_slices4(mode_options *o)
{
    o->frame.slice_samples = 4;
}
static void mode_super2(mode_options *o)
{
    o->frame.supersample = 2;
}
static void mode_super2_fast(mode_options *o)
{
    mode_fast(o);
    o->frame.supersample = 2;
}

static void mode_super3(mode_options *o)
{
    mode_fast(o);
    o->frame.supersample = 3;
}
static void mode_sharp(mode_options *o)
{
    o->made_for.normals = SW_NORMALS_SHARP;
}
static void mode_blend(mode_options *o)
{
    o->frame.axis_blend = 2.0;
}
static void mode_best(mode_options *o)
{
    o->frame.supersample = 2;
    o->frame.slice_samples = 2;
}

const mode renderer_modes[] = {
    {"default", "the _init defaults (samples between slices at oblique views)", mode_default},
    {"fast", "one sample a slice (--quality fast)", mode_fast},
    {"ruler", "fast, transparency ruler, classified at the voxels", mode_ruler},
    {"float", "fast, float over operator, classified at the voxels", mode_float},
    {"colruler", "colour ruler, classified after interpolation", mode_color_ruler},
    {"preint", "pre-integrated, classified after interpolation", mode_preint},
    {"bilinear", "fast with a bilinear warp (as VolPack's)", mode_bilinear},
    {"catrom", "default with the Catmull-Rom warp (--warp-filter catmull-rom)",
     mode_catmull_rom},
    {"slices2", "2 samples a slice (one interpolated between)", mode_slices2},
    {"slices4", "4 samples a slice (three interpolated between)", mode_slices4},
    {"super2", "default, intermediate image twice as fine (--quality high)", mode_super2},
    {"super2f", "fast, intermediate image twice as fine", mode_super2_fast},
    {"super3", "fast, intermediate image three times as fine", mode_super3},
    {"best", "super2 and slices2 at once (--quality best)", mode_best},
    {"sharp",
     "default, eighth-order normals (--normals sharp; the references' "
     "are central differences)",
     mode_sharp},
    {"blend", "default, blended across the axis switch (--axis-blend 2)", mode_blend},
};

const char *renderer_name(size_t k)
{
    return k < NMODES ? renderer_modes[k].name : k == R_VOLPACK ? "volpack" : "reference";
}
