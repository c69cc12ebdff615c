#!/usr/bin/env python3
"""A scripted mmsim.v1 client (protocol/README.md) on the Python client library
(clients/python/mmsim_client): connect, inject a step disturbance on the micro platform,
change the micro gains, record the micro platform's tracking error for a few seconds and
print its maximum.

    /usr/bin/python3 protocol/examples/client.py [--url ws://127.0.0.1:8080/ws] [--seconds 4]
                                                 [--force 20] [--kp 2e5] [--kd 1e7]

Needs Debian's python3-websockets (apt install python3-websockets; run it with Debian's
/usr/bin/python3). Exit status 0 on success, 1 if the server refuses a command, the solver
fails (the server's reason is printed) or the server goes away."""
import argparse
import asyncio
import math
import pathlib
import sys
import time

import websockets

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "clients" / "python"))
from mmsim_client import Client, MmsimError  # noqa: E402


async def run(args):
    async with Client(args.url, keep_states=True) as c:
        h = c.hello
        print(f"connected to {h['server']} as client {h['client_id']}, scenario "
              f"'{h['scenario']['name']}', t = {h['t']:.3f} s")
        if h.get("failed"):
            print(f"the simulation has failed: {h.get('failure') or 'no reason given'}", file=sys.stderr)
            return 1
        try:
            await c.subscribe(rate_hz=30, fields=["error"])
            r = await c.disturbance("micro", "step", F=[args.force, 0, 0])
            print(f"disturbance applied at t = {r['t']:.3f} s")
            r = await c.set_gains("micro", [args.kp] * 3, [args.kd] * 3)
            print(f"set_gains applied at t = {r['t']:.3f} s")
        except MmsimError as e:
            print(f"refused: {e.code}: {e.message}", file=sys.stderr)
            return 1
        max_pos, max_ang, n, t0, t1 = 0.0, 0.0, 0, None, None
        deadline = time.monotonic() + args.seconds
        while time.monotonic() < deadline:
            while not c.events.empty():
                ev = c.events.get_nowait()
                print(f"event {ev['event']} at t = {ev['t']:.3f} s")
                if ev["event"] == "solver_error":
                    print(f"the solver failed: {ev['message']}", file=sys.stderr)
                    return 1
            try:
                m = await asyncio.wait_for(c.states.get(), max(0.01, deadline - time.monotonic()))
            except asyncio.TimeoutError:
                break
            if m.get("failed"):
                continue
            e = m["error"]["micro"]
            max_pos = max(max_pos, math.hypot(e["x"], e["y"]))
            max_ang = max(max_ang, abs(e["psi_deg"]))
            t0 = m["t"] if t0 is None else t0
            t1 = m["t"]
            n += 1
        if n == 0 or t1 == t0:
            print("no state frames over a time range received", file=sys.stderr)
            return 1
        print(f"recorded {n} frames, t = {t0:.3f} .. {t1:.3f} s")
        print(f"max micro error: {max_pos:.6e} m, {max_ang:.6e} deg")
        return 0


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--url", default="ws://127.0.0.1:8080/ws")
    p.add_argument("--seconds", type=float, default=4.0, help="how long to record (wall s)")
    p.add_argument("--force", type=float, default=20.0, help="step force on the micro platform, x (N)")
    p.add_argument("--kp", type=float, default=2e5, help="new micro kp, every axis (SI)")
    p.add_argument("--kd", type=float, default=1e7, help="new micro kd, every axis (SI)")
    args = p.parse_args()
    try:
        return asyncio.run(run(args))
    except (OSError, ConnectionError, asyncio.TimeoutError, websockets.WebSocketException) as e:
        print(f"client: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
