#!/usr/bin/env bash
# `mmsim model` and `mmsim inverse` on the one model (issue 20): their outputs for the paper robot
# keep today's keys in today's order, and their values equal those of the paper's closed forms
# within 1e-6 relative or 1e-9 absolute. The goldens in data/onemodel were printed by the last
# build that computed with the closed forms (main ed69974, `mmsim model`, `mmsim inverse`) for
# Table 1, a perturbed robot (params-perturbed.json: anchors off the circles, other masses,
# inertias, 10x and 7x the cable densities) and the paper's robot file; inverse.csv is kept
# every 25th row. Then `mmsim model` and `mmsim inverse` on every robot file that has a
# scenario (paper-bodies, planar-2x6, chain-3, LAR): the generic forms, checked for their sizes.
# usage: test_cli_one_model.sh PATH/TO/mmsim   (run from the repository root)
set -uo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
py=/usr/bin/python3
D=tests/integration/data/onemodel
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
pass() { echo "ok: $*"; }

cat >"$tmp/compare.py" <<'PY'
import csv, json, sys
def close(a, b):
    return abs(a - b) <= max(1e-9, 1e-6 * abs(b))
def same(a, b, path="$"):
    """a has b's keys in b's order, and b's numbers within the tolerance"""
    if isinstance(b, dict):
        assert isinstance(a, dict) and list(a) == list(b), f"{path}: keys {list(a)} != {list(b)}"
        for k in b: same(a[k], b[k], f"{path}.{k}")
    elif isinstance(b, list):
        assert isinstance(a, list) and len(a) == len(b), f"{path}: {len(a)} != {len(b)} values"
        for i, (x, y) in enumerate(zip(a, b)): same(x, y, f"{path}[{i}]")
    elif isinstance(b, (int, float)) and not isinstance(b, bool):
        assert isinstance(a, (int, float)) and close(a, b), f"{path}: {a} != {b}"
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"
def same_rows(new, old, step):
    A, B = list(csv.reader(open(new))), list(csv.reader(open(old)))
    assert A[0] == B[0], "inverse.csv header"
    kept = [r for k, r in enumerate(A[1:]) if k % step == 0]
    assert len(kept) == len(B) - 1, (len(kept), len(B) - 1)
    for ra, rb in zip(kept, B[1:]):
        for name, x, y in zip(B[0], ra, rb):
            assert close(float(x), float(y)), f"t = {rb[0]}, {name}: {x} != {y}"
PY

# ---- mmsim model --params / --robot: the goldens -------------------------------------------------
$py - "$mmsim" "$D" "$tmp" <<'PY' && pass "model: keys, order and values of the closed forms (Table 1, perturbed, robot file; 4 states each)" || fail "model differs from the closed forms"
import json, subprocess, sys
sys.path.insert(0, sys.argv[3]); from compare import same
mmsim, D = sys.argv[1:3]
states, golden = json.load(open(D + "/states.json")), json.load(open(D + "/model_golden.json"))
for name, args in (("table1", []), ("perturbed", ["--params", D + "/params-perturbed.json"]), ("robot_file", ["--robot", "robots/paper-2x4rpr.json"])):
    for k, st in enumerate(states):
        out = subprocess.run([mmsim, "model"] + args, input=json.dumps(st), capture_output=True, text=True, check=True).stdout
        same(json.loads(out), golden[name][k], f"{name}[{k}]")
# the test can fail: a 1e-5 change of one density is seen
p = json.load(open(D + "/params-perturbed.json")); p["rho_m"] *= 1 + 1e-5
open(sys.argv[3] + "/p.json", "w").write(json.dumps(p))
out = subprocess.run([mmsim, "model", "--params", sys.argv[3] + "/p.json"], input=json.dumps(states[3]), capture_output=True, text=True, check=True).stdout
try:
    same(json.loads(out), golden["perturbed"][3])
except AssertionError:
    pass
else:
    raise SystemExit("a changed density went unseen")
PY

# ---- mmsim inverse of a short-form scenario: the goldens -----------------------------------------
for tag in paper perturbed; do
  sc=scenarios/paper.json; [ $tag = perturbed ] && sc=$D/paper-perturbed.json
  if ! "$mmsim" inverse --scenario "$sc" --out "$tmp/$tag" >/dev/null 2>"$tmp/err"; then
    fail "inverse $tag: $(cat "$tmp/err")"
    continue
  fi
  $py - "$tmp" "$tmp/$tag" "$D/inverse_${tag}_summary.json" "$D/inverse_${tag}_rows.csv" <<'PY' && pass "inverse $tag: summary.json and inverse.csv keep their keys, columns and the closed forms' values" || fail "inverse $tag differs from the closed forms"
import json, sys
sys.path.insert(0, sys.argv[1]); from compare import same, same_rows
out, summary, rows = sys.argv[2:5]
same(json.load(open(out + "/summary.json")), json.load(open(summary)))
same_rows(out + "/inverse.csv", rows, 25)
PY
done

# ---- every robot file: mmsim model and mmsim inverse in the generic form ------------------------
# the generic state of a robot at its home pose, at rest: p, q of every body; in 2-D q = [x, y, phi]
$py - "$mmsim" <<'PY' && pass "model: the generic form for paper-2x4rpr, planar-2x6, chain-3 and lar-spatial" || fail "model on the robot files"
import json, subprocess, sys
mmsim = sys.argv[1]
for f in ("paper-2x4rpr", "planar-2x6", "chain-3", "lar-spatial"):
    r = json.load(open(f"robots/{f}.json"))
    nb, nc = len(r["bodies"]), len(r["cables"])
    dim = r.get("dim", 3)
    home = lambda b: b["position"]
    if dim == 2:
        st = {"q": [x for b in r["bodies"] for x in home(b)[:2] + [0]], "tau": [100] * nc, "F_ext": [[1, 2, 3]] * nb}
    else:
        st = {"bodies": [{"p": home(b), "q": [1, 0, 0, 0]} for b in r["bodies"]], "tau": [100] * nc}
    res = subprocess.run([mmsim, "model", "--robot", f"robots/{f}.json"], input=json.dumps(st), capture_output=True, text=True)
    assert res.returncode == 0, (f, res.stderr)
    out = json.loads(res.stdout)
    rows = 3 if dim == 2 else 6
    assert len(out["cables"]) == nc and len(out["residual"]) == nb and all(len(x) == rows for x in out["residual"]), f
    assert len(out["W"]) == rows * nb and all(len(x) == nc for x in out["W"]), f
    assert len(out["mass_matrix"]) == rows * nb and len(out["bias"]) == rows * nb, f
PY
for sc in paper-bodies planar-2x6 chain-3 lar-spatial; do
  if ! "$mmsim" inverse --scenario scenarios/$sc.json --out "$tmp/i-$sc" >/dev/null 2>"$tmp/err"; then
    fail "inverse $sc: $(cat "$tmp/err")"
    continue
  fi
  $py - "$tmp/i-$sc" scenarios/$sc.json <<'PY' && pass "inverse $sc: the robot's columns, tensions per body by name, Figs 9-14" || fail "inverse $sc"
import csv, json, math, sys, os
out, sc = sys.argv[1:3]
s, scen = json.load(open(out + "/summary.json")), json.load(open(sc))
rp = scen["robot"] if scen["robot"].endswith(".json") else "robots/" + scen["robot"] + ".json"
r = json.load(open(rp))
dim, nb, nc = r.get("dim", 3), len(r["bodies"]), len(r["cables"])
rows = list(csv.reader(open(out + "/inverse.csv")))
nk = 3 if dim == 2 else 6
assert len(rows[0]) == 1 + nk * nb + 2 * nc, len(rows[0])
assert rows[0][1] == r["bodies"][0]["name"] + ".F_t0"
assert len(rows) - 1 == s["samples"] == int(math.floor(scen["duration"] * scen["output_rate"] + 1e-9)) + 1
for j, st in enumerate(("macro", "micro")[:min(nb, 2)]):
    mine = [c for c in r["cables"] if c["body"] == r["bodies"][j]["name"]]
    assert len(s[st]["F_peak"]) == nk and len(s[st]["tau_peak"]) == len(s[st]["cables"]) == len(mine), st
    assert all(x >= 0 for x in s[st]["F_peak"]), st
assert s["svd_fallbacks"] == 0
for k in range(9, 15):
    if nb > 1 or k not in (11, 12):
        assert "Fig. %d" % k in open(out + "/fig%02d.svg" % k).read(), k
PY
done

[ "$fails" = 0 ] && echo "test_cli_one_model: ok"
exit $((fails > 0))
