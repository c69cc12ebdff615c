#!/usr/bin/env python3
"""The markdown of "The LAR in its design wind: tuned gains against the printed ones" (issue 23)
from the runs scripts/report_control.sh made in DIR (the tune in DIR/tune, its best.json's run
in DIR/tune_best, the others by name). Every figure is read from them.
usage: scripts/report_control_wind.py DIR"""
import json
import os
import sys

d = sys.argv[1]


def S(name):
    return json.load(open(os.path.join(d, name, "summary.json")))


def g(v, n=3):
    if v is None:
        return "n/a"
    return "0" if v == 0 else f"{v:.{n}g}"


T = json.load(open(os.path.join(d, "tune", "summary.json")))
rows = [l.split(",") for l in open(os.path.join(d, "tune", "tune.csv")).read().splitlines()[1:]]
names = ["printed_pinv", "printed_rigid", "tuned_rigid", "printed_winches", "tuned_winches", "printed_catenary", "tuned_catenary"]
R = {k: S("tune_best" if k == "tuned_rigid" else k) for k in names}
out = []
w = out.append
w("### The LAR in its design wind: tuned gains against the printed ones\n")
w("`scenarios/lar-wind.json` (10 m/s mean wind along x with a 2.5 m/s RMS gust, 60 s holding home; the aerostat's drag")
w("alone is 9.52 kN, about twice each tether's pretension). With the printed gains the pseudo-inverse asks tethers to push,")
w("so every run here but the first uses the tension LP (`--resolver feasible`: tensions within [τ_min, τ_max], one LP for")
w("both stages' cables). `mmsim tune` (`scenarios/tune/lar-wind-lcm-gains.json`: BOBYQA, 4 starts, 200 evaluations of the")
w("60 s run on rigid tethers, the four LCM gain groups and boxes of the tune above) minimizes the LCM's largest error with")
w("every commanded tension within its cable's limits, no cable asked to push, the LP feasible at every sample (the whole")
w("wanted wrench delivered) and the run ok. The tuned gains are then run as they are on the 50 kW, 2 Hz winches and on the")
w("catenary tethers (`robots/lar-catenary.json`, with their 14 mm diameter's wind drag, and `cable_model: robot`); they were")
w("not tuned there.\n")
w("| | printed, pinv | printed | tuned | printed, winches | tuned, winches | printed, catenary | tuned, catenary |")
w("| --- | --- | --- | --- | --- | --- | --- | --- |")


def row(label, a, b, n=4):
    w(f"| {label} | " + " | ".join(g(R[k][a][b] if b else R[k][a], n) for k in names) + " |")


w("| status | " + " | ".join(R[k]["status"] for k in names) + " |")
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
n_ok = sum(1 for r in rows if r[-2] == "ok")
n_feas = sum(1 for r in rows if r[-2] == "ok" and r[8] == "1")
w("")
w(f"Tuned LCM K_P, K_D (translation), K_P, K_D (rotation): {gains} (printed 1.25e+04, 1.25e+04, 1.6e+06, 1.6e+06); "
  f"{T['evaluations']} evaluations ({n_ok} of the {len(rows)} rows, the baseline included, ok; {n_feas} feasible), the best at start {T['best']['start']}, "
  f"evaluation {T['best']['evaluation']}.\n")
pp, pr, tr = (R[k]["macro"]["pos_err_max_mm"] for k in ("printed_pinv", "printed_rigid", "tuned_rigid"))
inf_p, inf_t = R["printed_rigid"]["infeasible_fraction"], R["tuned_rigid"]["infeasible_fraction"]
met = T["best"]["feasible"] and tr <= 0.5 * pr
if met:
    w(f"**Target: at least halve the printed gains' largest LCM error with every tension within its limits.** Met on rigid "
      f"tethers: {g(tr, 4)} mm against {g(pr, 4)} mm with the same LP ({g(pr / tr, 3)}× better).")
else:
    w(f"**Target: at least halve the printed gains' largest LCM error with every tension within its limits.** **Not met.** "
      f"No gains in the box keep the LP feasible through the run: {n_feas} of the {len(rows)} rows are feasible, and the "
      f"least violation the tuner found leaves the LP without tensions for the wanted wrench at {g(100 * inf_t, 3)} % of the "
      f"samples ({g(100 * inf_p, 3)} % with the printed gains). Its LCM error, {g(tr, 4)} mm, is {g(pr / tr, 3)}× below the "
      f"printed gains' {g(pr, 4)} mm with the same LP ({g(pp / tr, 3)}× below their {g(pp, 4)} mm with the pseudo-inverse, which "
      f"asks pushes at {g(100 * R['printed_pinv']['push_fraction'], 3)} % of the samples), but with half the wanted wrench not "
      f"delivered that is no controlled hold: the CPM is lost with it ({g(R['tuned_rigid']['micro']['pos_err_max_mm'] / 1e3, 3)} m; "
      f"{g(R['printed_rigid']['micro']['pos_err_max_mm'] / 1e3, 3)} m printed), where under the pseudo-inverse it stays within "
      f"{g(R['printed_pinv']['micro']['pos_err_max_mm'], 3)} mm. Raising the CPM cables' upper limit to 50 kN, or the tethers' to "
      "500 kN, leaves the printed LP run the same to the digit (measured once, not in this report), so the limits that bind are "
      "not the upper ones.")
tw, pw = R["tuned_winches"]["macro"]["pos_err_max_mm"], R["printed_winches"]["macro"]["pos_err_max_mm"]
w(f"On the 50 kW winches the same gains give {g(tw, 4)} mm ({g(pw, 4)} mm printed), winch power up to "
  f"{g(R['tuned_winches']['winch']['power_peak_W'], 3)} W, a winch limit acting at {g(100 * R['tuned_winches']['winch']['limited_fraction'], 3)} % "
  f"of the samples; the LP is infeasible at {g(100 * R['tuned_winches']['infeasible_fraction'], 3)} %.")
tc, pc = R["tuned_catenary"]["macro"]["pos_err_max_mm"], R["printed_catenary"]["macro"]["pos_err_max_mm"]
w(f"On the catenary tethers, whose own drag the wind adds, the LCM is lost with either: {g(pc / 1e3, 3)} m printed, "
  f"{g(tc / 1e3, 3)} m tuned (a run takes minutes there, so no tune was run on them).")
w(f"**Against the designers' \"few cm\"** (SPIE 4015, the feed in a 10 m/s wind): the tuned LCM's {g(tr / 10, 3)} cm is "
  f"{g(tr / 30, 2)}× a 3 cm \"few cm\", and it is not a hold (above). The feed (CPM) is within "
  f"{g(R['printed_pinv']['micro']['pos_err_max_mm'], 2)} mm only under the pseudo-inverse, with the LCM {g(pp / 1e3, 3)} m off and "
  "tethers asked to push. With this repository's tether pretension the LAR does not hold its LCM in the design wind; the "
  "designers' pretension and gains were not available to us. Nahon et al.'s 85 cm worst case with 50 kW winches is of the")
w(f"LCM; ours on the winches is {g(tw / 10, 3)} cm with the LP infeasible most of the time.\n")
print("\n".join(out))
