"""Deadlines and the shared scenario limits (issue 19, part 2): a 0.3 s run_timeout_s ends a
long LAR run and a long planar run as `timeout` rows even when the output interval is short
(the deadline is looked at between samples as well as inside each advance); mmsim run, sweep
and create_room refuse output_rate 1e9 and a run of more than 1e7 samples with the same
message; a sweep's random draws the reader refuses are setup_failed rows, not a refusal of the
sweep; truncated normals stay in their interval and lognormals are positive."""
import asyncio
import csv
import json
import os
import subprocess
import sys
import tempfile

from mmsim_harness import ROOT, Server, check, connect, hello, mmsim_path, request

MMSIM = mmsim_path()
LAR = json.load(open(ROOT / "scenarios" / "lar-spatial.json"))
PAPER = json.load(open(ROOT / "scenarios" / "paper.json"))


def sweep(tmp, name, spec, expect_rc=0):
    path = os.path.join(tmp, name + ".json")
    with open(path, "w") as f:
        json.dump(spec, f)
    out = os.path.join(tmp, name)
    p = subprocess.run([MMSIM, "sweep", path, "--out", out], capture_output=True, text=True, timeout=300)
    check(p.returncode == expect_rc, f"{name}: exit {p.returncode}: {p.stderr[-800:]}")
    if expect_rc:
        return p.stderr
    return list(csv.DictReader(open(os.path.join(out, "sweep.csv"))))


def run_msg(tmp, scen):
    path = os.path.join(tmp, "scen.json")
    with open(path, "w") as f:
        json.dump(scen, f)
    p = subprocess.run([MMSIM, "run", "--scenario", path, "--out", os.path.join(tmp, "run")],
                       capture_output=True, text=True, timeout=120)
    check(p.returncode == 2, f"run: exit {p.returncode}: {p.stderr}")
    return p.stderr.strip().split(": ", 2)[-1]


def lar_file(scen):
    s = dict(scen)
    s["robot"] = str(ROOT / "robots" / "lar-spatial.json")
    return s


async def room_msg(scen):
    with Server() as srv:
        ws = await connect(srv)
        await hello(ws)
        r = await request(ws, {"type": "create_room", "id": 1, "scenario": scen})
        await ws.close()
    check(r["type"] == "error", f"create_room: {r}")
    return r["message"].split(": ", 1)[1]


def main():
    tmp = tempfile.mkdtemp(prefix="mmsim-deadlines-")
    # a long run with a 10 ms output interval: each advance reaches its sample in a few steps
    for name, scen in [("lar", lar_file(dict(LAR, duration=3000))), ("paper", dict(PAPER, duration=30000))]:
        rows = sweep(tmp, "timeout_" + name, {"scenario": scen, "grid": {"resolver": ["pinv"]}, "run_timeout_s": 0.3})
        check(len(rows) == 1 and rows[0]["status"] == "timeout", f"{name}: {rows[0]['status']} {rows[0]['message']}")
        check(rows[0]["message"] == "wall-time limit of 0.3 s reached", rows[0]["message"])
        print(f"{name}: run_timeout_s 0.3 -> timeout row after wall_s {float(rows[0]['wall_s']):.3f} s")
    # one check for every entry point, one message
    for bad, field in [({"output_rate": 1e9}, "output_rate"), ({"duration": 1e6, "output_rate": 100}, "duration"),
                       ({"solver": {"rtol": 1e-300}}, "rtol")]:
        want = None
        for kind, base in [("spatial", lar_file(LAR)), ("planar", PAPER)]:
            scen = json.loads(json.dumps(base))
            for k, v in bad.items():
                if isinstance(v, dict):
                    scen.setdefault(k, {}).update(v)
                else:
                    scen[k] = v
            m_run = run_msg(tmp, scen)
            err = sweep(tmp, f"lim_{kind}_{field}", {"scenario": scen, "grid": {"resolver": ["pinv"]}}, expect_rc=2)
            room_scen = dict(scen, robot="lar-spatial") if kind == "spatial" else scen
            m_room = asyncio.run(room_msg(room_scen))
            check(field in m_run and m_run.split(": ", 1)[-1] in err and m_room.endswith(m_run.split(": ", 1)[-1]),
                  f"{kind} {bad}: run '{m_run}', sweep '{err.strip()}', create_room '{m_room}'")
            tail = m_run.split(": ", 1)[-1]
            check(want is None or tail == want, f"{kind} {bad}: '{tail}' differs from the other kind's '{want}'")
            want = tail
    # random draws: a negative mass is a setup_failed row; truncated normals and lognormals
    rows = sweep(tmp, "draws", {"scenario": lar_file(dict(LAR, duration=0.5)),
                                "random": {"samples": 12, "seed": 3, "vars": {
                                    "robot.bodies[1].mass": {"normal": [500, 600]},
                                    "robot.bodies[0].mass": {"normal": [2500, 5000], "truncated": [2000, 3000]},
                                    "robot.cables[3].density": {"lognormal": [0.5, 2]}}}})
    bad = [r for r in rows if r["status"] == "setup_failed"]
    ok = [r for r in rows if r["status"] == "ok"]
    check(len(bad) + len(ok) == 12 and bad and ok, f"statuses {[r['status'] for r in rows]}")
    check(all(float(r["robot.bodies[1].mass"]) <= 0 for r in bad) and all(float(r["robot.bodies[1].mass"]) > 0 for r in ok),
          "setup_failed rows are not the non-positive masses")
    check(all("robot.bodies[1].mass" in r["message"] for r in bad), f"message {bad[0]['message']}")
    check(all(2000 <= float(r["robot.bodies[0].mass"]) <= 3000 for r in rows), "truncated normal outside [2000, 3000]")
    check(all(float(r["robot.cables[3].density"]) > 0 for r in rows), "lognormal not positive")
    err = sweep(tmp, "trunc_far", {"scenario": lar_file(LAR), "random": {"samples": 2, "vars": {
        "robot.bodies[0].mass": {"normal": [2500, 1], "truncated": [3000, 4000]}}}}, expect_rc=2)
    check("truncated" in err and "holds less than" in err, err)
    print("ok")


if __name__ == "__main__":
    main()
