"""1000 connect/disconnect cycles (10 at a time), closing cleanly, aborting the TCP
connection, or leaving in the middle of a fragmented message or right after a command, and
100 clients killed mid-frame (they stop reading while frames flow, then their sockets are
reset): afterwards the server holds no more memory or file descriptors (/proc/PID/fd) than
after a warm-up that did the same twice, and a client that stayed connected throughout still
streams and talks. Memory is the heap in use (/metrics mmsim_heap_in_use_bytes, within 64 kB:
what a leak would grow), or RSS within 512 kB for a sanitizer build, which has no heap gauge
(RSS alone also moves when glibc keeps freed memory for reuse)."""
import asyncio
import json
import os
import socket
import struct
import time

from mmsim_harness import (Server, check, close, connect, hello, raw_ws_connect, recv, request,
                           states)

CYCLES = 1000
AT_ONCE = 10
WARMUP_ROUNDS = 2
KILLED = 100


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


def kill_mid_frame(srv, n):
    """n clients that stop reading while frames flow, then vanish with a TCP reset"""
    socks = [raw_ws_connect(srv.port) for _ in range(n)]
    time.sleep(0.5)                 # frames pile up in their small buffers, mid-frame
    for k, sk in enumerate(socks):
        if k % 2 == 0:              # a reset right away (SO_LINGER 0)
            sk.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
        else:                       # read part of a frame first, then close on unread data
            sk.recv(100)
        sk.close()


async def cycles(srv, first, count):
    for i in range(first, first + count, AT_ONCE):
        await asyncio.gather(*(cycle(srv, k) for k in range(i, min(i + AT_ONCE, first + count))))


async def snapshot(srv):
    # let the server notice closed sockets
    for _ in range(50):
        await asyncio.sleep(0.1)
        if srv.fds() <= base_fds[0] or base_fds[0] < 0:
            break
    return srv.rss_kb(), srv.fds(), srv.heap_bytes()


base_fds = [-1]


async def main_async(srv):
    watcher = await connect(srv)
    await hello(watcher)
    # the warm-up does it all twice: glibc's heap grows over the first rounds (by ~1 MB, then
    # ~0.2 MB, then next to nothing: no growth per cycle), and the claim is about a leak
    for _ in range(WARMUP_ROUNDS):
        for first in range(0, CYCLES, 100):
            await cycles(srv, first, 100)
            await states(watcher, 0.01)
        kill_mid_frame(srv, KILLED)
        await asyncio.sleep(0.3)
        await states(watcher, 0.1)
    await states(watcher, 0.3)
    rss0, fds0, heap0 = await snapshot(srv)
    base_fds[0] = fds0
    t0 = time.monotonic()
    for first in range(0, CYCLES, 100):
        await cycles(srv, first, 100)
        await states(watcher, 0.01)          # keep the watcher drained
    dt = time.monotonic() - t0
    kill_mid_frame(srv, KILLED)
    await states(watcher, 0.2)
    rss1, fds1, heap1 = await snapshot(srv)
    heap = f", heap in use {heap0 / 1024:.0f} -> {heap1 / 1024:.0f} kB" if heap0 is not None else ""
    print(f"{CYCLES} cycles in {dt:.1f} s and {KILLED} clients killed mid-frame: RSS {rss0} -> "
          f"{rss1} kB, fds {fds0} -> {fds1}{heap}")
    check(fds1 <= fds0, f"file descriptors grew from {fds0} to {fds1}")
    if heap0 is not None:
        check(heap1 - heap0 < 64 * 1024, f"heap in use grew from {heap0:.0f} to {heap1:.0f} bytes")
    else:
        check(rss1 - rss0 < 512, f"RSS grew from {rss0} to {rss1} kB")
    fr = await states(watcher, 1.0)
    check(len(fr) >= 25, f"watcher got {len(fr)} frames in 1 s after the churn")
    r = await request(watcher, {"type": "ping", "id": "end"})
    check(r["type"] == "ack", "watcher cannot talk after the churn")
    await close(watcher)


def main():
    with Server() as srv:
        asyncio.run(main_async(srv))
        check(srv.alive(), "server died")
    print("ok")


if __name__ == "__main__":
    main()
