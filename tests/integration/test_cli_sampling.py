"""A run does not depend on how often it is sampled (issue 20's leftover: GLPK's warm start made
runs with the tension LP depend on it). The same scenario written at 100 Hz and at 50 Hz gives
byte-identical run.csv rows at the times both write: planar-2x6 (the LP), the LAR and the
three-body chain with the LP, the LAR on catenary tethers with the tensions on the robot's own
cable models. The integrator's steps never depend on the output times; a frame between them is
a look that leaves the controller and the LP's basis as it found them."""
import csv
import json
import os
import subprocess
import tempfile

from mmsim_harness import ROOT, check, mmsim_path

CASES = [("scenarios/planar-2x6.json", None), ("scenarios/lar-spatial.json", "feasible"),
         ("scenarios/chain-3.json", "feasible"), ("scenarios/control/lar-catenary-robot.json", "feasible")]


def run(tmp, src, rate, resolver):
    d = json.loads((ROOT / src).read_text())
    d["output_rate"] = rate
    d["duration"] = 8
    if resolver:
        d["resolver"] = resolver
    if isinstance(d.get("robot"), str) and "/" not in d["robot"]:
        name = d["robot"]
        d["robot"] = str(ROOT / "robots" / (name if name.endswith(".json") else name + ".json"))
    tag = f"{os.path.basename(src)}-{rate}"
    path = os.path.join(tmp, tag + ".json")
    with open(path, "w") as f:
        json.dump(d, f)
    out = os.path.join(tmp, tag)
    p = subprocess.run([mmsim_path(), "run", "--scenario", path, "--out", out], capture_output=True, text=True,
                       timeout=300)
    check(p.returncode == 0, f"{src} at {rate} Hz: exit {p.returncode}: {p.stderr[-500:]}")
    with open(os.path.join(out, "run.csv")) as f:
        rows = list(csv.reader(f))
    return rows[0], {r[0]: r for r in rows[1:]}


def main():
    with tempfile.TemporaryDirectory(prefix="mmsim-sampling-") as tmp:
        for src, resolver in CASES:
            head, fast = run(tmp, src, 100, resolver)
            head2, slow = run(tmp, src, 50, resolver)
            check(head == head2, f"{src}: the columns differ between the two rates")
            common = [t for t in slow if t in fast]
            check(len(common) >= 400 and len(fast) >= 2 * len(slow) - 2,
                  f"{src}: {len(fast)} and {len(slow)} rows, {len(common)} at common times")
            differ = [t for t in common if fast[t] != slow[t]]
            where = ""
            if differ:
                t = differ[0]
                k = next(i for i, (a, b) in enumerate(zip(fast[t], slow[t])) if a != b)
                where = f": first at t = {t}, {head[k]} {fast[t][k]} at 100 Hz, {slow[t][k]} at 50 Hz"
            check(not differ, f"{src} ({resolver or 'its resolver'}): {len(differ)} of {len(common)} rows differ{where}")
            print(f"{src} ({resolver or 'its resolver'}): {len(common)} rows at common times, all identical")
    print("ok")


if __name__ == "__main__":
    main()
