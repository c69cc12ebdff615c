"""Lock-step round trips through the Python client (clients/python/mmsim_client): one client
creates a lock-step room on the paper scenario and steps it with dt = 10 ms for SECONDS
(a reset, not counted, every 14 s of simulated time). Prints one JSON line.
usage: /usr/bin/python3 bench/python_lockstep.py PORT SECONDS"""
import asyncio
import json
import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "clients" / "python"))
from mmsim_client import Client  # noqa: E402


async def main(port, seconds):
    async with Client(f"ws://127.0.0.1:{port}/ws") as c:
        room = await c.create_room("paper", clock="lockstep")
        await c.join_room(room)
        await c.subscribe(rate_hz=1, fields=["macro", "micro"])
        n, t0 = 0, time.monotonic()
        while time.monotonic() - t0 < seconds:
            if n and n % 1400 == 0:
                await c.reset()
            await c.step(dt=0.01)
            n += 1
        wall = time.monotonic() - t0
        await c.close_room(room)
    print(json.dumps({"round_trips": n, "per_s": round(n / wall)}))


if __name__ == "__main__":
    asyncio.run(main(int(sys.argv[1]), float(sys.argv[2])))
