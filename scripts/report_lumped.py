"""The lumped-mass tether section of docs/findings.md (issue 22): the LAR on rigid, catenary and
lumped tethers (robots/lar-spatial.json, lar-catenary.json, lar-lumped.json) side by side, from
real runs of mmsim: the LAR scenario held for 60 s (scenarios/lar-spatial.json, --duration 60)
and the 10 m/s design wind (scenarios/lar-wind.json, its first WIND_S s): LCM and CPM errors,
tensions at both ends, sag, and the spectrum of the LCM's error on both flexible models
(docs/figures/lumped_lcm_spectrum.svg: the tether modes). Prints markdown.
usage: report_lumped.py MMSIM TMPDIR [FIGDIR]"""
import csv
import json
import math
import os
import subprocess
import sys
import time

import numpy as np

mmsim, tmp = sys.argv[1], sys.argv[2]
figdir = sys.argv[3] if len(sys.argv) > 3 else "docs/figures"
WIND_S = 20
ROBOTS = [("rigid", "robots/lar-spatial.json"), ("catenary", "robots/lar-catenary.json"), ("lumped", "robots/lar-lumped.json")]


def run(name, *args):
    out = os.path.join(tmp, name)
    c0 = time.process_time()
    t0 = os.times()
    p = subprocess.run([mmsim, "run", "--out", out] + list(args), capture_output=True, text=True)
    t1 = os.times()
    cpu = (t1.children_user + t1.children_system) - (t0.children_user + t0.children_system)
    del c0
    if p.returncode:
        return None, None, cpu, p.stderr.strip()
    return json.load(open(os.path.join(out, "summary.json"))), list(csv.DictReader(open(os.path.join(out, "run.csv")))), cpu, ""


def g(v, d=3):
    return "–" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.{d}g}"


def lcm_err_x(rows):
    return np.array([float(r["LCM.x_d_m"]) - float(r["LCM.x_m"]) for r in rows]) * 1e3


def spectrum(t, e):
    e = e - np.polyval(np.polyfit(t, e, 1), t)
    w = np.hanning(len(e))
    a = np.abs(np.fft.rfft(e * w)) * 2 / w.sum()
    f = np.fft.rfftfreq(len(e), t[1] - t[0])
    return f, a


def svg(series, path, fmax=2.0):
    W, H, L, B = 720, 360, 70, 40
    amax = max(a[(f > 0.01) & (f <= fmax)].max() for _, f, a, _ in series)
    lo, hi = math.log10(amax) - 4, math.log10(amax) * 1.0 + 0.2
    X = lambda f: L + (W - L - 20) * f / fmax
    Y = lambda a: H - B - (H - B - 30) * (math.log10(max(a, 10 ** lo)) - lo) / (hi - lo)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
           f'<rect width="{W}" height="{H}" fill="white"/>',
           f'<text x="{W / 2}" y="18" text-anchor="middle">LAR, scenario held 60 s: spectrum of the LCM x error (Hann, amplitude)</text>',
           f'<line x1="{L}" y1="{H - B}" x2="{W - 20}" y2="{H - B}" stroke="black"/><line x1="{L}" y1="{H - B}" x2="{L}" y2="30" stroke="black"/>']
    for k in range(0, 5):
        fx = fmax * k / 4
        out.append(f'<text x="{X(fx)}" y="{H - B + 16}" text-anchor="middle">{fx:.2f}</text>')
    for e in range(math.ceil(lo), math.floor(hi) + 1):
        out.append(f'<text x="{L - 6}" y="{Y(10 ** e) + 4}" text-anchor="end">1e{e}</text>')
        out.append(f'<line x1="{L}" y1="{Y(10 ** e)}" x2="{W - 20}" y2="{Y(10 ** e)}" stroke="#ddd"/>')
    out.append(f'<text x="{W / 2}" y="{H - 6}" text-anchor="middle">f (Hz)</text>')
    out.append(f'<text x="16" y="{H / 2}" transform="rotate(-90 16 {H / 2})" text-anchor="middle">amplitude (mm)</text>')
    for i, (name, f, a, colour) in enumerate(series):
        m = (f > 0) & (f <= fmax)
        pts = " ".join(f"{X(x):.1f},{Y(y):.1f}" for x, y in zip(f[m], a[m]))
        out.append(f'<polyline fill="none" stroke="{colour}" stroke-width="1.3" points="{pts}"/>')
        out.append(f'<text x="{W - 150}" y="{45 + 16 * i}" fill="{colour}">{name}</text>')
    out.append("</svg>")
    open(path, "w").write("\n".join(out) + "\n")


def peaks(f, a, ref, lo=0.05, hi=2.0, n=4):
    """the n largest local maxima of a in (lo, hi] where a exceeds ref by 3x"""
    out = []
    for k in range(1, len(a) - 1):
        if lo < f[k] <= hi and a[k] > a[k - 1] and a[k] >= a[k + 1] and a[k] > 3 * ref[k]:
            out.append((a[k], f[k]))
    return sorted(out, reverse=True)[:n]


def main():
    w = print
    res = {}
    for name, robot in ROBOTS:
        res[name] = run(f"hold-{name}", "--scenario", "scenarios/lar-spatial.json", "--robot", robot, "--duration", "60")
    w("### The LAR scenario on rigid, catenary and lumped tethers (60 s)\n")
    w("`mmsim run --scenario scenarios/lar-spatial.json --robot FILE --duration 60` (the LCM's 10 m move, then held "
      "with the paper's gust):\n")
    w("| tethers | LCM error max / RMS (mm) | CPM error max (mm) | LCM tether T_A min–max (N) | T_B max (N) | sag max (m) | "
      "IDA steps | CPU (s) |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for name, _ in ROBOTS:
        s, rows, cpu, err = res[name]
        if s is None:
            w(f"| {name} | failed: {err} | | | | | | |")
            continue
        ta = [float(r[f"tau{k}_N"]) for r in rows for k in range(8)]
        c = s.get("cables", {})
        w(f"| {name} | {g(s['macro']['pos_err_max_mm'], 4)} / {g(s['macro']['pos_err_rms_mm'], 4)} | "
          f"{g(s['micro']['pos_err_max_mm'], 3)} | {min(ta):.0f}–{max(ta):.0f} | {g(c.get('T_B_max_N'), 5)} | "
          f"{g(c.get('sag_max_m'), 3)} | {s['solver']['steps']} | {cpu:.2f} |")
    specs = {}
    for name, colour in (("rigid", "#888888"), ("catenary", "#1f77b4"), ("lumped", "#d62728")):
        s, rows, _, _ = res[name]
        if s is None:
            continue
        t = np.array([float(r["t_s"]) for r in rows])
        m = t >= 15.0   # the hold after the move
        f, a = spectrum(t[m], lcm_err_x(rows)[m])
        specs[name] = (f, a, colour)
    os.makedirs(figdir, exist_ok=True)
    svg([(k, v[0], v[1], v[2]) for k, v in specs.items()], os.path.join(figdir, "lumped_lcm_spectrum.svg"))
    if "lumped" in specs and "catenary" in specs:
        f, a, _ = specs["lumped"]
        pk = peaks(f, a, specs["catenary"][1])
        w("\nSpectrum of the LCM's x error over the 45 s hold (Hann window, resolution "
          f"{f[1]:.3f} Hz; `docs/figures/lumped_lcm_spectrum.svg`): the lumped tethers' peaks that stand 3× above the "
          "catenary's at the same frequency: " +
          (", ".join(f"{fr:.3f} Hz ({amp:.3g} mm against {specs['catenary'][1][np.searchsorted(f, fr)]:.3g})" for amp, fr in pk)
           if pk else "none") + ".\n")
        w("![LCM error spectrum](figures/lumped_lcm_spectrum.svg)\n")
    w("### The 10 m/s design wind (scenarios/lar-wind.json)\n")
    w(f"`mmsim run --scenario scenarios/lar-wind.json --robot FILE --duration {WIND_S}`:\n")
    w("| tethers | status | LCM error max (mm) | CPM error max (mm) | LCM tether T_A min–max (N) | T_B max (N) | sag max (m) | "
      "push fraction | CPU (s) |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for name, robot in ROBOTS:
        s, rows, cpu, err = run(f"wind-{name}", "--scenario", "scenarios/lar-wind.json", "--robot", robot, "--duration", str(WIND_S))
        if s is None:
            w(f"| {name} | failed: {err} | | | | | | | {cpu:.1f} |")
            continue
        ta = [float(r[f"tau{k}_N"]) for r in rows for k in range(8)]
        c = s.get("cables", {})
        w(f"| {name} | {s['status']} | {g(s['macro']['pos_err_max_mm'], 4)} | {g(s['micro']['pos_err_max_mm'], 3)} | "
          f"{min(ta):.0f}–{max(ta):.0f} | {g(c.get('T_B_max_N'), 5)} | {g(c.get('sag_max_m'), 3)} | "
          f"{g(s['push_fraction'], 2)} | {cpu:.1f} |")


if __name__ == "__main__":
    main()
