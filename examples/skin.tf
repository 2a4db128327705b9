# skin.tf - the skin of brainsmall.den (8-bit MRI, 128x128x84, 62-byte
# header). Air and noise stay below about 40; skin and the tissue under
# it run from about 50 to 100. A first cut: opacity ramps up over the
# skin's range, in a skin colour, and the gradient rule keeps flat
# regions (inside tissue) fainter than surfaces.

opacity   0  0.0
opacity  45  0.0
opacity  90  0.9
opacity 255  0.9

color     0  0.60 0.40 0.30
color    60  0.90 0.68 0.55
color   120  1.00 0.85 0.75
color   255  1.00 0.95 0.90

gradient  0  0.3
gradient 10  1.0
