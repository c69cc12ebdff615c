"""Dead peers are closed by the ping/pong timeout: a client that completed the handshake and
then neither reads nor answers pings is hung up within ~20 s (lws validity policy: ping after
10 s idle, hang up after 20 s), while a client that only reads (its library answers the pings)
stays connected and keeps getting frames, and so does one that never answers a ping but sends
a message every 4 s (a message counts as a sign of life, as protocol/README.md says).
The live client's frames are counted by the server's time (15..33 per simulated second, some
in every 1 s read); the hang-up window (15..26 s after the start) is the lws timeout itself,
a wall-clock bound kept as it is."""
import asyncio
import socket
import time

from mmsim_harness import Server, check, connect, hello, raw_ws_connect, sim_rate, states
from wsraw import RawWs, frame

WAIT_S = 27


async def main_async(srv):
    fds0 = srv.fds()
    dead = raw_ws_connect(srv.port)
    live = await connect(srv, ping_interval=None)   # never pings itself, only answers
    await hello(live)
    talker = RawWs(srv.port)                        # answers no ping, sends a ping command
    check(srv.fds() == fds0 + 3, "three connections not open")
    talked = 0
    t0 = time.monotonic()
    closed_at = None
    frames, reads = [], []
    while time.monotonic() - t0 < WAIT_S:
        got = await states(live, 1.0)
        frames += got
        reads.append(len(got))
        if time.monotonic() - t0 > 4 * talked:
            talker.send(frame(1, b'{"type":"ping"}'))
            talker.messages(0.05)                   # read, but never answer a ping
            talked += 1
        if closed_at is None and srv.fds() == fds0 + 2:
            closed_at = time.monotonic() - t0
    rate = sim_rate(frames)
    print(f"dead peer closed after {closed_at} s; live client got {len(frames)} frames in {WAIT_S} s, "
          f"{rate:.2f} per simulated s, {min(reads)} in its leanest 1 s read")
    check(closed_at is not None and 15 <= closed_at <= 26, f"dead peer closed after {closed_at} s")
    # by the server's time, not this process's clock: 15..33 frames per simulated second (its
    # 30 Hz, at least half), and frames in every one of its 1 s reads
    check(15 <= rate <= 33 and min(reads) > 0, f"live client: {rate:.2f} frames per simulated s, reads {reads}")
    check(live.open, "the live, silent client was closed")
    check(talker.outcome(0.2)[0] == "open" and srv.fds() == fds0 + 2,
          "a client that talks but answers no ping was closed")
    talker.close()
    # the server's side of the dead connection is gone: reading it ends in EOF
    dead.settimeout(2)
    eof = False
    try:
        while True:
            if not dead.recv(1 << 16):
                eof = True
                break
    except socket.timeout:
        pass
    check(eof, "dead peer's socket still open")
    await live.close()


def main():
    with Server() as srv:
        asyncio.run(main_async(srv))
    print("ok")


if __name__ == "__main__":
    main()
