#!/usr/bin/env bash
# `mmsim inverse` end to end ($1 = the mmsim binary): the paper scenario's inverse.csv (header,
# one row per sample at the output rate over 15 s), summary.json (the keys of issue 3, the
# shares in their bands), Figs 9-14 as SVG that parse as XML; a 3-body robot's summary by body;
# --rate; bad input exits 2.
set -euo pipefail
MMSIM=$(realpath "${1:?usage: test_cli_inverse.sh MMSIM}")
cd "$(dirname "$0")/../.."   # the repo root: the default scenario is scenarios/paper.json
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
fail() { echo "test_cli_inverse: $*" >&2; exit 1; }

"$MMSIM" inverse --out "$OUT/paper" || fail "mmsim inverse failed"

/usr/bin/python3 - "$OUT/paper" scenarios/paper.json <<'EOF' || fail "checks failed"
import csv, json, math, sys, xml.etree.ElementTree as ET
out, scenario = sys.argv[1], sys.argv[2]
sc = json.load(open(scenario))
n_expected = int(math.floor(sc["duration"] * sc["output_rate"] + 1e-9)) + 1
assert n_expected == 1501, n_expected

def axes(p, ang): return [f"{p}_x_N", f"{p}_y_N", f"{p}_{ang}_Nm"]
def cables(p): return [f"{p}{i}_N" for i in range(1, 5)]
issue_cols = (["t_s"] + axes("F_M", "phi") + axes("F_M_nolimb", "phi") + axes("F_m", "psi")
              + cables("tau_A") + cables("tau_A_nolimb") + cables("tau_a")
              + axes("F_D", "tau") + axes("F_d", "tau"))
rows = list(csv.reader(open(f"{out}/inverse.csv")))
header, data = rows[0], rows[1:]
assert header[:len(issue_cols)] == issue_cols, header[:len(issue_cols)]
assert len(set(header)) == len(header), "duplicate column names"
assert len(data) == n_expected, f"{len(data)} rows, expected {n_expected}"
assert all(len(r) == len(header) for r in data)
t = [float(r[0]) for r in data]
assert t[0] == 0 and abs(t[-1] - sc["duration"]) < 1e-9
assert all(b > a for a, b in zip(t, t[1:]))
vals = [[float(v) for v in r] for r in data]
assert all(math.isfinite(v) for r in vals for v in r)
col = {name: i for i, name in enumerate(header)}
# the rigid macro platform needs M Xdd = 2500 kg * 0.06 m/s^2 at t = 0
assert abs(vals[0][col["F_M_nolimb_x_N"]] - 150) < 1e-6, vals[0][col["F_M_nolimb_x_N"]]
# with the gust the cables apply F_M - F_D
for r in vals[::50]:
    assert abs(r[col["F_M_dist_x_N"]] - (r[col["F_M_x_N"]] - r[col["F_D_x_N"]])) < 1e-6 * max(1, abs(r[col["F_D_x_N"]]))

s = json.load(open(f"{out}/summary.json"))
for stage in ("macro", "micro"):
    for key, n in (("F_peak", 3), ("F_peak_no_limb", 3), ("limb_share", 3), ("tau_peak", 4)):
        v = s[stage][key]
        assert isinstance(v, list) and len(v) == n and all(isinstance(x, (int, float)) for x in v), (stage, key, v)
for key in ("F_peak", "share"):
    assert len(s["disturbance"][key]) == 3, key
assert 0 <= s["push_fraction"] <= 1
assert s["samples"] == n_expected
# the paper's findings (section 5.1); docs/inverse.md has the measured figures
assert all(0.05 <= x <= 0.20 for x in s["macro"]["limb_share"]), s["macro"]["limb_share"]
assert all(x < 0.02 for x in s["micro"]["limb_share"]), s["micro"]["limb_share"]
assert all(0.03 <= x <= 0.25 for x in s["disturbance"]["share"][:2]), s["disturbance"]["share"]
# the peaks are those of the csv
assert abs(s["macro"]["F_peak"][0] - max(abs(r[col["F_M_x_N"]]) for r in vals)) < 1e-6

for k in range(9, 15):
    root = ET.parse(f"{out}/fig{k:02d}.svg").getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg", root.tag
    assert len(root.findall(".//{http://www.w3.org/2000/svg}polyline")) >= 3, k
    texts = " ".join(e.text or "" for e in root.iter("{http://www.w3.org/2000/svg}text"))
    assert f"Fig. {k}" in texts and "t (s)" in texts and "(N)" in texts, k
EOF

# a body-named robot of three bodies: summary.json's "bodies" has every body by name, the
# chain's tip too, each body's peaks those of its inverse.csv columns, bodies 0 and 1 equal to
# macro and micro
"$MMSIM" inverse --scenario scenarios/chain-3.json --out "$OUT/chain" > "$OUT/chain.txt" || fail "chain-3 failed"
grep -q "^chain-3: 1501 samples; LCM F peak" "$OUT/chain.txt" || fail "chain-3 stdout: $(cat "$OUT/chain.txt")"
/usr/bin/python3 - "$OUT/chain" robots/chain-3.json <<'EOF' || fail "chain-3 summary"
import csv, json, sys
out, robot = sys.argv[1], json.load(open(sys.argv[2]))
s = json.load(open(f"{out}/summary.json"))
rows = list(csv.DictReader(open(f"{out}/inverse.csv")))
names = [b["name"] for b in robot["bodies"]]
assert list(s["bodies"]) == names == ["LCM", "CPM", "tip"], list(s["bodies"])
for j, name in enumerate(names):
    b = s["bodies"][name]
    assert len(b["F_peak"]) == 6 and len(b["disturbance"]["F_peak"]) == 6, name
    for k in range(6):
        peak = max(abs(float(r[f"{name}.F_t{k}"])) for r in rows)
        assert abs(b["F_peak"][k] - peak) <= 1e-6 * max(1.0, peak), (name, k, b["F_peak"][k], peak)
    mine = [i for i, c in enumerate(robot["cables"]) if c["body"] == name]
    assert len(b["cables"]) == len(mine) == len(b["tau_peak"]) > 0, (name, b["cables"])
    for i, t in zip(mine, b["tau_peak"]):
        peak = max(abs(float(r[f"tau{i}_N"])) for r in rows)
        assert abs(t - peak) <= 1e-6 * max(1.0, peak), (name, i, t, peak)
    if j < 2:
        stage = s["macro" if j == 0 else "micro"]
        assert all(stage[k] == b[k] for k in ("F_peak", "limb_share", "tau_peak", "cables")), name
print("chain-3: summary.json bodies", names, "tip F_peak", [round(x, 3) for x in s["bodies"]["tip"]["F_peak"]])
EOF

# --rate: 10 Hz over 15 s is 151 rows (and a header)
"$MMSIM" inverse --scenario scenarios/paper.json --out "$OUT/slow" --rate 10 || fail "--rate 10 failed"
[ "$(wc -l < "$OUT/slow/inverse.csv")" -eq 152 ] || fail "--rate 10: expected 152 lines"

# bad input exits 2 with a message naming the problem
set +e
"$MMSIM" inverse --out "$OUT/x" --rate -3 2> "$OUT/err"; rc=$?
[ $rc -eq 2 ] && grep -q -- "--rate" "$OUT/err" || fail "--rate -3: exit $rc, $(cat "$OUT/err")"
"$MMSIM" inverse --scenario "$OUT/none.json" --out "$OUT/x" 2> "$OUT/err"; rc=$?
[ $rc -eq 2 ] && grep -q "none.json" "$OUT/err" || fail "missing scenario: exit $rc, $(cat "$OUT/err")"
"$MMSIM" inverse 2> /dev/null; rc=$?
[ $rc -eq 2 ] || fail "no --out: exit $rc"
set -e
echo "test_cli_inverse: ok"
