#!/bin/sh
# test_install.sh - make install into a temporary DESTDIR, then build the
# example program from a copy of tools/example.c through pkg-config alone
# (no path into the source tree) and run it; make uninstall removes every
# file it installed. Run by run-tests.sh with SW_BUILD and SW_SOURCE set.
set -eu
# A sanitized library cannot be linked by a plain cc through pkg-config;
# packaging is tested by make test, memory safety by make asan.
if [ -n "${SW_SANITIZE:-}" ]; then
    echo "test_install: skipped under sanitizers (SW_SANITIZE)"
    exit 0
fi
BUILD=${SW_BUILD:-build}
SRC=${SW_SOURCE:-.}
PREFIX=/opt/shearwarp-test
tmp=$(mktemp -d /tmp/swinstall.XXXXXX)
trap 'rm -rf "$tmp"' EXIT INT TERM
stage=$tmp/stage

fail() {
    echo "test_install: FAIL: $*" >&2
    exit 1
}

make -s --no-print-directory -C "$SRC" BUILD="$BUILD" PREFIX="$PREFIX" \
    DESTDIR="$stage" install >"$tmp/install.log" 2>&1 ||
    { cat "$tmp/install.log" >&2; fail "make install"; }

for f in bin/shearwarp bin/rulerdump lib/libshearwarp.a include/shearwarp.h \
    include/shearwarp_ruler.h share/man/man1/shearwarp.1 \
    share/man/man1/rulerdump.1 lib/pkgconfig/shearwarp.pc; do
    [ -f "$stage$PREFIX/$f" ] || fail "$PREFIX/$f was not installed"
done
[ -x "$stage$PREFIX/bin/shearwarp" ] || fail "bin/shearwarp is not executable"
[ ! -e "$stage$PREFIX/bin/example" ] || fail "the example was installed"
pc=$stage$PREFIX/lib/pkgconfig/shearwarp.pc
! grep -q "$stage" "$pc" || fail "DESTDIR appears in shearwarp.pc"
grep -q "^prefix=$PREFIX\$" "$pc" || fail "shearwarp.pc lacks prefix=$PREFIX"
! grep -Eq -- '-l(OpenEXR|OpenEXRUtil|Iex|IlmThread|Imath)-' "$pc" ||
    fail "shearwarp.pc names OpenEXR's C++ libraries"

# The installed .pc says /opt/...; the sysroot maps it onto the stage.
PKG_CONFIG_PATH=$stage$PREFIX/lib/pkgconfig
PKG_CONFIG_SYSROOT_DIR=$stage
PKG_CONFIG_LIBDIR=$PKG_CONFIG_PATH # only ours: no system .pc files
export PKG_CONFIG_PATH PKG_CONFIG_SYSROOT_DIR PKG_CONFIG_LIBDIR
flags=$(pkg-config --cflags --libs shearwarp) || fail "pkg-config shearwarp"
cp "$SRC/tools/example.c" "$tmp/example.c"
# shellcheck disable=SC2086
${CC:-cc} -std=c11 -Wall -Werror "$tmp/example.c" $flags -o "$tmp/example" ||
    fail "cannot build the example with: $flags"
(cd "$tmp" && ./example out.png >/dev/null) || fail "the example failed"
[ -s "$tmp/out.png" ] || fail "the example wrote no image"
# the diagnostics header stands on its own beside shearwarp.h, and a
# program may use the names of the library's internal functions
cat >"$tmp/ruler.c" <<'EOF'
#include <shearwarp_ruler.h>
int parallel_run(void) { return 0; }
int ctx_alloc(void) { return 0; }
int main(void)
{
    sw_context *ctx;
    sw_ruler *ruler = NULL;
    double opacity = 0.5;
    if (sw_context_create(NULL, &ctx) != SW_OK)
        return 1;
    sw_status st = sw_ruler_create(ctx, NULL, &opacity, NULL, 1, &ruler);
    sw_ruler_destroy(ruler);
    sw_context_destroy(ctx);
    return st != SW_OK || parallel_run() || ctx_alloc();
}
EOF
# shellcheck disable=SC2086
${CC:-cc} -std=c11 -Wall -Werror "$tmp/ruler.c" $flags -o "$tmp/ruler" ||
    fail "cannot build a program on shearwarp_ruler.h with: $flags"
"$tmp/ruler" || fail "the shearwarp_ruler.h program failed"
"$stage$PREFIX/bin/shearwarp" --version >/dev/null || fail "installed shearwarp"

make -s --no-print-directory -C "$SRC" BUILD="$BUILD" PREFIX="$PREFIX" \
    DESTDIR="$stage" uninstall >"$tmp/uninstall.log" 2>&1 ||
    { cat "$tmp/uninstall.log" >&2; fail "make uninstall"; }
left=$(find "$stage" -type f)
[ -z "$left" ] || fail "make uninstall left: $left"
echo "test_install: installed, built the example through pkg-config, uninstalled"
