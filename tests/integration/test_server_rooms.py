"""Rooms on one server: create / join / list / close, GET /rooms, /ws?room=ID; isolation (a gust
or a solver failure in one room changes nothing in another: its frames equal a solo run);
lock-step rooms (each step's ack is followed by the state at the new time, the run equals
`mmsim run` on the same scenario bit for bit, the end of the run holds); --record DIR; closing a room with clients in
it, the idle timeout, the 17th create_room and bad room ids."""
import asyncio
import csv
import http.client
import json
import os
import subprocess
import tempfile
import urllib.request

import websockets

from mmsim_harness import (STILL, SUBPROTOCOL, Server, Validator, check, close, connect, hello, mmsim_path,
                           recv, request, wait_for)

V = Validator()
GUST = {"type": "disturbance", "target": "macro", "kind": "gust", "mean": [300, 100, 0],
        "sigma": [80, 80, 0], "n": 8, "seed": 3}


def get_json(srv, path):
    with urllib.request.urlopen(f"http://127.0.0.1:{srv.port}{path}", timeout=5) as r:
        return json.loads(r.read())


async def req(ws, msg, expect="ack"):
    await ws.send(json.dumps(msg))
    r = await wait_for(ws, lambda m: m.get("id") == msg["id"] and m["type"] in ("ack", "error", "state", "rooms"))
    V.validate(r)
    check(r["type"] == expect, f"{msg['type']}: expected {expect}, got {r}")
    return r


async def lockstep_room(ws, scenario="paper", rid=1):
    r = await req(ws, {"type": "create_room", "id": f"c{rid}", "scenario": scenario, "clock": "lockstep"})
    check(r["clock"] == "lockstep" and r["room"].startswith("r"), f"create_room ack {r}")
    await req(ws, {"type": "join_room", "id": f"j{rid}", "room": r["room"]})
    h = await hello(ws)
    V.validate(h)
    check(h["room"] == {"id": r["room"], "name": r["room"], "clock": "lockstep"} and h["run_state"] == "ready"
          and h["t"] == 0, f"hello in the lock-step room {h}")
    return r["room"]


async def step(ws, i, dt=0.01):
    """one step: the ack, then the state at the new time with the step's id, nothing between"""
    await ws.send(json.dumps({"type": "step", "id": i, "dt": dt}))
    got = []
    while True:
        m = await recv(ws, 10)
        # events, and the room's frame of the state before this step (on joining) may come first
        if m["type"] == "event" or (not got and m["type"] == "state" and "id" not in m):
            continue
        got.append(m)
        if m["type"] == "state" or m["type"] == "error":
            break
    check(len(got) == 2 and got[0]["type"] == "ack" and got[0]["id"] == i and got[1]["id"] == i,
          f"step {i}: replies {[(m['type'], m.get('id')) for m in got]}")
    check(got[1]["t"] == got[0]["t"], f"step {i}: state at {got[1]['t']}, ack at {got[0]['t']}")
    return got[1]


async def lockstep_vs_run(srv, tmp):
    ws = await connect(srv)
    await hello(ws)
    rid = await lockstep_room(ws)
    # 3 s of the paper scenario, each step ending on run.csv's grid k / 100 exactly: the room's clock
    # adds dt to its time, and 0.01 added 40 times is 0.4 + 6e-17, where the micro tensions
    # (K_d = 1e7) already differ from the row at 0.4 in the 12th digit
    frames, t = [], 0.0
    for i in range(1, 301):
        dt = i / 100 - t
        frames.append(await step(ws, i, dt))
        t += dt
    ts = [f["t"] for f in frames]
    check(all(abs(t - 0.01 * k) < 1e-12 for k, t in zip(range(1, 301), ts)), f"step times {ts[:5]}")
    out = os.path.join(tmp, "run")
    p = subprocess.run([mmsim_path(), "run", "--scenario", "scenarios/paper.json", "--out", out],
                       capture_output=True, text=True, timeout=120)
    check(p.returncode == 0, f"mmsim run: {p.stderr}")
    rows = {round(float(r["t_s"]), 9): r for r in csv.DictReader(open(os.path.join(out, "run.csv")))}
    compared = 0
    for f in frames:
        r = rows.get(round(f["t"], 9))
        if r is None:
            continue
        for key, val in (("x_G_m", f["macro"]["x"]), ("y_G_m", f["macro"]["y"]), ("x_g_m", f["micro"]["x"]),
                         ("y_g_m", f["micro"]["y"]), ("tau_a1_N", f["cables"]["tension"][4])):
            # frames carry 9 significant digits, run.csv 15: equal to the frame's digits
            check(float(f"{float(r[key]):.9g}") == val, f"t = {f['t']}: {key} {val} in the frame, {r[key]} in run.csv")
        compared += 1
    check(compared >= 150, f"only {compared} frames matched run.csv rows")
    # the end of the run holds: steps stop at the duration, then end_of_run
    r = await request(ws, {"type": "step", "id": "long", "dt": 60})
    check(r["type"] == "ack", f"long step {r}")
    st = await wait_for(ws, lambda m: m.get("id") == "long" and m["type"] == "state", 60)
    check(st["t"] == 15, f"a lock-step run holds at its duration, t = {st['t']}")
    r = await req(ws, {"type": "step", "id": "more", "dt": 0.01}, expect="error")
    check(r["code"] == "end_of_run", f"step after the end {r}")
    r = await req(ws, {"type": "resume", "id": "res"}, expect="error")
    check(r["code"] == "wrong_clock", f"resume in a lock-step room {r}")
    print(f"lock-step room {rid}: 300 steps, ack then state each; {compared} frames equal mmsim run's "
          f"rows to their 9 digits; holds at t = 15, then end_of_run; resume is wrong_clock")
    await req(ws, {"type": "close_room", "id": "x", "room": rid})
    await close(ws)


async def isolation(srv):
    """a gust in room A; room B's frames equal those of room C stepped alone later"""
    a, b = await connect(srv), await connect(srv)
    await hello(a)
    await hello(b)
    ra = await lockstep_room(a, rid=11)
    rb = await lockstep_room(b, rid=12)
    fb = []
    for i in range(1, 101):
        if i == 20:
            await req(a, dict(GUST, id="g"))
            await req(a, {"type": "set_gains", "id": "k", "stage": "micro", "kp": [1e3] * 3, "kd": [1e3] * 3})
        fa = await step(a, i)
        fb.append(await step(b, i))
    check(fa["disturbance"]["F_D"] != fb[-1]["disturbance"]["F_D"], "the gust did not act in room A")
    await req(a, {"type": "close_room", "id": "xa", "room": ra})
    await req(b, {"type": "close_room", "id": "xb", "room": rb})
    for ws in (a, b):
        h = await wait_for(ws, lambda m: m["type"] == "hello", 5)
        check(h["room"]["id"] == "main", f"back in {h['room']}")
    c = await connect(srv)
    await hello(c)
    await lockstep_room(c, rid=13)
    fc = [await step(c, i) for i in range(1, 101)]
    strip = lambda f: {k: v for k, v in f.items() if k not in ("seq", "wall_time", "skipped", "solver")}
    diff = next((i for i, (x, y) in enumerate(zip(fb, fc)) if strip(x) != strip(y)), None)
    check(diff is None, f"room B's frames differ from a solo run at step {diff}: "
          f"{[(k, strip(fb[diff])[k], strip(fc[diff])[k]) for k in strip(fb[diff]) if strip(fb[diff])[k] != strip(fc[diff])[k]] if diff is not None else ''}")
    print("isolation: a gust and new gains in room A left room B's 100 frames identical to a solo run")
    for ws in (a, b, c):
        await close(ws)


async def management(srv):
    ws = await connect(srv)
    h = await hello(ws)
    check(h["room"]["id"] == "main", f"/ws joins main: {h.get('room')}")
    rooms = get_json(srv, "/rooms")
    V.validate(dict(rooms, type="rooms"))
    check([r["id"] for r in rooms["rooms"]] == ["main"], f"GET /rooms {rooms}")
    # bad ids and requests
    r = await req(ws, {"type": "join_room", "id": 1, "room": "nope"}, expect="error")
    check(r["code"] == "not_found" and r["field"] == "room", f"join_room nope {r}")
    r = await req(ws, {"type": "join_room", "id": 2, "room": "../x"}, expect="error")
    check(r["code"] == "bad_field" and r["field"] == "room", f"join_room ../x {r}")
    r = await req(ws, {"type": "close_room", "id": 3, "room": "main"}, expect="error")
    check(r["code"] == "bad_field", f"close main {r}")
    r = await req(ws, {"type": "create_room", "id": 4, "scenario": "../etc/passwd"}, expect="error")
    check(r["code"] == "bad_field" and r["field"] == "scenario", f"create_room ../ {r}")
    r = await req(ws, {"type": "create_room", "id": 5, "scenario": "absent"}, expect="error")
    check(r["code"] == "not_found", f"create_room absent {r}")
    r = await req(ws, {"type": "create_room", "id": 6, "scenario": {"duration": -1}}, expect="error")
    check(r["code"] == "out_of_range" and "duration" in r["message"], f"create_room bad scenario {r}")
    r = await req(ws, {"type": "create_room", "id": 7, "scenario": "paper", "clock": "fast"}, expect="error")
    check(r["code"] == "bad_field" and r["field"] == "clock", f"create_room clock {r}")
    conn = http.client.HTTPConnection("127.0.0.1", srv.port, timeout=5)
    conn.request("GET", "/ws?room=nope", headers={
        "Connection": "Upgrade", "Upgrade": "websocket", "Sec-WebSocket-Version": "13",
        "Sec-WebSocket-Key": "dGhlIHNhbXBsZSBub25jZQ==", "Sec-WebSocket-Protocol": SUBPROTOCOL})
    status = conn.getresponse().status
    conn.close()
    check(status == 404, f"/ws?room=nope: {status}")
    # 16 rooms besides main, then limit_reached
    made = []
    for i in range(16):
        r = await req(ws, {"type": "create_room", "id": 100 + i, "scenario": dict(STILL, name=f"s{i}")})
        made.append(r["room"])
    r = await req(ws, {"type": "create_room", "id": 117, "scenario": "paper"}, expect="error")
    check(r["code"] == "limit_reached", f"the 17th create_room {r}")
    listed = await req(ws, {"type": "list_rooms", "id": 118}, expect="rooms")
    check([x["id"] for x in listed["rooms"]] == ["main"] + made, f"list_rooms {listed}")
    # a client in a room that closes goes back to main
    other = await websockets.connect(srv.url + f"?room={made[0]}", subprotocols=[SUBPROTOCOL],
                                     open_timeout=5, compression=None)
    ho = await hello(other)
    check(ho["room"]["id"] == made[0], f"/ws?room= joined {ho.get('room')}")
    await req(ws, {"type": "close_room", "id": 119, "room": made[0]})
    ev = await wait_for(other, lambda m: m.get("event") == "room_closing", 5)
    check(ev["room"] == made[0] and ev["reason"] == "closed", f"room_closing {ev}")
    h2 = await wait_for(other, lambda m: m["type"] == "hello", 5)
    check(h2["room"]["id"] == "main", f"after its room closed: {h2['room']}")
    for i, rid in enumerate(made[1:]):
        await req(ws, {"type": "close_room", "id": 200 + i, "room": rid})
    check([x["id"] for x in get_json(srv, "/rooms")["rooms"]] == ["main"], "rooms left open")
    await close(other)
    await close(ws)
    print("rooms: GET /rooms, /ws?room=ID (404 if none), bad ids, 16 rooms then limit_reached, "
          "closing a room moves its clients to main")


async def failure_and_idle(srv):
    ws = await connect(srv)
    await hello(ws)
    r = await req(ws, {"type": "create_room", "id": 1, "scenario": STILL})
    rid = r["room"]
    await req(ws, {"type": "join_room", "id": 2, "room": rid})
    await hello(ws)
    await req(ws, {"type": "disturbance", "id": 3, "target": "micro", "kind": "step", "F": [1e5, 0, 0]})
    err = await wait_for(ws, lambda m: m.get("event") == "solver_error", 10)
    watcher = await connect(srv)
    hm = await hello(watcher)
    check(not hm["failed"] and hm["run_state"] == "running", f"main after a failure in {rid}: {hm['run_state']}")
    late = await websockets.connect(srv.url + f"?room={rid}", subprotocols=[SUBPROTOCOL], open_timeout=5)
    hl = await hello(late)
    check(hl["failed"] and hl["run_state"] == "failed" and hl["failure"] == err["message"], f"late joiner {hl}")
    room = next(x for x in get_json(srv, "/rooms")["rooms"] if x["id"] == rid)
    check(room["failed"] and room["failure"] == err["message"], f"GET /rooms {room}")
    frames = [m for m in [await recv(watcher) for _ in range(20)] if m["type"] == "state"]
    check(frames and all(not f["failed"] and not f["paused"] for f in frames), "main's frames changed")
    await close(late)
    await req(ws, {"type": "leave_room", "id": 4})
    await wait_for(ws, lambda m: m["type"] == "hello", 5)
    # nobody in it now: closed after --room-idle (1 s), announced to everyone
    ev = await wait_for(watcher, lambda m: m.get("event") == "room_closing", 5)
    check(ev["room"] == rid and ev["reason"] == "idle", f"idle close {ev}")
    check([x["id"] for x in get_json(srv, "/rooms")["rooms"]] == ["main"], "idle room still listed")
    await close(watcher)
    await close(ws)
    print("a solver failure in a room leaves main running; a late joiner learns it; idle room closed")


async def lockstep_bit_for_bit(srv, tmp, rec):
    """--record DIR records every room into its own file; the lock-step room stepped to its end
    in steps of 10 ms (the last one stops at the duration) replays to a run.csv byte for byte
    that of `mmsim run` on the scenario the room ran (the recording's first line)"""
    ws = await connect(srv)
    await hello(ws)
    rid = await lockstep_room(ws, rid=21)
    n = 0
    while True:
        await ws.send(json.dumps({"type": "step", "id": n, "dt": 0.01}))
        m = await wait_for(ws, lambda m: m.get("id") == n and m["type"] in ("state", "error"), 10)
        if m["type"] == "error":
            check(m["code"] == "end_of_run", f"step {n}: {m}")
            break
        last = m["t"]
        n += 1
    check(n == 1501 and last == 15, f"{n} steps to t = {last}")
    await req(ws, {"type": "close_room", "id": "x", "room": rid})
    await close(ws)
    path = os.path.join(rec, f"{rid}.jsonl")
    check(os.path.exists(os.path.join(rec, "main.jsonl")) and os.path.exists(path), f"recordings {os.listdir(rec)}")
    with open(path) as f:
        scen = json.loads(f.readline())["scenario"]
    sfile = os.path.join(tmp, "room-scenario.json")
    with open(sfile, "w") as f:
        json.dump(scen, f)
    outs = []
    for args in (["--replay", path], ["--scenario", sfile]):
        out = os.path.join(tmp, "bb-" + args[0].strip("-"))
        p = subprocess.run([mmsim_path(), "run", *args, "--out", out], capture_output=True, text=True, timeout=120)
        check(p.returncode == 0, f"mmsim run {args}: {p.stderr}")
        outs.append(open(os.path.join(out, "run.csv"), "rb").read())
    check(outs[0] == outs[1], "the lock-step room's replayed run.csv differs from mmsim run's")
    lines = outs[0].count(b"\n")
    print(f"lock-step room {rid}: {n} steps of 10 ms to t = 15, recorded by --record DIR; its replay's "
          f"run.csv is byte-identical to mmsim run's ({lines} lines)")


async def token(srv):
    """with a token: creating and closing rooms and commanding any room need it; joining,
    leaving and listing do not"""
    anon = await connect(srv)
    await hello(anon)
    r = await req(anon, {"type": "create_room", "id": 1, "scenario": "paper"}, expect="error")
    check(r["code"] == "forbidden", f"create_room without the token {r}")
    await req(anon, {"type": "auth", "id": 2, "token": "sesame"})
    rid = (await req(anon, {"type": "create_room", "id": 3, "scenario": "paper", "clock": "lockstep"}))["room"]
    other = await connect(srv)
    await hello(other)
    await req(other, {"type": "join_room", "id": 4, "room": rid})
    await req(other, {"type": "list_rooms", "id": 5}, expect="rooms")
    for msg in ({"type": "step", "id": 6, "dt": 0.01}, {"type": "close_room", "id": 7, "room": rid}):
        r = await req(other, msg, expect="error")
        check(r["code"] == "forbidden", f"{msg['type']} without the token {r}")
    await req(anon, {"type": "close_room", "id": 8, "room": rid})
    await close(other)
    await close(anon)
    print("token: create_room, close_room and step need it; join_room and list_rooms do not")


async def many_rooms(srv):
    """16 realtime rooms of the paper scenario and a lock-step room being stepped, at once:
    every realtime room keeps its 30 Hz frames and real time. Nothing by this process's clock
    (it reads 17 connections, and the machine may be loaded; a server starved to a fraction
    of a core misses ticks: 12 frames per simulated s were seen at load 29 on two cores):
    - the frames a room made due for its watcher (sent, or replaced by a newer one: n +
      skipped) per simulated second (its t) are at most 33 (its 30 Hz, no more);
    - the slowest room gets at least half the frames per simulated second of the fastest
      (none starved by the others);
    - every half second of the server's own clock (the frames' wall_time) holds a frame of
      every room (a stall of 1 s leaves one empty);
    - simulated time per second of the server's clock is 0.75..1.05 (a room that drops more
      than a quarter of the time fails; 0.87 was seen at load 29).
    The 30 Hz and real time by the wall clock are figures of `make bench` (bench/rooms_bench.py)."""
    ctl = await connect(srv)
    await hello(ctl)
    rooms = ["main"] + [(await req(ctl, {"type": "create_room", "id": i, "scenario": "paper"}))["room"]
                        for i in range(15)]
    seconds, results = 3.0, []

    async def watch(rid):
        ws = await websockets.connect(f"{srv.url}?room={rid}", subprotocols=[SUBPROTOCOL], compression=None)
        await hello(ws)
        await ws.send(json.dumps({"type": "subscribe", "id": "s", "rate_hz": 30, "fields": ["macro"]}))
        n, sim, prev, w0, halves = 0, 0.0, None, None, set()
        end = asyncio.get_event_loop().time() + seconds
        while asyncio.get_event_loop().time() < end:
            m = await recv(ws, 5)
            if m["type"] != "state":
                continue
            now = m["wall_time"]       # the server's build time: this process's own delays left out
            if prev is None:
                w0, skipped0 = now, m["skipped"]
            else:
                sim += m["t"] - prev if m["t"] >= prev else m["t"]
                n += 1
            prev, w1, skipped1 = m["t"], now, m["skipped"]
            halves.add(int(2 * now))
        # frames the server made due for this client: sent, or replaced by a newer one because
        # this process read too slowly (latest wins)
        empty = [k / 2 - w0 for k in range(int(2 * w0) + 1, int(2 * w1)) if k not in halves]
        results.append((rid, (n + skipped1 - skipped0) / sim, sim / (w1 - w0), empty))
        await close(ws)

    async def stepper():
        ws = await connect(srv)
        await hello(ws)
        await lockstep_room(ws, rid=99)
        i, end = 0, asyncio.get_event_loop().time() + seconds
        while asyncio.get_event_loop().time() < end:
            i += 1
            if i % 1400 == 0:      # the run holds at its 15 s: start over
                await req(ws, {"type": "reset", "id": f"r{i}"})
            await step(ws, i)
            # paced: this one process also reads the 16 watchers; the bench steps flat out
            await asyncio.sleep(0.005)
        results.append(("lockstep", i / seconds, None, None))
        await close(ws)

    await asyncio.gather(*[watch(r) for r in rooms], stepper())
    rt = [x for x in results if x[2] is not None]
    print(f"16 realtime rooms + a lock-step room: frames per simulated s {min(x[1] for x in rt):.1f}..{max(x[1] for x in rt):.1f}, "
          f"sim/wall {min(x[2] for x in rt):.3f}..{max(x[2] for x in rt):.3f}; lock-step "
          f"{[x[1] for x in results if x[2] is None][0]:.0f} steps/s")
    for rid, hz, rtf, empty in rt:
        check(hz <= 33, f"room {rid}: {hz:.1f} frames per simulated s, more than its 30 Hz")
        check(not empty, f"room {rid}: no frame in the half second(s) from {[f'{x:.1f}' for x in empty]} s")
        check(0.75 < rtf < 1.05, f"room {rid}: {rtf:.3f} simulated s per second of the server's clock")
    check(min(x[1] for x in rt) >= 0.5 * max(x[1] for x in rt), f"a starved room: {sorted(x[1] for x in rt)}")
    for i, rid in enumerate(rooms[1:]):
        await req(ctl, {"type": "close_room", "id": 100 + i, "room": rid})
    await close(ctl)


def main():
    with Server("--token", "sesame") as srv:
        asyncio.run(token(srv))
    with Server() as srv:
        asyncio.run(many_rooms(srv))
    with tempfile.TemporaryDirectory() as tmp:
        rec = os.path.join(tmp, "rec")
        os.mkdir(rec)
        with Server("--record", rec) as srv:
            asyncio.run(lockstep_bit_for_bit(srv, tmp, rec))
        with Server("--scenario", "scenarios/paper.json") as srv:
            asyncio.run(management(srv))
            asyncio.run(lockstep_vs_run(srv, tmp))
            asyncio.run(isolation(srv))
        with Server("--room-idle", "1") as srv:
            asyncio.run(failure_and_idle(srv))


if __name__ == "__main__":
    main()
