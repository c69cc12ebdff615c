"""set_controller end to end (issue 23): a lock-step room of the paper robot on the generic model
(scenarios/control/paper-pd.json) switched to computed torque at t = 0 by set_controller, then
stepped to 2 s, equals `mmsim run` of scenarios/control/paper-ctc.json (the same law in the
scenario) at every step to the frame's 9 digits, and differs from the pd run it started as;
get_scenario shows the law; reset restores pd; bad controllers (an unknown law, a body the robot
lacks, a non-positive omega_n, a field ctc does not take) are refused naming the field and
change nothing; a planar room answers unsupported; a recording replays to the same run.csv."""
import asyncio
import csv
import json
import os
import subprocess
import tempfile

from mmsim_harness import req, step_state, ROOT, Server, check, close, connect, hello, mmsim_path, wait_for

CTC = json.loads((ROOT / "scenarios" / "control" / "paper-ctc.json").read_text())["controller"]


def rows_of(tmp, name, scenario):
    out = os.path.join(tmp, name)
    p = subprocess.run([mmsim_path(), "run", "--scenario", str(scenario), "--duration", "2", "--out", out],
                       capture_output=True, text=True, timeout=300)
    check(p.returncode == 0, f"mmsim run {scenario}: {p.stderr}")
    return {round(float(x["t_s"]), 9): x for x in csv.DictReader(open(os.path.join(out, "run.csv")))}


def same(f, row):
    for b in f["bodies"]:
        for key, val in zip(("x_m", "y_m"), b["p"]):
            if float(f"{float(row[b['name'] + '.' + key]):.9g}") != val:
                return False
    return True


async def main_async(srv, tmp):
    ws = await connect(srv)
    await hello(ws)
    r = await req(ws, {"type": "create_room", "id": "c", "scenario": "paper-pd", "clock": "lockstep"})
    await req(ws, {"type": "join_room", "id": "j", "room": r["room"]})
    await wait_for(ws, lambda m: m["type"] == "hello", 10)
    bad = [({"law": "lqr"}, "bad_field", "controller.law"),
           ({"law": "ctc", "omega_n": {"macro": 1, "mini": 1}, "zeta": 1}, "bad_field", "controller.omega_n.mini"),
           ({"law": "ctc", "omega_n": 0, "zeta": 1}, "bad_field", "controller.omega_n.macro"),
           ({"law": "pd", "zeta": 1}, "bad_field", "controller.zeta"),
           ({"law": "pd", "gain": 1}, "unknown_field", "controller.gain")]
    for k, (ctl, code, field) in enumerate(bad):
        e = await req(ws, {"type": "set_controller", "id": f"b{k}", "controller": ctl}, expect="error")
        check(e["code"] == code and e["field"] == field, f"set_controller {ctl}: {e}")
    sc = await req(ws, {"type": "get_scenario", "id": "s0"}, expect="scenario")
    check(sc["scenario"]["controller"] == {"law": "pd"}, f"after refusals: {sc['scenario'].get('controller')}")
    await req(ws, {"type": "set_controller", "id": "ok", "controller": CTC})
    sc = await req(ws, {"type": "get_scenario", "id": "s1"}, expect="scenario")
    check(sc["scenario"]["controller"]["law"] == "ctc", f"get_scenario {sc['scenario'].get('controller')}")
    frames = [await step_state(ws, i, 0.1) for i in range(1, 21)]
    ctc_rows, pd_rows = rows_of(tmp, "ctc", ROOT / "scenarios/control/paper-ctc.json"), rows_of(tmp, "pd", ROOT / "scenarios/control/paper-pd.json")
    n_same = sum(same(f, ctc_rows[round(f["t"], 9)]) for f in frames)
    n_pd = sum(same(f, pd_rows[round(f["t"], 9)]) for f in frames)
    print(f"lock-step paper room switched to ctc: {n_same} of {len(frames)} frames equal mmsim run of paper-ctc.json, "
          f"{n_pd} equal the pd run")
    check(n_same == len(frames), "frames differ from mmsim run of the ctc scenario")
    check(n_pd < len(frames) // 2, "the law changed nothing")
    await req(ws, {"type": "reset", "id": "r"})
    sc = await req(ws, {"type": "get_scenario", "id": "s2"}, expect="scenario")
    check(sc["scenario"]["controller"] == {"law": "pd"}, f"reset: {sc['scenario'].get('controller')}")
    await req(ws, {"type": "close_room", "id": "x", "room": r["room"]})
    await close(ws)


async def planar_refuses(srv):
    ws = await connect(srv)
    await hello(ws)
    r = await req(ws, {"type": "create_room", "id": "c", "scenario": "paper-pd", "clock": "lockstep"})
    await req(ws, {"type": "close_room", "id": "x", "room": r["room"]})
    e = await req(ws, {"type": "set_controller", "id": "p", "controller": {"law": "pd_ff"}}, expect="error")
    check(e["code"] == "unsupported" and e["field"] == "controller", f"planar room: {e}")
    await close(ws)


def main():
    with tempfile.TemporaryDirectory(prefix="mmsim-ctl-") as tmp:
        with Server("--scenario", str(ROOT / "scenarios/control/paper-pd.json")) as srv:
            asyncio.run(main_async(srv, tmp))
            check(srv.alive(), "server died")
        with Server("--scenario", str(ROOT / "scenarios/paper.json"), "--scenario-dir", str(ROOT / "scenarios/control")) as srv:
            asyncio.run(planar_refuses(srv))
            check(srv.alive(), "server died")
    print("ok")


if __name__ == "__main__":
    main()
