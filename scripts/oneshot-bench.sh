#!/bin/sh
# oneshot-bench.sh OLD NEW [RUNS] - the one-shot render of Colin27 from
# command to PNG: shearwarp builds OLD and NEW and VTK's CPU ray caster
# (scripts/vtk-oneshot.py under xvfb-run), in turn RUNS times (default 7),
# then the median wall time of each and the median of NEW's --stats
# stages. Wall times are of the whole command, process start to exit.
set -eu
old=$1
new=$2
runs=${3:-7}
here=$(cd "$(dirname "$0")" && pwd)
vol=${VOLUME:-/usr/share/mricron/templates/ch2better.nii.gz}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

ms() { # the wall milliseconds of a command
    s=$(date +%s%N)
    "$@" >/dev/null 2>&1
    e=$(date +%s%N)
    echo $(((e - s) / 1000000))
}

i=0
while [ "$i" -lt "$runs" ]; do
    echo "old $(ms "$old" --quiet "$vol" -o "$out/old.png")"
    echo "new $(ms "$new" --quiet "$vol" -o "$out/new.png" --stats "$out/s.json")"
    sed 's/.*"classify_ms":\([0-9.]*\),"encode_ms":\([0-9.]*\),"render_ms":\[\([0-9.]*\)\].*/stages \1 \2 \3/' "$out/s.json"
    if command -v xvfb-run >/dev/null && /usr/bin/python3 -c 'import vtkmodules' 2>/dev/null; then
        echo "vtk $(ms xvfb-run -a /usr/bin/python3 "$here/vtk-oneshot.py" "$vol" "$out/vtk.png")"
    fi
    i=$((i + 1))
done | awk '
    $1 == "stages" { c[++ns] = $2; e[ns] = $3; f[ns] = $4; next }
    { t[$1, ++n[$1]] = $2 }
    function median(a, k, m,   i, j, x, v) { # of a[k, 1..m]
        for (i = 1; i <= m; i++) v[i] = a[k, i]
        for (i = 2; i <= m; i++) { x = v[i]; for (j = i - 1; j >= 1 && v[j] > x; j--) v[j + 1] = v[j]; v[j + 1] = x }
        return m % 2 ? v[(m + 1) / 2] : (v[m / 2] + v[m / 2 + 1]) / 2
    }
    END {
        for (k in n) printf "%s: median %d ms of %d runs\n", k, median(t, k, n[k]), n[k]
        for (i = 1; i <= ns; i++) { s["c", i] = c[i]; s["e", i] = e[i]; s["f", i] = f[i] }
        printf "new --stats medians: classify %.0f ms, encode %.0f ms, frame %.0f ms\n",
            median(s, "c", ns), median(s, "e", ns), median(s, "f", ns)
    }'
