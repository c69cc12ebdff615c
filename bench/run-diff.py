#!/usr/bin/python3
"""Issue 20's contract on round-off: every shipped scenario (scenarios/*.json, scenarios/control/*.json)
run by two mmsim binaries, and per scenario the largest run.csv difference of a column relative to
that column's largest magnitude, and the largest relative difference of the summary.json figures
both share (wall-clock figures and the quaternion-norm drift, which is round-off itself, left out).
The contract: within 1e-6 each, the step counts within 10 %. Figures, not a test.
usage: bench/run-diff.py OLD_MMSIM NEW_MMSIM [SCENARIO...]"""
import csv, glob, json, os, subprocess, sys, tempfile

SKIP = ("solver.wall_s", "solver.realtime_factor", "solver.quat_norm_drift_max")


def flat(d, pre=""):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(flat(v, pre + k + "."))
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            out[pre + k] = float(v)
    return out


def run(binary, scen, out):
    subprocess.run([binary, "run", "--scenario", scen, "--out", out], stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL, env=dict(os.environ, OPENBLAS_NUM_THREADS="1"))
    rows = list(csv.reader(open(out + "/run.csv"))) if os.path.exists(out + "/run.csv") else []
    summ = json.load(open(out + "/summary.json")) if os.path.exists(out + "/summary.json") else {}
    return rows, flat(summ)


def compare(a, b):
    (ra, sa), (rb, sb) = a, b
    if not ra or not rb or ra[0] != rb[0] or len(ra) != len(rb):
        return None
    worst, col = 0.0, ""
    for c, name in enumerate(ra[0]):
        try:
            xa = [float(r[c]) for r in ra[1:]]
            xb = [float(r[c]) for r in rb[1:]]
        except ValueError:
            if any(r[c] != s[c] for r, s in zip(ra[1:], rb[1:])):
                return None
            continue
        big = max([abs(x) for x in xa + xb] + [0.0])
        d = max([abs(x - y) for x, y in zip(xa, xb)] + [0.0])
        rel = d / big if big > 0 else 0.0
        if rel > worst:
            worst, col = rel, name
    sw, key = 0.0, ""
    for k in sa.keys() & sb.keys():
        scale = max(abs(sa[k]), abs(sb[k]))
        if k not in SKIP and scale > 0 and abs(sa[k] - sb[k]) / scale > sw:
            sw, key = abs(sa[k] - sb[k]) / scale, k
    return worst, col, sw, key, sa.get("solver.steps"), sb.get("solver.steps")


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    old, new = sys.argv[1], sys.argv[2]
    scens = sys.argv[3:] or sorted(glob.glob("scenarios/*.json") + glob.glob("scenarios/control/*.json"))
    tmp = tempfile.mkdtemp()
    print(f"  {'scenario':44s} {'run.csv':>9s} {'(column)':24s} {'summary':>9s} {'(figure)':30s} steps")
    for i, scen in enumerate(scens):
        r = compare(run(old, scen, f"{tmp}/a{i}"), run(new, scen, f"{tmp}/b{i}"))
        if r is None:
            print(f"  {scen:44s} not comparable (a run failed, or its columns or rows differ)")
            continue
        w, col, sw, key, n0, n1 = r
        print(f"  {scen:44s} {w:9.1e} {col[:24]:24s} {sw:9.1e} {key[:30]:30s} {n0:.0f} -> {n1:.0f}")
    subprocess.run(["rm", "-rf", tmp])


main()
