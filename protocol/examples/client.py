#!/usr/bin/env python3
"""A scripted mmsim.v1 client (protocol/README.md): connect, inject a step disturbance on the
micro platform, change the micro gains, record the micro platform's tracking error for a few
seconds and print its maximum.

    python3 protocol/examples/client.py [--url ws://127.0.0.1:8080/ws] [--seconds 4]
                                        [--force 20] [--kp 2e5] [--kd 1e7]

Needs python3-websockets (Debian 12: apt install python3-websockets). Exit status 0 on
success, 1 if the server refuses a command or goes away."""
import argparse
import asyncio
import json
import math
import sys
import time

import websockets


async def request(ws, msg):
    """send msg and return the ack or error that echoes its id (events and states are skipped)"""
    await ws.send(json.dumps(msg))
    while True:
        m = json.loads(await ws.recv())
        if m.get("id") == msg["id"] and m["type"] in ("ack", "error"):
            return m


async def run(args):
    async with websockets.connect(args.url, subprotocols=["mmsim.v1"], compression=None) as ws:
        hello = json.loads(await ws.recv())
        print(f"connected to {hello['server']} as client {hello['client_id']}, scenario "
              f"'{hello['scenario']['name']}', t = {hello['t']:.3f} s")
        steps = [
            {"type": "subscribe", "id": 1, "rate_hz": 30, "fields": ["error"]},
            {"type": "disturbance", "id": 2, "target": "micro", "kind": "step",
             "F": [args.force, 0, 0]},
            {"type": "set_gains", "id": 3, "stage": "micro", "kp": [args.kp] * 3,
             "kd": [args.kd] * 3},
        ]
        for msg in steps:
            reply = await request(ws, msg)
            if reply["type"] == "error":
                print(f"{msg['type']} refused: {reply['code']}: {reply['message']}", file=sys.stderr)
                return 1
            print(f"{msg['type']} applied at t = {reply['t']:.3f} s")
        max_pos, max_ang, n, t0, t1 = 0.0, 0.0, 0, None, None
        deadline = time.monotonic() + args.seconds
        while time.monotonic() < deadline:
            try:
                m = json.loads(await asyncio.wait_for(ws.recv(), deadline - time.monotonic()))
            except asyncio.TimeoutError:
                break
            if m["type"] == "event":
                print(f"event {m['event']} at t = {m['t']:.3f} s")
            if m["type"] != "state":
                continue
            e = m["error"]["micro"]
            max_pos = max(max_pos, math.hypot(e["x"], e["y"]))
            max_ang = max(max_ang, abs(e["psi_deg"]))
            t0 = m["t"] if t0 is None else t0
            t1 = m["t"]
            n += 1
        if n == 0:
            print("no state frames received", file=sys.stderr)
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
    except (OSError, websockets.WebSocketException) as e:
        print(f"client: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
