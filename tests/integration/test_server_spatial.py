"""Spatial rooms served live (issue 14): `mmsim serve --scenario scenarios/lar-spatial.json` sends a
dim-3 hello and frames with bodies (unit quaternions) and cable end points A, B, all valid against
protocol/schema; a lock-step LAR room stepped to t equals `mmsim run --scenario
scenarios/lar-spatial.json`'s run.csv at the same times to the frame's 9 digits, with bad spatial
commands (3 gains, an unknown body, set_trajectory's planar form) refused with named errors between the steps
and changing nothing; a planar room beside it works as before; spatial set_gains, set_resolver
and disturbance have their spatial meaning (get_scenario shows them); a long stiff step is cut by
the tick budget (step_progress) while main keeps its frames; subscribe field sets select spatial groups; a late
joiner after a spatial failure sees the reason; GET /rooms, /metrics and /healthz tell of it;
--record DIR records a spatial room, and its recording replayed in a lock-step room, or by
`mmsim run --replay`, gives the same frames."""
import asyncio
import csv
import json
import math
import os
import subprocess
import tempfile
import urllib.request

from mmsim_harness import req, ROOT, Server, Validator, check, close, connect, hello, mmsim_path, recv, wait_for

V = Validator()
LAR = ROOT / "scenarios" / "lar-spatial.json"


def get(srv, path):
    with urllib.request.urlopen(f"http://127.0.0.1:{srv.port}{path}", timeout=5) as r:
        return r.read().decode()


async def step(ws, i, dt):
    """the ack, then the state at the new time with the step's id"""
    await ws.send(json.dumps({"type": "step", "id": i, "dt": dt}))
    ack = await wait_for(ws, lambda m: m.get("id") == i, 60)
    check(ack["type"] == "ack", f"step {i}: {ack}")
    st = await wait_for(ws, lambda m: m.get("id") == i, 60)
    check(st["type"] == "state" and st["t"] == ack["t"], f"step {i}: {st.get('type')} at {st.get('t')}")
    V.validate(st)
    return st


async def join(ws, room, rid):
    await req(ws, {"type": "join_room", "id": f"j{rid}", "room": room})
    h = await wait_for(ws, lambda m: m["type"] == "hello", 10)
    V.validate(h)
    return h


def check_spatial_frame(f, n_cables=16):
    check([b["name"] for b in f["bodies"]] == ["LCM", "CPM"], f"bodies {[b['name'] for b in f['bodies']]}")
    for b in f["bodies"]:
        n = math.sqrt(sum(x * x for x in b["q"]))
        check(abs(n - 1) < 1e-6, f"{b['name']}: |q| = {n}")
    check(len(f["cables"]["A"]) == n_cables and len(f["cables"]["B"]) == n_cables, "cable end points")
    check(all(len(p) == 3 for p in f["cables"]["A"] + f["cables"]["B"]), "A, B are 3-D points")


async def realtime_main(srv):
    ws = await connect(srv)
    h = await hello(ws)
    V.validate(h)
    check(h["robot"]["dim"] == 3 and len(h["robot"]["cables"]) == 16, f"hello robot dim {h['robot']['dim']}")
    check(h["run_state"] == "running" and "params" not in h, f"hello {h['run_state']}")
    check(len(h["gains"]["macro"]["kp"]) == 6 and h["scenario"]["trajectory"]["duration"] == 10, "spatial hello")
    frames = []
    while len(frames) < 20:
        m = await recv(ws, 5)
        if m["type"] == "state":
            V.validate(m)
            frames.append(m)
    for f in frames:
        check_spatial_frame(f)
    dt = frames[-1]["t"] - frames[0]["t"]
    ts = [f["t"] for f in frames]
    check(ts == sorted(ts) and dt > 0, f"a realtime room's frames: t {ts[:3]} ...")
    # the LCM's lift pulls its tethers taut: it is held in the air, far above the ground winches
    check(frames[-1]["bodies"][0]["p"][2] > 499, f"LCM z {frames[-1]['bodies'][0]['p'][2]}")
    # field sets: only the cables group (and the always-present members)
    await ws.send(json.dumps({"type": "subscribe", "rate_hz": 10, "fields": ["cables"]}))
    f = await wait_for(ws, lambda m: m["type"] == "state" and "bodies" not in m, 5)
    V.validate(f)
    check("cables" in f and "solver" not in f and "disturbance" not in f, f"fields cables: {sorted(f)}")
    await ws.send(json.dumps({"type": "subscribe", "rate_hz": 10, "fields": ["macro", "solver"]}))
    f = await wait_for(ws, lambda m: m["type"] == "state" and "solver" in m, 5)
    check("bodies" in f and "cables" not in f and "quat_drift" in f["solver"], f"fields macro, solver: {sorted(f)}")
    await ws.send(json.dumps({"type": "subscribe", "rate_hz": 30}))
    # pause, step, resume, time scale
    await req(ws, {"type": "pause", "id": "p"})
    t0 = (await req(ws, {"type": "get_state", "id": "g0"}, expect="state"))["t"]
    await req(ws, {"type": "step", "id": "s", "dt": 0.5})
    t1 = (await req(ws, {"type": "get_state", "id": "g1"}, expect="state"))["t"]
    check(abs(t1 - t0 - 0.5) < 1e-6, f"step 0.5 s while paused: {t0} -> {t1}")
    await req(ws, {"type": "set_time_scale", "id": "ts", "time_scale": 4})
    await req(ws, {"type": "resume", "id": "r"})
    # spatial meanings: gains per body, the LP, a wrench on the CPM
    await ws.send(json.dumps({"type": "set_gains", "id": "k", "body": "CPM", "kp": [6e4] * 6, "kd": [1e4] * 6}))
    ev = await wait_for(ws, lambda m: m.get("event") == "gains_changed", 5)
    V.validate(ev)
    check(ev["body"] == "CPM" and ev["stage"] == "micro" and ev["kp"] == [6e4] * 6, f"gains_changed {ev}")
    await req(ws, {"type": "set_resolver", "id": "lp", "resolver": "feasible"})
    # in 3-D a 3-number F is refused, naming the full wrench; a body by name takes all six
    r = await req(ws, {"type": "disturbance", "id": "d3", "target": "micro", "kind": "step", "F": [200, -100, 50]},
                  expect="error")
    check(r["field"] == "F" and "[fx, fy, fz, mx, my, mz]" in r["message"], f"3-number F in 3-D: {r}")
    r = await req(ws, {"type": "disturbance", "id": "dg", "target": "LCM", "kind": "gust", "mean": [1, 2, 3],
                       "sigma": [1, 1, 1]}, expect="error")
    check(r["field"] == "mean" and "6 numbers" in r["message"], f"3-number gust mean in 3-D: {r}")
    r = await req(ws, {"type": "disturbance", "id": "dn", "target": "moon", "kind": "step", "F": [0] * 6}, expect="error")
    check(r["field"] == "target" and "LCM" in r["message"] and "CPM" in r["message"], f"unknown body: {r}")
    await ws.send(json.dumps({"type": "disturbance", "id": "d", "target": "CPM", "kind": "step",
                              "F": [200, -100, 30, 5, -7, 50]}))
    ev = await wait_for(ws, lambda m: m.get("event") == "disturbance_added", 5)
    V.validate(ev)   # the event echoes the whole wrench, as protocol/schema/event.json says
    check(ev["disturbance"]["target"] == "CPM" and ev["disturbance"]["F"] == [200, -100, 30, 5, -7, 50],
          f"disturbance_added {ev}")
    f = await wait_for(ws, lambda m: m["type"] == "state" and m["disturbance"]["F_ext"][1][0] == 200, 5)
    check(f["disturbance"]["F_ext"][1] == [200, -100, 30, 5, -7, 50] and f["disturbance"]["F_ext"][0][2:] == [0] * 4,
          f"F_ext {f['disturbance']['F_ext']}")
    await req(ws, {"type": "clear_disturbances", "id": "cd"})
    f = await wait_for(ws, lambda m: m["type"] == "state" and "disturbance" in m, 5)
    check(f["disturbance"]["F_ext"] == [[0] * 6, [0] * 6], f"F_ext after clear_disturbances {f['disturbance']['F_ext']}")
    sc = await req(ws, {"type": "get_scenario", "id": "sc"}, expect="scenario")
    check(sc["scenario"]["robot"]["dim"] == 3 and sc["scenario"]["resolver"] == "feasible"
          and sc["scenario"]["gains"]["CPM"]["kp"] == [6e4] * 6 and sc["scenario"]["disturbances"] == [],
          f"get_scenario of the spatial room: {str(sc)[:300]}")
    await req(ws, {"type": "reset", "id": "rs"})
    h2 = await connect(srv)
    hh = await hello(h2)
    check(hh["resolver"] == "pinv" and hh["gains"]["micro"]["kp"][0] == 5e4, "reset restores the scenario's values")
    await close(h2)
    print(f"realtime LAR room: dim-3 hello, 20 frames over {dt:.3f} s with unit quaternions and 16 cables; "
          f"field sets; pause/step/resume/time scale; set_gains by body, feasible resolver, a wrench, cleared; get_scenario; reset")
    await close(ws)


async def end_of_run_restarts(srv):
    """a realtime spatial room at time scale 50 reaches its 15 s end, restarts from t = 0 keeping
    the gains set (lap 1), and a reset brings the scenario's gains back"""
    ws = await connect(srv)
    await hello(ws)
    r = await req(ws, {"type": "create_room", "id": "ce", "scenario": "lar-spatial"})
    await join(ws, r["room"], 8)
    await req(ws, {"type": "set_gains", "id": "eg", "stage": "micro", "kp": [7e4] * 6, "kd": [1e4] * 6})
    await req(ws, {"type": "set_time_scale", "id": "ets", "time_scale": 50})
    ev = await wait_for(ws, lambda m: m.get("event") == "end_of_run", 20)
    V.validate(ev)
    check(ev["behaviour"] == "restart" and ev["lap"] == 1 and ev["t"] == 15, f"end_of_run {ev}")
    f = await wait_for(ws, lambda m: m["type"] == "state" and m["t"] < 5, 10)
    check_spatial_frame(f)
    b = await connect(srv)
    await hello(b)
    h = await join(b, r["room"], 9)
    check(h["lap"] == 1 and h["gains"]["micro"]["kp"] == [7e4] * 6, f"after the restart: lap {h['lap']}, gains {h['gains']['micro']}")
    seen = []
    await ws.send(json.dumps({"type": "reset", "id": "er"}))
    await wait_for(ws, lambda m: m.get("id") == "er", 5, seen)
    ev = next((m for m in seen if m.get("event") == "gains_changed"), {})
    check(ev["body"] == "CPM" and ev["kp"] == [5e4] * 3 + [2e5] * 3, f"reset announces the scenario's gains: {ev}")
    await req(ws, {"type": "close_room", "id": "xe", "room": r["room"]})
    print("a realtime spatial room at time scale 50: end_of_run at 15 s, restart with the gains kept (lap 1), "
          "reset announces the scenario's gains")
    for w in (ws, b):
        await close(w)


async def lockstep_vs_run(srv, tmp):
    ws = await connect(srv)
    await hello(ws)
    r = await req(ws, {"type": "create_room", "id": "c", "scenario": "lar-spatial", "clock": "lockstep"})
    h = await join(ws, r["room"], 1)
    check(h["run_state"] == "ready" and h["t"] == 0 and h["robot"]["dim"] == 3, f"hello {h['run_state']}")
    bad = [({"type": "set_gains", "stage": "macro", "kp": [1, 2, 3], "kd": [1, 2, 3]}, "bad_field", "kp"),
           ({"type": "set_gains", "body": "nope", "kp": [1] * 6, "kd": [1] * 6}, "bad_field", "body"),
           ({"type": "set_trajectory", "waypoints": [{"t": 1, "macro": {"x": 0, "y": 0, "phi_deg": 0},
                                                      "micro": {"x": 0, "y": 0, "psi_deg": 0}}]}, "bad_field", "waypoints[0].bodies")]
    frames = []
    for i in range(1, 31):
        if i % 10 == 5:
            for k, (msg, code, field) in enumerate(bad):
                e = await req(ws, dict(msg, id=f"b{i}-{k}"), expect="error")
                check(e["code"] == code and e["field"] == field and field in e["message"], f"{msg['type']}: {e}")
        frames.append(await step(ws, i, 0.1))
    for f in frames:
        check_spatial_frame(f)
    out = os.path.join(tmp, "run")
    p = subprocess.run([mmsim_path(), "run", "--scenario", str(LAR), "--duration", "3.5", "--out", out],
                       capture_output=True, text=True, timeout=300)
    check(p.returncode == 0, f"mmsim run: {p.stderr}")
    rows = {round(float(x["t_s"]), 9): x for x in csv.DictReader(open(os.path.join(out, "run.csv")))}
    compared = 0
    for f in frames:
        row = rows.get(round(f["t"], 9))
        check(row is not None, f"no run.csv row at t = {f['t']}")
        for j, b in enumerate(f["bodies"]):
            for key, val in zip(("x_m", "y_m", "z_m"), b["p"]):
                c = float(f"{float(row[b['name'] + '.' + key]):.9g}")
                check(c == val, f"t = {f['t']}: {b['name']}.{key} {val} in the frame, {row[b['name'] + '.' + key]} in run.csv")
            for key, val in zip(("qw", "qx", "qy", "qz"), b["q"]):
                c = float(f"{float(row[b['name'] + '.' + key]):.9g}")
                check(c == val, f"t = {f['t']}: {b['name']}.{key} {val} in the frame, {row[b['name'] + '.' + key]}")
        for i, val in enumerate(f["cables"]["tension"]):
            check(float(f"{float(row[f'tau{i}_N']):.9g}") == val, f"t = {f['t']}: tau{i} {val} vs {row[f'tau{i}_N']}")
        compared += 1
    print(f"lock-step LAR room: {compared} frames (0.1 s steps to 3 s) equal mmsim run's rows to their 9 digits "
          f"(positions, quaternions, 16 tensions), with 9 bad commands refused on the way")
    await req(ws, {"type": "close_room", "id": "x", "room": r["room"]})
    await close(ws)


async def side_by_side(srv):
    """a planar room next to the spatial main room works as before"""
    ws = await connect(srv)
    await hello(ws)
    r = await req(ws, {"type": "create_room", "id": "cp", "scenario": "paper", "clock": "lockstep"})
    h = await join(ws, r["room"], 2)
    check(h["robot"]["dim"] == 2 and "params" in h and len(h["gains"]["macro"]["kp"]) == 3, "planar hello")
    f = await step(ws, "p1", 0.05)
    check("macro" in f and [b["name"] for b in f["bodies"]] == ["macro", "micro"] and len(f["cables"]["tension"]) == 8
          and len(f["cables"]["angle_deg"]) == 8 and len(f["cables"]["A"]) == 8, f"planar frame {sorted(f)}")
    # the body-named forms work in a room of the short form too: 6 gains of a body (x, y, about z act in the plane)
    await req(ws, {"type": "set_gains", "id": "g6", "body": "macro", "kp": [1, 2, 0, 0, 0, 3], "kd": [4, 5, 0, 0, 0, 6]})
    sc = await req(ws, {"type": "get_scenario", "id": "s6"}, expect="scenario")
    check(sc["scenario"]["gains"]["macro"] == {"kp": [1, 2, 3], "kd": [4, 5, 6]}, f"6 gains in a planar room: {sc['scenario']['gains']}")
    await req(ws, {"type": "set_gains", "id": "g3", "stage": "macro", "kp": [1e4] * 3, "kd": [1e4] * 3})
    rooms = json.loads(get(srv, "/rooms"))["rooms"]
    check([(x["id"], x["kind"]) for x in rooms] == [("main", "spatial"), (r["room"], "planar")], f"GET /rooms {rooms}")
    metrics = get(srv, "/metrics")
    check("mmsim_sim_time_seconds" in metrics and "mmsim_solver_steps_total" in metrics, "metrics")
    health = json.loads(get(srv, "/healthz"))
    check(health["status"] == "ok" and health["t"] > 0, f"healthz {health}")
    await req(ws, {"type": "close_room", "id": "xp", "room": r["room"]})
    print("a planar lock-step room beside the spatial main room: planar hello and frames (with bodies), 6 gains of a body; "
          "GET /rooms, /metrics, /healthz")
    await close(ws)


async def late_joiner_after_failure(srv):
    scen = json.load(open(LAR))
    scen["robot"] = json.load(open(ROOT / "robots" / "lar-spatial.json"))
    scen["solver"]["max_steps"] = 5
    scen["name"] = "lar-starved"
    a = await connect(srv)
    await hello(a)
    r = await req(a, {"type": "create_room", "id": "cf", "scenario": scen, "clock": "lockstep"})
    await join(a, r["room"], 3)
    await a.send(json.dumps({"type": "step", "id": "f", "dt": 0.5}))
    e = await wait_for(a, lambda m: m.get("id") == "f" and m["type"] == "error", 30)
    check(e["code"] == "solver_failed" and "max_steps" in e["message"], f"the starved step: {e}")
    b = await connect(srv)
    await hello(b)
    h = await join(b, r["room"], 4)
    check(h["run_state"] == "failed" and h["failed"] and "max_steps" in (h["failure"] or ""), f"late hello {h}")
    rooms = json.loads(get(srv, "/rooms"))["rooms"]
    mine = next(x for x in rooms if x["id"] == r["room"])
    check(mine["failed"] and "max_steps" in mine["failure"], f"GET /rooms {mine}")
    e = await req(b, {"type": "step", "id": "again", "dt": 0.1}, expect="error")
    check(e["code"] == "solver_failed", f"step after the failure {e}")
    await req(b, {"type": "close_room", "id": "xf", "room": r["room"]})
    print(f"a late joiner of a failed spatial room sees run_state failed and '{h['failure'][:60]}...'")
    for ws in (a, b):
        await close(ws)


async def recorded_and_replayed(srv, rec_dir):
    """--record DIR records a spatial room: its scenario line (the robot inline) and commands;
    a lock-step room made from that scenario, given the commands at their recorded times,
    reproduces the room's frames"""
    ws = await connect(srv)
    await hello(ws)
    r = await req(ws, {"type": "create_room", "id": "cr", "scenario": "lar-spatial", "clock": "lockstep"})
    await join(ws, r["room"], 5)
    frames = []
    for i in range(1, 21):
        if i == 5:
            await req(ws, {"type": "set_gains", "id": "rg", "body": "LCM", "kp": [2e4] * 3 + [1.6e6] * 3,
                           "kd": [1.25e4] * 3 + [1.6e6] * 3})
        if i == 9:
            await req(ws, {"type": "disturbance", "id": "rd", "target": "micro", "kind": "pulse", "F": [300, 0, 0, 0, 0, 20],
                           "duration": 0.4})
        if i == 13:
            await req(ws, {"type": "set_resolver", "id": "rr", "resolver": "feasible"})
        frames.append(await step(ws, f"r{i}", 0.1))
    await req(ws, {"type": "close_room", "id": "xr", "room": r["room"]})
    await wait_for(ws, lambda m: m["type"] == "hello", 5)
    lines = [json.loads(x) for x in open(os.path.join(rec_dir, r["room"] + ".jsonl"))]
    check(lines[0]["type"] == "scenario" and lines[0]["scenario"]["robot"]["dim"] == 3, "scenario line")
    cmds = [x for x in lines if x["type"] == "command"]
    check([c["command"]["type"] for c in cmds].count("step") == 20 and lines[-1]["type"] == "end",
          f"recorded {[c['command']['type'] for c in cmds]}")
    # the replay: the recorded scenario inline, every command at its time
    r2 = await req(ws, {"type": "create_room", "id": "cr2", "scenario": lines[0]["scenario"], "clock": "lockstep"})
    await join(ws, r2["room"], 6)
    replayed = []
    for k, c in enumerate(cmds):
        m = dict(c["command"], id=f"p{k}")
        if m["type"] == "step":
            replayed.append(await step(ws, m["id"], m["dt"]))
        else:
            await req(ws, m)
    strip = lambda f: {k: v for k, v in f.items() if k not in ("seq", "wall_time", "skipped", "solver", "id")}
    diff = next((i for i, (a, b) in enumerate(zip(frames, replayed)) if strip(a) != strip(b)), None)
    check(len(replayed) == 20 and diff is None, f"the replay differs at step {diff}")
    await req(ws, {"type": "close_room", "id": "xr2", "room": r2["room"]})
    # and headless: mmsim run --replay writes the rows of mmsim run, equal to the room's frames
    out = os.path.join(rec_dir, "out")
    p = subprocess.run([mmsim_path(), "run", "--replay", os.path.join(rec_dir, r["room"] + ".jsonl"), "--out", out],
                       capture_output=True, text=True, timeout=60)
    check(p.returncode == 0, f"mmsim run --replay of it: {p.returncode} {p.stderr}")
    rows = {round(float(x["t_s"]), 9): x for x in csv.DictReader(open(os.path.join(out, "run.csv")))}
    for f in frames:
        row = rows.get(round(f["t"], 9))
        check(row is not None, f"no replayed row at t = {f['t']}")
        for b in f["bodies"]:
            for key, val in zip(("x_m", "y_m", "z_m", "qw", "qx", "qy", "qz"), b["p"] + b["q"]):
                c = float(f"{float(row[b['name'] + '.' + key]):.9g}")
                check(c == val, f"replay, t = {f['t']}: {b['name']}.{key} {val} in the frame, {row[b['name'] + '.' + key]}")
        for i, val in enumerate(f["cables"]["tension"]):
            check(float(f"{float(row[f'tau{i}_N']):.9g}") == val, f"replay, t = {f['t']}: tau{i} {val} vs {row[f'tau{i}_N']}")
    # summary.json of the replay (issue 20): mmsim run's keys over the replayed rows; --assert on it
    sm = json.load(open(os.path.join(out, "summary.json")))
    check(sm["samples"] == len(rows), f"summary.json samples {sm['samples']} vs {len(rows)} rows")
    worst = max(float(x["LCM.pos_err_mm"]) for x in rows.values())
    check(abs(sm["macro"]["pos_err_max_mm"] - worst) <= 1e-6 * worst,
          f"summary macro.pos_err_max_mm {sm['macro']['pos_err_max_mm']} vs the rows' {worst}")
    check(sm["solver"]["steps"] > 0 and sm["status"] == "ok", f"summary solver/status {sm['solver']} {sm['status']}")
    bound = sm["macro"]["pos_err_max_mm"]
    rec = os.path.join(rec_dir, r["room"] + ".jsonl")
    ok = subprocess.run([mmsim_path(), "run", "--replay", rec, "--out", out, "--assert", f"macro.pos_err_max_mm <= {bound * 1.001}"],
                        capture_output=True, text=True, timeout=60)
    bad = subprocess.run([mmsim_path(), "run", "--replay", rec, "--out", out, "--assert", f"macro.pos_err_max_mm < {bound * 0.999}"],
                         capture_output=True, text=True, timeout=60)
    check(ok.returncode == 0 and "assert ok" in ok.stdout, f"--assert that holds: {ok.returncode} {ok.stderr}")
    check(bad.returncode == 1 and "assertion failed" in bad.stderr, f"--assert that fails: {bad.returncode} {bad.stderr}")
    print(f"--record DIR: a spatial room's recording ({len(lines)} lines) replayed in a lock-step room from its "
          f"scenario line gives the same 20 frames; mmsim run --replay of it, {len(rows)} rows equal to them at "
          f"their 9 digits, summary.json over them (macro error max {bound:.4g} mm), --assert holds / fails")
    await close(ws)


async def long_step_is_cut(srv):
    """a 60 s step of a stiff spatial room (gains 1e10, the LP; lock-step: it stops at 15 s) is cut by the tick budget: it
    goes on over later ticks with step_progress events while main's realtime LAR keeps its frames"""
    a, w = await connect(srv), await connect(srv)
    await hello(a)
    await hello(w)
    r = await req(a, {"type": "create_room", "id": "cs", "scenario": "lar-spatial", "clock": "lockstep"})
    await join(a, r["room"], 7)
    for b in ("LCM", "CPM"):
        await req(a, {"type": "set_gains", "id": f"s{b}", "body": b, "kp": [1e10] * 6, "kd": [1e10] * 6})
    await req(a, {"type": "set_resolver", "id": "slp", "resolver": "feasible"})
    await a.send(json.dumps({"type": "step", "id": "long", "dt": 60}))
    progress, seen = [], []          # (arrival order, message): step_progress events and main's frames
    clock = iter(range(10**9))

    async def read_progress():
        while len(progress) < 3:
            m = await recv(a, 10)
            if m.get("event") == "step_progress":
                V.validate(m)
                progress.append((next(clock), m))

    async def watch():
        end = asyncio.get_running_loop().time() + 3
        while asyncio.get_running_loop().time() < end and len(progress) < 3:
            try:
                m = json.loads(await asyncio.wait_for(w.recv(), end - asyncio.get_running_loop().time()))
            except asyncio.TimeoutError:
                break
            if m["type"] == "state":
                seen.append((next(clock), m["t"]))
    await asyncio.gather(read_progress(), watch())
    ts = [m["t"] for _, m in progress]
    check(len(progress) == 3 and ts == sorted(ts) and ts[-1] > ts[0] and all(m["target"] == 15 for _, m in progress),
          f"step_progress {progress}")
    # main keeps its frames while the long step goes on: some arrive between its first and last
    # step_progress events (an order within the same run, not a rate), and main's time advances
    between = [t for k, t in seen if progress[0][0] < k < progress[-1][0]]
    frames = len(seen)
    # main's LAR run restarts at its end (15 s): t grows frame to frame but for a jump back to the start
    def advances(ts):
        return all(b > a or b < 1.0 <= a for a, b in zip(ts, ts[1:])) and len(set(ts)) > 1
    check(len(between) >= 1 and advances(between) and advances([t for _, t in seen]),
          f"main's watcher got {len(between)} frames between the first and last step_progress ({frames} in all, t {[t for _, t in seen]})")
    await req(w, {"type": "close_room", "id": "xs", "room": r["room"]})
    print(f"a 60 s step of a stiff spatial room: {len(progress)} step_progress events (t {ts[0]:.3g} .. {ts[-1]:.3g} s), "
          f"main's watcher {frames} frames meanwhile ({len(between)} between the first and last); the room closes mid-step")
    for ws in (a, w):
        await close(ws)


def main():
    with tempfile.TemporaryDirectory(prefix="mmsim-spatial-") as tmp, Server("--scenario", str(LAR)) as srv:
        asyncio.run(realtime_main(srv))
        asyncio.run(end_of_run_restarts(srv))
        asyncio.run(lockstep_vs_run(srv, tmp))
        asyncio.run(side_by_side(srv))
        asyncio.run(late_joiner_after_failure(srv))
        asyncio.run(long_step_is_cut(srv))
        check(srv.alive(), "server died")
    with tempfile.TemporaryDirectory(prefix="mmsim-spatial-rec-") as rec, Server("--record", rec) as srv:
        asyncio.run(recorded_and_replayed(srv, rec))
    print("ok")


if __name__ == "__main__":
    main()
