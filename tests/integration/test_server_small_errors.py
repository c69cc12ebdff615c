"""Small ones of issue 19 (part 5): error messages echo a number as it was given
(60.000001 is not 60; -0.1 is not -0.10000000000000001); a request target longer than 8 kB
gets 414 and headers over 8 kB get 431, not a silent close (beyond lws' 16 kB buffer it still
closes); a name refused for a character says which one and where ("'.' at offset 0")."""
import asyncio
import json
import socket

from mmsim_harness import Server, check, connect, hello, request


def http(port, req):
    s = socket.create_connection(("127.0.0.1", port), timeout=5)
    s.sendall(req)
    data = b""
    try:
        while b"\r\n" not in data:
            c = s.recv(4096)
            if not c:
                break
            data += c
    finally:
        s.close()
    return data.split(b"\r\n", 1)[0].decode()


async def messages(srv):
    ws = await connect(srv)
    await hello(ws)
    r = await request(ws, {"type": "set_time_scale", "id": 1, "time_scale": 100.000001})
    check(r["type"] == "error" and "(got 100.000001)" in r["message"], f"set_time_scale {r}")
    r = await request(ws, {"type": "subscribe", "id": 2, "rate_hz": 120.5})
    check(r["type"] == "error" and "(got 120.5)" in r["message"], f"subscribe {r}")
    r = await request(ws, {"type": "create_room", "id": 3, "scenario": {"params": {"rho_M": -0.1}}})
    check(r["type"] == "error" and "(got -0.1)" in r["message"], f"create_room rho_M {r}")
    r = await request(ws, {"type": "create_room", "id": 4, "scenario": {"output_rate": 10000.5}})
    check(r["type"] == "error" and "(got 10000.5)" in r["message"], f"create_room output_rate {r}")
    r = await request(ws, {"type": "join_room", "id": 5, "room": "../x"})
    check(r["type"] == "error" and "'.' at offset 0" in r["message"], f"join_room ../x {r}")
    r = await request(ws, {"type": "create_room", "id": 6, "scenario": "a/b"})
    check(r["type"] == "error" and "'/' at offset 1" in r["message"], f"create_room a/b {r}")
    await ws.close()


def main():
    with Server() as srv:
        asyncio.run(messages(srv))
        p = srv.port
        ok = http(p, b"GET /healthz?" + b"a" * 4000 + b" HTTP/1.1\r\nHost: x\r\n\r\n")
        check(ok.startswith("HTTP/1.1 200"), f"a 4 kB query: {ok}")
        for what, req in [("path", b"GET /" + b"a" * 9000 + b" HTTP/1.1\r\nHost: x\r\n\r\n"),
                          ("query", b"GET /healthz?" + b"a" * 12000 + b" HTTP/1.1\r\nHost: x\r\n\r\n"),
                          ("ws query", b"GET /ws?" + b"a" * 9000 + b" HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\n"
                           b"Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                           b"Sec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: mmsim.v1\r\n\r\n")]:
            st = http(p, req)
            check(st.split(" ")[1] == "414", f"long {what}: {st!r}")
        st = http(p, b"GET /healthz HTTP/1.1\r\nHost: x\r\nUser-Agent: " + b"a" * 9000 + b"\r\n\r\n")
        check(st.startswith("HTTP/1.1 431"), f"long header: {st!r}")
        st = http(p, b"GET /healthz HTTP/1.1\r\nHost: x\r\nCookie: " + b"a" * 5000 + b"\r\nUser-Agent: " + b"b" * 5000 + b"\r\n\r\n")
        check(st.startswith("HTTP/1.1 431"), f"headers adding up: {st!r}")
        check(srv.alive(), "server died")
    print("ok")


if __name__ == "__main__":
    main()
