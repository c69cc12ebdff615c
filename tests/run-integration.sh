#!/usr/bin/env bash
# Runs every tests/integration/test_*.sh and test_*.py against one mmsim binary, each with
# the binary's path as its only argument, from the repository root; prints one line per test
# and a summary, and fails if any test failed. Called by `make integration`.
# usage: tests/run-integration.sh PATH/TO/mmsim [NAME_FILTER]
# NAME_FILTER: substrings of the test file names, separated by commas ("sweep,tune,server_rec"):
# the tests whose name holds any of them run.
# SKIP="a.sh b.py" leaves those tests out (the packaging test, for a sanitizer build).
# INTEGRATION_JOBS=N (default 2) runs N tests at once: most of them wait on the server (its
# timeouts, its clocks), not on a core. The tests whose claims are the release build's rates
# and real-time factors (ALONE below) run afterwards, one at a time, with nothing beside them.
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
jobs=${INTEGRATION_JOBS:-2}
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "run-integration: INTEGRATION_JOBS must be a positive integer, not '$jobs'" >&2; exit 2; }
ALONE=" test_server_load.py test_server_stream.py test_server_afap.py test_server_commands.py test_server_budget.py "

# one test: its log, its exit status and its time in tenths of a second, in $logdir
run_one() {
  local t=$1 name rc start
  name=$(basename "$t")
  start=$(date +%s%N)
  case "$t" in
    *.sh) timeout 600 bash "$t" "$mmsim" >"$logdir/$name.log" 2>&1 ;;
    *.py) timeout 600 "$py" "$t" "$mmsim" >"$logdir/$name.log" 2>&1 ;;
  esac
  rc=$?
  echo "$rc $(( ($(date +%s%N) - start) / 100000000 ))" >"$logdir/$name.rc.part"
  mv "$logdir/$name.rc.part" "$logdir/$name.rc"
}

pass=0; failed=()
report() {
  local name=$1 rc tenths secs
  read -r rc tenths <"$logdir/$name.rc"
  secs="$((tenths / 10)).$((tenths % 10))"
  if [ "$rc" -eq 0 ]; then
    pass=$((pass + 1))
    printf 'PASS  %-40s %6ss\n' "$name" "$secs"
  else
    failed+=("$name")
    printf 'FAIL  %-40s %6ss (exit %d)\n' "$name" "$secs" "$rc"
    sed 's/^/      | /' "$logdir/$name.log" | tail -n 40
  fi
}

together=(); alone=()
for t in tests/integration/test_*.sh tests/integration/test_*.py; do
  [ -e "$t" ] || continue
  name=$(basename "$t")
  if [ -n "$filter" ]; then
    hit=0
    IFS=, read -ra parts <<<"$filter"
    for part in "${parts[@]}"; do [ -n "$part" ] && [[ "$name" == *"$part"* ]] && hit=1; done
    [ $hit -eq 1 ] || continue
  fi
  [[ " ${SKIP:-} " == *" $name "* ]] && continue
  if [[ "$ALONE" == *" $name "* ]]; then alone+=("$t"); else together+=("$t"); fi
done

# up to $jobs at once, reported in the order they were started
next=0
report_done() {
  while [ "$next" -lt "${#together[@]}" ]; do
    local n
    n=$(basename "${together[$next]}")
    [ -e "$logdir/$n.rc" ] || break
    report "$n"; next=$((next + 1))
  done
}
for t in "${together[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n; done
  run_one "$t" &
  report_done
done
wait
report_done
for t in "${alone[@]}"; do run_one "$t"; report "$(basename "$t")"; done
echo "integration: ${pass} passed, ${#failed[@]} failed${failed:+: ${failed[*]}}"
[ ${#failed[@]} -eq 0 ]
