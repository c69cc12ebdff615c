"""Commands do what they say, take effect at once and are broadcast as events: a step
disturbance moves the micro platform and the error recovers after it ends; set_gains changes
the response measurably; pause / step / resume / reset; time scale; trajectory; resolver;
clear_disturbances; the end of the run (restart and hold); a solver failure forced through the
protocol pauses with the last good state and reset brings it back. Every message is checked
against its schema."""
import asyncio
import sys

from mmsim_harness import (FAST_MICRO, STILL, Server, Validator, check, connect, hello, recv, sim_per_wall,
                           request, states, wait_for)

V = Validator()


class Watch:
    """A second client that records everything; events are looked up by name."""

    def __init__(self, ws):
        self.ws, self.seen, self.task, self.cursor = ws, [], None, 0

    async def run(self):
        try:
            while True:
                m = await recv(self.ws, 60)
                V.validate(m)
                self.seen.append(m)
        except Exception:
            return

    def start(self):
        self.task = asyncio.ensure_future(self.run())

    def events(self, name):
        return [m for m in self.seen if m["type"] == "event" and m["event"] == name]

    def mark(self):
        """later event() calls look only at what arrives from now on"""
        self.cursor = len(self.seen)

    async def event(self, name, timeout=5.0, **match):
        """the first matching event at or after the cursor; the cursor moves past it"""
        deadline = asyncio.get_event_loop().time() + timeout
        while asyncio.get_event_loop().time() < deadline:
            for i in range(self.cursor, len(self.seen)):
                m = self.seen[i]
                if m["type"] == "event" and m["event"] == name and \
                        all(m.get(k) == v for k, v in match.items()):
                    self.cursor = i + 1
                    return m
            await asyncio.sleep(0.02)
        check(False, f"watcher never saw event {name} {match}")


def err_x(frames):
    return [(m["t"], m["error"]["micro"]["x"]) for _, m in frames]


async def req(ws, msg, expect="ack", seen=None):
    r = await request(ws, msg, seen=seen)
    V.validate(r)
    check(r["type"] == expect, f"{msg['type']}: expected {expect}, got {r}")
    return r


async def disturbance_and_gains(srv):
    a, b = await connect(srv), await connect(srv)
    ha, _ = await hello(a), await hello(b)
    w = Watch(b)
    w.start()
    me = ha["client_id"]
    await req(a, {"type": "subscribe", "id": 1, "rate_hz": 60, "fields": ["error", "micro", "disturbance"]})
    calm = await states(a, 0.5)
    check(max(abs(x) for _, x in err_x(calm)) < 1e-6, "micro error not ~0 before the disturbance")

    # a 20 N step on the micro platform for 1 s: error rises to ~F/kp = 0.2 mm, then recovers
    r = await req(a, {"type": "disturbance", "id": 2, "target": "micro", "kind": "step",
                      "F": [20, 0, 0], "duration": 1.0})
    t_on = r["t"]
    added = await w.event("disturbance_added", source=me)
    check(added["disturbance"]["F"] == [20, 0, 0] and abs(added["disturbance"]["start"] - t_on) < 1e-9,
          f"disturbance_added {added}")
    await w.event("disturbance_started")
    frames = await states(a, 2.6)
    ex = err_x(frames)
    during = [abs(x) for t, x in ex if t_on < t <= t_on + 1.0]
    after = [abs(x) for t, x in ex if t > t_on + 2.0]
    peak = max(during)
    print(f"step 20 N on micro: peak |e_x| {peak:.3e} m, {abs(ex[-1][1]):.3e} m 1.5 s after it ended")
    check(1.5e-4 < peak < 3e-4, f"peak micro error {peak} not ~F/kp = 2e-4 m")
    check(after and max(after) < 0.1 * peak, f"error does not recover: {max(after) if after else None}")
    check(any(m["disturbance"]["F_d"][0] == 20 for t, m in [(f[0], f[1]) for f in frames]
              if t_on < m["t"] <= t_on + 1.0), "F_d does not show the 20 N")
    await w.event("disturbance_ended")

    # persistent step, then stiffer micro gains: the steady error drops 4x
    await req(a, {"type": "disturbance", "id": 3, "target": "micro", "kind": "step", "F": [20, 0, 0]})
    soft = err_x(await states(a, 1.5))[-1][1]
    g = {"type": "set_gains", "id": 4, "stage": "micro", "kp": [4e5] * 3, "kd": [2e4] * 3}
    await req(a, g)
    ev = await w.event("gains_changed", source=me)
    check(ev["stage"] == "micro" and ev["kp"] == [4e5] * 3 and ev["kd"] == [2e4] * 3, f"gains_changed {ev}")
    stiff = err_x(await states(a, 1.5))[-1][1]
    print(f"steady micro error with kp 1e5: {soft:.3e} m, with kp 4e5: {stiff:.3e} m")
    check(abs(soft + 2e-4) < 2e-5, f"steady error {soft} not -F/kp = -2e-4")
    check(abs(stiff) < 0.3 * abs(soft), f"set_gains did not change the response: {soft} -> {stiff}")

    await req(a, {"type": "clear_disturbances", "id": 5})
    await w.event("disturbances_cleared", source=me)
    fr = await states(a, 0.3)
    check(fr[-1][1]["disturbance"]["F_d"] == [0, 0, 0], "F_d not zero after clear_disturbances")
    # the watcher saw the commands' effects as events only; it never got acks
    check(not [m for m in w.seen if m["type"] in ("ack", "error")], "the watcher got replies")
    await a.close()
    await b.close()


async def pause_step_resume_reset(srv):
    a, b = await connect(srv), await connect(srv)
    ha, _ = await hello(a), await hello(b)
    w = Watch(b)
    w.start()
    me = ha["client_id"]
    await req(a, {"type": "subscribe", "id": 1, "rate_hz": 30, "fields": []})
    await states(a, 0.3)
    await req(a, {"type": "set_gains", "id": 2, "stage": "micro", "kp": [2e5] * 3, "kd": [2e4] * 3})
    # step refused while running
    r = await req(a, {"type": "step", "id": 3, "n": 1}, expect="error")
    check(r["code"] == "not_paused", f"step while running: {r}")
    r = await req(a, {"type": "pause", "id": 4})
    await w.event("paused", source=me, reason="command")
    fr = await states(a, 0.6)
    check(all(m["paused"] for _, m in fr[1:]), "frames while paused do not say paused")
    check(len(fr) >= 3, f"only {len(fr)} frames in 0.6 s while paused: frames stop")
    check(fr[-1][1]["t"] == fr[1][1]["t"] == r["t"], "t moves while paused")
    t0 = fr[-1][1]["t"]
    r = await req(a, {"type": "step", "id": 5, "n": 3})
    ev = await w.event("stepped", source=me)
    check(abs(r["t"] - (t0 + 0.1)) < 1e-9 and abs(ev["dt"] - 0.1) < 1e-9, f"step n=3 at 30 Hz: {r} {ev}")
    r = await req(a, {"type": "step", "id": 6, "dt": 0.25})
    check(abs(r["t"] - (t0 + 0.35)) < 1e-9, f"step dt=0.25: {r}")
    st = await request(a, {"type": "get_state", "id": 7})
    check(abs(st["t"] - (t0 + 0.35)) < 1e-9 and st["paused"], f"state after steps {st['t']}")
    await req(a, {"type": "resume", "id": 8})
    await w.event("resumed", source=me, reason="command")
    fr = await states(a, 1.0)
    rate = sim_per_wall(fr)     # against the server's own clock (the frames' wall_time)
    check(not fr[-1][1]["paused"] and abs(rate - 1) < 0.05, f"after resume sim runs at {rate}")
    check(fr[0][1]["t"] >= t0 + 0.35 - 1e-9, "resume went back in time")
    # reset: t back to 0, gains back to the scenario's (announced), still running
    w.mark()
    r = await req(a, {"type": "reset", "id": 9})
    check(r["t"] == 0, f"reset ack t {r['t']}")
    await w.event("reset", source=me, reason="command")
    ev = await w.event("gains_changed", source=me, stage="micro")
    check(ev["kp"] == FAST_MICRO["kp"], f"gains after reset {ev}")
    fr = await states(a, 0.5)
    check(fr[-1][1]["t"] < 0.7 and not fr[-1][1]["paused"], f"t {fr[-1][1]['t']} after reset")
    # time scale 2, then as fast as possible, then back to 1
    w.mark()
    await req(a, {"type": "set_time_scale", "id": 10, "time_scale": 2})
    ev = await w.event("time_scale_changed", source=me)
    check(ev["time_scale"] == 2, f"time_scale_changed {ev}")
    fr = await states(a, 1.5)
    rate = sim_per_wall(fr)
    per_wall_2 = (len(fr) - 1) / (fr[-1][1]["wall_time"] - fr[0][1]["wall_time"])
    print(f"time scale 2: {rate:.3f} sim s per wall s")
    check(abs(rate - 2) < 0.1, f"time scale 2 runs at {rate}")
    check(fr[-1][1]["time_scale"] == 2, "frames do not show the time scale")
    await req(a, {"type": "set_time_scale", "id": 11, "time_scale": 0})
    fr = await states(a, 1.5)
    rate = sim_per_wall(fr)
    per_wall_0 = (len(fr) - 1) / (fr[-1][1]["wall_time"] - fr[0][1]["wall_time"])
    print(f"time scale 0 (as fast as possible): {rate:.1f} sim s per wall s, {len(fr)} frames "
          f"({per_wall_0:.1f} per server second; {per_wall_2:.1f} at time scale 2)")
    check(rate > 3, f"as fast as possible is only {rate}x real time")
    # the frames keep their rate while the room runs as fast as it can: per second of the server's
    # clock, at least half of what the same client got at time scale 2 in this run
    check(len(fr) >= 3 and per_wall_0 >= 0.5 * per_wall_2,
          f"frames stall while running as fast as possible ({per_wall_0:.1f} against {per_wall_2:.1f} per server s)")
    await req(a, {"type": "set_time_scale", "id": 12, "time_scale": 1})
    await req(a, {"type": "reset", "id": 13})
    await a.close()
    await b.close()


async def trajectory_resolver(srv):
    a, b = await connect(srv), await connect(srv)
    ha, _ = await hello(a), await hello(b)
    w = Watch(b)
    w.start()
    me = ha["client_id"]
    await req(a, {"type": "subscribe", "id": 1, "rate_hz": 30, "fields": ["desired", "macro"]})
    r = await req(a, {"type": "set_trajectory", "id": 2, "relative": True, "waypoints": [
        {"t": 0, "macro": {"x": 0, "y": 0, "phi_deg": 0}},
        {"t": 1.5, "macro": {"x": 0.1, "y": -0.05, "phi_deg": 1}}]})
    ev = await w.event("trajectory_changed", source=me)
    # both numbers carry 9 significant digits (%.9g): 1.5 + t is exact to 5e-9 only
    check(abs(ev["waypoints"][1]["t"] - (r["t"] + 1.5)) < 1e-8, f"absolute times {ev['waypoints']}, ack {r}")
    check(ev["waypoints"][1]["micro"] == {"x": 0.1, "y": -0.05, "psi_deg": 1}, "micro defaults to macro")
    fr = await states(a, 2.0)
    d = fr[-1][1]["desired"]["macro"]
    check(abs(d["x"] - 0.1) < 1e-9 and abs(d["phi_deg"] - 1) < 1e-9, f"desired after the move {d}")
    check(abs(fr[-1][1]["macro"]["x"] - 0.1) < 0.01, f"macro x {fr[-1][1]['macro']['x']} does not follow")
    r = await req(a, {"type": "set_resolver", "id": 3, "resolver": "pinv"})
    await w.event("resolver_changed", source=me, resolver="pinv")
    r = await req(a, {"type": "set_resolver", "id": 4, "resolver": "feasible"})
    await w.event("resolver_changed", source=me, resolver="feasible")
    await a.close()
    await b.close()


async def solver_failure(srv):
    a, b = await connect(srv), await connect(srv)
    await hello(a)
    await hello(b)
    w = Watch(b)
    w.start()
    await req(a, {"type": "subscribe", "id": 1, "rate_hz": 30, "fields": ["micro"]})
    # 100 kN on a 500 kg platform held by 50 N cables: it leaves the workspace
    await req(a, {"type": "disturbance", "id": 2, "target": "micro", "kind": "step", "F": [1e5, 0, 0]})
    ev = await w.event("solver_error", timeout=5)
    # the generic simulator's message: where IDA stopped, and why (the micro left its workspace)
    check("IDA failed at t = " in ev["message"] and "micro left the workspace" in ev["message"], f"solver_error {ev}")
    await w.event("paused", reason="solver_failed")
    fr = await states(a, 0.5)     # the first ones may predate the failure: a was not read
    check(len(fr) > 8 and all(m["failed"] and m["paused"] and m["t"] == ev["t"] for _, m in fr[-5:]),
          "frames after the failure do not hold the last good state")
    # a client that joins after the failure learns it, and why, from its hello
    late = await connect(srv)
    hl = await hello(late)
    check(hl["failed"] and hl["run_state"] == "failed" and hl["pause_reason"] == "solver_failed"
          and hl["failure"] == ev["message"], f"late joiner's hello after a failure: {hl}")
    await late.close()
    r = await req(a, {"type": "resume", "id": 3}, expect="error")
    check(r["code"] == "solver_failed", f"resume after failure {r}")
    r = await req(a, {"type": "step", "id": 4, "n": 1}, expect="error")
    check(r["code"] == "solver_failed", f"step after failure {r}")
    await req(a, {"type": "reset", "id": 5})
    await w.event("resumed", reason="reset")
    fr = await states(a, 0.6)
    check(not fr[-1][1]["failed"] and not fr[-1][1]["paused"] and fr[-1][1]["t"] > 0.2,
          "reset did not bring the simulation back")
    # and new gains bring it back too: IDA restarts from the last good state with them (that
    # state flies out at ~50 m/s, so it may well fail again: either way it ran again)
    await req(a, {"type": "disturbance", "id": 6, "target": "micro", "kind": "step", "F": [1e5, 0, 0]})
    fail_ev = await w.event("solver_error", timeout=5)
    await w.event("paused", timeout=5, reason="solver_failed")
    await req(a, {"type": "clear_disturbances", "id": 7})
    w.mark()
    await req(a, {"type": "set_gains", "id": 8, "stage": "micro", **FAST_MICRO})
    await w.event("resumed", reason="gains_changed")
    fr = await states(a, 0.5)
    ran = any(not m["failed"] and not m["paused"] and m["t"] > fail_ev["t"] for _, m in fr)
    again = [m for m in w.seen[w.cursor:] if m["type"] == "event" and m["event"] == "solver_error"]
    check(ran or again, "set_gains did not bring the simulation back")
    await a.close()
    await b.close()


async def end_of_run(restart):
    scen = dict(STILL, duration=1.0, end="restart" if restart else "hold")
    with Server(scenario=scen) as srv:
        a = await connect(srv)
        h = await hello(a)
        check(h["scenario"]["end_mode"] == ("restart" if restart else "hold"), "hello end_mode")
        check(h["run_state"] == "running" and h["lap"] == 0 and h["failure"] is None, f"hello state {h}")
        # a user's gains survive the end of the run
        await req(a, {"type": "set_gains", "id": 0, "stage": "micro", **FAST_MICRO})
        seen = []
        fr = await states(a, 1.8, seen)
        for m in seen:
            V.validate(m)
        ts = [m["t"] for _, m in fr]
        check(max(ts) <= 1.0 + 1e-9, f"t went past the duration: {max(ts)}")
        ev = [m for m in seen if m["type"] == "event"]
        if restart:
            check(any(e["event"] == "end_of_run" and e["behaviour"] == "restart" and e["lap"] == 1
                      for e in ev), f"events {ev}")
            check(not any(e["event"] in ("reset", "gains_changed") for e in ev),
                  f"the restart announced a reset or changed gains: {ev}")
            check(ts[-1] < 0.9 and min(ts[len(ts) // 2:]) < 0.5, "run did not restart")
            check(not fr[-1][1]["paused"], "paused after a restart")
        else:
            check(any(e["event"] == "end_of_run" and e["behaviour"] == "hold" for e in ev), f"events {ev}")
            check(any(e["event"] == "paused" and e["reason"] == "end_of_run" for e in ev), f"events {ev}")
            check(fr[-1][1]["t"] == 1.0 and fr[-1][1]["paused"], f"hold: t {fr[-1][1]['t']}")
        # a late joiner learns the run state and sees the user's gains still in force
        late = await connect(srv)
        hl = await hello(late)
        check(hl["gains"]["micro"]["kp"] == FAST_MICRO["kp"], f"gains after the end of the run {hl['gains']}")
        # a restarting run may have begun another lap by the time the late joiner is in (a loaded
        # machine): its lap is at least the last end_of_run's that the first client heard
        laps = [e["lap"] for e in ev if e["event"] == "end_of_run"]
        lap_ok = hl["lap"] >= max(laps) >= 1 if restart else hl["lap"] == 1
        check(lap_ok and hl["run_state"] == ("running" if restart else "ended"),
              f"late hello lap {hl['lap']} (end_of_run laps heard {laps}), state {hl['run_state']}")
        check(restart or hl["pause_reason"] == "end_of_run", f"late hello {hl}")
        await late.close()
        if not restart:
            await req(a, {"type": "resume", "id": 1})
            fr = await states(a, 0.6)
            check(fr[-1][1]["t"] > 1.3 and not fr[-1][1]["paused"], "resume after hold does not go on")
        await a.close()
    print(f"end of run ({'restart' if restart else 'hold'}) ok")


def main():
    with Server(scenario=dict(STILL, gains={"micro": FAST_MICRO})) as srv:
        asyncio.run(disturbance_and_gains(srv))
        print("disturbance and gains ok")
        asyncio.run(pause_step_resume_reset(srv))
        print("pause, step, resume, reset, time scale ok")
        asyncio.run(trajectory_resolver(srv))
        print("trajectory and resolver ok")
        asyncio.run(solver_failure(srv))
        print("solver failure and recovery ok")
        check(srv.alive(), "server died")
    asyncio.run(end_of_run(True))
    asyncio.run(end_of_run(False))
    print("ok")


if __name__ == "__main__":
    main()
