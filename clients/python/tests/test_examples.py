"""The three examples of clients/python/examples, run as a user runs them, against the real
server and binary."""
from __future__ import annotations

import os
import pathlib
import subprocess
import sys

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


def example(name: str, *args: str) -> str:
    p = subprocess.run([sys.executable, str(EXAMPLES / name), *args], capture_output=True, text=True,
                       timeout=300, env=dict(os.environ, PYTHONDONTWRITEBYTECODE="1"))
    assert p.returncode == 0, p.stderr[-2000:]
    return p.stdout


def test_lar_study(server, tmp_path: pathlib.Path) -> None:
    out = example("lar_study.py", "--url", server.url, "--out", str(tmp_path), "--seconds", "5")
    assert "100 frames to t = 5.00 s" in out, out
    lines = (tmp_path / "lar.csv").read_text().splitlines()
    assert len(lines) == 101 and "bodies[CPM].err_mm" in lines[0].split(",")
    svg = (tmp_path / "lar_errors.svg").read_text()
    assert svg.count("<polyline") == 2


def test_gain_study(root: pathlib.Path, tmp_path: pathlib.Path) -> None:
    csv = tmp_path / "g.csv"
    out = example("gain_study.py", "--scenario", str(root / "scenarios" / "paper.json"), "--duration", "2",
                  "--kp", "5e4", "4e5", "--out", str(csv))
    lines = csv.read_text().splitlines()
    assert len(lines) == 3 and "2 runs" in out
    errs = [float(ln.split(",")[1]) for ln in lines[1:]]
    assert errs[1] < errs[0]                      # a stiffer micro stage tracks better


def test_live_monitor(server) -> None:
    out = example("live_monitor.py", "--url", server.url, "--frames", "40", "--rate", "60")
    assert "40 frames" in out and "monitoring room main" in out, out
