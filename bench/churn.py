"""Churn bench of `mmsim serve` (issue 11), run by `make bench` with Debian's /usr/bin/python3:
BENCH_CHURN (default 100000) connections in all, in equal parts of each kind the probe test
knows (websocket with a clean close, websocket reset mid-session, plain HTTP, h2c upgrade,
refused upgrade, TCP only; tests/integration/test_server_probe_abuse.py), against one server
on a free loopback port; prints its RSS and open fds before and after, and the rate. Fails if
the fds do not come back or RSS grew by more than 2 MB.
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
    total = int(os.environ.get("BENCH_CHURN", "100000"))
    probe.CHURN = max(1, total // len(KINDS))
    with Server(scenario=STILL, mmsim=os.path.abspath(sys.argv[1])) as srv:
        time.sleep(0.5)
        rss0, fds0 = srv.rss_kb(), srv.fds()
        t0 = time.monotonic()
        print(f"churn bench: {probe.CHURN * len(KINDS)} connections, {probe.CHURN} of each of "
              f"{len(KINDS)} kinds")
        for kind in KINDS:
            t = time.monotonic()
            probe.churn(srv, kind)
            print(f"  {kind:24s} {probe.CHURN / (time.monotonic() - t):7.0f} connections/s, "
                  f"RSS {srv.rss_kb()} kB, fds {srv.fds()}")
        fds1 = settle_fds(srv, fds0)
        rss1, dt = srv.rss_kb(), time.monotonic() - t0
        print(f"churn: {probe.CHURN * len(KINDS)} connections in {dt:.0f} s: RSS {rss0} -> {rss1} kB, "
              f"fds {fds0} -> {fds1}")
        ok = fds1 == fds0 and rss1 - rss0 < 2048
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
