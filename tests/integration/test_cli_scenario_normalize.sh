#!/usr/bin/env bash
# mmsim scenario --normalize FILE (issue 20): the body-named form of a planar-form scenario of the
# paper's robot runs on the generic stack and gives the planar run's figures (to 1e-6 relative)
# and scenarios/paper-bodies.json's; a body-named scenario comes back as itself (same figures); a
# planar trajectory of several waypoints becomes body-named waypoints and runs the same to 1e-9; a
# missing file and bad usage exit 2 naming them.
# usage: test_cli_scenario_normalize.sh PATH/TO/mmsim   (run from the repository root)
set -uo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
pass() { echo "ok: $*"; }
py=/usr/bin/python3; [ -x "$py" ] || py=python3

same_figures() {   # summary.json of two runs: every macro/micro figure and the ratio to 1e-6
  "$py" - "$1" "$2" <<'PY'
import json, sys
a, b = (json.load(open(d + "/summary.json")) for d in sys.argv[1:3])
for stage in ("macro", "micro"):
    for k, v in a[stage].items():
        # a final error is judged on the scale of its maximum (3e-7 deg at the end of a run moves
        # by a few 1e-12 deg with the integration's round-off)
        ref = max(abs(v), abs(a[stage].get(k.replace("_final_", "_max_"), 0)), 1e-12)
        assert abs(b[stage][k] - v) <= 1e-6 * ref, (stage, k, v, b[stage][k])
assert abs(a["improvement_ratio"] - b["improvement_ratio"]) <= 1e-6 * abs(a["improvement_ratio"])
PY
}

for s in paper paper-gains-exchanged; do
  if "$mmsim" scenario --normalize "scenarios/$s.json" >"$tmp/$s.json" 2>"$tmp/err"; then
    "$py" - "$tmp/$s.json" <<'PY' && pass "$s: normalized to the body-named form" || fail "$s: not body-named: $(head -c 300 "$tmp/$s.json")"
import json, sys
s = json.load(open(sys.argv[1]))
assert "params" not in s and s["robot"]["dim"] == 2 and len(s["robot"]["cables"]) == 8
assert set(s["trajectory"]["bodies"]) == {"macro", "micro"}
assert all(len(s["gains"][b]["kp"]) == 3 for b in ("macro", "micro"))
assert set(s["tau_min"]) == {"macro", "micro"}
PY
    "$mmsim" run --scenario "scenarios/$s.json" --out "$tmp/p_$s" >/dev/null 2>&1 &&
      "$mmsim" run --scenario "$tmp/$s.json" --out "$tmp/g_$s" >/dev/null 2>&1 &&
      head -1 "$tmp/g_$s/run.csv" | grep -q "macro.qw" && same_figures "$tmp/p_$s" "$tmp/g_$s" &&
      pass "$s: the normalized scenario runs on the generic stack with the planar run's figures" ||
      fail "$s: normalized run differs"
  else
    fail "$s: normalize exit $?: $(cat "$tmp/err")"
  fi
done
"$mmsim" run --scenario scenarios/paper-bodies.json --out "$tmp/pb" >/dev/null 2>&1 && same_figures "$tmp/pb" "$tmp/g_paper" &&
  pass "scenarios/paper-bodies.json gives the normalized paper scenario's figures" || fail "paper-bodies vs normalized"

# a body-named scenario comes back as itself (the robot inline; the rotation in degrees and back
# moves the tensions by 1e-13 relative)
"$mmsim" scenario --normalize scenarios/lar-spatial.json >"$tmp/lar.json" 2>"$tmp/err" &&
  "$mmsim" run --scenario scenarios/lar-spatial.json --out "$tmp/l0" >/dev/null 2>&1 &&
  "$mmsim" run --scenario "$tmp/lar.json" --out "$tmp/l1" >/dev/null 2>&1 && same_figures "$tmp/l0" "$tmp/l1" &&
  pass "lar-spatial: normalized, the same figures" || fail "lar-spatial normalize: $(cat "$tmp/err")"

# a planar trajectory of several waypoints (angles, a micro pose of its own at one of them) becomes
# the body-named waypoints form; its run equals the short form's (both on the generic model): run.csv to
# 1e-9 of each column's largest value, the summary's figures to 1e-9 relative (no cable
# saturates in it: where cables saturate, the two stacks' step sequences part by round-off)
"$py" - "$tmp/multi.json" <<'PY'
import json, sys
s = json.load(open("scenarios/paper.json"))
s["trajectory"]["waypoints"] = [{"t": 0, "X": [0, 0, 0]}, {"t": 6, "X": [0.5, 0.4, -2]},
                                {"t": 12, "X": [1, 1, -5], "x": [1.0005, 0.9995, -4.95]}, {"t": 14.5, "X": [1, 1.05, -5]}]
json.dump(s, open(sys.argv[1], "w"))
PY
if "$mmsim" scenario --normalize "$tmp/multi.json" >"$tmp/multi_n.json" 2>"$tmp/err" &&
   "$mmsim" run --scenario "$tmp/multi.json" --out "$tmp/mp" >/dev/null 2>&1 &&
   "$mmsim" run --scenario "$tmp/multi_n.json" --out "$tmp/mg" >/dev/null 2>&1; then
  "$py" - "$tmp/multi_n.json" "$tmp/mp" "$tmp/mg" <<'PY' && pass "four waypoints: normalized to body-named waypoints, the same run to 1e-9" || fail "four waypoints"
import csv, json, sys
n = json.load(open(sys.argv[1]))["trajectory"]
w = n["waypoints"]
assert "bodies" not in n and [x["t"] for x in w] == [0, 6, 12, 14.5], n
assert w[2]["bodies"]["micro"] == {"p": [1.0005, 0.9995], "rotation_deg": -4.95}, w[2]
assert w[1]["bodies"]["macro"] == {"p": [0.5, 0.4], "rotation_deg": -2} == w[1]["bodies"]["micro"], w[1]
a = list(csv.DictReader(open(sys.argv[2] + "/run.csv")))
b = list(csv.DictReader(open(sys.argv[3] + "/run.csv")))
assert len(a) == len(b) == 1501
cols = {"x_G_m": "macro.x_m", "y_G_m": "macro.y_m", "phi_deg": "macro.yaw_deg", "x_G_d_m": "macro.x_d_m",
        "y_G_d_m": "macro.y_d_m", "x_g_m": "micro.x_m", "y_g_m": "micro.y_m", "psi_deg": "micro.yaw_deg",
        "x_g_d_m": "micro.x_d_m", "y_g_d_m": "micro.y_d_m"}
worst = 0
for pa, pb in cols.items():
    ref = max(abs(float(r[pa])) for r in a)
    d = max(abs(float(r[pa]) - float(s[pb])) for r, s in zip(a, b))
    worst = max(worst, d / ref)
    assert d <= 1e-9 * ref, (pa, d, ref)
sa, sb = (json.load(open(d + "/summary.json")) for d in sys.argv[2:4])
wsum = 0
for stage in ("macro", "micro"):
    for k, v in sa[stage].items():
        ref = max(abs(v), abs(sa[stage].get(k.replace("_final_", "_max_"), 0)), 1e-12)
        # less the resolution of summary.json's %.9g (1e-9 of the value): both runs are on the generic
        # model, the short form's gust and the normalized one's differ by its JSON round trip (1 ulp)
        wsum = max(wsum, max(abs(sb[stage][k] - v) - 1e-9 * abs(v), 0.0) / ref)
assert wsum <= 1e-9, wsum
print(f"four waypoints: run.csv within {worst:.2g} of the column maxima, summary within {wsum:.2g}")
PY
  # written by hand without a controller, body-named waypoints alone make it a generic-stack run
  "$py" -c 'import json, sys; s = json.load(open(sys.argv[1])); s.pop("controller"); json.dump(s, open(sys.argv[2], "w"))' \
    "$tmp/multi_n.json" "$tmp/multi_h.json"
  "$mmsim" run --scenario "$tmp/multi_h.json" --out "$tmp/mh" >/dev/null 2>&1 && cmp -s "$tmp/mh/run.csv" "$tmp/mg/run.csv" &&
    pass "body-named waypoints of the paper robot without a controller: the generic run, byte for byte" ||
    fail "body-named waypoints without a controller: $(head -c 300 "$tmp/mh/run.csv" 2>&1)"
else
  fail "four waypoints: $(cat "$tmp/err")"
fi

# a LAR scenario of body-named waypoints: the desired poses hit the waypoints (a body not named
# holds), and it normalizes to itself (the same figures)
"$py" - "$tmp/larw.json" <<'PY'
import json, sys
s = json.load(open("scenarios/lar-spatial.json"))
s["robot"] = json.load(open("robots/lar-spatial.json"))
s["trajectory"] = {"waypoints": [
    {"t": 0, "bodies": {"LCM": {"p": [0, 0, 500], "rotation_deg": [0, 0, 0]}}},
    {"t": 5, "bodies": {"LCM": {"p": [5, 0, 500], "rotation_deg": [0, 0, 2]}}},
    {"t": 9, "bodies": {"LCM": {"p": [5, 3, 500]}, "CPM": {"p": [5, 3, 485], "rotation_deg": [1, 0, 2]}}}]}
json.dump(s, open(sys.argv[1], "w"))
PY
if "$mmsim" run --scenario "$tmp/larw.json" --out "$tmp/w0" >/dev/null 2>&1 &&
   "$mmsim" scenario --normalize "$tmp/larw.json" >"$tmp/larw_n.json" 2>"$tmp/err" &&
   "$mmsim" run --scenario "$tmp/larw_n.json" --out "$tmp/w1" >/dev/null 2>&1 && same_figures "$tmp/w0" "$tmp/w1"; then
  "$py" - "$tmp/w0/run.csv" <<'PY' && pass "LAR waypoints by body: reached at 5 and 9 s, the CPM held, normalized the same" || fail "LAR waypoints: desired poses"
import csv, sys
rows = {r["t_s"]: r for r in csv.DictReader(open(sys.argv[1]))}
want = {"5": {"LCM": (5, 0, 500), "CPM": (0, 0, 485)}, "9": {"LCM": (5, 3, 500), "CPM": (5, 3, 485)},
        "2.5": {"LCM": (2.5, 0, 500), "CPM": (0, 0, 485)}}
for t, bodies in want.items():
    for b, p in bodies.items():
        got = [float(rows[t][f"{b}.{k}_d_m"]) for k in "xyz"]
        assert all(abs(g - w) < 1e-9 for g, w in zip(got, p)), (t, b, got, p)
PY
else
  fail "LAR waypoints by body: $(cat "$tmp/err")"
fi

# errors
"$mmsim" scenario --normalize "$tmp/missing.json" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -qF "missing.json" "$tmp/err" && pass "missing file: exit 2" || fail "missing file: exit $rc: $(cat "$tmp/err")"
"$mmsim" scenario >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -qF -- "--normalize FILE is required" "$tmp/err" && pass "no option: exit 2" || fail "no option: exit $rc"

[ $fails -eq 0 ] || { echo "test_cli_scenario_normalize: $fails failure(s)"; exit 1; }
echo "test_cli_scenario_normalize: all passed"
