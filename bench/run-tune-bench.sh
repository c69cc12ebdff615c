#!/usr/bin/env bash
# Speed of `mmsim tune` (issue 23), called by `make bench`:
#  1. a 200-evaluation BOBYQA tune of the LAR's 4 LCM gain groups (scenarios/tune/lar-lcm-gains.json:
#     4 starts, each evaluation a 15 s LAR run under the paper's gust) in one process, pinned to
#     one core (taskset); target < 10 s;
#  2. the same tune under `mpirun -n 1` and `-n 2` (starts over the ranks), and the ratio of
#     their wall times; target >= 1.8 on 2 cores.
# Each measurement is repeated REPS times (default 3), alternating, and the best is kept: the
# machine may be shared, so the load average is printed with the figures. Reports; fails only
# if a tune fails.
# usage: bench/run-tune-bench.sh PATH/TO/mmsim
set -euo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
case "$mmsim" in /*) ;; *) mmsim="$PWD/$mmsim" ;; esac
cd "$(dirname "$0")/.."
reps=${REPS:-3}
spec=scenarios/tune/lar-lcm-gains.json
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
export OMPI_MCA_btl_vader_single_copy_mechanism=none
pin=; command -v taskset >/dev/null && pin="taskset -c 0"

echo "tune bench: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at the start"
evals=0
wall() {   # wall seconds of a command, the tune's output into $tmp/last
  local TIMEFORMAT='%R' out
  out=$(mktemp -d -p "$tmp")
  { time "$@" --out "$out" >"$tmp/last" 2>&1; } 2>"$tmp/time" || { cat "$tmp/last" >&2; exit 1; }
  cat "$tmp/time"
}
one=() m1=() m2=()
for r in $(seq "$reps"); do
  one+=("$(wall $pin "$mmsim" tune "$spec")")
  m1+=("$(wall mpirun -n 1 "$mmsim" tune "$spec")")
  m2+=("$(wall mpirun -n 2 "$mmsim" tune "$spec")")
done
best() { printf '%s\n' "$@" | sort -g | head -1; }
b1=$(best "${one[@]}") bm1=$(best "${m1[@]}") bm2=$(best "${m2[@]}")
evals=$(grep -o '^tune: [0-9]*' "$tmp/last" | cut -d' ' -f2)
echo "  200-evaluation BOBYQA tune of the LAR's 4 LCM gains, one process on one core: ${b1} s (target < 10 s; ${evals} evaluations, runs of 15 s simulated)"
echo "  the same under mpirun -n 1: ${bm1} s, -n 2: ${bm2} s: $(awk -v a="$bm1" -v b="$bm2" 'BEGIN { printf "%.2f", a / b }')x (target >= 1.8x; 4 starts)"
echo "  best of $reps, load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
