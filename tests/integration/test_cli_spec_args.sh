#!/usr/bin/env bash
# The spec commands' arguments (mmsim sweep, workspace, tune; server/cli/args.c cli_spec_arg):
# each refuses a missing spec, a missing --out, --out without a value, an unknown option and a
# second spec with exit 2 and a message naming what was wrong; --help prints the usage and
# exits 0; --progress belongs to workspace and tune, not to sweep. Nothing is run.
# usage: test_cli_spec_args.sh PATH/TO/mmsim
set -uo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

# expect EXIT TEXT ARGS...: the exit status and a text of stderr (stdout for --help)
expect() {
  local want=$1 text=$2 rc
  shift 2
  "$mmsim" "$@" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  [ "$rc" -eq "$want" ] || { fail "mmsim $*: exit $rc, want $want ($(head -c 200 "$tmp/err"))"; return; }
  grep -qF -- "$text" "$tmp/err" "$tmp/out" || fail "mmsim $*: no '$text' in: $(head -c 200 "$tmp/err")"
}

for c in sweep workspace tune; do
  expect 2 "mmsim $c: no spec given" "$c"
  expect 2 "mmsim $c: --out DIR is required" "$c" spec.json
  expect 2 "mmsim $c: --out needs a value" "$c" spec.json --out
  expect 2 "mmsim $c: unknown option '--bogus'" "$c" spec.json --bogus --out "$tmp/o"
  expect 2 "mmsim $c: one spec only (got 'a.json' and 'b.json')" "$c" a.json b.json --out "$tmp/o"
  expect 0 "usage: mmsim $c" "$c" --help
done
expect 2 "mmsim sweep: unknown option '--progress'" sweep --progress spec.json --out "$tmp/o"
for c in workspace tune; do
  "$mmsim" "$c" --progress "$tmp/none.json" --out "$tmp/o" >/dev/null 2>"$tmp/err"
  grep -q "unknown option" "$tmp/err" && fail "mmsim $c refuses --progress: $(cat "$tmp/err")"
done
expect 2 "mmsim sweep: --scenario-of needs a value" sweep spec.json --scenario-of
expect 2 "mmsim sweep: --scenario-of: expected a run index >= 0 (got '-1')" sweep spec.json --scenario-of -1
[ ! -e "$tmp/o" ] || fail "a refused command made its --out folder"

[ $fails -eq 0 ] && echo "spec command arguments: ok" || exit 1
