#!/usr/bin/env bash
# `mmsim workspace` (issue 24): the home pose's static tensions are mmsim run's first row; a pose
# outside the anchor circle is infeasible and one inside feasible; the LAR's map repeats every
# 90 deg of azimuth as the robot does; the same workspace.csv after --resume of a cut journal (under
# mpirun: test_cli_workspace_mpi.sh); a failed point is a row with its status; bad specs exit 2
# naming the field and write nothing; the schema. Small grids and a 1 s hold.
# usage: test_cli_workspace.sh PATH/TO/mmsim   (run from the repository root)
set -uo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
pass() { echo "ok: $*"; }
py=/usr/bin/python3; [ -x "$py" ] || py=python3   # Debian's interpreter, not another on PATH
root=$PWD

# ---- the home pose: the static tensions are mmsim run's first row ----------------------------
cat >"$tmp/home.json" <<EOF
{"scenario": "$root/scenarios/lar-spatial.json", "body": "LCM",
 "sky": {"radius": 500, "centre": [0, 0, 0], "zenith_deg": [0, 0, 1], "azimuth_deg": [0, 0, 1]},
 "checks": ["static", "stiffness"]}
EOF
if "$mmsim" workspace "$tmp/home.json" --out "$tmp/home" >/dev/null 2>"$tmp/err" &&
   "$mmsim" run --scenario scenarios/lar-spatial.json --duration 0.01 --out "$tmp/run" >/dev/null 2>>"$tmp/err"; then
  "$py" - "$tmp/home/workspace.csv" "$tmp/run/run.csv" <<'PY' && pass "home pose: min and max tension equal mmsim run's first row" || fail "home pose tensions"
import csv, sys
w = list(csv.DictReader(open(sys.argv[1])))
assert len(w) == 1 and w[0]["status"] == "ok" and w[0]["feasible"] == "1", w
first = next(csv.DictReader(open(sys.argv[2])))
tau = [float(first[f"tau{i}_N"]) for i in range(16)]
for key, want in (("tau_min_N", min(tau)), ("tau_max_N", max(tau))):
    got = float(w[0][key])
    assert abs(got - want) <= 1e-6 * abs(want), (key, got, want)
assert float(w[0]["k_trans_min_N_per_m"]) > 0 and float(w[0]["k_rot_min_Nm_per_rad"]) > 0, w[0]
assert float(w[0]["compliance_los_m_per_kN"]) > 0, w[0]
PY
else
  fail "home pose: $(tail -3 "$tmp/err")"
fi

# ---- inside and outside the anchor circle (radius 900 m): a box row at z = 500 m ---------------
cat >"$tmp/box.json" <<EOF
{"scenario": "$root/scenarios/lar-spatial.json", "body": "LCM",
 "box": {"x": [0, 1000, 3], "y": [0, 0, 1], "z": [500, 500, 1]}, "checks": ["static"]}
EOF
if "$mmsim" workspace "$tmp/box.json" --out "$tmp/box" >/dev/null 2>"$tmp/err"; then
  "$py" - "$tmp/box/workspace.csv" "$tmp/box/summary.json" <<'PY' && pass "x = 0, 500 m feasible (at 500 m only by the LP); x = 1000 m (outside the anchors) infeasible" || fail "inside / outside"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["x_m"] for r in rows] == ["0", "500", "1000"], rows
assert [r["feasible"] for r in rows] == ["1", "1", "0"], [r["feasible"] for r in rows]
assert float(rows[0]["margin_N"]) > 0, rows[0]
assert float(rows[1]["margin_N"]) < 0, rows[1]      # the pseudo-inverse asks a tether to push; the LP does not
s = json.load(open(sys.argv[2]))
assert abs(s["feasible_fraction"] - 2 / 3) < 1e-9 and s["margin_N"]["worst_at"]["x_m"] == 1000, s
PY
else
  fail "box: $(tail -3 "$tmp/err")"
fi

# ---- a sky with all three checks: symmetric every 90 deg, the same for any number of ranks ----
cat >"$tmp/sky.json" <<EOF
{"scenario": "$root/scenarios/lar-spatial.json", "body": "LCM",
 "sky": {"radius": 500, "centre": [0, 0, 0], "zenith_deg": [20, 60, 2], "azimuth_deg": [0, 315, 8], "orientation": "home"},
 "checks": ["static", "stiffness", "closed_loop"], "hold_s": 1}
EOF
if "$mmsim" workspace "$tmp/sky.json" --out "$tmp/s0" >/dev/null 2>"$tmp/err"; then
  "$py" - "$tmp/s0/workspace.csv" <<'PY' && pass "16-point sky: static and stiffness columns repeat every 90 deg of azimuth" || fail "symmetry"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 16 and all(r["status"] == "ok" for r in rows), rows
at = {(float(r["zenith_deg"]), float(r["azimuth_deg"])): r for r in rows}
keys = ["tau_min_N", "tau_max_N", "margin_N", "k_trans_min_N_per_m", "k_rot_min_Nm_per_rad", "compliance_los_m_per_kN"]
differs = 0
for (z, a), r in at.items():
    o = at[(z, (a + 90) % 360)]
    for k in keys:
        x, y = float(r[k]), float(o[k])
        assert abs(x - y) <= 1e-6 * max(abs(x), abs(y)), (z, a, k, x, y)
    differs += abs(float(r["tau_max_N"]) - float(at[(z, (a + 45) % 360)]["tau_max_N"])) > 1e-3
assert differs > 0, "45 deg apart should differ (the tethers are not 45-deg symmetric)"
for r in rows:
    assert float(r["pos_err_max_mm"]) > 0 and float(r["below_pos_err_max_mm"]) > 0, r
    assert float(r["pos_err_rms_mm"]) <= float(r["pos_err_max_mm"]), r
PY
  ls "$tmp/s0"/workspace_margin_N.svg "$tmp/s0"/workspace_pos_err_max_mm.svg >/dev/null 2>&1 && grep -q '<path d="M' "$tmp/s0/workspace_margin_N.svg" &&
    pass "the polar maps are written" || fail "maps missing"
  cp "$tmp/s0/workspace.csv" "$tmp/ref.csv"
  # a cut journal (6 whole rows and half a line), --resume: the same bytes
  mkdir -p "$tmp/r"
  cp "$tmp/s0/workspace.spec.json" "$tmp/r/"
  { head -6 "$tmp/s0/workspace.journal"; sed -n 7p "$tmp/s0/workspace.journal" | head -c 20; } >"$tmp/r/workspace.journal"
  if "$mmsim" workspace "$tmp/sky.json" --out "$tmp/r" --resume >/dev/null 2>"$tmp/err"; then
    grep -q "resuming: 6 of 16 points done, 10 to go" "$tmp/err" || fail "resume count: $(head -2 "$tmp/err")"
    cmp -s "$tmp/ref.csv" "$tmp/r/workspace.csv" && pass "--resume: workspace.csv byte-identical" || fail "--resume: workspace.csv differs"
  else
    fail "--resume: $(tail -3 "$tmp/err")"
  fi
  "$mmsim" workspace "$tmp/sky.json" --out "$tmp/s0" >/dev/null 2>"$tmp/err"
  [ $? = 2 ] && grep -q 'add --resume' "$tmp/err" && pass "an existing map folder without --resume: exit 2" || fail "reuse: $(cat "$tmp/err")"
else
  fail "sky: $(tail -3 "$tmp/err")"
fi

# ---- a failed point is a row with its status (a solver allowed 3 steps per output) -------------
"$py" - "$root" "$tmp/tight.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1] + "/scenarios/lar-spatial.json"))
s["robot"] = sys.argv[1] + "/robots/lar-spatial.json"
s["solver"]["max_steps"] = 3
json.dump(s, open(sys.argv[2], "w"))
PY
cat >"$tmp/fail.json" <<EOF
{"scenario": "tight.json", "body": "LCM",
 "sky": {"radius": 500, "zenith_deg": [0, 30, 2], "azimuth_deg": [0, 0, 1]}, "checks": ["static", "closed_loop"], "hold_s": 2}
EOF
if "$mmsim" workspace "$tmp/fail.json" --out "$tmp/f" >/dev/null 2>"$tmp/err"; then
  "$py" - "$tmp/f/workspace.csv" "$tmp/f/summary.json" <<'PY' && pass "solver failures are rows with status solver_failed, and listed in summary.json" || fail "failed rows"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["status"] for r in rows] == ["solver_failed", "solver_failed"], rows
assert rows[0]["feasible"] == "1" and rows[0]["pos_err_max_mm"] == "", rows[0]
s = json.load(open(sys.argv[2]))
assert s["failed"] == 2 and len(s["failures"]) == 2 and "closed loop" in s["failures"][0]["message"], s
PY
else
  fail "failing points: $(tail -3 "$tmp/err")"
fi

# ---- bad specs: exit 2, the field named, nothing written -------------------------------------
bad() {   # json, expected text
  printf '%s' "$1" >"$tmp/bad.json"
  "$mmsim" workspace "$tmp/bad.json" --out "$tmp/never" >/dev/null 2>"$tmp/err"
  local rc=$?
  if [ $rc = 2 ] && grep -qF -- "$2" "$tmp/err" && [ ! -e "$tmp/never" ]; then pass "bad spec: $2"; else fail "bad spec (rc $rc, want '$2'): $(cat "$tmp/err")"; fi
}
L="\"scenario\": \"$root/scenarios/lar-spatial.json\""
S='"sky": {"radius": 500, "zenith_deg": [0, 60, 3], "azimuth_deg": [0, 90, 2]}'
bad "{$L, $S, \"checks\": [\"static\"]}" "body: missing"
bad "{$L, \"body\": \"XYZ\", $S, \"checks\": [\"static\"]}" "body: the robot has no body named 'XYZ'"
bad "{$L, \"body\": \"LCM\", \"checks\": [\"static\"]}" "sky: missing"
bad "{$L, \"body\": \"LCM\", $S, \"box\": {\"x\": [0, 1, 2], \"y\": [0, 1, 2], \"z\": [0, 1, 2]}, \"checks\": [\"static\"]}" "box: give a \"sky\" or a \"box\", not both"
bad "{$L, \"body\": \"LCM\", \"sky\": {\"radius\": 500, \"zenith_deg\": [0, 60, 0], \"azimuth_deg\": [0, 90, 2]}, \"checks\": [\"static\"]}" "sky.zenith_deg[2]: expected an integer in [1, 100000]"
bad "{$L, \"body\": \"LCM\", \"sky\": {\"radius\": -1, \"zenith_deg\": [0, 60, 3], \"azimuth_deg\": [0, 90, 2]}, \"checks\": [\"static\"]}" "sky.radius: must be > 0"
bad "{$L, \"body\": \"LCM\", \"sky\": {\"radius\": 500, \"zenith_deg\": [0, 60, 3], \"azimuth_deg\": [0, 90, 2], \"orientation\": \"up\"}, \"checks\": [\"static\"]}" "sky.orientation"
bad "{$L, \"body\": \"LCM\", $S, \"checks\": [\"static\", \"wind\"]}" "checks[1]: expected"
bad "{$L, \"body\": \"LCM\", $S, \"checks\": []}" "checks: need at least 1"
bad "{$L, \"body\": \"LCM\", $S, \"checks\": [\"closed_loop\"], \"hold_s\": -3}" "hold_s: must be in"
bad "{$L, \"body\": \"LCM\", $S, \"checks\": [\"static\"], \"colour\": 1}" "colour: unknown key"
bad "{\"scenario\": \"$root/scenarios/paper.json\", \"body\": \"macro\", \"box\": {\"x\": [0, 1, 2], \"y\": [0, 1, 2]}, \"checks\": [\"stiffness\"]}" 'checks: "stiffness" needs the axial stiffness "EA"'
bad "{\"scenario\": \"$root/scenarios/paper.json\", \"body\": \"macro\", $S, \"checks\": [\"static\"]}" "sky: for dim-3 robots"
bad "{\"scenario\": \"$root/scenarios/paper.json\", \"body\": \"macro\", \"box\": {\"x\": [0, 1, 2], \"y\": [0, 1, 2], \"z\": [0, 0, 1]}, \"checks\": [\"static\"]}" "box.z: a dim-2 robot"
bad "{\"scenario\": \"nowhere.json\", \"body\": \"LCM\", $S, \"checks\": [\"static\"]}" "scenario: cannot read"
bad "{$L, \"body\": \"LCM\", $S, \"checks\": [\"static\"]" "spec: malformed JSON"

# ---- the paper robot's box: the planar scenario's robot, infeasible outside the anchor square ----
cat >"$tmp/paper.json" <<EOF
{"scenario": {"robot": "$root/robots/paper-2x4rpr.json", "resolver": "feasible", "disturbances": []}, "body": "macro",
 "box": {"x": [0, 700, 2], "y": [0, 0, 1]}, "checks": ["static"]}
EOF
if "$mmsim" workspace "$tmp/paper.json" --out "$tmp/p" >/dev/null 2>"$tmp/err"; then
  "$py" - "$tmp/p/workspace.csv" <<'PY' && pass "paper robot: feasible at the centre, not at x = 700 m (outside the anchors' square)" || fail "paper box"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["feasible"] for r in rows] == ["1", "0"], rows
assert float(rows[0]["tau_min_N"]) >= 1 - 1e-9 and float(rows[0]["tau_max_N"]) <= 5000, rows[0]
PY
else
  fail "paper box: $(tail -3 "$tmp/err")"
fi

# ---- run_timeout_s: a hold that cannot finish in time ends as a timeout row (issue 19) -------
cat >"$tmp/slow.json" <<EOF
{"scenario": "$root/scenarios/lar-spatial.json", "body": "LCM",
 "sky": {"radius": 500, "centre": [0, 0, 0], "zenith_deg": [0, 10, 2], "azimuth_deg": [0, 0, 1]},
 "checks": ["static", "closed_loop"], "hold_s": 3000, "run_timeout_s": 0.3}
EOF
if "$mmsim" workspace "$tmp/slow.json" --out "$tmp/slow" >/dev/null 2>"$tmp/err"; then
  "$py" - "$tmp/slow/workspace.csv" <<'PY' && pass "a 3000 s hold with run_timeout_s 0.3 is a timeout row at each point, the statics still given" || fail "timeout rows"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["status"] for r in rows] == ["timeout", "timeout"], [r["status"] for r in rows]
assert all(r["feasible"] == "1" and float(r["tau_max_N"]) > 0 for r in rows), rows
assert all(r["pos_err_max_mm"] in ("", "nan", "NaN") for r in rows), [r["pos_err_max_mm"] for r in rows]
PY
else
  fail "run_timeout_s: $(tail -3 "$tmp/err")"
fi
sed 's/"run_timeout_s": 0.3/"run_timeout_s": -1/' "$tmp/slow.json" >"$tmp/slow-bad.json"
if "$mmsim" workspace "$tmp/slow-bad.json" --out "$tmp/slow-bad" >/dev/null 2>"$tmp/err"; then
  fail "run_timeout_s -1 accepted"
else
  grep -q "run_timeout_s" "$tmp/err" && [ ! -e "$tmp/slow-bad" ] && pass "run_timeout_s -1 is refused naming the field, nothing written" || fail "run_timeout_s -1: $(cat "$tmp/err")"
fi

# ---- --progress: the bar on stderr counts the points up to all of them -----------------------
if "$mmsim" workspace "$tmp/home.json" --out "$tmp/prog" --progress >/dev/null 2>"$tmp/prog.err"; then
  grep -q "1/1 points" "$tmp/prog.err" && grep -q "ETA" "$tmp/prog.err" &&
    pass "--progress: points done, their share and the time left on stderr" || fail "--progress: $(cat "$tmp/prog.err")"
else
  fail "--progress run: $(tail -3 "$tmp/prog.err")"
fi

# ---- the JSON Schema: the examples validate, a bad check and a sky with a box do not ---------
"$py" - docs/workspace.schema.json scenarios/workspace/*.json "$tmp/sky.json" <<'PY' && pass "docs/workspace.schema.json: the examples validate, bad specs do not" || fail "schema"
import json, sys, jsonschema
schema = json.load(open(sys.argv[1]))
jsonschema.Draft7Validator.check_schema(schema)
v = jsonschema.Draft7Validator(schema)
for path in sys.argv[2:]:
    v.validate(json.load(open(path)))
spec = json.load(open(sys.argv[-1]))
for edit in ({"checks": ["wind"]}, {"box": {"x": [0, 1, 2], "y": [0, 1, 2]}}, {"hold_s": -1}, {"colour": 1}):
    bad = dict(spec, **edit)
    assert not v.is_valid(bad), edit
PY

[ $fails -eq 0 ] && echo "test_cli_workspace: all passed" || { echo "test_cli_workspace: $fails failed" >&2; exit 1; }
