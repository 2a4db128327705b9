#!/bin/sh
# picture-hashes.sh [BUILD] - render a fixed set of pictures with BUILD's
# shearwarp and bench (default build/) and print one "sha256  name" line
# each. A change meant to keep behaviour identical (a refactor) compares
# this output before and after: every picture must match to the byte.
# The set covers every compositing path, the projections and cuts,
# quality level, warp filter, normal estimator, output kind and
# instruction set, a turntable, a preset, label volumes and the
# benchmark's views.
set -eu
build=$(cd "${1:-build}" && pwd)
sw=$build/shearwarp
out=$(mktemp -d)
# the images' metadata holds the command line: every name in it is
# relative to $out, so that two runs write the same bytes
cp examples/skin.tf "$out/skin.tf"
trap 'rm -rf "$out"' EXIT
colin=/usr/share/mricron/templates/ch2better.nii.gz
aal=/usr/share/mricron/templates/aal.nii.gz

r() { # NAME ARGS...: one render into $out/NAME
    name=$1
    shift
    (cd "$out" && "$sw" --quiet "$@" -o "$name")
}

r demo.png --demo
r demo16.png --demo --bit-depth 16
r demo-alpha.png --demo --background transparent
r demo-depth.exr --demo --depth
r demo-1t.png --demo --threads 1
r demo-base.png --demo --isa baseline
r demo-turn_%02d.png --demo --turntable 8 --size 128x128
for q in fast normal high best; do
    r demo-$q.png --demo --quality $q --azimuth 44
done
for c in ruler float color-ruler preintegrated; do
    r demo-$c.png --demo --composite $c --quality fast --azimuth 71
done
for w in catmull-rom bilinear; do
    r demo-$w.png --demo --warp-filter $w
done
r demo-sharp.png --demo --normals sharp
r demo-blend.png --demo --axis-blend 2 --azimuth 44
r demo-light.png --demo --light 1,0,1 --light 0,1,0.5 --material 0.1,0.6,0.5,40
r demo-zoom.png --demo --zoom 3.1 --roll 17 --elevation -33 --size 300x200
r demo-crop.png --demo --crop 10:100,0:127,20:127 --azimuth 30
r demo-clip.png --demo --clip 1,0.3,0,0.1 --azimuth 30
r demo-jpeg.jpg --demo --size 128x128
for p in mip minip mean xray iso:200; do
    r demo-$p.png --demo --projection $p --azimuth 25
done
r demo-mip-depth.exr --demo --projection mip --depth --clip 0,0,1,10
if [ -f "$colin" ]; then
    r colin.png "$colin" --size 256x256
    r colin-wl.png "$colin" --window 60 --level 70 --azimuth 120 --size 256x256
    r colin-tf.png "$colin" --tf skin.tf --elevation 80 --size 256x256
    r colin-best.png "$colin" --quality best --azimuth 30 --size 256x256
    r colin-float.exr "$colin" --composite float --size 256x256
    r colin-mip.png "$colin" --projection mip --crop 20:160,0:216,0:180 --size 256x256
    r colin-preset.png "$colin" --preset MR-Default --size 256x256
fi
if [ -f "$aal" ]; then
    printf '0 bg 0 0 0 0\n' >"$out/aal.txt"
    i=1
    while [ $i -le 116 ]; do
        printf '%d r%d %d %d %d %d\n' $i $i $((i * 37 % 256)) $((i * 91 % 256)) \
            $((i * 53 % 256)) $((i % 3 == 0 ? 0 : 255)) >>"$out/aal.txt"
        i=$((i + 1))
    done
    r aal.png "$aal" --labels aal.txt --azimuth 200 --size 256x256
    r aal-ruler.png "$aal" --labels aal.txt --composite ruler --size 256x256
fi
if [ -x "$build/bench" ]; then
    mkdir "$out/bench"
    (cd "$out" && "$build/bench" --smoke --out bench >/dev/null)
fi
cd "$out"
find . -type f \( -name '*.png' -o -name '*.exr' -o -name '*.jpg' \) | sort | xargs sha256sum
