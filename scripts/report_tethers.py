"""The tether section of docs/findings.md (issue 21): the LAR on rigid rods (robots/lar-spatial.json)
beside the LAR on elastic catenaries (robots/lar-catenary.json), from real runs of mmsim: per-tether
tensions at both ends, end-force angles and sag at home, the LCM's 6x6 stiffness at home, and the
closed loop with the unchanged controller. Called by scripts/report.sh; prints markdown.
usage: report_tethers.py MMSIM TMPDIR"""
import csv
import json
import math
import os
import subprocess
import sys

mmsim, tmp = sys.argv[1], sys.argv[2]
G = 9.81


def run(name, *args):
    out = os.path.join(tmp, name)
    p = subprocess.run([mmsim, "run", "--out", out] + list(args), capture_output=True, text=True)
    if p.returncode:
        sys.exit(f"report_tethers: mmsim run {' '.join(args)} failed: {p.stderr}")
    return json.load(open(os.path.join(out, "summary.json"))), list(csv.DictReader(open(os.path.join(out, "run.csv"))))


def model(robot, state):
    path = os.path.join(tmp, "tether-state.json")
    json.dump(state, open(path, "w"))
    p = subprocess.run([mmsim, "model", "--robot", robot, "--state", path], capture_output=True, text=True)
    if p.returncode:
        sys.exit(f"report_tethers: mmsim model failed: {p.stderr}")
    return json.loads(p.stdout)


def g(v, d=3):
    return "n/a" if v is None else ("0" if v == 0 else f"{v:.{d}g}")


def sub(a, b): return [x - y for x, y in zip(a, b)]
def dot(a, b): return sum(x * y for x, y in zip(a, b))
def norm(a): return math.sqrt(dot(a, a))
def scale(a, s): return [x * s for x in a]
def cross(a, b): return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
def angle(u, v): return math.degrees(math.acos(max(-1.0, min(1.0, dot(u, v) / (norm(u) * norm(v))))))
def skew(r): return [[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]]
def mm(A, B): return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def stiffness6(cables, p):
    """K = -d(wrench on the body)/d(pose) from per-cable point stiffness dF/dB at B and force F"""
    K = [[0.0] * 6 for _ in range(6)]
    for Kp, F, B in cables:
        r = sub(B, p)
        R, Fx = skew(r), skew(F)
        blocks = [[Kp, [[-x for x in row] for row in mm(Kp, R)]],
                  [mm(R, Kp), [[a + b for a, b in zip(r1, r2)] for r1, r2 in
                               zip([[-x for x in row] for row in mm(mm(R, Kp), R)], mm(Fx, R))]]]
        for bi in range(2):
            for bj in range(2):
                for i in range(3):
                    for j in range(3):
                        K[3 * bi + i][3 * bj + j] -= blocks[bi][bj][i][j]
    return K


rigid_sum, rigid_rows = run("tether_rigid", "--scenario", "scenarios/lar-spatial.json")
cat_sum, cat_rows = run("tether_cat", "--scenario", "scenarios/lar-catenary.json")
# without the gust: what the tethers alone do to the start and the errors
for name in ("spatial", "catenary"):
    sc = json.load(open(f"scenarios/lar-{name}.json"))
    sc["robot"] = os.path.abspath(f"robots/lar-{name}.json")
    sc["name"] = f"lar-{name}-nodist"
    sc["disturbances"] = []
    json.dump(sc, open(os.path.join(tmp, f"lar-{name}-nodist.json"), "w"))
rigid_nd, _ = run("tether_rigid_nd", "--scenario", os.path.join(tmp, "lar-spatial-nodist.json"))
cat_nd, _ = run("tether_cat_nd", "--scenario", os.path.join(tmp, "lar-catenary-nodist.json"))
robot = json.load(open("robots/lar-catenary.json"))
n_t = sum(1 for c in robot["cables"] if c.get("model") == "catenary")
# home: the desired pose of t = 0 and the rigid controller's tensions there (row 0 of the rigid run)
tau = [float(rigid_rows[0][f"tau{i}_N"]) for i in range(len(robot["cables"]))]
home = [b["position"] for b in robot["bodies"]]
state = {"bodies": [{"p": p, "q": [1, 0, 0, 0]} for p in home], "tau": tau}
cat = model("robots/lar-catenary.json", state)["cables"]
EA = robot["cables"][0]["EA"]
rows, rigid6, elastic6, cat6 = [], [], [], []
for i in range(n_t):
    c, rho = cat[i], robot["cables"][i]["density"]
    d = sub(c["B"], c["A"])
    L = norm(d)
    S = scale(d, 1 / L)
    # the rigid rod of spatial_dyn.c at rest: fB = S (S.G + tau) + P G / 2, G = -m g
    Gv = [0, 0, rho * L * G]
    GS = dot(Gv, S)
    fB = [S[k] * (GS + tau[i]) + 0.5 * (Gv[k] - GS * S[k]) for k in range(3)]
    fA = [-tau[i] * S[k] + 0.5 * (Gv[k] - GS * S[k]) for k in range(3)]
    rows.append((i, tau[i], norm(fB), angle(fB, S), angle(scale(fA, -1), S), c["T_B"], angle(scale(c["F_B"], -1), S),
                 angle(c["F_A"], S), c["sag"], c["L0"] - L))
    P = [[(a == b) - S[a] * S[b] for b in range(3)] for a in range(3)]
    geo = [[-tau[i] / L * P[a][b] for b in range(3)] for a in range(3)]
    L0 = L / (1 + tau[i] / EA)
    ela = [[-(EA / L0) * S[a] * S[b] - tau[i] / L * P[a][b] for b in range(3)] for a in range(3)]
    F_rod = scale(S, -tau[i])
    rigid6.append((geo, F_rod, c["B"]))
    elastic6.append((ela, F_rod, c["B"]))
    cat6.append((c["K_B"], c["F_B"], c["B"]))
Kr, Ke, Kc = (stiffness6(x, home[0]) for x in (rigid6, elastic6, cat6))

out = []
w = out.append
w("")
w("## Tethers that sag: the LAR on elastic catenaries (issue 21)\n")
w("`robots/lar-catenary.json` is `robots/lar-spatial.json` with the eight LCM tethers as Irvine's elastic")
w(f"catenaries (0.215 kg/m, EA = {g(EA)} N, an assumed ~14 mm fibre rope; the CPM cables stay rigid rods);")
w("`scenarios/lar-catenary.json` is the LAR scenario on it with nothing else changed: the controller still")
w("uses the rigid model (pseudo-inverse of W of straight cables and their static-load feedforward); the")
w("winches are force-controlled (the tension at A is the controller's), the curve and L0 follow. The run")
w("starts at rest at the closed loop's own equilibrium near the start pose (`summary.json` `start`).\n")
w("**At home** (the desired pose of t = 0, the rigid controller's tensions there), per tether "
  "(`mmsim model --robot robots/lar-catenary.json`; the rigid rod's end forces from its law at rest):\n")
w("| tether | T_A (N) | rigid: T_B (N) | rigid: angle at B / A (deg) | catenary: T_B (N) | catenary: angle at B / A (deg) | sag (m) | L0 − chord (m) |")
w("| --- | --- | --- | --- | --- | --- | --- | --- |")
for i, tA, tBr, aBr, aAr, tBc, aBc, aAc, sag, dl in rows:
    w(f"| {i} | {g(tA, 5)} | {g(tBr, 5)} | {g(aBr, 3)} / {g(aAr, 3)} | {g(tBc, 5)} | {g(aBc, 3)} / {g(aAc, 3)} | {g(sag, 3)} | {g(dl, 3)} |")
w("")
dA = max(abs(r[7] - r[4]) for r in rows)
dB = max(abs(r[6] - r[3]) for r in rows)
dT = max(abs(r[5] - r[2]) / r[2] for r in rows)
w(f"Both models tilt the end forces off the chord by about the same: the rigid rod carries its weight by a")
w(f"transverse share P G/2 at each end (spatial_dyn.c), the catenary by its curve; the angles differ by at most")
w(f"{g(dB, 2)}° at B and {g(dA, 2)}° at A, and the tensions at B by {g(100 * dT, 2)} %. What the rod cannot have is the")
w(f"sag ({g(min(r[8] for r in rows), 3)} m here, the cable {g(min(r[9] for r in rows), 3)} m longer than its chord) and the softness it brings.\n")
names = ["x", "y", "z", "rx", "ry", "rz"]
w("**The LCM's stiffness at home** (6×6, K = −∂(tether wrench)/∂(pose), the eight tethers only, winches")
w("locked at fixed unstretched length; N/m and N·m/rad; diagonal):\n")
w("| model | " + " | ".join(f"K_{n}" for n in names) + " |")
w("| --- | " + " | ".join("---" for _ in names) + " |")
w("| rigid rod at fixed tension (geometric only; the axis is the winch's) | " + " | ".join(g(Kr[k][k], 4) for k in range(6)) + " |")
w(f"| straight elastic cable, EA = {g(EA)} N | " + " | ".join(g(Ke[k][k], 4) for k in range(6)) + " |")
w("| elastic catenary (K_B at fixed L0) | " + " | ".join(g(Kc[k][k], 4) for k in range(6)) + " |")
w("| straight elastic / catenary | " + " | ".join(g(Ke[k][k] / Kc[k][k], 3) if Kc[k][k] else "n/a" for k in range(6)) + " |")
w("")
R, C = rigid_sum, cat_sum
w("**The closed loop with the unchanged controller** (`mmsim run --scenario scenarios/lar-spatial.json` and "
  "`scenarios/lar-catenary.json`):\n")
w("| figure | rigid rods | catenaries |")
w("| --- | --- | --- |")
for label, k in [("LCM position error max (mm)", ("macro", "pos_err_max_mm")), ("LCM position error rms (mm)", ("macro", "pos_err_rms_mm")),
                 ("LCM position error at 15 s (mm)", ("macro", "pos_err_final_mm")), ("LCM rotation error max (deg)", ("macro", "rot_err_max_deg")),
                 ("CPM position error max (mm)", ("micro", "pos_err_max_mm")), ("CPM rotation error max (deg)", ("micro", "rot_err_max_deg")),
                 ("improvement ratio", ("improvement_ratio",)), ("lowest tether tension T_A (N)", ("macro", "tau_min_N")),
                 ("highest tether tension T_A (N)", ("macro", "tau_peak_N")), ("IDA steps", ("solver", "steps"))]:
    a, b = R, C
    for part in k:
        a, b = a[part], b[part]
    w(f"| {label} | {g(a, 4)} | {g(b, 4)} |")
w(f"| highest tension at the aerostat end T_B (N) | – | {g(C['cables']['T_B_max_N'], 4)} |")
w(f"| largest sag (m) | 0 | {g(C['cables']['sag_max_m'], 3)} |")
w(f"| fraction of samples with a slack tether | – | {g(C['cables']['slack_fraction'])} |")
w(f"| start: LCM / CPM offset from the desired pose (mm) | 0 / 0 | {g(C['start']['offset_mm'][0], 3)} / {g(C['start']['offset_mm'][1], 2)} |")
w(f"| Newton iterations of a catenary solve, at most | – | {C['cables']['newton_iterations_max']} |")
w(f"| without the gust: LCM error max / at 15 s (mm) | {g(rigid_nd['macro']['pos_err_max_mm'], 4)} / {g(rigid_nd['macro']['pos_err_final_mm'], 3)} | "
  f"{g(cat_nd['macro']['pos_err_max_mm'], 4)} / {g(cat_nd['macro']['pos_err_final_mm'], 3)} |")
w(f"| without the gust: start offset of the LCM (mm) | 0 | {g(cat_nd['start']['offset_mm'][0], 3)} |")
w("")
mr, mc = R["macro"], C["macro"]
better = mc["pos_err_max_mm"] < mr["pos_err_max_mm"]
w(f"**Is 173 mm better or worse with real tethers?** With the unchanged controller the LCM's largest error is")
w(f"{g(mc['pos_err_max_mm'], 4)} mm on catenaries against {g(mr['pos_err_max_mm'], 4)} mm on rigid rods ({'smaller' if better else 'larger'}; rms")
w(f"{g(mc['pos_err_rms_mm'], 4)} against {g(mr['pos_err_rms_mm'], 4)} mm), and its error at 15 s is {g(mc['pos_err_final_mm'], 4)} against")
w(f"{g(mr['pos_err_final_mm'], 4)} mm. The two runs do not start alike: the rigid run starts on the trajectory, the catenary")
w(f"run at its own equilibrium {g(C['start']['offset_mm'][0], 3)} mm off it (the gust's mean of t = 0 and the tethers' forces")
w(f"balanced by the PD; without the gust the offset is {g(cat_nd['start']['offset_mm'][0], 3)} mm: the sagging tethers alone move the LCM that")
w("little at K_P = 1.25e4 N/m), so the catenary run carries no start transient and the largest errors are not a like-for-like")
w("comparison; the errors at 15 s, when both hold the end pose against the gust, are. The winches are")
w("force-controlled, so the tethers' softness (the 6×6 table) does not enter the loop directly: what changes is")
w("the wrench the tensions give, and at these tensions the catenary's end forces are close to the rigid rod's.")
m_rod = 0.215 * sum(r[9] + norm(sub(cat[r[0]]["B"], cat[r[0]]["A"])) for r in rows) / len(rows)
w(f"Without the gust the difference is plain: the LCM ends {g(cat_nd['macro']['pos_err_final_mm'], 3)} mm off its target on catenaries")
w(f"against {g(rigid_nd['macro']['pos_err_final_mm'], 2)} mm on rods (the rigid static-load feedforward misjudges the sagging tethers'")
w(f"pull, and the PD holds the difference), and its largest error, the lag of the move, is {g(cat_nd['macro']['pos_err_max_mm'], 4)} against")
w(f"{g(rigid_nd['macro']['pos_err_max_mm'], 4)} mm. The quasi-static catenary has no inertia of its own, while each rigid rod of")
w(f"{g(m_rod, 3)} kg drags a third to a half of its mass along with the LCM's 2500 kg across the chord (spatial_dyn.c,")
w("m (S Sᵀ/2 + P/3) at B): that is the likely cause of the smaller lag, not a gain in stiffness (not isolated by a run here).")
same = abs(C["micro"]["pos_err_max_mm"] - R["micro"]["pos_err_max_mm"]) < 1e-3 * R["micro"]["pos_err_max_mm"]
w(f"The CPM on its rigid cables: {g(C['micro']['pos_err_max_mm'], 4)} against {g(R['micro']['pos_err_max_mm'], 4)} mm"
  f"{' (the same to 0.1 %)' if same else ''}; the improvement ratio follows the LCM.\n")
print("\n".join(out))
