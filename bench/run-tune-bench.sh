#!/usr/bin/env bash
# Speed of `mmsim tune` (issue 23), called by `make bench`:
#  1. a 200-evaluation BOBYQA tune of the LAR's 4 LCM gain groups (scenarios/tune/lar-lcm-gains.json:
#     4 starts, each evaluation a 15 s LAR run under the paper's gust) in one process, pinned to
#     one core (taskset); target < 10 s;
#  2. the same tune under `mpirun -n 1` and `-n 2` (each free rank draws the next start), and the
#     ratio of their times; target >= 1.8 on 2 cores. Two ratios: of the wall times of mpirun
#     (which include Open MPI's start-up, the same for 1 and 2 ranks) and of the tunes' own times
#     (the `in X s` mmsim prints: from the first evaluation to the outputs). The ranks are not
#     pinned to cores (--bind-to none): on a machine shared with other work a rank pinned to a
#     busy core cannot move to an idle one.
#  3. what judges the ratio on a loaded machine, from the same runs: the CPU time of each rank
#     (/usr/bin/time inside mpirun) and the ratio of the one rank's CPU to the busier of the two
#     ranks' (the critical path in CPU); and the ideal speedup the starts allow, from their lengths
#     (the sum of each start's evaluation times in the one-rank tune.csv, dealt in draw order to
#     the first free of 2 ranks, as the shared counter deals them): total / the longest rank.
# Open MPI runs with the ob1 messaging layer over shared memory (pml ob1, btl self,vader): on one
# machine that is all it needs, and it starts 0.2-0.25 s faster than the default, which probes UCX
# (measured here: 0.30-0.41 s against 0.52-0.58 s from launch to the first evaluation, at load 8-9).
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
export OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_pml=ob1 OMPI_MCA_btl=self,vader
pin=; command -v taskset >/dev/null && pin="taskset -c 0"

echo "tune bench: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at the start"
evals=0
wall() {   # "wall-seconds own-seconds out-dir" of a tune command, its output into $tmp/last
  local TIMEFORMAT='%R' out
  out=$(mktemp -d -p "$tmp")
  { time "$@" --out "$out" >"$tmp/last" 2>&1; } 2>"$tmp/time" || { cat "$tmp/last" >&2; exit 1; }
  echo "$(cat "$tmp/time") $(grep -o ' in [0-9.e+-]* s;' "$tmp/last" | tr -dc '0-9.e+-') $out"
}
cpus() {   # the ranks' CPU seconds (user + system) of the last run, one per line (mpirun may join
           # two ranks' lines into one)
  grep -o 'rank_cpu [0-9.]* [0-9.]*' "$tmp/last" | awk '{ print $2 + $3 }'
}
one=() m1=() m2=() o1=() o2=() c1=() c2=() ideal=()
mpi="mpirun --bind-to none"
rt=(/usr/bin/time -f "rank_cpu %U %S")
for r in $(seq "$reps"); do
  read -r a _ _ <<<"$(wall $pin "$mmsim" tune "$spec")"; one+=("$a")
  read -r a b d <<<"$(wall $mpi -n 1 "${rt[@]}" "$mmsim" tune "$spec")"; m1+=("$a"); o1+=("$b"); c1+=("$(cpus)")
  # the ideal speedup on 2 ranks from this run's start lengths
  ideal+=("$(python3 - "$d/tune.csv" <<'PY'
import csv, sys
from collections import defaultdict
L = defaultdict(float)
for row in csv.DictReader(open(sys.argv[1])):
    L[int(row["start"])] += float(row["wall_s"])
free = [0.0, 0.0]
for u in sorted(L):              # the baseline (-1) first, then the starts, as the counter deals them
    k = free.index(min(free))
    free[k] += L[u]
print(f"{sum(L.values()) / max(free):.2f}")
PY
)")
  read -r a b _ <<<"$(wall $mpi -n 2 "${rt[@]}" "$mmsim" tune "$spec")"; m2+=("$a"); o2+=("$b")
  c2+=("$(cpus | sort -g | tr '\n' ' ')")
done
best() { printf '%s\n' "$@" | sort -g | head -1; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }
b1=$(best "${one[@]}") bm1=$(best "${m1[@]}") bm2=$(best "${m2[@]}") bo1=$(best "${o1[@]}") bo2=$(best "${o2[@]}")
evals=$(grep -o '^tune: [0-9]*' "$tmp/last" | cut -d' ' -f2)
echo "  200-evaluation BOBYQA tune of the LAR's 4 LCM gains, one process on one core: ${b1} s (target < 10 s; ${evals} evaluations, runs of 15 s simulated)"
echo "  the same under mpirun -n 1: ${bm1} s, -n 2: ${bm2} s wall: $(ratio "$bm1" "$bm2")x; the tune's own time ${bo1} s and ${bo2} s: $(ratio "$bo1" "$bo2")x (target >= 1.8x; 4 starts)"
for r in $(seq 0 $((reps - 1))); do
  read -r lo hi <<<"${c2[$r]}"
  [ -n "$hi" ] || { echo "  run $((r + 1)): CPU of 1 rank ${c1[$r]} s; the 2 ranks' CPU times were not both found"; continue; }
  echo "  run $((r + 1)): CPU of 1 rank ${c1[$r]} s; of 2 ranks ${lo} s and ${hi} s (sum $(awk -v a="$lo" -v b="$hi" 'BEGIN { printf "%.2f", a + b }') s): 1 rank / the busier rank $(ratio "${c1[$r]}" "$hi")x; ideal from the start lengths $(printf '%s' "${ideal[$r]}")x"
done
echo "  best of $reps, load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
