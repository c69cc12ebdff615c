"""A change refused at its restart changes nothing (the project's "bad input changes nothing
else"): a paused room of the LAR with the tension LP and cables too weak for it (infeasible once
it sags, PD clips and goes on) is stepped to 0.5 s; set_controller ctc there has no last feasible
tensions to hold and no consistent initial accelerations, so it is refused with solver_failed
naming controller; get_scenario still shows pd, the steps after it go on (acked, not failed), the
refused command is not in the recording, and `mmsim run --replay` of the recording (the run
without it) gives a run.csv byte-identical to the live room's rows."""
import asyncio
import json
import os
import tempfile

from mmsim_harness import ROOT, Server, check, close, connect, hello, replay_rows, req, request


def weak_lar():
    scen = json.load(open(ROOT / "scenarios" / "lar-spatial.json"))
    robot = json.load(open(ROOT / "robots" / f"{scen['robot']}.json"))
    for c in robot["cables"]:
        c["tension_limits"] = [c["tension_limits"][0], 2000.0]
    scen["robot"] = robot
    scen["resolver"] = "feasible"
    scen["output_rate"] = 20
    return scen


async def session(srv):
    ws = await connect(srv)
    await hello(ws)
    await req(ws, {"type": "pause", "id": 1})
    await req(ws, {"type": "reset", "id": 2})          # t = 0, still paused: the same run every time
    await req(ws, {"type": "step", "id": 3, "dt": 0.5})
    e = await req(ws, {"type": "set_controller", "id": 4, "controller": {"law": "ctc", "omega_n": 2, "zeta": 1}},
                  expect="error")
    check(e["code"] == "solver_failed" and e["field"] == "controller"
          and "no consistent initial accelerations" in e["message"], f"the refused ctc: {e}")
    sc = await req(ws, {"type": "get_scenario", "id": 5}, expect="scenario")
    law = sc["scenario"].get("controller", {"law": "pd"})["law"]   # no controller: the scenario's default pd
    check(law == "pd", f"after the refusal: {sc['scenario'].get('controller')}")
    for k in range(4):
        r = await request(ws, {"type": "step", "id": 10 + k, "dt": 0.25})
        check(r["type"] == "ack", f"step {k} after the refusal: {r}")
    st = await req(ws, {"type": "get_state", "id": 20}, expect="state")
    check(not st["failed"] and abs(st["t"] - 1.5) < 1e-9, f"the room after the refusal: t {st['t']} failed {st['failed']}")
    await close(ws)
    return e


def main():
    with tempfile.TemporaryDirectory(prefix="mmsim-refused-") as tmp:
        rec, live = os.path.join(tmp, "room.jsonl"), os.path.join(tmp, "live.csv")
        srv = Server("--record", rec, "--record-csv", live, scenario=weak_lar())
        try:
            e = asyncio.run(session(srv))
            check(srv.alive(), "server died")
        finally:
            srv.stop()
        lines = [json.loads(x) for x in open(rec)]
        types = [x.get("type") for x in lines]
        check("set_controller" not in types, f"the refused command was recorded: {types}")
        _, a = replay_rows(rec, live, os.path.join(tmp, "replay"), timeout=300)
        check(len(a) > 20, f"only {len(a)} replayed rows")
        print(f"set_controller ctc refused at t = 0.5 s ({e['message'][:60]}...); the room stepped on to 1.5 s; "
              f"the replay of the recording without it: {len(a)} rows byte-identical to the live ones")
    print("ok")


if __name__ == "__main__":
    main()
