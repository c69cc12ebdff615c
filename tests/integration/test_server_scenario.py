"""get_scenario: the reply is the room's scenario file as it runs now, the scenario's own
disturbances included (hello names only their kinds), and `mmsim run` on it runs what the room
runs: main's export of scenarios/paper.json gives the run.csv of paper.json itself byte for
byte (cJSON's own printing loses the last bit of some gust numbers: the run then differs at
5e-9), and a lock-step
room changed by commands at t = 0 (gains, resolver, a disturbance) steps through the frames that
`mmsim run` of its export writes. Bad requests: members it does not take. The Python client's
get_scenario gives the same file."""
import asyncio
import csv
import json
import os
import subprocess
import sys
import tempfile

from mmsim_harness import ROOT, Server, Validator, check, close, connect, hello, mmsim_path, recv, wait_for

sys.path.insert(0, str(ROOT / "clients" / "python"))
from mmsim_client import Client  # noqa: E402

V = Validator()
PAPER = ROOT / "scenarios" / "paper.json"


async def req(ws, msg, expect):
    await ws.send(json.dumps(msg))
    r = await wait_for(ws, lambda m: m.get("id") == msg["id"] and m["type"] in ("ack", "error", "state", "scenario"))
    V.validate(r)
    check(r["type"] == expect, f"{msg['type']}: expected {expect}, got {json.dumps(r)[:300]}")
    return r


def run(scenario_path, out, duration):
    p = subprocess.run([mmsim_path(), "run", "--scenario", str(scenario_path), "--duration", str(duration),
                        "--out", out], capture_output=True, text=True, timeout=120, cwd=str(ROOT))
    check(p.returncode == 0, f"mmsim run {scenario_path}: {p.stderr}")
    with open(os.path.join(out, "run.csv")) as f:
        return list(csv.DictReader(f))


def close_to(a, b, what):
    check(abs(a - b) <= 5e-9 * abs(b) + 1e-12, f"{what}: {a} in the room, {b} in mmsim run of the export")


async def main_room(srv, tmp):
    ws = await connect(srv)
    h = await hello(ws)
    own = h["scenario"]["disturbances"]
    check(own and all(set(d) <= {"target", "kind", "start", "duration"} for d in own),
          f"hello describes the scenario's disturbances by kind only: {own}")
    r = await req(ws, {"type": "get_scenario", "id": "gs-1"}, "scenario")
    check(r["room"] == "main" and r["t"] >= 0, f"reply {json.dumps(r)[:200]}")
    sc = r["scenario"]
    gust = [d for d in sc["disturbances"] if d["kind"] == "gust"]
    check(len(gust) == 1 and gust[0]["mean"] == [800, 400, 0] and len(gust[0]["components"]["x"]["amp"]) > 0,
          f"the export lacks the paper's gust with its components: {json.dumps(sc['disturbances'])[:300]}")
    # bad requests change nothing and name the member
    e = await req(ws, {"type": "get_scenario", "id": "gs-2", "room": "main"}, "error")
    check(e["code"] == "unknown_field" and "room" in e["message"], f"get_scenario with a room: {e}")
    await close(ws)
    async with Client(srv.url) as c:     # the Python client's call gives the same file
        again = await c.get_scenario()
    check(again == sc, "mmsim_client's get_scenario differs from the raw reply")
    path = os.path.join(tmp, "main-export.json")
    with open(path, "w") as f:
        json.dump(sc, f)
    a = run(path, os.path.join(tmp, "a"), 3)
    b = run(PAPER, os.path.join(tmp, "b"), 3)
    check(len(a) == len(b) and len(a) > 100, f"{len(a)} rows from the export, {len(b)} from paper.json")
    # the export's numbers are the room's bits: the same run.csv, byte for byte
    diff = next((i for i, (ra, rb) in enumerate(zip(a, b)) if ra != rb), None)
    check(diff is None, f"mmsim run of main's export differs from paper.json at row {diff}: {a[diff] if diff is not None else ''}")
    return len(a)


async def changed_lockstep_room(srv, tmp):
    ws = await connect(srv)
    await hello(ws)
    c = await req(ws, {"type": "create_room", "id": "c1", "scenario": "paper", "clock": "lockstep"}, "ack")
    await req(ws, {"type": "join_room", "id": "j1", "room": c["room"]}, "ack")
    await wait_for(ws, lambda m: m["type"] == "hello")
    gains = {"kp": [2e5, 2e5, 2e5], "kd": [1e4, 1e4, 1e4]}
    await req(ws, {"type": "set_gains", "id": "g1", "stage": "micro", **gains}, "ack")
    await req(ws, {"type": "set_resolver", "id": "r1", "resolver": "feasible"}, "ack")
    await req(ws, {"type": "disturbance", "id": "d1", "target": "micro", "kind": "step", "delay": 0.5,
                   "F": [20, 0, 0]}, "ack")
    r = await req(ws, {"type": "get_scenario", "id": "gs-3"}, "scenario")
    sc = r["scenario"]
    check(r["room"] == c["room"] and r["t"] == 0, f"reply room {r['room']}, t {r['t']}")
    check(sc["gains"]["micro"] == gains and sc["resolver"] == "feasible", f"export gains {sc['gains']}, resolver {sc['resolver']}")
    kinds = sorted((d["kind"], d["target"], d["start"]) for d in sc["disturbances"])
    check(kinds == [("gust", "macro", 0), ("step", "micro", 0.5)], f"export disturbances {kinds}")
    frames = []
    for i in range(8):
        await ws.send(json.dumps({"type": "step", "id": f"s{i}", "dt": 0.25}))
        frames.append(await wait_for(ws, lambda m: m["type"] == "state" and m.get("id") == f"s{i}"))
    await close(ws)
    path = os.path.join(tmp, "room-export.json")
    with open(path, "w") as f:
        json.dump(sc, f)
    rows = run(path, os.path.join(tmp, "c"), 2)
    for f in frames:
        row = next((x for x in rows if abs(float(x["t_s"]) - f["t"]) < 1e-9), None)
        check(row is not None, f"run.csv has no row at t = {f['t']}")
        for a, k in [(f["macro"]["x"], "x_G_m"), (f["micro"]["x"], "x_g_m"), (f["micro"]["psi_deg"], "psi_deg"),
                     (f["cables"]["tension"][0], "tau_A1_N"), (f["cables"]["tension"][5], "tau_a2_N"),
                     (f["disturbance"]["F_d"][0], "F_dx_N"), (f["disturbance"]["F_D"][0], "F_Dx_N")]:
            close_to(a, float(row[k]), f"t = {f['t']} s, {k}")
    check(frames[-1]["disturbance"]["F_d"][0] == 20, f"the step is not in force at 2 s: {frames[-1]['disturbance']}")
    return len(frames)


async def main():
    with tempfile.TemporaryDirectory(prefix="mmsim-scenario-") as tmp, \
            Server("--scenario", str(PAPER), "--scenario-dir", str(ROOT / "scenarios")) as srv:
        n = await main_room(srv, tmp)
        m = await changed_lockstep_room(srv, tmp)
    print(f"ok: main's export runs as paper.json (the same {n} rows of run.csv, byte for byte); "
          f"a changed lock-step room's {m} frames equal mmsim run of its export")


if __name__ == "__main__":
    asyncio.run(main())
