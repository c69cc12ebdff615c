"""Shared pieces of the server tests: start `mmsim serve` on a free loopback port, connect
websocket clients with the mmsim.v1 subprotocol, validate messages against protocol/schema,
read the server's RSS and open file descriptors. python3-websockets 10.4 (Debian 12)."""
import asyncio
import csv
import json
import os
import pathlib
import signal
import socket
import subprocess
import sys
import tempfile
import time

import jsonschema
import websockets

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCHEMA_DIR = ROOT / "protocol" / "schema"
SUBPROTOCOL = "mmsim.v1"

# a scenario that stands still and runs long: no gust, one waypoint, ends far away
STILL = {"name": "still", "disturbances": [],
         "trajectory": {"waypoints": [{"t": 0, "X": [0, 0, 0]}]},
         "duration": 1000, "end": "hold"}
# micro gains with a fast, well-damped response (the paper's are overdamped, tau ~ 100 s)
FAST_MICRO = {"kp": [1e5, 1e5, 1e5], "kd": [1e4, 1e4, 1e4]}


def fail(msg):
    print("FAIL:", msg, flush=True)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)


def mmsim_path():
    if len(sys.argv) > 1:
        return sys.argv[1]
    return os.environ.get("MMSIM", str(ROOT / "build" / "mmsim"))


class Validator:
    """One jsonschema validator per message type, from protocol/schema/<type>.json."""

    def __init__(self):
        self.by_type = {}
        for p in SCHEMA_DIR.glob("*.json"):
            s = json.loads(p.read_text())
            jsonschema.Draft7Validator.check_schema(s)
            self.by_type[p.stem] = jsonschema.Draft7Validator(s)

    def validate(self, msg):
        t = msg.get("type")
        if t not in self.by_type:
            raise AssertionError(f"message of unknown type {t!r}: {msg}")
        errors = sorted(self.by_type[t].iter_errors(msg), key=str)
        if errors:
            raise AssertionError(f"{t} does not match its schema: {errors[0].message} at "
                                 f"{list(errors[0].absolute_path)}: {json.dumps(msg)[:400]}")


class Server:
    """`mmsim serve` on 127.0.0.1 and a port the kernel picks."""

    def __init__(self, *args, scenario=None, mmsim=None):
        self.tmp = tempfile.TemporaryDirectory(prefix="mmsim-test-")
        cmd = [mmsim or mmsim_path(), "serve", "--bind", "127.0.0.1", "--port", "0",
               "--web", str(ROOT / "web")]
        if scenario is not None:
            path = os.path.join(self.tmp.name, "scenario.json")
            with open(path, "w") as f:
                json.dump(scenario, f)
            cmd += ["--scenario", path]
        cmd += list(args)
        self.log = open(os.path.join(self.tmp.name, "stderr.txt"), "w+")
        self.proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=self.log, text=True,
                                     cwd=str(ROOT))
        self.port = None
        deadline = time.time() + 15
        while time.time() < deadline:
            line = self.proc.stdout.readline()
            if not line:
                break
            if line.startswith("mmsim: serving http://127.0.0.1:"):
                self.port = int(line.split(":")[3].split("/")[0])
                break
        if self.port is None:
            self.stop()
            self.log.seek(0)
            fail(f"server did not start: {' '.join(cmd)}\n{self.log.read()}")
        self.url = f"ws://127.0.0.1:{self.port}/ws"

    def alive(self):
        return self.proc.poll() is None

    def rss_kb(self):
        with open(f"/proc/{self.proc.pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
        return -1

    def fds(self):
        return len(os.listdir(f"/proc/{self.proc.pid}/fd"))

    def heap_bytes(self):
        """mmsim_heap_in_use_bytes from /metrics, or None when the server has no such gauge
        (a sanitizer build)"""
        with socket.create_connection(("127.0.0.1", self.port), timeout=5) as sk:
            sk.sendall(b"GET /metrics HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
            data = b""
            while True:
                chunk = sk.recv(65536)
                if not chunk:
                    break
                data += chunk
        for line in data.decode(errors="replace").splitlines():
            if line.startswith("mmsim_heap_in_use_bytes "):
                return float(line.split()[1])
        return None

    def cpu_s(self):
        with open(f"/proc/{self.proc.pid}/stat") as f:
            parts = f.read().rsplit(")", 1)[1].split()
        return (int(parts[11]) + int(parts[12])) / os.sysconf("SC_CLK_TCK")

    def stderr(self):
        self.log.flush()
        self.log.seek(0)
        return self.log.read()

    def stop(self):
        """SIGTERM; returns the exit status (it must be 0 after a clean stop)."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
                return -9
        return self.proc.returncode

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        rc = self.stop()
        err = self.stderr()
        self.tmp.cleanup()
        if exc[0] is None and rc != 0:
            fail(f"server exited with {rc} after SIGTERM\n{err[-2000:]}")
        # a sanitizer build of the server reports here
        if exc[0] is None and ("Sanitizer" in err or "runtime error:" in err):
            fail(f"server stderr:\n{err[-4000:]}")


async def connect(server, **kw):
    kw.setdefault("subprotocols", [SUBPROTOCOL])
    kw.setdefault("open_timeout", 10)
    kw.setdefault("max_size", 2 ** 22)
    kw.setdefault("compression", None)
    return await websockets.connect(server.url, **kw)


async def close(ws, timeout=5.0):
    """Close cleanly also after not reading for a while: python3-websockets 10 stops reading
    the socket once 32 messages wait in its queue, and would then never see the server's
    close reply (the close takes 30 s and ends in 1006). Drain while closing."""
    async def drain():
        try:
            while True:
                await ws.recv()
        except websockets.ConnectionClosed:
            pass
    task = asyncio.ensure_future(drain())
    await asyncio.wait_for(ws.close(), timeout)
    await task


async def recv(ws, timeout=5.0):
    return json.loads(await asyncio.wait_for(ws.recv(), timeout))


async def wait_for(ws, pred, timeout=10.0, seen=None):
    """Read until pred(msg); returns that message; every message read goes to seen."""
    deadline = time.monotonic() + timeout
    while True:
        left = deadline - time.monotonic()
        if left <= 0:
            raise AssertionError("timed out waiting for a message")
        m = await recv(ws, left)
        if seen is not None:
            seen.append(m)
        if pred(m):
            return m


async def request(ws, msg, timeout=10.0, seen=None):
    """Send msg (with an id) and wait for the ack, error or state carrying that id."""
    await ws.send(json.dumps(msg))
    return await wait_for(ws, lambda m: m.get("id") == msg.get("id") and
                          m["type"] in ("ack", "error", "state"), timeout, seen)


_validator = []


def _validate(m):
    if not _validator:
        _validator.append(Validator())
    _validator[0].validate(m)


async def req(ws, msg, expect="ack", timeout=60):
    """Send msg (with an id), wait for the ack, error, state or scenario carrying that id,
    validate it against protocol/schema and check that its type is expect."""
    await ws.send(json.dumps(msg))
    r = await wait_for(ws, lambda m: m.get("id") == msg["id"] and m["type"] in ("ack", "error", "state", "scenario"),
                       timeout)
    _validate(r)
    check(r["type"] == expect, f"{msg['type']}: expected {expect}, got {r}")
    return r


async def step_state(ws, i, dt, timeout=60):
    """A lock-step step of dt: its ack, then the state with the step's id (validated)."""
    await ws.send(json.dumps({"type": "step", "id": i, "dt": dt}))
    ack = await wait_for(ws, lambda m: m.get("id") == i, timeout)
    check(ack["type"] == "ack", f"step {i}: {ack}")
    st = await wait_for(ws, lambda m: m.get("id") == i and m["type"] == "state", timeout)
    _validate(st)
    return st


async def hello(ws):
    m = await recv(ws, 10)
    if m.get("type") != "hello":
        raise AssertionError(f"first message is not hello: {m}")
    return m


async def states(ws, seconds, seen=None):
    """Every state frame received for `seconds` of wall time, with the receive time."""
    out = []
    deadline = time.monotonic() + seconds
    while True:
        left = deadline - time.monotonic()
        if left <= 0:
            return out
        try:
            raw = await asyncio.wait_for(ws.recv(), left)
        except asyncio.TimeoutError:
            return out
        m = json.loads(raw)
        if seen is not None:
            seen.append(m)
        if m["type"] == "state":
            out.append((time.monotonic(), m))


def raw_ws_connect(port, rcvbuf=4096):
    """A websocket client that completes the handshake and then never reads: a plain socket
    with a small receive buffer, so the server sees it stall. Returns the socket."""
    import base64
    import socket
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf)
    s.settimeout(5)
    s.connect(("127.0.0.1", port))
    key = base64.b64encode(os.urandom(16)).decode()
    s.sendall((f"GET /ws HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
               f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n"
               f"Sec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: {SUBPROTOCOL}\r\n\r\n").encode())
    head = b""
    while b"\r\n\r\n" not in head:
        chunk = s.recv(1)
        if not chunk:
            raise AssertionError("raw client: connection closed during the handshake")
        head += chunk
    if not head.startswith(b"HTTP/1.1 101"):
        raise AssertionError(f"raw client: handshake refused: {head[:80]!r}")
    return s


def sim_elapsed(ts):
    """simulated seconds over a list of frame times t, across restarts (t back to the start)"""
    return sum(b - a if b >= a else b for a, b in zip(ts, ts[1:]))


def sim_rate(frames):
    """State frames per simulated second, from the frames' own t (frames as states() returns
    them): the rate a client gets, measured in the server's time, not by this process's clock.
    At time scale 1 a realtime room's t follows the server's clock (lag beyond 250 ms dropped)."""
    return (len(frames) - 1) / sim_elapsed([m["t"] for _, m in frames])


def sim_per_wall(frames):
    """Simulated seconds per second of the server's own clock: the least-squares slope of the
    frames' t over their wall_time (the server's build time of each frame), so neither this
    process's read delays nor one late frame decide it."""
    w = [m["wall_time"] for _, m in frames]
    t = [m["t"] for _, m in frames]
    wm, tm = sum(w) / len(w), sum(t) / len(t)
    return sum((a - wm) * (b - tm) for a, b in zip(w, t)) / sum((a - wm) ** 2 for a in w)


def replay_rows(rec, live, out, timeout=120):
    """`mmsim run --replay REC --out OUT` must exit 0 and write a run.csv byte-identical to the
    live rows LIVE (the server's --record-csv), line by line (a difference names its first line and
    both texts); returns (the replay's stdout, its rows as bytes lines)"""
    p = subprocess.run([mmsim_path(), "run", "--replay", rec, "--out", out], capture_output=True, text=True,
                       timeout=timeout)
    check(p.returncode == 0, f"replay of {rec}: exit {p.returncode}: {p.stderr}")
    a, b = (open(f, "rb").readlines() for f in (os.path.join(out, "run.csv"), live))
    first = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), None if len(a) == len(b) else min(len(a), len(b)))
    if first is not None:
        show = lambda rows: rows[first][:150].decode(errors="replace").rstrip() if first < len(rows) else "(none)"
        fail(f"the replay's run.csv differs from the live rows at line {first + 1} ({len(a)} vs {len(b)} lines):\n"
             f"  {show(a)}\n  {show(b)}")
    return p.stdout, a


def replay_twice(room_path, out_dir, run, what):
    """`mmsim run --replay` of a recorded room into two folders (run is the test's CLI runner):
    both run.csv must be the same bytes; returns the two folders"""
    outs = [os.path.join(out_dir, f"out{k}") for k in range(2)]
    for o in outs:
        run(["run", "--replay", room_path, "--out", o])
    a, b = (open(os.path.join(o, "run.csv"), "rb").read() for o in outs)
    check(a == b, f"two replays of the {what} room differ")
    return outs


def rows_at_frames(csv_path, frames):
    """the run.csv rows at the frames' times (t to 1e-9 s): every frame but at most one must have
    its row; returns (rows by time, the frames matched)"""
    rows = {round(float(x["t_s"]), 9): x for x in csv.DictReader(open(csv_path))}
    matched = [f for f in frames if round(f["t"], 9) in rows]
    check(len(matched) >= len(frames) - 1, f"replayed rows at {len(matched)} of {len(frames)} frame times")
    return rows, matched
