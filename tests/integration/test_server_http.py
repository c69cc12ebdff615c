"""The HTTP side of mmsim serve: GET /healthz says ok / paused / failed with the sim time and
the client count; GET /metrics parses as Prometheus text (every sample has its # HELP and
# TYPE, counters and gauges as documented) and its counters grow with frames and commands;
hello.server is "mmsim" + the version `mmsim --version` prints; and odd URLs against the
file mount (.., encoded dots, //etc/passwd, long paths, NUL bytes) get 400/403/404 or are
dropped unanswered, never a file from outside web/."""
import asyncio
import json
import re
import socket
import subprocess
import time

from mmsim_harness import (ROOT, STILL, Server, check, connect, hello, mmsim_path, request,
                           states, wait_for)

SAMPLE = re.compile(r'^([a-zA-Z_:][a-zA-Z0-9_:]*)(\{([a-zA-Z_][a-zA-Z0-9_]*="[^"\\]*"'
                    r'(,[a-zA-Z_][a-zA-Z0-9_]*="[^"\\]*")*)?\})? (\S+)$')
DOCUMENTED = {
    "mmsim_clients": "gauge", "mmsim_frames_sent_total": "counter",
    "mmsim_frames_skipped_total": "counter", "mmsim_commands_total": "counter",
    "mmsim_commands_rejected_total": "counter", "mmsim_sim_time_seconds": "gauge",
    "mmsim_realtime_factor": "gauge", "mmsim_solver_steps_total": "counter",
    "mmsim_solver_failures_total": "counter", "process_resident_memory_bytes": "gauge",
    "mmsim_record_errors_total": "counter", "mmsim_frames_encoded_total": "counter",
}
CODES = ["bad_json", "bad_type", "unknown_field", "bad_field", "not_finite", "out_of_range",
         "too_large", "not_paused", "solver_failed", "internal", "forbidden", "rate_limited"]


def http_raw(port, raw, timeout=5.0):
    """send raw bytes, read until the server closes; (status or None, headers, body)"""
    s = socket.create_connection(("127.0.0.1", port), timeout=timeout)
    out = b""
    try:
        s.sendall(raw)
        while True:
            chunk = s.recv(1 << 16)
            if not chunk:
                break
            out += chunk
    except (ConnectionResetError, BrokenPipeError):
        pass
    except socket.timeout:
        raise AssertionError(f"no answer and no close within {timeout} s to {raw[:60]!r}")
    finally:
        s.close()
    if not out:
        return None, "", b""
    head, _, body = out.partition(b"\r\n\r\n")
    m = re.match(rb"HTTP/1\.[01] (\d{3})", head)
    check(m, f"not an HTTP reply to {raw[:60]!r}: {out[:80]!r}")
    return int(m.group(1)), head.decode("latin-1"), body


def get(port, path):
    return http_raw(port, f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n".encode())


def parse_metrics(text):
    """{(name, labels): value}, and the TYPE of each family; fails on anything malformed"""
    types, helps, samples = {}, set(), {}
    for line in text.splitlines():
        if not line:
            continue
        if line.startswith("# HELP "):
            helps.add(line.split()[2])
            continue
        if line.startswith("# TYPE "):
            _, _, name, kind = line.split(" ", 3)
            check(kind in ("counter", "gauge"), f"metric type {line}")
            check(name not in types, f"TYPE given twice: {line}")
            types[name] = kind
            continue
        check(not line.startswith("#"), f"stray comment {line!r}")
        m = SAMPLE.match(line)
        check(m, f"not a sample line: {line!r}")
        name, labels, value = m.group(1), m.group(3) or "", float(m.group(5))
        check(name in types and name in helps, f"{name} without # HELP / # TYPE before it")
        check((name, labels) not in samples, f"sample given twice: {line}")
        samples[(name, labels)] = value
    return types, samples


def metrics(port):
    status, head, body = get(port, "/metrics")
    check(status == 200 and "text/plain; version=0.0.4" in head, f"/metrics: {status} {head}")
    return parse_metrics(body.decode())


def healthz(port):
    status, head, body = get(port, "/healthz")
    check(status == 200 and "application/json" in head, f"/healthz: {status} {head}")
    return json.loads(body)


async def endpoints(srv):
    h = healthz(srv.port)
    check(h["status"] == "ok" and h["clients"] == 0 and h["t"] > 0 and h["recording"] == "off",
          f"/healthz at start: {h}")
    types, m0 = metrics(srv.port)
    for name, kind in DOCUMENTED.items():
        check(types.get(name) == kind, f"/metrics: {name} is {types.get(name)}, not {kind}")
    for code in CODES:
        check(("mmsim_commands_rejected_total", f'code="{code}"') in m0, f"no rejected count for {code}")
    check(m0[("process_resident_memory_bytes", "")] > 1e6, "RSS below 1 MB?")

    ws = await connect(srv)
    hl = await hello(ws)
    version = subprocess.run([mmsim_path(), "--version"], capture_output=True, text=True).stdout.strip()
    check(hl["server"] == version, f"hello.server {hl['server']!r} is not `mmsim --version` {version!r}")
    fr = await states(ws, 1.0)
    for i in range(3):
        r = await request(ws, {"type": "set_time_scale", "id": i, "time_scale": 1})
        check(r["type"] == "ack", f"set_time_scale: {r}")
    for i in range(2):
        r = await request(ws, {"type": "set_gains", "id": 10 + i, "stage": "micro", "kp": [-1, 0, 0],
                               "kd": [0, 0, 0]})
        check(r["type"] == "error" and r["code"] == "out_of_range", f"bad gains: {r}")
    r = await request(ws, {"type": "step", "id": 20, "n": 1})
    check(r["code"] == "not_paused", f"step: {r}")
    h = healthz(srv.port)
    check(h["clients"] == 1 and h["status"] == "ok", f"/healthz with a client: {h}")
    _, m1 = metrics(srv.port)
    grew = {
        "frames": m1[("mmsim_frames_sent_total", "")] - m0[("mmsim_frames_sent_total", "")],
        "accepted": m1[("mmsim_commands_total", 'result="accepted"')] - m0[("mmsim_commands_total", 'result="accepted"')],
        "out_of_range": m1[("mmsim_commands_rejected_total", 'code="out_of_range"')],
        "not_paused": m1[("mmsim_commands_rejected_total", 'code="not_paused"')],
        "steps": m1[("mmsim_solver_steps_total", "")] - m0[("mmsim_solver_steps_total", "")],
        "sim_t": m1[("mmsim_sim_time_seconds", "")] - m0[("mmsim_sim_time_seconds", "")],
    }
    print(f"/metrics after 1 s with a client: {grew}, rtf {m1[('mmsim_realtime_factor', '')]:.3f}")
    check(grew["frames"] >= len(fr) >= 25, f"frames_sent grew by {grew['frames']}, client got {len(fr)}")
    check(grew["accepted"] == 3 and grew["out_of_range"] == 2 and grew["not_paused"] == 1, f"{grew}")
    check(grew["steps"] > 0 and grew["sim_t"] > 0.9, f"{grew}")
    check(m1[("mmsim_clients", "")] == 1, "mmsim_clients")
    check(abs(m1[("mmsim_realtime_factor", "")] - 1) < 0.1, "rtf gauge")

    # paused, then failed: healthz says so; reset brings it back
    await request(ws, {"type": "pause", "id": 30})
    check(healthz(srv.port)["status"] == "paused", "/healthz while paused")
    await request(ws, {"type": "resume", "id": 31})
    await request(ws, {"type": "disturbance", "id": 32, "target": "micro", "kind": "step", "F": [1e5, 0, 0]})
    await wait_for(ws, lambda m: m.get("event") == "solver_error", 10)
    check(healthz(srv.port)["status"] == "failed", "/healthz after a solver failure")
    _, m2 = metrics(srv.port)
    check(m2[("mmsim_solver_failures_total", "")] == 1, "solver failure not counted")
    await request(ws, {"type": "reset", "id": 33})
    await states(ws, 0.3)
    check(healthz(srv.port)["status"] == "ok", "/healthz after reset")
    _, m3 = metrics(srv.port)
    check(m3[("mmsim_solver_steps_total", "")] >= m2[("mmsim_solver_steps_total", "")],
          "solver steps went down over a reset")
    await ws.close()


def odd_urls(srv):
    secrets = [(ROOT / "Makefile").read_bytes()[:200], b"root:x:0:0"]
    index = (ROOT / "web" / "index.html").read_bytes()
    web_files = {p.read_bytes() for p in (ROOT / "web").rglob("*") if p.is_file() and
                 "node_modules" not in p.parts}
    paths = ["/../Makefile", "/%2e%2e/Makefile", "/%2E%2E/Makefile", "/..%2fMakefile",
             "/%2e%2e%2fMakefile", "/.%2e/Makefile", "//etc/passwd", "/..//..//etc/passwd",
             "/js/../../Makefile", "/js/%2e%2e/%2e%2e/Makefile", "/%252e%252e/Makefile",
             "/" + "../" * 50 + "etc/passwd", "/./../Makefile", "/\\..\\Makefile",
             "/healthz/../../Makefile", "/metrics/x", "/healthz/../../../etc/passwd", "/etc/passwd",
             "/" + "a" * 5000, "/js/" + "../" * 2000 + "etc/passwd", "/index.html%00.txt",
             "/%00", "/..", "/ws"]
    raws = [f"GET {p} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n".encode() for p in paths]
    raws += [b"GET /\x00/../Makefile HTTP/1.1\r\nHost: x\r\n\r\n",
             b"GET /index.html\x00/../../Makefile HTTP/1.1\r\nHost: x\r\n\r\n",
             b"GET /" + b"a/" * 40000 + b" HTTP/1.1\r\nHost: x\r\n\r\n",        # beyond 8 KiB
             b"GET ../../Makefile HTTP/1.1\r\nHost: x\r\n\r\n",
             b"GET /../../etc/passwd HTTP/1.0\r\n\r\n"]
    tally = {}
    for raw in raws:
        status, head, body = http_raw(srv.port, raw)
        what = raw[:50]
        for sec in secrets:
            check(sec not in body, f"{what!r} served a file outside web/")
        if status == 200:
            check(body in web_files, f"{what!r}: 200 with something that is not a file of web/")
        else:
            check(status in (None, 400, 403, 404, 405), f"{what!r}: status {status}")
        tally[status] = tally.get(status, 0) + 1
    print(f"{len(raws)} odd requests: " + ", ".join(f"{k or 'dropped'}: {v}" for k, v in tally.items()))
    check(tally.get(404, 0) >= 15, f"most odd paths should be 404: {tally}")
    # the viewer itself still comes
    status, _, body = get(srv.port, "/")
    check(status == 200 and body == index, "GET / after the odd URLs")


def main():
    with Server(scenario=dict(STILL, gains={"micro": {"kp": [1e5] * 3, "kd": [1e4] * 3}})) as srv:
        asyncio.run(endpoints(srv))
        odd_urls(srv)
        check(srv.alive(), "server died")
        check(healthz(srv.port)["status"] == "ok", "/healthz at the end")
    print("ok")


if __name__ == "__main__":
    main()
