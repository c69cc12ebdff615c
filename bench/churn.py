"""Churn bench of `mmsim serve` (issue 11), run by `make bench` with Debian's /usr/bin/python3:
BENCH_CHURN (default 100000) connections of each kind the probe test knows (websocket with a
clean close after its hello, websocket reset mid-session, plain HTTP, h2c upgrade, refused
upgrade, TCP only; tests/integration/test_server_probe_abuse.py), against one server on a
free loopback port, in two rounds of half each; prints the rates, and the server's RSS and
open fds before, after the first round and after the second. Fails if the fds do not come
back. RSS is reported, not judged: a burst of TCP-only connections (tens of thousands a second,
hundreds pending at once) swings it by a few MB up and down with the malloc arena.
usage: bench/churn.py PATH/TO/mmsim"""
import os
import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests" / "integration"))
from mmsim_harness import STILL, Server  # noqa: E402
from probe import settle_fds  # noqa: E402
import test_server_probe_abuse as probe  # noqa: E402

KINDS = ("websocket, clean close", "websocket, reset", "http", "h2c", "refused upgrade", "tcp only")


def main():
    per_kind = int(os.environ.get("BENCH_CHURN", "100000"))
    probe.CHURN = max(1, per_kind // 2)
    with Server(scenario=STILL, mmsim=os.path.abspath(sys.argv[1])) as srv:
        time.sleep(0.5)
        rss, fds0 = [srv.rss_kb()], srv.fds()
        t0 = time.monotonic()
        print(f"churn bench: {2 * probe.CHURN} connections of each of {len(KINDS)} kinds, in two rounds; "
              f"load average {os.getloadavg()[0]:.1f}")
        for rnd in (1, 2):
            for kind in KINDS:
                t = time.monotonic()
                probe.churn(srv, kind)
                rate = probe.CHURN / (time.monotonic() - t)
                print(f"  round {rnd}: {kind:24s} {rate:7.0f} connections/s, then RSS {srv.rss_kb()} kB, "
                      f"fds {srv.fds()}")
            settle_fds(srv, fds0)
            rss.append(srv.rss_kb())
        fds1 = settle_fds(srv, fds0)
        dt = time.monotonic() - t0
        print(f"churn: {2 * probe.CHURN * len(KINDS)} connections in {dt:.0f} s: RSS {rss[0]} -> {rss[1]} "
              f"(round 1) -> {rss[2]} kB (round 2), fds {fds0} -> {fds1}; load average "
              f"{os.getloadavg()[0]:.1f}")
        ok = fds1 == fds0
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
