#!/usr/bin/env bash
# Dim-2 robots of other shapes than the paper's 2x4RPR (issue 14) run on the spatial model
# restricted to the plane (docs/model.md, "Other planar robots"). The paper's robot written with
# its micro cables first (a cable order the planar model's parameters cannot take, so it goes the
# generic way) gives the planar path's `mmsim model` (residual, W = J_t^T, M, h), `mmsim inverse`
# and, at tight tolerances, `mmsim run` results; robots/planar-2x6.json and a 3-body chain run,
# invert, sweep; bad shapes and fields get errors naming them.
# usage: test_cli_planar_robots.sh PATH/TO/mmsim   (run from the repository root)
set -uo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
pass() { echo "ok: $*"; }
py=/usr/bin/python3; [ -x "$py" ] || py=python3   # Debian's interpreter, not another on PATH

# the paper's robot, micro cables first (cable k of it is cable (k + 4) % 8 of the paper's), and
# the paper's scenario for it in the generic form; both at tight tolerances for the run
"$py" - "$tmp" <<'PY'
import json, sys
tmp = sys.argv[1]
r = json.load(open("robots/paper-2x4rpr.json"))
r["cables"] = r["cables"][4:] + r["cables"][:4]
r["name"] = "paper-micro-first"
json.dump(r, open(tmp + "/paper-micro-first.json", "w"))
s = json.load(open("scenarios/paper.json"))
solver = {"rtol": 1e-11, "atol": 1e-13, "max_step": 0, "max_steps": 500000}
move = {"from": [0, 0], "to": [1, 1], "rotation_deg": -5}
g = {"name": "paper-generic", "robot": tmp + "/paper-micro-first.json",
     "trajectory": {"duration": 10, "bodies": {"macro": move, "micro": move}},
     "disturbances": s["disturbances"], "gains": s["gains"], "resolver": "pinv", "tau_min": s["tau_min"],
     "solver": solver, "duration": 3, "output_rate": 100}
json.dump(g, open(tmp + "/generic.json", "w"))
s["solver"], s["duration"] = solver, 3
s.pop("params")
s["robot"] = "robots/paper-2x4rpr.json"
json.dump(s, open(tmp + "/planar.json", "w"))
PY

# ---- mmsim model: the same rows ---------------------------------------------------------------
"$py" - "$mmsim" "$tmp/paper-micro-first.json" <<'PY' && pass "model: the paper robot the generic way gives the planar residual, W = J_t^T (columns permuted), M and h to 1e-12" || fail "model: generic vs planar"
import json, random, subprocess, sys
mmsim, robot = sys.argv[1], sys.argv[2]
rng = random.Random(5)
for trial in range(5):
    q = [rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-0.1, 0.1)]
    q += [q[0] + rng.uniform(-1, 1), q[1] + rng.uniform(-1, 1), rng.uniform(-0.1, 0.1)]
    qd, qdd = [rng.uniform(-1, 1) for _ in range(6)], [rng.uniform(-1, 1) for _ in range(6)]
    tA, ta = [rng.uniform(0, 5000) for _ in range(4)], [rng.uniform(0, 500) for _ in range(4)]
    FD, Fd = [rng.uniform(-500, 500) for _ in range(3)], [rng.uniform(-50, 50) for _ in range(3)]
    run = lambda r, st: json.loads(subprocess.run([mmsim, "model", "--robot", r], input=json.dumps(st),
                                                  capture_output=True, text=True, check=True).stdout)
    P = run("robots/paper-2x4rpr.json", dict(q=q, qd=qd, qdd=qdd, tau_A=tA, tau_a=ta, F_D=FD, F_d=Fd))
    G = run(robot, dict(q=q, qd=qd, qdd=qdd, tau=ta + tA, F_ext=[FD, Fd]))
    close = lambda a, b, s: abs(a - b) <= 1e-12 * max(s, 1.0)
    s = max(map(abs, P["residual"]))
    assert all(close(a, b, s) for a, b in zip([x for b in G["residual"] for x in b], P["residual"])), (G["residual"], P["residual"])
    s = max(abs(x) for row in P["J_t"] for x in row)
    perm = [4, 5, 6, 7, 0, 1, 2, 3]
    assert all(close(G["W"][a][k], P["J_t"][perm[k]][a], s) for a in range(6) for k in range(8))
    s = max(abs(x) for row in P["mass_matrix"] for x in row)
    assert all(close(G["mass_matrix"][a][b], P["mass_matrix"][a][b], s) for a in range(6) for b in range(6))
    s = max(map(abs, P["bias"]))
    assert all(close(a, b, s) for a, b in zip(G["bias"], P["bias"]))
    assert [c["L"] for c in G["cables"][4:]] == P["L"], "macro cable lengths"
    assert all(len(c["A"]) == 2 for c in G["cables"])
PY

# ---- mmsim inverse and mmsim run: the same results --------------------------------------------
if "$mmsim" inverse --scenario "$tmp/generic.json" --out "$tmp/ig" >/dev/null 2>"$tmp/e" &&
   "$mmsim" inverse --scenario "$tmp/planar.json" --out "$tmp/ip" >/dev/null 2>>"$tmp/e"; then
  "$py" - "$tmp/ig/summary.json" "$tmp/ip/summary.json" <<'PY' && pass "inverse: the generic path's summary equals the planar one to 1e-12" || fail "inverse summaries differ"
import json, sys
g, p = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
for st in ("macro", "micro"):
    for k in ("F_peak", "F_peak_no_limb", "limb_share", "tau_peak", "tau_peak_no_limb"):
        assert len(g[st][k]) == len(p[st][k]) and all(abs(a - b) <= 1e-12 * max(abs(b), 1) for a, b in zip(g[st][k], p[st][k])), (st, k, g[st][k], p[st][k])
assert g["push_fraction"] == p["push_fraction"]
PY
else
  fail "inverse: $(cat "$tmp/e")"
fi
if "$mmsim" run --scenario "$tmp/generic.json" --out "$tmp/rg" >/dev/null 2>"$tmp/e" &&
   "$mmsim" run --scenario "$tmp/planar.json" --out "$tmp/rp" >/dev/null 2>>"$tmp/e"; then
  "$py" - "$tmp/rg" "$tmp/rp" <<'PY' && pass "run (3 s, rtol 1e-11, atol 1e-13): errors, tensions and poses of the generic path equal the planar path's to 1e-6" || fail "run: generic vs planar"
import csv, json, sys
g, p = json.load(open(sys.argv[1] + "/summary.json")), json.load(open(sys.argv[2] + "/summary.json"))
for st in ("macro", "micro"):
    for k in ("pos_err_max_mm", "rot_err_max_deg", "pos_err_rms_mm", "tau_peak_N", "tau_min_N", "F_D_peak_N" if st == "macro" else "F_d_peak_N"):
        a, b = g[st][k], p[st][k]
        assert abs(a - b) <= 1e-6 * max(abs(b), 1e-9), (st, k, a, b)
assert g["samples"] == p["samples"] == 301 and g["push_fraction"] == p["push_fraction"]
G, P = list(csv.DictReader(open(sys.argv[1] + "/run.csv"))), list(csv.DictReader(open(sys.argv[2] + "/run.csv")))
for rg, rp in zip(G, P):
    assert abs(float(rg["macro.x_m"]) - float(rp["x_G_m"])) < 1e-9 and abs(float(rg["micro.y_m"]) - float(rp["y_g_m"])) < 1e-9
    assert abs(float(rg["macro.yaw_deg"]) - float(rp["phi_deg"])) < 1e-8
    assert abs(float(rg["tau4_N"]) - float(rp["tau_A1_N"])) < 1e-4 * 5000 and float(rg["macro.z_m"]) == 0.0
PY
else
  fail "run: $(cat "$tmp/e")"
fi

# ---- robots/planar-2x6.json: run, inverse, sweep -----------------------------------------------
if "$mmsim" run --scenario scenarios/planar-2x6.json --duration 2 --out "$tmp/x6" \
     --assert 'macro.pos_err_max_mm < 1' --assert 'macro.tau_min_N >= 100' --assert 'micro.tau_min_N >= 1' >"$tmp/x6.out" 2>&1; then
  "$py" - "$tmp/x6/run.csv" <<'PY' && pass "planar-2x6 run: 12 tensions, the LP keeps them >= tau_min, the robot stays in z = 0 ($(head -1 "$tmp/x6.out"))" || fail "planar-2x6 run.csv"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 201 and "tau11_N" in rows[0] and "tau12_N" not in rows[0]
assert all(float(r["macro.z_m"]) == 0 and float(r["micro.qx"]) == 0 for r in rows)
PY
else
  fail "planar-2x6 run: $(cat "$tmp/x6.out")"
fi
if "$mmsim" inverse --scenario scenarios/planar-2x6.json --out "$tmp/x6i" >/dev/null 2>"$tmp/e"; then
  "$py" -c 'import json,sys; s=json.load(open(sys.argv[1])); assert len(s["macro"]["F_peak"]) == 3 and len(s["macro"]["tau_peak"]) == 6, s["macro"]' "$tmp/x6i/summary.json" &&
    pass "planar-2x6 inverse: F_peak over (fx, fy, mz), six tensions per stage" || fail "planar-2x6 inverse summary"
else
  fail "planar-2x6 inverse: $(cat "$tmp/e")"
fi
cat >"$tmp/sw.json" <<EOF
{"scenario": "$PWD/scenarios/planar-2x6.json", "grid": {"robot.cables[7].density": [0.05, 0.3], "gains.micro.kp[2]": [1e5, 2e5], "duration": [1]}}
EOF
if "$mmsim" sweep "$tmp/sw.json" --out "$tmp/sw" >/dev/null 2>"$tmp/e" &&
   "$mmsim" sweep "$tmp/sw.json" --scenario-of 3 >"$tmp/sw3.json" && "$mmsim" run --scenario "$tmp/sw3.json" --out "$tmp/sw3" >/dev/null; then
  "$py" - "$tmp/sw/sweep.csv" "$tmp/sw3/summary.json" "$tmp/sw3.json" <<'PY' && pass "planar-2x6 sweep over robot.cables[7].density x gains.micro.kp[2]: row 3 = mmsim run on its scenario" || fail "planar-2x6 sweep"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
s, scen = json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
assert len(rows) == 4 and all(r["status"] == "ok" for r in rows)
assert scen["robot"]["cables"][7]["density"] == 0.3 and scen["gains"]["micro"]["kp"] == [1e5, 1e5, 2e5], scen["gains"]["micro"]
for k in ("macro.pos_err_max_mm", "micro.tau_min_N", "solver.steps"):
    a, b = k.split(".", 1)
    assert float(rows[3][k]) == s[a][b], (k, rows[3][k], s[a][b])
PY
else
  fail "planar-2x6 sweep: $(cat "$tmp/e")"
fi

# ---- a chain of three bodies on 5, 4 and 4 cables ---------------------------------------------
"$py" - "$tmp" <<'PY'
import json, math, sys
pt = lambda R, d: [round(R * math.cos(math.radians(d)), 12), round(R * math.sin(math.radians(d)), 12)]
bodies = [{"name": n, "mass": m, "inertia": I, "position": [0, 0]} for n, m, I in (("a", 2500, 3.5e5), ("b", 500, 2000), ("c", 50, 20))]
cables, radii = [], ((900, 10), (10, 2), (2, 0.5))
for j, n in enumerate((5, 4, 4)):
    for k in range(n):
        th = 360 * k / n + 15
        cables.append({"anchor": "ground" if j == 0 else bodies[j - 1]["name"], "anchor_point": pt(radii[j][0], th),
                       "body": bodies[j]["name"], "point": pt(radii[j][1], th + (90 if k % 2 == 0 else -90)),
                       "density": 0.1, "tension_limits": [-5000, 5000]})
robot = {"dim": 2, "bodies": bodies, "cables": cables}
move = {"from": [0, 0], "to": [0.5, -0.5], "rotation_deg": 2}
gains = {"a": {"kp": [1e6, 1e6, 1e6], "kd": [1e8, 1e8, 1e8]}, "b": {"kp": [1e5, 1e5, 1e5], "kd": [1e7, 1e7, 1e7]},
         "c": {"kp": [1e4, 1e4, 1e4], "kd": [1e5, 1e5, 1e5]}}
json.dump({"name": "chain3", "robot": robot, "trajectory": {"duration": 1, "bodies": {b: move for b in "abc"}},
           "gains": gains, "duration": 1.5}, open(sys.argv[1] + "/chain3.json", "w"))
json.dump(robot, open(sys.argv[1] + "/chain3-robot.json", "w"))
json.dump({"q": [0.1, 0, 0.01, 0.1, 0.05, 0, 0.12, 0.05, -0.02], "tau": [100] * 13}, open(sys.argv[1] + "/chain3-state.json", "w"))
PY
if "$mmsim" run --scenario "$tmp/chain3.json" --out "$tmp/c3" >"$tmp/c3.out" 2>&1 &&
   "$mmsim" model --robot "$tmp/chain3-robot.json" --state "$tmp/chain3-state.json" >"$tmp/c3m.json" 2>>"$tmp/c3.out"; then
  "$py" - "$tmp/c3" "$tmp/c3m.json" <<'PY' && pass "3-body chain: run ($(head -1 "$tmp/c3.out" | cut -d, -f1)), 3 bodies in run.csv; model gives 9 rows and 13 columns of W" || fail "3-body chain outputs"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/run.csv")))
s = json.load(open(sys.argv[1] + "/summary.json"))
assert s["status"] == "ok" and len(rows) == 151 and "c.pos_err_mm" in rows[0] and "tau12_N" in rows[0]
assert max(float(r["c.pos_err_mm"]) for r in rows) < 50, max(float(r["c.pos_err_mm"]) for r in rows)
m = json.load(open(sys.argv[2]))
assert len(m["residual"]) == 3 and all(len(r) == 3 for r in m["residual"])
assert len(m["W"]) == 9 and len(m["W"][0]) == 13 and len(m["mass_matrix"]) == 9
PY
else
  fail "3-body chain: $(cat "$tmp/c3.out")"
fi

# ---- errors name the field --------------------------------------------------------------------
check_err() {   # python edit of the chain scenario, command, expected message
  "$py" - "$tmp/chain3.json" "$tmp/bad.json" "$1" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
exec(sys.argv[3])
json.dump(s, open(sys.argv[2], "w"))
PY
  "$mmsim" run --scenario "$tmp/bad.json" --out "$tmp/bad" >/dev/null 2>"$tmp/bad.err"
  local rc=$?
  if [ $rc -eq 2 ] && grep -qF "$2" "$tmp/bad.err"; then pass "exit 2: $2"
  else fail "expected exit 2 and '$2', got $rc: $(cat "$tmp/bad.err")"; fi
}
check_err 's["robot"]["cables"] = s["robot"]["cables"][:9] + s["robot"]["cables"][10:]' 'bodies[2]: needs at least 4 cables attached (DOF + 1)'
check_err 's["trajectory"]["bodies"]["b"]["to"] = [1, 2, 3]' 'trajectory.bodies.b.to: expected an array of 2 numbers'
check_err 's["trajectory"]["bodies"]["b"]["rotation_deg"] = [0, 0, 3]' 'trajectory.bodies.b.rotation_deg'
check_err 's["gains"]["c"]["kp"] = [1, 2, 3, 4, 5, 6]' 'gains.c.kp: expected an array of 3 numbers'
check_err 's["robot"]["cables"][3]["point"] = [1, 2, 3]' 'robot.cables[3].point: expected an array of 2 numbers'
check_err 's["robot"]["bodies"][1]["orientation"] = [1, 0, 0, 0]' 'robot.bodies[1].orientation: only for dim 3'
# the paper's robot in the body-named form (issue 20) runs on the generic stack, which integrates
# a dim-2 robot's plane (x, y, phi per body) as the planar stack does: every summary figure equals
# the planar form's to 1e-6 relative, and the step counts agree within 10 % (at the scenario's
# rtol 1e-8 they are equal: 474 steps; at 1e-11 round-off moves a few: 745 vs 737)
"$py" - "$tmp/generic.json" "$tmp/paper-bodies.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); s["robot"] = "robots/paper-2x4rpr.json"; json.dump(s, open(sys.argv[2], "w"))
PY
"$mmsim" run --scenario "$tmp/paper-bodies.json" --out "$tmp/pb" >/dev/null 2>"$tmp/pb.err" &&
  "$mmsim" run --scenario "$tmp/planar.json" --out "$tmp/pp" >/dev/null 2>>"$tmp/pb.err" &&
  "$py" - "$tmp/pb" "$tmp/pp" <<'PY' && pass "the paper's robot in the body-named form: the generic stack's run.csv (macro.qw), every summary figure equals the planar form's" ||
import json, sys
g, p = (json.load(open(d + "/summary.json")) for d in sys.argv[1:3])
assert "macro.qw" in open(sys.argv[1] + "/run.csv").readline().split(","), "not the generic stack's run.csv"
for stage in ("macro", "micro"):
    for k, v in p[stage].items():
        assert abs(g[stage][k] - v) <= 1e-6 * max(abs(v), 1e-12), (stage, k, g[stage][k], v)
for k in ("improvement_ratio", "rot_improvement_ratio"):
    assert abs(g[k] - p[k]) <= 1e-6 * abs(p[k]), (k, g[k], p[k])
for k in ("steps", "residual_evals"):
    assert abs(g["solver"][k] - p["solver"][k]) <= 0.1 * p["solver"][k], (k, g["solver"][k], p["solver"][k])
PY
  fail "paper shape in the generic form: $(cat "$tmp/pb.err")"

echo "test_cli_planar_robots: $fails failure(s)"
[ "$fails" -eq 0 ]
