#!/usr/bin/env bash
# `make run` builds only what it runs: the mmsim binary, no unit-test binaries, no cmocka
# (a dry run into a fresh build folder under $TMPDIR, with cmocka's pkg-config name made
# unknown, must compile the server and start it, and name neither tests/unit nor cmocka).
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mmsim-makerun-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
cd "$root"
make -n run BUILD="$tmp/b" TEST_PKGS=no-such-cmocka PORT=0 >"$tmp/dry.txt" 2>&1
rc=$?
[ $rc -eq 0 ] || { echo "FAIL: make -n run exit $rc"; tail -20 "$tmp/dry.txt"; exit 1; }
grep -q -- "-o $tmp/b/mmsim " "$tmp/dry.txt" || { echo "FAIL: make run does not link mmsim"; tail -20 "$tmp/dry.txt"; exit 1; }
grep -q "$tmp/b/mmsim serve" "$tmp/dry.txt" || { echo "FAIL: make run does not serve"; exit 1; }
if grep -E "tests/unit|cmocka|$tmp/b/tests/" "$tmp/dry.txt"; then echo "FAIL: make run builds unit tests or needs cmocka"; exit 1; fi
echo "make run: $(grep -c '^cc ' "$tmp/dry.txt") compile/link commands, the mmsim binary only"
