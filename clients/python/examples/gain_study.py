"""A gain study over headless runs: the paper scenario with the micro stage's K_P scaled, each
run by `mmsim run` (no server), the errors and the macro-micro improvement per gain as a table
and a CSV.

    MMSIM=build/mmsim python3 gain_study.py --scenario scenarios/paper.json --out gains.csv
"""
from __future__ import annotations

import argparse
import sys
from typing import Sequence

from mmsim_client import Table, run


def main(argv: Sequence[str] = sys.argv[1:]) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default="scenarios/paper.json")
    p.add_argument("--mmsim", default=None, help="the mmsim binary (default: $MMSIM, then PATH)")
    p.add_argument("--duration", type=float, default=5.0)
    p.add_argument("--out", default="gain_study.csv")
    p.add_argument("--kp", type=float, nargs="+", default=[5e4, 1e5, 2e5, 4e5])
    a = p.parse_args(argv)
    table = Table()
    print(f"{'micro kp':>10} {'micro err max (mm)':>19} {'macro err max (mm)':>19} {'ratio':>7}")
    for kp in a.kp:
        r = run(a.scenario, mmsim=a.mmsim, duration=a.duration, gains={"micro": {"kp": [kp] * 3}})
        s = r.summary
        table.add_row({"micro_kp": kp, "micro_pos_err_max_mm": s["micro"]["pos_err_max_mm"],
                       "macro_pos_err_max_mm": s["macro"]["pos_err_max_mm"],
                       "improvement_ratio": s["improvement_ratio"], "samples": len(r.data)})
        print(f"{kp:10.3g} {s['micro']['pos_err_max_mm']:19.6f} {s['macro']['pos_err_max_mm']:19.6f} "
              f"{s['improvement_ratio']:7.2f}")
        for w in r.warnings:
            print(f"  warning: {w}")
    table.to_csv(a.out)
    print(f"{len(table)} runs in {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
