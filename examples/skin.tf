# skin.tf - the skin of brainsmall.den (VolPack's 8-bit MRI head, 128x128x84
# after a 62-byte header). Air and noise lie below about 20; the skin rises
# from there. Opacity ramps over 20..45 and the gradient rule keeps only
# surfaces (flat regions inside tissue, gradient under 2, stay clear), so
# the picture is the outer surface of the head, shaded.
opacity   0  0.0
opacity  20  0.0
opacity  45  1.0
opacity 255  1.0

color     0  0.55 0.36 0.28
color    60  0.80 0.58 0.46
color   255  0.90 0.75 0.65

gradient  0  0.0
gradient  2  0.0
gradient  8  1.0
