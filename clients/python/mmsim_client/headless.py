"""Headless runs: ``mmsim run``, ``sweep``, ``tune`` and ``workspace`` driven from Python, their
summaries and CSVs read back as tables."""
from __future__ import annotations

import copy
import json
import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from .errors import MmsimError
from .recorder import Table, read_csv

__all__ = ["RunResult", "SweepResult", "TuneResult", "WorkspaceResult", "find_mmsim", "run", "sweep", "tune",
           "workspace"]

PathOrDict = Union[str, "os.PathLike[str]", Mapping[str, Any]]
_EXIT_CODES = {1: "assertion_failed", 2: "bad_input", 3: "solver_failed"}
_FIELD = re.compile(r"^[A-Za-z_][A-Za-z0-9_.\[\]]*$")


@dataclass
class RunResult:
    """What ``mmsim run`` wrote: ``summary`` (summary.json), ``data`` (run.csv as a Table:
    ``data.to_numpy()``, ``data["t_s"]``), ``warnings`` (the summary's, e.g. cables that pushed),
    the text it printed, and ``out`` (its folder when one was given, else None)."""
    summary: Dict[str, Any]
    data: Table
    stdout: str
    warnings: List[str] = field(default_factory=list)
    out: Optional[str] = None


@dataclass
class SweepResult:
    """What ``mmsim sweep`` wrote: ``summary`` (sweep.json), ``rows`` (sweep.csv as a Table, one
    row per run in index order; text columns such as ``status`` in ``text``), and ``out``."""
    summary: Dict[str, Any]
    rows: Table
    text: Dict[str, List[str]]
    stdout: str
    out: Optional[str] = None


@dataclass
class TuneResult:
    """What ``mmsim tune`` wrote: ``summary`` (summary.json: the best evaluation, the baseline),
    ``rows`` (tune.csv as a Table, one row per evaluation; text columns in ``text``), ``best``
    (best.json: the scenario at the best parameters), and ``out``."""
    summary: Dict[str, Any]
    rows: Table
    text: Dict[str, List[str]]
    best: Dict[str, Any]
    stdout: str
    out: Optional[str] = None


@dataclass
class WorkspaceResult:
    """What ``mmsim workspace`` wrote: ``summary`` (summary.json), ``rows`` (workspace.csv as a
    Table, one row per pose; text columns such as ``status`` in ``text``), and ``out``."""
    summary: Dict[str, Any]
    rows: Table
    text: Dict[str, List[str]]
    stdout: str
    out: Optional[str] = None


def find_mmsim(mmsim: Optional[str] = None) -> str:
    """The mmsim binary: ``mmsim`` if given, else ``$MMSIM``, else ``mmsim`` on PATH."""
    path = mmsim or os.environ.get("MMSIM") or shutil.which("mmsim")
    if not path or not os.access(path, os.X_OK):
        raise MmsimError("not_found", "mmsim", "no mmsim binary: pass mmsim=PATH, set $MMSIM "
                         f"or put mmsim on PATH (looked at {path!r})")
    return path


def _deep_merge(base: Dict[str, Any], over: Mapping[str, Any]) -> Dict[str, Any]:
    for k, v in over.items():
        if isinstance(v, Mapping) and isinstance(base.get(k), dict):
            _deep_merge(base[k], v)
        else:
            base[k] = copy.deepcopy(v)
    return base


def _rebase(ref: str, folder: str) -> str:
    """A file a scenario names, absolute: next to the scenario first, then the working dir."""
    if os.path.isabs(ref):
        return ref
    near = os.path.join(folder, ref)
    return os.path.abspath(near if os.path.exists(near) else ref)


def _robot_ref(ref: str, folder: str) -> str:
    """A scenario's robot file, absolute, found as mmsim run finds it: a plain name is
    ``FOLDER/../robots/NAME(.json)`` when that exists, else the file next to the scenario."""
    if "/" not in ref and not ref.startswith("."):
        robots = os.path.join(folder, os.pardir, "robots")
        for name in (ref, ref + ".json"):
            cand = os.path.join(robots, name)
            if os.path.isfile(cand):
                return os.path.abspath(cand)
    return _rebase(ref, folder)


def _scenario_doc(scenario: PathOrDict, overrides: Mapping[str, Any]) -> Dict[str, Any]:
    folder = os.getcwd()
    if isinstance(scenario, Mapping):
        doc = copy.deepcopy(dict(scenario))
    else:
        path = os.fspath(scenario)
        with open(path) as f:
            doc = json.load(f)
        folder = os.path.dirname(os.path.abspath(path))
    if isinstance(doc.get("robot"), str):
        doc["robot"] = _robot_ref(doc["robot"], folder)
    for d in doc.get("disturbances", []) or []:
        if isinstance(d, dict) and isinstance(d.get("file"), str):
            d["file"] = _rebase(d["file"], folder)
    if "robot" in overrides:
        doc.pop("params", None)
    return _deep_merge(doc, overrides)


def _fail(proc: "subprocess.CompletedProcess[str]", what: str) -> MmsimError:
    msg = (proc.stderr or proc.stdout).strip().splitlines()
    last = msg[-1] if msg else f"{what} exited {proc.returncode}"
    # "mmsim run: FILE: gains.macro.kp: must be ..." -> the field before the reason
    parts = [p.strip() for p in last.split(": ")]
    fld = next((p for p in parts[1:-1] if _FIELD.match(p) and not p.endswith(".json")), "")
    return MmsimError(_EXIT_CODES.get(proc.returncode, "failed"), fld, last)


def run(scenario: PathOrDict = "scenarios/paper.json", mmsim: Optional[str] = None,
        out: Optional[str] = None, asserts: Sequence[str] = (), args: Sequence[str] = (),
        **overrides: Any) -> RunResult:
    """Run a scenario headless (``mmsim run``) and read back its summary and run.csv.

    Args:
        scenario: a scenario file or a scenario object.
        mmsim: the binary (default: ``$MMSIM``, then PATH).
        out: a folder to keep the outputs in (run.csv, summary.json, the SVG figures);
            default: a temporary folder, removed afterwards.
        asserts: ``--assert`` expressions (``"micro.pos_err_max_mm < 0.1"``); one that fails
            raises MmsimError ``assertion_failed``.
        args: further command-line arguments (``["--resolver", "feasible"]``).
        **overrides: scenario keys to replace, merged into nested objects
            (``duration=5``, ``gains={"macro": {"kp": [1e6] * 3}}``).

    Raises MmsimError (``bad_input`` with the field, ``solver_failed``, ...) when it fails.
    """
    exe = find_mmsim(mmsim)
    with tempfile.TemporaryDirectory(prefix="mmsim-run-") as tmp:
        if overrides or isinstance(scenario, Mapping):
            path = os.path.join(tmp, "scenario.json")
            with open(path, "w") as f:
                json.dump(_scenario_doc(scenario, overrides), f)
        else:
            path = os.fspath(scenario)
        dest = out or os.path.join(tmp, "out")
        cmd = [exe, "run", "--scenario", path, "--out", dest, *args]
        for a in asserts:
            cmd += ["--assert", a]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise _fail(proc, "mmsim run")
        with open(os.path.join(dest, "summary.json")) as f:
            summary = json.load(f)
        data = read_csv(os.path.join(dest, "run.csv"))
    warn = summary.get("warnings", [])
    return RunResult(summary, data, proc.stdout, [str(w) for w in warn] if isinstance(warn, list) else [],
                     out)


def _spec_run(command: str, spec: PathOrDict, mmsim: Optional[str], out: Optional[str],
              args: Sequence[str], report: str, table: str, extra: Sequence[str] = ()
              ) -> Tuple[Dict[str, Any], Table, Dict[str, List[str]], Dict[str, Any], str]:
    """``mmsim COMMAND SPEC --out DIR`` on a spec file or object; its report (JSON), its CSV
    (numbers as a Table, text columns as lists), further JSON files by name, and stdout."""
    exe = find_mmsim(mmsim)
    with tempfile.TemporaryDirectory(prefix=f"mmsim-{command}-") as tmp:
        if isinstance(spec, Mapping):
            doc = copy.deepcopy(dict(spec))
            if isinstance(doc.get("scenario"), str):
                doc["scenario"] = os.path.abspath(doc["scenario"])
            path = os.path.join(tmp, "spec.json")
            with open(path, "w") as f:
                json.dump(doc, f)
        else:
            path = os.fspath(spec)
        dest = out or os.path.join(tmp, "out")
        proc = subprocess.run([exe, command, path, "--out", dest, *args], capture_output=True, text=True)
        if proc.returncode != 0:
            raise _fail(proc, f"mmsim {command}")
        with open(os.path.join(dest, report)) as f:
            summary = json.load(f)
        csv_path = os.path.join(dest, table)
        rows = read_csv(csv_path)
        text = _text_columns(csv_path, rows)
        files: Dict[str, Any] = {}
        for name in extra:
            with open(os.path.join(dest, name)) as f:
                files[name] = json.load(f)
    return summary, rows, text, files, proc.stdout


def sweep(spec: PathOrDict, mmsim: Optional[str] = None, out: Optional[str] = None,
          args: Sequence[str] = ()) -> SweepResult:
    """Run a sweep (``mmsim sweep``, docs/sweep.md) in one process and read back sweep.json and
    sweep.csv.

    Args:
        spec: a spec file, or a spec object (its ``scenario`` path is then taken from the
            working directory, or next to nothing else: give it absolute to be sure).
        mmsim: the binary (default: ``$MMSIM``, then PATH).
        out: a folder to keep the outputs in (with the figures); default: a temporary one.
        args: further arguments (``["--resume"]``).
    """
    summary, rows, text, _, stdout = _spec_run("sweep", spec, mmsim, out, args, "sweep.json", "sweep.csv")
    return SweepResult(summary, rows, text, stdout, out)


def tune(spec: PathOrDict, mmsim: Optional[str] = None, out: Optional[str] = None,
         args: Sequence[str] = ()) -> TuneResult:
    """Tune scenario fields (``mmsim tune``, docs/tune.md) in one process and read back
    summary.json, tune.csv (one row per evaluation) and best.json (the scenario at the best
    parameters, which ``run`` takes as it is). Arguments as ``sweep``'s."""
    summary, rows, text, files, stdout = _spec_run("tune", spec, mmsim, out, args, "summary.json", "tune.csv",
                                                   ["best.json"])
    return TuneResult(summary, rows, text, files["best.json"], stdout, out)


def workspace(spec: PathOrDict, mmsim: Optional[str] = None, out: Optional[str] = None,
              args: Sequence[str] = ()) -> WorkspaceResult:
    """Map where the robot holds a body (``mmsim workspace``, docs/workspace.md: a sky or a box
    of poses) in one process and read back summary.json and workspace.csv (one row per pose).
    Arguments as ``sweep``'s."""
    summary, rows, text, _, stdout = _spec_run("workspace", spec, mmsim, out, args, "summary.json", "workspace.csv")
    return WorkspaceResult(summary, rows, text, stdout, out)


def _text_columns(path: str, numeric: Table) -> Dict[str, List[str]]:
    import csv
    with open(path, newline="") as f:
        r = csv.reader(f)
        header: List[str] = next(r, [])
        lines = list(r)
    return {h: [ln[i] if i < len(ln) else "" for ln in lines]
            for i, h in enumerate(header) if h not in numeric.columns}
