"""16 realtime rooms of the paper scenario (main and 15 created) plus a lock-step room being
stepped, all at once on one server (issue 12): a watcher per realtime room at 30 Hz reports
its frame rate and the room's simulated seconds per wall second; the lock-step client its
round trips per second; the server's CPU (from /proc) gives the CPU per room. Prints one JSON
line. Run with Debian's /usr/bin/python3.
usage: bench/rooms_bench.py PORT SERVER_PID SECONDS"""
import asyncio
import json
import os
import pathlib
import sys
import time

import websockets

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "clients" / "python"))
from mmsim_client import Client  # noqa: E402


def cpu_s(pid):
    with open(f"/proc/{pid}/stat") as f:
        parts = f.read().rsplit(")", 1)[1].split()
    return (int(parts[11]) + int(parts[12])) / os.sysconf("SC_CLK_TCK")


async def watch(url, seconds, out):
    async with websockets.connect(url, subprotocols=["mmsim.v1"], compression=None, max_size=2 ** 22) as ws:
        # small frames: the bench measures the server, not this one Python process decoding them
        await ws.send(json.dumps({"type": "subscribe", "rate_hz": 30, "fields": ["macro"]}))
        frames, sim, t_prev, w_first, w_last = 0, 0.0, None, None, None
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            try:
                m = json.loads(await asyncio.wait_for(ws.recv(), end - time.monotonic()))
            except asyncio.TimeoutError:
                break
            if m["type"] != "state":
                continue
            frames += 1
            now = time.monotonic()
            if t_prev is None:
                w_first = now
            else:       # simulated time run, across the restarts at the end of the 15 s run
                sim += m["t"] - t_prev if m["t"] >= t_prev else m["t"]
            t_prev, w_last = m["t"], now
        out.append({"hz": (frames - 1) / (w_last - w_first), "sim_per_wall": sim / (w_last - w_first)})


async def stepper(url, seconds, out):
    async with Client(url) as c:
        room = await c.create_room("paper", clock="lockstep")
        await c.join_room(room)
        await c.subscribe(rate_hz=1, fields=["macro"])
        n, t0 = 0, time.monotonic()
        while time.monotonic() - t0 < seconds:
            if n and n % 1400 == 0:
                await c.reset()
            await c.step(dt=0.01)
            n += 1
        out.append(n / (time.monotonic() - t0))
        await c.close_room(room)


async def main(port, pid, seconds):
    base = f"ws://127.0.0.1:{port}/ws"
    async with Client(base) as c:
        rooms = ["main"] + [await c.create_room("paper") for _ in range(15)]
        await asyncio.sleep(1.0)
        watched, steps = [], []
        c0, w0 = cpu_s(pid), time.monotonic()
        await asyncio.gather(*[watch(f"{base}?room={r}", seconds, watched) for r in rooms],
                             stepper(base, seconds, steps))
        c1, w1 = cpu_s(pid), time.monotonic()
        for r in rooms[1:]:
            await c.close_room(r)
    cpu = (c1 - c0) / (w1 - w0)
    print(json.dumps({"realtime_rooms": len(rooms), "hz_min": round(min(w["hz"] for w in watched), 1),
                      "sim_per_wall_min": round(min(w["sim_per_wall"] for w in watched), 4),
                      "sim_per_wall_max": round(max(w["sim_per_wall"] for w in watched), 4),
                      "lockstep_steps_per_s": round(steps[0]), "server_cpu_pct": round(100 * cpu, 1),
                      "cpu_pct_per_room": round(100 * cpu / (len(rooms) + 1), 2)}))


if __name__ == "__main__":
    asyncio.run(main(int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3])))
