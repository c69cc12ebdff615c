"""The wind served live (issue 22): a lock-step room of scenarios/lar-wind.json stepped by 0.5 s
shows on the LCM the external force 1/2 rho cd A |u| u of the frame's own state, u = the
scenario's wind (mean plus its gust sines, computed here from the file) minus the LCM's
velocity, and none on the CPM (no drag); a live `disturbance` of kind wind adds its velocity
to the field from then on; bad wind commands are refused naming the field and change nothing;
get_scenario shows the live wind with the scenario's."""
import asyncio
import json
import math

from mmsim_harness import req, ROOT, Server, Validator, check, connect, hello, wait_for

V = Validator()
WIND = json.loads((ROOT / "scenarios" / "lar-wind.json").read_text())
C = 0.5 * 1.225 * 0.5 * 311.0   # the LCM's aerostat in robots/lar-spatial.json


async def step(ws, i, dt):
    await ws.send(json.dumps({"type": "step", "id": i, "dt": dt}))
    ack = await wait_for(ws, lambda m: m.get("id") == i, 60)
    check(ack["type"] == "ack", f"step {i}: {ack}")
    st = await wait_for(ws, lambda m: m.get("id") == i and m["type"] == "state", 60)
    V.validate(st)
    return st


def scenario_wind(t):
    w = WIND["disturbances"][0]
    U = list(w["velocity"])
    for j, ax in enumerate("xyz"):
        g = w.get("gust", {}).get(ax)
        if g:
            U[j] += sum(a * math.sin(2 * math.pi * f * (t - w["start"]) + p) for f, a, p in zip(g["f_hz"], g["amp"], g["phase"]))
    return U


def check_drag(st, extra):
    U = [a + b for a, b in zip(scenario_wind(st["t"]), extra)]
    lcm = st["bodies"][0]
    u = [U[k] - lcm["v"][k] for k in range(3)]
    n = math.sqrt(sum(x * x for x in u))
    F = st["disturbance"]["F_ext"]
    for k in range(3):
        want = C * n * u[k]
        check(abs(F[0][k] - want) <= 1e-6 * C * n * n + 1e-3, f"t = {st['t']}: LCM F_ext[{k}] {F[0][k]}, drag by hand {want}")
    check(F[0][3:] == [0, 0, 0] and F[1] == [0] * 6, f"t = {st['t']}: moments or CPM force {F}")
    return F[0]


async def main_async(srv):
    ws = await connect(srv)
    await hello(ws)
    r = await req(ws, {"type": "create_room", "id": "c", "scenario": "lar-wind", "clock": "lockstep"})
    await req(ws, {"type": "join_room", "id": "j", "room": r["room"]})
    await wait_for(ws, lambda m: m["type"] == "hello", 10)
    seen = []
    for i in range(1, 5):
        seen.append(check_drag(await step(ws, i, 0.5), [0, 0, 0]))
    check(all(f[0] > 5e3 for f in seen), f"the 10 m/s wind pushes the LCM along +x: {[f[0] for f in seen]}")
    bad = [({"type": "disturbance", "kind": "wind"}, "bad_field", "velocity"),
           ({"type": "disturbance", "kind": "wind", "velocity": [1, 0, 0], "target": "macro"}, "unknown_field", "target"),
           ({"type": "disturbance", "kind": "wind", "velocity": [1e3, 0, 0]}, "out_of_range", "velocity[0]"),
           ({"type": "disturbance", "kind": "wind", "velocity": [1, 0, 0], "shear": {"z_ref": -5, "alpha": 0.1}},
            "out_of_range", "shear.z_ref")]
    for k, (msg, code, field) in enumerate(bad):
        e = await req(ws, dict(msg, id=f"b{k}"), expect="error")
        check(e["code"] == code and e["field"] == field and field in e["message"], f"{msg}: {e}")
    sc = await req(ws, {"type": "get_scenario", "id": "g0"}, expect="scenario")
    check([d["kind"] for d in sc["scenario"]["disturbances"]] == ["wind"], "the bad winds changed nothing")
    await req(ws, {"type": "disturbance", "id": "w", "kind": "wind", "velocity": [0, 5, 0]})
    for i in range(5, 9):
        f = check_drag(await step(ws, i, 0.5), [0, 5, 0])
        check(f[1] > 100, f"the live 5 m/s along y pushes the LCM along +y: {f}")
    sc = await req(ws, {"type": "get_scenario", "id": "g1"}, expect="scenario")
    winds = [d for d in sc["scenario"]["disturbances"] if d["kind"] == "wind"]
    check(len(winds) == 2 and winds[1]["velocity"] == [0, 5, 0], f"get_scenario winds {winds}")
    print("lock-step lar-wind room: 8 frames whose LCM force is the drag of their state by hand (scenario wind, then "
          "plus a live 5 m/s along y); 4 bad wind commands refused by field, changing nothing")


def main():
    with Server("--scenario", str(ROOT / "scenarios" / "lar-spatial.json")) as srv:
        asyncio.run(main_async(srv))
        check(srv.alive(), "server died")
    print("ok")


if __name__ == "__main__":
    main()
