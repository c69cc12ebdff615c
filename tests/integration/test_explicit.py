"""The fixed-step explicit integrators (solver.method rk2, rk4; issue 22) through the real binary and
server: `mmsim run --method rk2` of scenarios/lar-lumped.json writes run.csv and a summary naming
the method, the automatic step (0.9 x the lines' bound) and its cable, with as many steps as the
grid has, byte-identical twice; bad --method / --dt values and a step above the bound (the lumped
lines' or the closed loop's) are refused naming the field; rk4 at dt 0 on the LAR and the paper (no
lumped cables) takes the closed loop's bound (at most the output interval) and follows IDA; a
realtime room of an rk4 scenario streams schema-valid frames, takes set_gains and keeps streaming; a
recorded lock-step rk4 room with commands, replayed by `mmsim run --replay` twice, is byte-identical
and equal to the room's frames."""
import asyncio
import csv
import json
import math
import os
import subprocess
import tempfile

from mmsim_harness import replay_twice, req, rows_at_frames, step_state, ROOT, Server, Validator, check, close, connect, hello, mmsim_path, recv, wait_for

V = Validator()


def run(args, code=0, timeout=300):
    p = subprocess.run([mmsim_path()] + args, capture_output=True, text=True, timeout=timeout, cwd=str(ROOT))
    check(p.returncode == code, f"mmsim {' '.join(args)}: {p.returncode} (expected {code}) {p.stderr}")
    return p


def cli(tmp):
    outs = [os.path.join(tmp, f"rk2_{k}") for k in range(2)]
    for o in outs:
        run(["run", "--scenario", str(ROOT / "scenarios" / "lar-lumped.json"), "--method", "rk2", "--duration", "2",
             "--out", o])
    a, b = (open(os.path.join(o, "run.csv"), "rb").read() for o in outs)
    check(a == b, "two rk2 runs of lar-lumped differ")
    rows = list(csv.DictReader(open(os.path.join(outs[0], "run.csv"))))
    check(len(rows) == 201 and float(rows[-1]["t_s"]) == 2, f"{len(rows)} rows to t {rows[-1]['t_s']}")
    s = json.load(open(os.path.join(outs[0], "summary.json")))
    sv = s["solver"]
    check(s["status"] == "ok" and sv["method"] == "rk2" and sv["dt"] == sv["dt"] and 0 < sv["dt"] < sv["dt_bound"],
          f"solver {sv}")
    check(abs(sv["dt"] - 0.9 * sv["dt_bound"]) <= 1e-8 * sv["dt"] and "lumped line" in sv["dt_bound_by"], f"solver {sv}")
    # the grid: 2 s in steps of dt, restarted at the one breakpoint of the first 2 s (none: the
    # move lasts 10 s, the gust starts at 0), so ceil(2 / dt) steps
    check(sv["steps"] == math.ceil(2 / sv["dt"]) and sv["jacobian_evals"] == 0, f"steps {sv['steps']} for dt {sv['dt']}")
    check(sv["residual_evals"] == 2 * sv["steps"] + 1, f"rk2 takes two rates a step: {sv['residual_evals']}")
    ida = os.path.join(tmp, "ida")
    run(["run", "--scenario", str(ROOT / "scenarios" / "lar-lumped.json"), "--duration", "2", "--out", ida])
    si = json.load(open(os.path.join(ida, "summary.json")))
    check("method" not in si["solver"], "an IDA run's summary is as before")
    d = max(abs(float(x["LCM.x_m"]) - float(y["LCM.x_m"])) for x, y in zip(rows, csv.DictReader(open(os.path.join(ida, "run.csv")))))
    check(d < 1e-3, f"rk2 and IDA LCM x differ by {d} m in 2 s")
    print(f"mmsim run --method rk2 of lar-lumped: dt {sv['dt']:.6g} s (bound {sv['dt_bound']:.6g} s, {sv['dt_bound_by']}), "
          f"{sv['steps']} steps, byte-identical twice, LCM x within {d:.2g} m of IDA")
    p = run(["run", "--scenario", str(ROOT / "scenarios" / "lar-lumped.json"), "--method", "euler"], code=2)
    check("--method" in p.stderr, p.stderr)
    p = run(["run", "--scenario", str(ROOT / "scenarios" / "lar-lumped.json"), "--dt", "-1"], code=2)
    check("--dt" in p.stderr, p.stderr)
    p = run(["run", "--scenario", str(ROOT / "scenarios" / "lar-lumped.json"), "--method", "rk4", "--dt", "0.05",
             "--out", os.path.join(tmp, "big")], code=3)
    check("solver.dt" in p.stderr and "stability bound" in p.stderr, p.stderr)
    # a step given on a robot without lumped cables above the closed loop's bound (the paper's stiff
    # mode, -3.5e4 /s: 7.9e-5 s for rk4) is refused too; it ran before, saturated 99 % of the time
    p = run(["run", "--scenario", str(ROOT / "scenarios" / "paper.json"), "--method", "rk4", "--dt", "0.001",
             "--out", os.path.join(tmp, "stiff")], code=3)
    check("solver.dt: 0.001 s is above rk4's stability bound" in p.stderr and "closed loop at the start" in p.stderr, p.stderr)
    run(["run", "--scenario", str(ROOT / "scenarios" / "paper.json"), "--method", "rk4", "--dt", "7e-5", "--duration",
         "0.05", "--out", os.path.join(tmp, "stiff-ok")])
    auto_without_lumped(tmp)
    # --eigen linearizes the loop whatever the integrator: the same eigenvalues
    e = [json.loads(run(["run", "--scenario", str(ROOT / "scenarios" / "lar-spatial.json"), *m, "--eigen"]).stdout)
         for m in ([], ["--method", "rk4"])]
    check(e[0]["eigenvalues"] == e[1]["eigenvalues"], "--eigen with --method rk4")


def positions(path):
    """t and each body's position rows of a run.csv (3-D: <body>.x_m, y_m, z_m; 2-D: x_G_m, y_G_m and x_g_m, y_g_m)"""
    rows = list(csv.reader(open(path)))
    h = rows[0]
    cols = [[i, i + 1, i + 2] for i, k in enumerate(h) if k.endswith(".x_m")] + \
           [[i, i + 1] for i, k in enumerate(h) if k in ("x_G_m", "x_g_m")]
    return [(float(r[0]), [[float(r[i]) for i in c] for c in cols]) for r in rows[1:]]


def auto_without_lumped(tmp):
    """rk4 at solver.dt 0 on robots without lumped cables: 0.9 x the closed loop's bound at the
    start, at most the output interval, sets the step, and the run follows IDA's over 3 s (the
    LAR's bound 0.28 s is stable, not accurate: 0.052 m off IDA at 0.25 s; at the output interval
    0.01 s it is within 1e-4 m, measured 2.8e-6 m over 15 s; the paper within 1e-6 m, measured
    7.6e-9 m, its step 7.1e-5 s from the bound)"""
    for name, tol in (("lar-spatial", 1e-4), ("paper", 1e-6)):
        out = {m: os.path.join(tmp, f"auto_{name}_{m}") for m in ("ida", "rk4")}
        for m, o in out.items():
            run(["run", "--scenario", str(ROOT / "scenarios" / f"{name}.json"), "--method", m, "--duration", "3",
                 "--out", o])
        sv = json.load(open(os.path.join(out["rk4"], "summary.json")))["solver"]
        check(sv["method"] == "rk4" and sv["dt_bound_by"] == "closed loop at the start", f"solver {sv}")
        check(abs(sv["dt"] - min(0.9 * sv["dt_bound"], 0.01)) <= 1e-8 * sv["dt"], f"solver {sv}")   # rows at 100 Hz
        a, b = positions(os.path.join(out["ida"], "run.csv")), positions(os.path.join(out["rk4"], "run.csv"))
        check(len(a) == len(b) and len(a) > 100 and all(ra[0] == rb[0] for ra, rb in zip(a, b)), "the same sample times")
        e = max(math.dist(p, q) for ra, rb in zip(a, b) for p, q in zip(ra[1], rb[1]))
        check(e <= tol, f"{name}: rk4 at dt {sv['dt']} is {e} m from IDA (tolerance {tol} m)")
        print(f"mmsim run --method rk4 of {name} at dt 0: dt {sv['dt']:.6g} s (bound {sv['dt_bound']:.6g} s, "
              f"{sv['dt_bound_by']}), {e:.3g} m from IDA over 3 s (tolerance {tol} m)")


def rk4_scenario(dt):
    sc = json.load(open(ROOT / "scenarios" / "lar-spatial.json"))
    sc["robot"] = json.load(open(ROOT / "robots" / "lar-spatial.json"))
    sc["solver"]["method"] = "rk4"
    sc["solver"]["dt"] = dt
    return sc


async def realtime(srv):
    ws = await connect(srv)
    h = await hello(ws)
    V.validate(h)
    sc = (await req(ws, {"type": "get_scenario", "id": "sc"}, expect="scenario"))["scenario"]
    check(sc["solver"]["method"] == "rk4" and sc["solver"]["dt"] == 0.01, f"get_scenario's solver {sc['solver']}")
    frames = []
    while len(frames) < 10:
        m = await recv(ws, 5)
        if m["type"] == "state":
            V.validate(m)
            frames.append(m)
    await ws.send(json.dumps({"type": "set_gains", "id": "k", "body": "CPM", "kp": [6e4] * 6, "kd": [1e4] * 6}))
    ev = await wait_for(ws, lambda m: m.get("event") == "gains_changed", 5)
    check(ev["kp"] == [6e4] * 6, f"gains_changed {ev}")
    after = []
    while len(after) < 10:
        m = await recv(ws, 5)
        if m["type"] == "state":
            V.validate(m)
            after.append(m)
    ts = [f["t"] for f in frames + after]
    check(ts == sorted(ts) and ts[-1] > ts[0], f"frame times {ts}")
    check(all(499 < f["bodies"][0]["p"][2] < 501 for f in frames + after), "the LCM held near 500 m")
    await close(ws)
    print(f"a realtime rk4 room: {len(frames)} frames, set_gains, {len(after)} more, t {ts[0]:.2f} -> {ts[-1]:.2f} s")


async def recorded(srv, rec):
    ws = await connect(srv)
    await hello(ws)
    r = await req(ws, {"type": "create_room", "id": "cr", "scenario": rk4_scenario(0.013), "clock": "lockstep"})
    await req(ws, {"type": "join_room", "id": "j", "room": r["room"]})
    V.validate(await wait_for(ws, lambda m: m["type"] == "hello", 10))
    frames = []
    for i in range(1, 13):
        if i == 4:
            await req(ws, {"type": "set_gains", "id": "g", "body": "LCM", "kp": [2e4] * 3 + [1.6e6] * 3,
                           "kd": [1.25e4] * 3 + [1.6e6] * 3})
        if i == 7:
            await req(ws, {"type": "disturbance", "id": "d", "target": "micro", "kind": "pulse", "F": [300, 0, 0, 0, 0, 20],
                           "duration": 0.4})
        frames.append(await step_state(ws, f"s{i}", 0.1 if i % 3 else 0.07))
    await req(ws, {"type": "close_room", "id": "x", "room": r["room"]})
    await close(ws)
    path = os.path.join(rec, r["room"] + ".jsonl")
    outs = replay_twice(path, rec, run, "rk4")
    rows, matched = rows_at_frames(os.path.join(outs[0], "run.csv"), frames)
    for f in matched:
        row = rows[round(f["t"], 9)]
        for j, name in enumerate(("LCM", "CPM")):
            for k, ax in enumerate("xyz"):
                v = float(row[f"{name}.{ax}_m"])
                check(float(f"{f['bodies'][j]['p'][k]:.9g}") == float(f"{v:.9g}"),
                      f"replay t {f['t']}: {name}.{ax} {v} vs the room's {f['bodies'][j]['p'][k]}")
    print(f"a recorded lock-step rk4 room (set_gains, a pulse): replayed twice byte-identical, equal to the "
          f"{len(matched)} frames it has rows for")


# the CPM's gains 16 (kp) and 4 (kd) times the scenario's: its poles 4 times as fast, the loop's
# rk4 bound 0.07 s instead of 0.28 s
STIFF_CPM = {"kp": [8e5] * 3 + [3.2e6] * 3, "kd": [4e4] * 3 + [1.6e5] * 3}


async def recorded_auto(srv, rec):
    """rk4 at dt 0 (the closed loop's bound): a set_gains moves the bound; a stiffer one than the
    step allows is refused with solver_failed naming solver.dt when the step is given"""
    ws = await connect(srv)
    await hello(ws)
    r = await req(ws, {"type": "create_room", "id": "cr", "scenario": rk4_scenario(0), "clock": "lockstep"})
    await req(ws, {"type": "join_room", "id": "j", "room": r["room"]})
    V.validate(await wait_for(ws, lambda m: m["type"] == "hello", 10))
    await step_state(ws, "s1", 0.3)
    await req(ws, {"type": "set_gains", "id": "g", "body": "CPM", **STIFF_CPM})
    await step_state(ws, "s2", 0.2)
    await req(ws, {"type": "close_room", "id": "x", "room": r["room"]})
    # the same room at a given step of 0.2 s: stable at the start (bound about 0.28 s), not with these gains
    r2 = await req(ws, {"type": "create_room", "id": "cr2", "scenario": rk4_scenario(0.2), "clock": "lockstep"})
    await req(ws, {"type": "join_room", "id": "j2", "room": r2["room"]})
    await wait_for(ws, lambda m: m["type"] == "hello", 10)
    before = await step_state(ws, "t1", 0.4)
    await ws.send(json.dumps({"type": "set_gains", "id": "g2", "body": "CPM", **STIFF_CPM}))
    err = await wait_for(ws, lambda m: m.get("type") == "error" and m.get("id") == "g2", 10)
    V.validate(err)
    check(err["code"] == "solver_failed" and err["message"].startswith("solver.dt: 0.2 s is above rk4") and
          "with this change" in err["message"], f"a stiffer set_gains at dt 0.2: {err}")
    after = await step_state(ws, "t2", 0.2)
    check(after["t"] > before["t"] and 499 < after["bodies"][0]["p"][2] < 501, f"the room went on: {after['t']}")
    await req(ws, {"type": "close_room", "id": "x2", "room": r2["room"]})
    await close(ws)
    out = replay_twice(os.path.join(rec, r["room"] + ".jsonl"), rec, run, "rk4 dt 0")[0]
    sv = json.load(open(os.path.join(out, "summary.json")))["solver"]
    check(sv["dt_bound_by"] == "closed loop at t = 0.3 s (a change)" and sv["dt_bound"] < 0.1,
          f"the replay's step after the change: {sv}")
    print(f"rk4 at dt 0: after set_gains at 0.3 s the bound is {sv['dt_bound']:.6g} s ({sv['dt_bound_by']}); "
          f"at a given 0.2 s the same set_gains is refused: {err['message'][:90]}...")


def main():
    with tempfile.TemporaryDirectory(prefix="mmsim-rk-") as tmp:
        cli(tmp)
        path = os.path.join(tmp, "lar-rk4.json")
        json.dump(rk4_scenario(0.01), open(path, "w"))
        with Server("--scenario", path) as srv:
            asyncio.run(realtime(srv))
            check(srv.alive(), "server died")
    with tempfile.TemporaryDirectory(prefix="mmsim-rk-rec-") as rec, Server("--record", rec) as srv:
        asyncio.run(recorded(srv, rec))
        check(srv.alive(), "server died")
    with tempfile.TemporaryDirectory(prefix="mmsim-rk-auto-") as rec, Server("--record", rec) as srv:
        asyncio.run(recorded_auto(srv, rec))
        check(srv.alive(), "server died")
    print("ok")


if __name__ == "__main__":
    main()
