#!/usr/bin/env python3
"""The markdown of "The LAR in its design wind" (issues 22 and 23) from the runs
scripts/report_control.sh made in DIR: the tethers' margin (DIR/margin.txt, test_tension_lp's
lar_margin line), the printed gains on rigid, winch and catenary tethers with each resolver, the
two tunes (DIR/tune: the LP feasible at every sample demanded; DIR/near: not demanded) and their
best.json's runs, and the mean wind speed sweep (DIR/speeds). Every figure is read from them or
computed here from the scenario's gust.
usage: scripts/report_control_wind.py DIR SCENARIO"""
import csv
import json
import math
import os
import re
import sys

d, scen = sys.argv[1], json.load(open(sys.argv[2]))


def S(name):
    return json.load(open(os.path.join(d, name, "summary.json")))


def g(v, n=3):
    if v is None:
        return "n/a"
    return "0" if v == 0 else f"{v:.{n}g}"


def tune_rows(name):
    return list(csv.DictReader(open(os.path.join(d, name, "tune.csv"))))


# the margin at home and the drag of the gust on the aerostat at rest
m = re.search(r"x force at home ([0-9.]+) N \(\+x\) ([0-9.]+) N \(-x\).*?; ([0-9.]+) N with the upper limits x10; "
              r"mean drag ([0-9.]+) N; net lift of the LCM with the CPM ([0-9.]+) N", open(os.path.join(d, "margin.txt")).read())
cap, cap10, drag, lift = float(m.group(1)), float(m.group(3)), float(m.group(4)), float(m.group(5))
mb = re.search(r"LCM error at least ([0-9.]+) mm for any controller with \|F_x\| <= [0-9.]+ N \(([0-9.]+) mm with 5 % more\)",
               open(os.path.join(d, "margin.txt")).read())
bound, bound5 = float(mb.group(1)), float(mb.group(2))
wind = next(x for x in scen["disturbances"] if x["kind"] == "wind")
gx, U0 = wind["gust"]["x"], wind["velocity"][0]
k = drag / (U0 * U0)                       # 1/2 rho cd A
N = 60000
F = []
for i in range(N):
    t = scen["duration"] * i / N
    U = U0 + sum(a * math.sin(2 * math.pi * f * t + p) for f, a, p in zip(gx["f_hz"], gx["amp"], gx["phase"]))
    F.append(k * U * abs(U))
over = sum(1 for f in F if f > cap) / N
U_cap = math.sqrt(cap / k)

names = ["printed_pinv", "printed_rigid", "tuned_rigid", "printed_winches_pinv", "printed_winches", "tuned_winches",
         "printed_catenary_pinv", "printed_catenary", "tuned_catenary"]
R = {n: S("near_best" if n == "tuned_rigid" else n) for n in names}
strict, near = (json.load(open(os.path.join(d, x, "summary.json"))) for x in ("tune", "near"))
strict_rows, near_rows = tune_rows("tune"), tune_rows("near")
out = []
w = out.append
w("### The LAR in its design wind\n")
w("`scenarios/lar-wind.json` (issue 22): 10 m/s mean wind along x with a 2.5 m/s RMS gust along x (20 sines, "
  "0.01–2 Hz), the aerostat's drag ½ ρ cd A |u| u at the LCM (A = 311 m², cd = 0.5, ρ = 1.225; the mean drag "
  f"½ · 1.225 · 0.5 · 311 · 10² = {g(drag / 1e3, 3)} kN), the LCM and the CPM holding home for 60 s with the gains of "
  "`scenarios/lar-spatial.json`. `mmsim run --scenario scenarios/lar-wind.json --robot FILE [--resolver feasible]` on "
  "the rigid tethers (`lar-spatial`), the 50 kW, 2 Hz winches (`lar-winches`) and the elastic catenaries with their own "
  "14 mm diameter's wind drag (`lar-catenary`, with `cable_model: robot` under the LP).\n")
w("**Why the LCM is lost: the tethers' margin.** At the home pose the tension LP (bounds [100 N, 50 kN] on the "
  f"tethers, [10 N, 5 kN] on the CPM cables) balances a steady force along x on the LCM of at most {g(cap, 4)} N "
  f"(`build/tests/test_tension_lp`, `lar_margin`: bisection on the LP's feasibility with the static load). That is "
  f"{g(cap / drag, 3)}× the mean drag, and it does not grow with the upper limits ({g(cap10, 4)} N with every limit ten "
  f"times higher): what bounds it is the net lift of the aerostat with the CPM hung below ({g(lift, 4)} N), which the "
  "tethers' downward pulls must balance, so a tether can add horizontal pull only as far as the lift allows its vertical "
  f"share. The drag reaches it at a wind of {g(U_cap, 4)} m/s; the gust's drag on the aerostat at rest exceeds it "
  f"{g(100 * over, 3)} % of the 60 s and peaks at {g(max(F), 3)} N. In those spells no tensions within the limits "
  "hold the LCM, whatever the gains: the LP delivers the nearest wrench it can and the LCM is blown downwind until "
  "the gust falls. How far at the least: the LCM alone along x (m ẍ = F(t) − c ẋ − u, the drag of the gust on the body "
  "at rest, its aerodynamic damping c = ρ cd A U linearized about the mean wind), from rest at home, with a controller "
  "that knows the whole gust in advance and pulls with any |u| up to the margin, an LP over u in 0.02 s steps "
  f"(`test_tension_lp`, `lar_wind_bound`) leaves it at least {g(bound, 4)} mm off ({g(bound5, 3)} mm with 5 % more "
  "margin, what about 3 m of displacement downwind gives).\n")
w("| | rigid, pinv | rigid, LP | rigid, LP, tuned | winches, pinv | winches, LP | winches, LP, tuned | catenary, pinv | "
  "catenary, LP | catenary, LP, tuned |")
w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")


def row(label, a, b, n=4):
    w(f"| {label} | " + " | ".join(g(R[x][a][b] if b else R[x][a], n) for x in names) + " |")


w("| status | " + " | ".join(R[x]["status"] for x in names) + " |")
row("LCM position error max (mm)", "macro", "pos_err_max_mm")
row("LCM position error rms (mm)", "macro", "pos_err_rms_mm")
row("CPM position error max (mm)", "micro", "pos_err_max_mm")
row("tether tension asked, peak (N)", "macro", "tau_cmd_peak_N")
row("tether tension, lowest (N)", "macro", "tau_min_N")
row("CPM tension asked, peak (N)", "micro", "tau_cmd_peak_N")
row("samples asking a push", "push_fraction", None, 3)
row("samples with no tensions for the whole wrench", "infeasible_fraction", None, 3)
w("| winch power peak (W) | — | — | — | " + " | ".join(g(R[x]["winch"]["power_peak_W"], 4) for x in names[3:6]) +
  " | — | — | — |")
w("")
pp, pr, tr = (R[x]["macro"]["pos_err_max_mm"] for x in ("printed_pinv", "printed_rigid", "tuned_rigid"))
n_feas = sum(1 for r in strict_rows if r["feasible"] == "1")
inf_best = min(float(r["infeasible_fraction <= 0"]) for r in strict_rows if r["status"] == "ok")
p = near["best"]["parameters"]
gains = ", ".join(g(p[x], 3) for x in ("gains.LCM.kp[0:3]", "gains.LCM.kd[0:3]", "gains.LCM.kp[3:6]", "gains.LCM.kd[3:6]"))
w("**The tunes.** `mmsim tune scenarios/tune/lar-wind-lcm-gains.json` (BOBYQA, 4 starts, 200 evaluations of the 60 s "
  "run on rigid tethers with the LP, the LCM's four gain groups in the boxes of the tune above) asks for the LCM's least "
  "largest error with every commanded tension within its limits, no push, the run ok and the LP finding tensions for the "
  f"whole wanted wrench at every sample: {n_feas} of its {len(strict_rows)} rows are feasible, the least share of "
  f"samples without such tensions any gains reached is {g(100 * inf_best, 3)} % — the margin above. "
  "`scenarios/tune/lar-wind-lcm-nearest.json` drops that last demand (the LP then delivers the nearest wrench, stage by "
  "stage, `docs/sim.md`): its best gains (LCM K_P, K_D translation, K_P, K_D rotation: "
  f"{gains}; printed 1.25e+04, 1.25e+04, 1.6e+06, 1.6e+06; start {near['best']['start']}, evaluation "
  f"{near['best']['evaluation']} of {near['evaluations']}) hold the LCM within {g(tr, 4)} mm against the printed "
  f"gains' {g(pr, 4)} mm with the same LP ({g(pr / tr, 3)}× better). They were then run as they are on the winches "
  "and the catenaries; they were not tuned there.\n")
target = 0.5 * 173.4
w(f"**Target: at least halve the printed gains' 173.4 mm (the paper's gust) with every tension within its limits, in "
  f"the design wind too, i.e. {g(target, 3)} mm.** " + ("Met." if tr <= target else "**Not met, and not reachable with "
  f"this robot:** every tension is within its limits under the LP, but the best gains found leave the LCM "
  f"{g(tr, 4)} mm off, {g(tr / target, 3)}× the target, because for {g(100 * over, 3)} % of the time the drag exceeds "
  "what the tethers can balance at all (the margin above), and no controller within the margin gets the LCM below "
  f"{g(bound5, 3)}–{g(bound, 4)} mm ({g(bound5 / target, 2)}–{g(bound / target, 2)}× the target; the tuned gains are "
  f"{g(tr / bound, 2)}× the bound). Halving it would take more net lift (or a lighter CPM), flatter tethers, or less "
  "drag, not other gains."))
w(f"Under the pseudo-inverse the printed gains ask tethers to push at {g(100 * R['printed_pinv']['push_fraction'], 3)} % "
  f"of the samples (held at 0 N) and the LCM is {g(pp, 4)} mm off; the LP's {g(pr, 4)} mm is about the same: neither "
  "can pull harder than the lift allows. The LP no longer loses the CPM: its wrench is solved first, by its own cables "
  f"(CPM within {g(R['printed_rigid']['micro']['pos_err_max_mm'], 3)} mm; the one LP of before moved part of the LCM's "
  "infeasible wrench onto the CPM and lost it by 9 m, docs/sim.md). "
  f"On the winches the LCM is {g(R['printed_winches']['macro']['pos_err_max_mm'], 4)} mm off with the LP, "
  f"{g(R['tuned_winches']['macro']['pos_err_max_mm'], 4)} mm tuned (winch power up to "
  f"{g(R['tuned_winches']['winch']['power_peak_W'], 3)} W of 50 kW). On the catenaries the tethers' own drag adds to "
  "the aerostat's and the LCM is lost with every resolver: "
  f"{g(R['printed_catenary_pinv']['macro']['pos_err_max_mm'] / 1e3, 3)} m (pinv), "
  f"{g(R['printed_catenary']['macro']['pos_err_max_mm'] / 1e3, 3)} m (LP), "
  f"{g(R['tuned_catenary']['macro']['pos_err_max_mm'] / 1e3, 3)} m (LP, tuned); the CPM, whose cables are 15 m "
  "long, goes with it.\n")
sw = list(csv.DictReader(open(os.path.join(d, "speeds", "sweep.csv"))))
speeds = sorted({float(r["disturbances[0].velocity[0]"]) for r in sw})
cds = sorted({float(r["robot.bodies[0].drag.cd"]) for r in sw})
w("**Mean wind speed** (`mmsim sweep scenarios/sweeps/lar-wind-speeds.json`: the gust kept, rigid tethers, the printed "
  "gains, pinv), the LCM's largest error (mm):\n")
w("| cd | " + " | ".join(f"{g(u, 3)} m/s" for u in speeds) + " |")
w("| --- | " + " | ".join("---" for _ in speeds) + " |")
for cd in cds:
    cells = []
    for u in speeds:
        r = next(x for x in sw if float(x["disturbances[0].velocity[0]"]) == u and float(x["robot.bodies[0].drag.cd"]) == cd)
        v = r["macro.pos_err_max_mm"]
        cells.append((g(float(v), 4) if v else "—") + ("" if r["status"] == "ok" else f" ({r['status']})"))
    w(f"| {g(cd, 2)} | " + " | ".join(cells) + " |")
w("")
cpm = R["printed_pinv"]["micro"]["pos_err_max_mm"]
w(f"**Against the designers' \"few cm\"** (SPIE 4015, the feed in a 10 m/s wind): the best LCM error here, "
  f"{g(tr / 10, 3)} cm, is {g(tr / 30, 2)}× a 3 cm \"few cm\". The feed (CPM) itself stays within {g(cpm, 2)} mm under "
  f"the pseudo-inverse and {g(R['printed_rigid']['micro']['pos_err_max_mm'], 2)} mm under the LP on rigid tethers (ideal "
  "CPM actuators, rigid CPM cables, the LCM's motion followed): inside a few cm, but not like for like. The LCM is not "
  "held because the repository's LAR has too little net lift for this wind (the margin); the designers' aerostat lift, "
  "tether layout and gains were not available to us. Nahon et al.'s 85 cm worst case with 50 kW winches is of the LCM; "
  f"ours on the winches is {g(R['tuned_winches']['macro']['pos_err_max_mm'] / 10, 3)} cm.\n")
print("\n".join(out))
