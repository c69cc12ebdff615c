#!/usr/bin/env bash
# The "Control design" section of docs/findings.md (issue 23), called by scripts/report.sh:
# the paper robot (robots/paper-2x4rpr.json) under pd, pd_ff and ctc with the paper's gust
# (scenarios/control/), and the LAR's LCM gains tuned by `mmsim tune` (scenarios/tune/) against
# the printed ones, rigid tethers with and without the 50 kW winches; then the same in the 10 m/s
# design wind (scenarios/tune/lar-wind-*.json, the tension LP; the tethers' margin; the printed and
# tuned gains on rigid, winch and catenary tethers, runs of minutes; the mean wind speed sweep),
# rendered by report_control_wind.py. Prints markdown.
# usage: scripts/report_control.sh PATH/TO/mmsim TMPDIR
set -euo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim TMPDIR}
tmp=${2:?usage: $0 PATH/TO/mmsim TMPDIR}/control
cd "$(dirname "$0")/.."
mkdir -p "$tmp"
say() { echo "report: $*" >&2; }
run() {   # name, then mmsim run arguments
  local name=$1; shift
  say "mmsim run $*"
  "$mmsim" run --out "$tmp/$name" "$@" >"$tmp/$name.log" 2>&1 || { echo "report: mmsim run $* failed:" >&2; cat "$tmp/$name.log" >&2; exit 1; }
}
tune() {  # name, spec, then options of the run of its best.json
  say "mmsim tune $2"
  "$mmsim" tune "$2" --out "$tmp/$1" >"$tmp/$1.log" 2>&1 || { echo "report: mmsim tune $2 failed:" >&2; cat "$tmp/$1.log" >&2; exit 1; }
  run "$1_best" --scenario "$tmp/$1/best.json" "${@:3}"
}
for law in pd pd_ff ctc; do run "paper_$law" --scenario "scenarios/control/paper-$law.json"; done
run lar --scenario scenarios/lar-spatial.json
run lar_winches --scenario scenarios/lar-winches.json
run lar_catenary --scenario scenarios/lar-catenary.json
tune tune_rigid scenarios/tune/lar-lcm-gains.json
tune tune_winches scenarios/tune/lar-winches-lcm-gains.json
tune tune_wide scenarios/tune/lar-winches-wide.json
tune tune_catenary scenarios/tune/lar-catenary-lcm-gains.json
python3 - "$tmp" <<'PY'
import json, os, sys
tmp = sys.argv[1]
def S(name): return json.load(open(os.path.join(tmp, name, "summary.json")))
def g(v, d=3):
    if v is None: return "n/a"
    return "0" if v == 0 else f"{v:.{d}g}"
out = []
w = out.append
w("")
w("## Control design (issue 23)\n")
w("### The paper robot: pd, pd_ff and computed torque\n")
w("The paper's run (`scenarios/control/paper-*.json`: `robots/paper-2x4rpr.json` on the generic model, the cubic")
w("move to (1 m, 1 m, −5°) in 10 s, the paper's gust on the macro platform, pseudo-inverse tensions) under each")
w("law of `controller` (`docs/sim.md`, \"Control laws\"): `pd` with Table 2's gains (the paper's law), `pd_ff` the same")
w("PD plus the inverse-dynamics feedforward M(q_d) a_d + h(q_d, v_d), and `ctc` with ω_n = √(K_P/m) of Table 2's")
w("stiffness per body (20 rad/s macro, 14.1 rad/s micro) and ζ = 1.\n")
w("| figure | pd | pd_ff | ctc |")
w("| --- | --- | --- | --- |")
P = {k: S("paper_" + k) for k in ("pd", "pd_ff", "ctc")}
def row(label, a, b, d=3):
    w(f"| {label} | " + " | ".join(g(P[k][a][b], d) for k in ("pd", "pd_ff", "ctc")) + " |")
row("macro position error max (mm)", "macro", "pos_err_max_mm", 4)
row("macro rotation error max (deg)", "macro", "rot_err_max_deg", 3)
row("micro position error max (mm)", "micro", "pos_err_max_mm", 4)
row("micro rotation error max (deg)", "micro", "rot_err_max_deg", 3)
row("macro tension peak (N)", "macro", "tau_peak_N", 4)
row("micro tension peak (N)", "micro", "tau_peak_N", 4)
w("| IDA steps | " + " | ".join(str(P[k]["solver"]["steps"]) for k in ("pd", "pd_ff", "ctc")) + " |")
w("")
pd, ff, ct = P["pd"], P["pd_ff"], P["ctc"]
w(f"**What the feedforward buys.** The micro platform's error is its own inertial lag behind the move (the gust acts on")
w(f"the macro platform): pd_ff removes it, {g(pd['micro']['pos_err_max_mm'], 3)} → {g(ff['micro']['pos_err_max_mm'], 3)} mm, and with it the")
w(f"rotation lag of both stages. The macro error is the gust against K_P = 10⁶ N/m with its huge damping (ζ ≈ 900):")
w(f"no feedforward of the *desired* motion touches it ({g(pd['macro']['pos_err_max_mm'], 4)} → {g(ff['macro']['pos_err_max_mm'], 4)} mm). Without")
w("a disturbance pd_ff and ctc track to the integration error (≈1e-8 m at rtol 1e-8; test `feedforward_laws_track_to_the_tolerance`).")
w(f"**Computed torque** at the same stiffness but ζ = 1 lets the gust through more: its error dynamics are")
w(f"ë + 2ζω_n ė + ω_n² e = −M⁻¹F, so the macro error is the gust filtered by a critically damped 3.2 Hz loop,")
w(f"{g(ct['macro']['pos_err_max_mm'], 4)} mm, where pd's K_D = 10⁸ N·s/m holds the platform like a dashpot. Its micro error")
w(f"({g(ct['micro']['pos_err_max_mm'], 3)} mm) is below pd's: ctc compensates the cables' inertia coupling through M. The macro–micro")
w(f"improvement ratio is {g(pd['improvement_ratio'])} (pd), {g(ff['improvement_ratio'])} (pd_ff) and {g(ct['improvement_ratio'])} (ctc): the paper's 10× is a")
w("property of its law and gains, not of the structure. Tensions are nearly the same under every law (the gust and the")
w("move need the same wrench).\n")
L, LW, LC = S("lar"), S("lar_winches"), S("lar_catenary")
T = {k: (json.load(open(os.path.join(tmp, k, "summary.json"))), S(k + "_best"))
     for k in ("tune_rigid", "tune_winches", "tune_wide", "tune_catenary")}
w("### The LAR: tuned gains against the printed ones\n")
w("`mmsim tune` (BOBYQA, 4 starts, 200 evaluations of the 15 s run) of the LCM's four gain groups (translation and")
w("rotation K_P, K_D, log scale, translation 10³–10⁶, rotation 10⁵–10⁸) minimizing the LCM's maximum position error")
w("under the paper's gust, with every commanded tension within its cable's limits (50 kN tethers, 5 kN CPM cables),")
w("no cable pushing, and the run ok (`scenarios/tune/lar-lcm-gains.json`; with winches `lar-winches-lcm-gains.json`;")
w("with the translation box widened to 10⁸ `lar-winches-wide.json`; on the elastic catenary tethers of `robots/lar-catenary.json`")
w("`lar-catenary-lcm-gains.json`). The figures of the best gains are those of `mmsim run --scenario DIR/best.json`.\n")
w("| | printed gains | tuned | printed, winches | tuned, winches | tuned, winches, wide box | printed, catenary | tuned, catenary |")
w("| --- | --- | --- | --- | --- | --- | --- | --- |")
cols = [L, T["tune_rigid"][1], LW, T["tune_winches"][1], T["tune_wide"][1], LC, T["tune_catenary"][1]]
def lrow(label, a, b, d=4):
    w(f"| {label} | " + " | ".join(g(c[a][b] if b else c[a], d) for c in cols) + " |")
lrow("LCM position error max (mm)", "macro", "pos_err_max_mm")
lrow("LCM position error rms (mm)", "macro", "pos_err_rms_mm")
lrow("LCM rotation error max (deg)", "macro", "rot_err_max_deg", 3)
lrow("CPM position error max (mm)", "micro", "pos_err_max_mm")
lrow("tether tension asked, peak (N)", "macro", "tau_cmd_peak_N")
lrow("tether tension, lowest (N)", "macro", "tau_min_N")
lrow("CPM tension asked, peak (N)", "micro", "tau_cmd_peak_N")
w("| winch power peak (W) | — | — | " + " | ".join(g(c["winch"]["power_peak_W"], 4) for c in cols[2:5]) + " | — | — |")
w("| samples with a winch limit acting | — | — | " + " | ".join(g(c["winch"]["limited_fraction"], 3) for c in cols[2:5]) + " | — | — |")
def gains(k):
    p = T[k][0]["best"]["parameters"]
    return ", ".join(g(p[x], 3) for x in ("gains.LCM.kp[0:3]", "gains.LCM.kd[0:3]", "gains.LCM.kp[3:6]", "gains.LCM.kd[3:6]"))
w("| LCM K_P, K_D (translation), K_P, K_D (rotation) | 1.25e+04, 1.25e+04, 1.6e+06, 1.6e+06 | " + gains("tune_rigid") +
  " | (printed) | " + gains("tune_winches") + " | " + gains("tune_wide") + " | (printed) | " + gains("tune_catenary") + " |")
def ev(k):
    t = T[k][0]
    return f"{t['evaluations']}, {t['best']['start']} / {t['best']['evaluation']}"
w(f"| evaluations (of 200); best at start / evaluation | — | {ev('tune_rigid')} | — | {ev('tune_winches')} | {ev('tune_wide')} | — | {ev('tune_catenary')} |")
w("")
best = T["tune_rigid"][1]["macro"]["pos_err_max_mm"]
bw = T["tune_winches"][1]["macro"]["pos_err_max_mm"]
met = best <= 0.5 * L["macro"]["pos_err_max_mm"] and T["tune_rigid"][0]["best"]["feasible"]
w(f"**Target: halve the printed gains' {g(L['macro']['pos_err_max_mm'], 4)} mm with every tension within its limits.** " + ("Met" if met else "**Not met**") + ": the tuned")
w(f"gains hold the LCM within {g(best, 3)} mm ({g(L['macro']['pos_err_max_mm'] / best, 3)}× better), and within {g(bw, 3)} mm on the 50 kW, 2 Hz winches,")
w(f"every commanded tension within its limits and no cable pushing. The tuner drives the translation gains to the box's")
w(f"edge (10⁶): under the paper's gust (1.6 kN peak on the LCM) the tensions stay far from their limits")
w(f"({g(T['tune_rigid'][1]['macro']['tau_cmd_peak_N'], 3)} N of 50 kN), so stiffness is free, and the printed K_P of 1.25e4 N/m is simply soft.")
wide = T["tune_wide"][1]
lim = wide["winch"]["limited_fraction"]
w(f"With the translation box widened to 10⁸ the tuner goes on buying millimetres with stiffness: {g(wide['macro']['pos_err_max_mm'], 3)} mm, tethers asked")
w(f"up to {g(wide['macro']['tau_cmd_peak_N'], 3)} N, winch power up to {g(wide['winch']['power_peak_W'], 3)} W of 50 kW, a winch limit acting at {g(100 * lim, 2)} % of the samples.")
if lim == 0:
    w("So under the paper's gust the 50 kW winches do not bound the gains either; their 2 Hz lag only makes some starting")
    w("points unstable (runs that time out: penalized rows). What would bound them is a wind that asks for power.")
else:
    w("The winches' limits start to act there: they, not the tension limits, bound what gains can buy.")
tc = T["tune_catenary"][1]
w(f"On the elastic catenary tethers (their sag; the controller still assumes straight cables, pseudo-inverse) the printed")
w(f"gains give {g(LC['macro']['pos_err_max_mm'], 4)} mm and the tuned {g(tc['macro']['pos_err_max_mm'], 3)} mm, tethers asked up to {g(tc['macro']['tau_cmd_peak_N'], 3)} N, sag up to")
w(f"{g(tc['cables']['sag_max_m'], 3)} m, the LCM turned up to {g(tc['macro']['rot_err_max_deg'], 2)}° (the objective is the position alone, and the tuner")
w(f"takes the rotation gains to the box's floor): " + ("the target is met there too." if tc['macro']['pos_err_max_mm'] <= 0.5 * L['macro']['pos_err_max_mm'] and T['tune_catenary'][0]['best']['feasible'] else "the target is **not met** there."))
w(f"**Against the designers' \"few cm\"** (SPIE 4015, in a 10 m/s wind): our {g(best, 2)} mm is well inside a few cm, but it is")
w("not the same test. The paper's gust is about 1.6 kN, far below the drag of a 10 m/s wind on the LAR's aerostat and")
w("tethers (the design wind below); the tethers here are rigid straight cables or catenaries without wind drag;")
w("the feed is the CPM, whose error stays at its own lag (6.5 mm, untouched by the LCM's gains, since the CPM")
w("tracks an absolute target); and the 2 Hz winch bandwidth is assumed. Nahon et al.'s 85 cm worst case with 50 kW winches")
w("comes from that harder wind. So the comparison says the printed gains are far from tuned, not that mmsim's LAR")
w("beats the designers'. (The winch tunes cut runs slower than 1 s of wall time as diverging, `run_timeout_s`: which")
w("starting points time out depends on the machine's speed, so their evaluation counts may differ from run to run.)\n")
print("\n".join(out))
PY
# ---- the design wind ---------------------------------------------------------------------------
# the printed gains on rigid, winch and catenary tethers with each resolver, the two tunes (the strict
# spec: the LP feasible at every sample; the nearest: without that demand), the tethers' margin and
# the least error any controller can reach with it (test_tension_lp prints both, beside the mmsim
# binary's build) and the mean wind speed sweep
lp="--resolver feasible"
mkdir -p "$tmp/wind"
tune wind/tune scenarios/tune/lar-wind-lcm-gains.json $lp
tune wind/near scenarios/tune/lar-wind-lcm-nearest.json $lp
python3 - "$tmp/wind" scenarios/lar-wind.json "$tmp/wind/near/best.json" <<'PY'
import json, sys
# the same scenarios on the catenary tethers, with the sag-compensating tension distribution
for name, f in (("printed", sys.argv[2]), ("tuned", sys.argv[3])):
    s = json.load(open(f))
    s["robot"], s["controller"] = "robots/lar-catenary.json", {"law": "pd", "cable_model": "robot"}
    json.dump(s, open(f"{sys.argv[1]}/{name}-catenary.json", "w"))
PY
run wind/printed_pinv --scenario scenarios/lar-wind.json
run wind/printed_rigid --scenario scenarios/lar-wind.json $lp
run wind/printed_winches_pinv --scenario scenarios/lar-wind.json --robot robots/lar-winches.json
run wind/printed_winches --scenario scenarios/lar-wind.json --robot robots/lar-winches.json $lp
run wind/tuned_winches --scenario "$tmp/wind/near/best.json" --robot robots/lar-winches.json $lp
run wind/printed_catenary_pinv --scenario scenarios/lar-wind.json --robot robots/lar-catenary.json &   # minutes each
run wind/printed_catenary --scenario "$tmp/wind/printed-catenary.json" $lp &
run wind/tuned_catenary --scenario "$tmp/wind/tuned-catenary.json" $lp
wait
margin=$(dirname "$mmsim")/tests/test_tension_lp
say "$margin (the tethers' margin at home)"
"$margin" 2>&1 | grep -E '^lar_(margin|wind_bound):' >"$tmp/wind/margin.txt" && [ "$(wc -l <"$tmp/wind/margin.txt")" = 2 ] || {
  echo "report: $margin printed no lar_margin and lar_wind_bound lines" >&2; exit 1; }
say "mmsim sweep scenarios/sweeps/lar-wind-speeds.json"
"$mmsim" sweep scenarios/sweeps/lar-wind-speeds.json --out "$tmp/wind/speeds" >"$tmp/wind/speeds.log" 2>&1 || {
  echo "report: mmsim sweep scenarios/sweeps/lar-wind-speeds.json failed:" >&2; tail -20 "$tmp/wind/speeds.log" >&2; exit 1; }
python3 scripts/report_control_wind.py "$tmp/wind" scenarios/lar-wind.json
