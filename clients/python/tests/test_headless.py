"""run(), sweep(), tune() and workspace() drive the mmsim binary headless; their summaries and CSVs
come back as tables."""
from __future__ import annotations

import json
import pathlib

import pytest

from mmsim_client import MmsimError, run, sweep, tune, workspace


def test_run_with_overrides(root: pathlib.Path) -> None:
    r = run(root / "scenarios" / "paper.json", duration=1, gains={"micro": {"kp": [2e5] * 3}})
    assert r.summary["duration_s"] == 1 and r.summary["samples"] == 101
    assert len(r.data) == 101 and r.data["t_s"][-1] == pytest.approx(1.0)
    assert r.data.to_numpy()["x_g_m"].shape == (101,)
    assert any(w.startswith("macro cables pushed") for w in r.warnings), r.warnings   # the paper's pinv
    plain = run(root / "scenarios" / "paper.json", duration=1)
    assert plain.summary["micro"]["pos_err_max_mm"] != r.summary["micro"]["pos_err_max_mm"]


def test_run_of_a_spatial_scenario_with_a_relative_robot(root: pathlib.Path) -> None:
    doc = json.loads((root / "scenarios" / "lar-spatial.json").read_text())
    r = run(root / "scenarios" / "lar-spatial.json", duration=0.5, disturbances=doc["disturbances"])
    assert r.summary["status"] == "ok" and len(r.data) == 51


def test_run_errors_name_the_field(root: pathlib.Path) -> None:
    with pytest.raises(MmsimError) as e:
        run(root / "scenarios" / "paper.json", duration=-1)
    assert (e.value.code, e.value.field) == ("bad_input", "duration")
    with pytest.raises(MmsimError) as e:
        run(root / "scenarios" / "paper.json", duration=1, asserts=["micro.pos_err_max_mm < 1e-9"])
    assert e.value.code == "assertion_failed"


def test_sweep(root: pathlib.Path, tmp_path: pathlib.Path) -> None:
    spec = {"scenario": str(root / "scenarios" / "paper.json"),
            "grid": {"gains.micro.kp": [1e5, 2e5, 4e5], "duration": [1]},
            "objective": {"key": "micro.pos_err_max_mm", "goal": "min"}}
    s = sweep(spec, out=str(tmp_path / "sw"))
    assert len(s.rows) == 3 and s.rows["gains.micro.kp"] == [1e5, 2e5, 4e5]
    assert s.text["status"] == ["ok"] * 3
    assert (tmp_path / "sw" / "sweep.csv").exists()
    one = run(root / "scenarios" / "paper.json", duration=1, gains={"micro": {"kp": [2e5] * 3}})
    assert s.rows["micro.pos_err_max_mm"][1] == pytest.approx(one.summary["micro"]["pos_err_max_mm"], rel=1e-8)


def test_tune_a_chains_tip(root: pathlib.Path, tmp_path: pathlib.Path) -> None:
    spec = {"scenario": str(root / "scenarios" / "chain-3.json"),
            "parameters": {"gains.tip.kp[0:3]": {"min": 1e3, "max": 1e5, "scale": "log"}},
            "objective": {"minimize": {"bodies.pos_err_max_mm[2]": 1}}, "algorithm": "bobyqa",
            "max_evals": 6, "starts": 1, "seed": 1}
    t = tune(spec, out=str(tmp_path / "tu"))
    assert len(t.rows) == 7 and t.text["status"][0] == "ok"        # the baseline and 6 evaluations
    best = t.summary["best"]["objective"]
    assert best == pytest.approx(min(t.rows["objective"]), rel=1e-12) and best < t.summary["baseline"]["objective"]
    again = run(t.best)                                               # best.json runs as it is
    assert again.summary["bodies"]["pos_err_max_mm"][2] == pytest.approx(best, rel=1e-8)
    with pytest.raises(MmsimError) as e:
        tune(dict(spec, objective={"minimize": {"bodies.pos_err_max_mm[3]": 1}}))
    assert e.value.code == "bad_input" and "bodies.pos_err_max_mm has 3 values" in str(e.value)


def test_workspace_of_a_chains_tip(root: pathlib.Path) -> None:
    spec = {"scenario": str(root / "scenarios" / "chain-3.json"), "body": "tip",
            "sky": {"radius": 480, "centre": [0, 0, 0], "zenith_deg": [0, 30, 3], "azimuth_deg": [0, 180, 2],
                    "orientation": "home"}, "checks": ["static"]}
    w = workspace(spec)
    assert len(w.rows) == 6 and w.text["status"] == ["ok"] * 6
    assert w.rows["zenith_deg"] == [0, 0, 15, 15, 30, 30] and w.rows["azimuth_deg"] == [0, 180] * 3
    assert w.summary["points"] == 6 and min(w.rows["tau_min_N"]) > 0
