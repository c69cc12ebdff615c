"""A live monitor of a realtime room: joins a room (or main), subscribes, and prints the micro
platform's error and the cable tension range once per second of simulated time as the frames
arrive (asyncio).

    python3 live_monitor.py --url ws://127.0.0.1:8080/ws --frames 300
"""
from __future__ import annotations

import argparse
import asyncio
import math
import sys
from typing import Optional, Sequence

from mmsim_client import Client, Recorder


async def monitor(url: str, room: Optional[str], frames: int, rate: float) -> int:
    rec = Recorder()
    async with Client(url) as c:
        if room:
            await c.join_room(room)
        await c.subscribe(rate_hz=rate, fields=["error", "cables"])
        print(f"monitoring room {c.room} (scenario {c.hello['scenario']['name'] if c.hello else '?'})")
        last = -math.inf
        async for st in c.frames(limit=frames, timeout=10):
            rec.add(st)
            if st["t"] - last >= 1.0 or len(rec) == frames:
                last = st["t"]
                e = st.get("error", {}).get("micro", {})
                ten = st.get("cables", {}).get("tension", [])
                print(f"t {st['t']:8.3f} s  micro e_x {e.get('x', math.nan) * 1e6:9.3f} um  "
                      f"e_y {e.get('y', math.nan) * 1e6:9.3f} um  tension {min(ten):8.1f}..{max(ten):8.1f} N")
    if len(rec) < 2:
        print("no frames received", file=sys.stderr)
        return 1
    t = rec["t"]
    print(f"{len(rec)} frames, t = {t[0]:.3f} .. {t[-1]:.3f} s")
    return 0


def main(argv: Sequence[str] = sys.argv[1:]) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--url", default="ws://127.0.0.1:8080/ws")
    p.add_argument("--room", default=None, help="a room id (default: main)")
    p.add_argument("--frames", type=int, default=300, help="stop after this many frames")
    p.add_argument("--rate", type=float, default=30)
    a = p.parse_args(argv)
    return asyncio.run(monitor(a.url, a.room, a.frames, a.rate))


if __name__ == "__main__":
    sys.exit(main())
