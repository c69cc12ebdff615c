#!/usr/bin/env bash
# mmsim scenario --normalize FILE (issue 20): the body-named form of a planar-form scenario of the
# paper's robot runs on the generic stack and gives the planar run's figures (to 1e-6 relative)
# and scenarios/paper-bodies.json's; a body-named scenario comes back as itself (same figures); a
# trajectory the body-named form cannot hold, a missing file and bad usage exit 2 naming them.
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

# errors
"$py" - "$tmp/three.json" <<'PY'
import json, sys
s = json.load(open("scenarios/paper.json"))
s["trajectory"]["waypoints"].append({"t": 12, "X": [0, 0, 0]})
json.dump(s, open(sys.argv[1], "w"))
PY
"$mmsim" scenario --normalize "$tmp/three.json" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -qF "trajectory.waypoints: 3 waypoints" "$tmp/err" && pass "three waypoints: exit 2 ($(cat "$tmp/err"))" ||
  fail "three waypoints: exit $rc: $(cat "$tmp/err")"
"$mmsim" scenario --normalize "$tmp/missing.json" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -qF "missing.json" "$tmp/err" && pass "missing file: exit 2" || fail "missing file: exit $rc: $(cat "$tmp/err")"
"$mmsim" scenario >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -qF -- "--normalize FILE is required" "$tmp/err" && pass "no option: exit 2" || fail "no option: exit $rc"

[ $fails -eq 0 ] || { echo "test_cli_scenario_normalize: $fails failure(s)"; exit 1; }
echo "test_cli_scenario_normalize: all passed"
