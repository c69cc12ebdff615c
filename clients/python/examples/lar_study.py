"""A lock-step study of the spatial LAR: a gust on the LCM from t = 2 s, the CPM's gains
doubled at t = 4 s; every frame recorded, written as CSV, and the bodies' errors drawn as SVG.

    python3 lar_study.py --url ws://127.0.0.1:8080/ws --out lar-out
"""
from __future__ import annotations

import argparse
import os
import sys
from typing import List, Sequence, Tuple

from mmsim_client import BlockingClient, MmsimError, Recorder

KP_CPM = [5e4, 5e4, 5e4, 2e5, 2e5, 2e5]
KD_CPM = [1e4, 1e4, 1e4, 4e4, 4e4, 4e4]


def gust(c: BlockingClient) -> None:
    """A gust on the LCM as a full wrench (x, y, z, about x, y, z); a server that takes only
    [fx, fy, mz] in 3-D (before issue 20) gets that form."""
    try:
        c.disturbance("LCM", "gust", mean=[400, 0, 0, 0, 0, 0], sigma=[150, 150, 0, 0, 0, 0], f_c_hz=0.1, seed=3)
    except MmsimError as e:
        if e.field not in ("mean", "target"):
            raise
        c.disturbance("macro", "gust", mean=[400, 0, 0], sigma=[150, 150, 0], f_c_hz=0.1, seed=3)


def svg(path: str, t: Sequence[float], series: List[Tuple[str, Sequence[float]]]) -> None:
    """A line plot of series against t (one y axis, mm)."""
    w, h, m = 640, 320, 50
    ys = [y for _, s in series for y in s]
    lo, hi = min(ys), max(ys)
    hi = hi if hi > lo else lo + 1
    def px(x: float) -> float: return m + (x - t[0]) / ((t[-1] - t[0]) or 1) * (w - 2 * m)
    def py(y: float) -> float: return h - m - (y - lo) / (hi - lo) * (h - 2 * m)
    colours = ["#0072B2", "#D55E00", "#009E73"]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
           f'<rect x="{m}" y="{m}" width="{w - 2 * m}" height="{h - 2 * m}" fill="none" stroke="#888"/>',
           f'<text x="{w / 2}" y="{h - 12}" text-anchor="middle">time (s)</text>',
           f'<text x="14" y="{h / 2}" transform="rotate(-90 14 {h / 2})" text-anchor="middle">error (mm)</text>',
           f'<text x="{m - 4}" y="{py(hi) + 4}" text-anchor="end">{hi:.3g}</text>',
           f'<text x="{m - 4}" y="{py(lo) + 4}" text-anchor="end">{lo:.3g}</text>']
    for k, (name, s) in enumerate(series):
        pts = " ".join(f"{px(x):.1f},{py(y):.1f}" for x, y in zip(t, s))
        out.append(f'<polyline fill="none" stroke="{colours[k % 3]}" points="{pts}"/>')
        out.append(f'<text x="{m + 8}" y="{m + 16 + 14 * k}" fill="{colours[k % 3]}">{name}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main(argv: Sequence[str] = sys.argv[1:]) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--url", default="ws://127.0.0.1:8080/ws")
    p.add_argument("--out", default="lar-out")
    p.add_argument("--seconds", type=float, default=6.0)
    p.add_argument("--dt", type=float, default=0.05)
    a = p.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    rec = Recorder()
    with BlockingClient(a.url) as c:
        room = c.create_room("lar-spatial", clock="lockstep", name="LAR study", duration=0)
        c.join_room(room)
        n = int(round(a.seconds / a.dt))
        for k in range(n):
            t = (k + 1) * a.dt
            if abs(t - 2.0) < a.dt / 2:
                gust(c)
            if abs(t - 4.0) < a.dt / 2:
                c.set_gains("CPM", [2 * g for g in KP_CPM], [2 * g for g in KD_CPM])
            rec.add(c.step(dt=a.dt))
        c.close_room(room)
    csv_path = os.path.join(a.out, "lar.csv")
    rec.to_csv(csv_path)
    t = rec["t"]
    svg(os.path.join(a.out, "lar_errors.svg"), t,
        [("LCM |e| (mm)", rec["bodies[LCM].err_mm"]), ("CPM |e| (mm)", rec["bodies[CPM].err_mm"])])
    print(f"LAR: {len(rec)} frames to t = {t[-1]:.2f} s in {csv_path}; "
          f"CPM error max {max(rec['bodies[CPM].err_mm']):.3f} mm, LCM {max(rec['bodies[LCM].err_mm']):.1f} mm")
    return 0


if __name__ == "__main__":
    sys.exit(main())
