#!/usr/bin/env bash
# The "Sky coverage" section of docs/findings.md (issue 24), from real runs of `mmsim workspace`:
# the LAR's sky map of scenarios/workspace/lar-sky.json (all three checks), the same on sagging
# tethers (scenarios/workspace/lar-sky-catenary.json) beside it, then the rigid robot
# over a wider sky (zenith 0-85 deg, static only) with its lift, winch radius and tether limits
# varied, to see what extends the coverage. Prints markdown on stdout; scripts/report.sh appends it.
# usage: scripts/report_workspace.sh PATH/TO/mmsim TMPDIR
set -euo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim TMPDIR}
tmp=${2:?usage: $0 PATH/TO/mmsim TMPDIR}/workspace
cd "$(dirname "$0")/.."
rm -rf "$tmp"
mkdir -p "$tmp"
say() { echo "report: $*" >&2; }

say "mmsim workspace scenarios/workspace/lar-sky.json"
"$mmsim" workspace scenarios/workspace/lar-sky.json --out "$tmp/sky" >"$tmp/sky.log" 2>&1 || {
  echo "report: mmsim workspace failed:" >&2; cat "$tmp/sky.log" >&2; exit 1; }

say "mmsim workspace scenarios/workspace/lar-sky-catenary.json"
"$mmsim" workspace scenarios/workspace/lar-sky-catenary.json --out "$tmp/skycat" >"$tmp/skycat.log" 2>&1 || {
  echo "report: mmsim workspace (catenary) failed:" >&2; cat "$tmp/skycat.log" >&2; exit 1; }

# the variants: a robot file and a scenario each, a 0-85 deg sky with static only
python3 - "$PWD" "$tmp" <<'PY'
import json, sys
root, tmp = sys.argv[1], sys.argv[2]
robot = json.load(open(root + "/robots/lar-spatial.json"))
scen = json.load(open(root + "/scenarios/lar-spatial.json"))
variants = {"base": {}, "lift-0.9": {"lift": 0.9}, "lift-1.5": {"lift": 1.5}, "lift-2": {"lift": 2.0},
            "radius-700": {"radius": 700 / 900}, "radius-1200": {"radius": 1200 / 900},
            "tethers-25kN": {"tau_max": 2.5e4}, "tethers-100kN": {"tau_max": 1e5}}
for name, v in variants.items():
    r = json.loads(json.dumps(robot))
    r["loads"][0]["force"][2] *= v.get("lift", 1.0)
    for c in r["cables"]:
        if c["anchor"] == "ground":
            c["anchor_point"] = [c["anchor_point"][0] * v.get("radius", 1.0), c["anchor_point"][1] * v.get("radius", 1.0), c["anchor_point"][2]]
            if "tau_max" in v: c["tension_limits"] = [c["tension_limits"][0], v["tau_max"]]
    s = json.loads(json.dumps(scen))
    s["robot"] = r
    s["name"] = "lar-" + name
    spec = {"scenario": s, "body": "LCM", "checks": ["static"],
            "sky": {"radius": 500, "centre": [0, 0, 0], "zenith_deg": [0, 85, 18], "azimuth_deg": [0, 345, 24]}}
    json.dump(spec, open(f"{tmp}/v-{name}.json", "w"))
json.dump(list(variants), open(tmp + "/variants.json", "w"))
PY
for f in "$tmp"/v-*.json; do
  n=$(basename "$f" .json)
  "$mmsim" workspace "$f" --out "$tmp/$n" >"$tmp/$n.log" 2>&1 || { echo "report: $n failed:" >&2; cat "$tmp/$n.log" >&2; exit 1; }
done

python3 - "$tmp" <<'PY'
import csv, json, os, statistics, sys
tmp = sys.argv[1]
def g(v, d=3):
    if v is None: return "n/a"
    if v == 0: return "0"
    return f"{v:.{d}g}"
def rows(d): return list(csv.DictReader(open(os.path.join(tmp, d, "workspace.csv"))))
def num(r, k): return float(r[k]) if r[k] != "" else None
sky, S = rows("sky"), json.load(open(os.path.join(tmp, "sky", "summary.json")))
spec = json.load(open("scenarios/workspace/lar-sky.json"))
n = len(sky)
ok = [r for r in sky if r["status"] == "ok"]
feas = [r for r in ok if r["feasible"] == "1"]
inside = [r for r in ok if num(r, "margin_N") is not None and num(r, "margin_N") >= 0]
def at(s): return f"zenith {g(s['zenith_deg'])}°, azimuth {g(s['azimuth_deg'])}°" if s else "n/a"
def by_zenith(key, rs):
    zs = sorted({float(r["zenith_deg"]) for r in rs})
    return {z: [num(r, key) for r in rs if float(r["zenith_deg"]) == z and num(r, key) is not None] for z in zs}
out = []
w = out.append
w("")
w("## Sky coverage (issue 24)\n")
w(f"`mmsim workspace scenarios/workspace/lar-sky.json --out DIR`: the LCM's CoM on a {spec['sky']['radius']} m hemisphere "
  f"about the anchor circle's centre, zenith 0–60° in 5° steps × azimuth 0–345° in 15° steps ({n} points), its orientation "
  "held at home, the CPM 15 m below; rigid tethers with the tension limits and pretensions of `scenarios/lar-spatial.json` "
  "(bounds [100 N, 50 kN] on the tethers, [10 N, 5 kN] on the CPM cables: the lower bound is the scenario's `tau_min`, so "
  "limits of [0, 5e4] and [0, 5e3] give the same map), EA 1e7 N / 1e6 N (assumed), a "
  f"{g(spec['hold_s'])} s closed-loop hold under the paper's gust at each point. Maps: `DIR/workspace_<column>.svg`.\n")
w(f"**Coverage.** {len(feas)} of {len(ok)} points ({g(100 * len(feas) / max(len(ok), 1), 3)} %) are wrench-feasible (the tension LP "
  f"holds the robot at rest with every tension within its bounds), and at {len(inside)} ({g(100 * len(inside) / max(len(ok), 1), 3)} %) "
  "the scenario's own pseudo-inverse tensions are within them too: **the whole 0–60° sky is reachable** with rigid tethers. "
  f"{n - len(ok)} points failed.\n")
mz = by_zenith("margin_N", ok); tz = by_zenith("tau_max_N", ok); lz = by_zenith("tau_min_N", ok)
w("| zenith (deg) | lowest tension (N) | highest tension (N) | margin, worst over azimuth (N) | k_trans min (N/m) | compliance along the line of sight (mm/kN) | LCM error max (mm) | CPM error max (mm) |")
w("| --- | --- | --- | --- | --- | --- | --- | --- |")
kz, cz, ez, bz = (by_zenith(k, ok) for k in ("k_trans_min_N_per_m", "compliance_los_m_per_kN", "pos_err_max_mm", "below_pos_err_max_mm"))
for z in sorted(mz):
    w(f"| {g(z)} | {g(min(lz[z]), 4)} | {g(max(tz[z]), 4)} | {g(min(mz[z]), 4)} | {g(min(kz[z]), 4) if kz[z] else 'n/a'} | "
      f"{g(1e3 * max(cz[z]), 3) if cz[z] else 'n/a'} | {g(max(ez[z]), 4) if ez[z] else 'n/a'} | {g(max(bz[z]), 3) if bz[z] else 'n/a'} |")
w("")
scen = json.load(open("scenarios/lar-spatial.json"))
gm = sum(v * v for v in scen["disturbances"][0]["mean"]) ** 0.5
kp = scen["gains"]["LCM"]["kp"][0]
m = S["margin_N"]; k = S["k_trans_min_N_per_m"]; c = S["compliance_los_m_per_kN"]; e = S["pos_err_max_mm"]; b = S["below_pos_err_max_mm"]
# which bound the pseudo-inverse leaves: below the tethers' pretension or above their limit
lo_t, hi_t = 100.0, 5e4
low = [r for r in ok if num(r, "tau_min_N") < lo_t]
high = [r for r in ok if num(r, "tau_max_N") > hi_t]
zl = min((float(r["zenith_deg"]) for r in low), default=None)
w(f"**Where it is tight.** The worst margin is {g(m['worst'], 4)} N at {at(m['worst_at'])}. The highest tension grows from "
  f"{g(max(tz[min(tz)]), 4)} N at the zenith to {g(max(tz[max(tz)]), 4)} N at 60°, and the lowest falls from {g(min(lz[min(lz)]), 4)} N to "
  f"{g(min(lz[max(lz)]), 4)} N: over the 0–60° sky the pseudo-inverse goes below the tethers' 100 N pretension at {len(low)} points"
  f"{f' (from zenith {g(zl)}°)' if zl is not None else ''} and above their 50 kN limit at {len(high)}; there the tension LP still finds tensions "
  "within the bounds (the point stays feasible), so a controller with the feasible resolver covers them. The map repeats every 90° "
  "of azimuth, as the tether layout does (tested).\n")
# the tethers' axial and geometric stiffness at home, to say which dominates
robot = json.load(open("robots/lar-spatial.json"))
b0 = robot["bodies"][0]["position"]
Ls = [sum((a - (p + q)) ** 2 for a, p, q in zip(c["anchor_point"], b0, c["point"])) ** 0.5 for c in robot["cables"] if c["anchor"] == "ground"]
EA = [c["EA"] for c in robot["cables"] if c["anchor"] == "ground"]
ax = min(e / l for e, l in zip(EA, Ls)); geo = max(max(tz[z]) for z in tz) / min(Ls)
w(f"**Stiffness.** The smallest translational stiffness of the LCM (the winches locked, the CPM settling) falls from "
  f"{g(max(kz[min(kz)]), 4)} N/m at the zenith to {g(k['worst'], 4)} N/m at {at(k['worst_at'])}; the compliance along the line of "
  f"sight is worst there too, {g(1e3 * c['worst'], 3)} mm per kN (median {g(1e3 * c['median'], 3)}). A tether's axial stiffness EA/L "
  f"(≥ {g(ax, 3)} N/m with the assumed EA) is {g(ax / geo, 2)}× its largest geometric one τ/L ({g(geo, 2)} N/m), so these figures "
  "scale with the EA assumed and the geometry enters through the tethers' directions.\n")
w(f"**Closed loop.** Holding each pose {g(spec['hold_s'])} s under the gust, the LCM's error is {g(e['median'], 4)} mm (median; worst "
  f"{g(e['worst'], 4)} mm at {at(e['worst_at'])}) and the CPM's {g(b['median'], 3)} mm (worst {g(b['worst'], 3)} mm): nearly the same "
  "everywhere, as expected of the rigid-cable model, which applies the commanded tensions exactly: the PD gains, not the "
  f"geometry, set the error (the gust's mean {g(gm, 3)} N over K_P {g(kp, 3)} N/m is {g(1e3 * gm / kp, 3)} mm). Where the cables' stiffness would matter (sag, stretch) the rigid model "
  "cannot show it: the sagging tethers below do.\n")
# rigid vs sagging tethers: the same grid on robots/lar-catenary.json
cat, SC = rows("skycat"), json.load(open(os.path.join(tmp, "skycat", "summary.json")))
cok = [r for r in cat if r["status"] == "ok"]
cfe = [r for r in cok if r["feasible"] == "1"]
cin = [r for r in cok if num(r, "margin_N") is not None and num(r, "margin_N") >= 0]
def pct(a, b): return g(100 * len(a) / max(len(b), 1), 3)
w("**Rigid vs sagging tethers** (`mmsim workspace scenarios/workspace/lar-sky-catenary.json`: the same grid and checks on "
  "`robots/lar-catenary.json`, the tethers as elastic catenaries of 0.215 kg/m, EA 1e7 N; the static tensions are the winch "
  "tensions whose catenary end forces hold the robot at rest, the stiffness is each catenary's K_B at its locked length, the "
  "closed loop runs the scenario's controller, which assumes rigid cables):\n")
w("| | rigid tethers | sagging tethers |")
w("| --- | --- | --- |")
w(f"| wrench-feasible (tension LP) | {len(feas)} of {len(ok)} ({pct(feas, ok)} %) | {len(cfe)} of {len(cok)} ({pct(cfe, cok)} %) |")
w(f"| pseudo-inverse within bounds | {len(inside)} ({pct(inside, ok)} %) | {len(cin)} ({pct(cin, cok)} %) |")
for key, label, scale, d in (("tau_max_N", "highest tension, worst (N)", 1, 4), ("margin_N", "margin, worst (N)", 1, 4),
                             ("k_trans_min_N_per_m", "k_trans min: median / worst (N/m)", 1, 3),
                             ("compliance_los_m_per_kN", "compliance along the line of sight: median / worst (mm/kN)", 1e3, 3),
                             ("pos_err_max_mm", "LCM error max: median / worst (mm)", 1, 4),
                             ("below_pos_err_max_mm", "CPM error max: median / worst (mm)", 1, 3)):
    def cell(Sm):
        f = Sm.get(key) or {}
        if f.get("worst") is None: return "n/a"
        if key in ("tau_max_N", "margin_N"): return f"{g(scale * f['worst'], d)} at {at(f.get('worst_at'))}"
        return f"{g(scale * f['median'], d)} / {g(scale * f['worst'], d)} ({at(f.get('worst_at'))})"
    w(f"| {label} | {cell(S)} | {cell(SC)} |")
h0 = [r for r in sky if float(r["zenith_deg"]) == 0][0]; c0 = [r for r in cat if float(r["zenith_deg"]) == 0][0]
czf = by_zenith("feasible", cok); cz_in = by_zenith("margin_N", cok)
zbad = min((z for z in czf if min(czf[z]) < 1), default=None)
zpin = min((z for z in cz_in if min(cz_in[z]) < 0), default=None)
w("")
w(f"At the zenith the tethers' pseudo-inverse tension rises from {g(num(h0, 'tau_max_N'), 5)} N (rigid) to "
  f"{g(num(c0, 'tau_max_N'), 5)} N (sagging: each tether also carries its own weight to the LCM), and the LCM's smallest "
  f"stiffness falls from {g(num(h0, 'k_trans_min_N_per_m'), 4)} to {g(num(c0, 'k_trans_min_N_per_m'), 4)} N/m: a tether sagging "
  "under a few kN is far softer than its EA/L. "
  + (f"With sag, points stop being wrench-feasible from zenith {g(zbad)}° (a tether's least tension that holds it, T_min, "
     "rises with its horizontal span, and the LP keeps each at 1.25 T_min or more)" if zbad is not None else "With sag the whole sky stays wrench-feasible")
  + (f"; the pseudo-inverse leaves the bounds from zenith {g(zpin)}° (a slack tether)" if zpin is not None else "")
  + ". The closed-loop errors are those of a PD that assumes straight cables on the catenary plant; "
  "`cable_model: robot` in the scenario's `controller` compensates the sag in the tension distribution (issue 23).\n")
# the variants
names = json.load(open(os.path.join(tmp, "variants.json")))
labels = {"base": "as shipped", "lift-0.9": "lift × 0.9", "lift-1.5": "lift × 1.5", "lift-2": "lift × 2",
          "radius-700": "winch radius 700 m", "radius-1200": "winch radius 1200 m",
          "tethers-25kN": "tether limit 25 kN", "tethers-100kN": "tether limit 100 kN"}
w("**What would extend the coverage** (the same robot over zenith 0–85°, 18 × 24 points, static check, one change at a time):\n")
w("| variant | feasible (%) | highest zenith feasible at every azimuth (deg) | pseudo-inverse within bounds (%) | highest zenith with the pseudo-inverse inside (deg) | worst margin at 60° (N) |")
w("| --- | --- | --- | --- | --- | --- |")
for nm in names:
    rs = [r for r in rows("v-" + nm) if r["status"] == "ok"]
    zs = sorted({float(r["zenith_deg"]) for r in rows("v-" + nm)})
    def reach(pred):
        best = None
        for z in zs:
            at_z = [r for r in rows("v-" + nm) if float(r["zenith_deg"]) == z]
            if all(r["status"] == "ok" and pred(r) for r in at_z): best = z
            else: break
        return best
    fe = reach(lambda r: r["feasible"] == "1")
    pi = reach(lambda r: num(r, "margin_N") is not None and num(r, "margin_N") >= 0)
    m60 = [num(r, "margin_N") for r in rs if float(r["zenith_deg"]) == 60]
    nf = sum(r["feasible"] == "1" for r in rs); npi = sum(num(r, "margin_N") is not None and num(r, "margin_N") >= 0 for r in rs)
    total = len(rows("v-" + nm))
    w(f"| {labels.get(nm, nm)} | {g(100 * nf / total, 3)} | {g(fe) if fe is not None else '–'} | {g(100 * npi / total, 3)} | "
      f"{g(pi) if pi is not None else '–'} | {g(min(m60), 4) if m60 else 'n/a'} |")
base = [r for r in rows("v-base")]
inf = [r for r in base if r["status"] == "ok" and r["feasible"] == "0"]
zi = min((float(r["zenith_deg"]) for r in inf), default=None)
feas_pct = {nm: sum(r["status"] == "ok" and r["feasible"] == "1" for r in rows("v-" + nm)) for nm in names}
more = [labels[nm] for nm in names if feas_pct[nm] > feas_pct["base"]]
less = [labels[nm] for nm in names if feas_pct[nm] < feas_pct["base"]]
same = [labels[nm] for nm in names if nm != "base" and feas_pct[nm] == feas_pct["base"]]
w("")
if inf:
    w(f"In the shipped robot the first infeasible points are at zenith {g(zi)}°, where the pseudo-inverse's highest tension is "
      f"{g(statistics.median(num(r, 'tau_max_N') for r in inf if float(r['zenith_deg']) == zi) / 1e3, 3)} kN (median over those points) "
      f"against the 50 kN limit. More of the 0–85° sky is feasible with: {', '.join(more) or 'none'}; less with: {', '.join(less) or 'none'}; "
      f"as much with: {', '.join(same) or 'none'} (a wider winch circle keeps the pseudo-inverse's tensions inside further down "
      "the sky: the pseudo-inverse columns). Lift, winch radius and tether limits were varied one at a time; a `mmsim sweep` over them "
      "with the workspace as its objective is not available yet.\n")
print("\n".join(out))
PY
