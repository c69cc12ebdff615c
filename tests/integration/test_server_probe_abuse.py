"""The probe's hostile and careless clients, each against a server with a watching client
that must keep its rate and hear of no change: slowloris (headers a byte at a time), half-open
connections (TCP only, half a handshake, a client that shuts down its sending side), a reader
that never reads while asking for replies, ping floods (read and unread), h2c and HTTP/2
prior knowledge, pipelined HTTP requests, paths with %-encoded control bytes, churn of every kind of connection with the server's
fds and memory flat afterwards, and every command that changes the simulation from a client
without the token (forbidden, nothing changed)."""
import json
import os
import re
import socket
import struct
import time

from mmsim_harness import STILL, Server, check
from probe import Cases, healthz
from wsraw import RawWs, close_payload, frame, handshake_request, http_exchange

TOKEN = "probe-token-0123456789"
CHURN = int(os.environ.get("MMSIM_CHURN", "150"))   # cycles per kind and round (bench/churn.py: more)


def tcp(port):
    return socket.create_connection(("127.0.0.1", port), timeout=5)


def wait_closed(s, timeout):
    """seconds until the server closed s (EOF or reset), or None"""
    t0 = time.monotonic()
    s.settimeout(0.2)
    while time.monotonic() - t0 < timeout:
        try:
            if not s.recv(1 << 16):
                return time.monotonic() - t0
        except socket.timeout:
            continue
        except ConnectionResetError:
            return time.monotonic() - t0
    return None


def slowloris(port):
    """10 connections sending a request a byte every 0.5 s: the server hangs them up"""
    socks = [tcp(port) for _ in range(10)]
    req = handshake_request(port)
    t0, closed = time.monotonic(), set()
    for i in range(len(req)):
        if time.monotonic() - t0 > 25:
            break
        for k, s in enumerate(socks):
            if k in closed:
                continue
            try:
                s.sendall(req[i:i + 1])
            except OSError:
                closed.add(k)
        if len(closed) == len(socks):
            break
        time.sleep(0.5)
    for s in socks:
        s.close()
    check(len(closed) == len(socks) or time.monotonic() - t0 < 25,
          f"slowloris: {len(closed)} of {len(socks)} connections hung up")
    return time.monotonic() - t0


def half_open(port, what):
    s = tcp(port)
    if what == "half a handshake":
        s.sendall(handshake_request(port)[:40])
    elif what == "shut down writing":
        ws = RawWs(port)
        ws.messages(0.2)
        ws.sock.shutdown(socket.SHUT_WR)
        t = wait_closed(ws.sock, 5)
        ws.close()
        s.close()
        check(t is not None, "a client that shut down its side was not closed within 5 s")
        return
    t = wait_closed(s, 30)
    s.close()
    check(t is not None, f"{what}: still open after 30 s")


def never_reads(port):
    """a client that never reads but asks for get_state 2000 times: closed (1008 or cut off)"""
    s = tcp(port)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    s.sendall(handshake_request(port))
    req = frame(1, b'{"type":"get_state"}')
    sent = 0
    s.settimeout(0.05)
    t0 = time.monotonic()
    while sent < 2000 and time.monotonic() - t0 < 10:
        try:
            s.send(req)
            sent += 1
        except socket.timeout:
            break
        except OSError:
            break
        if sent % 40 == 0:
            time.sleep(1.0)      # under the rate limit: 50 messages a second
    t = wait_closed(s, 15)
    s.close()
    check(t is not None, f"a reader that never reads was not closed after {sent} requests")


def ping_flood(port, read):
    ws = RawWs(port)
    ws.messages(0.2)
    data = frame(9, b"flood" * 20) * 2000
    for _ in range(5):
        if not ws.send(data):
            break
    if read:
        o = ws.outcome(1.0)
        check(o[0] == "open" and any(op == 10 for op, _ in ws.seen), f"ping flood: {o[:2]}, no pong")
    ws.send(frame(8, close_payload(1000)))
    ws.close()


def h2(port, kind):
    if kind == "h2c at /ws":
        st, out, _ = http_exchange(port, handshake_request(port, headers={
            "Upgrade": "h2c", "Connection": "Upgrade, HTTP2-Settings", "HTTP2-Settings": "AAMAAABkAARAAAAAAAIAAAAA"}))
        check(st == 400, f"h2c: {out[:60]!r}")
    elif kind == "h2c at /":
        st, out, _ = http_exchange(port, b"GET / HTTP/1.1\r\nHost: x\r\nUpgrade: h2c\r\n"
                                         b"Connection: Upgrade, HTTP2-Settings\r\nHTTP2-Settings: AAMAAABkAARAAAAAAAIAAAAA\r\n\r\n")
        check(st == 400, f"h2c at /: {out[:60]!r}")
    else:
        st, out, _ = http_exchange(port, b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n\x00\x00\x00\x04\x00\x00\x00\x00\x00")
        check(st is None or st >= 400, f"HTTP/2 prior knowledge: {out[:60]!r}")
        check(b"\x00\x00" not in out[:9], "an HTTP/2 SETTINGS frame came back")


def handshake(port, headers, drop, want):
    st, out, _ = http_exchange(port, handshake_request(port, headers=headers, drop=drop))
    check(st == want, f"handshake {headers} without {drop}: {out[:60]!r}, want {want}")


def http_case(port, raw, want, count=1, body=None):
    st, out, _ = http_exchange(port, raw, settle=1.0)
    check(st == want and out.count(b"HTTP/1.1 ") == count,
          f"{raw[:40]!r}: {out[:80]!r} ({out.count(b'HTTP/1.1 ')} answers), want {want} x{count}")
    if body is not None:
        check(out.split(b"\r\n\r\n", 1)[1] == body, f"{raw[:40]!r}: a body {out[-40:]!r}")


def statuses(out):
    """the status of each answer in out (a body does not end with a line break)"""
    return [int(m) for m in re.findall(rb"HTTP/1\.[01] (\d{3}) ", out)]


def bad_path(port, path, want):
    """a path with a %-encoded control byte: 400, or (lws drops these itself) no answer"""
    raw = f"GET {path} HTTP/1.1\r\nHost: x\r\n\r\n".encode()
    st, out, closed = http_exchange(port, raw)
    check(st == want and (st is not None or closed), f"GET {path}: {out[:60]!r} (closed {closed}), want {want}")
    if st is None:
        return
    up = handshake_request(port, path=path.replace("/", "/ws/", 1))
    st, out, _ = http_exchange(port, up)
    check(st == 400, f"upgrade at {path}: {out[:60]!r}")


def pipelined_after_file(port):
    """libwebsockets 4.1.6 refuses with 403 the requests pipelined behind one for a file it serves
    from web/ (its parser's "uri sanitation" fails on the buffered rest); ours pipeline"""
    get = lambda path: f"GET {path} HTTP/1.1\r\nHost: x\r\n\r\n".encode()
    _, out, _ = http_exchange(port, get("/style.css") + get("/healthz") + get("/style.css"), settle=1.0)
    check(statuses(out) == [200, 403], f"file, then pipelined: {statuses(out)}")
    _, out, _ = http_exchange(port, get("/healthz") + get("/rooms") + get("/style.css"), settle=1.0)
    check(statuses(out) == [200, 200, 200], f"ours, then a file, pipelined: {statuses(out)}")


def churn(srv, kind):
    p = srv.port
    for _ in range(CHURN):
        if kind == "websocket, clean close":
            ws = RawWs(p)
            hello = ws.message(5)
            check(hello is not None and hello.startswith('{"type":"hello"'), f"churn: no hello but {hello!r}")
            ws.send(frame(8, close_payload(1000)))
            out = ws.outcome(5)
            check(out[:2] == ("close", 1000), f"churn: a clean close answered {out}")
            ws.close()
        elif kind == "websocket, reset":
            ws = RawWs(p)
            ws.sock.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
            ws.close()
        elif kind == "http":
            http_exchange(p, b"GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", settle=0.01)
        elif kind == "h2c":
            http_exchange(p, b"GET /ws HTTP/1.1\r\nHost: x\r\nUpgrade: h2c\r\nConnection: Upgrade\r\n\r\n", settle=0.01)
        elif kind == "refused upgrade":
            http_exchange(p, handshake_request(p, headers={"Sec-WebSocket-Version": "8"}), settle=0.01)
        elif kind == "tcp only":
            tcp(p).close()


def forbidden(port):
    """every command that changes the simulation, from a client without the token"""
    cmds = [
        {"type": "set_gains", "stage": "micro", "kp": [1, 1, 1], "kd": [1, 1, 1]},
        {"type": "disturbance", "target": "micro", "kind": "step", "F": [1, 0, 0]},
        {"type": "clear_disturbances"}, {"type": "pause"}, {"type": "resume"}, {"type": "reset"},
        {"type": "step", "n": 1}, {"type": "set_time_scale", "time_scale": 2},
        {"type": "set_trajectory", "waypoints": [{"t": 0, "macro": {"x": 1, "y": 0, "phi_deg": 0}}]},
        {"type": "set_resolver", "resolver": "feasible"},
        {"type": "auth", "token": "wrong"},
    ]
    ws = RawWs(port)
    ws.messages(0.2)
    for i, c in enumerate(cmds):
        c = dict(c, id=i)
        ws.send(frame(1, json.dumps(c).encode()))
        deadline, reply = time.monotonic() + 5, None
        while reply is None and time.monotonic() < deadline:
            for m in ws.messages(0.3):
                d = json.loads(m)
                if d.get("id") == i:
                    reply = d
        check(reply and reply["type"] == "error" and reply["code"] == "forbidden",
              f"{c['type']} without the token: {reply}")
    ws.close()
    return len(cmds)


def main():
    with Server("--token", TOKEN, scenario=STILL) as srv:
        p = srv.port
        cases = Cases(srv)
        run = cases.run
        run("slowloris", "10 connections, a byte every 0.5 s", lambda: print(f"slowloris hung up after {slowloris(p):.1f} s"))
        for what in ("TCP only", "half a handshake", "shut down writing"):
            run("half-open", what, lambda w=what: half_open(p, w))
        run("non-reader", "2000 get_state, never read", lambda: never_reads(p))
        run("ping flood", "10000 pings, read", lambda: ping_flood(p, True))
        run("ping flood", "10000 pings, never read", lambda: ping_flood(p, False))
        for kind in ("h2c at /ws", "h2c at /", "prior knowledge"):
            run("h2", kind, lambda k=kind: h2(p, k))
        for name, headers, drop, want in [
                ("version 8", {"Sec-WebSocket-Version": "8"}, (), 400),
                ("version 99", {"Sec-WebSocket-Version": "99"}, (), 400),
                ("no version", {}, ("Sec-WebSocket-Version",), 400),
                ("3-character key", {"Sec-WebSocket-Key": "abc"}, (), 400),
                ("no key", {}, ("Sec-WebSocket-Key",), 400),
                ("no Connection: Upgrade", {}, ("Connection",), 400),
                ("no subprotocol", {}, ("Sec-WebSocket-Protocol",), 400),
                ("another subprotocol", {"Sec-WebSocket-Protocol": "chat"}, (), 400)]:
            run("handshake", name, lambda h=headers, d=drop, w=want: handshake(p, h, d, w))
        long_token = "a" * 300
        run("handshake", "a ?token= of 300 characters",
            lambda: check(http_exchange(p, handshake_request(p, path=f"/ws?token={long_token}"))[0] == 403, "long token not 403"))
        head = b"HEAD /healthz HTTP/1.1\r\nHost: x\r\n\r\n"
        run("http", "HEAD /healthz", lambda: http_case(p, head, 200, body=b""))
        run("http", "POST /healthz", lambda: http_case(p, b"POST /healthz HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\n\r\n", 405))
        pipelined = b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n" * 4
        run("http", "4 pipelined requests", lambda: http_case(p, pipelined, 200, count=4))
        for path in ("/%00", "/a/%00", "/%00?a=b&c=d", "/.%00", "/%01", "/%0a", "/%0d", "/%1f", "/%7f",
                     "/js/%09x"):
            run("http", f"GET {path}", lambda q=path: bad_path(p, q, 400))
        for path in ("/a%00", "/index.html%00"):
            run("http", f"GET {path} (lws hangs up)", lambda q=path: bad_path(p, q, None))
        for path in ("/?a=b&c=d", "/?", "/healthz?x=%41", "/a/../style.css", "/."):
            run("http", f"GET {path}", lambda q=path: http_case(p, f"GET {q} HTTP/1.1\r\nHost: x\r\n\r\n".encode(), 200))
        run("http", "pipelined behind a file", lambda: pipelined_after_file(p))
        # churn in rounds: the first warms the allocators up; a leak grows the memory in every
        # later round, so one later round that does not grow it clears the server (allocator
        # warm-up under ASan can take more than one round). Memory is the heap in use from
        # /metrics (within 64 kB), or RSS within 1 MB for a sanitizer build without that gauge.
        kinds = ("websocket, clean close", "websocket, reset", "http", "h2c", "refused upgrade", "tcp only")
        fds0 = srv.fds()
        heap = srv.heap_bytes() is not None
        memory = (lambda: srv.heap_bytes() / 1024) if heap else srv.rss_kb
        limit_kb = 64 if heap else 1024

        def settle():
            """the steady state: once the server has closed every churned connection"""
            for _ in range(100):
                if srv.fds() == fds0:
                    break
                time.sleep(0.05)
        mem, flat = [memory()], False
        for round in range(1, 5):
            for kind in kinds:
                run("churn", f"{CHURN} x {kind}, round {round}", lambda k=kind: churn(srv, k))
            settle()
            mem.append(memory())
            if round >= 2 and mem[-1] - mem[-2] < limit_kb:
                flat = True
                break
        settle()                     # the /metrics connection closed too
        fds1 = srv.fds()
        trace = " -> ".join(f"{m:.0f}" for m in mem)
        print(f"churn: {len(mem) - 1} x {CHURN} cycles of each of {len(kinds)} kinds: "
              f"{'heap in use' if heap else 'RSS'} {trace} kB, fds {fds0} -> {fds1}")
        check(fds1 == fds0, f"fds {fds0} -> {fds1} after churn")
        check(flat, f"{'heap in use' if heap else 'RSS'} grew by {limit_kb} kB or more in every round "
                    f"after the first: {trace} kB")
        run("access", "every changing command without the token", lambda: forbidden(p))
        cases.finish()
    print("ok")


if __name__ == "__main__":
    main()
