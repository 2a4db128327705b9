#!/bin/sh
# run-tests.sh BUILD - run the shell suites, the fuzz replays, then every
# BUILD/tests/test_* cmocka suite, the CLI suite last; exit 1 if any failed. The suites find the programs through
# SW_BUILD and the README through SW_SOURCE.
set -u
BUILD=${1:-build}
BUILD=$(cd "$BUILD" && pwd) || exit 1
SW_BUILD=$BUILD
SW_SOURCE=$(cd "$(dirname "$0")/.." && pwd)
export SW_BUILD SW_SOURCE
cd "$SW_SOURCE" || exit 1

failed=""
suites=$(ls "$BUILD"/tests/test_* 2>/dev/null | grep -v '\.[od]$' | grep -v '/test_cli$' | LC_ALL=C sort)
[ -x "$BUILD/tests/test_cli" ] && suites="$suites $BUILD/tests/test_cli"
if [ -z "$suites" ]; then
    echo "run-tests: no suites in $BUILD/tests" >&2
    exit 1
fi
# shell suites (tests/test_*.sh) and the fuzz replays first, so that the
# output ends with the cmocka suites' summaries (test_cli's last)
for t in tests/test_*.sh; do
    [ -f "$t" ] || continue
    name=$(basename "$t")
    echo "==== $name"
    if ! sh "$t"; then
        failed="$failed $name"
    fi
done
# fuzz targets replayed over their seed corpus and every crash found so far
for r in "$BUILD"/fuzz/replay_*; do
    [ -x "$r" ] || continue
    name=${r##*/replay_}
    echo "==== replay_$name"
    if ! "$r" "tests/fuzz/corpus/$name" "tests/fuzz/crashes/$name"; then
        failed="$failed replay_$name"
    fi
done
for t in $suites; do
    name=$(basename "$t")
    echo "==== $name"
    if ! "$t"; then
        failed="$failed $name"
    fi
done
if [ -n "$failed" ]; then
    echo "run-tests: FAILED:$failed" >&2
    exit 1
fi
