"""The wall-clock figures of the worst legal command sequence (issue 11, item 1; the test
tests/integration/test_server_budget.py asserts its counts): both stages at gains of 1e10, the
feasible resolver, pause, one step of 60 s, with --record-csv, then the same five messages ten
times within a second. For 5 s meanwhile: the frame gaps of a watcher of the same room and of
another room (p99 and max, by this process's clock; targets p99 < 100 ms, max < 250 ms), the
/healthz round trip (max; target < 50 ms), then SIGTERM during the step (time to exit; target
< 2 s). Prints one line. Starts its own server. Run with Debian's /usr/bin/python3.
usage: bench/budget_bench.py PATH/TO/mmsim"""
import asyncio
import json
import os
import signal
import subprocess
import sys
import time
import urllib.request

import websockets

HUGE = {"kp": [1e10] * 3, "kd": [1e10] * 3}
FIVE = [{"type": "set_gains", "stage": "macro", **HUGE}, {"type": "set_gains", "stage": "micro", **HUGE},
        {"type": "set_resolver", "resolver": "feasible"}, {"type": "pause"}, {"type": "step", "dt": 60}]


def healthz_ms(port):
    t0 = time.monotonic()
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/healthz", timeout=5) as r:
        r.read()
    return 1000 * (time.monotonic() - t0)


async def connect(port, room=None):
    ws = await websockets.connect(f"ws://127.0.0.1:{port}/ws" + (f"?room={room}" if room else ""),
                                  subprotocols=["mmsim.v1"], max_size=2 ** 22, compression=None)
    await ws.recv()                                   # hello
    return ws


async def until_id(ws, want):
    while True:
        m = json.loads(await asyncio.wait_for(ws.recv(), 10))
        if m.get("id") == want:
            return m


async def watch(ws, until, gaps):
    last = None
    while time.monotonic() < until:
        try:
            m = json.loads(await asyncio.wait_for(ws.recv(), max(0.01, until - time.monotonic())))
        except asyncio.TimeoutError:
            break
        if m["type"] == "state":
            now = time.monotonic()
            if last is not None:
                gaps.append(1000 * (now - last))
            last = now


async def run(port):
    ctl, same = await connect(port), await connect(port)
    await ctl.send(json.dumps({"type": "create_room", "id": "c", "scenario": "paper"}))
    other = await connect(port, (await until_id(ctl, "c"))["room"])
    for i, m in enumerate(FIVE[:4]):
        await ctl.send(json.dumps(dict(m, id=i)))
        await until_id(ctl, i)
    await ctl.send(json.dumps(dict(FIVE[4], id="step")))
    gaps_same, gaps_other, probe = [], [], []
    until = time.monotonic() + 5.0

    async def probes():
        while time.monotonic() < until:
            probe.append(await asyncio.get_event_loop().run_in_executor(None, healthz_ms, port))
            await asyncio.sleep(0.1)

    async def flood():
        await asyncio.sleep(1.5)
        for _ in range(10):
            for m in FIVE:
                await ctl.send(json.dumps(m))
            await asyncio.sleep(0.1)

    await asyncio.gather(watch(same, until, gaps_same), watch(other, until, gaps_other), probes(), flood())
    return gaps_same, gaps_other, probe


def p99(xs):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(0.99 * len(xs)))] if xs else float("nan")


def main():
    mmsim = sys.argv[1]
    proc = subprocess.Popen([mmsim, "serve", "--bind", "127.0.0.1", "--port", "0", "--record-csv", os.devnull],
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    port = None
    for _ in range(20):
        line = proc.stdout.readline()
        if line.startswith("mmsim: serving http://127.0.0.1:"):
            port = int(line.split(":")[3].split("/")[0])
            break
    if port is None:
        proc.kill()
        sys.exit("budget_bench: the server did not start")
    try:
        gs, go, probe = asyncio.run(run(port))
    except Exception as e:
        proc.kill()
        sys.exit(f"budget_bench: {e}")
    t0 = time.monotonic()
    proc.send_signal(signal.SIGTERM)
    try:
        rc = proc.wait(10)
    except subprocess.TimeoutExpired:
        proc.kill()
        rc = proc.wait()
    took = time.monotonic() - t0
    print(f"load average {os.getloadavg()[0]:.1f}: same room {len(gs)} frames, gap p99 {p99(gs):.0f} ms, "
          f"max {max(gs, default=float('nan')):.0f} ms; other room {len(go)} frames, gap p99 {p99(go):.0f} ms, "
          f"max {max(go, default=float('nan')):.0f} ms; /healthz max {max(probe):.1f} ms over {len(probe)}; "
          f"SIGTERM during the step: exit {rc} after {took:.2f} s")
    sys.exit(0 if rc == 0 else 1)


if __name__ == "__main__":
    main()
