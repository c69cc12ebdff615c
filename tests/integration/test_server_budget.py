"""No legal command sequence stalls the server (issue 11, item 1). The worst one found: both
stages at gains of 1e10 (inside the limits), the feasible resolver, pause, one step of 60 s,
with --record-csv (its sampler cuts the advance into 10 ms calls), then the same five messages
ten times within a second. Meanwhile a client watching another room and one watching the
same room keep their frames, /healthz keeps answering, the long step reports progress and
SIGTERM ends the server with exit 0.

Nothing is timed by this process's clock (the machine may be loaded): every figure is set
against a baseline taken in this run, for 1.5 s before the step is sent, with the same
watchers and the same /healthz poller. During the 5 s of the step:
- each watcher gets a frame in every half second of the five (a stall of 1 s or more
  leaves one empty; the largest gap seen at load 10 was 0.14 s), and at least a tenth as
  many frames per second as in the baseline (a server starved to a fraction of a core by
  other processes shares it with the step and legitimately sends fewer: 0.29 of the
  baseline was seen at load 16 on two cores; a step run in one go gives 0.04);
- the other room (realtime) gets at least 3 frames per simulated second (a tenth of its
  30 Hz) and its simulated time follows the server's own clock (the slope of the frames' t
  over their wall_time) within 10 %: a tick that stalls for seconds either catches the lag
  up in one go (few frames per simulated second) or drops it (slope < 1);
- /healthz answers every request (5 s timeout each), at least a tenth as many per second
  as in the baseline;
- the step sends step_progress events and its frames' t increases;
- SIGTERM during the step: exit 0 (Server.stop kills and reports -9 after 10 s).
The wall-clock targets (frame gap p99 < 100 ms, max < 250 ms, /healthz < 50 ms, SIGTERM
< 2 s) are figures of `make bench` (bench/budget_bench.py)."""
import asyncio
import json
import os
import time
import urllib.request

from mmsim_harness import Server, Validator, check, close, connect, hello, request, sim_per_wall

V = Validator()
GOT = {}
HUGE = {"kp": [1e10] * 3, "kd": [1e10] * 3}
FIVE = [{"type": "set_gains", "stage": "macro", **HUGE}, {"type": "set_gains", "stage": "micro", **HUGE},
        {"type": "set_resolver", "resolver": "feasible"}, {"type": "pause"}, {"type": "step", "dt": 60}]


def healthz_ok(srv):
    """1 if /healthz answered 200 with JSON within its 5 s timeout (a bound, not the claim)"""
    try:
        with urllib.request.urlopen(f"http://127.0.0.1:{srv.port}/healthz", timeout=5) as r:
            return int(r.status == 200 and "clients" in json.loads(r.read()))
    except OSError:
        return 0


async def watch(ws, until, seen):
    while time.monotonic() < until:
        try:
            m = json.loads(await asyncio.wait_for(ws.recv(), max(0.01, until - time.monotonic())))
        except asyncio.TimeoutError:
            break
        seen.append(m)
        GOT[id(m)] = time.monotonic()     # this process's receipt time: only to bin the frames


async def probes(srv, until, out):
    while time.monotonic() < until:
        out.append(await asyncio.get_event_loop().run_in_executor(None, healthz_ok, srv))
        await asyncio.sleep(0.1)


def frames(seen):
    return [(None, m) for m in seen if m["type"] == "state"]


def empty_halves(seen, start, seconds):
    """the half seconds of the window [start, start + seconds) in which no frame arrived"""
    full = {int(2 * (GOT[id(m)] - start)) for _, m in frames(seen)}
    return [k / 2 for k in range(int(2 * seconds)) if k not in full]


async def window(srv, seconds, same, other, flood=None):
    """what the two watchers and the /healthz poller see in `seconds`: (same, other, probes)"""
    seen_same, seen_other, probe = [], [], []
    start = time.monotonic()
    until = start + seconds
    await asyncio.gather(watch(same, until, seen_same), watch(other, until, seen_other),
                         probes(srv, until, probe), *([flood] if flood else []))
    return seen_same, seen_other, probe, start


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
    base_s, load_s = 1.5, 5.0
    b_same, b_other, b_probe, _ = await window(srv, base_s, same, other)
    await ctl.send(json.dumps(dict(FIVE[4], id=20)))
    t_sent = time.monotonic()

    async def flood():
        await asyncio.sleep(1.5)
        for _ in range(10):                       # 50 messages in ~1 s: under the rate limit
            for m in FIVE:
                await ctl.send(json.dumps(m))
            await asyncio.sleep(0.1)

    seen_same, seen_other, probe, t_load = await window(srv, load_s, same, other, flood())
    progress = [m for m in seen_same if m["type"] == "event" and m["event"] == "step_progress"]
    ts = [m["t"] for _, m in frames(seen_same)]
    fo = frames(seen_other)
    other_rate = (len(fo) - 1) / (fo[-1][1]["t"] - fo[0][1]["t"])
    other_rt = sim_per_wall(fo)
    per_s = lambda xs, secs: len(xs) / secs
    print(f"during a 60 s step at gains 1e10 (load average {os.getloadavg()[0]:.1f}), per second of this "
          f"process before -> during: same room {per_s(frames(b_same), base_s):.1f} -> "
          f"{per_s(frames(seen_same), load_s):.1f} frames, t {ts[0]:.4f} -> {ts[-1]:.4f}; other room "
          f"{per_s(frames(b_other), base_s):.1f} -> {per_s(fo, load_s):.1f} frames ({other_rate:.1f} per "
          f"simulated s, {other_rt:.3f} simulated s per server s); /healthz {per_s(b_probe, base_s):.1f} -> "
          f"{per_s(probe, load_s):.1f} answers ({probe.count(0) + b_probe.count(0)} unanswered); "
          f"{len(progress)} step_progress events")
    for m in seen_same[:50] + seen_other[:50]:
        V.validate(m)
    for name, b, d in (("same room", b_same, seen_same), ("other room", b_other, seen_other)):
        base, during = per_s(frames(b), base_s), per_s(frames(d), load_s)
        check(base > 0 and during >= 0.1 * base,
              f"{name}: {during:.1f} frames per s during the step, {base:.1f} before it")
        gaps = empty_halves(d, t_load, load_s)
        check(not gaps, f"{name}: no frame in the half second(s) from {gaps} s of the step's {load_s:.0f}")
    check(other_rate >= 3, f"other room: {other_rate:.1f} frames per simulated s")
    check(abs(other_rt - 1) <= 0.1, f"other room: {other_rt:.3f} simulated s per second of the server's clock")
    check(all(b_probe) and all(probe), f"/healthz unanswered {b_probe.count(0)} times before, "
          f"{probe.count(0)} during the step")
    check(per_s(probe, load_s) >= 0.1 * per_s(b_probe, base_s),
          f"/healthz answered {len(probe)} times in {load_s} s during the step, {len(b_probe)} in {base_s} s before")
    check(progress and ts[-1] > ts[0], "the long step shows no progress")
    check(time.monotonic() - t_sent < 60, "test ran too long")
    # SIGTERM while the step goes on: exit 0 (stop() gives it 10 s, then kills: -9)
    rc = await asyncio.get_event_loop().run_in_executor(None, srv.stop)
    print(f"SIGTERM during the step: exit {rc}")
    check(rc == 0, f"SIGTERM during the step: exit {rc}")


def main():
    with Server("--record-csv", os.devnull) as srv:
        asyncio.run(freeze(srv))


if __name__ == "__main__":
    main()
