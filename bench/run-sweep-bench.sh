#!/usr/bin/env bash
# Speed of `mmsim sweep` (issue 13), called by `make bench`:
#  1. overhead per run over the bare simulation: `mmsim sweep` of 1000 runs of the paper
#     scenario in one process (the whole command: start, spec check, runs, outputs) against
#     bench_sweep's loop of ssim_create + ssim_advance at 100 Hz + ssim_destroy of the same runs;
#     target <= 10 %;
#  2. runs/s of a sweep of the paper scenario under `mpirun -n 1` and `-n 2`, and their ratio;
#     target >= 1.8 on 2 cores;
#  3. runs/s of a spatial sweep (the LAR scenario, 2 s simulated, a Monte-Carlo draw of the
#     LCM's mass per run) in one process and under `mpirun -n 1` and `-n 2` (issue 14).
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
best() { sort -g | head -1; }

echo "sweep bench: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at the start"
# wall and CPU (user + sys) seconds of a command, one line "wall cpu" appended to $1
measure() {
  local f=$1; shift
  local TIMEFORMAT='%R %U %S'
  { time "$@" >/dev/null 2>&1; } 2>"$tmp/time"
  awk '{ printf "%.3f %.3f\n", $1, $2 + $3 }' "$tmp/time" >>"$f"
}
: >"$tmp/bare"; : >"$tmp/sweep"
for r in $(seq "$reps"); do
  measure "$tmp/bare" "$bare" "$runs"
  rm -rf "$tmp/o"
  measure "$tmp/sweep" "$mmsim" sweep "$tmp/bench.json" --out "$tmp/o"
done
echo "sweep bench: (wall s, CPU s) of each repetition: bare $(tr '\n' ';' <"$tmp/bare")  sweep $(tr '\n' ';' <"$tmp/sweep")"
# the best wall and the best CPU time of each, over the repetitions
bw=$(cut -d' ' -f1 "$tmp/bare" | best); bc=$(cut -d' ' -f2 "$tmp/bare" | best)
sw=$(cut -d' ' -f1 "$tmp/sweep" | best); sc=$(cut -d' ' -f2 "$tmp/sweep" | best)
awk -v bw="$bw" -v bc="$bc" -v sw="$sw" -v sc="$sc" -v n="$runs" -v reps="$reps" 'BEGIN {
  ow = 100 * (sw / bw - 1); oc = 100 * (sc / bc - 1)
  printf "sweep bench: %d runs of the paper scenario in one process, best of %d: bare simulation %.3f ms/run " \
         "(CPU %.3f), mmsim sweep %.3f ms/run (CPU %.3f), the whole command from start to exit\n",
         n, reps, 1000 * bw / n, 1000 * bc / n, 1000 * sw / n, 1000 * sc / n
  printf "sweep bench: overhead per run %+.1f %% in wall time, %+.1f %% in CPU time (target <= 10 %%: %s)\n",
         ow, oc, (oc <= 10 ? "met in CPU time" : "MISSED in CPU time") (ow <= 10 ? ", met in wall time" : ", missed in wall time") }'

if ! command -v mpirun >/dev/null; then echo "sweep bench: no mpirun, -n 1/-n 2 not measured"; exit 0; fi
: >"$tmp/n1"; : >"$tmp/n2"
for r in $(seq "$reps"); do
  for n in 1 2; do
    rm -rf "$tmp/m"
    # runs/s as the sweep reports it (from the first run handed out to the last row received), and
    # the CPU seconds of mpirun and its ranks; --bind-to none because on a shared machine a rank
    # pinned to a busy core cannot move to the idle one
    TIMEFORMAT='%U %S'
    { time mpirun --bind-to none -n $n "$mmsim" sweep "$tmp/mpi.json" --out "$tmp/m" >"$tmp/m.out" 2>/dev/null; } 2>"$tmp/time"
    rate=$(sed -E 's/.*\(([0-9.]+) runs\/s\).*/\1/' "$tmp/m.out")
    # busy fraction: the runs' own wall time over processes x the sweep's wall time (1 = no rank
    # ever waited for work, whatever else ran on the machine)
    wall=$(sed -nE 's/.* in ([0-9.e+-]+) s \(.*/\1/p' "$tmp/m.out")
    busy=$(awk -F, -v n=$n -v w="$wall" 'NR > 1 { s += $NF } END { printf "%.4f", s / (n * w) }' "$tmp/m/sweep.csv")
    awk -v r="$rate" -v n="$mpi_runs" -v b="$busy" '{ printf "%s %.6f %s\n", r, n / ($1 + $2), b }' "$tmp/time" >>"$tmp/n$n"
  done
done
echo "sweep bench: (runs/s, runs per CPU s, busy fraction) of each repetition: -n 1 $(tr '\n' ';' <"$tmp/n1")  -n 2 $(tr '\n' ';' <"$tmp/n2")"
r1=$(cut -d' ' -f1 "$tmp/n1" | sort -g | tail -1); r2=$(cut -d' ' -f1 "$tmp/n2" | sort -g | tail -1)
c1=$(cut -d' ' -f2 "$tmp/n1" | sort -g | tail -1); c2=$(cut -d' ' -f2 "$tmp/n2" | sort -g | tail -1)
b2=$(cut -d' ' -f3 "$tmp/n2" | sort -g | tail -1)
awk -v r1="$r1" -v r2="$r2" -v c1="$c1" -v c2="$c2" -v b2="$b2" -v n="$mpi_runs" -v reps="$reps" 'BEGIN {
  printf "sweep bench: %d runs under mpirun, best of %d: -n 1 %.1f runs/s, -n 2 %.1f runs/s: scaling %.2f " \
         "(target >= 1.8 on 2 cores: %s)\n", n, reps, r1, r2, r2 / r1, (r2 / r1 >= 1.8 ? "met" : "MISSED")
  printf "sweep bench: runs per CPU second (all ranks and mpirun): -n 1 %.1f, -n 2 %.1f (ratio %.2f; 1 = no CPU lost to the distribution)\n",
         c1, c2, c2 / c1
  printf "sweep bench: -n 2: the ranks were busy running scenarios %.1f %% of the sweep (best of %d)\n", 100 * b2, reps }'

# ---- 3. a spatial sweep ---------------------------------------------------------------------
sp_runs=${BENCH_SPATIAL_RUNS:-300}
printf '{"scenario": "%s/scenarios/lar-spatial.json", "grid": {"duration": [2]}, "random": {"samples": %d, "vars": {"robot.bodies[0].mass": {"uniform": [2400, 2600]}}}}\n' \
  "$PWD" "$sp_runs" >"$tmp/spatial.json"
echo "sweep bench: spatial sweep, load average $(cut -d' ' -f1-3 /proc/loadavg) at its start"
: >"$tmp/s0"; : >"$tmp/s1"; : >"$tmp/s2"
# one line "runs/s runs-per-CPU-second" per repetition: the rate the sweep reports, and its runs
# over the CPU seconds of every process (steadier than wall time on a shared machine)
spatial_run() {
  local f=$1; shift
  rm -rf "$tmp/s"
  TIMEFORMAT='%U %S'
  { time "$@" sweep "$tmp/spatial.json" --out "$tmp/s" >"$tmp/s.out" 2>/dev/null; } 2>"$tmp/time"
  rate=$(sed -E 's/.*\(([0-9.]+) runs\/s\).*/\1/' "$tmp/s.out")
  awk -v r="$rate" -v n="$sp_runs" '{ printf "%s %.1f\n", r, n / ($1 + $2) }' "$tmp/time" >>"$f"
}
for r in $(seq "$reps"); do
  spatial_run "$tmp/s0" "$mmsim"
  spatial_run "$tmp/s1" mpirun --bind-to none -n 1 "$mmsim"
  spatial_run "$tmp/s2" mpirun --bind-to none -n 2 "$mmsim"
done
echo "sweep bench: spatial (runs/s, runs per CPU s) of each repetition: one process $(tr '\n' ';' <"$tmp/s0")  -n 1 $(tr '\n' ';' <"$tmp/s1")  -n 2 $(tr '\n' ';' <"$tmp/s2")"
s0=$(cut -d' ' -f1 "$tmp/s0" | sort -g | tail -1); s1=$(cut -d' ' -f1 "$tmp/s1" | sort -g | tail -1); s2=$(cut -d' ' -f1 "$tmp/s2" | sort -g | tail -1)
c0=$(cut -d' ' -f2 "$tmp/s0" | sort -g | tail -1); c1=$(cut -d' ' -f2 "$tmp/s1" | sort -g | tail -1); c2=$(cut -d' ' -f2 "$tmp/s2" | sort -g | tail -1)
awk -v s0="$s0" -v s1="$s1" -v s2="$s2" -v c0="$c0" -v c1="$c1" -v c2="$c2" -v n="$sp_runs" -v reps="$reps" 'BEGIN {
  printf "sweep bench: %d spatial runs (LAR, 2 s simulated each), best of %d: one process %.1f runs/s, " \
         "mpirun -n 1 %.1f runs/s, -n 2 %.1f runs/s: scaling %.2f\n", n, reps, s0, s1, s2, s2 / s1
  printf "sweep bench: spatial runs per CPU second (all processes): one process %.1f, -n 1 %.1f, -n 2 %.1f\n", c0, c1, c2 }'
echo "sweep bench: load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
