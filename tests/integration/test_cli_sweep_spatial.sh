#!/usr/bin/env bash
# `mmsim sweep` over a spatial scenario (issue 14): robot fields by path (a robot file's fields
# and an inline robot's), every row equals `mmsim run` on that run's scenario, the same
# sweep.csv in one process and under `mpirun -n 2`, --resume after a cut journal, solver
# failures and timeouts as rows, and the wall-time limit looked at inside an output interval
# (a run of two samples, planar and spatial, times out), and every body of a chain as columns
# (run keys "bodies.*" by entry: the objective and a figure on the tip). Short LAR runs (1.5 s simulated).
# usage: test_cli_sweep_spatial.sh PATH/TO/mmsim   (run from the repository root)
set -uo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
pass() { echo "ok: $*"; }
py=/usr/bin/python3; [ -x "$py" ] || py=python3   # Debian's interpreter, not another on PATH
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
export OMPI_MCA_btl_vader_single_copy_mechanism=none
det() { rev "$1" | cut -d, -f4- | rev; }   # sweep.csv without its three wall-clock columns

# the LAR scenario, 1.5 s: its robot by file (absolute path), and a copy with the robot inline
"$py" - "$tmp" "$PWD" <<'PY'
import json, sys
tmp, root = sys.argv[1], sys.argv[2]
s = json.load(open(root + "/scenarios/lar-spatial.json"))
s["duration"] = 1.5
s["robot"] = root + "/robots/lar-spatial.json"
json.dump(s, open(tmp + "/lar.json", "w"))
s["robot"] = json.load(open(root + "/robots/lar-spatial.json"))
json.dump(s, open(tmp + "/lar-inline.json", "w"))
PY

# ---- a 2 x 2 x 2 grid over robot fields (through the robot file) and a body's gains ----------
cat >"$tmp/grid.json" <<'EOF'
{"scenario": "lar.json",
 "grid": {"robot.bodies[0].mass": [2400, 2600], "robot.cables[3].density": [0.1, 0.3],
          "gains.CPM.kp": [40000, 60000]},
 "objective": {"key": "micro.pos_err_max_mm", "goal": "min"}}
EOF
if "$mmsim" sweep "$tmp/grid.json" --out "$tmp/g1" >"$tmp/g1.out" 2>"$tmp/g1.err"; then
  pass "spatial 2 x 2 x 2 grid in one process: $(cat "$tmp/g1.out")"
else
  fail "spatial grid: $(tail -3 "$tmp/g1.err")"
fi
ok_rows=0
for i in 0 3 5 6; do
  "$mmsim" sweep "$tmp/grid.json" --scenario-of $i >"$tmp/s$i.json" 2>"$tmp/s.err" &&
    "$mmsim" run --scenario "$tmp/s$i.json" --out "$tmp/r$i" >/dev/null 2>>"$tmp/s.err" &&
    "$py" - "$tmp/g1/sweep.csv" $i "$tmp/r$i/summary.json" "$tmp/s$i.json" <<'PY' && ok_rows=$((ok_rows + 1))
import csv, json, sys
row = list(csv.DictReader(open(sys.argv[1])))[int(sys.argv[2])]
summ, scen = json.load(open(sys.argv[3])), json.load(open(sys.argv[4]))
assert row["status"] == "ok", row
assert scen["robot"]["bodies"][0]["mass"] == float(row["robot.bodies[0].mass"])
assert scen["robot"]["cables"][3]["density"] == float(row["robot.cables[3].density"])
assert scen["robot"]["cables"][2]["density"] == 0.215     # the other cables keep the file's value
assert scen["gains"]["CPM"]["kp"] == [float(row["gains.CPM.kp"])] * 6, scen["gains"]["CPM"]["kp"]
n = 0
for key, text in row.items():
    if key in ("index", "status", "message", "warnings", "wall_s", "solver.wall_s", "solver.realtime_factor") or "[" in key or key.startswith("gains."):
        continue
    v = summ
    for part in key.split(".", 1):
        v = v[part]
    assert (text == "" and v is None) or (text != "" and float(text) == v), (key, text, v)
    n += 1
assert n == 36, n     # 34 + winch.power_peak_W, winch.limited_fraction (null here)
PY
done
[ "$ok_rows" -eq 4 ] && pass "rows 0, 3, 5, 6 equal \`mmsim run\` on --scenario-of (every summary key, the values at their paths)" ||
  fail "only $ok_rows of 4 rows equal mmsim run: $(tail -5 "$tmp/s.err")"
"$py" - "$tmp/g1" <<'PY' && pass "the swept robot fields change the results; sweep.json names the best run" || fail "spatial sweep.json / effect"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/sweep.csv")))
assert len(rows) == 8 and all(r["status"] == "ok" for r in rows)
tau = {r["macro.tau_min_N"] for r in rows}
assert len(tau) == 8, tau                              # every combination gives its own run
j = json.load(open(sys.argv[1] + "/sweep.json"))
assert j["counts"]["ok"] == 8 and j["best"]["key"] == "micro.pos_err_max_mm"
best = min(rows, key=lambda r: float(r["micro.pos_err_max_mm"]))
assert j["best"]["index"] == int(best["index"]), (j["best"], best["index"])
PY

# ---- an inline robot, Monte-Carlo over a body mass and a density --------------------------------
cat >"$tmp/mc.json" <<'EOF'
{"scenario": "lar-inline.json", "random": {"samples": 3, "seed": 7,
 "vars": {"robot.bodies[1].mass": {"uniform": [450, 550]}, "robot.cables[12].density": {"uniform": [0.05, 0.2]}}}}
EOF
if "$mmsim" sweep "$tmp/mc.json" --out "$tmp/mc" >/dev/null 2>"$tmp/mc.err" &&
   "$mmsim" sweep "$tmp/mc.json" --scenario-of 2 >"$tmp/mc2.json" &&
   "$mmsim" run --scenario "$tmp/mc2.json" --out "$tmp/mcr" >/dev/null &&
   "$py" - "$tmp/mc/sweep.csv" "$tmp/mcr/summary.json" "$tmp/mc2.json" <<'PY'
import csv, json, sys
row = list(csv.DictReader(open(sys.argv[1])))[2]
summ, scen = json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
assert scen["robot"]["bodies"][1]["mass"] == float(row["robot.bodies[1].mass"])
assert scen["robot"]["cables"][12]["density"] == float(row["robot.cables[12].density"])
for key in ("micro.pos_err_max_mm", "macro.tau_min_N", "solver.steps", "solver.quat_norm_drift_max"):
    a, b = key.split(".", 1)
    assert float(row[key]) == summ[a][b], (key, row[key], summ[a][b])
PY
then pass "inline robot: Monte-Carlo over robot.bodies[1].mass and robot.cables[12].density, row 2 = mmsim run"
else fail "inline-robot Monte-Carlo: $(tail -3 "$tmp/mc.err")"; fi

"$py" - "$tmp/g1" <<'PY' && pass "spatial figure titles: 3-D definitions naming the bodies" || fail "spatial figure titles"
import glob, sys, xml.etree.ElementTree as ET
ns = "{http://www.w3.org/2000/svg}"
titles = {}
for p in glob.glob(sys.argv[1] + "/sweep_*.svg"):
    t = [x for x in ET.parse(p).getroot().iter(f"{ns}text") if x.get("font-size") == "15"][0].text
    titles[p.rsplit("/", 1)[1]] = t
t = titles["sweep_micro.pos_err_max_mm.svg"]
assert "3-D distance |p_d - p| of body 1 (CPM)" in t, t
assert "X_d" not in " ".join(titles.values()), titles
assert "LCM" in titles["sweep_macro.pos_err_max_mm.svg"], titles
PY

# ---- mpirun -n 2: the same rows --------------------------------------------------------------
if ! command -v mpirun >/dev/null; then
  fail "mpirun not found (openmpi-bin; make deps installs it)"
elif timeout 120 mpirun --oversubscribe -n 2 "$mmsim" sweep "$tmp/grid.json" --out "$tmp/g2" >"$tmp/g2.out" 2>"$tmp/g2.err"; then
  if cmp -s <(det "$tmp/g1/sweep.csv") <(det "$tmp/g2/sweep.csv"); then
    pass "mpirun -n 2: spatial sweep.csv identical to one process ($(cat "$tmp/g2.out"))"
  else
    fail "mpirun -n 2: spatial sweep.csv differs: $(diff <(det "$tmp/g1/sweep.csv") <(det "$tmp/g2/sweep.csv") | head -5)"
  fi
  "$py" -c 'import json,sys; r=json.load(open(sys.argv[1]))["ranks"]; assert len(r) == 2 and sum(x["runs"] for x in r) == 8, r' \
    "$tmp/g2/sweep.json" && pass "-n 2: both ranks listed, 8 runs between them" || fail "-n 2 ranks: $(cat "$tmp/g2/sweep.json" | head -30)"
else
  fail "mpirun -n 2 spatial sweep: $(tail -5 "$tmp/g2.err")"
fi

# ---- --resume: a journal of three rows and a cut line, as a kill leaves it --------------------
cp -r "$tmp/g1" "$tmp/k"
rm -f "$tmp/k/sweep.csv" "$tmp/k/sweep.json" "$tmp/k"/*.svg
{ head -3 "$tmp/g1/sweep.journal"; sed -n 4p "$tmp/g1/sweep.journal" | head -c 40; } >"$tmp/k/sweep.journal"
if "$mmsim" sweep "$tmp/grid.json" --out "$tmp/k" --resume >/dev/null 2>"$tmp/k.err"; then
  grep -q "resuming: 3 of 8 runs done, 5 to go" "$tmp/k.err" && pass "--resume counts the 3 whole rows of the journal" ||
    fail "--resume did not report 3 runs done: $(head -2 "$tmp/k.err")"
  cmp -s <(det "$tmp/g1/sweep.csv") <(det "$tmp/k/sweep.csv") && pass "--resume: the same sweep.csv as the uninterrupted sweep" ||
    fail "--resume: sweep.csv differs: $(diff <(det "$tmp/g1/sweep.csv") <(det "$tmp/k/sweep.csv") | head -5)"
else
  fail "--resume of a spatial sweep: $(tail -3 "$tmp/k.err")"
fi

# ---- failures and timeouts are rows ----------------------------------------------------------
cat >"$tmp/fail.json" <<'EOF'
{"scenario": "lar.json", "grid": {"solver.max_steps": [1, 500000]}}
EOF
if "$mmsim" sweep "$tmp/fail.json" --out "$tmp/f" >/dev/null 2>"$tmp/f.err"; then
  "$py" - "$tmp/f/sweep.csv" <<'PY' && pass "solver.max_steps 1: a solver_failed row with the solver's message and the samples it took; the next run ok" || fail "failure row: $(cat "$tmp/f/sweep.csv")"
import csv, sys
r = list(csv.DictReader(open(sys.argv[1])))
assert r[0]["status"] == "solver_failed" and "max_steps" in r[0]["message"], r[0]
assert r[0]["samples"] == "1" and r[0]["solver.failed"] == "1", (r[0]["samples"], r[0]["solver.failed"])
assert r[1]["status"] == "ok" and r[1]["samples"] == "151", r[1]
PY
else
  fail "failing spatial sweep exited non-zero: $(cat "$tmp/f.err")"
fi
# two samples (t = 0 and the end): the limit can only be seen inside the advance
for kind in spatial planar; do
  if [ $kind = spatial ]; then scen='"lar.json"'; else scen='{}'; fi
  cat >"$tmp/to.json" <<EOF
{"scenario": $scen, "grid": {"duration": [15], "output_rate": [0.05]}, "run_timeout_s": 0.0001}
EOF
  rm -rf "$tmp/to"
  if "$mmsim" sweep "$tmp/to.json" --out "$tmp/to" >/dev/null 2>"$tmp/to.err"; then
    "$py" - "$tmp/to/sweep.csv" <<'PY' && pass "$kind: a run of two samples past run_timeout_s is a timeout row (the limit is looked at inside the advance)" || fail "$kind timeout row: $(cat "$tmp/to/sweep.csv")"
import csv, sys
r = list(csv.DictReader(open(sys.argv[1])))[0]
assert r["status"] == "timeout" and r["message"] == "wall-time limit of 0.0001 s reached", r
assert r["samples"] == "" and r["macro.pos_err_max_mm"] == "", r
PY
  else
    fail "$kind timeout sweep exited non-zero: $(cat "$tmp/to.err")"
  fi
done

# ---- spec errors name the field, before any run -----------------------------------------------
check_err() {   # grid JSON, expected message
  printf '{"scenario": "lar.json", "grid": %s}\n' "$1" >"$tmp/bad.json"
  "$mmsim" sweep "$tmp/bad.json" --out "$tmp/bad" >/dev/null 2>"$tmp/bad.err"
  local rc=$?
  if [ $rc -eq 2 ] && grep -qF "$2" "$tmp/bad.err" && [ ! -e "$tmp/bad" ]; then pass "exit 2 before any run: $2"
  else fail "expected exit 2 and '$2', got $rc: $(cat "$tmp/bad.err")"; fi
}
check_err '{"robot.bodies[0].mas": [1]}' 'grid["robot.bodies[0].mas"]: no such scenario field'
check_err '{"robot.cables[16].density": [1]}' 'grid["robot.cables[16].density"]: no such scenario field (robot.cables has 16 elements)'
check_err '{"robot.bodies[0].mass": [2500, -1]}' 'grid["robot.bodies[0].mass"][1]: the scenario reader refuses -1: robot.bodies[0].mass: must be in [1e-06, 1e+09] kg (got -1)'
check_err '{"gains.LCM.kq": [1]}' 'grid["gains.LCM.kq"]: no such scenario field'

# a run of a body-named scenario that leaves the workspace (the paper robot's file sets the bound) is an
# outside_workspace row, as in a short-form sweep; the sweep goes on
"$py" - "$tmp" "$PWD" <<'PY'
import json, sys
tmp, root = sys.argv[1], sys.argv[2]
s = json.load(open(root + "/scenarios/paper-bodies.json"))
s["duration"], s["robot"] = 1.2, root + "/robots/paper-2x4rpr.json"
s["disturbances"] = [{"kind": "step", "target": "micro", "start": 0, "F": [0, 0, 0]}]
json.dump(s, open(tmp + "/push.json", "w"))
json.dump({"scenario": "push.json", "grid": {"disturbances[0].F[0]": [0, 10000]}}, open(tmp + "/push-sweep.json", "w"))
PY
if "$mmsim" sweep "$tmp/push-sweep.json" --out "$tmp/push" >/dev/null 2>"$tmp/push.err"; then
  "$py" - "$tmp/push" <<'PY' && pass "a body-named run out of the workspace: an outside_workspace row" || fail "outside_workspace row"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/sweep.csv")))
assert [r["status"] for r in rows] == ["ok", "outside_workspace"], [r["status"] for r in rows]
assert "micro left the workspace" in rows[1]["message"], rows[1]["message"]
assert json.load(open(sys.argv[1] + "/sweep.json"))["counts"] == {"ok": 1, "outside_workspace": 1}
PY
else
  fail "the push sweep exited non-zero: $(cat "$tmp/push.err")"
fi

# ---- every body of a chain is a column: run keys "bodies.*" by entry, the objective and a figure on
# the tip (the third body, which the stage keys macro/micro do not reach) ----------------------------
"$py" - "$tmp" "$PWD" <<'PY'
import json, sys
tmp, root = sys.argv[1], sys.argv[2]
s = json.load(open(root + "/scenarios/chain-3.json"))
s["duration"], s["robot"] = 4, root + "/robots/chain-3.json"
json.dump(s, open(tmp + "/chain.json", "w"))
json.dump({"scenario": "chain.json", "grid": {"gains.tip.kp": [20000, 80000, 5000]},
           "objective": {"key": "bodies.pos_err_max_mm[2]", "goal": "min"},
           "figures": ["bodies.pos_err_max_mm[2]"]}, open(tmp + "/chain-sweep.json", "w"))
PY
if "$mmsim" sweep "$tmp/chain-sweep.json" --out "$tmp/chain" >/dev/null 2>"$tmp/chain.err"; then
  for i in 0 1 2; do
    "$mmsim" sweep "$tmp/chain-sweep.json" --scenario-of $i >"$tmp/chain$i.json" 2>>"$tmp/chain.err" &&
      "$mmsim" run --scenario "$tmp/chain$i.json" --out "$tmp/chain-r$i" >/dev/null 2>>"$tmp/chain.err"
  done
  "$py" - "$tmp" <<'PY' && pass "a chain's every body is a column of sweep.csv; the objective and a figure on the tip" || fail "chain sweep columns: $(cat "$tmp/chain.err")"
import csv, json, math, sys
tmp = sys.argv[1]
rows = list(csv.reader(open(tmp + "/chain/sweep.csv")))
head = rows[0]
keys = ["pos_err_max_mm", "rot_err_max_deg", "pos_err_final_mm", "rot_err_final_deg", "pos_err_rms_mm", "tau_peak_N", "tau_min_N"]
cols = [f"bodies.{k}[{j}]" for k in keys for j in range(3)]
first = head.index(cols[0])
assert head[first:first + 21] == cols and head[-3:] == ["solver.wall_s", "solver.realtime_factor", "wall_s"], head
tip = []
for i, r in enumerate(rows[1:]):
    row, summ = dict(zip(head, r)), json.load(open(f"{tmp}/chain-r{i}/summary.json"))
    assert summ["body_names"] == ["LCM", "CPM", "tip"], summ["body_names"]
    for k in keys:
        for j in range(3):
            want = summ["bodies"][k][j]
            assert math.isclose(float(row[f"bodies.{k}[{j}]"]), want, rel_tol=1e-8), (i, k, j, row[f"bodies.{k}[{j}]"], want)
    assert float(row["bodies.pos_err_max_mm[0]"]) == float(row["macro.pos_err_max_mm"])   # body 0 is the stage macro
    tip.append(float(row["bodies.pos_err_max_mm[2]"]))
assert len(set(tip)) == 3, tip                     # the tip's gain moves the tip's error
rep = json.load(open(tmp + "/chain/sweep.json"))
best = min(range(3), key=lambda i: tip[i])
assert rep["best"]["index"] == best and rep["best"]["key"] == "bodies.pos_err_max_mm[2]", rep["best"]
assert math.isclose(rep["best"]["value"], tip[best], rel_tol=1e-8), rep["best"]
st = rep["keys"]["bodies.pos_err_max_mm[2]"]
assert st["n"] == 3 and math.isclose(st["min"], min(tip), rel_tol=1e-8) and math.isclose(st["max"], max(tip), rel_tol=1e-8), st
svg = open(tmp + "/chain/sweep_bodies.pos_err_max_mm[2].svg").read()
assert "tip: the largest position error" in svg, svg[:600]
PY
else
  fail "the chain sweep exited non-zero: $(cat "$tmp/chain.err")"
fi
# --resume of a journal an older build wrote: its rows lack the bodies' columns; such a row's run
# runs again, the others are kept, and sweep.csv is the one of the sweep run once
cp -r "$tmp/chain" "$tmp/chain-old"
rm -f "$tmp/chain-old/sweep.csv" "$tmp/chain-old/sweep.json" "$tmp/chain-old"/*.svg
"$py" - "$tmp" <<'PY'
import csv, io, sys
tmp = sys.argv[1]
head = next(csv.reader(open(tmp + "/chain/sweep.csv")))
first = head.index("bodies.pos_err_max_mm[0]")
rows = {r[0]: r for r in csv.reader(open(tmp + "/chain/sweep.journal"))}
out = io.StringIO()
w = csv.writer(out, lineterminator="\n")
w.writerow(rows["0"][:first] + rows["0"][first + 21:])   # run 0 as the older build wrote it
w.writerow(rows["1"])                                     # run 1 of this build's layout
open(tmp + "/chain-old/sweep.journal", "w").write(out.getvalue())
PY
if "$mmsim" sweep "$tmp/chain-sweep.json" --out "$tmp/chain-old" --resume >/dev/null 2>"$tmp/chain-old.err" &&
  grep -q "resuming: 1 of 3 runs done, 2 to go" "$tmp/chain-old.err" &&
  grep -q "1 row of the journal is of another layout (written by another mmsim build), run again" "$tmp/chain-old.err" &&
  cmp -s <(det "$tmp/chain/sweep.csv") <(det "$tmp/chain-old/sweep.csv"); then
  pass "--resume of an older build's journal: its row of another layout runs again; the same sweep.csv"
else
  fail "--resume of an older layout: $(cat "$tmp/chain-old.err"; diff <(det "$tmp/chain/sweep.csv") <(det "$tmp/chain-old/sweep.csv") | head -4)"
fi
sed 's/pos_err_max_mm\[2\]", "goal"/pos_err_max_mm[3]", "goal"/' "$tmp/chain-sweep.json" >"$tmp/chain-bad.json"
"$mmsim" sweep "$tmp/chain-bad.json" --out "$tmp/chain-bad" >/dev/null 2>"$tmp/chain-bad.err"
rc=$?
if [ $rc -eq 2 ] && grep -qF "objective.key: 'bodies.pos_err_max_mm[3]' is not a summary key, nor a run key's entry KEY[I] of one of the base robot's 3 bodies" "$tmp/chain-bad.err" && [ ! -e "$tmp/chain-bad" ]; then
  pass "an objective on a fourth body of a 3-body chain: exit 2, the field named"
else
  fail "objective past the bodies: rc $rc: $(cat "$tmp/chain-bad.err")"
fi

echo "test_cli_sweep_spatial: $fails failure(s)"
[ "$fails" -eq 0 ]
