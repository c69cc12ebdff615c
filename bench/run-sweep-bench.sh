#!/usr/bin/env bash
# Speed of `mmsim sweep` (issue 13), called by `make bench`:
#  1. overhead per run over the bare simulation: `mmsim sweep` of 1000 runs of the paper
#     scenario in one process (the whole command: start, spec check, runs, outputs) against
#     bench_sweep's loop of sim_create + sim_advance at 100 Hz + sim_destroy of the same runs;
#     target <= 10 %;
#  2. runs/s of a sweep of the paper scenario under `mpirun -n 1` and `-n 2`, and their ratio;
#     target >= 1.8 on 2 cores.
# Each measurement is repeated REPS times (default 3), alternating, and the best is kept: the
# machine may be shared, so the load average is printed with the figures. Reports; fails only
# if a run fails.
# usage: bench/run-sweep-bench.sh PATH/TO/mmsim PATH/TO/bench_sweep
set -euo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim PATH/TO/bench_sweep}
bare=${2:?usage: $0 PATH/TO/mmsim PATH/TO/bench_sweep}
case "$mmsim" in /*) ;; *) mmsim="$PWD/$mmsim" ;; esac
case "$bare" in /*) ;; *) bare="$PWD/$bare" ;; esac
cd "$(dirname "$0")/.."
reps=${REPS:-3}
runs=${BENCH_SWEEP_RUNS:-1000}
mpi_runs=${BENCH_MPI_RUNS:-600}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
export OMPI_MCA_btl_vader_single_copy_mechanism=none

spec() { printf '{"scenario": "%s/scenarios/paper.json", "random": {"samples": %d}}\n' "$PWD" "$1" >"$2"; }
spec "$runs" "$tmp/bench.json"
spec "$mpi_runs" "$tmp/mpi.json"
now() { date +%s.%N; }
best() { sort -g | head -1; }

echo "sweep bench: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at the start"
: >"$tmp/bare"; : >"$tmp/sweep"
for r in $(seq "$reps"); do
  "$bare" "$runs" | sed -E 's/.* runs in ([0-9.]+) s.*/\1/' >>"$tmp/bare"
  rm -rf "$tmp/o"
  t0=$(now)
  "$mmsim" sweep "$tmp/bench.json" --out "$tmp/o" >/dev/null 2>&1
  t1=$(now)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.6f\n", b - a }' >>"$tmp/sweep"
done
b=$(best <"$tmp/bare"); s=$(best <"$tmp/sweep")
awk -v b="$b" -v s="$s" -v n="$runs" -v reps="$reps" 'BEGIN {
  over = 100 * (s / b - 1)
  printf "sweep bench: %d runs of the paper scenario, best of %d: bare simulation %.3f s (%.3f ms/run), " \
         "mmsim sweep %.3f s (%.3f ms/run): overhead %+.1f %% per run (target <= 10 %%: %s)\n",
         n, reps, b, 1000 * b / n, s, 1000 * s / n, over, over <= 10 ? "met" : "MISSED" }'

if ! command -v mpirun >/dev/null; then echo "sweep bench: no mpirun, -n 1/-n 2 not measured"; exit 0; fi
: >"$tmp/n1"; : >"$tmp/n2"
for r in $(seq "$reps"); do
  for n in 1 2; do
    rm -rf "$tmp/m"
    # runs/s as the sweep reports it: from the first run handed out to the last row received
    mpirun -n $n "$mmsim" sweep "$tmp/mpi.json" --out "$tmp/m" 2>/dev/null |
      sed -E 's/.*\(([0-9.]+) runs\/s\).*/\1/' >>"$tmp/n$n"
  done
done
r1=$(sort -g "$tmp/n1" | tail -1); r2=$(sort -g "$tmp/n2" | tail -1)
awk -v r1="$r1" -v r2="$r2" -v n="$mpi_runs" -v reps="$reps" 'BEGIN {
  printf "sweep bench: %d runs under mpirun, best of %d: -n 1 %.1f runs/s, -n 2 %.1f runs/s: scaling %.2f " \
         "(target >= 1.8 on 2 cores: %s)\n", n, reps, r1, r2, r2 / r1, r2 / r1 >= 1.8 ? "met" : "MISSED" }'
echo "sweep bench: load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
