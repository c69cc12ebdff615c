#!/usr/bin/env bash
# `mmsim run` end to end: the paper's closed-loop findings (§5.2, Figs 16-18) through --assert,
# determinism, the outputs' layout, --wind-csv replay, the linearized loop (--eigen), and the
# exit statuses: 1 failed assertion, 2 bad input, 3 solver failure.
# usage: test_cli_run.sh PATH/TO/mmsim   (run from the repository root)
set -uo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
pass() { echo "ok: $*"; }

# ---- the paper's findings on the paper scenario ----------------------------------------------
# Paper §5.2: macro error < 1 mm and < 0.2 deg, micro < 0.1 mm and < 0.02 deg, the macro-micro
# structure ten times better, macro actuator effort below 5 kN. Each is one --assert; if one
# fails, the message below gives the measured figure (we do not tune the scenario to pass).
claims=(
  'macro.pos_err_max_mm < 1'
  'macro.rot_err_max_deg < 0.2'
  'micro.pos_err_max_mm < 0.1'
  'micro.rot_err_max_deg < 0.02'
  'improvement_ratio >= 10'
  'macro.tau_peak_N < 5000'
)
args=()
for c in "${claims[@]}"; do args+=(--assert "$c"); done
"$mmsim" run --scenario scenarios/paper.json --out "$tmp/paper" "${args[@]}" >"$tmp/paper.out" 2>"$tmp/paper.err"
rc=$?
if [ $rc -ne 0 ]; then
  fail "paper claims (exit $rc): $(grep 'assertion failed' "$tmp/paper.err" || cat "$tmp/paper.err")"
else
  pass "paper claims: $(grep -c '^assert ok' "$tmp/paper.out") of ${#claims[@]} hold"
fi
# the measured figures, for the log
[ -f "$tmp/paper/summary.json" ] && /usr/bin/python3 - "$tmp/paper/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
m, u = s["macro"], s["micro"]
print(f"   measured: macro {m['pos_err_max_mm']:.4g} mm {m['rot_err_max_deg']:.4g} deg, "
      f"micro {u['pos_err_max_mm']:.4g} mm {u['rot_err_max_deg']:.4g} deg, "
      f"ratio {s['improvement_ratio']:.4g}, tau_A peak {m['tau_peak_N']:.5g} N")
PY

# ---- cables that push: summary.json "warnings", printed by run --------------------------------
/usr/bin/python3 - "$tmp/paper/summary.json" <<'PY' && pass "paper (pinv, no lower limit): warnings name the cables that pushed" || fail "warnings of the paper run"
import json, sys
s = json.load(open(sys.argv[1]))
w = s["warnings"]
assert s["macro"]["tau_min_N"] < 0 and any(x.startswith("macro cables pushed") for x in w), w
assert s["micro"]["tau_min_N"] < 0 and any(x.startswith("micro cables pushed") for x in w), w
PY
grep -q "^  warning: macro cables pushed" "$tmp/paper.out" && pass "run prints the warnings" || fail "no warning printed: $(cat "$tmp/paper.out")"
"$mmsim" run --scenario scenarios/paper.json --duration 2 --resolver feasible --out "$tmp/feas" >"$tmp/feas.out" 2>&1
/usr/bin/python3 - "$tmp/feas/summary.json" <<'PY' && pass "feasible resolver: no cable pushes, no warning" || fail "warnings of a run that does not push"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["macro"]["tau_min_N"] >= 0 and s["micro"]["tau_min_N"] >= 0 and s["warnings"] == [], s["warnings"]
PY

# ---- --assert KEY == NUMBER: exact (a count, a flag, a value read back from summary.json) ------
samples=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["samples"])' "$tmp/paper/summary.json")
"$mmsim" run --scenario scenarios/paper.json --duration 1 --out "$tmp/eq" --assert 'samples == 101' \
  --assert 'solver.failed == 0' >"$tmp/eq.out" 2>&1 && pass "--assert ==: samples == 101, solver.failed == 0 hold" \
  || fail "--assert == (exit $?): $(cat "$tmp/eq.out")"
"$mmsim" run --scenario scenarios/paper.json --duration 1 --out "$tmp/eq" --assert 'samples == 100' >"$tmp/eq.out" 2>&1
rc=$?
{ [ $rc = 1 ] && grep -q "assertion failed: samples == 100" "$tmp/eq.out"; } && pass "--assert 'samples == 100' fails (exit 1)" \
  || fail "--assert 'samples == 100': exit $rc: $(cat "$tmp/eq.out")"
[ "$samples" = 1501 ] || fail "paper samples $samples"

# ---- outputs: layout of summary.json, run.csv and the figures ---------------------------------
/usr/bin/python3 - "$tmp/paper" <<'PY' || fail "output layout"
import csv, json, math, os, sys
d = sys.argv[1]
s = json.load(open(os.path.join(d, "summary.json")))
for k in ["macro.pos_err_max_mm", "macro.rot_err_max_deg", "micro.pos_err_max_mm",
          "micro.rot_err_max_deg", "improvement_ratio", "macro.tau_peak_N", "micro.tau_peak_N",
          "saturated_fraction", "push_fraction", "solver.steps", "solver.residual_evals",
          "solver.jacobian_evals", "solver.wall_s", "solver.realtime_factor"]:
    v = s
    for part in k.split("."):
        assert part in v, f"summary.json has no {k}"
        v = v[part]
    assert isinstance(v, (int, float)) and math.isfinite(v), f"{k} = {v!r}"
assert s["status"] == "ok" and s["solver"]["failed"] == 0
assert s["solver"]["steps"] > 0 and s["solver"]["jacobian_evals"] > 0
rows = list(csv.reader(open(os.path.join(d, "run.csv"))))
head = rows[0]
assert len(head) == 1 + 4 * 3 + 4 + 4 + 3 + 3, f"{len(head)} columns"
assert head[0] == "t_s" and "phi_deg" in head and "psi_d_deg" in head and "tau_A1_N" in head \
    and "tau_a4_N" in head and "F_Dx_N" in head and "tau_d_Nm" in head, head
data = [[float(x) for x in r] for r in rows[1:]]
assert len(data) == 1501, f"{len(data)} rows at 100 Hz over 15 s"
assert s["samples"] == len(data)
assert all(len(r) == len(head) for r in data)
t = [r[0] for r in data]
assert t[0] == 0 and abs(t[-1] - 15) < 1e-12 and all(abs(t[i] - i / 100) < 1e-12 for i in range(len(t)))
# angles in degrees: the desired orientation ends at -5 deg, positions at 1 m
last = dict(zip(head, data[-1]))
assert abs(last["phi_d_deg"] + 5) < 1e-9 and abs(last["psi_d_deg"] + 5) < 1e-9, last
assert abs(last["x_G_d_m"] - 1) < 1e-12 and abs(last["y_g_d_m"] - 1) < 1e-12
# the summary's maxima are the maxima over the csv samples (to the csv's 15 digits)
col = {h: i for i, h in enumerate(head)}
em = max(math.hypot(r[col["x_G_d_m"]] - r[col["x_G_m"]], r[col["y_G_d_m"]] - r[col["y_G_m"]]) for r in data) * 1e3
eu = max(math.hypot(r[col["x_g_d_m"]] - r[col["x_g_m"]], r[col["y_g_d_m"]] - r[col["y_g_m"]]) for r in data) * 1e3
assert abs(em - s["macro"]["pos_err_max_mm"]) < 1e-5 * em + 1e-9, (em, s["macro"]["pos_err_max_mm"])
assert abs(eu - s["micro"]["pos_err_max_mm"]) < 1e-4 * eu + 1e-7, (eu, s["micro"]["pos_err_max_mm"])
tA = max(abs(r[col[f"tau_A{i}_N"]]) for r in data for i in range(1, 5))
assert abs(tA - s["macro"]["tau_peak_N"]) < 1e-6 * tA
for f in ["fig16_tracking.svg", "fig17_errors.svg", "fig18_actuator_forces.svg"]:
    text = open(os.path.join(d, f)).read()
    assert text.lstrip().startswith("<") and "<svg" in text and "</svg>" in text, f
PY
[ $? -eq 0 ] && pass "summary.json, run.csv and the three figures"

# ---- determinism: the same scenario twice gives byte-identical run.csv -----------------------
"$mmsim" run --scenario scenarios/paper.json --out "$tmp/again" >/dev/null 2>&1
if cmp -s "$tmp/paper/run.csv" "$tmp/again/run.csv"; then pass "run.csv byte-identical twice"
else fail "run.csv differs between two runs of the same scenario"; fi

# no progress bar when stderr is not a terminal
"$mmsim" run --scenario scenarios/paper.json --duration 1 --out "$tmp/quiet" >/dev/null 2>"$tmp/quiet.err"
if [ -s "$tmp/quiet.err" ]; then fail "stderr not empty when it is not a terminal: $(cat "$tmp/quiet.err")"
else pass "quiet stderr when not a terminal"; fi
# and a progress bar when it is (script gives the command a pseudo-terminal)
if command -v script >/dev/null 2>&1; then
  script -qec "$mmsim run --scenario scenarios/paper.json --duration 1 --out $tmp/tty >/dev/null" /dev/null >"$tmp/tty.log" 2>&1
  if grep -q '100%' "$tmp/tty.log"; then pass "progress bar on a terminal"
  else fail "no progress bar on a terminal: $(head -c 300 "$tmp/tty.log")"; fi
fi

# ---- a failing assertion: exit 1 and a line naming it with the value -------------------------
"$mmsim" run --scenario scenarios/paper.json --duration 2 --out "$tmp/a1" \
  --assert 'micro.pos_err_max_mm < 1e-9' --assert 'macro.pos_err_max_mm < 1' >/dev/null 2>"$tmp/a1.err"
rc=$?
if [ $rc -eq 1 ] && grep -q 'assertion failed: micro.pos_err_max_mm < 1e-9 (micro.pos_err_max_mm = [0-9.e+-]*)' "$tmp/a1.err" \
   && ! grep -q 'macro.pos_err_max_mm < 1' "$tmp/a1.err"; then
  pass "failing assertion: exit 1, $(cat "$tmp/a1.err")"
else
  fail "failing assertion: exit $rc, stderr: $(cat "$tmp/a1.err")"
fi
# the other operators, on a key that is exactly known
"$mmsim" run --scenario scenarios/paper.json --duration 1 --out "$tmp/a2" \
  --assert 'samples <= 101' --assert 'samples>=101' --assert 'samples > 100' --assert 'duration_s<1.5' >/dev/null 2>"$tmp/a2.err" \
  && pass "operators < <= > >=" || fail "operators: $(cat "$tmp/a2.err")"

# ---- bad input: exit 2 and a message --------------------------------------------------------
check_bad() {   # expected substring of stderr, then the mmsim run arguments
  local want=$1; shift
  "$mmsim" run --out "$tmp/bad" "$@" >/dev/null 2>"$tmp/bad.err"
  local rc=$?
  if [ $rc -ne 2 ]; then fail "mmsim run $* : exit $rc, want 2 ($(cat "$tmp/bad.err"))"
  elif ! grep -qF -- "$want" "$tmp/bad.err"; then fail "mmsim run $* : message lacks '$want': $(cat "$tmp/bad.err")"
  else pass "bad input exit 2: $(head -n1 "$tmp/bad.err")"; fi
}
check_bad "unknown option '--bogus'" --bogus
check_bad "--duration" --duration abc
check_bad "--duration" --duration -1
check_bad "--duration needs a value" --duration
check_bad "--rtol" --rtol 0
check_bad "unknown key 'no.such_key'" --assert 'no.such_key < 1'
check_bad "expected an operator" --assert 'micro.pos_err_max_mm = 1'
check_bad "expected a finite number" --assert 'micro.pos_err_max_mm < one'
check_bad "expected KEY OP NUMBER" --assert '< 1'
check_bad "$tmp/missing.json" --scenario "$tmp/missing.json"
check_bad "--wind-target" --wind-csv /dev/null --wind-target middle
check_bad "need --wind-csv" --wind-scale 2
printf '{"duration": -3}\n' >"$tmp/neg.json"
check_bad "duration" --scenario "$tmp/neg.json"
printf 't,fx,fy,tau\n0,0,0,0\n1,10,x,0\n' >"$tmp/bad.csv"
check_bad "line 3" --wind-csv "$tmp/bad.csv"
printf 't,fx,fy,tau\n0,0,0,0\n2,1,1,0\n1,1,1,0\n' >"$tmp/back.csv"
check_bad "line 4" --wind-csv "$tmp/back.csv"
check_bad "missing.csv" --wind-csv "$tmp/missing.csv"

# ---- runs the solver cannot finish: exit 3 and the solver's message, no crash ----------------
check_solver_fail() {   # expected substring, scenario text
  local want=$1
  printf '%s\n' "$2" >"$tmp/sf.json"
  "$mmsim" run --scenario "$tmp/sf.json" --out "$tmp/sf" >/dev/null 2>"$tmp/sf.err"
  local rc=$?
  if [ $rc -ne 3 ]; then fail "solver failure ($2): exit $rc, want 3 ($(cat "$tmp/sf.err"))"
  elif ! grep -qF -- "$want" "$tmp/sf.err"; then fail "solver failure ($2): message lacks '$want': $(cat "$tmp/sf.err")"
  elif ! /usr/bin/python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s["status"]=="failed" and s["message"] and s["solver"]["failed"]==1' "$tmp/sf/summary.json"; then
    fail "solver failure ($2): summary.json does not say failed"
  else pass "solver failure exit 3: $(head -n1 "$tmp/sf.err")"; fi
}
# a step budget that cannot be met
check_solver_fail "IDA_TOO_MUCH_WORK" '{"solver": {"max_steps": 5}}'
# a force far beyond the 50 N micro actuators drives the micro platform out of its workspace
check_solver_fail "workspace" '{"disturbances": [{"kind": "step", "target": "micro", "start": 1, "F": [10000, 0, 0]}], "duration": 5}'

# ---- --wind-csv: the record replaces the target platform's disturbances, scaled --------------
# a ramp 0 -> 1000 N in x over 10 s, -200 N in y, 50 N*m; scaled by 2 it must appear exactly
printf 't,fx,fy,tau\n0,0,-200,50\n10,1000,-200,50\n' >"$tmp/wind.csv"
for target in macro micro; do
  if "$mmsim" run --scenario scenarios/paper.json --duration 3 --wind-csv "$tmp/wind.csv" --wind-scale 2 \
       --wind-target $target --out "$tmp/w_$target" >/dev/null 2>"$tmp/w.err"; then
    /usr/bin/python3 - "$tmp/w_$target/run.csv" $target <<'PY' && pass "--wind-csv replay on the $target platform" || fail "--wind-csv $target replay"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
target = sys.argv[2]
on, off = (("F_Dx_N", "F_Dy_N", "tau_D_Nm"), ("F_dx_N", "F_dy_N", "tau_d_Nm"))[:: 1 if target == "macro" else -1]
for r in rows:
    t = float(r["t_s"])
    want = (2 * 100 * t, -400, 100)
    got = tuple(float(r[k]) for k in on)
    assert all(abs(g - w) < 1e-6 * (1 + abs(w)) for g, w in zip(got, want)), (t, got, want)
# the paper's gust acts on the macro platform: replaced there, kept when the micro is the target
other = [tuple(float(r[k]) for k in off) for r in rows]
if target == "macro":
    assert all(v == (0, 0, 0) for v in other), "micro got a disturbance"
else:
    assert any(abs(v[0]) > 100 for v in other), "the macro gust was removed"
PY
  else
    fail "--wind-csv $target: $(cat "$tmp/w.err")"
  fi
done

# ---- the linearized closed loop: stiffness and damping ratios (issue 4) ----------------------
if "$mmsim" run --eigen --scenario scenarios/paper.json >"$tmp/eig.json" 2>"$tmp/eig.err" &&
   "$mmsim" run --eigen --scenario scenarios/paper-gains-exchanged.json >"$tmp/eigx.json" 2>>"$tmp/eig.err"; then
  /usr/bin/python3 - "$tmp/eig.json" "$tmp/eigx.json" <<'PY' && pass "eigenvalues: paper loop stiff (zeta ~ 1000), exchanged gains zeta ~ 1 and 0.7" || fail "eigenvalues"
import json, math, sys
p, x = (json.load(open(f)) for f in sys.argv[1:3])
z = {a["axis"]: a["zeta"] for a in p["axes"]}
zx = {a["axis"]: a["zeta"] for a in x["axes"]}
# printed gains: K_D / (2 sqrt(K_P M)) = 1000 with M = 2500 kg; limb inertia adds ~13 % to M
assert 900 < z["macro.x"] < 1000 and 900 < z["macro.y"] < 1000, z
assert 0.9 < zx["macro.x"] < 1.0 and 0.68 < zx["micro.x"] < 0.72, zx
ev = p["eigenvalues"]
assert all(e["re"] < 0 for e in ev), "paper loop not stable"
# slow poles at -K_P/K_D = -0.01 1/s, fast ones near -K_D/M: a stiffness ratio in the millions
assert abs(ev[0]["re"] + 0.01) < 1e-5 and p["stiffness_ratio"] > 1e6, (ev[0], p["stiffness_ratio"])
assert x["stiffness_ratio"] < 100
# the full 12x12 eigenvalues agree with the per-axis roots (the loop is decoupled by J_t^+)
roots = sorted(r["re"] for a in p["axes"] for r in a["roots"])
eig = sorted(e["re"] for e in ev)
assert all(abs(a - b) < 1e-3 * abs(b) for a, b in zip(roots, eig)), (roots, eig)
PY
else
  fail "--eigen: $(cat "$tmp/eig.err")"
fi

# issue 8: with the tension-feasible resolver no cable pushes and the paper's bounds still hold;
# the pseudo-inverse pushes in almost every sample
if "$mmsim" run --resolver feasible --out "$tmp/feas" \
     --assert 'push_fraction <= 0' --assert 'infeasible_fraction <= 0' --assert 'macro.tau_min_N >= 99.999999' \
     --assert 'micro.tau_min_N >= 0.99999999' --assert 'macro.pos_err_max_mm < 1' --assert 'micro.pos_err_max_mm < 0.1' \
     >"$tmp/feas.out" 2>&1 && "$mmsim" run --resolver pinv --out "$tmp/pinv" --assert 'push_fraction > 0.9' >>"$tmp/feas.out" 2>&1; then
  pass "--resolver feasible: no cable pushes, tracking within the paper's bounds; pinv pushes"
else
  fail "--resolver: $(cat "$tmp/feas.out")"
fi
"$mmsim" run --resolver lp --out "$tmp/bad" >/dev/null 2>"$tmp/res.err"; rc=$?
{ [ $rc = 2 ] && grep -q -- "--resolver" "$tmp/res.err"; } && pass "--resolver lp: exit 2 naming the option" || fail "--resolver lp: rc $rc"

if [ $fails -ne 0 ]; then echo "test_cli_run: $fails failure(s)"; exit 1; fi
echo "test_cli_run: all passed"
