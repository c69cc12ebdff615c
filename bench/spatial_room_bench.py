"""A realtime spatial room (issue 14): `mmsim serve --scenario scenarios/lar-spatial.json` serves
the LAR in main; one watcher at 30 Hz (all fields: 16 cables, two bodies) reports its frame rate,
the room's simulated seconds per wall second and frame size; /proc gives the server's CPU.
Prints one JSON line. Run with Debian's /usr/bin/python3.
usage: bench/spatial_room_bench.py PORT SERVER_PID SECONDS"""
import asyncio
import json
import os
import sys
import time

import websockets


def cpu_s(pid):
    with open(f"/proc/{pid}/stat") as f:
        parts = f.read().rsplit(")", 1)[1].split()
    return (int(parts[11]) + int(parts[12])) / os.sysconf("SC_CLK_TCK")


async def main(port, pid, seconds):
    url = f"ws://127.0.0.1:{port}/ws"
    async with websockets.connect(url, subprotocols=["mmsim.v1"], compression=None, max_size=2 ** 22) as ws:
        h = json.loads(await ws.recv())
        if h.get("robot", {}).get("dim") != 3:
            sys.exit("spatial_room_bench: main is not a spatial room")
        frames, sim, size, t_prev, w_first, w_last = 0, 0.0, 0, None, None, None
        c0 = cpu_s(pid)
        w0 = time.monotonic()
        end = w0 + seconds
        while time.monotonic() < end:
            try:
                raw = await asyncio.wait_for(ws.recv(), end - time.monotonic())
            except asyncio.TimeoutError:
                break
            m = json.loads(raw)
            if m["type"] != "state":
                continue
            frames += 1
            size += len(raw)
            now = time.monotonic()
            if t_prev is None:
                w_first = now
            else:       # simulated time run, across the restarts at the end of the 15 s run
                sim += m["t"] - t_prev if m["t"] >= t_prev else m["t"]
            t_prev, w_last = m["t"], now
        cpu = (cpu_s(pid) - c0) / (time.monotonic() - w0)
    print(json.dumps({"hz": round((frames - 1) / (w_last - w_first), 2),
                      "sim_per_wall": round(sim / (w_last - w_first), 4),
                      "frame_bytes": round(size / frames), "server_cpu_pct": round(100 * cpu, 1)}))


if __name__ == "__main__":
    asyncio.run(main(int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3])))
