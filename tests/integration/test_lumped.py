"""The LAR on MoorDyn's lumped-mass tethers (issue 22) through the real binary and server: `mmsim
run` of scenarios/lar-lumped.json is deterministic (run.csv byte-identical twice) with the L0, T_B
and sag columns of the eight lumped tethers and the summary's cables and start groups; `mmsim
model --robot` relaxes each line (forces balance the weight, 21 nodes from A to B); a
lock-step room of the scenario sends each tether's 21 nodes as its shape in schema-valid frames
(and the hello names the model and N), and its recording replayed twice is byte-identical and
equal to the frames."""
import asyncio
import csv
import json
import math
import os
import subprocess
import tempfile

from mmsim_harness import replay_twice, req, rows_at_frames, step_state, ROOT, Server, Validator, check, close, connect, hello, mmsim_path, wait_for

V = Validator()
SC = ROOT / "scenarios" / "lar-lumped.json"


def run(args, timeout=300):
    p = subprocess.run([mmsim_path()] + args, capture_output=True, text=True, timeout=timeout, cwd=str(ROOT))
    check(p.returncode == 0, f"mmsim {' '.join(args)}: {p.returncode} {p.stderr}")
    return p


def cli_runs(tmp):
    outs = [os.path.join(tmp, f"run{k}") for k in range(2)]
    for o in outs:
        run(["run", "--scenario", str(SC), "--duration", "5", "--out", o])
    a, b = (open(os.path.join(o, "run.csv"), "rb").read() for o in outs)
    check(a == b, "two runs of lar-lumped differ")
    rows = list(csv.DictReader(open(os.path.join(outs[0], "run.csv"))))
    for k in range(8):
        check(all(f"{c}_{k}_m" in rows[0] for c in ("L0", "sag")) and f"T_B_{k}_N" in rows[0], f"columns of cable {k}")
    check(not any(f"L0_{k}_m" in rows[0] for k in range(8, 16)), "no lumped columns for the rigid CPM cables")
    for r in rows[::50]:
        for k in range(8):
            tA, tB, sag, L0 = (float(r[x]) for x in (f"tau{k}_N", f"T_B_{k}_N", f"sag_{k}_m", f"L0_{k}_m"))
            # the top segment carries the winch's tension plus about the weight of the line below it
            check(tA < tB < tA + 0.215 * 9.81 * L0, f"t {r['t_s']}: T_A {tA}, T_B {tB}")
            check(20 < sag < 150 and 1000 < L0 < 1060, f"t {r['t_s']}: sag {sag}, L0 {L0}")
    s = json.load(open(os.path.join(outs[0], "summary.json")))
    c, st = s["cables"], s["start"]
    check(s["status"] == "ok" and 20 < c["sag_max_m"] < 150 and c["slack_fraction"] == 0, f"cables {c}")
    check(len(st["offset_mm"]) == 2 and 1 < st["offset_mm"][0] < 1000, f"start {st}")
    print(f"lar-lumped: deterministic, sag max {c['sag_max_m']:.1f} m, T_B max {c['T_B_max_N']:.0f} N, "
          f"start offset {st['offset_mm'][0]:.1f} mm")


def cli_model(tmp):
    state = {"bodies": [{"p": [0, 0, 500], "q": [1, 0, 0, 0]}, {"p": [0, 0, 485], "q": [1, 0, 0, 0]}],
             "tau": [5000] * 8 + [800] * 8}
    path = os.path.join(tmp, "state.json")
    json.dump(state, open(path, "w"))
    o = json.loads(run(["model", "--robot", str(ROOT / "robots" / "lar-lumped.json"), "--state", path]).stdout)
    c_ = json.loads(run(["model", "--robot", str(ROOT / "robots" / "lar-catenary.json"), "--state", path]).stdout)
    for i, c in enumerate(o["cables"]):
        check(c["model"] == ("lumped" if i < 8 else "rigid"), f"cables[{i}].model {c['model']}")
        if i >= 8:
            continue
        w = 0.215 * 9.81
        s = [c["F_A"][k] + c["F_B"][k] + (w * c["L0"] if k == 2 else 0) for k in range(3)]
        check(max(abs(x) for x in s) < 1e-6 * c["T_A"], f"cables[{i}]: F_A + F_B + weight = {s}")
        check(abs(c["T_A"] - 5000) < 1e-6 and c["segments"] == 20 and len(c["shape"]) == 21, f"cables[{i}] T_A {c['T_A']}")
        check(math.dist(c["shape"][0], c["A"]) < 1e-9 and math.dist(c["shape"][-1], c["B"]) < 1e-9, f"cables[{i}] shape")
        fb, fc = c["F_B"], c_["cables"][i]["F_B"]
        check(math.dist(fb, fc) < 0.01 * math.hypot(*fc), f"cables[{i}]: F_B {fb} against the catenary's {fc}")
    print("mmsim model --robot lar-lumped: each relaxed line's forces balance its weight, T_A = tau, 21 nodes, "
          "F_B within 1 % of the catenary's for the same tau")


async def room_and_replay(srv, rec):
    ws = await connect(srv)
    await hello(ws)
    r = await req(ws, {"type": "create_room", "id": "cr", "scenario": "lar-lumped", "clock": "lockstep"})
    await req(ws, {"type": "join_room", "id": "j", "room": r["room"]})
    h = await wait_for(ws, lambda m: m["type"] == "hello", 30)
    V.validate(h)
    check([c.get("model") for c in h["robot"]["cables"]] == ["lumped"] * 8 + [None] * 8, "hello robot models")
    check(all(c["segments"] == 20 for c in h["robot"]["cables"][:8]), "hello segments")
    frames = [await step_state(ws, f"s{i}", 0.1, timeout=120) for i in range(1, 8)]
    for f in frames:
        cat = f["cables"]["catenary"]
        check([c["cable"] for c in cat] == list(range(8)) and all(c.get("model") == "lumped" for c in cat), "lumped entries")
        for c in cat:
            k = c["cable"]
            check(len(c["shape"]) == 21 and math.dist(c["shape"][0], f["cables"]["A"][k]) < 1e-9
                  and math.dist(c["shape"][-1], f["cables"]["B"][k]) < 1e-9, f"t {f['t']}: cable {k} shape from A to B")
            mid = c["shape"][10]
            chord_mid = [(a + b) / 2 for a, b in zip(f["cables"]["A"][k], f["cables"]["B"][k])]
            check(mid[2] < chord_mid[2] - 20 and c["sag"] > 20 and not c["slack"], f"t {f['t']}: cable {k} hangs below its chord")
    await req(ws, {"type": "close_room", "id": "x", "room": r["room"]})
    await close(ws)
    path = os.path.join(rec, r["room"] + ".jsonl")
    outs = replay_twice(path, rec, run, "lumped")
    rows, matched = rows_at_frames(os.path.join(outs[0], "run.csv"), frames)
    for f in matched:
        row = rows[round(f["t"], 9)]
        for c in f["cables"]["catenary"]:
            k = c["cable"]
            check(float(f"{float(row[f'T_B_{k}_N']):.9g}") == c["T_B"], f"replay t {f['t']}: T_B_{k} {row[f'T_B_{k}_N']} vs {c['T_B']}")
    print(f"a lock-step lumped room: {len(frames)} frames with 8 lines of 21 nodes (schema-valid); its recording replayed "
          f"twice is byte-identical and equal to the {len(matched)} frames it has rows for")


def main():
    with tempfile.TemporaryDirectory(prefix="mmsim-lump-") as tmp:
        cli_runs(tmp)
        cli_model(tmp)
    with tempfile.TemporaryDirectory(prefix="mmsim-lump-rec-") as rec, Server("--record", rec) as srv:
        asyncio.run(room_and_replay(srv, rec))
        check(srv.alive(), "server died")
    print("ok")


if __name__ == "__main__":
    main()
