"""Absurd physics refused at creation (issue 19, part 4): robots with a mass, inertia, gravity,
lift, anchor coordinate or density of 1e308 are refused by create_room (inline robot), mmsim
run (robot file) and a sweep (grid value) with the robot field named; an ill-conditioned robot
within the bounds is refused by the start-state evaluation naming the figure and the field; the
planar params have bounds too. A solver failure names its time, the last good state and the
largest residual row, in mmsim run's summary and in a room's failure event."""
import asyncio
import copy
import json
import os
import subprocess
import tempfile

from mmsim_harness import ROOT, Server, check, connect, hello, mmsim_path, request, wait_for

MMSIM = mmsim_path()
LAR = json.load(open(ROOT / "scenarios" / "lar-spatial.json"))
ROBOT = json.load(open(ROOT / "robots" / "lar-spatial.json"))
I308 = [[1e308, 0, 0], [0, 1e308, 0], [0, 0, 1e308]]
ABSURD = [  # (what to change, the field the error must name)
    (lambda r: r["bodies"][0].update(mass=1e308), "bodies[0].mass"),
    (lambda r: r["bodies"][1].update(inertia=I308), "bodies[1].inertia"),
    (lambda r: r.update(gravity=[0, 0, -1e308]), "gravity"),
    (lambda r: r["loads"][0].update(force=[0, 0, 1e308]), "loads[0].force"),
    (lambda r: r["cables"][2].update(anchor_point=[1e308, 0, 0]), "cables[2].anchor_point"),
    (lambda r: r["cables"][5].update(density=1e308), "cables[5].density"),
    (lambda r: r["bodies"][0].update(position=[0, 0, 1e308]), "bodies[0].position"),
    (lambda r: r["cables"][1].update(tension_limits=[0, 1e308]), "cables[1].tension_limits"),
]


def robot_with(change):
    r = copy.deepcopy(ROBOT)
    change(r)
    return r


def run(tmp, scen):
    path = os.path.join(tmp, "scen.json")
    json.dump(scen, open(path, "w"))
    out = os.path.join(tmp, "run")
    p = subprocess.run([MMSIM, "run", "--scenario", path, "--out", out], capture_output=True, text=True, timeout=120)
    return p, out


async def rooms(srv):
    ws = await connect(srv)
    await hello(ws)
    for i, (change, field) in enumerate(ABSURD):
        r = await request(ws, {"type": "create_room", "id": i, "scenario": dict(LAR, robot=robot_with(change))})
        check(r["type"] == "error" and f"robot.{field}:" in r["message"], f"create_room {field}: {r}")
    # within the bounds, but a mass matrix of condition ~1e14 at the start
    ill = robot_with(lambda r: r["bodies"][1].update(mass=1e-6, inertia=[[1e15, 0, 0], [0, 1e15, 0], [0, 0, 1e15]]))
    r = await request(ws, {"type": "create_room", "id": 50, "scenario": dict(LAR, robot=ill)})
    check(r["type"] == "error" and "robot.bodies[1].inertia: the model at the start state gives a mass matrix of condition number"
          in r["message"], f"ill-conditioned {r}")
    # a solver failure in a room: its time, last good state and largest residual row
    r = await request(ws, {"type": "create_room", "id": 60, "clock": "lockstep",
                           "scenario": dict(LAR, robot="lar-spatial", solver={"max_steps": 5})})
    check(r["type"] == "ack", f"create_room max_steps 5: {r}")
    await ws.send(json.dumps({"type": "join_room", "id": "j", "room": r["room"]}))
    await wait_for(ws, lambda m: m["type"] == "hello")
    await ws.send(json.dumps({"type": "step", "id": 61, "dt": 0.01}))
    ev = await wait_for(ws, lambda m: m["type"] == "event" and m["event"] == "solver_error", timeout=30)
    check("IDA failed at t = " in ev["message"] and "last good state at t = " in ev["message"] and "LCM p = [" in ev["message"]
          and "largest residual row: " in ev["message"], f"solver_error event {ev['message']}")
    await ws.close()


def main():
    tmp = tempfile.mkdtemp(prefix="mmsim-absurd-")
    with Server() as srv:
        asyncio.run(rooms(srv))
        check(srv.alive(), "server died")
        check("largest residual row: " in srv.stderr(), f"the failure is not in the log:\n{srv.stderr()[-1000:]}")
    for change, field in ABSURD:
        p, _ = run(tmp, dict(LAR, robot=robot_with(change)))
        check(p.returncode == 2 and f"robot.{field}:" in p.stderr, f"mmsim run {field}: {p.returncode} {p.stderr}")
    # a sweep whose grid gives 1e308: refused before any run, the field named
    spec = os.path.join(tmp, "spec.json")
    json.dump({"scenario": dict(LAR, robot=str(ROOT / "robots" / "lar-spatial.json")),
               "grid": {"robot.bodies[0].mass": [2500, 1e308]}}, open(spec, "w"))
    p = subprocess.run([MMSIM, "sweep", spec, "--out", os.path.join(tmp, "sw")], capture_output=True, text=True, timeout=120)
    check(p.returncode == 2 and "bodies[0].mass" in p.stderr and "1e+308" in p.stderr, f"sweep: {p.returncode} {p.stderr}")
    # planar params
    paper = json.load(open(ROOT / "scenarios" / "paper.json"))
    for key in ["M", "I_M", "rho_M", "R_A", "tau_A_max"]:
        p, _ = run(tmp, dict(paper, params=dict(paper.get("params", {}), **{key: 1e308})))
        check(p.returncode == 2 and f"params.{key}:" in p.stderr, f"params.{key}: {p.returncode} {p.stderr}")
    # a solver failure names where: short-form and body-named summaries (both on the generic model)
    for scen, body in [(dict(paper, solver={"max_steps": 5}), "macro p = ["),
                       (dict(LAR, robot=str(ROOT / "robots" / "lar-spatial.json"), solver={"max_steps": 5}), "LCM p = [")]:
        p, out = run(tmp, scen)
        msg = json.load(open(os.path.join(out, "summary.json")))["message"]
        check(p.returncode == 3 and "at t = " in msg and "last good state" in msg and body in msg
              and "largest residual row: " in msg and msg in p.stderr, f"failure message: {p.returncode} {msg!r}")
        print("failure:", msg)
    print("ok")


if __name__ == "__main__":
    main()
