"""set_resolver end to end on the paper scenario, whose pseudo-inverse asks cables to push
nearly all the time: frames carry cables.infeasible; after set_resolver feasible the push flags
are all false within two frames (and infeasible stays false), with event resolver_changed and
the ack; hello of a new client says feasible; reset restores pinv (event resolver_changed) and
the push flags come back."""
import asyncio

from mmsim_harness import Server, Validator, check, close, connect, hello, request, states, wait_for

V = Validator()


def pushing(m):
    return any(m["cables"]["push"])


async def main_async(srv):
    ws = await connect(srv)
    h = await hello(ws)
    check(h["resolver"] == "pinv", f"hello.resolver {h['resolver']}")
    await request(ws, {"type": "subscribe", "id": 1, "rate_hz": 30, "fields": ["cables"]})
    fr = await states(ws, 0.5)
    for _, m in fr:
        V.validate(m)
        check("infeasible" in m["cables"], "state frames lack cables.infeasible")
    check(sum(pushing(m) for _, m in fr) >= 0.8 * len(fr), "pinv does not push in the paper run?")
    seen = []
    r = await request(ws, {"type": "set_resolver", "id": 2, "resolver": "feasible"}, seen=seen)
    check(r["type"] == "ack", f"set_resolver feasible: {r}")
    after = []
    while len(after) < 12:
        m = await wait_for(ws, lambda m: m["type"] in ("state", "event"), 5, seen)
        if m["type"] == "state":
            after.append(m)
    ev = [m for m in seen if m["type"] == "event" and m["event"] == "resolver_changed"]
    check(ev and ev[0]["resolver"] == "feasible", f"resolver_changed {ev}")
    flags = [pushing(m) for m in after]
    print(f"push in the frames after set_resolver feasible: {['P' if f else '.' for f in flags]}")
    check(not any(flags[2:]), f"push flags still set after two frames: {flags}")
    check(not any(m["cables"]["infeasible"] for m in after), "infeasible with the paper's load")
    check(all(min(m["cables"]["tension"]) > 0 for m in after[2:]), "a cable pushes with feasible")
    other = await connect(srv)
    check((await hello(other))["resolver"] == "feasible", "hello of a new client is not feasible")
    await close(other)
    seen = []
    await request(ws, {"type": "reset", "id": 3}, seen=seen)    # events come before the ack
    ev = [m for m in seen if m.get("event") == "resolver_changed"]
    check(ev[-1]["resolver"] == "pinv", f"reset announces {ev}")
    fr = await states(ws, 0.5)
    check(sum(pushing(m) for _, m in fr[2:]) >= 0.8 * len(fr[2:]), "pinv did not come back with reset")
    await close(ws)


def main():
    with Server() as srv:
        asyncio.run(main_async(srv))
        check(srv.alive(), "server died")
    print("ok")


if __name__ == "__main__":
    main()
