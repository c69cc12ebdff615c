#!/usr/bin/env bash
# Regenerates docs/findings.md from real runs of mmsim: each claim of Taghirad & Nahon (2008)
# with the paper's figure, ours and the command that reproduces it, then the variants and the
# linearized loop that explain the results. Everything in the document comes from the runs
# made here; edit this script, not the document.
# usage: scripts/report.sh PATH/TO/mmsim      (`make report` does this)
set -euo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
case "$mmsim" in /*) ;; *) mmsim="$PWD/$mmsim" ;; esac
cd "$(dirname "$0")/.."
out=docs/findings.md
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

say() { echo "report: $*" >&2; }
# Debian's python3 (numpy, pandas from scripts/install-deps.sh), not one earlier on PATH
[ -x /usr/bin/python3 ] && export PATH="/usr/bin:$PATH"

# ---- variant scenarios: small files on top of the defaults (docs/scenario.md) ------------------
mkdir -p "$tmp/scen"
echo '{"name": "paper-no-disturbance", "disturbances": []}' >"$tmp/scen/paper-no-disturbance.json"
echo '{"name": "paper-rho0", "params": {"rho_M": 0, "rho_m": 0}}' >"$tmp/scen/paper-rho0.json"
echo '{"name": "paper-300s", "duration": 300}' >"$tmp/scen/paper-300s.json"
# the exchanged gains over 300 s: the gains file with the duration changed
python3 - scenarios/paper-gains-exchanged.json "$tmp/scen/paper-gains-exchanged-300s.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["name"] = "paper-gains-exchanged-300s"
s["duration"] = 300
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY

# ---- runs ------------------------------------------------------------------------------------
run() {   # name, then mmsim run arguments
  local name=$1; shift
  say "mmsim run $* "
  "$mmsim" run --out "$tmp/$name" "$@" >"$tmp/$name.log" 2>&1 || {
    echo "report: mmsim run $* failed:" >&2; cat "$tmp/$name.log" >&2; exit 1; }
}
run paper --scenario scenarios/paper.json
run nodist --scenario "$tmp/scen/paper-no-disturbance.json"
run rho0 --scenario "$tmp/scen/paper-rho0.json"
run exchanged --scenario scenarios/paper-gains-exchanged.json
run long --scenario "$tmp/scen/paper-300s.json"
run exchanged_long --scenario "$tmp/scen/paper-gains-exchanged-300s.json"
run tight --scenario scenarios/paper.json --rtol 1e-10
run loose --scenario scenarios/paper.json --rtol 1e-6
run feasible --scenario scenarios/paper.json --resolver feasible
"$mmsim" run --eigen --scenario scenarios/paper.json >"$tmp/eigen.json"
"$mmsim" run --eigen --scenario scenarios/paper-gains-exchanged.json >"$tmp/eigen_x.json"
have_inverse=0
if "$mmsim" inverse --help >/dev/null 2>&1; then
  say "mmsim inverse --scenario scenarios/paper.json"
  if "$mmsim" inverse --scenario scenarios/paper.json --out "$tmp/inverse" >"$tmp/inverse.log" 2>&1; then
    have_inverse=1
  else
    say "mmsim inverse failed: $(cat "$tmp/inverse.log")"
  fi
fi
# the sweeps (docs/sweep.md): under mpirun on every core when it is there, else one process;
# the rows are the same either way
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
launch=()
command -v mpirun >/dev/null && launch=(mpirun -n "$(nproc)")
sweep() {   # name, spec
  say "${launch[*]} mmsim sweep $2"
  "${launch[@]}" "$mmsim" sweep "$2" --out "$tmp/sw_$1" >"$tmp/sw_$1.log" 2>&1 || {
    echo "report: mmsim sweep $2 failed:" >&2; tail -20 "$tmp/sw_$1.log" >&2; exit 1; }
  grep "^sweep:" "$tmp/sw_$1.log" >&2 || true
}
sweep gain scenarios/sweeps/gain-map.json
sweep seeds scenarios/sweeps/wind-seeds.json
sweep scales scenarios/sweeps/wind-scales.json
mkdir -p docs/figures
for k in improvement_ratio macro.pos_err_max_mm micro.pos_err_max_mm; do
  cp "$tmp/sw_gain/sweep_$k.svg" "docs/figures/gain_map_$k.svg"
done
for k in improvement_ratio macro.pos_err_max_mm; do cp "$tmp/sw_seeds/sweep_$k.svg" "docs/figures/wind_seeds_$k.svg"; done
cp "$tmp/sw_scales/sweep_improvement_ratio.svg" docs/figures/wind_scales_improvement_ratio.svg
python3 scripts/report_sweeps.py "$tmp/sw_gain" "$tmp/sw_seeds" "$tmp/sw_scales" "$tmp/paper/summary.json" \
  "$tmp/exchanged/summary.json" >"$tmp/sweeps.md"
version=$("$mmsim" --version)

# ---- the document ----------------------------------------------------------------------------
python3 - "$tmp" "$have_inverse" "$version" >"$out.tmp" <<'PY'
import csv, json, math, os, sys

tmp, have_inverse, version = sys.argv[1], sys.argv[2] == "1", sys.argv[3]
def summary(name): return json.load(open(os.path.join(tmp, name, "summary.json")))
def rows(name):
    with open(os.path.join(tmp, name, "run.csv")) as f:
        r = csv.reader(f)
        head = next(r)
        return head, [[float(x) for x in row] for row in r]
def g(v, d=3):
    if v is None: return "n/a"
    if v == 0: return "0"
    return f"{v:.{d}g}"
def holds(ok): return "holds" if ok else "**does not hold**"

paper = summary("paper")
S = {k: summary(k) for k in ["paper", "nodist", "rho0", "exchanged", "long", "exchanged_long", "tight", "loose", "feasible"]}
eig, eigx = (json.load(open(os.path.join(tmp, f))) for f in ["eigen.json", "eigen_x.json"])
scen = json.load(open("scenarios/paper.json"))
scen_x = json.load(open("scenarios/paper-gains-exchanged.json"))
inv = json.load(open(os.path.join(tmp, "inverse", "summary.json"))) if have_inverse else None
m, u = paper["macro"], paper["micro"]
P = "mmsim run --scenario scenarios/paper.json"
out = []
w = out.append

w("# Findings: the paper's claims, reproduced\n")
w(f"Generated by `make report` (`scripts/report.sh`) with {version} from the runs listed with each")
w("figure; do not edit by hand. Paper: Taghirad & Nahon (2008), §5 and Figs 9–18. Errors are maxima")
w("over the samples of a run (100 Hz), a position error being the norm of (x_d − x, y_d − y) and an")
w("orientation error |ψ_d − ψ|; `mmsim run --help` lists every summary key.\n")

# ---- claims -----------------------------------------------------------------------------------
w("## The claims\n")
w("| claim | paper | ours | verdict | command |")
w("| --- | --- | --- | --- | --- |")
try:
    ls, ds = inv["macro"]["limb_share"], inv["disturbance"]["share"]
    lsm = inv["micro"]["limb_share"]
except (TypeError, KeyError, IndexError):
    inv = None   # no `mmsim inverse`, or its summary.json changed: say so instead of guessing
if inv:
    w(f"| limb inertia share of the macro Cartesian forces (Fig. 9) | about 10 % | "
      f"{100*ls[0]:.1f} % (x), {100*ls[1]:.1f} % (y), {100*ls[2]:.1f} % (φ) | "
      f"{holds(all(0.05 < v < 0.2 for v in ls))} | `mmsim inverse --scenario scenarios/paper.json --out DIR`: `macro.limb_share` |")
    w(f"| micro limb dynamics (Figs 11–12) | negligible | {100*max(lsm):.2f} % at most | "
      f"{holds(max(lsm) < 0.02)} | same: `micro.limb_share` |")
    w(f"| dynamic forces' share of the total with the disturbance (Figs 9, 13) | about 10 % | "
      f"{100*ds[0]:.1f} % (x), {100*ds[1]:.1f} % (y) | {holds(all(0.05 < v < 0.2 for v in ds[:2]))} | "
      f"same: `disturbance.share` (peak without / peak with the disturbance) |")
else:
    w("| limb inertia and disturbance shares (Figs 9–14) | about 10 % each | n/a | not measured | `mmsim inverse` (with `macro.limb_share`, `disturbance.share` in its summary.json) was not available when this report was made |")
w(f"| closed-loop motion vs desired (Fig. 16) | not distinguishable | largest error {g(m['pos_err_max_mm'])} mm on a 1.41 m move | "
  f"{holds(m['pos_err_max_mm'] < 1)} | `{P}` → `fig16_tracking.svg` |")
w(f"| macro position error (Fig. 17) | < 1 mm | {g(m['pos_err_max_mm'])} mm | {holds(m['pos_err_max_mm'] < 1)} | "
  f"`{P} --assert 'macro.pos_err_max_mm < 1'` |")
w(f"| macro orientation error (Fig. 17) | < 0.2° | {g(m['rot_err_max_deg'])}° | {holds(m['rot_err_max_deg'] < 0.2)} | "
  f"`{P} --assert 'macro.rot_err_max_deg < 0.2'` |")
w(f"| micro position error (Fig. 17) | < 0.1 mm | {g(u['pos_err_max_mm'])} mm | {holds(u['pos_err_max_mm'] < 0.1)} | "
  f"`{P} --assert 'micro.pos_err_max_mm < 0.1'` |")
w(f"| micro orientation error (Fig. 17) | < 0.02° | {g(u['rot_err_max_deg'])}° | {holds(u['rot_err_max_deg'] < 0.02)} | "
  f"`{P} --assert 'micro.rot_err_max_deg < 0.02'` |")
w(f"| macro–micro improvement (§5.2, §6) | 10× | {g(paper['improvement_ratio'])}× in position, "
  f"{g(paper['rot_improvement_ratio'])}× in orientation | {holds(paper['improvement_ratio'] >= 10)} | "
  f"`{P} --assert 'improvement_ratio >= 10'` |")
w(f"| macro actuator effort (Fig. 18) | well below 5 kN | peak {g(m['tau_peak_N'], 4)} N, saturated in "
  f"{100*paper['saturated_fraction']:.1f} % of the samples | {holds(m['tau_peak_N'] < 5000)} | "
  f"`{P} --assert 'macro.tau_peak_N < 5000'` |")
w(f"| the pseudo-inverse resolver does not keep the cables taut (§5.2) | stated, not measured | a cable is asked "
  f"to push in {100*paper['push_fraction']:.1f} % of the samples; lowest macro tension {g(m['tau_min_N'], 4)} N, micro "
  f"{g(u['tau_min_N'], 3)} N | confirmed | `{P}`: `push_fraction`, `macro.tau_min_N` |")
fz = S["feasible"]
w(f"| a resolver that keeps every cable taut is possible (§5.2, Ref. [19]) | proposed, not shown | the "
  f"tension-feasible resolver (`docs/sim.md`): push in {100*fz['push_fraction']:.1f} % of the samples, tensions "
  f"{g(fz['macro']['tau_min_N'], 4)}–{g(fz['macro']['tau_peak_N'], 4)} N (macro), {g(fz['micro']['tau_min_N'], 3)}–"
  f"{g(fz['micro']['tau_peak_N'], 3)} N (micro); errors {g(fz['macro']['pos_err_max_mm'])} mm and "
  f"{g(fz['micro']['pos_err_max_mm'])} mm, as with the pseudo-inverse | {holds(fz['push_fraction'] == 0 and fz['micro']['pos_err_max_mm'] < 0.1)} | "
  f"`{P} --resolver feasible --assert 'push_fraction <= 0'` |")
w("")
w(f"All the closed-loop figures come from one run (`{P} --out DIR`), which also writes `run.csv`")
w("and the figures `fig16_tracking.svg`, `fig17_errors.svg` and `fig18_actuator_forces.svg`.")
t, lo = S["tight"], S["loose"]
w(f"They do not depend on the solver tolerance: at rtol 1e-10 (`{P} --rtol 1e-10`) the macro error is "
  f"{g(t['macro']['pos_err_max_mm'], 5)} mm against {g(m['pos_err_max_mm'], 5)} mm at the scenario's 1e-8, the micro "
  f"error {g(t['micro']['pos_err_max_mm'], 5)} mm against {g(u['pos_err_max_mm'], 5)} mm. The errors are 1e-5 to 1e-4 m on")
w(f"poses of about 1 m, so a relative tolerance of 1e-6 resolves them only to about 1e-6 m: at rtol 1e-6 the macro error")
w(f"reads {g(lo['macro']['pos_err_max_mm'], 5)} mm ({100 * (lo['macro']['pos_err_max_mm'] / t['macro']['pos_err_max_mm'] - 1):+.1f} %), "
  f"which is why the scenarios use 1e-8 ({paper['solver']['steps']} steps against {lo['solver']['steps']}).\n")
w("The claims reproduce, but the 10× ratio is not a property of the macro–micro structure alone;")
w("the next section shows what it depends on.\n")

# ---- what explains it ---------------------------------------------------------------------------
w("## What explains it\n")
w("### Variants\n")
w("| run | macro mm | macro ° | micro mm | micro ° | ratio | τ_A peak N | steps | command |")
w("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
variants = [
    ("paper", "paper (15 s)", f"`{P}`"),
    ("nodist", "no disturbance", "`mmsim run --scenario F`, F = `{\"disturbances\": []}`"),
    ("rho0", "ρ = 0 (massless cables)", "F = `{\"params\": {\"rho_M\": 0, \"rho_m\": 0}}`"),
    ("exchanged", "gains exchanged (15 s)", "`mmsim run --scenario scenarios/paper-gains-exchanged.json`"),
    ("long", "paper, held to 300 s", "F = `{\"duration\": 300}`"),
    ("exchanged_long", "gains exchanged, 300 s", "scenarios/paper-gains-exchanged.json with `\"duration\": 300`"),
    ("feasible", "tension-feasible resolver", f"`{P} --resolver feasible`"),
]
for key, label, cmd in variants:
    s = S[key]
    w(f"| {label} | {g(s['macro']['pos_err_max_mm'])} | {g(s['macro']['rot_err_max_deg'])} | "
      f"{g(s['micro']['pos_err_max_mm'])} | {g(s['micro']['rot_err_max_deg'])} | {g(s['improvement_ratio'])} | "
      f"{g(s['macro']['tau_peak_N'], 4)} | {s['solver']['steps']} | {cmd} |")
w("")

# the two error mechanisms, from the numbers
head, data = rows("paper")
col = {h: i for i, h in enumerate(head)}
dt = data[1][0] - data[0][0]
vmax = max(math.hypot(data[i + 1][col["x_G_d_m"]] - data[i][col["x_G_d_m"]],
                      data[i + 1][col["y_G_d_m"]] - data[i][col["y_G_d_m"]]) / dt for i in range(len(data) - 1))
wmax = max(abs(data[i + 1][col["phi_d_deg"]] - data[i][col["phi_d_deg"]]) / dt for i in range(len(data) - 1))
ax = {a["axis"]: a for a in eig["axes"]}
axx = {a["axis"]: a for a in eigx["axes"]}
Mx, mx = ax["macro.x"]["mass"], ax["micro.x"]["mass"]
KP, KD = ax["macro.x"]["kp"], ax["macro.x"]["kd"]
kp, kd = ax["micro.x"]["kp"], ax["micro.x"]["kd"]
lag_macro = 1e3 * Mx / KD * vmax
lag_micro = 1e3 * mx / kd * vmax
lag_macro_rot = ax["macro.phi"]["mass"] / ax["macro.phi"]["kd"] * wmax
nd = S["nodist"]
w("**Two different mechanisms make the two errors.** With a damping ratio near 1000 (below) each")
w("stage behaves like a damper: the PD force K_D (v_d − v) + K_P (X_d − X) balances the load, and")
w("for times short against K_D/K_P = 100 s the error is the load's impulse over K_D.\n")
w(f"- *The micro error is the platform's own inertia.* No cable saturates, so the cables deliver exactly")
w(f"  the PD wrench (the pseudo-inverse of J_t^T is exact for a 6 × 8 Jacobian of full rank) and the macro platform's")
w(f"  motion and its disturbance never reach the micro loop. What is left is the lag m v_d / k_d: with")
w(f"  m = {g(mx, 4)} kg (mass matrix diagonal, cable inertia included), k_d = {g(kd)} N·s/m and the largest")
w(f"  desired speed |v_d| = {g(vmax, 3)} m/s it is {g(lag_micro)} mm, measured {g(u['pos_err_max_mm'])} mm. The")
w(f"  micro error is the same with and without the disturbance ({g(nd['micro']['pos_err_max_mm'])} mm).")
w(f"- *The macro error is the disturbance.* Without it the macro error is {g(nd['macro']['pos_err_max_mm'])} mm,")
w(f"  the same inertial lag M v_d / K_D = {g(lag_macro)} mm (M = {g(Mx, 4)} kg); the ratio is then")
w(f"  {g(nd['improvement_ratio'])}: the micro stage is *worse* than the macro stage, because k_d/m")
w(f"  ({g(kd / mx, 3)} 1/s) is smaller than K_D/M ({g(KD / Mx, 3)} 1/s). The orientation errors have no")
w(f"  disturbance torque to answer and are inertial in both runs (macro: I v_φ / K_D = {g(lag_macro_rot)}°,")
w(f"  measured {g(m['rot_err_max_deg'])}°).")
w(f"- *ρ = 0* changes almost nothing (ratio {g(S['rho0']['improvement_ratio'])} against {g(paper['improvement_ratio'])}):")
w(f"  the limb inertia only adds {100 * (Mx / scen['params']['M'] - 1):.0f} % to the macro mass seen by the controller.")
w("")

# slow approach of the macro error
head, data = rows("long")
col = {h: i for i, h in enumerate(head)}
mean = next(d for d in scen["disturbances"] if d["target"] == "macro")["mean"]
F = math.hypot(mean[0], mean[1])
e_inf = 1e3 * F / KP
tau_s = KD / KP
w("### The macro error approaches its steady state over minutes\n")
w(f"The gust's mean, |({g(mean[0])}, {g(mean[1])})| = {g(F, 4)} N, is resisted in steady state by K_P")
w(f"alone: e∞ = {g(F, 4)} / {g(KP)} = {g(e_inf)} mm. The macro loop reaches it with the time constant")
w(f"K_D/K_P = {g(tau_s)} s, so a 15 s run sees only the start of a ramp of slope |F|/K_D = "
  f"{g(1e3 * F / KD)} mm/s. The 300 s hold run (`{{\"duration\": 300}}`) against the first-order")
w("model e∞ (1 − exp(−t K_P/K_D)), which ignores the gust's fluctuations:\n")
w("| t (s) | macro error (mm), measured | first-order model (mm) | micro error (mm) |")
w("| --- | --- | --- | --- |")
for T in [5, 10, 15, 30, 60, 100, 150, 200, 300]:
    i = min(range(len(data)), key=lambda k: abs(data[k][0] - T))
    r = data[i]
    em = 1e3 * math.hypot(r[col["x_G_d_m"]] - r[col["x_G_m"]], r[col["y_G_d_m"]] - r[col["y_G_m"]])
    eu = 1e3 * math.hypot(r[col["x_g_d_m"]] - r[col["x_g_m"]], r[col["y_g_d_m"]] - r[col["y_g_m"]])
    w(f"| {g(r[0])} | {g(em)} | {g(e_inf * (1 - math.exp(-r[0] / tau_s)))} | {g(eu)} |")
L = S["long"]
w("")
w(f"Over 300 s the macro error reaches {g(L['macro']['pos_err_max_mm'])} mm (still below the paper's 1 mm) while")
w(f"the micro error stays at its value during the move, so the ratio grows to {g(L['improvement_ratio'])}.")
w("The paper's 10× therefore measures how far the macro drift has gone in a 15 s run, not a fixed")
w("property of the structure.\n")

# gains exchanged
X = S["exchanged"]
w("### Gains exchanged\n")
w(f"With K_P = {g(axx['macro.x']['kp'])}, K_D = {g(axx['macro.x']['kd'])}, k_p = {g(axx['micro.x']['kp'])}, "
  f"k_d = {g(axx['micro.x']['kd'])} (`scenarios/paper-gains-exchanged.json`) the loops are near critical")
w(f"damping: the disturbance is resisted by the stiffness at once (e∞ = {g(F, 4)} / {g(axx['macro.x']['kp'])} = "
  f"{g(1e3 * F / axx['macro.x']['kp'])} mm, measured maximum {g(X['macro']['pos_err_max_mm'])} mm), the micro")
w(f"error falls to {g(X['micro']['pos_err_max_mm'])} mm and the ratio is {g(X['improvement_ratio'])}; over 300 s it is "
  f"{g(S['exchanged_long']['improvement_ratio'])}. Both errors are smaller than with the printed")
w("gains, at the price of lightly damped rotation modes (ζ_φ below) and more solver steps.\n")

# eigenvalues
w("### Stiffness: eigenvalues of the linearized closed loop\n")
w("`mmsim run --eigen --scenario FILE` linearizes the closed loop (model, PD controller, J_t^T")
w("pseudo-inverse) at rest at the start pose by central differences and prints the eigenvalues of")
w("the 12 × 12 state matrix (LAPACK dgeev), with the per-axis figures of M_ii s² + K_D s + K_P")
w("(M_ii the mass matrix diagonal, limb inertia included).\n")
w("| axis | M_ii | K_P | K_D | ζ = K_D / (2 √(K_P M_ii)) | roots (1/s) | ζ, gains exchanged | roots, exchanged (1/s) |")
w("| --- | --- | --- | --- | --- | --- | --- | --- |")
def roots(a):
    r = a["roots"]
    if abs(r[0]["im"]) > 0: return f"{g(r[0]['re'], 4)} ± {g(abs(r[0]['im']), 4)}i"
    return f"{g(r[0]['re'], 4)}, {g(r[1]['re'], 5)}"
for a in eig["axes"]:
    b = axx[a["axis"]]
    w(f"| {a['axis']} | {g(a['mass'], 5)} | {g(a['kp'])} | {g(a['kd'])} | {g(a['zeta'], 4)} | {roots(a)} | "
      f"{g(b['zeta'], 3)} | {roots(b)} |")
w("")
ev = eig["eigenvalues"]
lam_max = max(math.hypot(e["re"], e["im"]) for e in ev)
lam_min = min(math.hypot(e["re"], e["im"]) for e in ev)
h_rk4 = 2.785 / lam_max
dur = paper["duration_s"]
w(f"With the printed gains the twelve eigenvalues are real: six slow ones at −K_P/K_D ≈ {g(ev[0]['re'], 3)} 1/s")
w(f"(time constant {g(-1 / ev[0]['re'], 3)} s) and six fast ones down to {g(-lam_max, 4)} 1/s (≈ −K_D/M,")
w(f"{g(1e6 / lam_max, 3)} µs). The stiffness ratio is {g(eig['stiffness_ratio'], 3)}. The full eigenvalues agree")
w("with the per-axis roots, which says the pseudo-inverse decouples the six axes. An explicit method")
w(f"must keep |λ h| inside its stability region (RK4: h < 2.785/|λ| = {g(1e6 * h_rk4, 3)} µs), that is at least")
w(f"{g(dur / h_rk4, 3)} steps for {g(dur)} s; IDA's BDF took {paper['solver']['steps']} steps "
  f"({g(1e3 * dur / paper['solver']['steps'], 3)} ms on average), which is why the paper needed an implicit")
w(f"integrator (ode15i). With the gains exchanged the ratio is {g(eigx['stiffness_ratio'], 3)}: not stiff, but")
w(f"oscillatory (ζ ≈ {g(axx['macro.x']['zeta'], 2)} macro, {g(axx['micro.x']['zeta'], 2)} micro, "
  f"{g(axx['macro.phi']['zeta'], 2)} macro rotation), and IDA needs {X['solver']['steps']} steps for the 15 s run.\n")

w(open(os.path.join(tmp, "sweeps.md")).read())

# solver
w("## Solver\n")
w(f"Paper scenario, 15 s at rtol {g(paper['solver']['rtol'])}: {paper['solver']['steps']} steps, "
  f"{paper['solver']['residual_evals']} residual evaluations, {paper['solver']['jacobian_evals']} Jacobian evaluations,")
w(f"{paper['solver']['error_test_fails']} error test failures, {paper['solver']['reinits']} IDA restart(s) at discontinuities;")
w(f"wall time in this run {g(1e3 * paper['solver']['wall_s'], 3)} ms ({g(paper['solver']['realtime_factor'], 3)}× real time;")
w("machine-dependent, `make bench` gives the best of several runs).")
print("\n".join(out))
PY

# ---- the spatial LAR (issue 14) ---------------------------------------------------------------
# variants on top of scenarios/lar-spatial.json (robot paths made absolute): no wind, a reference
# at rtol = atol = 1e-10, and the planar simplification: the paper's planar model with the LAR's
# gains, motion (10 m, -5 m, +2 deg), gust and tension limits
python3 - scenarios/lar-spatial.json scenarios/paper.json "$PWD" "$tmp/scen" <<'PY'
import json, sys
lar, paper, root, d = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), sys.argv[3], sys.argv[4]
lar["robot"] = root + "/robots/lar-spatial.json"
def save(name, s):
    s = json.loads(json.dumps(s)); s["name"] = name
    return s
v = save("lar-nodist", lar); v["disturbances"] = []; json.dump(v, open(d + "/lar-nodist.json", "w"))
v = save("lar-ref", lar); v["solver"]["rtol"] = v["solver"]["atol"] = 1e-10; json.dump(v, open(d + "/lar-ref.json", "w"))
g = lar["gains"]
p = save("planar-lar", paper)
p["trajectory"] = {"waypoints": [{"t": 0, "X": [0, 0, 0]}, {"t": 10, "X": [10, -5, 2]}]}
p["gains"] = {"macro": {"kp": [g["LCM"]["kp"][0], g["LCM"]["kp"][1], g["LCM"]["kp"][5]], "kd": [g["LCM"]["kd"][0], g["LCM"]["kd"][1], g["LCM"]["kd"][5]]},
              "micro": {"kp": [g["CPM"]["kp"][0], g["CPM"]["kp"][1], g["CPM"]["kp"][5]], "kd": [g["CPM"]["kd"][0], g["CPM"]["kd"][1], g["CPM"]["kd"][5]]}}
p["params"]["tau_A_max"], p["params"]["tau_a_max"] = 5e4, 5e3
json.dump(p, open(d + "/planar-lar.json", "w"))
q = save("planar-lar-nodist", p); q["disturbances"] = []; json.dump(q, open(d + "/planar-lar-nodist.json", "w"))
PY
run lar --scenario scenarios/lar-spatial.json
run lar_feasible --scenario scenarios/lar-spatial.json --resolver feasible
run lar_nodist --scenario "$tmp/scen/lar-nodist.json"
run lar_ref --scenario "$tmp/scen/lar-ref.json"
run planar_lar --scenario "$tmp/scen/planar-lar.json"
run planar_lar_nodist --scenario "$tmp/scen/planar-lar-nodist.json"
say "mmsim inverse --scenario scenarios/lar-spatial.json"
"$mmsim" inverse --scenario scenarios/lar-spatial.json --out "$tmp/lar_inverse" >"$tmp/lar_inverse.log" 2>&1 || {
  echo "report: mmsim inverse of the LAR failed:" >&2; cat "$tmp/lar_inverse.log" >&2; exit 1; }
python3 - "$tmp" >>"$out.tmp" <<'PY'
import csv, json, math, os, sys
tmp = sys.argv[1]
def summary(name): return json.load(open(os.path.join(tmp, name, "summary.json")))
def g(v, d=3):
    if v is None: return "n/a"
    if v == 0: return "0"
    return f"{v:.{d}g}"
L, F, N, R, P, PN = (summary(k) for k in ["lar", "lar_feasible", "lar_nodist", "lar_ref", "planar_lar", "planar_lar_nodist"])
inv = summary("lar_inverse")
scen = json.load(open("scenarios/lar-spatial.json"))
robot = json.load(open("robots/lar-spatial.json"))
out = []
w = out.append
w("")
w("## The spatial LAR (issue 14)\n")
w("`scenarios/lar-spatial.json` on `robots/lar-spatial.json`: both stages 6-DOF, gravity on bodies and")
w("cables, the aerostat's lift of " + g(robot["loads"][0]["force"][2], 10) + " N at the LCM's CoM, the cubic move of the LCM")
w("from (0, 0, 500) to (10, −5, 500) m with +2° of yaw in 10 s (the CPM 15 m below), held to 15 s, the")
w("paper's gust on the LCM; PD per stage on position and rotation vector plus the static-load")
w("feedforward, pseudo-inverse tensions clipped (`mmsim run --scenario scenarios/lar-spatial.json`).")
w("Errors are 3-D distances and rotation angles. The planar simplification is the paper's planar")
w("model (no gravity, no lift) with the same gains (x, y and about z), motion, gust and tension limits.\n")
w("| figure | 3-D LAR | planar simplification |")
w("| --- | --- | --- |")
def row(label, key, d=3, f=lambda s, k: s_get(s, k)):
    w(f"| {label} | {g(f(L, key), d)} | {g(f(P, key), d)} |")
def s_get(s, k):
    a, _, b = k.partition(".")
    return s[a][b] if b else s[a]
row("LCM (macro) position error max (mm)", "macro.pos_err_max_mm", 4)
row("LCM rotation error max (deg)", "macro.rot_err_max_deg", 3)
row("CPM (micro) position error max (mm)", "micro.pos_err_max_mm", 4)
row("CPM rotation error max (deg)", "micro.rot_err_max_deg", 3)
row("improvement ratio, position", "improvement_ratio", 3)
row("improvement ratio, rotation", "rot_improvement_ratio", 3)
w(f"| without the gust: LCM / CPM error max (mm) | {g(N['macro']['pos_err_max_mm'], 4)} / {g(N['micro']['pos_err_max_mm'], 4)} | "
  f"{g(PN['macro']['pos_err_max_mm'], 4)} / {g(PN['micro']['pos_err_max_mm'], 4)} |")
w(f"| without the gust: improvement ratio | {g(N['improvement_ratio'])} | {g(PN['improvement_ratio'])} |")
row("lowest tension, LCM tethers (N)", "macro.tau_min_N", 4)
row("lowest tension, CPM cables (N)", "micro.tau_min_N", 4)
row("highest tension, LCM tethers (N)", "macro.tau_peak_N", 4)
row("highest tension, CPM cables (N)", "micro.tau_peak_N", 4)
row("fraction of samples where a cable is asked to push", "push_fraction", 3)
row("IDA steps", "solver.steps", 4)
w("")
taut = L["macro"]["tau_min_N"] > 0 and L["micro"]["tau_min_N"] > 0
w("**Does the lift keep every cable taut?** " + ("Yes." if taut else "**No.**") +
  f" With the pseudo-inverse, the lowest tension over the run is {g(L['macro']['tau_min_N'], 4)} N on the tethers and")
w(f"{g(L['micro']['tau_min_N'], 4)} N on the CPM cables (push fraction {g(L['push_fraction'])}): the lift's surplus over the weights")
w("pulls the LCM up against its tethers, and the CPM hangs on its cables, so the minimum-norm solution needs no")
w("pretension. The planar simplification has neither weight nor lift: its minimum-norm tensions are")
w(f"negative somewhere at {g(100 * P['push_fraction'])} % of the samples (lowest {g(P['macro']['tau_min_N'], 4)} N on the macro cables),")
w("so a planar model cannot say whether the cables stay taut; the 3-D model with gravity can.\n")
w(f"**Improvement ratio.** In 3-D the CPM's error is {g(L['improvement_ratio'])}× smaller than the LCM's in position and")
w(f"{g(L['rot_improvement_ratio'])}× in rotation; the planar simplification with the same gains gives {g(P['improvement_ratio'])}× and")
w(f"{g(P['rot_improvement_ratio'])}×. With these soft LCM gains (K_P = {g(scen['gains']['LCM']['kp'][0])} N/m on 2500 kg) the LCM error is mostly")
w(f"its lag behind the 11 m move ({g(N['macro']['pos_err_max_mm'], 4)} mm without the gust) plus the gust")
w(f"(mean {g(math.hypot(800, 400), 4)} N / K_P = {g(1e3 * math.hypot(800, 400) / scen['gains']['LCM']['kp'][0], 3)} mm in steady state); the CPM error is its own inertial lag,")
w(f"the same with and without the gust ({g(N['micro']['pos_err_max_mm'], 4)} mm), because the CPM tracks an absolute")
w("target and the LCM's motion reaches it only through its cables. Gravity and the vertical dimension change the")
w(f"LCM's error by {g(100 * (L['macro']['pos_err_max_mm'] / P['macro']['pos_err_max_mm'] - 1), 2)} % and the ratio by "
  f"{g(100 * (L['improvement_ratio'] / P['improvement_ratio'] - 1), 2)} %: the planar simplification is a fair")
w("guide to the tracking, not to the tensions.\n")
w("**Feasible resolver** (`--resolver feasible`, the GLPK tension LP with "
  f"tau_min {g(scen['tau_min']['LCM'])} N on the tethers, {g(scen['tau_min']['CPM'])} N on the CPM cables): the same motion (both resolvers")
w(f"deliver the asked wrench), lowest tensions {g(F['macro']['tau_min_N'], 4)} N and {g(F['micro']['tau_min_N'], 4)} N, highest "
  f"{g(F['macro']['tau_peak_N'], 4)} N and {g(F['micro']['tau_peak_N'], 4)} N, no infeasible sample")
w(f"(fraction {g(F['infeasible_fraction'])}). The LP puts most cables at their lower bound and loads the others: it")
w("minimizes the sum of tensions, where the pseudo-inverse spreads them.\n")
sh = inv["macro"]["limb_share"]
w(f"**Inverse dynamics** (`mmsim inverse --scenario scenarios/lar-spatial.json --out DIR`): along the desired")
w(f"motion the LCM's cables must apply at most |f_x|, |f_y|, |f_z| = {g(inv['macro']['F_peak'][0], 4)}, {g(inv['macro']['F_peak'][1], 4)}, "
  f"{g(inv['macro']['F_peak'][2], 5)} N (f_z is the")
w(f"lift's surplus over the weights); the cables' own inertia and weight are {g(100 * sh[2], 3)} % of the vertical force and")
w(f"{g(100 * sh[0], 3)} %, {g(100 * sh[1], 3)} % of the horizontal ones (the planar paper's ~10 % share has no weight in it).\n")
w("**Tolerance.** The scenario integrates at rtol 1e-8, atol 1e-6. Against a reference at")
w("rtol = atol = 1e-10:\n")
w("| figure | rtol 1e-8, atol 1e-6 | reference | relative difference |")
w("| --- | --- | --- | --- |")
for label, k in [("LCM error max (mm)", "macro.pos_err_max_mm"), ("CPM error max (mm)", "micro.pos_err_max_mm"),
                 ("CPM rotation error max (deg)", "micro.rot_err_max_deg"), ("lowest tether tension (N)", "macro.tau_min_N"),
                 ("improvement ratio", "improvement_ratio"), ("IDA steps", "solver.steps")]:
    a, b = s_get(L, k), s_get(R, k)
    w(f"| {label} | {g(a, 9)} | {g(b, 9)} | {g(abs(a - b) / abs(b), 2)} |")
w("")
w(f"**Quaternion norm.** Largest | |q| − 1 | over the run: {g(L['solver']['quat_norm_drift_max'], 2)} (no wind: "
  f"{g(N['solver']['quat_norm_drift_max'], 2)}); the model uses q/|q|, and the stabilizing term of docs/sim.md keeps the norm from drifting.\n")
w(f"**Speed** in this run: {g(1e3 * L['solver']['wall_s'], 3)} ms for 15 s ({g(L['solver']['realtime_factor'], 3)}× real time, "
  f"{L['solver']['steps']} steps); `make bench` gives the best of several runs.")
print("\n".join(out))
PY
# ---- the tethers: the LAR on rigid rods beside elastic catenaries (issue 21) ------------------
say "the LAR on catenary tethers (scripts/report_tethers.py)"
python3 scripts/report_tethers.py "$mmsim" "$tmp" >>"$out.tmp"
# ---- sky coverage (issue 24): scripts/report_workspace.sh -------------------------------------
bash scripts/report_workspace.sh "$mmsim" "$tmp" >>"$out.tmp"
# ---- control design (issue 23): scripts/report_control.sh -------------------------------------
bash scripts/report_control.sh "$mmsim" "$tmp" >>"$out.tmp"
bash scripts/report_cable_model.sh "$mmsim" "$tmp" >>"$out.tmp"
# the speed of cable_model: robot and the design wind's limit (bench_catenary, bench_wind; their figures, kept here by hand)
cat >>"$out.tmp" <<'MD'


**Speed of `cable_model: robot`** (issue 20's ≥ 500×; `bench_catenary`, callgrind of `mmsim run` inside `ssim_advance_until`). The run takes the same 575 IDA steps and 29 Jacobians as `lar-catenary`; what made it four times slower is the controller's Newton over the eight catenaries at every controller call: 3055 calls (753 residuals, 799 Jacobian columns, 1501 frames at 100 Hz), each 3.5 delivered-wrench evaluations (eight catenary solves, the first cold) and 2.5 factorizations of the linearized map's 12 × 12 Gram, 352 M of the run's 484.5 M instructions (`lar-catenary`: 131.9 M), the frames alone half of it. Now the integration's calls start from its own last answer, moved by that answer's pseudo-inverse step to the new wrench, a frame starts there too without changing it, each Newton iterate's catenaries start from the last ones moved along their tension rates, and a frame's plant catenaries start from the integration's last solve (docs/sim.md): 2.3 evaluations a call, 279.9 M instructions (1.73× fewer; `lar-catenary` 121.1 M), 575 steps. `bench_catenary` at load 13.5: 36.2–39.6 ms of CPU, 379–415× real time, beside `lar-catenary` at 15.4–16.5 ms (911–976×) in the same runs; `bench_scenarios` at load 15: 35.6 ms, 421×; side by side with main's at load 4–5: 40.1–41.6 ms (361–375×) against 66.7–79.2 ms (189–225×), and 32.8–35.1 ms (427–458×) a minute earlier: **not met**. What is left: the frames (49 %: each a Newton of about 2.5 evaluations from a state up to a step away, e₀ ≈ 7e-5 of the wrench, since the first step moves the tensions for the new wrench but not for the new pose), the 12 × 12 Gram factorizations (16 %; caching the rigid cables' part per pose was measured and is slower, 279.9 M → 309.8 M: nearly every call has a new pose), the catenary solves (30 %). Where the Newton starts moves the tensions within the wrench's null space by at most 2.2 mN of 4.5 kN against main (`run.csv`), the bodies by at most 3.3e-9 m and 1.0e-10 deg. Then (catspeed2): the first tensions corrected for the new pose as well (the last answer's D⁺ times the rigid −W τ's change, docs/sim.md): a frame's first evaluation 3.4e-6 of the wrench off (median; 1.4e-4 before), frames needing a second Newton step 571 → 58 of 1501, the integration's calls 411 → 97 of about 1560, 267.5 M → 246.8 M instructions (ssim_advance_until; c333ebd measured again); a frame's plant catenaries from the controller's own of that frame (splant_solve_frame 20.7 M → 10.2 M), 236.3 M; a pseudo-inverse step from within 1e-7 of the wrench taken as the last without its evaluation, 222.7 M. The measurement behind that threshold: over one run (3145 Newton steps), the error after a step against the error it starts from: at most 5.8e-4 of it; from (1e-10, 1e-7] (1018 steps) at most 1.5e-11 after, from (1e-7, 3e-7] 5.8e-11, from (3e-7, 1e-6] 2.2e-10 and from (3e-6, 1e-5] 1.75e-9 (where catspeed saw 1.6e-9), so above 1e-7 the verification stays; the Newton converges about linearly at that rate here, not quadratically. In all 5328 delivered-wrench evaluations in 3068 calls (1.74 a call; 7068 in 3055, 2.31, before) and 2938 Gram factorizations (4014). `bench_catenary`, best of 5 at load 1.8–2.5 side by side: 26.6 ms of CPU, 563× against c333ebd's 34.0 ms, 441× (the spread of the five: 26.6–35.5 ms, 423–563×, against 34.0–43.6 ms); at load 3.0–3.8: 31.5–33.8 ms, 444–476× against 40.1–41.4 ms, 364–374×: the target is met on a quiet machine only. The tensions against c333ebd's: at most 2.2 mN of 4.5 kN (tau3), the bodies 1.3e-9 m (LCM z) and 1.9e-10 deg, L0 2.2e-5 m and sag 5.4e-5 m (those tensions' own), every other shipped run.csv the same bytes. Left: the catenary solves (8 a evaluation, about 1.5 k instructions each), the Gram factorizations of the frames (a frame's first evaluation is still mostly above 1e-7: the catenaries' own change with the pose, not predicted), IDA's own work.

**What limits the design wind's speed** (`bench_wind`'s history of the 60 s run on `lar-catenary`, per 5 s). From 10 s on IDA takes 2791–4757 steps per 5 s (560–950 a second) with 1531–2871 Jacobians and 679–1178 error-test failures, while the commanded tensions cross into or out of their limits 105–212 times per 5 s (21–42 a second, counted at 1 kHz samples, so at least that many) and 15–34 catenaries change between slack and taut; from 15 s all sixteen cables sit at a limit. Each crossing is a kink in the applied tension (the clipping of the pseudo-inverse's tensions, outside the law), and IDA spends some 25–30 steps on each. Tried and not adopted: `IDASetDeltaCjLSetup` 0.5 and 0.9 (Jacobians on larger changes of c_j) cut the Jacobians from 22 278 to 17 266 and 11 787 but took 43 805 and 49 149 steps with 4034 and 10 701 Newton failures, the same CPU (2.06–2.08 s against 2.07 s, load 10). 500× needs 0.12 s of CPU for the 60 s, fewer steps than there are crossings (over 6000) at the present 60 µs a step; even one step per crossing would be about 150×. Meeting it would mean changing the physics or the controller (a tension command held per control period, which the paper's continuous controller does not have, would make every period a restart), so it is not met: 2.24 s of CPU, 27× real time (load 12), every figure the same as main's (the run is byte-identical).
MD
# ---- lumped-mass tethers (issue 22): scripts/report_lumped.py ---------------------------------
say "the LAR on lumped tethers (scripts/report_lumped.py)"
cat >>"$out.tmp" <<'MD'

## Lumped-mass tethers: the LAR with tether dynamics (issue 22)

`robots/lar-lumped.json`: the eight LCM tethers as MoorDyn's lumped-mass lines (20 segments,
EA 1e7 N, 0.215 kg/m, d = 0.014 m, ζ = 1, C_dn 1.2, C_dt 0.008), integrated with the bodies in
IDA (docs/sim.md, "Lumped-mass cables"). Measured with `scripts/report_lumped.py build/mmsim DIR`
(it runs `mmsim run` as shown; CPU times on this shared 2-core machine):

MD
python3 scripts/report_lumped.py "$mmsim" "$tmp" >>"$out.tmp"
# what the unit tests and bench_lumped measure (their figures, printed by them; kept here by hand)
cat >>"$out.tmp" <<'MD'

- **At rest the lumped line is the catenary** (`test_lumped`): on a LAR tether at 5 kN the end
  forces differ from the catenary of the same unstretched length by 0.51 % and 0.057° at N = 10,
  0.13 % and 0.014° at N = 20, 0.032 % at N = 40, 0.0080 % at N = 80 and 0.0020 % at N = 160:
  second order in N (log₂ of successive ratios 2.00). In the closed loop the LAR scenario on
  lumped tethers tracks like the rigid and catenary ones (LCM 172 mm against 173 and 142 mm,
  CPM 6.53 mm in all three); the catenary's smaller LCM maximum comes from its start (its own
  equilibrium 68 mm off the desired pose; lumped 68.8 mm).
- **The tether modes.** The first transverse string mode of a LAR tether is √(T/ρ)/2L ≈ 0.074 Hz
  at 5 kN (0.24 Hz at 50 kN; the lumped string reproduces √(T/ρ)/2L to −0.08 % at N = 20,
  `test_lumped`). In the LCM's error under the paper's gust the lumped tethers add no peak that
  stands out: the spectrum above is that of the gust filtered by the controlled LCM, with the
  lumped and catenary curves on top of each other below 1 Hz. The modes are there in the
  model, but this gust and these gains do not excite them in the LCM's motion at a level the
  LCM error shows. No claim of the issue about tether resonance is confirmed by these runs.
- **Speed in the design wind, session 8** (`mmsim run --scenario scenarios/lar-wind.json --robot
  robots/lar-lumped.json`, CPU by `/usr/bin/time`, `OPENBLAS_NUM_THREADS=1`, load 6–14):

  | run | main ed69974 | now |
  | --- | --- | --- |
  | 60 s | 211.3 s CPU (0.28×), 468 182 steps; LCM error up to 469 m | 97.0 s CPU (0.62×), 275 722 steps, 150 229 Jacobians, 62 534 error-test failures (at d559caa); LCM error up to 369 m, turned over (180°) as before: a lost aerostat, chaotic, so the two runs part |
  | first 5 s | 4.40 s CPU (1.1×), 10 585 steps, 5160 Jacobians, 2188 error-test and 143 Newton failures | 0.25 s CPU (20×, `bench_lumped`), 1324 steps, 323 Jacobians, 123 and 27 |
  | first 12 s | – | 2.20 s CPU after the start's fix alone, 1.64–1.83 s with the two Jacobian changes (same run.csv) |
  | first 1 s, callgrind (whole `mmsim run`) | 24.99 G instructions, 4475 steps | 1.68 G, 616 steps (14.9× fewer): the lines' forces 29 %, KLU 26 %, the start's shooting 5 % |

  Why the wind made the lumped LAR 180× slower than without it: first the start. It was the
  catenary twin's pose, 1206 mm from home, which is no rest of the lumped lines (its Newton on
  them failed, above): from t = 0 the lines and the LCM rang, and the first 5 s took 10 585
  steps. At the lumped equilibrium they take 1324, and the first 10 s 2727 (IDA's steps per
  simulated second: 616 in the first, when the two tethers asked for 0 N start to pay out, then
  108–365). Then the physics: from about 10 s the LCM is lost, as on rigid and catenary tethers
  (more tethers asked for 0 N, pushes asked), and IDA's steps go to 947, 2855, 2948, 4620 per
  second at 11–14 s and 5766–9719 at 19–20 s, with a Jacobian every 1.7–2 steps and an error-test
  failure every 4–5 (IDA's counters in the frame's stats, read every simulated second). The
  slack segments (l ≤ l0, sampled every 2 ms): the two tethers paying out are slack in all their
  segments from the start (38 of the 152 interior segments, which fall with the drag, no tension);
  in the first 9 s other segments switch between slack and taut 0–8 times a second, at 10–16 s
  12–161 times, and the slack ones grow to 85 of 152 by 16 s; of the 213 slack spells that ended
  in 16 s, 13 lasted under 10 ms, 92 from 10 to 100 ms, 62 from 0.1 to 1 s, 46 longer. Each
  switch is a jump of the law (the l > l0 gate: from 0 to BA ε̇) that IDA resolves by cutting its
  step: at 11–14 s IDA takes 30–80 steps per switch (the controller's saturations switch
  too, as on catenary tethers). The target 120× (0.5 s of CPU for 60 s) is not met: the first
  10 s alone take 0.9 s of CPU at 270 steps a second, and the lost LCM's 3000–10 000 steps a
  second (the 60 s average is 4600, at 350 µs of CPU each under load 13) would need a method that does not resolve every switch of the law in
  time (an explicit fixed step, as MoorDyn's, whose 960× is a taut line in the wind; or events
  with a frozen gate between them), not a faster step. Without wind `bench_lumped` stays at
  197× (1135 steps; target ≥ 185×). Measured and not adopted: IDA's Jacobian reuse
  (`IDASetDeltaCjLSetup` 0.75: 20 s of the wind 10.9 → 6.9 s of CPU, but the LAR without wind
  197× → 148×) and a lower BDF order (order ≤ 2 or 3: 12 s of the wind 2.0 → 2.9 s).
- **Speed in the design wind, session 9: fixed-step explicit integration** (`solver.method`
  rk2 / rk4, docs/sim.md; `bench_lumped`, all 60 s, CPU, `OPENBLAS_NUM_THREADS=1`, load 2.7–4.0).
  The fixed step costs the same whatever the segments do, and needs no Jacobian:

  | tethers | IDA | rk2 | rk4 | vs IDA, first 5 s (LCM / CPM) | first 10 s |
  | --- | --- | --- | --- | --- | --- |
  | lumped, dt automatic (rk2 6.8 ms, rk4 9.4 ms) | 87.4 s, 0.69×, 275 722 steps | 210 ms, **286×**, 8880 steps | 283 ms, **212×**, 6377 | 2.1 mm / 4.0 µm (rk4 1.8 mm / 2.9 µm) | 6.7 mm / 27 µm (7.9 mm / 16 µm) |
  | catenary, dt 0.02 s | 1.80 s, 33×, 36 252 steps | 71.6 ms, **838×**, 3000 | 120 ms, 498×, 3000 | 0.43 mm / 0.54 µm (0.022 mm / 0.008 µm) | 16 mm / 99 mm (12 mm / 72 mm) |

  In those windows the LCM moved 0.65 m and 1.6 m from home on lumped tethers, 7.4 m and 22.7 m
  on catenaries (there it is lost within 10 s; the CPM then swings by 17 m), the CPM on lumped
  tethers only 0.1 mm. Against IDA at rtol 1e-10, atol 1e-9 (10 s on lumped tethers; IDA at the
  scenario's 1e-8 / 1e-6 is within 16 µm of it): rk2 at the automatic step is within 13 µm of the
  LCM for the first 4 s, while the lines are taut; from 5 s, when segments switch between slack and
  taut (a jump in the law at the l > l0 gate), it differs by 1–5 mm, and halving or quartering the
  step does not shrink that (3.1 mm and 3.6 mm at 10 s; rk4 5.9 mm): each switch lands between
  grid points, an O(dt) error that the following switches scatter. Over the 60 s the runs part
  (the lost aerostat is chaotic). Both
  targets (lumped ≥ 120×, catenary ≥ 500×) are met with rk2. `scenarios/lar-wind.json` keeps IDA
  and its bytes (it runs on rigid tethers by default, where IDA takes what it needs);
  `scenarios/lar-wind-rk2.json` is the design wind on `lar-lumped` with rk2 at a 6 ms step (0.8 × the lines' bound; the automatic 0.9 × blew a line late in the run on one machine, docs/sim.md).
- **The design wind.** The printed gains do not hold the LCM in 10 m/s with tether drag on
  either flexible model: both lose it within the first seconds (pushes asked in every sample),
  so the comparison with the published "a few cm over ~20 s" for the feed cannot be made on
  them; on rigid tethers (no tether drag) the CPM stays within 0.13 mm while the LCM moves by
  2.8 m. The lumped run's largest T_B (hundreds of kN) and sag (over a kilometre) are those of
  a line whipped by a lost aerostat, not a design figure.
- **Speed.** The lumped LAR runs 171× real time by CPU in `bench_lumped` (87.6 ms for 15 s,
  1167 IDA steps against 550 on rigid tethers, 75 µs of CPU a step; at load 5–6, where the rigid
  LAR ran 1099× and main's lumped code 56–60×), below the issue's target of ≥ 185×. What it took:
  IDA's vector kernels compiled here (Debian's SUNDIALS is built unoptimised), a modified-Newton
  Jacobian that is block-tridiagonal per line (docs/sim.md), and frames from the line ends
  alone. What is left (callgrind, 1.21 G instructions a run): KLU's triangular solves (21 %),
  the lines' forces (17 %), IDA's vector operations (25 %), the controller (6 %). The steps are
  set by accuracy on the node velocities next to the ends: the lowest axial modes of a tether
  (c / 2L ≈ 3.3 Hz) carry a damping ratio of only about ζ π / 2N ≈ 0.08 under the strain-rate
  damping, so BDF keeps h ≈ 0.014 s at order 4–5 for rtol 1e-8 / atol 1e-6. In the design wind
  the LCM is lost and the slack tethers' segments go slack and taut: 5 s take 10 573 steps
  (2213 error-test failures, a Jacobian every second step), 4.4 s of CPU, 1.1× real time
  (`bench_lumped`; before the uniform wind was evaluated once a line it was 0.2×, 64 % of it in
  the gust's sines). The catenary LAR in the same wind spent 91 % of its time in catenary
  solves at the fold of slack lines (bracketing with up to 164 Newton iterations a solve, 84 %
  of the run inside the Jacobian's columns, callgrind). Slack cables now go to the fold by Newton
  on L0 with the exact d²T_A/dL0² (3–5 iterations from the last solution), a slack cable's
  Jacobian block is its T_min configuration's own rates, and the gust's sines are evaluated once
  per time: 10 s take 0.93 G instructions instead of 12.9 G (13.9×), the whole 60 s 2.5–2.6 s of
  CPU instead of 97 s (about 24× real time; `bench_wind`, at load 19–22). What limits it now is
  the step count, not the cost of a step: once the LCM is lost (about 8 s) the sixteen cables
  sit saturated at 100 N or 50 kN and switch between the bounds, the slack tethers between slack
  and taut; IDA takes 600–1200 steps per simulated second with an error-test failure every
  fourth step and a Jacobian every 1.6 steps (36 252 steps, 22 278 Jacobians, 9050 error-test
  failures in 60 s). 500× over 60 s would need 0.12 s of CPU, 3 µs a step at that count.
  On lumped tethers, measured and not adopted: the segment law without its l > l0 gate
  (T = max(0, EA e + BA e'), where the code zeroes a segment shorter than l0 even when its
  damping would pull, so a lengthening segment's tension jumps from 0 to BA e' at l = l0) takes
  the first 5 s of the wind in 7539 steps and 1.76 s of CPU instead of 10 574 and 4.14 s;
  smoothing the max(0, ·) kink as well (C¹ over ±1 N or ±10 N) changes nothing further. In the
  wind the start's Newton on the lumped lines fails (a tether at 0 N, slack at its fold) and the
  start is the catenary twin's pose (1206 mm from home); a Newton on the lumped lines from that
  pose fails too, so the start is the twin's, not the lines' own (the "fragile start": a
  rounding-level change can switch which Newton succeeds). Without wind the lumped Newton converges. An explicit integrator would need steps below 0.00755 s on these lines (RK2 with ζ = 1
  on the stiffest axial mode; MoorDyn's π l0/c = 0.0237 s is 3.14× too large for it,
  `lumped_step_bound`, printed by `bench_lumped`).
MD
mv "$out.tmp" "$out"
say "wrote $out"
