"""The LAR on elastic catenary tethers (issue 21) through the real binary and server: `mmsim run`
of scenarios/lar-catenary.json is deterministic (run.csv byte-identical twice) with the catenary
columns and summary groups, a rigid robot's run.csv has none; `mmsim model --robot` gives each
tether's solution (forces balance the weight, the shape runs from A to B); a lock-step room of
the scenario sends each tether's curve in its frames (schema-valid), and its recording replayed
by `mmsim run --replay` twice is byte-identical and equal to the frames, its summary with the
catenary groups; `--assert` and tune's constraints take the run keys cables.* and start.*[i]."""
import asyncio
import csv
import json
import math
import os
import subprocess
import tempfile

from mmsim_harness import replay_twice, req, step_state, ROOT, Server, Validator, check, close, connect, hello, mmsim_path, wait_for

V = Validator()
CAT = ROOT / "scenarios" / "lar-catenary.json"


def run(args, timeout=120):
    p = subprocess.run([mmsim_path()] + args, capture_output=True, text=True, timeout=timeout, cwd=str(ROOT))
    check(p.returncode == 0, f"mmsim {' '.join(args)}: {p.returncode} {p.stderr}")
    return p


def run_rc(args, timeout=120):
    return subprocess.run([mmsim_path()] + args, capture_output=True, text=True, timeout=timeout, cwd=str(ROOT))


def cli_asserts(tmp, s):
    """--assert takes the run keys cables.* and start.* (start's lists by index), as tune's
    constraints do; a key the run lacks or an index past the list fails the assertion; a list
    without an index, or a number with one, is bad usage"""
    sag, off, t15 = s["cables"]["sag_max_m"], s["start"]["offset_mm"][0], s["start"]["tau_N"][15]
    out = os.path.join(tmp, "asserts")
    base = ["run", "--scenario", str(CAT), "--out", out]
    run(base + ["--assert", f"cables.sag_max_m <= {sag * 1.001}", "--assert", f"start.offset_mm[0] < {off * 1.001}",
                "--assert", f"start.tau_N[15] >= {t15 * 0.999}", "--assert", "cables.slack_fraction == 0",
                "--assert", "cables.newton_iterations_max<=200"])
    p = run_rc(base + ["--assert", f"cables.sag_max_m <= {sag * 0.999}", "--assert", f"start.offset_mm[0] > {off * 1.001}"])
    check(p.returncode == 1 and f"cables.sag_max_m = {sag:.9g}" in p.stderr and f"start.offset_mm[0] = {off:.9g}" in p.stderr,
          f"failing run-key assertions: {p.returncode} {p.stderr}")
    p = run_rc(base + ["--assert", "start.offset_mm[2] < 1"])
    check(p.returncode == 1 and "the list has 2 values" in p.stderr, f"an index past the list: {p.returncode} {p.stderr}")
    for bad, why in (("start.offset_mm < 1", "is a list"), ("cables.sag_max_m[0] < 1", "not a list"),
                     ("start.tau_N[x] < 1", "expected an index"), ("cables.sag < 1", "unknown key")):
        p = run_rc(base + ["--assert", bad])
        check(p.returncode == 2 and why in p.stderr, f"--assert '{bad}': {p.returncode} {p.stderr}")
    p = run_rc(["run", "--scenario", str(ROOT / "scenarios" / "lar-spatial.json"), "--out", os.path.join(tmp, "ra"),
                "--assert", "cables.sag_max_m <= 1000"])
    check(p.returncode == 1 and "not in this run's summary" in p.stderr, f"a rigid robot's run: {p.returncode} {p.stderr}")
    check("cables.sag_max_m" in run(["run", "--help"]).stdout, "run --help lists the run keys")
    spec = {"scenario": str(CAT), "parameters": {"gains.LCM.kp[0:3]": {"min": 1e3, "max": 1e6, "scale": "log"}},
            "objective": {"minimize": {"macro.pos_err_max_mm": 1.0}}, "algorithm": "bobyqa", "max_evals": 2, "starts": 1,
            "constraints": [f"cables.sag_max_m <= {sag * 0.999}", "start.offset_mm[0] < 1000"]}
    path = os.path.join(tmp, "tune.json")
    json.dump(spec, open(path, "w"))
    run(["tune", path, "--out", os.path.join(tmp, "tune")])
    rows = list(csv.DictReader(open(os.path.join(tmp, "tune", "tune.csv"))))
    base_row = rows[0]   # the scenario's own gains: the run above
    check(float(base_row[spec["constraints"][0]]) == float(f"{sag:.17g}") or
          abs(float(base_row[spec["constraints"][0]]) - sag) <= 1e-8 * sag, f"tune's sag column {base_row}")
    check(base_row["feasible"] == "0" and abs(float(base_row[spec["constraints"][1]]) - off) <= 1e-8 * off,
          f"tune judged the run keys: {base_row}")
    print(f"--assert and tune constraints on cables.sag_max_m ({sag:.2f} m) and start.offset_mm[0] ({off:.2f} mm)")


def cli_runs(tmp):
    outs = [os.path.join(tmp, f"run{k}") for k in range(2)]
    for o in outs:
        run(["run", "--scenario", str(CAT), "--out", o])
    a, b = (open(os.path.join(o, "run.csv"), "rb").read() for o in outs)
    check(a == b, "two runs of lar-catenary differ")
    rows = list(csv.DictReader(open(os.path.join(outs[0], "run.csv"))))
    for k in range(8):
        check(all(f"{c}_{k}_m" in rows[0] for c in ("L0", "sag")) and f"T_B_{k}_N" in rows[0], f"columns of cable {k}")
    check(not any(f"L0_{k}_m" in rows[0] for k in range(8, 16)), "no catenary columns for the rigid CPM cables")
    # the tether's top tension exceeds the winch's by about its weight's share; the sag is tens of m
    for r in rows[::100]:
        for k in range(8):
            tA, tB, sag, L0 = (float(r[x]) for x in (f"tau{k}_N", f"T_B_{k}_N", f"sag_{k}_m", f"L0_{k}_m"))
            check(tA < tB < tA + 0.215 * 9.81 * L0 + 1e-6, f"t {r['t_s']}: T_A {tA}, T_B {tB}")
            check(5 < sag < 200, f"t {r['t_s']}: sag {sag}")
    s = json.load(open(os.path.join(outs[0], "summary.json")))
    c, st = s["cables"], s["start"]
    check(s["status"] == "ok" and 5 < c["sag_max_m"] < 200 and c["T_B_max_N"] > s["macro"]["tau_min_N"], f"cables {c}")
    check(c["slack_fraction"] == 0 and 1 <= c["newton_iterations_max"] <= 200, f"cables {c}")
    check(len(st["offset_mm"]) == 2 and len(st["tau_N"]) == 16 and 1 < st["offset_mm"][0] < 1000, f"start {st}")
    check(abs(float(rows[0]["LCM.pos_err_mm"]) - st["offset_mm"][0]) < 1e-6 * st["offset_mm"][0], "start offset = first row's error")
    for i in range(16):
        check(abs(float(rows[0][f"tau{i}_N"]) - st["tau_N"][i]) <= 1e-6 * st["tau_N"][i], f"start tau{i}")
    run(["run", "--scenario", str(ROOT / "scenarios" / "lar-spatial.json"), "--out", os.path.join(tmp, "rigid")])
    rigid = open(os.path.join(tmp, "rigid", "run.csv")).readline()
    check("L0_" not in rigid and "T_B_" not in rigid, "a rigid robot's run.csv has no catenary columns")
    rs = json.load(open(os.path.join(tmp, "rigid", "summary.json")))
    check("cables" not in rs and "start" not in rs, "a rigid robot's summary has no cables/start groups")
    print(f"lar-catenary: deterministic, sag max {c['sag_max_m']:.1f} m, T_B max {c['T_B_max_N']:.0f} N, "
          f"start offset {st['offset_mm'][0]:.1f} mm, Newton <= {c['newton_iterations_max']}")
    return s


def cli_model(tmp):
    state = {"bodies": [{"p": [0, 0, 500], "q": [1, 0, 0, 0]}, {"p": [0, 0, 485], "q": [1, 0, 0, 0]}],
             "tau": [5000] * 8 + [800] * 8}
    path = os.path.join(tmp, "state.json")
    json.dump(state, open(path, "w"))
    o = json.loads(run(["model", "--robot", str(ROOT / "robots" / "lar-catenary.json"), "--state", path]).stdout)
    for i, c in enumerate(o["cables"]):
        check(c["model"] == ("catenary" if i < 8 else "rigid"), f"cables[{i}].model {c['model']}")
        if i >= 8:
            check("L0" not in c, f"cables[{i}]: a rigid cable has no catenary keys")
            continue
        w = 0.215 * 9.81
        s = [c["F_A"][k] + c["F_B"][k] + (w * c["L0"] if k == 2 else 0) for k in range(3)]
        check(max(abs(x) for x in s) < 1e-6 * c["T_A"], f"cables[{i}]: F_A + F_B + w L0 e_z = {s}")
        check(abs(c["T_A"] - 5000) < 1e-6 and c["T_B"] > c["T_A"] and not c["slack"], f"cables[{i}] T_A {c['T_A']}")
        check(len(c["shape"]) == 17 and math.dist(c["shape"][0], c["A"]) < 1e-9 and math.dist(c["shape"][-1], c["B"]) < 1e-6,
              f"cables[{i}] shape from A to B")
        K = c["K_B"]
        check(all(abs(K[a][b] - K[b][a]) < 1e-6 * abs(K[0][0]) for a in range(3) for b in range(3)), "K_B symmetric")
        check(all(K[a][a] < 0 for a in range(3)), f"K_B restoring {K}")
    print("mmsim model --robot lar-catenary: every tether's forces balance its weight, shapes from A to B")


async def room_and_replay(srv, rec, live):
    ws = await connect(srv)
    await hello(ws)
    r = await req(ws, {"type": "create_room", "id": "cr", "scenario": "lar-catenary", "clock": "lockstep"})
    await req(ws, {"type": "join_room", "id": "j", "room": r["room"]})
    h = await wait_for(ws, lambda m: m["type"] == "hello", 10)
    V.validate(h)
    check([c.get("model") for c in h["robot"]["cables"]] == ["catenary"] * 8 + [None] * 8, "hello robot models")
    frames = []
    for i in range(1, 11):
        if i == 4:
            await req(ws, {"type": "disturbance", "id": "rd", "target": "macro", "kind": "pulse", "F": [3000, 0, 0, 0, 0, 0],
                           "duration": 0.3})
        frames.append(await step_state(ws, f"s{i}", 0.1))
    for f in frames:
        cat = f["cables"]["catenary"]
        check([c["cable"] for c in cat] == list(range(8)), f"catenary entries {[c['cable'] for c in cat]}")
        for c in cat:
            k = c["cable"]
            check(len(c["shape"]) == 17 and math.dist(c["shape"][0], f["cables"]["A"][k]) < 1e-6
                  and math.dist(c["shape"][-1], f["cables"]["B"][k]) < 1e-4, f"t {f['t']}: cable {k} shape")
            check(c["T_B"] > f["cables"]["tension"][k] and c["sag"] > 1 and not c["slack"], f"t {f['t']}: cable {k} {c['T_B']}")
    await req(ws, {"type": "close_room", "id": "x", "room": r["room"]})
    await close(ws)
    path = os.path.join(rec, r["room"] + ".jsonl")
    outs = replay_twice(path, rec, run, "catenary")
    # the replay's summary has the catenary groups as a run's: the start of the scenario's run,
    # and the cables' figures over the replayed rows
    rs = json.load(open(os.path.join(outs[0], "summary.json")))
    check(rs["start"] == live["start"], f"replay start {rs.get('start')} vs the run's {live['start']}")
    replayed = list(csv.DictReader(open(os.path.join(outs[0], "run.csv"))))
    sag = max(float(x[f"sag_{k}_m"]) for x in replayed for k in range(8))
    tb = max(float(x[f"T_B_{k}_N"]) for x in replayed for k in range(8))
    c = rs["cables"]
    check(abs(c["sag_max_m"] - sag) <= 1e-8 * sag and abs(c["T_B_max_N"] - tb) <= 1e-8 * tb and c["slack_fraction"] == 0,
          f"replay cables {c} vs rows: sag {sag}, T_B {tb}")
    p = run_rc(["run", "--replay", path, "--out", os.path.join(rec, "out2"), "--assert", f"cables.sag_max_m <= {sag * 1.001}",
                "--assert", f"start.tau_N[0] >= {live['start']['tau_N'][0] * (1 - 1e-8)}"])
    check(p.returncode == 0 and "assert ok: cables.sag_max_m" in p.stdout, f"replay --assert: {p.returncode} {p.stdout} {p.stderr}")
    rows = {round(float(x["t_s"]), 9): x for x in csv.DictReader(open(os.path.join(outs[0], "run.csv")))}
    # the recording ends at the last step's time less an ulp or so (0.99999999999999989): the
    # replay's rows stop at the sample before it, so the last frame may have no row
    matched = [f for f in frames if round(f["t"], 9) in rows]
    check(len(matched) >= len(frames) - 1, f"replayed rows at {len(matched)} of {len(frames)} frame times")
    for f in matched:
        row = rows[round(f["t"], 9)]
        for c in f["cables"]["catenary"]:
            k = c["cable"]
            check(float(f"{float(row[f'T_B_{k}_N']):.9g}") == c["T_B"], f"replay t {f['t']}: T_B_{k} {row[f'T_B_{k}_N']} vs {c['T_B']}")
            check(float(f"{float(row[f'L0_{k}_m']):.9g}") == c["L0"], f"replay t {f['t']}: L0_{k}")
        for b in f["bodies"]:
            check(float(f"{float(row[b['name'] + '.x_m']):.9g}") == b["p"][0], f"replay t {f['t']}: {b['name']}.x")
    print(f"a lock-step catenary room: 10 frames with 8 curves each (schema-valid); its recording replayed twice is "
          f"byte-identical and equal to the {len(matched)} frames it has rows for")


def main():
    with tempfile.TemporaryDirectory(prefix="mmsim-cat-") as tmp:
        live = cli_runs(tmp)
        cli_asserts(tmp, live)
        cli_model(tmp)
    with tempfile.TemporaryDirectory(prefix="mmsim-cat-rec-") as rec, Server("--record", rec) as srv:
        asyncio.run(room_and_replay(srv, rec, live))
        check(srv.alive(), "server died")
    print("ok")


if __name__ == "__main__":
    main()
