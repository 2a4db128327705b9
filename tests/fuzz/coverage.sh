#!/bin/sh
# coverage.sh BUILD NAME... - the library's line coverage by the named
# fuzz targets: each clang-built replay program (coverage-instrumented,
# in BUILD) runs over its committed corpus and crashes and over the corpus
# make fuzz grew (build/fuzz/fuzz/corpus/NAME, when there is one); the
# profiles are merged and llvm-cov prints lines covered per file of src/
# and tools/, one markdown table row each, then the total.
set -u
BUILD=$1
shift
cd "$(dirname "$0")/../.." || exit 1
PROFDATA=${LLVM_PROFDATA:-llvm-profdata-14}
COV=${LLVM_COV:-llvm-cov-14}
GROWN=${FUZZ_GROWN:-build/fuzz/fuzz/corpus}
prof=$BUILD/fuzz/profiles
rm -rf "$prof"
mkdir -p "$prof"
objects=""
for name in "$@"; do
    # a folder of profiles per input would be large: one file a target,
    # merged as the inputs run (%m)
    LLVM_PROFILE_FILE="$prof/$name-%m.profraw" "$BUILD/fuzz/replay_$name" \
        tests/fuzz/corpus/"$name" tests/fuzz/crashes/"$name" "$GROWN/$name" \
        >/dev/null 2>&1
    objects="$objects -object=$BUILD/fuzz/replay_$name"
done
"$PROFDATA" merge -sparse "$prof"/*.profraw -o "$prof/all.profdata" || exit 1
# shellcheck disable=SC2086 # one word an object
"$COV" export -summary-only -instr-profile="$prof/all.profdata" $objects \
    >"$prof/summary.json" || exit 1
python3 - "$prof/summary.json" <<'PY'
import json, os, sys
data = json.load(open(sys.argv[1]))["data"][0]
root = os.getcwd() + "/"
rows = []
for f in data["files"]:
    name = f["filename"].replace(root, "")
    if not (name.startswith("src/") or name.startswith("tools/")):
        continue
    lines = f["summary"]["lines"]
    rows.append((name, lines["covered"], lines["count"]))
print("| file | lines covered | of | % |")
print("|---|---:|---:|---:|")
for name, covered, count in sorted(rows):
    print("| %s | %d | %d | %.1f |" % (name, covered, count, 100.0 * covered / max(count, 1)))
covered = sum(r[1] for r in rows)
count = sum(r[2] for r in rows)
print("| **all** | %d | %d | %.1f |" % (covered, count, 100.0 * covered / max(count, 1)))
PY
