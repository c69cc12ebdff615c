"""The two sweep studies of docs/findings.md (issue 13), as Markdown on stdout: the macro gain
map (scenarios/sweeps/gain-map.json, plus the exchanged point) and the wind Monte-Carlo
(scenarios/sweeps/wind-seeds.json and wind-scales.json). Called by scripts/report.sh with the
folders of the sweeps it ran and the summary.json of the paper and exchanged runs; standard
library only (any python3).
usage: report_sweeps.py GAIN_DIR SEEDS_DIR SCALES_DIR PAPER_SUMMARY EXCHANGED_SUMMARY"""
import csv
import json
import statistics
import sys


def rows(d):
    with open(f"{d}/sweep.csv") as f:
        return list(csv.DictReader(f))


def num(r, k):
    return float(r[k]) if r[k] != "" else None


def g(v, d=3):
    if v is None:
        return "n/a"
    return "0" if v == 0 else f"{v:.{d}g}"


def quantile(xs, q):
    xs = sorted(xs)
    i = q * (len(xs) - 1)
    lo = int(i)
    return xs[lo] if lo + 1 >= len(xs) else xs[lo] + (i - lo) * (xs[lo + 1] - xs[lo])


def main():
    gain_dir, seeds_dir, scales_dir, paper_f, exch_f = sys.argv[1:6]
    paper, exch = json.load(open(paper_f)), json.load(open(exch_f))
    out = []
    w = out.append

    # ---- 1. the gain map -----------------------------------------------------------------
    G = rows(gain_dir)
    spec = json.load(open(f"{gain_dir}/sweep.json"))
    kps = sorted({float(r["gains.macro.kp"]) for r in G})
    kds = sorted({float(r["gains.macro.kd"]) for r in G})
    cell = {(float(r["gains.macro.kp"]), float(r["gains.macro.kd"])): r for r in G}
    ok = [r for r in G if r["status"] == "ok"]
    w("## Maps: the gains and the wind (`mmsim sweep`)\n")
    w("The improvement ratio of the claims table is one point. The two sweeps below show how it depends")
    w("on the gains and on the gust. They are made with `mmsim sweep` (`docs/sweep.md`); each run is the")
    w("paper scenario with the swept fields changed, through the same code as `mmsim run`.\n")
    w("### Gain map: macro K_P × K_D\n")
    w(f"`mmsim sweep scenarios/sweeps/gain-map.json --out DIR`: {len(kps)} × {len(kds)} macro gains, logspace "
      f"K_P {g(kps[0])}–{g(kps[-1])} N/m × K_D {g(kds[0])}–{g(kds[-1])} N·s/m (the same on x, y and the angle), "
      f"the micro gains and everything else as printed; {len(ok)} of {len(G)} runs ok "
      f"({', '.join(f'{k} {v}' for k, v in spec['counts'].items() if v)}).")
    w("The paper's K_P = 1e6, K_D = 1e8 is the cell in bold (outlined in the figures).\n")

    def table(key, title, digits=3):
        w(f"{title} (rows K_P, columns K_D):\n")
        w("| K_P \\ K_D | " + " | ".join(g(kd, 3) for kd in kds) + " |")
        w("| --- |" + " --- |" * len(kds))
        for kp in reversed(kps):
            cells = []
            for kd in kds:
                r = cell[(kp, kd)]
                v = g(num(r, key), digits) if r["status"] == "ok" else r["status"]
                cells.append(f"**{v}**" if (kp, kd) == (1e6, 1e8) else v)
            w(f"| {g(kp, 3)} | " + " | ".join(cells) + " |")
        w("")
    table("improvement_ratio", "Improvement ratio, macro / micro maximum position error")
    table("macro.pos_err_max_mm", "Macro maximum position error (mm)")
    table("micro.pos_err_max_mm", "Micro maximum position error (mm)")

    ratio = {k: num(r, "improvement_ratio") for k, r in cell.items() if r["status"] == "ok"}
    best = max(ratio, key=ratio.get)
    worst = min(ratio, key=ratio.get)
    at = ratio.get((1e6, 1e8))
    n10 = sum(1 for v in ratio.values() if v >= 10)
    macro = [num(r, "macro.pos_err_max_mm") for r in ok]
    micro = [num(r, "micro.pos_err_max_mm") for r in ok]
    def macro_at(kp, kd):
        r = cell[(kp, kd)]
        return num(r, "macro.pos_err_max_mm") if r["status"] == "ok" else None
    falls_kd = all(macro_at(kp, a) is not None and macro_at(kp, b) is not None and macro_at(kp, b) < macro_at(kp, a)
                   for kp in kps for a, b in zip(kds, kds[1:]))
    falls_kp = all(macro_at(a, kd) is not None and macro_at(b, kd) is not None and macro_at(b, kd) < macro_at(a, kd)
                   for kd in kds for a, b in zip(kps, kps[1:]))
    w(f"At the printed gains the ratio is {g(at)}. Over the map it runs from {g(ratio[worst])} "
      f"(K_P {g(worst[0])}, K_D {g(worst[1])}) to {g(ratio[best])} (K_P {g(best[0])}, K_D {g(best[1])}); "
      f"{n10} of {len(ratio)} cells reach 10×. The macro error spans {g(min(macro))}–{g(max(macro))} mm; it "
      f"{'falls' if falls_kd else 'does not fall monotonically'} as K_D grows (in every row) and "
      f"{'falls' if falls_kp else 'does not fall monotonically'} as K_P grows (in every column).")
    w(f"The micro error stays between {g(min(micro))} and {g(max(micro))} mm ({100 * (max(micro) / min(micro) - 1):.1f} % "
      "apart), since the micro loop and its gains are the same in every cell, so the ratio mostly")
    w("follows the macro error: the better the macro stage tracks, the less the micro stage adds, and the")
    w(f"ratio is at or above 10× only in {n10} of the {len(ratio)} cells. \"10×\" holds for the printed gains and")
    w("softer macro loops, not for the macro–micro structure at any gains.\n")
    xm, xu = exch["macro"]["pos_err_max_mm"], exch["micro"]["pos_err_max_mm"]
    w(f"**The exchanged point** (`scenarios/paper-gains-exchanged.json`: macro K_P 1e8, K_D 1e6, micro 1e7 / 1e5,")
    w(f"outside this map because the micro gains change too): macro {g(xm)} mm, micro {g(xu)} mm, ratio "
      f"{g(exch['improvement_ratio'])}; the printed point has macro {g(paper['macro']['pos_err_max_mm'])} mm, micro "
      f"{g(paper['micro']['pos_err_max_mm'])} mm.\n")
    for key in ("improvement_ratio", "macro.pos_err_max_mm", "micro.pos_err_max_mm"):
        w(f"![gain map: {key}](figures/gain_map_{key}.svg)")
    w("")

    # ---- 2. the wind Monte-Carlo ---------------------------------------------------------
    S = [r for r in rows(seeds_dir) if r["status"] == "ok"]
    all_seeds = rows(seeds_dir)
    rs = [num(r, "improvement_ratio") for r in S]
    ms = [num(r, "macro.pos_err_max_mm") for r in S]
    us = [num(r, "micro.pos_err_max_mm") for r in S]
    w("### Wind Monte-Carlo: does \"10×\" survive other gusts?\n")
    w("The paper's gust is a sum of 20 sines, 0.01–2 Hz, with a von Kármán-like spectrum (corner 0.1 Hz),")
    w("σ = 300 N per axis and a mean of (800, 400) N; its amplitudes are exactly those `gust_synthesize`")
    w("gives for these parameters, with one particular draw of the phases. "
      f"`mmsim sweep scenarios/sweeps/wind-seeds.json` draws {len(all_seeds)} other phase sets (seeds), with the same")
    w(f"spectrum and everything else as printed; {len(S)} of {len(all_seeds)} runs ok.\n")
    w("| over the gusts | min | 5 % | median | 95 % | max | the paper's gust |")
    w("| --- | --- | --- | --- | --- | --- | --- |")
    for name, xs, pv in (("improvement ratio (15 s)", rs, paper["improvement_ratio"]),
                         ("macro max error (mm)", ms, paper["macro"]["pos_err_max_mm"]),
                         ("micro max error (mm)", us, paper["micro"]["pos_err_max_mm"])):
        w(f"| {name} | {g(min(xs))} | {g(quantile(xs, 0.05))} | {g(statistics.median(xs))} | "
          f"{g(quantile(xs, 0.95))} | {g(max(xs))} | {g(pv)} |")
    share = sum(1 for v in rs if v >= 10) / len(rs)
    below = sum(1 for v in rs if v < paper["improvement_ratio"]) / len(rs)
    w("")
    w(f"{100 * share:.0f} % of the gusts give a ratio of 10 or more, and {100 * below:.0f} % give a smaller ratio")
    w("than the paper's gust.\n")
    for key in ("improvement_ratio", "macro.pos_err_max_mm"):
        w(f"![wind Monte-Carlo: {key}](figures/wind_seeds_{key}.svg)")
    w("")
    C = rows(scales_dir)
    w(f"**Wind scales** (`scenarios/sweeps/wind-scales.json`): the gust of wind-seeds.json at half, once and twice")
    w(f"its σ (the mean kept), {len(C) // 3} gusts (seeds) each:\n")
    w("| σ (N) | runs ok | ratio: 5 % / median / 95 % | share ≥ 10× | macro max error median (mm) | micro median (mm) |")
    w("| --- | --- | --- | --- | --- | --- |")
    for sig in sorted({r["disturbances[0].sigma"] for r in C}, key=lambda s: json.loads(s)[0]):
        part = [r for r in C if r["disturbances[0].sigma"] == sig and r["status"] == "ok"]
        pr = [num(r, "improvement_ratio") for r in part]
        w(f"| {json.loads(sig)[0]:g} | {len(part)} | {g(quantile(pr, 0.05))} / {g(statistics.median(pr))} / "
          f"{g(quantile(pr, 0.95))} | {100 * sum(1 for v in pr if v >= 10) / len(pr):.0f} % | "
          f"{g(statistics.median(num(r, 'macro.pos_err_max_mm') for r in part))} | "
          f"{g(statistics.median(num(r, 'micro.pos_err_max_mm') for r in part))} |")
    w("")
    w("![wind scales: improvement ratio](figures/wind_scales_improvement_ratio.svg)\n")
    print("\n".join(out))


main()
