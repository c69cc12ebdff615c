#!/usr/bin/env bash
# Speed of `mmsim tune` (issue 23), called by `make bench`:
#  1. a 200-evaluation BOBYQA tune of the LAR's 4 LCM gain groups (scenarios/tune/lar-lcm-gains.json:
#     4 starts, each evaluation a 15 s LAR run under the paper's gust) in one process, pinned to
#     one core (taskset); target < 10 s;
#  2. the same tune under `mpirun -n 1` and `-n 2` (each free rank draws the next start), and the
#     ratio of their times; target >= 1.8 on 2 cores. Two ratios: of the wall times of mpirun
#     (which include Open MPI's start-up, ~1 s here, the same for 1 and 2 ranks) and of the
#     tunes' own times (the `in X s` mmsim prints: from the first evaluation to the outputs).
#     The ranks are not pinned to cores (--bind-to none): on a machine shared with other work a
#     rank pinned to a busy core cannot move to an idle one.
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
wall() {   # "wall-seconds own-seconds" of a tune command, its output into $tmp/last
  local TIMEFORMAT='%R' out
  out=$(mktemp -d -p "$tmp")
  { time "$@" --out "$out" >"$tmp/last" 2>&1; } 2>"$tmp/time" || { cat "$tmp/last" >&2; exit 1; }
  echo "$(cat "$tmp/time") $(grep -o ' in [0-9.e+-]* s;' "$tmp/last" | tr -dc '0-9.e+-')"
}
one=() m1=() m2=() o1=() o2=()
mpi="mpirun --bind-to none"
for r in $(seq "$reps"); do
  read -r a _ <<<"$(wall $pin "$mmsim" tune "$spec")"; one+=("$a")
  read -r a b <<<"$(wall $mpi -n 1 "$mmsim" tune "$spec")"; m1+=("$a"); o1+=("$b")
  read -r a b <<<"$(wall $mpi -n 2 "$mmsim" tune "$spec")"; m2+=("$a"); o2+=("$b")
done
best() { printf '%s\n' "$@" | sort -g | head -1; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }
b1=$(best "${one[@]}") bm1=$(best "${m1[@]}") bm2=$(best "${m2[@]}") bo1=$(best "${o1[@]}") bo2=$(best "${o2[@]}")
evals=$(grep -o '^tune: [0-9]*' "$tmp/last" | cut -d' ' -f2)
echo "  200-evaluation BOBYQA tune of the LAR's 4 LCM gains, one process on one core: ${b1} s (target < 10 s; ${evals} evaluations, runs of 15 s simulated)"
echo "  the same under mpirun -n 1: ${bm1} s, -n 2: ${bm2} s wall: $(ratio "$bm1" "$bm2")x; the tune's own time ${bo1} s and ${bo2} s: $(ratio "$bo1" "$bo2")x (target >= 1.8x; 4 starts)"
echo "  best of $reps, load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
