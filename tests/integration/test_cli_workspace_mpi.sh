#!/usr/bin/env bash
# `mmsim workspace` under mpirun (issue 24): a 16-point LAR sky with all three checks (radial
# orientation, a 1 s hold) gives the same workspace.csv, byte for byte, in one process and under
# mpirun -n 1, -n 2 and -n 3, and a --resume under mpirun -n 2 of a journal cut short the same
# again. Left out of the ASan suite with the sweeps' mpirun tests (LeakSanitizer counts Open MPI's
# allocations as leaks).
# usage: test_cli_workspace_mpi.sh PATH/TO/mmsim   (run from the repository root)
set -uo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
pass() { echo "ok: $*"; }
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
export OMPI_MCA_btl_vader_single_copy_mechanism=none
mpi() { local n=$1; shift; timeout 120 mpirun --oversubscribe -n "$n" "$@"; }
root=$PWD

cat >"$tmp/sky.json" <<EOF
{"scenario": "$root/scenarios/lar-spatial.json", "body": "LCM",
 "sky": {"radius": 500, "centre": [0, 0, 0], "zenith_deg": [20, 60, 2], "azimuth_deg": [0, 315, 8], "orientation": "radial"},
 "checks": ["static", "stiffness", "closed_loop"], "hold_s": 1}
EOF
if ! "$mmsim" workspace "$tmp/sky.json" --out "$tmp/s0" >/dev/null 2>"$tmp/err"; then
  fail "one process: $(tail -3 "$tmp/err")"
elif ! command -v mpirun >/dev/null; then
  fail "mpirun not found (openmpi-bin; make deps installs it)"
else
  [ "$(grep -c ',ok,' "$tmp/s0/workspace.csv")" = 16 ] || fail "one process: not 16 ok rows"
  for n in 1 2 3; do
    if mpi $n "$mmsim" workspace "$tmp/sky.json" --out "$tmp/m$n" >"$tmp/out" 2>"$tmp/err"; then
      grep -q "on $n process" "$tmp/out" || fail "mpirun -n $n: not $n processes: $(cat "$tmp/out")"
      cmp -s "$tmp/s0/workspace.csv" "$tmp/m$n/workspace.csv" && pass "mpirun -n $n: workspace.csv byte-identical to one process" ||
        fail "mpirun -n $n: workspace.csv differs"
    else
      fail "mpirun -n $n: $(tail -3 "$tmp/err")"
    fi
  done
  mkdir -p "$tmp/r"
  cp "$tmp/s0/workspace.spec.json" "$tmp/r/"
  head -5 "$tmp/s0/workspace.journal" >"$tmp/r/workspace.journal"
  if mpi 2 "$mmsim" workspace "$tmp/sky.json" --out "$tmp/r" --resume >/dev/null 2>"$tmp/err"; then
    grep -q "resuming: 5 of 16 points done, 11 to go" "$tmp/err" || fail "resume count: $(head -2 "$tmp/err")"
    cmp -s "$tmp/s0/workspace.csv" "$tmp/r/workspace.csv" && pass "--resume under mpirun -n 2: workspace.csv byte-identical" ||
      fail "--resume under mpirun -n 2: workspace.csv differs"
  else
    fail "--resume under mpirun -n 2: $(tail -3 "$tmp/err")"
  fi
fi

[ $fails -eq 0 ] && echo "test_cli_workspace_mpi: all passed" || { echo "test_cli_workspace_mpi: $fails failed" >&2; exit 1; }
