#!/usr/bin/env bash
# `mmsim tune` end to end (issue 23): bad specs are refused naming the field and write nothing;
# a small BOBYQA tune of the LAR's LCM gains (2 starts, 3 s runs) beats the printed gains, its
# best.json runs under `mmsim run` to exactly the best objective, and its tune.csv has every
# evaluation; `mpirun -n 1` and `-n 2` give the same tune.csv (but wall_s), summary.json and
# best.json as one process; --resume after a journal cut mid-line gives the same outputs and
# reruns only what the journal lacks; evaluations that time out are penalized rows (exit 0);
# slices [a:b] set elements a..b-1 in sweeps too.
# usage: test_cli_tune.sh PATH/TO/mmsim   (run from the repository root)
set -uo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
pass() { echo "ok: $*"; }
py=/usr/bin/python3; [ -x "$py" ] || py=python3
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
export OMPI_MCA_btl_vader_single_copy_mechanism=none
mpi() { local n=$1; shift; timeout 300 mpirun --oversubscribe -n "$n" "$@"; }
det() { rev "$1" | cut -d, -f2- | rev; }   # tune.csv without its wall_s column

"$py" - "$tmp" "$PWD" <<'PY'
import json, sys
tmp, root = sys.argv[1], sys.argv[2]
s = json.load(open(root + "/scenarios/lar-spatial.json"))
s["duration"] = 3
s["robot"] = root + "/robots/lar-spatial.json"
json.dump(s, open(tmp + "/lar.json", "w"))
spec = {"scenario": "lar.json",
        "parameters": {"gains.LCM.kp[0:3]": {"min": 1e3, "max": 1e6, "scale": "log"},
                       "gains.LCM.kd[0:3]": {"min": 1e3, "max": 1e6, "scale": "log"}},
        "objective": {"minimize": {"macro.pos_err_max_mm": 1.0, "macro.pos_err_rms_mm": 0.1}},
        "constraints": ["macro.tau_cmd_peak_N <= 50000", "macro.tau_min_N >= 0", "status == ok"],
        "algorithm": "bobyqa", "max_evals": 24, "starts": 2, "seed": 7}
json.dump(spec, open(tmp + "/spec.json", "w"))
bad = {
  "objective": ({k: v for k, v in spec.items() if k != "objective"}, "objective: missing"),
  "path": (dict(spec, parameters={"gains.LCM.kq[0:3]": {"min": 1, "max": 2}}), "parameters"),
  "minmax": (dict(spec, parameters={"gains.LCM.kp[0:3]": {"min": 2, "max": 1}}), 'parameters["gains.LCM.kp[0:3]"].max'),
  "log": (dict(spec, parameters={"gains.LCM.kp[0:3]": {"min": 0, "max": 1, "scale": "log"}}), "min: a log scale"),
  "slice": (dict(spec, parameters={"gains.LCM.kp[4:9]": {"min": 1, "max": 2}}), "slice [4:9] beyond"),
  "algorithm": (dict(spec, algorithm="newton"), "algorithm"),
  "constraint": (dict(spec, constraints=["macro.tau_peak_kN <= 4"]), "constraints[0]"),
  "status": (dict(spec, constraints=["status == failed"]), "constraints[0]"),
  "key": (dict(spec, objective={"minimize": {"macro.err": 1}}), 'objective.minimize["macro.err"]'),
  "list": (dict(spec, objective={"minimize": {"bodies.pos_err_max_mm": 1}}), 'objective.minimize["bodies.pos_err_max_mm"]'),
  "evals": (dict(spec, max_evals=1), "max_evals"),
  "unknown": (dict(spec, budget=3), "budget"),
  "cases": (dict(spec, cases={"combine": "median", "each": [{}]}), "cases.combine"),
  # keys no run of this scenario reports (every evaluation would be infeasible): refused before any run
  "nocat": (dict(spec, objective={"minimize": {"start.tau_N[0]": 1}}),
            'objective.minimize["start.tau_N[0]"]: a run of this scenario has no start.tau_N (only robots with catenary'),
  "nowinch": (dict(spec, constraints=["winch.power_peak_W <= 1e6"]),
              "constraints[0]: a run of this scenario has no winch.power_peak_W (null without winches)"),
  "body": (dict(spec, objective={"minimize": {"bodies.pos_err_max_mm[2]": 1}}),
           'objective.minimize["bodies.pos_err_max_mm[2]"]: bodies.pos_err_max_mm has 2 values in a run of this scenario (one per body: [0] .. [1])'),
  "casebody": (dict(spec, constraints=["bodies.tau_min_N[1] >= 0", "bodies.tau_min_N[2] >= 0"],
                    cases={"combine": "worst", "each": [{"disturbances[0].mean[0]": 400}]}),
               "constraints[1]: bodies.tau_min_N has 2 values in a run of this scenario (cases[0]) (one per body"),
}
for name, (doc, field) in bad.items():
    json.dump(doc, open(f"{tmp}/bad-{name}.json", "w"))
    open(f"{tmp}/bad-{name}.field", "w").write(field)
spec_c = dict(spec, max_evals=8, cases={"combine": "worst", "each": [{"disturbances[0].mean[0]": m} for m in (400, 800, 1200)]})
json.dump(spec_c, open(tmp + "/cases.json", "w"))
spec_t = dict(spec, run_timeout_s=1e-6, max_evals=6)
json.dump(spec_t, open(tmp + "/timeout.json", "w"))
PY

# ---- bad specs: exit 2, the field named, nothing written -----------------------------------
nbad=0
for f in "$tmp"/bad-*.json; do
  name=$(basename "$f" .json); field=$(cat "$tmp/$name.field")
  "$mmsim" tune "$f" --out "$tmp/out-$name" >/dev/null 2>"$tmp/$name.err"; rc=$?
  if [ $rc -ne 2 ] || ! grep -qF -- "$field" "$tmp/$name.err" || [ -e "$tmp/out-$name" ]; then
    fail "$name: exit $rc, '$(cat "$tmp/$name.err")' (wanted '$field', nothing written)"
  else nbad=$((nbad + 1)); fi
done
[ $nbad -eq 17 ] && pass "17 bad specs refused with exit 2 naming the field, nothing written (e.g. $(head -c 150 "$tmp/bad-slice.err"))"

# ---- one process --------------------------------------------------------------------------
if "$mmsim" tune "$tmp/spec.json" --out "$tmp/t1" >"$tmp/t1.out" 2>"$tmp/t1.err"; then
  pass "tune in one process: $(tail -1 "$tmp/t1.out")"
else
  fail "tune: $(tail -3 "$tmp/t1.err")"
fi
"$mmsim" run --scenario "$tmp/t1/best.json" --out "$tmp/best-run" >/dev/null 2>&1 || fail "best.json does not run"
if "$py" - "$tmp/t1" "$tmp/best-run/summary.json" <<'PY'; then pass "tune.csv has the baseline and 24 evaluations; best.json reruns to the best objective; it beats the printed gains"; else fail "tune outputs"; fi
import csv, json, sys
d, run = sys.argv[1], json.load(open(sys.argv[2]))
rows = list(csv.DictReader(open(d + "/tune.csv")))
s = json.load(open(d + "/summary.json"))
assert len(rows) == 25 and rows[0]["start"] == "-1", len(rows)
assert [r["start"] for r in rows[1:]] == ["0"] * 12 + ["1"] * 12, [r["start"] for r in rows]
assert s["evaluations"] == 24
best = s["best"]
obj = run["macro"]["pos_err_max_mm"] + 0.1 * run["macro"]["pos_err_rms_mm"]
assert abs(obj - best["objective"]) <= 1e-8 * best["objective"], (obj, best)
assert best["feasible"] and best["objective"] < s["baseline"]["objective"], (best, s["baseline"])
b = json.load(open(d + "/best.json"))
kp = b["gains"]["LCM"]["kp"]
assert kp[0] == kp[1] == kp[2] == best["parameters"]["gains.LCM.kp[0:3]"] and kp[3] == 1.6e6, kp
assert min(float(r["score"]) for r in rows) == best["score"]
print(f"  baseline {s['baseline']['objective']:.4g}, best {best['objective']:.4g} (start {best['start']}, evaluation {best['evaluation']})")
PY
grep -q "<svg" "$tmp/t1/convergence.svg" && grep -c "<path\|<polyline" "$tmp/t1/convergence.svg" >/dev/null && pass "convergence.svg written"

# ---- mpirun -n 1 and -n 2: the same outputs ---------------------------------------------------
if command -v mpirun >/dev/null; then
  for n in 1 2; do
    if mpi $n "$mmsim" tune "$tmp/spec.json" --out "$tmp/m$n" >"$tmp/m$n.out" 2>"$tmp/m$n.err" &&
       cmp -s <(det "$tmp/t1/tune.csv") <(det "$tmp/m$n/tune.csv") && cmp -s "$tmp/t1/summary.json" "$tmp/m$n/summary.json" &&
       cmp -s "$tmp/t1/best.json" "$tmp/m$n/best.json"; then
      pass "mpirun -n $n: tune.csv (but wall_s), summary.json and best.json identical to one process ($(tail -1 "$tmp/m$n.out" | cut -c1-90))"
    else
      fail "mpirun -n $n differs or failed: $(tail -3 "$tmp/m$n.err")"
    fi
  done
else
  fail "mpirun not found (openmpi-bin)"
fi

# ---- cases over ranks: 3 cases, 2 starts; -n 4 makes 2 groups of 2 ranks that share each
# evaluation's cases, -n 3 three groups of one; the outputs are those of one process -------
if command -v mpirun >/dev/null; then
  "$mmsim" tune "$tmp/cases.json" --out "$tmp/c1" >"$tmp/c1.out" 2>"$tmp/c1.err" || fail "cases tune: $(tail -3 "$tmp/c1.err")"
  for n in 3 4; do
    want="on $n processes in"; [ $n -eq 4 ] && want="on 4 processes (2 groups sharing each evaluation's cases)"
    if mpi $n "$mmsim" tune "$tmp/cases.json" --out "$tmp/c$n" >"$tmp/c$n.out" 2>"$tmp/c$n.err" &&
       grep -qF "$want" "$tmp/c$n.out" && cmp -s <(det "$tmp/c1/tune.csv") <(det "$tmp/c$n/tune.csv") &&
       cmp -s "$tmp/c1/summary.json" "$tmp/c$n/summary.json" && cmp -s "$tmp/c1/best.json" "$tmp/c$n/best.json"; then
      pass "cases (worst of 3) under mpirun -n $n: the outputs of one process ($(tail -1 "$tmp/c$n.out" | cut -c1-110))"
    else
      fail "cases under mpirun -n $n differ or failed: $(tail -1 "$tmp/c$n.out") $(tail -3 "$tmp/c$n.err")"
    fi
  done
fi

# ---- --resume after a journal cut mid-line ------------------------------------------------------
mkdir -p "$tmp/r"
cp "$tmp/t1/tune.spec.json" "$tmp/r/"
head -n 15 "$tmp/t1/tune.journal" >"$tmp/r/tune.journal"
sed -n 16p "$tmp/t1/tune.journal" | head -c 20 >>"$tmp/r/tune.journal"
if "$mmsim" tune "$tmp/spec.json" --out "$tmp/r" --resume >"$tmp/r.out" 2>"$tmp/r.err" &&
   cmp -s <(det "$tmp/t1/tune.csv") <(det "$tmp/r/tune.csv") && cmp -s "$tmp/t1/summary.json" "$tmp/r/summary.json" &&
   cmp -s "$tmp/t1/best.json" "$tmp/r/best.json"; then
  again=$(( $(grep -c . "$tmp/r/tune.journal") - 15 ))
  [ "$again" -eq 10 ] && pass "--resume after a cut journal: the same outputs, 10 evaluations run again (15 kept)" ||
    fail "--resume ran $again evaluations again (wanted 10)"
else
  fail "--resume differs: $(tail -3 "$tmp/r.err")"
fi
"$mmsim" tune "$tmp/spec.json" --out "$tmp/t1" >/dev/null 2>"$tmp/again.err"
[ $? -eq 2 ] && grep -q -- "--resume" "$tmp/again.err" && pass "a second tune into the same folder is refused (exit 2)" || fail "second tune: $(cat "$tmp/again.err")"

# ---- evaluations that time out: penalized rows, exit 0 ----------------------------------------
if "$mmsim" tune "$tmp/timeout.json" --out "$tmp/to" >/dev/null 2>"$tmp/to.err" &&
   "$py" - "$tmp/to" <<'PY'; then pass "every evaluation timing out: 6 penalized rows (score 1e12), exit 0"; else fail "timeouts: $(tail -2 "$tmp/to.err")"; fi
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/tune.csv")))
assert len(rows) == 7 and all(r["status"] == "timeout" and float(r["score"]) == 1e12 and r["feasible"] == "0" for r in rows), rows[:2]
assert json.load(open(sys.argv[1] + "/summary.json"))["best"]["feasible"] is False
PY

# ---- the schema takes every spec here and in scenarios/tune/, refuses bad ones ----------------
if "$py" - "$tmp" <<'PY'; then pass "docs/tune.schema.json takes every good spec, refuses 4 bad ones"; else fail "tune schema"; fi
import glob, json, sys, jsonschema
schema = json.load(open("docs/tune.schema.json"))
jsonschema.Draft7Validator.check_schema(schema)
v = jsonschema.Draft7Validator(schema)
for f in [sys.argv[1] + "/spec.json", sys.argv[1] + "/timeout.json"] + glob.glob("scenarios/tune/*.json"):
    errs = list(v.iter_errors(json.load(open(f))))
    assert not errs, (f, errs[0].message)
for name in ("objective", "algorithm", "cases", "unknown"):
    assert list(v.iter_errors(json.load(open(f"{sys.argv[1]}/bad-{name}.json")))), name
PY

# ---- a chain's third body: the objective and a constraint on run keys' entries (bodies.*[2]) ------
cat >"$tmp/chain.json" <<EOF
{"scenario": "$PWD/scenarios/chain-3.json", "parameters": {"gains.tip.kp[0:3]": {"min": 1000, "max": 100000, "scale": "log"}},
 "objective": {"minimize": {"bodies.pos_err_max_mm[2]": 1.0}}, "constraints": ["bodies.tau_min_N[2] >= 0", "status == ok"],
 "algorithm": "bobyqa", "max_evals": 8, "starts": 1, "seed": 1}
EOF
if "$mmsim" tune "$tmp/chain.json" --out "$tmp/chain" >"$tmp/chain.out" 2>"$tmp/chain.err" &&
   "$mmsim" run --scenario "$tmp/chain/best.json" --out "$tmp/chain-best" >/dev/null 2>&1 &&
   "$py" - "$tmp/chain" "$tmp/chain-best/summary.json" <<'PY'; then pass "chain-3: the tip's error tuned by bodies.pos_err_max_mm[2] ($(head -1 "$tmp/chain.out" | cut -c1-90))"; else fail "chain-3 tune: $(cat "$tmp/chain.err")"; fi
import json, sys
s, run = json.load(open(f"{sys.argv[1]}/summary.json")), json.load(open(sys.argv[2]))
best, base = s["best"]["objective"], s["baseline"]["objective"]
assert best < 0.5 * base, (best, base)   # a stiffer tip than the scenario's at least halves its error
got = run["bodies"]["pos_err_max_mm"][2]   # best.json rerun: the same figure (summary.json's 9 digits)
assert abs(best - got) <= 1e-8 * best, (best, run["bodies"]["pos_err_max_mm"])
PY

# ---- slices in sweeps ----------------------------------------------------------------------------
cat >"$tmp/sweep.json" <<'EOF'
{"scenario": "lar.json", "grid": {"gains.LCM.kp[3:6]": [2e6], "gains.CPM.kd[0:2]": [[11, 12]]}}
EOF
if "$mmsim" sweep "$tmp/sweep.json" --scenario-of 0 >"$tmp/sw.json" 2>"$tmp/sw.err" && "$py" - "$tmp/sw.json" <<'PY'; then pass "sweep slices: kp[3:6] = 2e6 sets elements 3..5, kd[0:2] = [11, 12] one by one"; else fail "sweep slices: $(cat "$tmp/sw.err")"; fi
import json, sys
s = json.load(open(sys.argv[1]))
assert s["gains"]["LCM"]["kp"] == [12500.0] * 3 + [2e6] * 3, s["gains"]["LCM"]["kp"]
assert s["gains"]["CPM"]["kd"] == [11, 12, 10000, 40000, 40000, 40000], s["gains"]["CPM"]["kd"]
PY

[ $fails -eq 0 ] && echo "all ok" || { echo "$fails failed"; exit 1; }
