#!/usr/bin/env bash
# `mmsim sweep` end to end (issue 13): a 3 x 2 grid in one process and under `mpirun -n 1/2/3`
# gives the same sweep.csv (wall-clock columns aside), every row equals `mmsim run` on that
# run's scenario, sweep.json and the figures agree with the rows, failing runs are rows with
# their status, spec errors exit 2 naming the field before any run, and a sweep killed with
# SIGKILL (the process, one rank, or mpirun) finishes with --resume into the same sweep.csv.
# usage: test_cli_sweep.sh PATH/TO/mmsim   (run from the repository root)
set -uo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
tmp=$(mktemp -d)
bg=""
cleanup() { [ -n "$bg" ] && kill -9 $bg 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
pass() { echo "ok: $*"; }
py=/usr/bin/python3; [ -x "$py" ] || py=python3   # Debian's interpreter, not another on PATH

# Open MPI refuses to start as root (CI, containers) unless told twice; --oversubscribe lets
# -n 3 start on a 2-core machine
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
export OMPI_MCA_btl_vader_single_copy_mechanism=none   # no ptrace-based copies in containers
mpi() { local n=$1; shift; timeout 120 mpirun --oversubscribe -n "$n" "$@"; }

# the sweep.csv without its last three (wall-clock) columns
det() { rev "$1" | cut -d, -f4- | rev; }

# ---- a 3 x 2 grid, the scenario a file relative to the spec ----------------------------------
"$py" - "$tmp/paper.json" <<'PY'
import json, sys
s = json.load(open("scenarios/paper.json"))
s["duration"] = 1.0
json.dump(s, open(sys.argv[1], "w"))
PY
cat >"$tmp/grid.json" <<'EOF'
{"description": "3 x 2: macro K_P (logspace) x micro K_d of the angle only",
 "scenario": "paper.json",
 "grid": {"gains.macro.kp": {"logspace": [1e5, 1e7, 3]}, "gains.micro.kd[2]": [1e6, 1e7]},
 "objective": {"key": "improvement_ratio", "goal": "max"}}
EOF
if "$mmsim" sweep "$tmp/grid.json" --out "$tmp/g0" >"$tmp/g0.out" 2>"$tmp/g0.err"; then
  pass "3 x 2 grid in one process: $(cat "$tmp/g0.out")"
else
  fail "3 x 2 grid in one process: $(cat "$tmp/g0.err")"
fi
grep -q '^mmsim sweep: 6/6 runs (100%)' "$tmp/g0.err" && pass "progress on stderr: one line per 10 %, the last at 6/6" ||
  fail "no progress line for 6/6 runs: $(cat "$tmp/g0.err")"

"$py" - "$tmp/g0" <<'PY' && pass "rows in index order, axis 0 slowest, a number sets every element, [2] one" || fail "grid layout"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/sweep.csv")))
assert [r["index"] for r in rows] == [str(i) for i in range(6)], [r["index"] for r in rows]
assert [r["gains.macro.kp"] for r in rows] == ["100000", "100000", "1000000", "1000000", "10000000", "10000000"]
assert [r["gains.micro.kd[2]"] for r in rows] == ["1000000", "10000000"] * 3
assert all(r["status"] == "ok" and r["message"] == "" for r in rows)
cols = list(rows[0].keys())
assert cols[-3:] == ["solver.wall_s", "solver.realtime_factor", "wall_s"], cols[-3:]
PY

# every row is `mmsim run` on the run's scenario (--scenario-of prints it)
ok_rows=0
for i in 0 1 2 3 4 5; do
  "$mmsim" sweep "$tmp/grid.json" --scenario-of $i >"$tmp/s$i.json" 2>"$tmp/s.err" &&
    "$mmsim" run --scenario "$tmp/s$i.json" --out "$tmp/r$i" >/dev/null 2>>"$tmp/s.err" &&
    "$py" - "$tmp/g0/sweep.csv" $i "$tmp/r$i/summary.json" "$tmp/s$i.json" <<'PY' && ok_rows=$((ok_rows + 1))
import csv, json, sys
row = list(csv.DictReader(open(sys.argv[1])))[int(sys.argv[2])]
summ, scen = json.load(open(sys.argv[3])), json.load(open(sys.argv[4]))
kp, kd = float(row["gains.macro.kp"]), float(row["gains.micro.kd[2]"])
assert scen["gains"]["macro"]["kp"] == [kp] * 3, scen["gains"]["macro"]["kp"]
assert scen["gains"]["micro"]["kd"] == [1e7, 1e7, kd], scen["gains"]["micro"]["kd"]
n = 0
for key, text in row.items():
    if key in ("index", "status", "message", "warnings", "wall_s", "solver.wall_s", "solver.realtime_factor") or key.startswith("gains."):
        continue
    v = summ
    for part in key.split(".", 1):
        v = v[part]
    assert (text == "" and v is None) or (text != "" and float(text) == v), (key, text, v)
    n += 1
assert row["warnings"] == "; ".join(summ["warnings"]), (row["warnings"], summ["warnings"])
leaves = sum(len(v) if isinstance(v, dict) else 1 for k, v in summ.items() if k not in ("scenario", "status", "message", "warnings"))
assert n == leaves - 2, (n, leaves)   # every summary key but the two wall-clock ones
PY
done
[ $ok_rows -eq 6 ] && pass "each of the 6 rows holds exactly the numbers of mmsim run on its scenario" ||
  fail "only $ok_rows of 6 rows equal mmsim run: $(cat "$tmp/s.err")"

"$py" - "$tmp/g0" <<'PY' && pass "sweep.json: counts, min/median/max per key and the best run agree with the rows" || fail "sweep.json"
import csv, json, statistics, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/sweep.csv")))
j = json.load(open(d + "/sweep.json"))
assert j["runs"] == 6 and j["grid_points"] == 6 and j["samples"] == 1 and j["counts"] == {"ok": 6}, j["counts"]
assert j["spec"]["scenario"]["duration"] == 1.0, "the spec as run inlines its scenario"
for key in ("macro.pos_err_max_mm", "micro.pos_err_max_mm", "improvement_ratio"):
    vals = [float(r[key]) for r in rows]
    st = j["keys"][key]
    assert (st["min"], st["max"], st["n"]) == (min(vals), max(vals), 6), (key, st)
    assert abs(st["median"] - statistics.median(vals)) <= 1e-12 * abs(st["median"]), (key, st)
ratios = [float(r["improvement_ratio"]) for r in rows]
best = max(range(6), key=lambda i: (ratios[i], -i))
assert j["best"]["index"] == best and j["best"]["value"] == ratios[best], (j["best"], best)
assert j["best"]["values"]["gains.macro.kp"] == float(rows[best]["gains.macro.kp"])
PY

"$py" - "$tmp/g0" <<'PY' && pass "figures: a 3 x 2 heat map with a colour bar per default key, the base scenario's K_P outlined" || fail "figures"
import sys, xml.etree.ElementTree as ET
d = sys.argv[1]
ns = "{http://www.w3.org/2000/svg}"
for key in ("improvement_ratio", "macro.pos_err_max_mm", "micro.pos_err_max_mm"):
    root = ET.parse(f"{d}/sweep_{key}.svg").getroot()
    rects = root.findall(f"{ns}rect")
    cells = [r for r in rects if r.get("fill", "").startswith("#") and float(r.get("width")) > 50]
    assert len(cells) == 6, (key, len(cells))
    assert sum(1 for r in rects if r.get("width") == "20") == 50, "colour bar"
    texts = " ".join(t.text or "" for t in root.iter(f"{ns}text"))
    assert "gains.macro.kp (N/m), log scale" in texts and key in texts, texts[:200]
    # K_P = 1e6 is the scenario's own value, and every kd[2] differs from 1e7 but one: 1e7
    outlined = [r for r in rects if r.get("stroke") == "white"]
    assert len(outlined) == 1, len(outlined)
PY

"$py" - "$tmp/g0" <<'PY' && pass "heat map: the best run's ring at its cell's centre, the colour-bar title right of its widest tick" || fail "heat-map marks"
import json, sys, xml.etree.ElementTree as ET
d = sys.argv[1]
ns = "{http://www.w3.org/2000/svg}"
best = json.load(open(f"{d}/sweep.json"))["best"]["index"]
L, R, T, B, nx, ny = 110, 680, 60, 500, 2, 3          # the plot frame, 2 kd[2] x 3 K_P cells
root = ET.parse(f"{d}/sweep_improvement_ratio.svg").getroot()
frame = [r for r in root.findall(f"{ns}rect") if r.get("stroke") == "black"][-1]
for key in ("improvement_ratio", "macro.pos_err_max_mm", "micro.pos_err_max_mm"):
    svg = ET.parse(f"{d}/sweep_{key}.svg").getroot()
    ticks = [t for t in svg.iter(f"{ns}text") if t.get("x") == str(R + 58) and t.get("text-anchor") == "start"]
    labels = [t.text for t in ticks]
    assert len(ticks) == 6 and len(set(labels)) == 6, (key, labels)     # the micro error spans 1e-7 mm
    right = max(float(t.get("x")) + 7 * len(t.text) for t in ticks)   # 12 px sans-serif: < 7 px a character
    title = [t for t in svg.iter(f"{ns}text") if t.get("class") == "cbar-title"][0]
    tx = float(title.get("transform").split("(")[1].split()[0])
    assert right < tx < 820, (key, tx, right)
assert [float(frame.get(k)) for k in ("x", "y", "width", "height")] == [L, T, R - L, B - T]
ring = [c for c in root.findall(f"{ns}circle") if c.get("class") == "best"]
assert len(ring) == 1, "no best-run marker"
j, i = divmod(best, nx)                                  # axis 0 (K_P) slowest, drawn upwards
cx, cy = L + (i + 0.5) * (R - L) / nx, B - (j + 0.5) * (B - T) / ny
assert abs(float(ring[0].get("cx")) - cx) < 0.01 and abs(float(ring[0].get("cy")) - cy) < 0.01, (ring[0].attrib, cx, cy)
PY

cat >"$tmp/three.json" <<'EOF'
{"scenario": "paper.json", "grid": {"gains.macro.kp": [1e5, 1e6], "gains.micro.kp[0]": [1e5, 2e5, 4e5], "duration": [0.5, 1]},
 "random": {"samples": 1, "vars": {}}, "figures": ["micro.pos_err_max_mm"]}
EOF
"$mmsim" sweep "$tmp/three.json" --out "$tmp/axes3" >/dev/null 2>"$tmp/axes3.err" || fail "three axes: $(tail -2 "$tmp/axes3.err")"
"$py" - "$tmp/axes3" <<'PY' && pass "three axes: a histogram with integer count ticks and one plot per axis (median, min, max)" || fail "figures of three axes"
import csv, statistics, sys, xml.etree.ElementTree as ET
d = sys.argv[1]
ns = "{http://www.w3.org/2000/svg}"
root = ET.parse(f"{d}/sweep_micro.pos_err_max_mm.svg").getroot()
counts = [t.text for t in root.iter(f"{ns}text") if t.get("text-anchor") == "end"]
assert counts and all(c.isdigit() for c in counts), counts
rows = list(csv.DictReader(open(f"{d}/sweep.csv")))
for axis, name, n in (("gains.macro.kp", "gains.macro.kp", 2), ("gains.micro.kp[0]", "gains.micro.kp_0_", 3), ("duration", "duration", 2)):
    root = ET.parse(f"{d}/sweep_micro.pos_err_max_mm_by_{name}.svg").getroot()
    lines = root.findall(f"{ns}polyline")
    assert len(lines) == 3 and all(len(l.get("points").split()) == n for l in lines), (axis, len(lines))
    texts = " ".join(t.text or "" for t in root.iter(f"{ns}text"))
    assert f"against {axis}" in texts and f"of the {12 // n} runs per point" in texts, texts[:300]
    # the median line follows the medians of the rows at each value (higher value, higher point)
    vals = sorted({float(r[axis]) for r in rows})
    med = [statistics.median(float(r["micro.pos_err_max_mm"]) for r in rows if float(r[axis]) == v) for v in vals]
    ys = [float(p.split(",")[1]) for p in lines[0].get("points").split()]
    for a in range(n):
        for b in range(n):
            if med[a] < med[b] * (1 - 1e-3):
                assert ys[a] > ys[b], (axis, ys, med)
PY

# ---- the JSON Schema accepts the specs used here and in make report, and refuses bad ones ------
"$py" - "$tmp" <<'PY' && pass "docs/sweep.schema.json: a draft-07 schema that takes every spec here and in scenarios/sweeps/, refuses bad ones" || fail "sweep schema"
import glob, json, sys
import jsonschema
schema = json.load(open("docs/sweep.schema.json"))
jsonschema.Draft7Validator.check_schema(schema)
v = jsonschema.Draft7Validator(schema)
specs = [sys.argv[1] + "/grid.json"] + sorted(glob.glob("scenarios/sweeps/*.json"))
assert len(specs) >= 4, specs
for p in specs:
    v.validate(json.load(open(p)))
for bad in [{"scenario": {}}, {"scenario": {}, "grid": {"a..b": [1]}}, {"scenario": {}, "grid": {"duration": []}},
            {"scenario": {}, "random": {"samples": 1, "vars": {"a": {"gauss": [1, 2]}}}},
            {"scenario": {}, "grid": {"duration": [1]}, "objective": {"key": "x", "goal": "most"}},
            {"scenario": {}, "random": {"samples": 1, "vars": {"a": {"int": [1, 2.5]}}}}]:
    assert not v.is_valid(bad), bad
PY

# ---- the same grid under mpirun -n 1, 2, 3: the same rows -------------------------------------
if ! command -v mpirun >/dev/null; then
  fail "mpirun not found (openmpi-bin; make deps installs it)"
else
  for n in 1 2 3; do
    if mpi $n "$mmsim" sweep "$tmp/grid.json" --out "$tmp/g$n" >"$tmp/gn.out" 2>"$tmp/gn.err"; then
      if cmp -s <(det "$tmp/g0/sweep.csv") <(det "$tmp/g$n/sweep.csv"); then
        pass "mpirun -n $n: sweep.csv byte-identical to one process ($(cat "$tmp/gn.out"))"
      else
        fail "mpirun -n $n: sweep.csv differs: $(diff <(det "$tmp/g0/sweep.csv") <(det "$tmp/g$n/sweep.csv") | head -5)"
      fi
    else
      fail "mpirun -n $n: $(tail -5 "$tmp/gn.err")"
    fi
  done
  "$py" - "$tmp/g3/sweep.json" <<'PY' && pass "sweep.json under -n 3: 3 processes, each ran some of the 6 runs" || fail "sweep.json ranks under -n 3"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["processes"] == 3 and [r["rank"] for r in j["ranks"]] == [0, 1, 2], j["ranks"]
assert sum(r["runs"] for r in j["ranks"]) == 6, j["ranks"]
assert all(r["runs"] >= 1 for r in j["ranks"]), f"a rank ran nothing: {j['ranks']}"   # the manager too
assert all(0 <= r["busy_fraction"] <= 1 for r in j["ranks"]), j["ranks"]
PY
fi

# ---- failing runs are rows ---------------------------------------------------------------------
cat >"$tmp/fail.json" <<'EOF'
{"scenario": {"duration": 1.2, "disturbances": [{"kind": "step", "target": "micro", "start": 0, "F": [0, 0, 0]}]},
 "grid": {"disturbances[0].F[0]": [0, 10000], "solver.max_steps": [5, 500000]}}
EOF
if "$mmsim" sweep "$tmp/fail.json" --out "$tmp/f" >/dev/null 2>"$tmp/f.err"; then
  "$py" - "$tmp/f" <<'PY' && pass "a step budget and a push out of the workspace: solver_failed and outside_workspace rows, the sweep goes on" || fail "failing runs"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/sweep.csv")))
st = [r["status"] for r in rows]
assert st == ["solver_failed", "ok", "solver_failed", "outside_workspace"], st
assert "IDA_TOO_MUCH_WORK" in rows[0]["message"] and "left the workspace" in rows[3]["message"]
assert rows[3]["solver.failed"] == "1" and float(rows[3]["micro.pos_err_max_mm"]) > 100
j = json.load(open(sys.argv[1] + "/sweep.json"))
assert j["counts"] == {"ok": 1, "solver_failed": 2, "outside_workspace": 1}, j["counts"]
PY
else
  fail "a sweep with failing runs exited non-zero: $(cat "$tmp/f.err")"
fi
cat >"$tmp/slow.json" <<'EOF'
{"scenario": {}, "grid": {"duration": [15]}, "run_timeout_s": 0.001}
EOF
if "$mmsim" sweep "$tmp/slow.json" --out "$tmp/t" >/dev/null 2>"$tmp/t.err"; then
  "$py" - "$tmp/t/sweep.csv" <<'PY' && pass "run_timeout_s: a run past its wall-time limit is a timeout row without numbers" || fail "timeout row"
import csv, sys
(r,) = list(csv.DictReader(open(sys.argv[1])))
assert r["status"] == "timeout" and r["message"] == "wall-time limit of 0.001 s reached", r
assert r["macro.pos_err_max_mm"] == "" and r["duration_s"] == "", r
PY
else
  fail "timeout sweep exited non-zero: $(cat "$tmp/t.err")"
fi

# ---- spec errors: exit 2, the field named, nothing run ---------------------------------------
check_bad() {   # expected message, spec text
  printf '%s\n' "$2" >"$tmp/bad.json"
  "$mmsim" sweep "$tmp/bad.json" --out "$tmp/bad" >/dev/null 2>"$tmp/bad.err"
  local rc=$?
  if [ $rc -ne 2 ]; then fail "bad spec ($2): exit $rc, want 2"
  elif ! grep -qF -- "$1" "$tmp/bad.err"; then fail "bad spec ($2): message lacks '$1': $(cat "$tmp/bad.err")"
  elif [ -e "$tmp/bad" ]; then fail "bad spec ($2): the output folder was created"
  else pass "bad spec exit 2: $(cat "$tmp/bad.err")"; fi
}
check_bad 'grid["gains.macro.kq"]: no such scenario field' '{"scenario": {}, "grid": {"gains.macro.kq": [1, 2]}}'
check_bad 'grid["duration"]: empty axis' '{"scenario": {}, "grid": {"duration": []}}'
check_bad 'grid["params.M"][1]: the scenario reader refuses -1' '{"scenario": {}, "grid": {"params.M": [100, -1]}}'
check_bad 'random.vars["disturbances[0].seed"]' '{"scenario": "'"$tmp"'/paper.json", "random": {"samples": 2, "vars": {"disturbances[0].seed": {"int": [1, 9]}}}}'
check_bad 'objective.key' '{"scenario": {}, "grid": {"duration": [1]}, "objective": {"key": "speed", "goal": "max"}}'
# each value alone is fine, a draw of the combination is not: that run is a setup_failed row
# (issue 19), the others run
printf '%s\n' '{"scenario": {"duration": 0.2}, "grid": {"params.R_B": [10, 20]}, "random": {"samples": 1, "vars": {"params.R_A": {"uniform": [15, 16]}}}}' >"$tmp/draw.json"
if ! "$mmsim" sweep "$tmp/draw.json" --out "$tmp/draw" >/dev/null 2>"$tmp/draw.err"; then fail "draw refused: $(cat "$tmp/draw.err")"
elif ! sed -n 2p "$tmp/draw/sweep.csv" | grep -q '^0,10,[0-9.]*,ok,'; then fail "draw: run 0 $(sed -n 2p "$tmp/draw/sweep.csv" | cut -c1-200)"
elif ! sed -n 3p "$tmp/draw/sweep.csv" | grep -q '^1,20,[0-9.]*,setup_failed,.*the scenario reader refuses its values: params.R_B'; then
  fail "draw: run 1 $(sed -n 3p "$tmp/draw/sweep.csv" | cut -c1-200)"
else pass "a draw the reader refuses: a setup_failed row, the sweep goes on"; fi
printf '{not json' >"$tmp/bad.json"
"$mmsim" sweep "$tmp/bad.json" --out "$tmp/bad" >/dev/null 2>"$tmp/bad.err"
[ $? -eq 2 ] && grep -q 'malformed JSON' "$tmp/bad.err" && pass "malformed spec: exit 2" || fail "malformed spec: $(cat "$tmp/bad.err")"
"$mmsim" sweep "$tmp/grid.json" >/dev/null 2>"$tmp/bad.err"
[ $? -eq 2 ] && grep -q -- '--out DIR is required' "$tmp/bad.err" && pass "no --out: exit 2" || fail "no --out: $(cat "$tmp/bad.err")"
"$mmsim" sweep "$tmp/grid.json" --out "$tmp/g0" >/dev/null 2>"$tmp/bad.err"
[ $? -eq 2 ] && grep -q 'add --resume' "$tmp/bad.err" && pass "an existing sweep folder without --resume: exit 2" || fail "reuse of a sweep folder: $(cat "$tmp/bad.err")"
sed 's/1e6, 1e7/1e6, 2e7/' "$tmp/grid.json" >"$tmp/grid2.json"
"$mmsim" sweep "$tmp/grid2.json" --out "$tmp/g0" --resume >/dev/null 2>"$tmp/bad.err"
[ $? -eq 2 ] && grep -q 'differs from the one' "$tmp/bad.err" && pass "--resume with another spec: exit 2" || fail "--resume with another spec: $(cat "$tmp/bad.err")"

# ---- kill at any moment, --resume, the same sweep.csv ----------------------------------------
cat >"$tmp/long.json" <<'EOF'
{"scenario": "paper.json", "grid": {"gains.macro.kp": {"logspace": [1e5, 1e7, 160]}, "duration": [3]}}
EOF
"$mmsim" sweep "$tmp/long.json" --out "$tmp/ref" >/dev/null 2>&1 || fail "the uninterrupted long sweep failed"

journal_lines() { [ -f "$1/sweep.journal" ] && wc -l <"$1/sweep.journal" || echo 0; }
# wait until DIR's journal has N rows (at most 60 s); 0 if it got there
wait_rows() { for _ in $(seq 3000); do [ "$(journal_lines "$1")" -ge "$2" ] && return 0; sleep 0.02; done; return 1; }
rank_pid() {   # the child of mpirun $1 with rank $2
  for c in $(pgrep -P "$1"); do
    tr '\0' '\n' <"/proc/$c/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$2" && { echo "$c"; return; }
  done
}
check_resumed() {   # folder, what was killed, how it was resumed
  local done_before=$1; shift
  if [ "$done_before" -ge 160 ]; then fail "$2: the sweep finished before the kill (cannot test the resume)"; return; fi
  if cmp -s <(det "$tmp/ref/sweep.csv") <(det "$1/sweep.csv"); then
    pass "$2 after $done_before of 160 rows, $3: the same sweep.csv"
  else
    fail "$2, $3: sweep.csv differs from the uninterrupted one: $(diff <(det "$tmp/ref/sweep.csv") <(det "$1/sweep.csv") | head -4)"
  fi
}

# one process, SIGKILL; then a row cut in half as a kill during a write would leave it
"$mmsim" sweep "$tmp/long.json" --out "$tmp/k1" >/dev/null 2>&1 & bg=$!
wait_rows "$tmp/k1" 5; kill -9 $bg; wait $bg 2>/dev/null; bg=""
n1=$(journal_lines "$tmp/k1")
printf '159,10000000,3,ok,,3,301,0.0' >>"$tmp/k1/sweep.journal"
if "$mmsim" sweep "$tmp/long.json" --out "$tmp/k1" --resume >/dev/null 2>"$tmp/k1.err"; then
  grep -q "resuming: $n1 of 160 runs done" "$tmp/k1.err" || fail "resume did not report $n1 runs done: $(head -2 "$tmp/k1.err")"
  check_resumed "$n1" "$tmp/k1" "SIGKILL of the process (and a half-written row)" "--resume in one process"
else
  fail "--resume after SIGKILL: $(tail -3 "$tmp/k1.err")"
fi

if command -v mpirun >/dev/null; then
  # one rank (a worker) killed: mpirun ends the job; resume on 3 processes
  mpirun --oversubscribe -n 2 "$mmsim" sweep "$tmp/long.json" --out "$tmp/k2" >/dev/null 2>&1 & bg=$!
  r1=""   # looked up before the rows come: reading /proc is slow on a loaded machine
  for _ in $(seq 500); do r1=$(rank_pid $bg 1); [ -n "$r1" ] && break; sleep 0.02; done
  wait_rows "$tmp/k2" 5
  [ -n "$r1" ] && kill -9 "$r1" || fail "no rank 1 found among the children of mpirun"
  wait $bg 2>/dev/null; bg=""
  n2=$(journal_lines "$tmp/k2")
  if mpi 3 "$mmsim" sweep "$tmp/long.json" --out "$tmp/k2" --resume >/dev/null 2>"$tmp/k2.err"; then
    check_resumed "$n2" "$tmp/k2" "SIGKILL of rank 1 under mpirun -n 2" "--resume under mpirun -n 3"
  else
    fail "--resume after a killed rank: $(tail -3 "$tmp/k2.err")"
  fi
  # mpirun itself killed: its ranks live on for a moment; the resume waits for their lock
  mpirun --oversubscribe -n 2 "$mmsim" sweep "$tmp/long.json" --out "$tmp/k3" >/dev/null 2>&1 & bg=$!
  wait_rows "$tmp/k3" 5
  kill -9 $bg; wait $bg 2>/dev/null; bg=""
  n3=$(journal_lines "$tmp/k3")
  if mpi 2 "$mmsim" sweep "$tmp/long.json" --out "$tmp/k3" --resume >/dev/null 2>"$tmp/k3.err"; then
    check_resumed "$n3" "$tmp/k3" "SIGKILL of mpirun -n 2" "--resume under mpirun -n 2"
  else
    fail "--resume after a killed mpirun: $(tail -3 "$tmp/k3.err")"
  fi
fi

[ $fails -eq 0 ] && echo "test_cli_sweep: all passed" || echo "test_cli_sweep: $fails failed"
[ $fails -eq 0 ]
