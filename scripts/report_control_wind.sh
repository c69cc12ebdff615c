#!/usr/bin/env bash
# The "Control design in the design wind" part of docs/findings.md (issue 23), called by
# scripts/report.sh after report_control.sh: the LAR's LCM gains tuned by `mmsim tune` in the
# 10 m/s design wind (scenarios/tune/lar-wind-lcm-gains.json: rigid tethers, the tension LP),
# against the printed gains, on rigid tethers, on the 50 kW winches and on catenary tethers (the
# tuned gains are those of the rigid tune; the catenary runs take minutes each). Prints markdown.
# usage: scripts/report_control_wind.sh PATH/TO/mmsim TMPDIR
set -euo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim TMPDIR}
tmp=${2:?usage: $0 PATH/TO/mmsim TMPDIR}/control_wind
cd "$(dirname "$0")/.."
mkdir -p "$tmp"
say() { echo "report: $*" >&2; }
run() {   # name, then mmsim run arguments
  local name=$1; shift
  say "mmsim run $*"
  "$mmsim" run --out "$tmp/$name" "$@" >"$tmp/$name.log" 2>&1 || { echo "report: mmsim run $* failed:" >&2; cat "$tmp/$name.log" >&2; exit 1; }
}
say "mmsim tune scenarios/tune/lar-wind-lcm-gains.json"
"$mmsim" tune scenarios/tune/lar-wind-lcm-gains.json --out "$tmp/tune" >"$tmp/tune.log" 2>&1 ||
  { echo "report: mmsim tune failed:" >&2; cat "$tmp/tune.log" >&2; exit 1; }
# the same scenarios with the catenary tethers and the sag-compensating tension distribution
python3 - "$tmp" scenarios/lar-wind.json "$tmp/tune/best.json" <<'PY'
import json, sys
tmp = sys.argv[1]
for name, f in (("printed", sys.argv[2]), ("tuned", sys.argv[3])):
    s = json.load(open(f))
    s["robot"] = "robots/lar-catenary.json"
    s["controller"] = {"law": "pd", "cable_model": "robot"}
    json.dump(s, open(f"{tmp}/{name}-catenary.json", "w"))
PY
lp="--resolver feasible"
run printed_pinv --scenario scenarios/lar-wind.json
run printed_rigid --scenario scenarios/lar-wind.json $lp
run printed_winches --scenario scenarios/lar-wind.json --robot robots/lar-winches.json $lp
run tuned_rigid --scenario "$tmp/tune/best.json" $lp
run tuned_winches --scenario "$tmp/tune/best.json" --robot robots/lar-winches.json $lp
# the two catenary runs (minutes each) side by side
run printed_catenary --scenario "$tmp/printed-catenary.json" $lp &
run tuned_catenary --scenario "$tmp/tuned-catenary.json" $lp
wait
python3 - "$tmp" <<'PY'
import json, os, sys
tmp = sys.argv[1]
def S(name): return json.load(open(os.path.join(tmp, name, "summary.json")))
def g(v, d=3):
    if v is None: return "n/a"
    return "0" if v == 0 else f"{v:.{d}g}"
T = json.load(open(os.path.join(tmp, "tune", "summary.json")))
names = ["printed_pinv", "printed_rigid", "tuned_rigid", "printed_winches", "tuned_winches", "printed_catenary", "tuned_catenary"]
R = {k: S(k) for k in names}
out = []
w = out.append
w("### The LAR in its design wind: tuned gains against the printed ones\n")
w("`scenarios/lar-wind.json` (10 m/s mean wind along x with a 2.5 m/s RMS gust, 60 s holding home; the aerostat's drag alone is")
w("9.52 kN, about twice each tether's pretension). With the printed gains the pseudo-inverse asks tethers to push, so every")
w("run here but the first uses the tension LP (`--resolver feasible`: tensions within [τ_min, τ_max]). `mmsim tune`")
w("(`scenarios/tune/lar-wind-lcm-gains.json`: BOBYQA, 4 starts, 200 evaluations of the 60 s run on rigid tethers, the same")
w("four LCM gain groups and boxes as above) minimizes the LCM's largest error with every commanded tension within its")
w("cable's limits, no cable asked to push and the run ok. The tuned gains are then run as they are on the 50 kW, 2 Hz")
w("winches and on the catenary tethers (`robots/lar-catenary.json`, with their 14 mm diameter's wind drag, and")
w("`cable_model: robot`); they were not tuned there.\n")
w("| | printed, pinv | printed | tuned | printed, winches | tuned, winches | printed, catenary | tuned, catenary |")
w("| --- | --- | --- | --- | --- | --- | --- | --- |")
def row(label, a, b, d=4):
    w(f"| {label} | " + " | ".join(g(R[k][a][b] if b else R[k][a], d) for k in names) + " |")
row("status", "status", None)
row("LCM position error max (mm)", "macro", "pos_err_max_mm")
row("LCM position error rms (mm)", "macro", "pos_err_rms_mm")
row("CPM position error max (mm)", "micro", "pos_err_max_mm")
row("tether tension asked, peak (N)", "macro", "tau_cmd_peak_N")
row("tether tension, lowest (N)", "macro", "tau_min_N")
row("CPM tension asked, peak (N)", "micro", "tau_cmd_peak_N")
row("samples asking a push", "push_fraction", None, 3)
row("samples with no feasible tensions", "infeasible_fraction", None, 3)
w("| winch power peak (W) | — | — | — | " + " | ".join(g(R[k]["winch"]["power_peak_W"], 4) for k in names[3:5]) + " | — | — |")
w("| samples with a winch limit acting | — | — | — | " + " | ".join(g(R[k]["winch"]["limited_fraction"], 3) for k in names[3:5]) + " | — | — |")
p = T["best"]["parameters"]
gains = ", ".join(g(p[x], 3) for x in ("gains.LCM.kp[0:3]", "gains.LCM.kd[0:3]", "gains.LCM.kp[3:6]", "gains.LCM.kd[3:6]"))
w("")
w(f"Tuned LCM K_P, K_D (translation), K_P, K_D (rotation): {gains} (printed 1.25e+04, 1.25e+04, 1.6e+06, 1.6e+06); "
  f"{T['evaluations']} evaluations, the best at start {T['best']['start']}, evaluation {T['best']['evaluation']}, "
  f"{'feasible' if T['best']['feasible'] else 'INFEASIBLE'}.\n")
pp, pr, tr = (R[k]["macro"]["pos_err_max_mm"] for k in ("printed_pinv", "printed_rigid", "tuned_rigid"))
ok = T["best"]["feasible"] and R["tuned_rigid"]["push_fraction"] == 0 and R["tuned_rigid"]["macro"]["tau_cmd_peak_N"] <= 5e4
met = ok and tr <= 0.5 * pr
w(f"**Target: at least halve the printed gains' largest LCM error with every tension within its limits.** On rigid tethers "
  + ("met" if met else "**not met**") + f": {g(tr, 4)} mm against {g(pr, 4)} mm with the same tension LP ({g(pr / tr, 3)}× better; "
  f"{g(pp, 4)} mm with the printed gains' own pseudo-inverse, which asks pushes at {g(100 * R['printed_pinv']['push_fraction'], 3)} % of the samples), "
  f"tethers asked up to {g(R['tuned_rigid']['macro']['tau_cmd_peak_N'], 3)} N of 50 kN, none below {g(R['tuned_rigid']['macro']['tau_min_N'], 3)} N. "
  f"The LP still finds no tensions within the limits for the whole wanted wrench at {g(100 * R['tuned_rigid']['infeasible_fraction'], 3)} % "
  f"of the samples ({g(100 * R['printed_rigid']['infeasible_fraction'], 3)} % with the printed gains): the CPM's 5 kN cables are at their limit "
  "there, and the tune's constraints, on the tensions, do not see it.")
tw, pw = R["tuned_winches"]["macro"]["pos_err_max_mm"], R["printed_winches"]["macro"]["pos_err_max_mm"]
w(f"On the 50 kW winches the same gains give {g(tw, 4)} mm ({g(pw, 4)} mm printed; winch power up to "
  f"{g(R['tuned_winches']['winch']['power_peak_W'], 3)} W, a winch limit acting at {g(100 * R['tuned_winches']['winch']['limited_fraction'], 3)} % of the samples).")
tc, pc = R["tuned_catenary"]["macro"]["pos_err_max_mm"], R["printed_catenary"]["macro"]["pos_err_max_mm"]
w(f"On the catenary tethers, whose own drag the wind adds, the LCM is lost with either: {g(pc / 1e3, 3)} m printed, {g(tc / 1e3, 3)} m tuned "
  "(the tethers' drag is not in the tune, and 1 km tethers at this pretension do not hold the aerostat in this wind; tuning on them, at")
w("minutes a run, is not done here).")
w(f"**Against the designers' \"few cm\"** (SPIE 4015, the feed in a 10 m/s wind): the tuned LCM's {g(tr / 10, 3)} cm on rigid tethers is "
  f"{g(tr / 30, 2)}× a 3 cm \"few cm\", and the LCM is not the feed: the CPM stays within {g(R['tuned_rigid']['micro']['pos_err_max_mm'], 3)} mm of its pose")
w("there (its own actuators ideal, its cables rigid). Nahon et al.'s 85 cm worst case with 50 kW winches is of the LCM; ours on the")
w(f"winches is {g(tw / 10, 3)} cm. The tethers' pretension and the designers' gains were not available to us.\n")
print("\n".join(out))
PY
