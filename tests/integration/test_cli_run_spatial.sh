#!/usr/bin/env bash
# `mmsim run` / `mmsim inverse` with robot files: the planar paper scenario, now run on the generic
# model (issue 20), still gives the run.csv of the planar stack before the robot files (every 50th
# row kept in data/paper_run_reference.csv) within the issue's contract, 1e-6 of each column's
# largest magnitude (the two stacks' error control differ: measured 1e-8), a scenario naming robots/paper-2x4rpr.json gives the same bytes as its
# "params", the spatial LAR runs with the summaries' keys and every cable taut, its inverse study
# writes the planar study's keys, and bad spatial scenarios exit 2 naming the field.
# Uses Debian's /usr/bin/python3.
# usage: test_cli_run_spatial.sh PATH/TO/mmsim
set -uo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
root=$(pwd)

"$mmsim" run --scenario scenarios/paper.json --out "$tmp/paper" >/dev/null 2>"$tmp/err" || fail "paper run: $(cat "$tmp/err")"
$py - "$tmp/paper/run.csv" tests/integration/data/paper_run_reference.csv <<'PY' || fail "paper run.csv differs from the reference"
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
ref = list(csv.reader(open(sys.argv[2])))
assert rows[0] == ref[0], "header changed"
body = rows[1:]
kept = [body[i] for i in range(0, len(body), 50)]
assert len(kept) == len(ref) - 1, (len(kept), len(ref) - 1)
got = [list(map(float, r)) for r in kept]
want = [list(map(float, r)) for r in ref[1:]]
worst = 0.0
for c, name in enumerate(ref[0]):
    top = max(abs(r[c]) for r in want)
    d = max(abs(x[c] - y[c]) for x, y in zip(got, want))
    assert d <= 1e-6 * top, (name, d, top)
    worst = max(worst, d / top if top else 0.0)
print(f"paper run.csv vs the planar stack's reference: within {worst:.2g} of the column maxima")
PY

# the same scenario with "robot" instead of "params": identical bytes
$py - scenarios/paper.json "$tmp/paper-robot.json" "$root/robots/paper-2x4rpr.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
del s["params"]
s["robot"] = sys.argv[3]
json.dump(s, open(sys.argv[2], "w"))
PY
"$mmsim" run --scenario "$tmp/paper-robot.json" --out "$tmp/paper-robot" >/dev/null 2>"$tmp/err" || fail "paper robot-file run: $(cat "$tmp/err")"
cmp -s "$tmp/paper/run.csv" "$tmp/paper-robot/run.csv" || fail "robots/paper-2x4rpr.json does not give the params' run.csv"

# the robot inline instead of a file name: the same run, and a sweep reaches its fields by path
$py - "$tmp/paper-robot.json" "$root/robots/paper-2x4rpr.json" "$tmp/paper-inline.json" "$tmp/sweep.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["robot"] = json.load(open(sys.argv[2]))
json.dump(s, open(sys.argv[3], "w"))
s["duration"] = 1.0
json.dump(s, open(sys.argv[3].replace(".json", "-1s.json"), "w"))
json.dump({"description": "the macro platform's mass, a robot field reached by path",
           "scenario": sys.argv[3].replace(".json", "-1s.json"),
           "grid": {"robot.bodies[0].mass": [2500, 5000]}}, open(sys.argv[4], "w"))
PY
"$mmsim" run --scenario "$tmp/paper-inline.json" --out "$tmp/paper-inline" >/dev/null 2>"$tmp/err" || fail "inline robot run: $(cat "$tmp/err")"
cmp -s "$tmp/paper/run.csv" "$tmp/paper-inline/run.csv" || fail "an inline robot does not give the file's run.csv"
if "$mmsim" sweep "$tmp/sweep.json" --out "$tmp/sw" >/dev/null 2>"$tmp/err"; then
  "$mmsim" sweep "$tmp/sweep.json" --scenario-of 1 >"$tmp/sw1.json" 2>"$tmp/err" || fail "--scenario-of: $(cat "$tmp/err")"
  $py - "$tmp/sw/sweep.csv" "$tmp/sw1.json" <<'PY' || fail "the sweep over robot.bodies[0].mass"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["status"] for r in rows] == ["ok", "ok"], rows
assert json.load(open(sys.argv[2]))["params"]["M"] == 5000   # the run's scenario, resolved
assert rows[0]["macro.pos_err_max_mm"] != rows[1]["macro.pos_err_max_mm"], "the mass changed nothing"
PY
else
  fail "sweep over robot.bodies[0].mass: $(cat "$tmp/err")"
fi

# the LAR: every planar summary key, the lift keeps every cable taut, |q| stays 1
if ! "$mmsim" run --scenario scenarios/lar-spatial.json --out "$tmp/lar" --assert 'micro.tau_min_N > 0' \
     --assert 'macro.tau_min_N > 0' --assert 'solver.quat_norm_drift_max < 1e-9' --assert 'saturated_fraction <= 0' \
     >"$tmp/out" 2>"$tmp/err"; then
  fail "LAR run: $(cat "$tmp/err")"
else
  $py - "$tmp/paper/summary.json" "$tmp/lar/summary.json" "$tmp/lar/run.csv" <<'PY' || fail "LAR summary or run.csv"
import csv, json, sys
p, l = (json.load(open(f)) for f in sys.argv[1:3])
def keys(d, pre=""):
    return {pre + k for k, v in d.items() if not isinstance(v, dict)} | {x for k, v in d.items() if isinstance(v, dict) for x in keys(v, pre + k + ".")}
# plus the cables' and the bodies' names (lists) and every body's figures by index (the run keys bodies.*)
per_body = {"bodies." + k for k in ("pos_err_max_mm", "rot_err_max_deg", "pos_err_final_mm", "rot_err_final_deg",
                                    "pos_err_rms_mm", "tau_peak_N", "tau_min_N")}
assert keys(p) == keys(l) - {"cable_names", "body_names"} - per_body, keys(p) ^ keys(l)
assert "bodies" not in p and "body_names" not in p   # the short form keeps the planar stack's keys
assert l["body_names"] == ["LCM", "CPM"]
for j, stage in enumerate(("macro", "micro")):
    for k in ("pos_err_max_mm", "rot_err_max_deg", "pos_err_final_mm", "rot_err_final_deg", "pos_err_rms_mm",
              "tau_peak_N", "tau_min_N"):
        assert l["bodies"][k][j] == l[stage][k], (stage, k, l["bodies"][k], l[stage][k])
assert l["status"] == "ok" and l["samples"] == 1501
assert 0 < l["micro"]["pos_err_max_mm"] < l["macro"]["pos_err_max_mm"]
rows = list(csv.reader(open(sys.argv[3])))
assert len(rows) == 1502 and len(rows[0]) == 1 + 2 * 15 + 16 + 2 * 6, len(rows[0])   # 3-D: the full wrench per body
assert rows[0][1] == "LCM.x_m" and "CPM.yaw_deg" in rows[0]
final = dict(zip(rows[0], map(float, rows[-1])))
assert abs(final["LCM.x_d_m"] - 10) < 1e-12 and abs(final["LCM.y_d_m"] + 5) < 1e-12
assert abs(final["CPM.yaw_deg"] - 2) < 1e-3, final["CPM.yaw_deg"]
PY
fi
"$mmsim" run --scenario scenarios/lar-spatial.json --out "$tmp/lar2" --duration 1 --assert 'duration_s > 2' >/dev/null 2>&1
[ $? = 1 ] || fail "a failed --assert on a spatial run does not exit 1"

# the inverse study
if ! "$mmsim" inverse --scenario scenarios/lar-spatial.json --out "$tmp/inv" >/dev/null 2>"$tmp/err"; then
  fail "LAR inverse: $(cat "$tmp/err")"
else
  $py - "$tmp/inv/summary.json" "$tmp/inv/inverse.csv" <<'PY' || fail "LAR inverse summary"
import json, sys
s = json.load(open(sys.argv[1]))
for st in ("macro", "micro"):
    for k in ("F_peak", "F_peak_no_limb", "limb_share", "tau_peak", "tau_peak_no_limb"):
        assert k in s[st], (st, k)
    assert len(s[st]["F_peak"]) == 6 and len(s[st]["tau_peak"]) == 8
    # the cables of tau_peak by name: the robot file has none, so its bodies' initials and counts
    assert s[st]["cables"] == [("L" if st == "macro" else "C") + str(k) for k in range(1, 9)], s[st]["cables"]
assert {"F_peak", "share", "tau_peak", "push_fraction"} <= set(s["disturbance"])
assert s["samples"] == 1501 and s["push_fraction"] == 0
PY
fi

# bad spatial scenarios: exit 2, the field named
bad() {   # expected-substring, python edit of the scenario dict s
  local want=$1 edit=$2 rc=0
  $py - scenarios/lar-spatial.json "$tmp/bad.json" "$root" "$edit" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["robot"] = sys.argv[3] + "/robots/lar-spatial.json"
exec(sys.argv[4])
json.dump(s, open(sys.argv[2], "w"))
PY
  "$mmsim" run --scenario "$tmp/bad.json" --out "$tmp/bad" >/dev/null 2>"$tmp/err" || rc=$?
  [ "$rc" = 2 ] || fail "'$want': exit status $rc, want 2"
  grep -qF -- "$want" "$tmp/err" || fail "'$want' not in: $(cat "$tmp/err")"
}
bad "gains.CPM: missing" 'del s["gains"]["CPM"]'
bad "gains.LCM.kp: expected an array of 6 numbers" 's["gains"]["LCM"]["kp"] = [1, 2, 3]'
bad "trajectory.bodies.XYZ: no body of that name" 's["trajectory"]["bodies"]["XYZ"] = {}'
bad "tau_min.CPM: expected a number" 's["tau_min"]["CPM"] = "x"'
bad "resolver: expected" 's["resolver"] = "magic"'
bad "disturbances[0].kind" 's["disturbances"][0]["kind"] = "storm"'
bad "robot: cannot read" 's["robot"] = "no/such/robot.json"'
# a robot's name that is no file of the robots folder beside the scenario's: said so, not taken for
# the short form (which would refuse the body-named keys as unknown)
bad "robot: no robot 'lar-nowhere' in $tmp/../robots" 's["robot"] = "lar-nowhere"; s["controller"] = {"law": "pd"}'
bad "colour: unknown key" 's["colour"] = 1'

# cables that cannot push: the LAR's tethers [0, 5e4] N, its CPM cables [0, 5e3] N. The shipped
# run never pushes, so it is byte for byte the run with the bilateral limits of before; with a
# fifth of the aerostat's lift the tethers go slack, and the summary says so (with bilateral
# limits the same run has cables pushing, and says that)
$py - "$root/robots/lar-spatial.json" "$root/scenarios/lar-spatial.json" "$tmp" <<'PY' || fail "LAR tension limits"
import json, sys, copy
robot, scen, tmp = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), sys.argv[3]
lims = [c["tension_limits"] for c in robot["cables"]]
assert lims == [[0, 5e4]] * 8 + [[0, 5e3]] * 8, lims
def write(name, robot, lift):
    r = copy.deepcopy(robot)
    r["loads"][0]["force"][2] *= lift
    s = dict(scen, robot=r, name=name)
    json.dump(s, open(f"{tmp}/{name}.json", "w"))
bilateral = copy.deepcopy(robot)
for c in bilateral["cables"]:
    c["tension_limits"] = [-c["tension_limits"][1], c["tension_limits"][1]]
write("lar-bilateral", bilateral, 1.0)
write("lar-lowlift", robot, 0.2)
write("lar-lowlift-bilateral", bilateral, 0.2)
PY
"$mmsim" run --scenario scenarios/lar-spatial.json --out "$tmp/lar-u" >"$tmp/lar-u.out" 2>"$tmp/err" || fail "LAR: $(cat "$tmp/err")"
for v in lar-bilateral lar-lowlift lar-lowlift-bilateral; do
  "$mmsim" run --scenario "$tmp/$v.json" --duration 5 --out "$tmp/$v" >"$tmp/$v.out" 2>"$tmp/err" || fail "$v: $(cat "$tmp/err")"
done
"$mmsim" run --scenario "$tmp/lar-bilateral.json" --out "$tmp/lar-bilateral" >/dev/null 2>"$tmp/err" || fail "lar-bilateral: $(cat "$tmp/err")"
cmp -s "$tmp/lar-u/run.csv" "$tmp/lar-bilateral/run.csv" || fail "LAR run.csv changed with the tension limits [0, max]"
$py - "$tmp" <<'PY' || fail "LAR summaries and warnings"
import json, sys
d = sys.argv[1]
u, b = (json.load(open(f"{d}/{n}/summary.json")) for n in ("lar-u", "lar-bilateral"))
for s in (u, b):
    for k in ("solver", ):
        s[k].pop("wall_s"), s[k].pop("realtime_factor")
assert u == dict(b, scenario=u["scenario"]), "LAR summary changed with the tension limits [0, max]"
assert u["warnings"] == [] and u["macro"]["tau_min_N"] > 0 and u["micro"]["tau_min_N"] > 0, u["warnings"]
slack, push = (json.load(open(f"{d}/{n}/summary.json")) for n in ("lar-lowlift", "lar-lowlift-bilateral"))
assert slack["macro"]["tau_min_N"] >= 0 and slack["push_fraction"] > 0, (slack["macro"], slack["push_fraction"])
assert any("held them there (slack" in w for w in slack["warnings"]), slack["warnings"]
assert push["macro"]["tau_min_N"] < 0 and any(w.startswith("macro cables pushed") for w in push["warnings"]), push["warnings"]
print(f"LAR: tension limits [0, max] leave the run as it was (run.csv identical, lowest tensions "
      f"{u['macro']['tau_min_N']:.5g} N, {u['micro']['tau_min_N']:.5g} N); at 20 % lift: slack at "
      f"{slack['push_fraction']:.3g} of the samples, bilateral: tension down to {push['macro']['tau_min_N']:.5g} N")
PY
grep -q "warning: the resolver asked cables to push" "$tmp/lar-lowlift.out" || fail "the low-lift run prints no warning: $(cat "$tmp/lar-lowlift.out")"

# summary.json names the cables as the robot file does (issue 25): the LAR's default L1..L8,
# C1..C8, and a name given in the file
"$mmsim" run --scenario scenarios/lar-spatial.json --duration 0.05 --out "$tmp/names" >/dev/null 2>"$tmp/err" || fail "names run: $(cat "$tmp/err")"
$py - "$tmp/names/summary.json" robots/lar-spatial.json "$tmp" <<'PY' || fail "summary.json cable_names"
import json, sys, subprocess, os
names = json.load(open(sys.argv[1]))["cable_names"]
assert names == [f"L{i}" for i in range(1, 9)] + [f"C{i}" for i in range(1, 9)], names
robot = json.load(open(sys.argv[2]))
robot["cables"][3]["name"] = 'tether "4"'
tmp = sys.argv[3]
json.dump(robot, open(os.path.join(tmp, "named.json"), "w"))
sc = json.load(open("scenarios/lar-spatial.json"))
sc["robot"] = os.path.join(tmp, "named.json")
sc["duration"] = 0.05
json.dump(sc, open(os.path.join(tmp, "named-sc.json"), "w"))
subprocess.run([os.environ.get("MMSIM", "build/mmsim"), "run", "--scenario", os.path.join(tmp, "named-sc.json"),
                "--out", os.path.join(tmp, "named")], check=True, capture_output=True)
got = json.load(open(os.path.join(tmp, "named", "summary.json")))["cable_names"]
assert got[3] == 'tether "4"' and got[4] == "L5", got
PY

# the design wind with the tension LP: more drag on the LCM than its tethers can take at times, and the LP
# then solved stage by stage keeps the CPM's wrench exact; the one LP lost the CPM here (572 mm at 2 s, 9 m
# in 60 s) by putting part of the LCM's infeasible wrench onto it (issue 23, docs/sim.md)
"$mmsim" run --scenario scenarios/lar-wind.json --resolver feasible --duration 20 --out "$tmp/wind" \
  --assert "micro.pos_err_max_mm <= 10" --assert "macro.tau_min_N >= 100" >/dev/null 2>"$tmp/err" \
  || fail "design wind with the LP: the CPM not held: $(cat "$tmp/err")"

# one `mmsim run` for both forms (issue 20, "one runner"): one help that names --wind-target BODY and
# --robot; a body-named run prints each assertion that holds, as a short-form run does; an unknown
# body names the robot's bodies; --robot on a short-form scenario is refused naming --robot
"$mmsim" run --help >"$tmp/help" || fail "run --help"
grep -qF -- "--wind-target BODY" "$tmp/help" && grep -qF -- "--robot FILE" "$tmp/help" && grep -qF "spatial_errors.svg" "$tmp/help" \
  || fail "run --help does not describe both forms: $(head -3 "$tmp/help")"
"$mmsim" run --scenario scenarios/lar-spatial.json --duration 0.05 --out "$tmp/asserts" --assert "status == ok" \
  --assert "macro.pos_err_max_mm < 1000" >"$tmp/out" 2>"$tmp/err" || fail "asserts run: $(cat "$tmp/err")"
[ "$(grep -c '^assert ok: ' "$tmp/out")" = 2 ] || fail "a body-named run does not print its assertions: $(cat "$tmp/out")"
for sc in scenarios/lar-spatial.json scenarios/paper.json; do
  "$mmsim" run --scenario $sc --wind-csv /dev/null --wind-target moon --out "$tmp/moon" >/dev/null 2>"$tmp/err"
  [ $? = 2 ] && grep -qE "wind-target: the robot has no body 'moon' \(its bodies: (LCM, CPM|macro, micro)\)" "$tmp/err" \
    || fail "--wind-target moon on $sc: $(cat "$tmp/err")"
done
"$mmsim" run --scenario scenarios/paper.json --robot robots/paper-2x4rpr.json --out "$tmp/rob" >/dev/null 2>"$tmp/err"
[ $? = 2 ] && grep -qF -- "--robot: needs a body-named scenario" "$tmp/err" || fail "--robot on the short form: $(cat "$tmp/err")"

# the paper's section 2 workspace bound is the robot's data ("workspace": true in robots/paper-2x4rpr.json):
# a push of the micro platform out of its disc ends the body-named run exactly where it ends the short form's
"$py" - "$tmp" <<'PY'
import json, sys
tmp = sys.argv[1]
push = [{"kind": "step", "target": "micro", "start": 0, "F": [10000, 0, 0]}]
for src, dst in (("scenarios/paper.json", "push-short.json"), ("scenarios/paper-bodies.json", "push-bodies.json")):
    s = json.load(open(src))
    s["duration"], s["disturbances"] = 1.2, push
    if "robot" in s:
        s["robot"] = "robots/paper-2x4rpr.json"
    json.dump(s, open(f"{tmp}/{dst}", "w"))
PY
for f in short bodies; do
  "$mmsim" run --scenario "$tmp/push-$f.json" --out "$tmp/push-$f" >/dev/null 2>"$tmp/push-$f.err"
  echo $? >"$tmp/push-$f.rc"
done
[ "$(cat "$tmp/push-short.rc") $(cat "$tmp/push-bodies.rc")" = "3 3" ] && grep -q "micro left the workspace" "$tmp/push-bodies.err" &&
  cmp -s "$tmp/push-short.err" "$tmp/push-bodies.err" || fail "the workspace bound, short vs body-named: $(cat "$tmp"/push-*.err)"

# a chain of three bodies: summary.json's bodies.* holds the tip too (each maximum that of its
# run.csv column), --assert takes it by index, stdout names every body
if ! "$mmsim" run --scenario scenarios/chain-3.json --out "$tmp/chain" --assert 'bodies.pos_err_max_mm[2] < 100' \
     >"$tmp/chain.out" 2>"$tmp/chain.err"; then
  fail "chain-3 run: $(cat "$tmp/chain.err")"
else
  grep -q "^  tip error max" "$tmp/chain.out" && grep -q "assert ok: bodies.pos_err_max_mm\[2\]" "$tmp/chain.out" ||
    fail "chain-3 stdout: $(cat "$tmp/chain.out")"
  "$py" - "$tmp/chain/summary.json" "$tmp/chain/run.csv" robots/chain-3.json <<'PY' || fail "chain-3 summary bodies.*"
import csv, json, sys
s, rows, robot = json.load(open(sys.argv[1])), list(csv.DictReader(open(sys.argv[2]))), json.load(open(sys.argv[3]))
assert s["body_names"] == ["LCM", "CPM", "tip"], s["body_names"]
for j, name in enumerate(s["body_names"]):
    col = max(float(r[f"{name}.pos_err_mm"]) for r in rows)
    assert abs(s["bodies"]["pos_err_max_mm"][j] - col) <= 1e-6 * max(col, 1e-3), (name, s["bodies"]["pos_err_max_mm"][j], col)
    mine = [i for i, c in enumerate(robot["cables"]) if c["body"] == name]
    lo = min(float(r[f"tau{i}_N"]) for r in rows for i in mine)
    assert abs(s["bodies"]["tau_min_N"][j] - lo) <= 1e-6 * abs(lo), (name, s["bodies"]["tau_min_N"][j], lo)
print("chain-3: bodies.pos_err_max_mm", s["bodies"]["pos_err_max_mm"])
PY
fi
"$mmsim" run --scenario scenarios/chain-3.json --duration 0.1 --out "$tmp/chain2" --assert 'bodies.pos_err_max_mm[3] < 1' \
  >"$tmp/chain2.out" 2>&1
[ $? = 1 ] && grep -q "the list has 3 values" "$tmp/chain2.out" || fail "an index past the bodies: $(cat "$tmp/chain2.out")"

[ "$fails" = 0 ] && echo "test_cli_run_spatial: ok"
exit $((fails > 0))
