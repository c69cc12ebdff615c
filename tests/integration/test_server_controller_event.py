"""controller_changed (issue 23): set_controller announces the law to every client of the room.
A lock-step room of scenarios/lar-catenary.json with two clients: one sets {"law": "pd",
"cable_model": "robot"}; both get the event controller_changed (valid under
protocol/schema/event.json) with that object and the setter as source, once, before the ack;
a refused set_controller (an unknown cable_model) announces nothing."""
import asyncio
import json

from mmsim_harness import Server, Validator, check, close, connect, hello, wait_for

V = Validator()


async def main_async(srv):
    a, b = await connect(srv), await connect(srv)
    await hello(a)
    await hello(b)
    await a.send(json.dumps({"type": "create_room", "id": "c", "scenario": "lar-catenary", "clock": "lockstep"}))
    r = await wait_for(a, lambda m: m.get("id") == "c", 60)
    check(r["type"] == "ack", f"create_room: {r}")
    hs = []
    for ws in (a, b):
        await ws.send(json.dumps({"type": "join_room", "id": "j", "room": r["room"]}))
        j = await wait_for(ws, lambda m: m.get("id") == "j", 60)
        check(j["type"] == "ack", f"join_room: {j}")
        hs.append(await wait_for(ws, lambda m: m["type"] == "hello", 10))
    ha = hs[0]
    ctl = {"law": "pd", "cable_model": "robot"}
    seen_a, seen_b = [], []
    await a.send(json.dumps({"type": "set_controller", "id": "s", "controller": ctl}))
    ack = await wait_for(a, lambda m: m.get("id") == "s", 60, seen_a)
    check(ack["type"] == "ack", f"set_controller: {ack}")
    ev_a = [m for m in seen_a if m["type"] == "event" and m["event"] == "controller_changed"]
    check(len(ev_a) == 1, f"the setter's events: {[m.get('event') for m in seen_a if m['type'] == 'event']}")
    ev_b = await wait_for(b, lambda m: m["type"] == "event" and m["event"] == "controller_changed", 60)
    for ev in (ev_a[0], ev_b):
        V.validate(ev)
        check(ev["controller"] == ctl, f"controller_changed carries {ev['controller']}")
        check(ev["source"] == ha["client_id"], f"source {ev['source']}, the setter is {ha['client_id']}")
    print(f"controller_changed to both clients: {ev_b}")
    # a refusal changes nothing and announces nothing
    seen_a = []
    await a.send(json.dumps({"type": "set_controller", "id": "x", "controller": {"law": "pd", "cable_model": "sag"}}))
    e = await wait_for(a, lambda m: m.get("id") == "x", 60, seen_a)
    check(e["type"] == "error" and e["field"] == "controller.cable_model", f"bad cable_model: {e}")
    await a.send(json.dumps({"type": "get_scenario", "id": "g"}))
    sc = await wait_for(a, lambda m: m.get("id") == "g", 60, seen_a)
    check(sc["scenario"]["controller"] == ctl, f"get_scenario after the refusal: {sc['scenario'].get('controller')}")
    check(not [m for m in seen_a if m.get("event") == "controller_changed"], "a refused set_controller was announced")
    await close(a)
    await close(b)


def main():
    with Server() as srv:
        asyncio.run(main_async(srv))
    print("PASS")


if __name__ == "__main__":
    main()
