"""mmsim serve streams: hello first, then state frames at each client's subscribed rate,
every message valid against protocol/schema, simulation time advancing with the server's
clock, field subsets honoured, the viewer served over HTTP and nothing outside it, and
websocket upgrades without the mmsim.v1 subprotocol or off /ws refused.

No claim here is timed by this process's clock (the machine may be loaded). The rates are
frames per simulated second (the frames' t, at time scale 1): a (30 Hz) gets 15..33, b
(60 Hz) 30..66, and b 1.3 to 2.2 times as many frames as a over the same 3.2 s (a server
that ignored the subscribed rate gives 1.0; one that sent on every tick more than the rate,
more than 1.1 x). Real time: the slope of t over the frames' wall_time (the server's own
stamps) is 1 +- 2 %, and the reported rtf 1 +- 5 %; a stalled server drops its lag and fails
it. The wall-clock frame rate is a figure of `make bench` (bench/run-bench.sh)."""
import asyncio
import json
import sys
import urllib.error
import urllib.request

import websockets

from mmsim_harness import ROOT, Server, Validator, check, connect, hello, request, sim_per_wall, sim_rate, states

V = Validator()


async def stream(srv):
    a = await connect(srv)
    b = await connect(srv)
    ha, hb = await hello(a), await hello(b)
    V.validate(ha)
    V.validate(hb)
    check(ha["protocol"] == "mmsim.v1", "hello.protocol")
    check(ha["client_id"] != hb["client_id"], "client ids are not distinct")
    check(ha["rates"]["default_hz"] == 30, f"default rate {ha['rates']}")
    check(ha["scenario"]["name"] == "paper", f"scenario {ha['scenario']['name']}")
    check(ha["gains"]["macro"]["kp"] == [1e6] * 3 and ha["gains"]["micro"]["kd"] == [1e7] * 3,
          f"hello gains {ha['gains']}")
    check(ha["params"]["theta_A_deg"] == [-135, -45, 45, 135], f"params {ha['params']}")

    ack = await request(b, {"type": "subscribe", "id": "sub-b", "rate_hz": 60,
                            "fields": ["micro", "error"]})
    check(ack["type"] == "ack" and ack["command"] == "subscribe", f"subscribe reply {ack}")
    seen_a, seen_b = [], []
    fa, fb = await asyncio.gather(states(a, 3.2, seen_a), states(b, 3.2, seen_b))
    for m in seen_a + seen_b:
        V.validate(m)
    # a at the default 30 Hz, b at 60 Hz: frames per simulated second, and b against a
    ra, rb = sim_rate(fa), sim_rate(fb)
    print(f"client a: {len(fa)} frames, {ra:.2f} per simulated s; client b: {len(fb)} frames, "
          f"{rb:.2f} per simulated s; b/a {len(fb) / len(fa):.2f}")
    check(15 <= ra <= 33, f"client a gets {ra:.2f} frames per simulated s, not 30 (at least half)")
    check(30 <= rb <= 66, f"client b gets {rb:.2f} frames per simulated s, not 60 (at least half)")
    check(1.3 <= len(fb) / len(fa) <= 2.2, f"b (60 Hz) got {len(fb)} frames, a (30 Hz) {len(fa)}")
    check(len(fa) >= 40, f"client a got {len(fa)} frames in 3.2 s")
    # simulation time follows the server's clock
    m1 = fa[-1][1]
    ratio = sim_per_wall(fa)
    print(f"sim s per server wall s: {ratio:.4f} (rtf reported {m1['rtf']})")
    check(abs(ratio - 1.0) <= 0.02, f"simulation advances {ratio:.4f} s per second of the server's clock")
    check(abs(m1["rtf"] - 1.0) <= 0.05, f"reported rtf {m1['rtf']}")
    # frames move forward, nothing skipped for a client that keeps up
    ts = [m["t"] for _, m in fa]
    seqs = [m["seq"] for _, m in fa]
    check(all(x < y for x, y in zip(ts, ts[1:])), "t does not increase frame to frame")
    check(all(x < y for x, y in zip(seqs, seqs[1:])), "seq does not increase")
    check(fa[-1][1]["skipped"] == 0, f"a fast client skipped {fa[-1][1]['skipped']} frames")
    # the trajectory moves the platform in the paper run
    check(fa[-1][1]["macro"]["x"] > fa[0][1]["macro"]["x"], "macro platform does not move")
    check(len(fa[-1][1]["cables"]["tension"]) == 8, "8 tensions")
    # b's subset
    for _, m in fb:
        check("micro" in m and "error" in m, "b lacks a subscribed group")
        check(not any(k in m for k in ("macro", "cables", "desired", "solver", "disturbance")),
              f"b got groups it did not subscribe to: {sorted(m)}")
    # get_state gives everything, with the id
    st = await request(b, {"type": "get_state", "id": 77})
    V.validate(st)
    check(st["type"] == "state" and st["id"] == 77 and "cables" in st, f"get_state reply {st}")
    pong = await request(b, {"type": "ping", "id": "p"})
    check(pong["type"] == "ack" and pong["command"] == "ping" and "wall_time" in pong, f"ping {pong}")
    await a.close()
    await b.close()


async def refused(srv):
    # no subprotocol
    try:
        ws = await websockets.connect(srv.url, open_timeout=5)
        try:
            m = await asyncio.wait_for(ws.recv(), 2)
            check(False, f"a client without mmsim.v1 got {m[:80]}")
        except (websockets.ConnectionClosed, asyncio.TimeoutError):
            check(ws.subprotocol == "mmsim.v1", "connection without subprotocol stayed open")
    except (websockets.InvalidHandshake, OSError):
        pass
    # another subprotocol
    try:
        await websockets.connect(srv.url, subprotocols=["chat"], open_timeout=5)
        check(False, "subprotocol chat accepted")
    except (websockets.InvalidHandshake, OSError):
        pass
    # another path
    try:
        await websockets.connect(srv.url.replace("/ws", "/other"), subprotocols=["mmsim.v1"],
                                 open_timeout=5)
        check(False, "websocket at /other accepted")
    except (websockets.InvalidHandshake, OSError):
        pass


def http(srv):
    base = f"http://127.0.0.1:{srv.port}"
    index = (ROOT / "web" / "index.html").read_bytes()
    with urllib.request.urlopen(base + "/", timeout=5) as r:
        check(r.status == 200 and r.read() == index, "GET / is not web/index.html")
    secret = (ROOT / "Makefile").read_bytes()
    for path in ["/../Makefile", "/%2e%2e/Makefile", "/..%2fMakefile", "/js/../../Makefile"]:
        try:
            with urllib.request.urlopen(base + path, timeout=5) as r:
                check(r.read() != secret, f"GET {path} served a file outside web/")
        except urllib.error.HTTPError as e:
            check(e.code in (400, 403, 404), f"GET {path}: {e.code}")


def main():
    with Server() as srv:
        asyncio.run(stream(srv))
        asyncio.run(refused(srv))
        http(srv)
        check(srv.alive(), "server died")
    print("ok")


if __name__ == "__main__":
    main()
