"""set_trajectory's body-named form end to end (issue 20, "Parity"): in lock-step rooms of the LAR
(scenarios/lar-spatial.json), of chain-3 and of the paper robot (a planar room), a relative
body-named set_trajectory sent at t = 1 s moves body 0 from its desired pose of now to a new
pose in 2 s while the bodies it does not name hold theirs: the frames' desired pose is the
waypoint's at 3 s and 4 s, half way (the cubic's s = 1/2) at 2 s, and the unnamed bodies' desired
pose does not move; trajectory_changed tells the waypoints in force with absolute times (valid
against protocol/schema); bad trajectories (an unknown body, times out of order, NaN, too many
waypoints, a rotation of the wrong shape for the robot's dim, the planar form in a spatial room)
are refused naming the field and change nothing (get_scenario's trajectory stays); reset brings
the scenario's trajectory back (trajectory_changed again); and `serve --record` records it so
that `mmsim run --replay` writes the frames' desired and actual poses at every step."""
import asyncio
import csv
import json
import os
import subprocess
import tempfile

from mmsim_harness import req, step_state, Server, Validator, check, close, connect, hello, mmsim_path, wait_for

V = Validator()


def desired(f, planar):
    """the desired positions of every body in a frame: {name: [x, y(, z)]}"""
    if planar:
        return {s: [f["desired"][s]["x"], f["desired"][s]["y"]] for s in ("macro", "micro")}
    return {b["name"]: b["p_des"] for b in f["bodies"]}


def close_to(a, b, tol=2e-8):
    return all(abs(x - y) <= tol * max(1.0, abs(x), abs(y)) for x, y in zip(a, b))


async def one_robot(srv, rec_dir, scenario, planar):
    ws = await connect(srv)
    await hello(ws)
    r = await req(ws, {"type": "create_room", "id": "c", "scenario": scenario, "clock": "lockstep"})
    await req(ws, {"type": "join_room", "id": "j", "room": r["room"]})
    h = await wait_for(ws, lambda m: m["type"] == "hello", 10)
    check(h["limits"]["max_waypoints"] == 64, f"{scenario}: hello limits {h['limits']['max_waypoints']}")
    names = ["macro", "micro"] if planar else [b["name"] for b in h["robot"]["bodies"]]
    dim = 2 if planar else h["robot"]["dim"]
    frames = [await step_state(ws, i, 0.1) for i in range(1, 11)]
    t0 = frames[-1]["t"]
    check(abs(t0 - 1.0) < 1e-9, f"t after 10 steps {t0}")
    before = (await req(ws, {"type": "get_scenario", "id": "s0"}, expect="scenario"))["scenario"]["trajectory"]
    b0, hold = names[0], desired(frames[-1], planar)
    p0 = hold[b0]
    d = [0.5, 0.2, 0.1][:dim]
    p1 = [x + y for x, y in zip(p0, d)]
    rot = 1.0 if dim == 2 else [0, 0, 1.0]
    bad_rot = [0, 0, 1.0] if dim == 2 else 1.0
    wp = lambda t, p, **k: {"t": t, "bodies": {b0: dict({"p": p}, **k)}}
    bad = [
        ([wp(0, p0), {"t": 2, "bodies": {"NOPE": {"p": p1}}}], "bad_field", "waypoints[1].bodies.NOPE"),
        ([wp(1, p0), wp(0.5, p1)], "out_of_range", "waypoints[1].t"),
        ([wp(0, p0, rotation_deg=bad_rot)], "bad_field", f"waypoints[0].bodies.{b0}.rotation_deg"),
        ([wp(0, p0 + [1.0])], "bad_field", f"waypoints[0].bodies.{b0}.p") if dim == 2 else
        ([wp(0, p0[:2])], "bad_field", f"waypoints[0].bodies.{b0}.p"),
        ([wp(i, p0) for i in range(65)], "out_of_range", "waypoints"),
    ]
    if not planar:
        bad.append(([{"t": 0, "macro": {"x": 0, "y": 0, "phi_deg": 0}}], "bad_field", "waypoints[0].bodies"))
    for k, (w, code, field) in enumerate(bad):
        e = await req(ws, {"type": "set_trajectory", "id": f"b{k}", "relative": True, "waypoints": w}, expect="error")
        check(e["code"] == code and e["field"] == field and field in e["message"], f"{scenario}: {field}: {e}")
    # NaN is not JSON: the text check refuses it, naming the member (no id to echo)
    await ws.send('{"type": "set_trajectory", "id": "nan", "waypoints": [{"t": NaN, "bodies": {}}]}')
    e = await wait_for(ws, lambda m: m["type"] == "error", 30)
    V.validate(e)
    check(e["code"] == "not_finite" and e["field"] == "waypoints[0].t", f"NaN: {e}")
    after = (await req(ws, {"type": "get_scenario", "id": "s1"}, expect="scenario"))["scenario"]["trajectory"]
    check(after == before, f"{scenario}: a refused trajectory changed the scenario: {after}")

    # the good one, relative: t = 0 is now
    seen = []
    msg = {"type": "set_trajectory", "id": "ok", "relative": True,
           "waypoints": [wp(0, p0), wp(2, p1, rotation_deg=rot)]}
    await ws.send(json.dumps(msg))
    ev = await wait_for(ws, lambda m: m.get("event") == "trajectory_changed", 30, seen)
    V.validate(ev)
    check(any(m.get("id") == "ok" and m["type"] == "ack" for m in seen) or
          (await wait_for(ws, lambda m: m.get("id") == "ok", 30))["type"] == "ack", "no ack")
    ts = [w["t"] for w in ev["waypoints"]]
    check(close_to(ts, [t0, t0 + 2]), f"{scenario}: event times {ts}")
    if planar:
        check(close_to([ev["waypoints"][1]["macro"]["x"], ev["waypoints"][1]["macro"]["y"]], p1) and
              close_to([ev["waypoints"][1]["micro"]["x"], ev["waypoints"][1]["micro"]["y"]], hold["micro"]),
              f"planar event {ev['waypoints']}")
    else:
        last = ev["waypoints"][1]["bodies"]
        check(sorted(last) == sorted(names) and close_to(last[b0]["p"], p1) and last[b0]["rotation_deg"] == rot,
              f"{scenario}: event {last}")
        for n in names[1:]:
            check(close_to(last[n]["p"], hold[n]), f"{scenario}: {n} does not hold: {last[n]}")
        sc = (await req(ws, {"type": "get_scenario", "id": "s2"}, expect="scenario"))["scenario"]["trajectory"]
        check(len(sc["waypoints"]) == 2 and close_to(sc["waypoints"][1]["bodies"][b0]["p"], p1), f"get_scenario {sc}")
    frames += [await step_state(ws, i, 0.1) for i in range(11, 41)]
    at = {round(f["t"], 6): desired(f, planar) for f in frames}
    half = [x + 0.5 * y for x, y in zip(p0, d)]
    check(close_to(at[2.0][b0], half), f"{scenario}: at 2 s {at[2.0][b0]}, half way {half}")
    check(close_to(at[3.0][b0], p1) and close_to(at[4.0][b0], p1), f"{scenario}: at 3, 4 s {at[3.0][b0]} {at[4.0][b0]}, {p1}")
    for n in names[1:]:
        check(all(close_to(at[t][n], hold[n]) for t in (1.5, 2.0, 3.0, 4.0)), f"{scenario}: {n} moved: {at[4.0][n]} vs {hold[n]}")
    moved = max(abs(a - b) for a, b in zip(frames[-1]["bodies"][0]["p"] if not planar else
                                             [frames[-1]["macro"]["x"], frames[-1]["macro"]["y"]], p0))
    check(moved > 0.1, f"{scenario}: the robot did not follow ({moved} m)")
    await req(ws, {"type": "close_room", "id": "x", "room": r["room"]})
    await wait_for(ws, lambda m: m["type"] == "hello", 5)

    # reset brings the scenario's trajectory back, announced
    r2 = await req(ws, {"type": "create_room", "id": "c2", "scenario": scenario, "clock": "lockstep"})
    await req(ws, {"type": "join_room", "id": "j2", "room": r2["room"]})
    await wait_for(ws, lambda m: m["type"] == "hello", 10)
    await req(ws, dict(msg, id="ok2"))
    seen = []
    await ws.send(json.dumps({"type": "reset", "id": "rs"}))
    ev = await wait_for(ws, lambda m: m.get("event") == "trajectory_changed", 30, seen)
    sc = (await req(ws, {"type": "get_scenario", "id": "s3"}, expect="scenario"))["scenario"]["trajectory"]
    check(sc == before, f"{scenario}: reset left {sc}")
    await req(ws, {"type": "close_room", "id": "x2", "room": r2["room"]})
    await close(ws)

    # the recording replayed headless: the frames' desired and actual poses at every step
    rec = os.path.join(rec_dir, r["room"] + ".jsonl")
    lines = [json.loads(x) for x in open(rec)]
    cmd = [x["command"] for x in lines if x["type"] == "command" and x["command"]["type"] == "set_trajectory"]
    check(len(cmd) == 1 and "bodies" in cmd[0]["waypoints"][0], f"{scenario}: recorded {cmd}")
    out = os.path.join(rec_dir, "out-" + scenario)
    p = subprocess.run([mmsim_path(), "run", "--replay", rec, "--out", out], capture_output=True, text=True, timeout=120)
    check(p.returncode == 0, f"mmsim run --replay: {p.returncode} {p.stderr}")
    rows = {round(float(x["t_s"]), 9): x for x in csv.DictReader(open(os.path.join(out, "run.csv")))}
    n = 0
    for f in frames:
        row = rows.get(round(f["t"], 9))
        check(row is not None, f"{scenario}: no replayed row at {f['t']}")
        if planar:
            pairs = [(row["x_G_d_m"], f["desired"]["macro"]["x"]), (row["y_g_d_m"], f["desired"]["micro"]["y"]),
                     (row["x_G_m"], f["macro"]["x"]), (row["y_g_m"], f["micro"]["y"])]
        else:
            pairs = [(row[f"{b['name']}.{k}_d_m"], b["p_des"][i]) for b in f["bodies"] for i, k in enumerate("xyz")]
            pairs += [(row[f"{b['name']}.{k}_m"], b["p"][i]) for b in f["bodies"] for i, k in enumerate("xyz")]
        for a, b in pairs:
            check(float(f"{float(a):.9g}") == b, f"{scenario}: replay at {f['t']}: {a} vs {b}")
            n += 1
    print(f"{scenario}: set_trajectory at t = {t0:g} s followed (body {b0} moved {moved:.3f} m, others held); "
          f"{len(bad) + 1} bad trajectories refused by field; reset restored it; the replay matches {n} values "
          f"of {len(frames)} frames")


def main():
    with tempfile.TemporaryDirectory(prefix="mmsim-traj-") as rec, Server("--record", rec) as srv:
        for scenario, planar in (("lar-spatial", False), ("chain-3", False), ("paper", True)):
            asyncio.run(one_robot(srv, rec, scenario, planar))
        check(srv.alive(), "server died")
    print("ok")


if __name__ == "__main__":
    main()
