"""50 clients at once, one of them never reading: the other 49 keep their 30 Hz and the
server's RSS stays flat; commands from one client meanwhile reach everyone who reads. And a
client that reads only 4 frames a second gets the latest state when it takes one (its skipped
count grows, its frames do not get older and older).
The readers' rates are by the server's time (the machine may be loaded): each gets 15..33
frames per simulated second (its 30 Hz, at least half, no more), the slowest at least half
of the fastest, and a frame in every half second of the server's clock (the frames'
wall_time: a server blocked for a second by the stalled client fails it). The slow reader's
frame age (this process's clock minus the frame's wall_time) is still a wall-clock bound."""
import asyncio
import json
import socket
import time

from mmsim_harness import Server, Validator, check, connect, hello, raw_ws_connect, recv, request, sim_elapsed

V = Validator()
N = 50
RUN_S = 8.0


async def reader(srv, i, stop, counts, validate):
    ws = await connect(srv)
    await hello(ws)
    frames = []
    while not stop.is_set():
        try:
            raw = await asyncio.wait_for(ws.recv(), 0.5)
        except asyncio.TimeoutError:
            continue
        m = json.loads(raw)
        if validate and len(frames) % 10 == 0:
            V.validate(m)
        if m["type"] == "state":
            frames.append((m["t"], m["wall_time"]))
    counts[i] = frames
    await ws.close()


async def slow_reader(srv, stop, out):
    """reads one message every 0.25 s through small buffers; records (time, skipped, age)"""
    s = socket.socket()
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    s.connect(("127.0.0.1", srv.port))
    ws = await connect(srv, sock=s, max_queue=1, read_limit=2048)
    await hello(ws)
    while not stop.is_set():
        await asyncio.sleep(0.25)
        m = json.loads(await ws.recv())
        if m["type"] == "state":
            out.append((time.monotonic(), m["skipped"], time.time() - m["wall_time"]))
    ws.transport.abort()     # a close handshake would wait behind seconds of buffered frames


async def main_async(srv):
    stalled = raw_ws_connect(srv.port)
    stop = asyncio.Event()
    counts, slow = {}, []
    tasks = [asyncio.ensure_future(reader(srv, i, stop, counts, i < 3)) for i in range(N - 2)]
    tasks.append(asyncio.ensure_future(slow_reader(srv, stop, slow)))
    await asyncio.sleep(2.0)            # everyone connected, buffers of the stalled one full
    cmd = await connect(srv)
    await hello(cmd)
    rss, t0, cpu0 = [srv.rss_kb()], time.monotonic(), srv.cpu_s()
    for k in range(int(RUN_S)):
        await asyncio.sleep(1.0)
        # a command a second: its events go to all 50, the stalled one included
        r = await request(cmd, {"type": "set_gains", "id": k, "stage": "micro",
                                "kp": [1e5 + k, 1e5, 1e5], "kd": [1e7, 1e7, 1e7]})
        check(r["type"] == "ack", f"set_gains under load: {r}")
        rss.append(srv.rss_kb())
    t1, cpu1 = time.monotonic(), srv.cpu_s()
    await cmd.close()
    stop.set()
    await asyncio.gather(*tasks)
    # by the server's time, not this process's clock (50 connections, a loaded machine): each
    # reader's frames per simulated second (its t) and the half seconds of the server's clock
    # (the frames' wall_time) without a frame, both after the reader's first 10 frames
    rates, empty = [], []
    for i, fr in counts.items():
        fr = fr[10:]
        rates.append((len(fr) - 1) / sim_elapsed([t for t, _ in fr]))
        full = {int(2 * w) for _, w in fr}
        empty += [(i, k / 2 - fr[0][1]) for k in range(int(2 * fr[0][1]) + 1, int(2 * fr[-1][1])) if k not in full]
    print(f"{len(rates)} readers: frames per simulated s min {min(rates):.2f} max {max(rates):.2f}; server CPU "
          f"{100 * (cpu1 - cpu0) / (t1 - t0):.1f}%; RSS kB {rss}")
    check(len(rates) == N - 2, f"only {len(rates)} readers finished")
    check(all(15 <= r <= 33 for r in rates), f"reader rates {sorted(rates)[:3]}..{sorted(rates)[-3:]}")
    check(min(rates) >= 0.5 * max(rates), f"readers served unequally: {min(rates):.2f}..{max(rates):.2f}")
    check(not empty, f"(reader, half second from its start) without a frame: {empty[:5]}")
    check(max(rss) - rss[0] < 2048, f"RSS grew from {rss[0]} to {max(rss)} kB")
    check(rss[-1] - rss[1] < 512, f"RSS still growing: {rss}")
    # the slow reader: latest wins, so the lag stops growing once its buffers are full
    t_end = slow[-1][0]
    late = [a for t, _, a in slow if t > t_end - 2]
    mid = [a for t, _, a in slow if t_end - 6 < t <= t_end - 4]
    print(f"slow reader: {len(slow)} frames, skipped {slow[-1][1]}, frame age {max(mid):.2f} s "
          f"4-6 s before the end, {max(late):.2f} s in the last 2 s")
    check(slow[-1][1] >= 30, f"slow reader skipped only {slow[-1][1]} frames")
    check(max(late) < 8 and max(late) - max(mid) < 1.5, "slow reader's frames keep getting older")
    check(srv.alive(), "server died")
    stalled.close()


def main():
    with Server() as srv:
        asyncio.run(main_async(srv))
    print("ok")


if __name__ == "__main__":
    main()
