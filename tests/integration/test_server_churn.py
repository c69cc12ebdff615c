"""200 connect/disconnect cycles, closing cleanly, aborting the TCP connection, or leaving
in the middle of a fragmented message or right after a command: afterwards the server holds
no more memory (RSS) or file descriptors (/proc/PID/fd) than after a warm-up, and a client
that stayed connected throughout still streams and talks."""
import asyncio
import json
import os
import time

from mmsim_harness import Server, check, connect, hello, raw_ws_connect, recv, request, states

CYCLES = 200
WARMUP = 20


async def cycle(srv, i):
    ws = await connect(srv)
    await hello(ws)
    kind = i % 4
    if kind == 0:
        await recv(ws)                       # a state frame
        await ws.close()
    elif kind == 1:
        await ws.send(json.dumps({"type": "set_time_scale", "id": i, "time_scale": 1}))
        ws.transport.abort()                 # gone before the ack
    elif kind == 2:
        await ws.close()
        # a raw client that leaves in the middle of a fragmented message
        sock = raw_ws_connect(srv.port)
        payload = b'{"type": "pi'
        mask = os.urandom(4)
        body = bytes(b ^ mask[k % 4] for k, b in enumerate(payload))
        sock.sendall(bytes([0x01, 0x80 | len(payload)]) + mask + body)   # FIN = 0, text
        time.sleep(0.01)
        sock.close()
    else:
        ws.transport.abort()                 # vanish without a close frame


async def snapshot(srv):
    # let the server notice closed sockets
    for _ in range(50):
        await asyncio.sleep(0.1)
        if srv.fds() <= base_fds[0] or base_fds[0] < 0:
            break
    return srv.rss_kb(), srv.fds()


base_fds = [-1]


async def main_async(srv):
    watcher = await connect(srv)
    await hello(watcher)
    for i in range(WARMUP):
        await cycle(srv, i)
    await asyncio.sleep(0.5)
    await states(watcher, 0.2)
    rss0, fds0 = srv.rss_kb(), srv.fds()
    base_fds[0] = fds0
    t0 = time.monotonic()
    for i in range(CYCLES):
        await cycle(srv, i)
        if i % 20 == 0:
            await states(watcher, 0.01)      # keep the watcher drained
    dt = time.monotonic() - t0
    await states(watcher, 0.2)
    rss1, fds1 = await snapshot(srv)
    print(f"{CYCLES} cycles in {dt:.1f} s: RSS {rss0} -> {rss1} kB, fds {fds0} -> {fds1}")
    check(fds1 <= fds0, f"file descriptors grew from {fds0} to {fds1}")
    check(rss1 - rss0 < 512, f"RSS grew from {rss0} to {rss1} kB")
    fr = await states(watcher, 1.0)
    check(len(fr) >= 25, f"watcher got {len(fr)} frames in 1 s after the churn")
    r = await request(watcher, {"type": "ping", "id": "end"})
    check(r["type"] == "ack", "watcher cannot talk after the churn")
    await watcher.close()


def main():
    with Server() as srv:
        asyncio.run(main_async(srv))
        check(srv.alive(), "server died")
    print("ok")


if __name__ == "__main__":
    main()
