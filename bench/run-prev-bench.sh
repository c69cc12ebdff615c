#!/usr/bin/env bash
# The paper scenario and the LAR on this build against a build of the previous release (issue 20, Speed),
# called by bench/run-bench.sh with the mmsim binary: builds git commit BENCH_PREV_COMMIT
# (default 130a996, the release whose paper robot ran on the planar stack) into
# build/bench-prev/ when it is absent (git archive, then `make build/mmsim` there), and runs
# `mmsim run` of both side by side, BENCH_PREV_ROUNDS (default 15) interleaved rounds: the
# previous release on scenarios/paper.json, this build on the same scenario and on its generic
# form (`mmsim scenario --normalize`: the robot file on the one model), at the scenario's own
# rtol and at 1e-8. Prints per case the IDA steps, the real-time factor of the integrator
# (duration / solver.wall_s, best round; what summary.json reports), the CPU time of the whole
# process (best round) and the largest difference of the summary figures both runs share,
# relative to each figure. Targets: the generic paper run at least as fast as the previous
# release, same step counts within 10 %; the LAR (scenarios/lar-spatial.json) at least 2x.
# BENCH_PREV_LAR=1 runs the LAR alone (more rounds in the same time). Figures, not a test: exits
# non-zero only if a run fails.
# usage: bench/run-prev-bench.sh PATH/TO/mmsim
set -euo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
case "$mmsim" in /*) ;; *) mmsim="$PWD/$mmsim" ;; esac
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
commit=${BENCH_PREV_COMMIT:-130a996}
rounds=${BENCH_PREV_ROUNDS:-15}
prev_dir=$(dirname "$mmsim")/bench-prev
prev=$prev_dir/build/mmsim
if [ ! -x "$prev" ]; then
  echo "run-prev-bench: building $commit into $prev_dir (once)"
  rm -rf "$prev_dir"
  mkdir -p "$prev_dir"
  git -C "$root" archive "$commit" | tar -x -C "$prev_dir"
  nice make -C "$prev_dir" --no-print-directory -j"$(nproc)" build/mmsim >"$prev_dir/build.log" 2>&1 ||
    { echo "run-prev-bench: the build of $commit failed (see $prev_dir/build.log)" >&2; exit 1; }
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$mmsim" scenario --normalize scenarios/paper.json >"$tmp/paper-generic.json"

# case: tag|label|binary|scenario|rtol ("" = the scenario's own); the rounds interleave the cases,
# so the other processes' load falls on all alike; CPU time from wait4's rusage
cases=()
for rtol in "" 1e-8; do
  [ "${BENCH_PREV_LAR:-0}" = 1 ] && break
  cases+=("prev|previous release $commit, paper.json|$prev|scenarios/paper.json|$rtol")
  cases+=("this|this build, paper.json|$mmsim|scenarios/paper.json|$rtol")
  cases+=("gen|this build, normalized (generic)|$mmsim|$tmp/paper-generic.json|$rtol")
done
# the LAR (issue 20: at least 2x the previous release), at the scenario's own rtol
cases+=("prev-lar|previous release $commit, lar-spatial.json|$prev|scenarios/lar-spatial.json|")
cases+=("this-lar|this build, lar-spatial.json|$mmsim|scenarios/lar-spatial.json|")
echo "the paper scenario and the LAR, this build vs the previous release ($commit), $rounds interleaved rounds," \
  "load average $(cut -d' ' -f1-3 /proc/loadavg):"
/usr/bin/python3 - "$tmp" "$rounds" "${cases[@]}" <<'PY'
import json, os, subprocess, sys
tmp, rounds, cases = sys.argv[1], int(sys.argv[2]), [c.split("|") for c in sys.argv[3:]]

def flat(d, pre=""):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(flat(v, pre + k + "."))
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            out[pre + k] = float(v)
    return out

wall = [1e300] * len(cases)
cpu = [1e300] * len(cases)
summ = [None] * len(cases)
for r in range(rounds):
    for i, (tag, label, binary, scen, rtol) in enumerate(cases):
        out = f"{tmp}/case{i}"
        args = [binary, "run", "--scenario", scen, "--out", out] + (["--rtol", rtol] if rtol else [])
        with open(f"{tmp}/err", "w") as err:
            p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=err)
            _, status, ru = os.wait4(p.pid, 0)
        if status != 0:
            sys.exit(f"run-prev-bench: {label}: exit {status}: {open(tmp + '/err').read()[-400:]}")
        s = json.load(open(f"{out}/summary.json"))
        summ[i] = s
        wall[i] = min(wall[i], s["solver"]["wall_s"])
        cpu[i] = min(cpu[i], ru.ru_utime + ru.ru_stime)
# figures that depend on timing or on the stack, not on the motion
skip = ("solver.wall_s", "solver.realtime_factor", "solver.quat_norm_drift_max")
print(f"  {'case':42s} {'rtol':>10s} {'steps':>6s} {'RT factor':>10s} {'process CPU':>12s} {'vs prev':>8s} {'summary diff':>13s}")
for i, (tag, label, _, _, rtol) in enumerate(cases):
    base = "prev-lar" if tag.endswith("-lar") else "prev"
    j = next(k for k, c in enumerate(cases) if c[0] == base and c[4] == rtol)
    s, T = summ[i], summ[i]["duration_s"]
    a, b = flat(s), flat(summ[j])
    diff = 0.0
    for k in a.keys() & b.keys():
        scale = max(abs(a[k]), abs(b[k]))
        if k not in skip and scale > 0:
            diff = max(diff, abs(a[k] - b[k]) / scale)
    print(f"  {label:42s} {rtol or 'scenario':>10s} {s['solver']['steps']:6d} {T / wall[i]:9.0f}x {cpu[i] * 1e3:9.1f} ms "
          f"{wall[j] / wall[i]:7.2f}x {diff:13.1e}")
print("  RT factor: duration / solver.wall_s (the integrator, as summary.json reports it), best round;")
print("  process CPU: user + sys of the whole `mmsim run` (CSV and figures included), best round;")
print("  vs prev: the previous release's integrator wall time over this case's, on the same scenario")
print("  (targets: >= 1 for the generic paper run, >= 2 for the LAR); summary diff: largest relative")
print("  difference of the summary figures both share.")
PY
