"""Lock-step clients that pipeline (issue 19, part 3): a client that reads keeps its connection
with 64 steps in flight on a LAR lock-step room (each reply an ack and a ~3 kB state) and gets
all 64 replies in order; a burst beyond the room's 64-command queue gets rate_limited for the
excess, and every step is answered once. A client judged slow is one whose queue stays above
the soft limit (it is not reading), not one that asked for many replies at once. A room whose
creator disconnected and that has no clients closes after --room-grace (event room_closing,
reason abandoned), long before --room-idle."""
import asyncio
import json
import time
import urllib.request

from mmsim_harness import ROOT, Server, Validator, check, connect, hello, recv, wait_for

V = Validator()
# the LAR for long enough, its robot by name from the server's robot folder
LONG_LAR = dict(json.load(open(ROOT / "scenarios" / "lar-spatial.json")), duration=50000, end="hold")


async def lar_room(ws, rid):
    await ws.send(json.dumps({"type": "create_room", "id": rid, "scenario": LONG_LAR, "clock": "lockstep"}))
    r = await wait_for(ws, lambda m: m.get("id") == rid)
    check(r["type"] == "ack", f"create_room {r}")
    return r["room"]


async def join(ws, room):
    await ws.send(json.dumps({"type": "join_room", "id": "j", "room": room}))
    await wait_for(ws, lambda m: m["type"] == "hello")


async def replies(ws, n_ids, timeout=120):
    """every ack, state and error carrying an id until each of n_ids ids had its last reply"""
    got, done, deadline = [], set(), time.monotonic() + timeout
    while len(done) < n_ids:
        m = await recv(ws, deadline - time.monotonic())
        if "id" not in m or m["type"] == "event":
            continue
        got.append(m)
        if m["type"] in ("state", "error"):
            done.add(m["id"])
    return got


async def pipelined(srv):
    ws = await connect(srv)
    await hello(ws)
    room = await lar_room(ws, "c")
    await join(ws, room)
    # 64 steps in flight, sent before any reply is read
    for i in range(64):
        await ws.send(json.dumps({"type": "step", "id": i, "dt": 0.01}))
    got = await replies(ws, 64)
    kinds = [(m["type"], m["id"]) for m in got]
    want = [x for i in range(64) for x in (("ack", i), ("state", i))]
    check(kinds == want, f"64 in flight: {len(got)} replies, first wrong at "
                         f"{next((k for k, (a, b) in enumerate(zip(kinds, want)) if a != b), len(kinds))}: {kinds[:6]}")
    for m in got[:4]:
        V.validate(m)
    size = max(len(json.dumps(m)) for m in got)
    # a burst beyond the queue: steps of 60 s of the LAR (tens of ms each) arrive faster than
    # they run, so the queue fills; the excess is refused and nothing is answered twice
    n = 200
    for i in range(100, 100 + n):
        await ws.send(json.dumps({"type": "step", "id": i, "dt": 60}))
    got = await replies(ws, n, timeout=600)
    acks = [m["id"] for m in got if m["type"] == "ack"]
    limited = [m["id"] for m in got if m["type"] == "error" and m["code"] == "rate_limited"]
    other = [m for m in got if m["type"] == "error" and m["code"] != "rate_limited"]
    check(not other, f"burst: other errors {other[:2]}")
    check(len(acks) + len(limited) == n and sorted(acks + limited) == list(range(100, 100 + n)),
          f"burst: {len(acks)} acks + {len(limited)} rate_limited != {n}")
    check(len(acks) >= 64 and limited, f"burst: {len(acks)} acks, {len(limited)} rate_limited")
    check(ws.open, "the reading client was closed")
    print(f"64 in flight: 128 replies (largest {size} bytes); burst of {n}: {len(acks)} run, {len(limited)} rate_limited")
    await ws.close()


def rooms(srv):
    with urllib.request.urlopen(f"http://127.0.0.1:{srv.port}/rooms", timeout=5) as r:
        return [x["id"] for x in json.loads(r.read())["rooms"]]


async def abandoned(srv):
    watcher = await connect(srv)
    await hello(watcher)
    creator = await connect(srv)
    await hello(creator)
    room = await lar_room(creator, "c")
    kept = await lar_room(watcher, "k")          # its creator stays: it stays
    await creator.close()
    t0 = time.monotonic()
    ev = await wait_for(watcher, lambda m: m["type"] == "event" and m["event"] == "room_closing", timeout=30)
    V.validate(ev)
    check(ev["room"] == room and ev["reason"] == "abandoned", f"room_closing {ev}")
    check(rooms(srv) == ["main", kept], f"rooms {rooms(srv)}")
    print(f"a room whose creator left: closed after {time.monotonic() - t0:.2f} s (--room-grace 1, --room-idle 600)")
    await watcher.close()


def main():
    with Server() as srv:
        asyncio.run(pipelined(srv))
        check(srv.alive(), "server died")
        check("too slow" not in srv.stderr(), f"a reading client judged too slow:\n{srv.stderr()[-1000:]}")
    with Server("--room-grace", "1", "--room-idle", "600") as srv:
        asyncio.run(abandoned(srv))
    print("ok")


if __name__ == "__main__":
    main()
