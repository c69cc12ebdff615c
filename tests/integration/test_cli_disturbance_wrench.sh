#!/usr/bin/env bash
# Disturbances as a full wrench on any body by name (issue 20, parity): on the LAR and the
# three-body chain every kind (step, pulse, ramp, sine, gust with components keyed x, y, z, mx,
# my, mz, csv rows and a csv file of 6 components) on bodies named LCM, CPM, tip lands in run.csv's
# six wrench columns of that body exactly as the kind's formula gives; `mmsim scenario --normalize`
# keeps the names and the six numbers (its run gives the same run.csv). In 3-D a 3-number F, mean
# or sigma, a gust component keyed tau and an unknown body are refused naming the field; the 2-D
# planar-2x6 robot takes [fx, fy, tau] on a body by name.
# usage: test_cli_disturbance_wrench.sh PATH/TO/mmsim
set -uo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

$py - "$tmp" <<'PY'
import json, os, sys
tmp = sys.argv[1]
def load(path):   # the robot by absolute path: the scenario moves to tmp
    s = json.load(open(path))
    s["robot"] = os.path.abspath(f"robots/{s['robot']}.json")
    return s
open(f"{tmp}/wind6.csv", "w").write("t,fx,fy,fz,mx,my,mz\n0,0,0,0,0,0,0\n0.2,60,-60,120,6,-6,12\n")
dists = [
    {"kind": "step", "target": "CPM", "start": 0.05, "F": [10, -20, 30, 4, -5, 6]},
    {"kind": "pulse", "target": "LCM", "start": 0.1, "duration": 0.1, "F": [0, 0, 500, 0, 0, 0]},
    {"kind": "ramp", "target": "macro", "start": 0.0, "duration": 0.2, "F": [0, 0, 0, 100, 200, 0]},
    {"kind": "sine", "target": "micro", "start": 0.0, "F": [0, 0, 0, 0, 7, 0], "freq_hz": 2.0, "phase_rad": 0.5},
    {"kind": "gust", "target": "LCM", "mean": [1, 2, 3, 4, 5, 6],
     "components": {"z": {"f_hz": [1.5], "amp": [40], "phase": [0.3]}, "mx": {"f_hz": [0.7], "amp": [9], "phase": [1.0]}}},
    {"kind": "csv", "target": "CPM", "rows": [[0, 0, 0, 0, 0, 0, 0], [0.3, 3, 0, -3, 0, 30, 0]], "scale": 2},
    {"kind": "csv", "target": "LCM", "file": "wind6.csv", "scale": 0.5},
]
lar = load("scenarios/lar-spatial.json")
lar["disturbances"] = dists
lar["duration"] = 0.4
json.dump(lar, open(f"{tmp}/lar.json", "w"))
chain = load("scenarios/chain-3.json")
chain["disturbances"] = [{"kind": "step", "target": "tip", "start": 0.05, "F": [1, 2, 3, 0.4, 0.5, 0.6]}]
chain["duration"] = 0.2
json.dump(chain, open(f"{tmp}/chain.json", "w"))
planar = load("scenarios/planar-2x6.json")
planar["disturbances"] = [{"kind": "step", "target": "micro", "start": 0.05, "F": [5, -6, 0.7]}]
planar["duration"] = 0.2
json.dump(planar, open(f"{tmp}/planar.json", "w"))
def bad(name, base, d):
    s = load(base)
    s["disturbances"] = [d]
    json.dump(s, open(f"{tmp}/{name}.json", "w"))
bad("bad-F3", "scenarios/lar-spatial.json", {"kind": "step", "target": "LCM", "F": [1, 2, 3]})
bad("bad-mean3", "scenarios/lar-spatial.json", {"kind": "gust", "target": "LCM", "mean": [1, 2, 3],
                                               "components": {"x": {"f_hz": [1], "amp": [1], "phase": [0]}}})
bad("bad-sigma3", "scenarios/lar-spatial.json", {"kind": "gust", "target": "LCM", "sigma": [1, 2, 3], "f_c_hz": 0.1,
                                                "f_min_hz": 0.01, "f_max_hz": 2, "n": 4})
bad("bad-tau", "scenarios/lar-spatial.json", {"kind": "gust", "target": "LCM", "mean": [0] * 6,
                                             "components": {"tau": {"f_hz": [1], "amp": [1], "phase": [0]}}})
bad("bad-body", "scenarios/chain-3.json", {"kind": "step", "target": "moon", "F": [0] * 6})
bad("bad-rows", "scenarios/lar-spatial.json", {"kind": "csv", "target": "LCM", "rows": [[0, 1, 2, 3]]})
PY

"$mmsim" run --scenario "$tmp/lar.json" --out "$tmp/lar" >/dev/null 2>"$tmp/err" || fail "LAR run: $(cat "$tmp/err")"
"$mmsim" run --scenario "$tmp/chain.json" --out "$tmp/chain" >/dev/null 2>"$tmp/err" || fail "chain run: $(cat "$tmp/err")"
"$mmsim" run --scenario "$tmp/planar.json" --out "$tmp/planar" >/dev/null 2>"$tmp/err" || fail "planar-2x6 run: $(cat "$tmp/err")"
$py - "$tmp" <<'PY' || fail "the wrench columns of run.csv"
import csv, math, sys
tmp = sys.argv[1]
def rows(name):
    r = list(csv.DictReader(open(f"{tmp}/{name}/run.csv")))
    assert len(r) > 10, len(r)
    return r
W = ["F_x_N", "F_y_N", "F_z_N", "M_x_Nm", "M_y_Nm", "M_z_Nm"]
def interp(pts, s):
    if s <= pts[0][0]: return pts[0][1:]
    if s >= pts[-1][0]: return pts[-1][1:]
    w = (s - pts[0][0]) / (pts[1][0] - pts[0][0])
    return [(1 - w) * a + w * b for a, b in zip(pts[0][1:], pts[1][1:])]
def lar(t):
    lcm, cpm = [0.0] * 6, [0.0] * 6
    def add(F, v, k=1.0):
        for i in range(6): F[i] += k * v[i]
    if t >= 0.05: add(cpm, [10, -20, 30, 4, -5, 6])
    if 0.1 <= t < 0.2: add(lcm, [0, 0, 500, 0, 0, 0])
    add(lcm, [0, 0, 0, 100, 200, 0], min(t / 0.2, 1.0))
    add(cpm, [0, 0, 0, 0, 7, 0], math.sin(2 * math.pi * 2.0 * t + 0.5))
    g = [1, 2, 3 + 40 * math.sin(2 * math.pi * 1.5 * t + 0.3), 4 + 9 * math.sin(2 * math.pi * 0.7 * t + 1.0), 5, 6]
    add(lcm, g)
    add(cpm, interp([[0, 0, 0, 0, 0, 0, 0], [0.3, 3, 0, -3, 0, 30, 0]], t), 2)
    add(lcm, interp([[0, 0, 0, 0, 0, 0, 0], [0.2, 60, -60, 120, 6, -6, 12]], t), 0.5)
    return {"LCM": lcm, "CPM": cpm}
n = 0
for r in rows("lar"):
    t = float(r["t_s"])
    if any(abs(t - b) < 1e-9 for b in (0.05, 0.1, 0.2)): continue   # a breakpoint's row: either side
    want = lar(t)
    for b in ("LCM", "CPM"):
        got = [float(r[f"{b}.{w}"]) for w in W]
        assert all(abs(x - y) <= 1e-9 * (1 + abs(y)) for x, y in zip(got, want[b])), (t, b, got, want[b])
    n += 1
late = rows("lar")[-1]
assert float(late["LCM.F_z_N"]) != 0 and float(late["CPM.M_y_Nm"]) != 0, late
tip = [r for r in rows("chain") if float(r["t_s"]) > 0.06]
assert tip and all([float(r[f"tip.{w}"]) for w in W] == [1, 2, 3, 0.4, 0.5, 0.6] for r in tip), tip[0]
assert all(float(r[f"{b}.{w}"]) == 0 for r in tip for b in ("LCM", "CPM") for w in W), "the wrench left the tip"
pl = [r for r in rows("planar") if float(r["t_s"]) > 0.06]
assert all([float(r["micro.F_x_N"]), float(r["micro.F_y_N"]), float(r["micro.M_z_Nm"])] == [5, -6, 0.7] for r in pl), pl[0]
assert "micro.F_z_N" not in pl[0], "a dim-2 robot has 3 wrench columns"
print(f"LAR: {n} rows of 7 disturbances (every kind) on LCM/CPM/macro/micro equal their formulas to 1e-9; "
      f"chain-3: the full wrench on tip; planar-2x6: [fx, fy, tau] on micro")
PY

# --normalize keeps the names and the six numbers: its run has the same wrench columns (the
# robot written inline moves the rest by round-off)
"$mmsim" scenario --normalize "$tmp/lar.json" >"$tmp/lar-n.json" 2>"$tmp/err" || fail "normalize: $(cat "$tmp/err")"
"$mmsim" run --scenario "$tmp/lar-n.json" --out "$tmp/lar-n" >/dev/null 2>"$tmp/err" || fail "normalized run: $(cat "$tmp/err")"
$py - "$tmp" <<'PY' || fail "the normalized scenario's disturbances"
import csv, json, sys
tmp = sys.argv[1]
a, b = json.load(open(f"{tmp}/lar.json"))["disturbances"], json.load(open(f"{tmp}/lar-n.json"))["disturbances"]
names = {"macro": "LCM", "micro": "CPM"}   # the body-named form writes names
assert [names.get(d["target"], d["target"]) for d in a] == [d["target"] for d in b], [d["target"] for d in b]
assert b[0]["F"] == a[0]["F"] and b[4]["mean"] == a[4]["mean"] and sorted(b[4]["components"]) == ["mx", "z"], b[4]
assert b[6]["rows"][1] == [0.2, 60, -60, 120, 6, -6, 12], b[6]["rows"]
ra, rb = (list(csv.DictReader(open(f"{tmp}/{n}/run.csv"))) for n in ("lar", "lar-n"))
cols = [c for c in ra[0] if ".F_" in c or ".M_" in c]
assert len(cols) == 12 and len(ra) == len(rb) and all(x[c] == y[c] for x, y in zip(ra, rb) for c in cols)
print(f"normalize: 7 disturbances by body name, {len(cols)} wrench columns identical in its run")
PY

# --wind-csv FILE --wind-target BODY: a record of 6 components (3-D) or 3 (2-D) on a body by name,
# in place of the scenario's disturbances on that body
printf 't,fx,fy,tau\n0,0,0,0\n0.2,40,-20,8\n' >"$tmp/wind3.csv"
"$mmsim" run --scenario "$tmp/chain.json" --wind-csv "$tmp/wind6.csv" --wind-target tip --wind-scale 2 --out "$tmp/chain-w" \
  >/dev/null 2>"$tmp/err" || fail "chain --wind-csv: $(cat "$tmp/err")"
"$mmsim" run --scenario "$tmp/planar.json" --wind-csv "$tmp/wind3.csv" --wind-target macro --out "$tmp/planar-w" \
  >/dev/null 2>"$tmp/err" || fail "planar-2x6 --wind-csv: $(cat "$tmp/err")"
$py - "$tmp" <<'PY' || fail "the --wind-csv replay"
import csv, sys
tmp = sys.argv[1]
W = ["F_x_N", "F_y_N", "F_z_N", "M_x_Nm", "M_y_Nm", "M_z_Nm"]
rec = [60, -60, 120, 6, -6, 12]
n = 0
for r in csv.DictReader(open(f"{tmp}/chain-w/run.csv")):
    t = float(r["t_s"])
    want = [2 * v * min(t / 0.2, 1.0) for v in rec]   # the scenario's step on the tip is replaced
    got = [float(r[f"tip.{w}"]) for w in W]
    assert all(abs(x - y) <= 1e-9 * (1 + abs(y)) for x, y in zip(got, want)), (t, got, want)
    n += 1
for r in csv.DictReader(open(f"{tmp}/planar-w/run.csv")):
    t = float(r["t_s"])
    k = min(t / 0.2, 1.0)
    got = [float(r[f"macro.{w}"]) for w in ("F_x_N", "F_y_N", "M_z_Nm")]
    assert all(abs(x - y) <= 1e-9 * (1 + abs(y)) for x, y in zip(got, [40 * k, -20 * k, 8 * k])), (t, got)
    if t > 0.06: assert float(r["micro.F_x_N"]) == 5, "the micro's own step went"
print(f"--wind-csv: {n} rows of a 6-component record on the chain's tip, a 3-component one on planar-2x6's macro")
PY
"$mmsim" run --scenario "$tmp/lar.json" --wind-csv "$tmp/wind3.csv" --out "$tmp/lar-w3" >/dev/null 2>"$tmp/err"
[ $? = 2 ] && grep -qF "expected 7 numbers t,fx,fy,fz,mx,my,mz" "$tmp/err" || fail "a 3-component record in 3-D: $(cat "$tmp/err")"
"$mmsim" run --scenario "$tmp/lar.json" --wind-csv "$tmp/wind6.csv" --wind-target moon --out "$tmp/lar-wm" >/dev/null 2>"$tmp/err"
[ $? = 2 ] && grep -qF "wind-target: the robot has no body 'moon'" "$tmp/err" || fail "an unknown --wind-target: $(cat "$tmp/err")"

expect_refused() {   # name, text the message must hold
  "$mmsim" run --scenario "$tmp/$1.json" --out "$tmp/$1" >/dev/null 2>"$tmp/err"
  local rc=$?
  [ "$rc" = 2 ] || fail "$1: exit $rc, want 2"
  grep -qF -- "$2" "$tmp/err" || fail "$1: message $(cat "$tmp/err") does not hold '$2'"
}
expect_refused bad-F3 "disturbances[0].F: a 3-D robot takes the full wrench of 6 numbers [fx, fy, fz, mx, my, mz]"
expect_refused bad-mean3 "disturbances[0].mean: a 3-D robot takes the full wrench of 6 numbers"
expect_refused bad-sigma3 "disturbances[0].sigma: a 3-D robot takes the full wrench of 6 numbers"
expect_refused bad-tau "disturbances[0].components.tau"
expect_refused bad-body "disturbances[0].target: the robot has no body 'moon'"
expect_refused bad-rows "disturbances[0].rows[0]"

[ "$fails" = 0 ] && echo "test_cli_disturbance_wrench: ok"
exit $((fails > 0))
