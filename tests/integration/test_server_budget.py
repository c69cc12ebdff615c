"""No legal command sequence stalls the server (issue 11, item 1). The worst one found: both
stages at gains of 1e10 (inside the limits), the feasible resolver, pause, one step of 60 s,
with --record-csv (its sampler cuts the advance into 10 ms calls), then the same five messages
ten times within a second. Meanwhile a client watching another room and one watching the
same room keep their frames (gap p99 < 100 ms, max < 250 ms), /healthz answers in < 50 ms,
the long step reports progress and SIGTERM ends the server with exit 0 within 2 s."""
import asyncio
import json
import os
import time
import urllib.request

from mmsim_harness import Server, Validator, check, close, connect, hello, request

V = Validator()
HUGE = {"kp": [1e10] * 3, "kd": [1e10] * 3}
FIVE = [{"type": "set_gains", "stage": "macro", **HUGE}, {"type": "set_gains", "stage": "micro", **HUGE},
        {"type": "set_resolver", "resolver": "feasible"}, {"type": "pause"}, {"type": "step", "dt": 60}]


def healthz_ms(srv):
    t0 = time.monotonic()
    with urllib.request.urlopen(f"http://127.0.0.1:{srv.port}/healthz", timeout=5) as r:
        json.loads(r.read())
    return 1000 * (time.monotonic() - t0)


async def watch(ws, until, gaps, seen):
    last = None
    while time.monotonic() < until:
        try:
            m = json.loads(await asyncio.wait_for(ws.recv(), max(0.01, until - time.monotonic())))
        except asyncio.TimeoutError:
            break
        seen.append(m)
        if m["type"] == "state":
            now = time.monotonic()
            if last is not None:
                gaps.append(now - last)
            last = now


def p99(xs):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(0.99 * len(xs)))]


async def freeze(srv):
    ctl, same, other = await connect(srv), await connect(srv), await connect(srv)
    for ws in (ctl, same, other):
        await hello(ws)
    r = await request(other, {"type": "create_room", "id": 1, "scenario": "paper"})
    check(r["type"] == "ack", f"create_room {r}")
    r = await request(other, {"type": "join_room", "id": 2, "room": r["room"]})
    check(r["type"] == "ack", f"join_room {r}")
    await hello(other)
    for i, m in enumerate(FIVE[:4]):
        r = await request(ctl, dict(m, id=10 + i))
        check(r["type"] == "ack", f"{m['type']}: {r}")
    await ctl.send(json.dumps(dict(FIVE[4], id=20)))
    t_sent = time.monotonic()
    gaps_same, gaps_other, seen_same, seen_other, probe = [], [], [], [], []

    async def probes(until):
        while time.monotonic() < until:
            probe.append(await asyncio.get_event_loop().run_in_executor(None, healthz_ms, srv))
            await asyncio.sleep(0.1)

    async def flood():
        await asyncio.sleep(1.5)
        for _ in range(10):                       # 50 messages in ~1 s: under the rate limit
            for m in FIVE:
                await ctl.send(json.dumps(m))
            await asyncio.sleep(0.1)

    until = time.monotonic() + 5.0
    await asyncio.gather(watch(same, until, gaps_same, seen_same), watch(other, until, gaps_other, seen_other),
                         probes(until), flood())
    progress = [m for m in seen_same if m["type"] == "event" and m["event"] == "step_progress"]
    ts = [m["t"] for m in seen_same if m["type"] == "state"]
    print(f"during a 60 s step at gains 1e10 (load average {os.getloadavg()[0]:.1f}): same room "
          f"{len(gaps_same)} frames ({len(gaps_same) / 5.0:.1f}/s), gap p99 "
          f"{1000 * p99(gaps_same):.0f} ms, max {1000 * max(gaps_same):.0f} ms, t {ts[0]:.4f} -> {ts[-1]:.4f}; "
          f"other room {len(gaps_other) / 5.0:.1f}/s, gap p99 {1000 * p99(gaps_other):.0f} ms, max {1000 * max(gaps_other):.0f} ms; "
          f"/healthz max {max(probe):.1f} ms over {len(probe)}; {len(progress)} step_progress events")
    for m in seen_same[:50] + seen_other[:50]:
        V.validate(m)
    for name, g in (("same room", gaps_same), ("other room", gaps_other)):
        check(len(g) > 100, f"{name}: only {len(g)} frames in 5 s")
        check(p99(g) < 0.100, f"{name}: frame gap p99 {1000 * p99(g):.0f} ms")
        check(max(g) < 0.250, f"{name}: frame gap max {1000 * max(g):.0f} ms")
    check(max(probe) < 50, f"/healthz took {max(probe):.1f} ms")
    check(progress and ts[-1] > ts[0], "the long step shows no progress")
    check(time.monotonic() - t_sent < 60, "test ran too long")
    # SIGTERM while the step goes on: exit 0 within 2 s
    t0 = time.monotonic()
    rc = await asyncio.get_event_loop().run_in_executor(None, srv.stop)
    took = time.monotonic() - t0
    print(f"SIGTERM during the step: exit {rc} after {took:.2f} s")
    check(rc == 0 and took < 2.0, f"SIGTERM: exit {rc} after {took:.2f} s")


def main():
    with Server("--record-csv", os.devnull) as srv:
        asyncio.run(freeze(srv))


if __name__ == "__main__":
    main()
