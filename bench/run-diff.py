#!/usr/bin/python3
"""Issue 20's contract on round-off: every shipped scenario (scenarios/*.json, scenarios/control/*.json)
run by two mmsim binaries, and per scenario the largest run.csv difference of a column relative to
that column's largest magnitude, and the largest relative difference of the summary.json figures
both share (wall-clock figures and the quaternion-norm drift, which is round-off itself, left out).
The contract: within 1e-6 each, the step counts within 10 %. Figures, not a test.
Some runs move by more than that at any change of their round-off: the "floor" columns are what
the OLD binary itself does when only solver.atol moves by 1, 2, 3 ulps (the scenario copied to a
temporary folder, its robot file inlined), the largest of the three; "ok" when a difference is
within 1e-6 or within that floor.
usage: bench/run-diff.py OLD_MMSIM NEW_MMSIM [SCENARIO...]"""
import csv, glob, json, math, os, subprocess, sys, tempfile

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


def nudged(scen, k, path):
    """scen with solver.atol k ulps up and its robot inlined, written to path; None without a solver.atol"""
    s = json.load(open(scen))
    if "atol" not in s.get("solver", {}):
        return None
    for _ in range(k):
        s["solver"]["atol"] = math.nextafter(s["solver"]["atol"], math.inf)
    if isinstance(s.get("robot"), str):
        base = os.path.dirname(os.path.abspath(scen))
        name = s["robot"]
        f = os.path.join(base, name) if name.endswith(".json") else os.path.join(base, "..", "robots", name + ".json")
        if not os.path.exists(f):
            f = os.path.join(os.path.dirname(base), "..", "robots", name + ".json")
        s["robot"] = json.load(open(f))
    json.dump(s, open(path, "w"))
    return path


def floor(old, scen, ref, tmp, i):
    worst = [0.0, 0.0]
    for k in (1, 2, 3):
        f = nudged(scen, k, f"{tmp}/n{i}_{k}.json")
        r = compare(ref, run(old, f, f"{tmp}/f{i}_{k}")) if f else None
        if r is None:
            return None
        worst = [max(worst[0], r[0]), max(worst[1], r[2])]
    return worst


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    old, new = sys.argv[1], sys.argv[2]
    scens = sys.argv[3:] or sorted(glob.glob("scenarios/*.json") + glob.glob("scenarios/control/*.json"))
    tmp = tempfile.mkdtemp()
    print(f"  {'scenario':40s} {'run.csv':>9s} {'(column)':18s} {'summary':>9s} {'(figure)':28s} {'steps':>12s}"
          f" {'floor csv':>9s} {'summary':>9s}")
    for i, scen in enumerate(scens):
        ref = run(old, scen, f"{tmp}/a{i}")
        r = compare(ref, run(new, scen, f"{tmp}/b{i}"))
        if r is None:
            print(f"  {scen:40s} not comparable (a run failed, or its columns or rows differ)")
            continue
        w, col, sw, key, n0, n1 = r
        fl = floor(old, scen, ref, tmp, i) if w > 1e-6 or sw > 1e-6 else [0.0, 0.0]
        fs = f"{fl[0]:9.1e} {fl[1]:9.1e}" if fl else f"{'-':>9s} {'-':>9s}"
        ok = fl is not None and (w <= 1e-6 or w <= fl[0]) and (sw <= 1e-6 or sw <= fl[1])
        print(f"  {scen:40s} {w:9.1e} {col[:18]:18s} {sw:9.1e} {key[:28]:28s} {n0:5.0f} -> {n1:4.0f} {fs}"
              f" {'ok' if ok else 'OUT'}")
    subprocess.run(["rm", "-rf", tmp])


main()
