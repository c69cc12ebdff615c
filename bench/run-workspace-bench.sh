#!/usr/bin/env bash
# Speed of `mmsim workspace` (issue 24), called by `make bench`:
#  1. the 13 x 24 LAR sky map (scenarios/workspace/lar-sky.json) with static and stiffness only,
#     in one process, the whole command from start to exit; target < 2 s on one core;
#  2. the same map with closed_loop (a 30 s hold per point) under `mpirun -n 1` and `-n 2`;
#     targets < 60 s on 2 ranks and >= 1.8x faster on 2 than on 1.
# Part 1 is repeated REPS times (default 3) and the best kept; part 2 runs WS_CL_REPS times
# (default 1: a minute or more each). The machine may be shared: the load average is printed.
# Reports; fails only if a map fails. WS_HOLD_S (default 30) shortens the hold for a quick look.
# usage: bench/run-workspace-bench.sh PATH/TO/mmsim
set -euo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
case "$mmsim" in /*) ;; *) mmsim="$PWD/$mmsim" ;; esac
cd "$(dirname "$0")/.."
reps=${REPS:-3}
cl_reps=${WS_CL_REPS:-1}
hold=${WS_HOLD_S:-30}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
export OMPI_MCA_btl_vader_single_copy_mechanism=none

/usr/bin/python3 - "$PWD" "$tmp" "$hold" <<'PY'
import json, sys
root, tmp, hold = sys.argv[1], sys.argv[2], float(sys.argv[3])
s = json.load(open(root + "/scenarios/workspace/lar-sky.json"))
s["scenario"] = root + "/scenarios/lar-spatial.json"
s["hold_s"] = hold
json.dump(s, open(tmp + "/cl.json", "w"))
s["checks"] = ["static", "stiffness"]
json.dump(s, open(tmp + "/static.json", "w"))
PY
best() { sort -g | head -1; }
measure() {   # file, command...: one line "wall cpu" appended
  local f=$1; shift
  local TIMEFORMAT='%R %U %S'
  { time "$@" >"$tmp/out.txt" 2>/dev/null; } 2>"$tmp/time"
  awk '{ printf "%.3f %.3f\n", $1, $2 + $3 }' "$tmp/time" >>"$f"
}
echo "workspace bench: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at the start"
: >"$tmp/st"
for r in $(seq "$reps"); do
  rm -rf "$tmp/o"
  measure "$tmp/st" "$mmsim" workspace "$tmp/static.json" --out "$tmp/o"
done
[ "$(grep -c ',ok,' "$tmp/o/workspace.csv")" = 312 ] || { echo "workspace bench: the static map did not give 312 ok points"; exit 1; }
sw=$(cut -d' ' -f1 "$tmp/st" | best); sc=$(cut -d' ' -f2 "$tmp/st" | best)
awk -v w="$sw" -v c="$sc" -v reps="$reps" -v all="$(tr '\n' ';' <"$tmp/st")" 'BEGIN {
  printf "workspace bench: 13 x 24 LAR sky, static + stiffness, one process, best of %d (wall, CPU: %s): %.3f s wall, %.3f s CPU, %.2f ms per point (target < 2 s: %s)\n",
         reps, all, w, c, 1000 * w / 312, (w < 2 ? "met" : "MISSED") }'

if ! command -v mpirun >/dev/null; then echo "workspace bench: no mpirun, the closed-loop map not measured"; exit 0; fi
: >"$tmp/n1"; : >"$tmp/n2"
for r in $(seq "$cl_reps"); do
  for n in 1 2; do
    rm -rf "$tmp/c$n"
    measure "$tmp/n$n" timeout 900 mpirun --oversubscribe -n "$n" "$mmsim" workspace "$tmp/cl.json" --out "$tmp/c$n"
    [ "$n" = 2 ] && sed -n 's/.*points per rank: //p' "$tmp/out.txt" >"$tmp/ranks"
  done
done
cmp -s "$tmp/c1/workspace.csv" "$tmp/c2/workspace.csv" || { echo "workspace bench: -n 1 and -n 2 maps differ"; exit 1; }
w1=$(cut -d' ' -f1 "$tmp/n1" | best); w2=$(cut -d' ' -f1 "$tmp/n2" | best)
c1=$(cut -d' ' -f2 "$tmp/n1" | best); c2=$(cut -d' ' -f2 "$tmp/n2" | best)
awk -v w1="$w1" -v w2="$w2" -v c1="$c1" -v c2="$c2" -v hold="$hold" -v ranks="$(cat "$tmp/ranks")" -v la="$(cut -d' ' -f1-3 /proc/loadavg)" 'BEGIN {
  printf "workspace bench: 13 x 24 LAR sky with closed_loop (%g s hold per point): mpirun -n 1 %.1f s wall (CPU %.1f s), -n 2 %.1f s wall " \
         "(CPU %.1f s), speed-up %.2fx; targets < 60 s on 2 ranks: %s, >= 1.8x: %s (points per rank %s; load average %s at the end: on a shared " \
         "machine the wall times are mostly the others\047 load; the CPU times are the steadier measure)\n",
         hold, w1, c1, w2, c2, w1 / w2, (w2 < 60 ? "met" : "MISSED"), (w1 / w2 >= 1.8 ? "met" : "MISSED"), ranks, la }'
