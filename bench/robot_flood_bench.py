"""/healthz latency while a client sends create_room with robot "/dev/zero" at the rate limit
(issue 19: such robots are refused by name before any file is opened; target /healthz <= 50 ms).
Prints one JSON line. Run with Debian's /usr/bin/python3.
usage: bench/robot_flood_bench.py PORT SECONDS"""
import asyncio
import json
import pathlib
import sys
import threading
import time
import urllib.request

import websockets

LAR = json.load(open(pathlib.Path(__file__).resolve().parents[1] / "scenarios" / "lar-spatial.json"))


def poll(port, stop, lat):
    while not stop.is_set():
        t0 = time.monotonic()
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/healthz", timeout=30) as r:
            r.read()
        lat.append(time.monotonic() - t0)
        time.sleep(0.01)


async def flood(port, seconds):
    stop, lat = threading.Event(), []
    th = threading.Thread(target=poll, args=(port, stop, lat))
    async with websockets.connect(f"ws://127.0.0.1:{port}/ws", subprotocols=["mmsim.v1"], max_size=2 ** 22) as ws:
        await ws.recv()
        th.start()
        sent, refused, t_end = 0, 0, time.monotonic() + seconds
        msg = json.dumps({"type": "create_room", "id": 0, "scenario": dict(LAR, robot="/dev/zero")})
        while time.monotonic() < t_end:
            await ws.send(msg)
            sent += 1
            await asyncio.sleep(1 / 50)
            while True:
                try:
                    m = json.loads(await asyncio.wait_for(ws.recv(), 0.001))
                except asyncio.TimeoutError:
                    break
                refused += m.get("field") == "robot"
    stop.set()
    th.join()
    lat.sort()
    q = lambda f: round(1e3 * lat[min(len(lat) - 1, int(f * len(lat)))], 3)
    print(json.dumps({"robots_sent": sent, "refused_robot": refused, "healthz_requests": len(lat),
                      "healthz_ms_median": q(0.5), "healthz_ms_p99": q(0.99), "healthz_ms_max": round(1e3 * lat[-1], 3),
                      "target_ms": 50}))


if __name__ == "__main__":
    asyncio.run(flood(int(sys.argv[1]), float(sys.argv[2])))
