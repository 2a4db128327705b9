#!/usr/bin/env python3
"""colormap-tables.py - write src/colormap_data.c, the named colour maps'
tables, from the published data.

    scripts/colormap-tables.py MATPLOTLIB_DIR > src/colormap_data.c

MATPLOTLIB_DIR is matplotlib's package folder (Debian: python3-matplotlib,
/usr/lib/python3/dist-packages/matplotlib; `apt-get download` and
`dpkg-deb -x` give it without installing). Its _cm_listed.py holds the
256-entry tables of viridis, magma, inferno, plasma (van der Walt and
Smith), cividis (Nunez, Anderton and Renslow) and turbo (Mikhailov); _cm.py
the segments of hot. cool-to-warm is computed here from Moreland's
definition ("Diverging Color Maps for Scientific Visualization", 2009):
his two end colours interpolated in his Msh space through white.
The data are read as data (ast.literal_eval), never run.
"""
import ast
import math
import os
import sys

N = 256


def listed(folder):
    """The name -> table lists of _cm_listed.py."""
    with open(os.path.join(folder, "_cm_listed.py")) as f:
        tree = ast.parse(f.read())
    tables = {}
    for node in tree.body:
        if isinstance(node, ast.Assign) and isinstance(node.targets[0], ast.Name):
            name = node.targets[0].id
            if name.startswith("_") and name.endswith("_data"):
                try:
                    tables[name[1:-5]] = ast.literal_eval(node.value)
                except ValueError:
                    pass  # the derived tables (twilight_shifted) are code
    return tables


def segments(folder, name):
    """A segment map of _cm.py, {'red': ((x, y0, y1), ...), ...}."""
    with open(os.path.join(folder, "_cm.py")) as f:
        tree = ast.parse(f.read())
    for node in tree.body:
        if isinstance(node, ast.Assign) and isinstance(node.targets[0], ast.Name):
            if node.targets[0].id == "_%s_data" % name:
                return ast.literal_eval(node.value)
    raise SystemExit("no _%s_data in _cm.py" % name)


def sample_segments(seg, t):
    """matplotlib's rule: linear between the points' y1 (left) and y0."""
    out = []
    for ch in ("red", "green", "blue"):
        pts = seg[ch]
        for (x0, _, a), (x1, b, _) in zip(pts, pts[1:]):
            if x0 <= t <= x1:
                out.append(a + (b - a) * ((t - x0) / (x1 - x0) if x1 > x0 else 0))
                break
    return out


# ---- Moreland's diverging map ---------------------------------------------
WHITE = (0.95047, 1.0, 1.08883)  # D65


def srgb_to_linear(c):
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def linear_to_srgb(c):
    return 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055


def rgb_to_msh(rgb):
    r, g, b = (srgb_to_linear(c) for c in rgb)
    xyz = (0.4124 * r + 0.3576 * g + 0.1805 * b,
           0.2126 * r + 0.7152 * g + 0.0722 * b,
           0.0193 * r + 0.1192 * g + 0.9505 * b)

    def f(t):
        return t ** (1 / 3) if t > 0.008856 else 7.787 * t + 16 / 116

    fx, fy, fz = (f(v / w) for v, w in zip(xyz, WHITE))
    lab = (116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz))
    m = math.sqrt(sum(v * v for v in lab))
    return (m, math.acos(lab[0] / m), math.atan2(lab[2], lab[1]))


def msh_to_rgb(msh):
    m, s, h = msh
    lab = (m * math.cos(s), m * math.sin(s) * math.cos(h), m * math.sin(s) * math.sin(h))
    fy = (lab[0] + 16) / 116
    fx, fz = fy + lab[1] / 500, fy - lab[2] / 200

    def finv(t):
        return t ** 3 if t ** 3 > 0.008856 else (t - 16 / 116) / 7.787

    x, y, z = (finv(v) * w for v, w in zip((fx, fy, fz), WHITE))
    lin = (3.2406 * x - 1.5372 * y - 0.4986 * z,
           -0.9689 * x + 1.8758 * y + 0.0415 * z,
           0.0557 * x - 0.2040 * y + 1.0570 * z)
    return [min(1.0, max(0.0, linear_to_srgb(max(0.0, c)))) for c in lin]


def adjust_hue(sat, unsat_m):
    m, s, h = sat
    if m >= unsat_m:
        return h
    spin = s * math.sqrt(unsat_m ** 2 - m ** 2) / (m * math.sin(s))
    return h + spin if h > -math.pi / 3 else h - spin


def diverging(c1, c2, t):
    a, b = list(rgb_to_msh(c1)), list(rgb_to_msh(c2))
    if a[1] > 0.05 and b[1] > 0.05 and abs(a[2] - b[2]) > math.pi / 3:
        mid = max(a[0], b[0], 88.0)
        if t < 0.5:
            b, t = [mid, 0.0, 0.0], 2 * t
        else:
            a, t = [mid, 0.0, 0.0], 2 * t - 1
    if a[1] < 0.05 and b[1] > 0.05:
        a[2] = adjust_hue(b, a[0])
    elif b[1] < 0.05 and a[1] > 0.05:
        b[2] = adjust_hue(a, b[0])
    return msh_to_rgb([(1 - t) * p + t * q for p, q in zip(a, b)])


COOL = (0.230, 0.299, 0.754)
WARM = (0.706, 0.016, 0.150)


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    folder = sys.argv[1]
    tab = listed(folder)
    hot = segments(folder, "hot")
    maps = [("viridis", tab["viridis"]), ("magma", tab["magma"]),
            ("inferno", tab["inferno"]), ("plasma", tab["plasma"]),
            ("cividis", tab["cividis"]), ("turbo", tab["turbo"]),
            ("hot", [sample_segments(hot, i / (N - 1)) for i in range(N)]),
            ("cool_to_warm", [diverging(COOL, WARM, i / (N - 1)) for i in range(N)])]
    out = sys.stdout
    out.write("/*\n * colormap_data.c - the named colour maps' tables, %d sRGB entries\n"
              " * each, evenly spaced from 0 to 1. Made by scripts/colormap-tables.py\n"
              " * from matplotlib's published tables (viridis, magma, inferno, plasma,\n"
              " * cividis, turbo; hot from its segments) and Moreland's definition of\n"
              " * the cool-to-warm diverging map; do not edit by hand.\n */\n" % N)
    out.write('#include "colormap.h"\n\n/* clang-format off */\n')
    for name, rows in maps:
        assert len(rows) == N, name
        out.write("const float colormap_%s[COLORMAP_ENTRIES][3] = {\n" % name)
        for r in rows:
            out.write("    {%.6ff, %.6ff, %.6ff},\n" % tuple(r))
        out.write("};\n\n")
    out.write("/* clang-format on */\n")


main()
