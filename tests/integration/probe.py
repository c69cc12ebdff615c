"""Shared pieces of the probe tests (tests/integration/test_server_probe_*.py): a watching
client on a raw socket that records when each state frame arrives, and the checks every case
ends with: the watcher kept its rate, saw no event (nothing changed), and the server's fds
came back to where they were."""
import json
import threading
import time
import urllib.request

from mmsim_harness import check
from wsraw import RawWs, frame

WATCH_HZ = 30          # the watcher's rate (the server's default)
MIN_RATE = 0.8         # of WATCH_HZ over the whole probe
MAX_GAP_S = 1.0        # between two of the watcher's frames during a case: a stalled server


class Watcher:
    """A client that only watches: a thread reads its frames (answering pings) and keeps the
    arrival time of each state frame and every other message."""

    def __init__(self, port):
        self.ws = RawWs(port)
        self.times, self.others, self.stop = [], [], False
        self.lock = threading.Lock()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        while not self.stop:
            try:
                f = self.ws._frame(time.monotonic() + 0.5)
            except TimeoutError:
                continue
            if f is None:
                return
            op, payload, _ = f
            if op == 9:
                self.ws.send(frame(10, payload))
            elif op == 1:
                msg = json.loads(payload)
                with self.lock:
                    if msg.get("type") == "state":
                        self.times.append(time.monotonic())
                    else:
                        self.others.append(msg)
            elif op == 8:
                return

    def mark(self):
        with self.lock:
            return len(self.times), len(self.others), time.monotonic()

    def since(self, mark):
        """(frames per second, worst gap in s, messages other than state) since mark"""
        n0, o0, t0 = mark
        with self.lock:
            times = [t0] + self.times[n0:]
            others = self.others[o0:]
        now = time.monotonic()
        gaps = [b - a for a, b in zip(times, times[1:] + [now])]
        return (len(times) - 1) / max(1e-9, now - t0), max(gaps), others

    def close(self):
        self.stop = True
        self.thread.join(2)
        self.ws.close()


def healthz(port):
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/healthz", timeout=5) as r:
        return json.loads(r.read())


def settle_fds(srv, want, timeout=8.0):
    """wait until the server holds want fds (connections closed by now); the last count"""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        n = srv.fds()
        if n == want:
            return n
        time.sleep(0.05)
    return srv.fds()


class Cases:
    """Runs named cases against one server with a watcher, checks the aftermath of each and
    counts them per family."""

    def __init__(self, srv):
        self.srv = srv
        self.fds0 = srv.fds()
        self.watcher = Watcher(srv.port)
        time.sleep(0.5)
        self.fds0 = self.fds0 + 1           # the watcher's connection
        self.per_family = {}
        self.mark0 = self.watcher.mark()

    def run(self, family, name, fn, min_s=0.3):
        mark = self.watcher.mark()
        t0 = time.monotonic()
        fn()
        if time.monotonic() - t0 < min_s:
            time.sleep(min_s - (time.monotonic() - t0))
        fds = settle_fds(self.srv, self.fds0)
        rate, gap, others = self.watcher.since(mark)
        check(self.srv.alive(), f"{family} {name}: the server died")
        check(gap <= MAX_GAP_S, f"{family} {name}: the watcher waited {gap * 1000:.0f} ms for a frame")
        check(not others, f"{family} {name}: the watcher was told {others[:2]}")
        check(fds == self.fds0, f"{family} {name}: {fds} fds after the case, {self.fds0} before")
        self.per_family[family] = self.per_family.get(family, 0) + 1

    def finish(self):
        rate, gap, _ = self.watcher.since(self.mark0)
        with self.watcher.lock:
            t = self.watcher.times[self.mark0[0]:]
        gaps = sorted(b - a for a, b in zip(t, t[1:]))
        p99 = gaps[int(0.99 * (len(gaps) - 1))] if gaps else float("inf")
        print(f"watcher: {rate:.1f} frames/s, gap p99 {p99 * 1000:.0f} ms, worst {gap * 1000:.0f} ms")
        check(rate >= MIN_RATE * WATCH_HZ, f"the watcher got {rate:.1f} frames/s, want {WATCH_HZ}")
        h = healthz(self.srv.port)
        check(h["status"] == "ok" and h["clients"] == 1, f"after the probe: /healthz {h}")
        self.watcher.close()
        print("cases per family:", ", ".join(f"{k} {v}" for k, v in self.per_family.items()),
              f"({sum(self.per_family.values())} in all)")
