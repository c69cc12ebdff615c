"""Bad input gets an error with a stable code and the field named, and nothing else changes:
a table of bad messages sent by one client, while a second client keeps streaming at its rate
and sees no event; the first connection still works afterwards. A '\\' before a NUL byte
is refused as other bad escapes are. Fragmented messages are reassembled; more than 64 KiB
(in one frame or in fragments) gets too_large and close 1009.
The watcher's rate is by the server's time, not this process's clock (the machine may be
loaded): 15..33 frames per simulated second (its 30 Hz, at least half, no more), and a frame
in every half second of the server's clock (the frames' wall_time)."""
import asyncio
import json

import websockets

from mmsim_harness import Server, Validator, check, connect, hello, recv, request, sim_rate, states, wait_for

V = Validator()
G = {"type": "set_gains", "stage": "micro", "kp": [1e5, 1e5, 1e5], "kd": [1e7, 1e7, 1e7]}


def gains(**over):
    return json.dumps(dict(G, **over))


# (raw text, expected code, expected field or None, request id in the text or None)
CASES = [
    ("{", "bad_json", None, None),
    ("not json at all", "bad_json", None, None),
    ("[1, 2, 3]", "bad_json", None, None),
    ('"a string"', "bad_json", None, None),
    ('{"type": "ping"} {"type": "ping"}', "bad_json", None, None),
    ("{}", "bad_type", "type", None),
    ('{"type": 42, "id": 1}', "bad_type", "type", 1),
    ('{"type": "explode", "id": 2}', "bad_type", "type", 2),
    ('{"type": "state", "id": 3}', "bad_type", "type", 3),
    ('{"type": "ping", "id": 4, "extra": true}', "unknown_field", "extra", 4),
    (gains(id=5, kp=[1, 2]), "bad_field", "kp", 5),
    (gains(id=6, kp=["1e5", 1, 1]), "bad_field", "kp[0]", 6),
    (gains(id=7).replace('"kd": [10000000.0', '"kd": [NaN'), "not_finite", "kd[0]", None),   # malformed JSON: no id to echo
    (gains(id=8, kp=[1, "Infinity", 1]), "not_finite", "kp[1]", 8),
    (gains(id=9).replace("100000.0]", "1e999]", 1), "not_finite", "kp[2]", 9),
    (gains(id=10, kp=[1, -5, 1]), "out_of_range", "kp[1]", 10),
    (gains(id=11, kd=[1, 1, 1e12]), "out_of_range", "kd[2]", 11),
    (gains(id=12, stage="nano"), "out_of_range", "stage", 12),
    (gains(id=13, stage=None), "bad_field", "stage", 13),
    ('{"type": "set_gains", "id": 14, "stage": "micro", "kp": [1, 1, 1]}', "bad_field", "kd", 14),
    ('{"type": "disturbance", "id": 15, "target": "micro", "kind": "step", "F": [2e5, 0, 0]}',
     "out_of_range", "F[0]", 15),
    ('{"type": "disturbance", "id": 16, "target": "micro", "kind": "tornado", "F": [1, 0, 0]}',
     "out_of_range", "kind", 16),
    ('{"type": "disturbance", "id": 17, "target": "micro", "kind": "pulse", "F": [1, 0, 0]}',
     "bad_field", "duration", 17),
    ('{"type": "disturbance", "id": 18, "target": "micro", "kind": "step", "F": [1, 0, 0], "freq_hz": 1}',
     "unknown_field", "freq_hz", 18),
    ('{"type": "disturbance", "id": 19, "target": "moon", "kind": "step", "F": [1, 0, 0]}',
     "out_of_range", "target", 19),
    ('{"type": "subscribe", "id": 20, "rate_hz": 0}', "out_of_range", "rate_hz", 20),
    ('{"type": "subscribe", "id": 21, "rate_hz": 500}', "out_of_range", "rate_hz", 21),
    ('{"type": "subscribe", "id": 22, "rate_hz": "fast"}', "bad_field", "rate_hz", 22),
    ('{"type": "subscribe", "id": 23, "rate_hz": 30, "fields": ["wind"]}', "out_of_range", "fields[0]", 23),
    ('{"type": "step", "id": 24, "n": 1}', "not_paused", None, 24),
    ('{"type": "step", "id": 25, "n": 1, "dt": 0.1}', "bad_field", "dt", 25),
    ('{"type": "set_time_scale", "id": 26, "time_scale": -1}', "out_of_range", "time_scale", 26),
    ('{"type": "set_trajectory", "id": 27, "waypoints": [{"t": 1, "macro": {"x": 0, "y": 0, "phi_deg": 0}},'
     ' {"t": 1, "macro": {"x": 0, "y": 0, "phi_deg": 0}}]}', "out_of_range", "waypoints[1].t", 27),
    ('{"type": "set_trajectory", "id": 28, "waypoints": [{"t": 0, "macro": {"x": 0, "y": 0}}]}',
     "bad_field", "waypoints[0].macro.phi_deg", 28),
    ('{"type": "set_resolver", "id": 29, "resolver": "magic"}', "out_of_range", "resolver", 29),
    ('{"type": "ping", "id": {"a": 1}}', "bad_field", "id", None),
    ('{"type": "ping", "id": "' + "x" * 65 + '"}', "bad_field", "id", None),
]


async def main_async(srv):
    a, b = await connect(srv), await connect(srv)
    await hello(a)
    await hello(b)
    check(len(CASES) >= 20, "fewer than 20 bad inputs")
    # b only watches, at 30 Hz, for the whole run
    b_seen = []
    b_task = asyncio.ensure_future(states(b, 6.0, b_seen))
    await asyncio.sleep(0.3)
    t_start = asyncio.get_event_loop().time()
    for text, code, field, rid in CASES:
        await a.send(text)
        err = await wait_for(a, lambda m: m["type"] in ("error", "ack", "event"), 5)
        V.validate(err)
        check(err["type"] == "error", f"{text[:60]}: got {err}")
        check(err["code"] == code, f"{text[:60]}: code {err['code']} (want {code}): {err['message']}")
        if field is not None:
            check(err.get("field") == field, f"{text[:60]}: field {err.get('field')} (want {field})")
            check(field in err["message"], f"{text[:60]}: message does not name {field}: {err['message']}")
        check(err.get("id") == rid, f"{text[:60]}: id {err.get('id')} (want {rid})")
    # a binary frame
    await a.send(b'{"type": "ping"}')
    err = await wait_for(a, lambda m: m["type"] == "error", 5)
    check(err["code"] == "bad_json", f"binary frame: {err}")
    # a '\\' before a NUL byte or a byte that is not ASCII, in a text frame (valid UTF-8): refused
    # naming the member and the byte; the message is valid UTF-8 itself (the client reads it)
    for text, says in (('{"type": "ping", "id": "a\\\x00b"}', "a NUL byte after '\\'"),
                       ('{"type": "ping", "i\\\x00d": 1}', "a NUL byte after '\\' in a key"),
                       ('{"type": "ping", "id": "a\\\u00e9"}', "the byte 0xc3 is not an escape")):
        await a.send(text)
        err = await wait_for(a, lambda m: m["type"] in ("error", "ack", "event"), 5)
        V.validate(err)
        check(err["type"] == "error" and err["code"] == "bad_json", f"{text!r}: {err}")
        check(says in err["message"], f"{text!r}: message does not say {says!r}: {err['message']}")
        if '"id": "a' in text:
            check(err.get("field") == "id" and err["message"].startswith("id"), f"{text!r}: field {err.get('field')}")
    print(f"{len(CASES) + 4} bad inputs rejected in {asyncio.get_event_loop().time() - t_start:.2f} s")

    # a valid command sent in fragments is reassembled
    msg = json.dumps({"type": "ping", "id": "frag", "pad": None})[:-len(', "pad": null}')] + "}"
    pieces = [msg[i:i + 5] for i in range(0, len(msg), 5)]
    await a.send(iter(pieces))
    r = await wait_for(a, lambda m: m.get("id") == "frag", 5)
    check(r["type"] == "ack", f"fragmented ping: {r}")
    big_ok = json.dumps({"type": "ping", "id": "big"}) + " " * 60000    # < 64 KiB in 16 fragments
    await a.send(iter([big_ok[i:i + 4000] for i in range(0, len(big_ok), 4000)]))
    r = await wait_for(a, lambda m: m.get("id") == "big", 5)
    check(r["type"] == "ack", f"60 kB fragmented ping: {r}")
    await a.send(big_ok.replace('"big"', '"big1"'))                    # the same in one frame
    r = await wait_for(a, lambda m: m.get("id") == "big1", 5)
    check(r["type"] == "ack", f"60 kB ping in one frame: {r}")

    # the first connection still works, nothing changed, b kept streaming
    r = await request(a, {"type": "ping", "id": "after"})
    check(r["type"] == "ack", f"ping after the bad inputs: {r}")
    st = await request(a, {"type": "get_state", "id": "s"})
    check(not st["paused"] and not st["failed"], "simulation paused or failed")
    frames = await b_task
    for m in b_seen:
        V.validate(m)
    events = [m for m in b_seen if m["type"] != "state"]
    check(not events, f"the watcher got {events[:3]}")
    # by the server's time, not this process's clock: frames per simulated second (its 30 Hz,
    # at least half), and a frame in every half second of the server's clock (the frames'
    # wall_time): a bad input that stalled the server for a second fails it
    rate = sim_rate(frames)
    w = [m["wall_time"] for _, m in frames]
    full = {int(2 * x) for x in w}
    empty = [k / 2 - w[0] for k in range(int(2 * w[0]) + 1, int(2 * w[-1])) if k not in full]
    print(f"watcher: {len(frames)} frames, {rate:.2f} per simulated s during the bad inputs")
    check(15 <= rate <= 33, f"watcher: {rate:.2f} frames per simulated s, not 30 (at least half)")
    check(not empty, f"watcher: no frame in the half second(s) from {empty} s")

    # oversize: one frame, then fragments; error too_large, then close 1009
    for how in ("frame", "fragments"):
        c = await connect(srv)
        await hello(c)
        big = '{"type": "ping", "pad": "' + "x" * 70000 + '"}'
        if how == "frame":
            await c.send(big)
        else:
            await c.send(iter([big[i:i + 8192] for i in range(0, len(big), 8192)]))
        got = []
        try:
            while True:
                got.append(await recv(c, 5))
        except websockets.ConnectionClosed:
            pass
        errs = [m for m in got if m["type"] == "error"]
        check(errs and errs[0]["code"] == "too_large", f"oversize {how}: {errs}")
        check(c.close_code == 1009, f"oversize {how}: closed with {c.close_code}")
    r = await request(a, {"type": "ping", "id": "last"})
    check(r["type"] == "ack", "first client broken by the oversize ones")
    await a.close()
    await b.close()


def main():
    with Server() as srv:
        asyncio.run(main_async(srv))
        check(srv.alive(), "server died")
    print("ok")


if __name__ == "__main__":
    main()
