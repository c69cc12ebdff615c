"""The websocket probe, per Autobahn family (1 framing, 2 pings, 3 reserved bits, 4 opcodes,
5 fragmentation, 6 UTF-8, 7 close, 9 limits), each case from a raw socket: the server's answer
(its reply, its close code, or that it dropped the TCP connection where libwebsockets does so,
see protocol/README.md), while a watching client keeps its rate and hears of no change.
Unmasked client frames are a documented deviation (libwebsockets 4.1 accepts them) and are
not asserted here."""
import json
import struct
import time

from mmsim_harness import STILL, Server, check
from probe import Cases
from wsraw import RawWs, close_payload, frame

PING = b'{"type":"ping","id":1}'


def client(port):
    ws = RawWs(port)
    msgs = ws.messages(0.3)
    check(msgs and json.loads(msgs[0])["type"] == "hello", f"no hello: {msgs[:1]}")
    return ws


def replies(ws, seconds=2.0):
    """the non-state messages the server sends within seconds, as dicts"""
    out = []
    for m in ws.messages(seconds):
        d = json.loads(m)
        if d["type"] != "state":
            out.append(d)
    return out


def reply_case(port, data, want_type, want_code=None, want_id=1, bytewise=False):
    """data gets one reply of want_type (and error code), the connection stays open; bytewise
    sends it one byte per write"""
    def fn():
        ws = client(port)
        for i in range(len(data)) if bytewise else [None]:
            ws.send(data if i is None else data[i:i + 1])
        got = []
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline and not got:
            got = replies(ws, 0.5)
        check(got, f"no reply to {data[:40]!r}")
        r = got[0]
        check(r["type"] == want_type and (want_code is None or r.get("code") == want_code),
              f"reply to {data[:40]!r}: {r}")
        if want_id is not None:
            check(r.get("id") == want_id, f"reply to {data[:40]!r} without its id: {r}")
        o = ws.outcome(0.3)
        check(o[0] == "open", f"{data[:40]!r}: the connection ended: {o}")
        ws.send(frame(8, close_payload(1000)))
        check(ws.outcome(3)[:2] == ("close", 1000), "no close echo")
        ws.close()
    return fn


def close_case(port, data, want_code, want_reason=None, pre=None):
    """data makes the server close with want_code (None: a close frame without a code,
    "drop": the TCP connection ends without a close frame)"""
    def fn():
        ws = client(port)
        ws.send(data)
        kind, code, reason = ws.outcome(5)
        if want_code == "drop":
            check(kind == "drop", f"{data[:40]!r}: {kind} {code} {reason!r}, want a dropped connection")
        else:
            check(kind == "close" and code == want_code,
                  f"{data[:40]!r}: {kind} {code} {reason!r}, want close {want_code}")
            if want_reason is not None:
                check(reason == want_reason, f"{data[:40]!r}: close reason {reason!r}")
        ws.close()
    return fn


def pong_case(port, pings, want_last, together=True):
    """pings (sent in one write, or each after the previous pong) get pongs, the last one
    echoing want_last (together: libwebsockets answers the first of pings that arrive while
    a pong is pending, and drops the others)"""
    def fn():
        ws = client(port)
        if not together:
            for ping in pings[:-1]:
                pong_case_one(ws, ping)
            pings[:] = pings[-1:]
        ws.send(b"".join(pings))
        deadline, pongs = time.monotonic() + 3, []
        while time.monotonic() < deadline and (not pongs or pongs[-1] != want_last):
            try:
                f = ws._frame(deadline)
            except TimeoutError:
                break
            check(f is not None and f[0] != 8, f"connection ended after pings: {f}")
            if f[0] == 10:
                pongs.append(f[1])
        check(pongs and pongs[-1] == want_last, f"pongs {[p[:10] for p in pongs]}")
        ws.close()
    return fn


def pong_case_one(ws, ping):
    ws.send(ping)
    deadline = time.monotonic() + 3
    while True:
        f = ws._frame(deadline)
        check(f is not None and f[0] != 8, f"connection ended after a ping: {f}")
        if f[0] == 10:
            return


def silent_case(port, data):
    """data gets no answer and the connection stays open (an unsolicited pong)"""
    def fn():
        ws = client(port)
        ws.send(data)
        check(not replies(ws, 0.5), f"{data[:20]!r} got a reply")
        check(ws.outcome(0.2)[0] == "open", f"{data[:20]!r} ended the connection")
        ws.close()
    return fn


def families(p):
    jtext = lambda s: b'{"type":"ping","id":"' + s + b'"}'
    return [
        # 1: framing; any text is read as a command
        ("1 framing", "empty text", reply_case(p, frame(1, b""), "error", "bad_json", None)),
        ("1 framing", "125 bytes", reply_case(p, frame(1, PING + b" " * (125 - len(PING))), "ack")),
        ("1 framing", "126 bytes (16-bit length)", reply_case(p, frame(1, PING + b" " * (126 - len(PING))), "ack")),
        ("1 framing", "65535 bytes", reply_case(p, frame(1, PING + b" " * (65535 - len(PING))), "ack")),
        ("1 framing", "64-bit length", reply_case(p, frame(1, PING + b" " * (65536 - len(PING))), "ack")),
        ("1 framing", "binary", reply_case(p, frame(2, PING), "error", "bad_json", None)),
        ("1 framing", "in 1-byte writes", reply_case(p, frame(1, PING), "ack", bytewise=True)),
        # 2: pings and pongs
        ("2 pings", "empty ping", pong_case(p, [frame(9)], b"")),
        ("2 pings", "125-byte ping", pong_case(p, [frame(9, b"\xfe" * 125)], b"\xfe" * 125)),
        ("2 pings", "126-byte ping", close_case(p, frame(9, b"x" * 126), "drop")),
        ("2 pings", "fragmented ping", close_case(p, frame(9, b"x", fin=False), 1002, b"frag ctl")),
        ("2 pings", "unsolicited pong", silent_case(p, frame(10, b"hi"))),
        ("2 pings", "10 pings, one by one", pong_case(p, [frame(9, b"%d" % i) for i in range(10)], b"9", False)),
        ("2 pings", "10 pings at once", pong_case(p, [frame(9, b"%d" % i) for i in range(10)], b"0")),
        # 3: reserved bits (no extension is negotiated)
        *[("3 reserved bits", f"rsv {r}", close_case(p, frame(1, PING, rsv=r), 1002, b"rsv bits")) for r in range(1, 8)],
        ("3 reserved bits", "rsv on a ping", close_case(p, frame(9, b"", rsv=4), 1002, b"rsv bits")),
        # 4: opcodes
        *[("4 opcodes", f"opcode {o}", close_case(p, frame(o, b""), 1002, b"bad opc")) for o in (3, 4, 5, 6, 7, 11, 12, 13, 14, 15)],
        # 5: fragmentation
        ("5 fragmentation", "two fragments", reply_case(p, frame(1, PING[:8], fin=False) + frame(0, PING[8:]), "ack")),
        ("5 fragmentation", "ping between fragments",
         reply_case(p, frame(1, PING[:8], fin=False) + frame(9, b"p") + frame(0, PING[8:]), "ack")),
        ("5 fragmentation", "empty first fragment", reply_case(p, frame(1, b"", fin=False) + frame(0, PING), "ack")),
        ("5 fragmentation", "empty fragments around",
         reply_case(p, frame(1, b"", fin=False) + frame(0, PING, fin=False) + frame(0, b""), "ack")),
        ("5 fragmentation", "only empty fragments",
         reply_case(p, frame(1, b"", fin=False) + frame(0, b""), "error", "bad_json", None)),
        ("5 fragmentation", "one byte per fragment",
         reply_case(p, b"".join(frame(1 if i == 0 else 0, PING[i:i + 1], fin=i == len(PING) - 1)
                                for i in range(len(PING))), "ack")),
        ("5 fragmentation", "continuation first", close_case(p, frame(0, PING), 1002, b"bad cont")),
        ("5 fragmentation", "text inside a message",
         close_case(p, frame(1, PING[:8], fin=False) + frame(1, PING), 1002, b"bad cont")),
        # 6: UTF-8
        ("6 utf-8", "valid multi-byte", reply_case(p, frame(1, jtext("\u03ba\u1f79\u03c3\U0001f600".encode())), "ack",
                                                  want_id="\u03ba\u1f79\u03c3\U0001f600")),
        ("6 utf-8", "valid, split inside a character",
         reply_case(p, frame(1, jtext(b"\xce")[:-2], fin=False) + frame(0, b"\xba\"}"), "ack", want_id="\u03ba")),
        ("6 utf-8", "overlong /", close_case(p, frame(1, jtext(b"\xc0\xaf")), 1007)),
        ("6 utf-8", "overlong 3-byte", close_case(p, frame(1, jtext(b"\xe0\x80\xaf")), 1007)),
        ("6 utf-8", "surrogate U+D800", close_case(p, frame(1, jtext(b"\xed\xa0\x80")), 1007)),
        ("6 utf-8", "past U+10FFFF", close_case(p, frame(1, jtext(b"\xf4\x90\x80\x80")), 1007)),
        ("6 utf-8", "cut short", close_case(p, frame(1, b"\xe2\x82"), 1007)),
        ("6 utf-8", "invalid across fragments", close_case(p, frame(1, b"\xce", fin=False) + frame(0, b"\xff"), 1007)),
        ("6 utf-8", "invalid in a binary message is fine", reply_case(p, frame(2, b"\xff"), "error", "bad_json", None)),
        # 7: close
        ("7 close", "empty close", close_case(p, frame(8), None)),
        ("7 close", "1000 with a reason", close_case(p, frame(8, close_payload(1000, b"bye")), 1000, b"bye")),
        ("7 close", "123-byte reason", close_case(p, frame(8, close_payload(1000, b"r" * 123)), 1000, b"r" * 123)),
        *[("7 close", f"code {c}", close_case(p, frame(8, close_payload(c)), c)) for c in (1001, 1003, 1007, 1011, 3000, 4999)],
        ("7 close", "one byte", close_case(p, frame(8, b"\x03"), 1002)),
        *[("7 close", f"code {c}", close_case(p, frame(8, close_payload(c)), 1002))
          for c in (0, 999, 1004, 1005, 1006, 1015, 1016, 2999, 5000, 65535)],
        ("7 close", "reason not UTF-8", close_case(p, frame(8, close_payload(1000, b"\xff")), 1002)),
        ("7 close", "text after the close", close_case(p, frame(8, close_payload(1000)) + frame(1, PING), 1000)),
        # 9: limits
        ("9 limits", "65536 bytes in 64-byte fragments",
         reply_case(p, b"".join(frame(1 if i == 0 else 0, (PING + b" " * (65536 - len(PING)))[i:i + 64],
                                      fin=i + 64 >= 65536) for i in range(0, 65536, 64)), "ack")),
        ("9 limits", "65537 bytes", close_case(p, frame(1, PING + b" " * (65537 - len(PING))), 1009)),
        ("9 limits", "65537 bytes in fragments",
         close_case(p, frame(1, PING, fin=False) + frame(0, b" " * 65536, fin=False), 1009)),
        ("9 limits", "a length of 2^62 announced", close_case(p, frame(1, b" " * 70000, length=1 << 62), 1009)),
        ("9 limits", "a length with bit 63 set", close_case(p, frame(1, b"", length=1 << 63 | 1, mask=False)[:10], "drop")),
    ]


def main():
    with Server(scenario=STILL) as srv:
        cases = Cases(srv)
        for family, name, fn in families(srv.port):
            cases.run(family, name, fn)
        cases.finish()
    print("ok")


if __name__ == "__main__":
    main()
