"""Access control of mmsim serve: with --token, a client without it may watch (hello, frames,
subscribe, get_state, ping) but every command that changes the simulation is refused with
forbidden and changes nothing; the token in the query string or in an auth message unlocks
them; a wrong token is refused (403 in the handshake, forbidden for auth). MMSIM_TOKEN works
like --token. A non-loopback --bind without a token exits 2 with a message. --allow-origin
refuses other origins in the handshake; --max-clients refuses one client more (and takes one
again when a place is free); the per-client rate limit answers the excess with rate_limited.
Nothing is timed by this process's clock: a watcher without the token gets 12 frames with t
increasing (within a 10 s bound), a refused handshake is answered (an HTTP status or a close,
not the 20 s open timeout)."""
import asyncio
import json
import os
import subprocess
import time

import websockets

from mmsim_harness import (STILL, Server, Validator, check, close, connect, hello, mmsim_path,
                           recv, request, wait_for)

V = Validator()
TOKEN = "s3cret-tok~en"
CHANGING = [
    {"type": "set_gains", "stage": "micro", "kp": [2e5] * 3, "kd": [1e4] * 3},
    {"type": "disturbance", "target": "micro", "kind": "step", "F": [5, 0, 0]},
    {"type": "clear_disturbances"},
    {"type": "pause"},
    {"type": "resume"},
    {"type": "reset"},
    {"type": "step", "n": 1},
    {"type": "set_time_scale", "time_scale": 2},
    {"type": "set_trajectory", "waypoints": [{"t": 0, "macro": {"x": 0.1, "y": 0, "phi_deg": 0}}]},
    {"type": "set_resolver", "resolver": "feasible"},
]
OPEN = [{"type": "subscribe", "rate_hz": 30}, {"type": "get_state"}, {"type": "ping"}]


async def refused(url, **kw):
    """the handshake fails (an HTTP status, or the connection closed), never hangs: the
    refusal comes as the server's answer, not as the 20 s open timeout (a bound, not a claim)"""
    try:
        ws = await websockets.connect(url, subprotocols=["mmsim.v1"], open_timeout=20, **kw)
    except asyncio.TimeoutError:
        check(False, f"{url} {kw}: no answer to the handshake within 20 s")
    except (websockets.InvalidHandshake, OSError) as e:
        return str(e)
    await close(ws)
    check(False, f"{url} {kw} was accepted")


async def token(srv, via_env):
    watcher = await connect(srv)
    await hello(watcher)
    seen = []
    for i, msg in enumerate(CHANGING):
        r = await request(watcher, dict(msg, id=i), seen=seen)
        V.validate(r)
        check(r["type"] == "error" and r["code"] == "forbidden", f"{msg['type']} without the token: {r}")
        check(msg["type"] in r["message"], f"forbidden message does not name the command: {r}")
    for i, msg in enumerate(OPEN):
        r = await request(watcher, dict(msg, id=100 + i), seen=seen)
        check(r["type"] in ("ack", "state"), f"{msg['type']} without the token: {r}")
    check(not [m for m in seen if m["type"] == "event"], "a refused command caused an event")
    st = await request(watcher, {"type": "get_state", "id": "st"})
    check(not st["paused"] and st["time_scale"] == 1, f"state changed by refused commands: {st}")
    # 12 frames, t increasing (a bounded wait, 10 s, not a rate)
    fr = []
    while len(fr) < 12:
        fr.append(await wait_for(watcher, lambda m: m["type"] == "state", timeout=10))
    check(all(a["t"] < b["t"] for a, b in zip(fr, fr[1:])), f"a watcher's frames: t {[m['t'] for m in fr]}")
    # a wrong token: auth refused, the watcher stays a watcher
    r = await request(watcher, {"type": "auth", "id": "bad", "token": TOKEN + "x"})
    check(r["type"] == "error" and r["code"] == "forbidden" and r.get("field") == "token", f"wrong auth: {r}")
    r = await request(watcher, {"type": "pause", "id": "p"})
    check(r["code"] == "forbidden", "a wrong auth unlocked the commands")
    await refused(srv.url + "?token=wrong")
    await refused(srv.url + "?token=" + TOKEN[:-1])

    # the token in the query string, then in an auth message: every command is accepted
    url_client = await websockets.connect(srv.url + "?token=" + TOKEN, subprotocols=["mmsim.v1"],
                                          open_timeout=5, compression=None)
    await hello(url_client)
    auth_client = await connect(srv)
    await hello(auth_client)
    r = await request(auth_client, {"type": "auth", "id": "a", "token": TOKEN})
    V.validate(r)
    check(r["type"] == "ack" and r["command"] == "auth", f"auth: {r}")
    for who, ws in (("query string", url_client), ("auth message", auth_client)):
        for i, msg in enumerate(CHANGING):
            m = dict(msg, id=i)
            if msg["type"] == "step":
                await request(ws, {"type": "pause", "id": "pp"})
            r = await request(ws, m)
            check(r["type"] == "ack", f"{msg['type']} with the token ({who}): {r}")
            if msg["type"] == "step":
                await request(ws, {"type": "resume", "id": "rr"})
        await request(ws, {"type": "reset", "id": "r"})
    print(f"token ({'MMSIM_TOKEN' if via_env else '--token'}): {len(CHANGING)} commands forbidden "
          f"without it, accepted with it (query string and auth message)")
    for ws in (watcher, url_client, auth_client):
        await close(ws)


def bind_refused():
    for args, env in ((["--bind", "0.0.0.0"], {}), (["--bind", "::"], {}),
                      (["--bind", "0.0.0.0", "--token", ""], {})):
        e = dict(os.environ)
        e.pop("MMSIM_TOKEN", None)
        p = subprocess.run([mmsim_path(), "serve", "--port", "0"] + args, capture_output=True,
                           text=True, timeout=10, env=e)
        check(p.returncode == 2, f"serve {args}: exit {p.returncode}, {p.stderr}")
        check("--bind" in p.stderr and "--token" in p.stderr and "--insecure" in p.stderr,
              f"serve {args}: message {p.stderr!r}")
    print("non-loopback bind without a token: exit 2 with a message")


async def origin_and_limits():
    with Server("--allow-origin", "http://good.example, https://lab.example:8443",
                "--max-clients", "3", "--rate-limit", "20", scenario=STILL) as srv:
        await refused(srv.url, origin="http://evil.example")
        await refused(srv.url, origin="null")
        ok = []
        for origin in ("http://good.example", "https://lab.example:8443", None):
            kw = {"origin": origin} if origin else {}
            ws = await connect(srv, **kw)
            await hello(ws)
            ok.append(ws)
        # three clients: the fourth is refused cleanly and quickly, others unaffected
        why = await refused(srv.url)
        print(f"max clients 3: the 4th refused ({why[:60]})")
        r = await request(ok[0], {"type": "ping", "id": 1})
        check(r["type"] == "ack", "a client broken by the refusal")
        await close(ok[2])
        await asyncio.sleep(0.3)
        ws = await connect(srv)
        await hello(ws)
        ok[2] = ws
        # rate limit 20/s, bursts of 20: 60 pings at once get about 20 acks
        c = ok[0]
        for i in range(60):
            await c.send(json.dumps({"type": "ping", "id": 1000 + i}))
        acks = limited = 0
        t0 = time.monotonic()
        while acks + limited < 60 and time.monotonic() - t0 < 5:
            m = await recv(c)
            if m.get("id", 0) >= 1000:
                if m["type"] == "ack":
                    acks += 1
                else:
                    V.validate(m)
                    check(m["code"] == "rate_limited", f"{m}")
                    limited += 1
        print(f"rate limit 20/s: {acks} acks, {limited} rate_limited of 60 sent at once")
        check(acks + limited == 60 and 19 <= acks <= 25, f"{acks} acks, {limited} limited")
        await asyncio.sleep(1.0)
        r = await request(c, {"type": "ping", "id": "after"})
        check(r["type"] == "ack", "the bucket does not refill")
        r = await request(ok[1], {"type": "ping", "id": "other"})
        check(r["type"] == "ack", "another client was limited")
        for ws in ok:
            await close(ws)


def main():
    bind_refused()
    with Server("--token", TOKEN, scenario=STILL) as srv:
        asyncio.run(token(srv, False))
        check(srv.alive(), "server died")
    os.environ["MMSIM_TOKEN"] = TOKEN
    try:
        with Server(scenario=STILL) as srv:
            asyncio.run(token(srv, True))
    finally:
        del os.environ["MMSIM_TOKEN"]
    asyncio.run(origin_and_limits())
    print("ok")


if __name__ == "__main__":
    main()
