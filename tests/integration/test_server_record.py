"""Recording, replay and shutdown: a session of the paper scenario at time scale 4 with
--record and --record-csv (disturbances, gains, pause / step / resume, trajectory, resolver,
a solver failure recovered by new gains, a reset, the server's own restarts at the end of the
run) is stopped with SIGTERM while a client reads: the client sees close 1001, the server
exits 0, the recording ends with its end line and holds every acked command; then
`mmsim run --replay` gives a run.csv byte-identical to the live one. A paused room stepped
through a failure and back by new gains replays byte-identically too, its failures recorded at
their last good states. A recording on a full
disk (/dev/full) is reported on stderr, in /metrics and /healthz, and the simulation keeps
streaming; SIGINT stops a server like SIGTERM."""
import asyncio
import json
import os
import signal
import tempfile
import time

import websockets

from mmsim_harness import (ROOT, Server, Validator, check, close, connect, hello, raw_ws_connect, replay_rows,
                           req, request, states, wait_for)
from test_server_http import healthz, metrics

V = Validator()
CHANGES = {"set_gains", "disturbance", "clear_disturbances", "pause", "resume", "reset", "step",
           "set_time_scale", "set_trajectory", "set_resolver"}


async def session(srv):
    ws = await connect(srv)
    await hello(ws)
    seen, acked = [], []

    async def req(msg, expect="ack"):
        r = await request(ws, dict(msg, id=len(seen) + 1000), seen=seen)
        V.validate(r)
        check(r["type"] == expect, f"{msg}: {r}")
        if r["type"] == "ack" and msg["type"] in CHANGES:
            acked.append(msg["type"])
        return r

    await states(ws, 0.4, seen)
    await req({"type": "disturbance", "target": "micro", "kind": "step", "F": [20, 0, 0], "duration": 1})
    await req({"type": "disturbance", "target": "macro", "kind": "gust", "mean": [100, 50, 0],
               "sigma": [30, 30, 0], "n": 8, "seed": 7, "delay": 0.3})
    await states(ws, 0.4, seen)
    await req({"type": "set_gains", "stage": "micro", "kp": [2e5, 2e5, 2e5], "kd": [1.5e7, 1e7, 1e7]})
    await req({"type": "pause"})
    await states(ws, 0.2, seen)
    await req({"type": "step", "n": 3})
    await req({"type": "step", "dt": 0.0123})
    await req({"type": "resume"})
    await req({"type": "set_trajectory", "relative": True, "waypoints": [
        {"t": 0.1, "macro": {"x": 0.3, "y": 0.1, "phi_deg": -2.7}},
        {"t": 1.3, "macro": {"x": 0.2, "y": 0.25, "phi_deg": 1.3}, "micro": {"x": 0.21, "y": 0.24, "psi_deg": 0.7}}]})
    await req({"type": "set_resolver", "resolver": "feasible"})
    await states(ws, 0.5, seen)
    await req({"type": "set_time_scale", "time_scale": 6})
    await req({"type": "step", "n": 1}, expect="error")      # not paused: not recorded
    # a solver failure, recovered by new gains from the last good state
    await req({"type": "disturbance", "target": "micro", "kind": "step", "F": [1e5, 0, 0]})
    await wait_for(ws, lambda m: m.get("event") == "solver_error", 10, seen)
    await req({"type": "clear_disturbances"})
    await req({"type": "set_gains", "stage": "micro", "kp": [1e5] * 3, "kd": [1e7] * 3})
    await states(ws, 0.3, seen)
    await req({"type": "reset"})
    await req({"type": "set_time_scale", "time_scale": 8})
    # through at least one end of the run (15 s of simulated time)
    await wait_for(ws, lambda m: m.get("event") == "end_of_run" and m.get("behaviour") == "restart", 10, seen)
    await states(ws, 0.3, seen)
    for m in seen:
        V.validate(m)
    return ws, acked, seen


async def stop_while_reading(srv, ws):
    """SIGTERM with a client that reads: everything queued arrives, then close 1001"""
    loop = asyncio.get_event_loop()
    got = []

    async def reader():
        try:
            while True:
                got.append(json.loads(await ws.recv()))
        except websockets.ConnectionClosed:
            return

    task = asyncio.ensure_future(reader())
    await asyncio.sleep(0.2)
    t0 = time.monotonic()
    rc = await loop.run_in_executor(None, srv.stop)
    await asyncio.wait_for(task, 5)
    print(f"SIGTERM: exit {rc} after {time.monotonic() - t0:.2f} s; client closed with "
          f"{ws.close_code} {ws.close_reason!r} after {len(got)} more messages")
    check(rc == 0, f"exit status {rc} after SIGTERM")
    check(ws.close_code == 1001, f"close code {ws.close_code}, not 1001 (going away)")
    check(got and got[-1]["type"] == "state", "no frames before the close")


async def live_session(srv):
    ws, acked, _ = await session(srv)
    await stop_while_reading(srv, ws)
    return acked


def replay_matches(rec, live, acked, tmp):
    lines = [json.loads(x) for x in open(rec)]
    check(lines[0]["type"] == "scenario" and lines[0]["scenario"]["name"] == "paper", "line 1")
    check(lines[-1]["type"] == "end", f"last line {lines[-1]}")
    cmds = [x for x in lines if x["type"] == "command"]
    mine = [x["command"]["type"] for x in cmds if "source" not in x]
    eor = [x for x in lines if x["type"] == "restart"]
    check(mine == acked, f"recorded commands {mine}\n  acked {acked}")
    check(eor and all(x["t"] == 15 for x in eor), f"end-of-run restarts {eor}")
    check(any(x["type"] == "failure" for x in lines), "no failure line")
    check(all(x["type"] != "command" or "id" not in x["command"] for x in lines), "ids recorded")
    ts = [x["t"] for x in lines[1:]]
    n_live = sum(1 for _ in open(live))
    check(n_live > 500, f"live csv has only {n_live} lines")
    stdout, _ = replay_rows(rec, live, os.path.join(tmp, "replay"))
    print(stdout.strip())
    print(f"replay of {len(cmds)} commands ({len(eor)} end-of-run restarts, t up to {max(ts):.3f}): "
          f"run.csv byte-identical to the live {n_live} lines")


def recording_server(tmp, name, scen):
    """a server of scen recording into tmp/NAME.jsonl and its rows into tmp/NAME.csv"""
    rec, live = os.path.join(tmp, name + ".jsonl"), os.path.join(tmp, name + ".csv")
    return Server("--record", rec, "--record-csv", live, scenario=scen), rec, live


async def paused_at_zero(srv):
    """a client of srv's main room, paused and reset to t = 0: the same run every time"""
    ws = await connect(srv)
    await hello(ws)
    await req(ws, {"type": "pause", "id": 1})
    await req(ws, {"type": "reset", "id": 10})
    return ws


async def paused_steps_through_a_failure(tmp):
    """A paused room (paper.json with rows at 60 Hz and the tension LP) stepped through a solver
    failure and back by new gains, then reset: the step that fails goes well for slices of solver
    steps after its last row before the slice that fails (unless a tick's deadline cuts it), so
    its last good state is later than the last call's time. The failure and the commands after
    it are recorded at that last good state, and the replay is byte-identical (before, they were
    recorded at the last call's time while the room went on from the later state)."""
    scen = json.load(open(ROOT / "scenarios" / "paper.json"))
    scen["output_rate"] = 60
    srv, rec, live = recording_server(tmp, "steps", scen)
    try:
        ws = await paused_at_zero(srv)
        await req(ws, {"type": "set_resolver", "id": 2, "resolver": "feasible"})
        await req(ws, {"type": "step", "id": 3, "dt": 0.3})
        await req(ws, {"type": "disturbance", "id": 4, "target": "micro", "kind": "step", "F": [1e5, 0, 0]})
        e = await req(ws, {"type": "step", "id": 5, "dt": 2}, expect="error")
        check(e["code"] == "solver_failed", f"the push out of the workspace: {e}")
        await req(ws, {"type": "clear_disturbances", "id": 6})
        await req(ws, {"type": "set_gains", "id": 7, "stage": "micro", "kp": [1e5] * 3, "kd": [1e7] * 3})
        steps = 0
        while steps < 100:
            steps += 1
            r = await request(ws, {"type": "step", "id": 100 + steps, "dt": 0.005})
            if r["type"] == "error":
                break
        check(r["type"] == "error" and r["code"] == "solver_failed", f"the micro came back: {r}")
        await req(ws, {"type": "reset", "id": 8})
        await req(ws, {"type": "step", "id": 9, "dt": 0.1})
        await close(ws)
    finally:
        srv.stop()
        srv.tmp.cleanup()
    lines = [json.loads(x) for x in open(rec)]
    fails = [x for x in lines if x["type"] == "failure"]
    check(len(fails) == 2 and all(f"last good state at t = {x['t']:.9g} s" in x["message"] for x in fails),
          f"failures not at their last good states: {fails}")
    _, a = replay_rows(rec, live, os.path.join(tmp, "steps-replay"))
    print(f"a paused room stepped through a failure (last good state at t = {fails[0]['t']:.9g} s) and {steps} steps "
          f"of 5 ms after new gains: the replay's {len(a)} rows byte-identical")


async def a_body_named_room_that_fails_replays_failed(tmp):
    """A room of the body-named paper robot (its file keeps the paper's workspace bound) pushed out of
    its workspace and left failed: `mmsim run --replay` gives the live rows byte for byte, and its
    summary says failed with the room's message, as the short form's replay does."""
    scen = json.load(open(ROOT / "scenarios" / "paper-bodies.json"))
    scen["robot"] = str(ROOT / "robots" / "paper-2x4rpr.json")
    srv, rec, live = recording_server(tmp, "bodies", scen)
    try:
        ws = await paused_at_zero(srv)
        await req(ws, {"type": "step", "id": 3, "dt": 0.3})
        await req(ws, {"type": "disturbance", "id": 4, "target": "micro", "kind": "step", "F": [1e5, 0, 0]})
        e = await req(ws, {"type": "step", "id": 5, "dt": 2}, expect="error")
        check(e["code"] == "solver_failed" and "left the workspace" in e["message"], f"the push out of the workspace: {e}")
        await close(ws)
    finally:
        srv.stop()
        srv.tmp.cleanup()
    failure = [x for x in map(json.loads, open(rec)) if x["type"] == "failure"]
    check(len(failure) == 1, f"one failure recorded: {failure}")
    out = os.path.join(tmp, "bodies-replay")
    _, a = replay_rows(rec, live, out)
    summ = json.load(open(os.path.join(out, "summary.json")))
    check(summ["status"] == "failed" and "left the workspace" in summ["message"] and summ["solver"]["failed"] == 1,
          f"the replay's summary of a failed room: {summ['status']}, {summ.get('message')!r}")
    print(f"a body-named room that failed: the replay's {len(a)} rows byte-identical, its summary failed")


async def full_disk():
    with Server("--record", "/dev/full", "--time-scale", "2") as srv:
        ws = await connect(srv)
        await hello(ws)
        for i in range(3):
            r = await request(ws, {"type": "set_gains", "id": i, "stage": "micro", "kp": [1e5 + i] * 3,
                                   "kd": [1e7] * 3})
            check(r["type"] == "ack", f"set_gains with a full disk: {r}")
        fr = []                 # 25 frames, however long a loaded machine takes (bounded)
        for _ in range(10):
            fr += await states(ws, 1.0)
            if len(fr) >= 25:
                break
        check(len(fr) >= 25 and fr[-1][1]["t"] > fr[0][1]["t"], f"not streaming on a full disk: {len(fr)} frames")
        err = srv.stderr()
        check("--record '/dev/full'" in err and "No space left on device" in err, f"stderr: {err[-400:]}")
        check(err.count("recording stopped") == 1, "reported more than once")
        _, m = metrics(srv.port)
        check(m[("mmsim_record_errors_total", 'file="record"')] >= 1, "not counted in /metrics")
        check(healthz(srv.port)["recording"] == "failed", "/healthz does not say the recording failed")
        await close(ws)
    with Server("--record-csv", "/dev/full") as srv:
        ws = await connect(srv)
        await hello(ws)
        fr = []     # 4 KiB of rows fill the stdio buffer in ~0.3 s of sim time; 30 frames after, however
        for _ in range(10):     # long a loaded machine takes (bounded)
            fr += await states(ws, 1.0)
            if len(fr) >= 30 and "--record-csv" in srv.stderr():
                break
        check(len(fr) >= 30 and fr[-1][1]["t"] > fr[0][1]["t"], f"not streaming with the csv on a full disk: {len(fr)} frames")
        check("--record-csv" in srv.stderr(), f"csv failure not reported: {srv.stderr()[-300:]}")
        _, m = metrics(srv.port)
        check(m[("mmsim_record_errors_total", 'file="csv"')] == 1, "csv failure not counted once")
        await close(ws)
    print("full disk: reported on stderr, /metrics and /healthz; the simulation kept streaming")


def sigint():
    """SIGINT, with a client that never reads (its buffers full): the server does not wait for
    it longer than its drain time, and exits 0 with the recording ended"""
    with tempfile.TemporaryDirectory() as tmp:
        rec = os.path.join(tmp, "r.jsonl")
        srv = Server("--record", rec)
        stalled = raw_ws_connect(srv.port)
        time.sleep(1.0)
        t0 = time.monotonic()
        srv.proc.send_signal(signal.SIGINT)
        rc = srv.proc.wait(10)
        dt = time.monotonic() - t0
        stalled.close()
        srv.tmp.cleanup()
        lines = open(rec).read().splitlines()
        check(rc == 0 and json.loads(lines[-1])["type"] == "end", f"SIGINT: exit {rc}, last line {lines[-1:]}")
        check(dt < 4, f"SIGINT with a stalled client took {dt:.1f} s")
    print(f"SIGINT with a stalled client: exit 0 after {dt:.2f} s, recording ended")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        rec, live = os.path.join(tmp, "rec.jsonl"), os.path.join(tmp, "live.csv")
        srv = Server("--time-scale", "4", "--record", rec, "--record-csv", live)
        try:
            acked = asyncio.run(live_session(srv))
        finally:
            srv.stop()
            err = srv.stderr()
            srv.tmp.cleanup()
        check("Sanitizer" not in err and "runtime error:" not in err, f"server stderr:\n{err[-3000:]}")
        replay_matches(rec, live, acked, tmp)
        asyncio.run(paused_steps_through_a_failure(tmp))
        asyncio.run(a_body_named_room_that_fails_replays_failed(tmp))
    asyncio.run(full_disk())
    sigint()
    print("ok")


if __name__ == "__main__":
    main()
