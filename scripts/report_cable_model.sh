#!/usr/bin/env bash
# The "Sag compensated: cable_model robot" part of docs/findings.md's "Control design" (issue
# 23), from real runs of `mmsim run`: the LAR on catenary tethers (scenarios/lar-catenary.json,
# the controller assuming rigid cables) beside scenarios/control/lar-catenary-robot.json (the
# tension distribution on the catenaries), with both resolvers under the paper's gust, and the
# same pair without a disturbance. Prints markdown on stdout; scripts/report.sh appends it.
# usage: scripts/report_cable_model.sh PATH/TO/mmsim TMPDIR
set -euo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim TMPDIR}
tmp=${2:?usage: $0 PATH/TO/mmsim TMPDIR}/cable_model
cd "$(dirname "$0")/.."
rm -rf "$tmp"
mkdir -p "$tmp"
echo "report: cable_model rigid vs robot on the LAR's catenary tethers" >&2
python3 - "$PWD" "$tmp" <<'PY'
import json, sys
root, tmp = sys.argv[1], sys.argv[2]
for name, f in (("rigid", "scenarios/lar-catenary.json"), ("robot", "scenarios/control/lar-catenary-robot.json")):
    s = json.load(open(f"{root}/{f}"))
    s["robot"] = f"{root}/robots/lar-catenary.json"
    s["disturbances"] = []
    json.dump(s, open(f"{tmp}/calm-{name}.json", "w"))
PY
for m in rigid robot; do
  f=scenarios/lar-catenary.json; [ $m = robot ] && f=scenarios/control/lar-catenary-robot.json
  for r in pinv feasible; do
    "$mmsim" run --scenario "$f" --resolver $r --out "$tmp/$m-$r" >"$tmp/$m-$r.log" 2>&1 || true
  done
  "$mmsim" run --scenario "$tmp/calm-$m.json" --out "$tmp/calm-$m" >"$tmp/calm-$m.log" 2>&1 || true
done
python3 - "$tmp" <<'PY'
import json, os, sys
tmp = sys.argv[1]
def load(d):
    p = os.path.join(tmp, d, "summary.json")
    if os.path.exists(p): return json.load(open(p))
    log = open(os.path.join(tmp, d + ".log")).read().strip().splitlines()
    return {"status": "failed", "message": log[-1] if log else "?"}
def g(v, d=4): return "n/a" if v is None else f"{v:.{d}g}"
out = []
w = out.append
w("")
w("### Sag compensated: `cable_model` robot on the LAR's catenary tethers\n")
w("`mmsim run --scenario scenarios/lar-catenary.json` (the tethers as elastic catenaries, the controller's tension distribution "
  "assuming straight rods: `cable_model` rigid, the default) beside `scenarios/control/lar-catenary-robot.json` (the same with "
  "`\"controller\": {\"law\": \"pd\", \"cable_model\": \"robot\"}`: the winch tensions whose catenary end forces deliver the PD's "
  "wrench, a Newton from the straight-cable solution), 15 s under the paper's gust, with each resolver (`--resolver`):\n")
w("| resolver | cable_model | status | LCM error max (mm) | LCM error rms (mm) | start offset (mm) | CPM error max (mm) | tether tension peak / least (N) | sag max (m) |")
w("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
R = {}
for r in ("pinv", "feasible"):
    for m in ("rigid", "robot"):
        s = R[(m, r)] = load(f"{m}-{r}")
        if s["status"] != "ok":
            w(f"| {r} | {m} | {s['status']}: {s.get('message', '')[:120]} | | | | | | |")
            continue
        M, u = s["macro"], s["micro"]
        w(f"| {r} | {m} | ok | {g(M['pos_err_max_mm'])} | {g(M['pos_err_rms_mm'])} | {g(s['start']['offset_mm'][0], 3)} | "
          f"{g(u['pos_err_max_mm'], 3)} | {g(M['tau_peak_N'])} / {g(M['tau_min_N'])} | {g(s['cables']['sag_max_m'], 3)} |")
w("")
cr, cb = load("calm-rigid"), load("calm-robot")
if cr["status"] == "ok" and cb["status"] == "ok":
    w(f"Without the gust (the same runs, `disturbances` removed) the sag alone shows: the rigid-cable controller on the catenaries "
      f"settles {g(cr['start']['offset_mm'][0], 3)} mm from the desired pose at t = 0 and ends {g(cr['macro']['pos_err_final_mm'], 3)} mm "
      f"off, while `cable_model: robot` starts {g(cb['start']['offset_mm'][0], 3)} mm off and ends {g(cb['macro']['pos_err_final_mm'], 3)} mm "
      f"off: the static error of the sag is compensated, not fought by the PD. The maximum errors "
      f"({g(cr['macro']['pos_err_max_mm'])} and {g(cb['macro']['pos_err_max_mm'])} mm) are the PD's lag on the 10 m move (pd has no "
      "acceleration feedforward), the same with either cable model.\n")
rp, bp = R[("rigid", "pinv")], R[("robot", "pinv")]
if rp["status"] == "ok" and bp["status"] == "ok":
    w(f"Under the gust the sag compensation does not lower the LCM's maximum error ({g(rp['macro']['pos_err_max_mm'])} mm rigid, "
      f"{g(bp['macro']['pos_err_max_mm'])} mm robot with the pseudo-inverse): the error is the gust's (its mean over K_P is some "
      "70 mm), and the difference is of the size of the sag's static error above. ")
if bp["status"] == "ok" and R[("robot", "feasible")]["status"] == "ok":
    same = bp["macro"]["pos_err_max_mm"] == R[("robot", "feasible")]["macro"]["pos_err_max_mm"]
    w("Under `cable_model: robot` the two resolvers' LCM errors are " + ("the same to the last digit" if same else "different")
      + " while their tensions differ: both deliver the PD's wrench exactly through the catenaries, and the bodies feel only "
      "the wrench (so do the rigid LAR's two resolvers). ")
rf, bf = R[("rigid", "feasible")], R[("robot", "feasible")]
if rf["status"] != "ok" and bf["status"] == "ok":
    w("With the tension LP the difference is qualitative: assuming rigid cables the LP puts tethers on their 100 N lower bound, "
      "where a 900 m catenary is slack, and the run finds no equilibrium to start from; with `cable_model: robot` the LP keeps "
      f"each tether at 1.25 T_min or more and the run holds the LCM within {g(bf['macro']['pos_err_max_mm'])} mm "
      f"(least tether tension {g(bf['macro']['tau_min_N'])} N).")
w("")
print("\n".join(out))
PY
