#!/bin/sh
# coverage.sh BUILD NAME... - the library's line coverage by the named
# fuzz targets: each clang-built replay program (coverage-instrumented,
# in BUILD) runs over its committed corpus and crashes and over the corpus
# make fuzz grew (build/fuzz/fuzz/corpus/NAME, when there is one); the
# profiles are merged and llvm-cov prints lines covered per file of src/
# and tools/, one markdown table row each, then the total. With
# FUZZ_COVERAGE_BASE="NAME..." a first column gives the coverage of those
# targets over their committed corpora alone (the targets of an earlier
# version, say), over the same lines: a file they never link counts as
# not covered.
set -u
BUILD=$1
shift
cd "$(dirname "$0")/../.." || exit 1
PROFDATA=${LLVM_PROFDATA:-llvm-profdata-14}
COV=${LLVM_COV:-llvm-cov-14}
GROWN=${FUZZ_GROWN:-build/fuzz/fuzz/corpus}
out=$BUILD/fuzz/profiles
rm -rf "$out"
mkdir -p "$out"

# summary TAG GROWN NAME...: TAG.json, llvm-cov's summary of the names
summary() {
    tag=$1 grown=$2
    shift 2
    objects=""
    for name in "$@"; do
        # one profile a target, merged as its inputs run (%m)
        LLVM_PROFILE_FILE="$out/$tag/$name-%m.profraw" "$BUILD/fuzz/replay_$name" \
            tests/fuzz/corpus/"$name" tests/fuzz/crashes/"$name" "$grown/$name" \
            >/dev/null 2>&1
        objects="$objects -object=$BUILD/fuzz/replay_$name"
    done
    "$PROFDATA" merge -sparse "$out/$tag"/*.profraw -o "$out/$tag.profdata" || exit 1
    # shellcheck disable=SC2086 # one word an object
    "$COV" export -summary-only -instr-profile="$out/$tag.profdata" $objects \
        >"$out/$tag.json" || exit 1
}

summary after "$GROWN" "$@"
base=${FUZZ_COVERAGE_BASE:-}
if [ -n "$base" ]; then
    # shellcheck disable=SC2086 # one word a name
    summary before /nonexistent $base
fi
python3 - "$out" "$base" <<'PY'
import json, os, sys
out, base = sys.argv[1], sys.argv[2]
root = os.getcwd() + "/"

def lines(tag):
    data = json.load(open(os.path.join(out, tag + ".json")))["data"][0]
    rows = {}
    for f in data["files"]:
        name = f["filename"].replace(root, "")
        if name.startswith("src/") or name.startswith("tools/"):
            rows[name] = (f["summary"]["lines"]["covered"], f["summary"]["lines"]["count"])
    return rows

def pct(covered, count):
    return "%.1f" % (100.0 * covered / count) if count else "-"

after = lines("after")
before = lines("before") if base else None
if before is not None:
    # a file the earlier targets link is counted with the lines they
    # know; one they never link has every line of it uncovered
    names = sorted(set(after) | set(before))
    print("| file | lines | covered before | % before | covered after | % after |")
    print("|---|---:|---:|---:|---:|---:|")
else:
    names = sorted(after)
    print("| file | lines | covered | % |")
    print("|---|---:|---:|---:|")
total = [0, 0, 0]
for name in names:
    a_cov, count = after.get(name, (0, before.get(name, (0, 0))[1] if before else 0))
    total[0] += count
    total[2] += a_cov
    if before is not None:
        b_cov = before.get(name, (0, count))[0]
        total[1] += b_cov
        print("| %s | %d | %d | %s | %d | %s |" % (name, count, b_cov, pct(b_cov, count), a_cov,
                                                 pct(a_cov, count)))
    else:
        print("| %s | %d | %d | %s |" % (name, count, a_cov, pct(a_cov, count)))
if before is not None:
    print("| **all** | %d | %d | %s | %d | %s |" % (total[0], total[1], pct(total[1], total[0]),
                                                    total[2], pct(total[2], total[0])))
else:
    print("| **all** | %d | %d | %s |" % (total[0], total[2], pct(total[2], total[0])))
PY
