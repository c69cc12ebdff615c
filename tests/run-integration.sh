#!/usr/bin/env bash
# Runs every tests/integration/test_*.sh and test_*.py against one mmsim binary, each with
# the binary's path as its only argument, from the repository root; prints one line per test
# and a summary, and fails if any test failed. Called by `make integration`.
# usage: tests/run-integration.sh PATH/TO/mmsim [NAME_FILTER]
# SKIP="a.sh b.py" leaves those tests out (the packaging test, for a sanitizer build).
set -uo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim [NAME_FILTER]}
filter=${2:-}
root=$(cd "$(dirname "$0")/.." && pwd)
case "$mmsim" in /*) ;; *) mmsim="$PWD/$mmsim" ;; esac
[ -x "$mmsim" ] || { echo "run-integration: no executable at $mmsim" >&2; exit 2; }
cd "$root"

# the Python tests need Debian's python3-websockets and python3-jsonschema: prefer the
# system interpreter over one earlier on PATH (pyenv, venv) that lacks them
py=python3
for cand in /usr/bin/python3 python3; do
  if "$cand" -c 'import websockets, jsonschema' 2>/dev/null; then py=$cand; break; fi
done
export MMSIM="$mmsim" PYTHONDONTWRITEBYTECODE=1

logdir=$(mktemp -d)
trap 'rm -rf "$logdir"' EXIT
pass=0; failed=()
for t in tests/integration/test_*.sh tests/integration/test_*.py; do
  [ -e "$t" ] || continue
  name=$(basename "$t")
  [ -n "$filter" ] && [[ "$name" != *"$filter"* ]] && continue
  [[ " ${SKIP:-} " == *" $name "* ]] && continue
  start=$(date +%s%N)
  case "$t" in
    *.sh) timeout 600 bash "$t" "$mmsim" >"$logdir/$name.log" 2>&1 ;;
    *.py) timeout 600 "$py" "$t" "$mmsim" >"$logdir/$name.log" 2>&1 ;;
  esac
  rc=$?
  tenths=$(( ($(date +%s%N) - start) / 100000000 ))
  secs="$((tenths / 10)).$((tenths % 10))"
  if [ $rc -eq 0 ]; then
    pass=$((pass + 1))
    printf 'PASS  %-40s %6ss\n' "$name" "$secs"
  else
    failed+=("$name")
    printf 'FAIL  %-40s %6ss (exit %d)\n' "$name" "$secs" "$rc"
    sed 's/^/      | /' "$logdir/$name.log" | tail -n 40
  fi
done
echo "integration: ${pass} passed, ${#failed[@]} failed${failed:+: ${failed[*]}}"
[ ${#failed[@]} -eq 0 ]
