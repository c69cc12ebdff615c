#!/usr/bin/env bash
# mmsim run --eigen on the generic stack (issue 20): the paper's robot in the body-named form
# gives the planar stack's linearized loop (eigenvalues, masses, damping); the LAR, the
# three-body chain and the 2x6 planar robot give stable loops of 12 (24, 36, 12) states whose
# eigenvalues are close to the per-axis roots of M_ii s^2 + K_D s + K_P; on winches (issue 23:
# one more state per winch) and on catenary tethers the linearization of the run's own equations
# predicts the decay of a simulated step response, which the rigid LAR's eigenvalues do not.
# usage: test_cli_eigen_spatial.sh PATH/TO/mmsim   (run from the repository root)
set -uo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
pass() { echo "ok: $*"; }
py=/usr/bin/python3; [ -x "$py" ] || py=python3

for s in paper paper-bodies lar-spatial chain-3 planar-2x6; do
  "$mmsim" run --eigen --scenario "scenarios/$s.json" >"$tmp/$s.json" 2>"$tmp/$s.err" || fail "$s --eigen: $(cat "$tmp/$s.err")"
done
"$py" - "$tmp/paper.json" "$tmp/paper-bodies.json" <<'PY' && pass "paper robot: the generic stack's linearized loop equals the planar stack's (12 eigenvalues, M_ii, zeta)" || fail "paper: generic vs planar eigen"
import json, sys
p, g = (json.load(open(f)) for f in sys.argv[1:3])
assert len(p["eigenvalues"]) == len(g["eigenvalues"]) == 12
for a, b in zip(p["eigenvalues"], g["eigenvalues"]):
    # the slow poles -K_P/K_D = -0.01 1/s come out of central differences to 1e-7
    assert abs(a["re"] - b["re"]) <= 1e-6 * abs(a["re"]) + 1e-8 and abs(a["im"] - b["im"]) <= 1e-6 * abs(a["re"]), (a, b)
for a, b in zip(p["axes"], g["axes"]):
    assert abs(a["mass"] - b["mass"]) <= 1e-9 * a["mass"] and abs(a["zeta"] - b["zeta"]) <= 1e-9 * a["zeta"], (a, b)
assert [a["axis"] for a in g["axes"]] == ["macro.x", "macro.y", "macro.angle", "micro.x", "micro.y", "micro.angle"]
PY
for spec in "lar-spatial 24" "chain-3 36" "planar-2x6 12"; do
  set -- $spec
  "$py" - "$tmp/$1.json" "$2" <<'PY' && pass "$1: $2 eigenvalues, all stable, near the per-axis roots" || fail "$1 eigen"
import json, sys
g, n = json.load(open(sys.argv[1])), int(sys.argv[2])
ev = g["eigenvalues"]
assert len(ev) == n and len(g["axes"]) == n // 2, (len(ev), len(g["axes"]))
assert all(e["re"] < 0 for e in ev), "unstable"
roots = sorted(r["re"] for a in g["axes"] for r in a["roots"])
eig = sorted(e["re"] for e in ev)
assert all(abs(a - b) <= 0.05 * abs(b) for a, b in zip(roots, eig)), (roots, eig)
PY
done
"$py" - "$tmp/lar-spatial.json" <<'PY' && pass "LAR: the axes by body and world axis, damping about 1 (the scenario's gains), not stiff" || fail "LAR axes"
import json, sys
g = json.load(open(sys.argv[1]))
assert [a["axis"] for a in g["axes"]][:6] == ["LCM.x", "LCM.y", "LCM.z", "LCM.rx", "LCM.ry", "LCM.rz"]
assert all(0.9 < a["zeta"] < 1.1 for a in g["axes"]), [a["zeta"] for a in g["axes"]]
assert g["stiffness_ratio"] < 100 and g["pose"][2] == 500, (g["stiffness_ratio"], g["pose"][:3])
PY
# ---- winches and catenaries: a 500 N step on the LCM along x at t = 0.5 s, home held, 10 s ----
"$py" - "$tmp" "$PWD" <<'PY'
import json, sys
tmp, root = sys.argv[1], sys.argv[2]
for s in ("lar-spatial", "lar-winches", "lar-catenary"):
    sc = json.load(open(f"{root}/scenarios/{s}.json"))
    sc["trajectory"] = {"duration": 1, "bodies": {"LCM": {"from": [0, 0, 500], "to": [0, 0, 500]},
                                                  "CPM": {"from": [0, 0, 485], "to": [0, 0, 485]}}}
    sc["disturbances"] = [{"kind": "step", "target": "LCM", "start": 0.5, "F": [500, 0, 0, 0, 0, 0]}]
    sc["duration"], sc["output_rate"] = 10, 50
    sc["robot"] = f"{root}/robots/{sc['robot']}.json"
    json.dump(sc, open(f"{tmp}/step-{s}.json", "w"))
PY
for s in lar-spatial lar-winches lar-catenary; do
  "$mmsim" run --eigen --scenario "$tmp/step-$s.json" >"$tmp/step-$s.eig" 2>"$tmp/step-$s.err" || fail "$s --eigen: $(cat "$tmp/step-$s.err")"
  "$mmsim" run --scenario "$tmp/step-$s.json" --out "$tmp/step-$s" >/dev/null 2>>"$tmp/step-$s.err" || fail "$s step run: $(cat "$tmp/step-$s.err")"
done
for spec in "lar-winches 32" "lar-catenary 24"; do
  set -- $spec
  "$py" - "$tmp" "$1" "$2" <<'PY' && pass "$1: $2 states; the step response's decay is the linearization's" || fail "$1: eigenvalues vs the step response"
import csv, json, math, sys
tmp, s, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
g, rigid = json.load(open(f"{tmp}/step-{s}.eig")), json.load(open(f"{tmp}/step-lar-spatial.eig"))
ev = g["eigenvalues"]
assert len(ev) == n and all(e["re"] < 0 for e in ev), (len(ev), max(e["re"] for e in ev))
assert len(g["winches"]) == (8 if "winches" in s else 0) and all(w["tau_N"] > 0 for w in g["winches"]), g["winches"]
rows = list(csv.DictReader(open(f"{tmp}/step-{s}/run.csv")))
t = [float(r["t_s"]) for r in rows]
x = [float(r["LCM.x_m"]) for r in rows]
def v(T):   # the LCM's x velocity at T (central difference of the 50 Hz samples)
    i = min(range(1, len(t) - 1), key=lambda i: abs(t[i] - T))
    return (x[i + 1] - x[i - 1]) / (t[i + 1] - t[i - 1])
rate = math.log(abs(v(3.0)) / abs(v(6.0))) / 3.0   # 1/s: the tail's decay, whatever the final value
near = min((abs(-e["re"] - rate) / rate, e["re"]) for e in ev)
near_rigid = min((abs(-e["re"] - rate) / rate, e["re"]) for e in rigid["eigenvalues"])
print(f"  {s}: tail decay {rate:.4f} 1/s; nearest eigenvalue {near[1]:.4f} ({100 * near[0]:.1f} % off); "
      f"the rigid LAR's nearest {near_rigid[1]:.4f} ({100 * near_rigid[0]:.1f} % off)")
assert near[0] < 0.03, near
assert near_rigid[0] > 0.08, near_rigid
PY
done

[ $fails -eq 0 ] || { echo "test_cli_eigen_spatial: $fails failure(s)"; exit 1; }
echo "test_cli_eigen_spatial: all passed"
