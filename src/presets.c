/*
 * presets.c - the built-in transfer functions: 3D Slicer's standard
 * volume rendering presets, by name.
 *
 * The numbers are Slicer's (Modules/Loadable/VolumeRendering/Resources/
 * presets.xml, as of its commit 74c135801f): each preset is written here
 * as the text of the .vp file Slicer would save for it (tf_slicer.c draws
 * the format): six lines of interpolation type, shade flag, diffuse,
 * ambient, specular and specular power, then the scalar opacity, gradient
 * opacity and colour curves, each a count of numbers and the numbers. So
 * a preset is read by the same code as a .vp file, with the same
 * conversions (per-millimetre opacity and gradients, sRGB colours), and
 * --preset NAME draws what the file Slicer saves for it draws. The
 * descriptions are ours.
 */
#include "tf_import.h"

#include <string.h>
#include <strings.h>

typedef struct preset {
    const char *name, *description;
    const char *vp; /* a .vp file's text */
} preset;

static const preset presets[] = {
    {"CT-AAA", "CT angiography of the abdominal aorta: contrast-filled vessels and bone",
     "1\n1\n0.9\n0.1\n0.2\n10\n"
     "12 -3024 0 143.556 0 166.222 0.686275 214.389 0.696078 419.736 0.833333 3071 "
     "0.803922\n"
     "4 0 1 255 1\n"
     "24 -3024 0 0 0 143.556 0.615686 0.356863 0.184314 166.222 0.882353 0.603922 "
     "0.290196 214.389 1 1 1 419.736 1 0.937033 0.954531 3071 0.827451 0.658824 1\n"},
    {"CT-AAA2", "CT-AAA with more of the soft tissue and the vessel walls",
     "1\n1\n0.9\n0.1\n0.2\n10\n"
     "16 -3024 0 129.542 0 145.244 0.166667 157.02 0.5 169.918 0.627451 395.575 "
     "0.8125 1578.73 0.8125 3071 0.8125\n"
     "4 0 1 255 1\n"
     "32 -3024 0 0 0 129.542 0.54902 0.25098 0.14902 145.244 0.6 0.627451 0.843137 "
     "157.02 0.890196 0.47451 0.6 169.918 0.992157 0.870588 0.392157 395.575 1 "
     "0.886275 0.658824 1578.73 1 0.829256 0.957922 3071 0.827451 0.658824 1\n"},
    {"CT-Bone", "CT: bone, opaque and ivory, over translucent soft tissue",
     "1\n1\n0.9\n0.1\n0.2\n10\n"
     "8 -3024 0 -16.4458 0 641.385 0.715686 3071 0.705882\n"
     "4 0 1 255 1\n"
     "16 -3024 0 0 0 -16.4458 0.729412 0.254902 0.301961 641.385 0.905882 0.815686 "
     "0.552941 3071 1 1 1\n"},
    {"CT-Bones", "CT: bone only, coloured by density from red to yellow",
     "1\n1\n1\n0.2\n0\n1\n"
     "8 -1000 0 152.19 0 278.93 0.190476 952 0.2\n"
     "4 0 1 985.12 1\n"
     "20 -1000 0.3 0.3 1 -488 0.3 1 0.3 463.28 1 0 0 659.15 1 0.912535 0.0374849 953 "
     "1 0.3 0.3\n"},
    {"CT-Cardiac", "cardiac CT: the contrast-filled heart chambers and vessels",
     "1\n1\n0.9\n0.1\n0.2\n10\n"
     "12 -3024 0 -77.6875 0 94.9518 0.285714 179.052 0.553571 260.439 0.848214 3071 "
     "0.875\n"
     "4 0 1 255 1\n"
     "24 -3024 0 0 0 -77.6875 0.54902 0.25098 0.14902 94.9518 0.882353 0.603922 "
     "0.290196 179.052 1 0.937033 0.954531 260.439 0.615686 0 0 3071 0.827451 "
     "0.658824 1\n"},
    {"CT-Cardiac2", "cardiac CT: the heart's chambers in orange and bone in white",
     "1\n1\n0.9\n0.1\n0.2\n10\n"
     "12 -3024 0 42.8964 0 163.488 0.428571 277.642 0.776786 1587 0.754902 3071 "
     "0.754902\n"
     "4 0 1 255 1\n"
     "24 -3024 0 0 0 42.8964 0.54902 0.25098 0.14902 163.488 0.917647 0.639216 "
     "0.0588235 277.642 1 0.878431 0.623529 1587 1 1 1 3071 0.827451 0.658824 1\n"},
    {"CT-Cardiac3", "cardiac CT: the chambers in red and yellow over bone",
     "1\n1\n0.9\n0.1\n0.2\n10\n"
     "14 -3024 0 -86.9767 0 45.3791 0.169643 139.919 0.589286 347.907 0.607143 "
     "1224.16 0.607143 3071 0.616071\n"
     "4 0 1 255 1\n"
     "28 -3024 0 0 0 -86.9767 0 0.25098 1 45.3791 1 0 0 139.919 1 0.894893 0.894893 "
     "347.907 1 1 0.25098 1224.16 1 1 1 3071 0.827451 0.658824 1\n"},
    {"CT-Chest-Contrast-Enhanced", "contrast CT of the chest: vessels and bone",
     "1\n1\n0.9\n0.1\n0.2\n10\n"
     "10 -3024 0 67.0106 0 251.105 0.446429 439.291 0.625 3071 0.616071\n"
     "4 0 1 255 1\n"
     "20 -3024 0 0 0 67.0106 0.54902 0.25098 0.14902 251.105 0.882353 0.603922 "
     "0.290196 439.291 1 0.937033 0.954531 3071 0.827451 0.658824 1\n"},
    {"CT-Chest-Vessels", "contrast CT of the chest: the vessels, with the lungs' tissue",
     "1\n1\n1\n0.2\n0\n1\n"
     "10 -3024 0 -1278.35 0 22.8277 0.428571 439.291 0.625 3071 0.616071\n"
     "4 0 1 255 1\n"
     "20 -3024 0 0 0 -1278.35 0.54902 0.25098 0.14902 22.8277 0.882353 0.603922 "
     "0.290196 439.291 1 0.937033 0.954531 3071 0.827451 0.658824 1\n"},
    {"CT-Coronary-Arteries", "coronary CT angiography: the arteries in grey, unshaded",
     "1\n0\n1\n0.2\n0\n1\n"
     "12 -2048 0 136.47 0 159.215 0.258929 318.43 0.571429 478.693 0.776786 3661 1\n"
     "4 0 1 255 1\n"
     "24 -2048 0 0 0 136.47 0 0 0 159.215 0.159804 0.159804 0.159804 318.43 0.764706 "
     "0.764706 0.764706 478.693 1 1 1 3661 1 1 1\n"},
    {"CT-Coronary-Arteries-2", "coronary CT angiography: the arteries in red and orange",
     "1\n1\n1\n0.2\n0\n1\n"
     "14 -2048 0 142.677 0 145.016 0.116071 192.174 0.5625 217.24 0.776786 384.347 "
     "0.830357 3661 0.830357\n"
     "4 0 1 255 1\n"
     "28 -2048 0 0 0 142.677 0 0 0 145.016 0.615686 0 0.0156863 192.174 0.909804 "
     "0.454902 0 217.24 0.972549 0.807843 0.611765 384.347 0.909804 0.909804 1 3661 "
     "1 1 1\n"},
    {"CT-Coronary-Arteries-3", "coronary CT angiography: the arteries in orange and white",
     "1\n1\n0.9\n0.1\n0.2\n10\n"
     "14 -2048 0 128.643 0 129.982 0.0982143 173.636 0.669643 255.884 0.857143 "
     "584.878 0.866071 3661 1\n"
     "4 0 1 255 1\n"
     "28 -2048 0 0 0 128.643 0 0 0 129.982 0.615686 0 0.0156863 173.636 0.909804 "
     "0.454902 0 255.884 0.886275 0.886275 0.886275 584.878 0.968627 0.968627 "
     "0.968627 3661 1 1 1\n"},
    {"CT-Cropped-Volume-Bone", "CT cropped to a region: all above -450 HU in grey, unshaded",
     "1\n0\n1\n0.2\n0\n1\n"
     "10 -2048 0 -451 0 -450 1 1050 1 3661 1\n"
     "4 0 1 255 1\n"
     "20 -2048 0 0 0 -451 0 0 0 -450 0.0556356 0.0556356 0.0556356 1050 1 1 1 3661 1 "
     "1 1\n"},
    {"CT-Fat", "CT: fat (-100 to -60 HU) alone, unshaded",
     "1\n0\n1\n0.2\n0\n1\n"
     "14 -1000 0 -100 0 -99 0.15 -60 0.15 -59 0 101.2 0 952 0\n"
     "6 0 1 985.12 1 988 1\n"
     "36 -1000 0.3 0.3 1 -497.5 0.3 1 0.3 -99 0 0 1 -76.946 0 1 0 -65.481 0.835431 "
     "0.888889 0.0165387 83.89 1 0 0 463.28 1 0 0 659.15 1 0.912535 0.0374849 2952 1 "
     "0.300267 0.299886\n"},
    {"CT-Liver-Vasculature", "contrast CT of the liver: its vessels in brown and white",
     "1\n0\n1\n0.2\n0\n1\n"
     "14 -2048 0 149.113 0 157.884 0.482143 339.96 0.660714 388.526 0.830357 1197.95 "
     "0.839286 3661 0.848214\n"
     "4 0 1 255 1\n"
     "28 -2048 0 0 0 149.113 0 0 0 157.884 0.501961 0.25098 0 339.96 0.695386 "
     "0.59603 0.36886 388.526 0.854902 0.85098 0.827451 1197.95 1 1 1 3661 1 1 1\n"},
    {"CT-Lung", "CT: the lungs' tissue (-600 to -400 HU) in green and yellow",
     "1\n1\n1\n0.2\n0\n1\n"
     "12 -1000 0 -600 0 -599 0.15 -400 0.15 -399 0 2952 0\n"
     "6 0 1 985.12 1 988 1\n"
     "24 -1000 0.3 0.3 1 -600 0 0 1 -530 0.134704 0.781726 0.0724558 -460 0.929244 1 "
     "0.109473 -400 0.888889 0.254949 0.0240258 2952 1 0.3 0.3\n"},
    {"CT-MIP", "CT: everything above -640 HU in white, like a projection",
     "1\n1\n0.9\n0.1\n0.2\n10\n"
     "8 -3024 0 -637.62 0 700 1 3071 1\n"
     "4 0 1 255 1\n"
     "16 -3024 0 0 0 -637.62 1 1 1 700 1 1 1 3071 1 1 1\n"},
    {"CT-Muscle", "CT: muscle and soft tissue in red over bone",
     "1\n1\n0.9\n0.1\n0.2\n10\n"
     "10 -3024 0 -155.407 0 217.641 0.676471 419.736 0.833333 3071 0.803922\n"
     "4 0 1 255 1\n"
     "20 -3024 0 0 0 -155.407 0.54902 0.25098 0.14902 217.641 0.882353 0.603922 "
     "0.290196 419.736 1 0.937033 0.954531 3071 0.827451 0.658824 1\n"},
    {"CT-Pulmonary-Arteries", "CT angiography of the lungs: the pulmonary arteries in red",
     "1\n1\n1\n0.2\n0\n1\n"
     "14 -2048 0 -568.625 0 -364.081 0.0714286 -244.813 0.401786 18.2775 0.607143 "
     "447.798 0.830357 3592.73 0.839286\n"
     "4 0 1 255 1\n"
     "28 -2048 0 0 0 -568.625 0 0 0 -364.081 0.396078 0.301961 0.180392 -244.813 "
     "0.611765 0.352941 0.0705882 18.2775 0.843137 0.0156863 0.156863 447.798 "
     "0.752941 0.752941 0.752941 3592.73 1 1 1\n"},
    {"CT-Soft-Tissue", "CT: soft tissue (-160 to 240 HU) in grey, unshaded",
     "1\n0\n1\n0.2\n0\n1\n"
     "10 -2048 0 -167.01 0 -160 1 240 1 3661 1\n"
     "4 0 1 255 1\n"
     "20 -2048 0 0 0 -167.01 0 0 0 -160 0.0556356 0.0556356 0.0556356 240 1 1 1 3661 "
     "1 1 1\n"},
    {"CT-Air", "CT: the air of the airways and bowel, in blue and white",
     "1\n1\n0.9\n0.1\n0.2\n10\n"
     "8 -3024 0.705882 -900.0 0.715686 -500.0 0 3071 0\n"
     "4 0 1 255 1\n"
     "16 -3024 1 1 1 -900.0 0.2 1.0 1.0 -500.0 0.3 0.3 1.0 3071 0 0 0\n"},
    {"CT-X-ray", "CT: a faint white everywhere above -200 HU, like a radiograph",
     "1\n0\n0.9\n0.1\n0.2\n10\n"
     "8 -3024 0 -200.0 0.0 1500.0 0.05 3071 0.05\n"
     "4 0 1 255 1\n"
     "8 -3024 1 1 1 3071 1 1 1\n"},
    {"MR-Angio", "MR angiography: the bright vessels in orange and white",
     "1\n1\n1\n0.2\n0\n1\n"
     "12 -2048 0 151.354 0 158.279 0.4375 190.112 0.580357 200.873 0.732143 3661 "
     "0.741071\n"
     "4 0 1 255 1\n"
     "24 -2048 0 0 0 151.354 0 0 0 158.279 0.74902 0.376471 0 190.112 1 0.866667 "
     "0.733333 200.873 0.937255 0.937255 0.937255 3661 1 1 1\n"},
    {"MR-Default", "MR: a brown-to-white ramp over the signal 20..220",
     "1\n1\n1\n0.2\n0\n1\n"
     "12 0 0 20 0 40 0.15 120 0.3 220 0.375 1024 0.5\n"
     "4 0 1 255 1\n"
     "24 0 0 0 0 20 0.168627 0 0 40 0.403922 0.145098 0.0784314 120 0.780392 "
     "0.607843 0.380392 220 0.847059 0.835294 0.788235 1024 1 1 1\n"},
    {"MR-MIP", "MR: signal above 98 in white, unshaded, like a projection",
     "1\n0\n1\n0.2\n0\n1\n"
     "8 0 0 98.3725 0 416.637 1 2800 1\n"
     "4 0 1 255 1\n"
     "16 0 1 1 1 98.3725 1 1 1 416.637 1 1 1 2800 1 1 1\n"},
    {"MR-T2-Brain", "T2-weighted MR of the brain: fluid in blue, tissue in yellow",
     "1\n1\n0.6\n0.3\n0.5\n40\n"
     "10 0 0 36.05 0 218.302 0.171429 412.406 1 641 1\n"
     "4 0 1 160.25 1\n"
     "16 0 0 0 0 98.7223 0.956863 0.839216 0.192157 412.406 0 0.592157 0.807843 641 "
     "1 1 1\n"},
    {"DTI-FA-Brain", "diffusion MR: fractional anisotropy 0..1 from red to blue",
     "1\n1\n0.9\n0.3\n0.5\n40\n"
     "16 0 0 0 0 0.3501 0.0158 0.49379 0.7619 0.6419 1 0.9920 1 0.9950 0 0.9950 0\n"
     "4 0 1 0.9950 1\n"
     "28 0 1 0 0 0 1 0 0 0.24974 0.4941 1 0 0.49949 0 0.9882 1 0.7492 0.51764 0 1 "
     "0.9950 1 0 0 0.9950 1 0 0\n"},
    {"US-Fetal", "3-D ultrasound of a fetus: the skin in flesh tones",
     "1\n1\n0.9\n0.1\n0.2\n10\n"
     "10 -10 0 60 0 120 0.6 255 0.8 270 0.8\n"
     "8 -10 0 -1 1 20 1 90 1\n"
     "20 -10 0 0 0 0 0 0 0 80 0.54902 0.25098 0.14902 102 0.882353 0.603922 0.290196 "
     "270 0.694 0.478 0.396\n"},
    {"uCT-Bone-8bit", "micro-CT, 8-bit: bone from red to yellow and white",
     "1\n1\n0.6\n0.3\n0.2\n40\n"
     "8 58.5999794006348 0 58.5999794006348 0 157.723983764648 1 313.599822998047 1\n"
     "4 58.5999794006348 1 313.599822998047 1\n"
     "28 58.5999794006348 0 0 0 58.5999794006348 0 0 0 76.7996444702148 "
     "0.913725490196078 0.164705882352941 0.113725490196078 85.1535949707031 "
     "0.858823529411765 0.498039215686275 0.137254901960784 94.7009582519531 "
     "0.96078431372549 0.933333333333333 0.105882352941176 100.369705200195 1 1 1 "
     "313.599822998047 1 1 1\n"},
    {"uCT-Bone-16bit", "micro-CT, 16-bit: bone from red to yellow and white",
     "1\n1\n0.6\n0.3\n0.2\n40\n"
     "8 33600 0 33600 0 59866.8515625 1 99135 1\n"
     "4 33600 1 99135 1\n"
     "28 33600 0 0 0 33600 0 0 0 37880.9140625 0.913725490196078 0.164705882352941 "
     "0.113725490196078 40312.05078125 0.858823529411765 0.498039215686275 "
     "0.137254901960784 42848.890625 0.96078431372549 0.933333333333333 "
     "0.105882352941176 45280.02734375 1 1 1 99135 1 1 1\n"},
    {"uCT-Skull", "micro-CT of a skull: bone in ivory",
     "1\n1\n0.9\n0.1\n0.2\n10\n"
     "12 0 0 25 0 72.3597412109375 1 236.931869506836 1 806.920776367188 1 1024 1\n"
     "10 0 1 0 1 46.9644546508789 0.1 128.360549926758 1 255 1\n"
     "16 0 0 0 0 43.8543891906738 0.780392156862745 0.462745098039216 "
     "0.188235294117647 114.021408081055 0.982130513713827 0.96809021468468 "
     "0.94958254408399 1024 1 1 1\n"},
};

#define NPRESETS (sizeof(presets) / sizeof(presets[0]))

size_t sw_preset_count(void)
{
    return NPRESETS;
}

const char *sw_preset_name(size_t i)
{
    return i < NPRESETS ? presets[i].name : NULL;
}

const char *sw_preset_description(size_t i)
{
    return i < NPRESETS ? presets[i].description : NULL;
}

sw_status sw_transfer_preset(sw_transfer *tf, const char *name, const sw_volume *vol)
{
    size_t i;
    if (tf == NULL)
        return SW_ERR_INVALID;
    if (name == NULL)
        return ctx_fail(tf->ctx, SW_ERR_INVALID, "sw_transfer_preset: NULL name");
    /* Slicer's names are mixed case; a user typing ct-bone means CT-Bone */
    for (i = 0; i < NPRESETS; i++)
        if (strcasecmp(name, presets[i].name) == 0)
            return tf_slicer_parse(tf, presets[i].vp, strlen(presets[i].vp), presets[i].name,
                                   tf_import_spacing(vol));
    return ctx_fail(tf->ctx, SW_ERR_INVALID,
                    "preset '%.40s' is unknown (there are %zu, such as CT-Bone and "
                    "MR-Default)",
                    name, (size_t)NPRESETS);
}
