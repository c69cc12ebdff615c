"""Every file we ship under scenarios/ works as it is: each scenario runs (`mmsim run`, 1 s
of it), each sweep spec names a runnable run 0 (`--scenario-of 0`, then that run for 1 s), each
tune spec tunes (two evaluations) and each workspace spec maps (one point, a 1 s hold). A
scenario that a later change of the formats refuses (a 3-number wrench on a 3-D robot, say)
fails here, not in a user's hands. Each scenario also validates against the JSON Schema of its
form (docs/scenario.schema.json or docs/scenario-short.schema.json, both made from the readers'
field tables). Sizes are cut down, the files are not otherwise changed; outputs go to a
temporary folder."""
import json
import os
import pathlib
import subprocess
import tempfile

import jsonschema

from mmsim_harness import ROOT, check, mmsim_path

SCENARIOS = ROOT / "scenarios"


def kind_of(doc):
    if "grid" in doc or "random" in doc:
        return "sweep"
    if "parameters" in doc and "objective" in doc:
        return "tune"
    if "checks" in doc and ("sky" in doc or "box" in doc):
        return "workspace"
    return "scenario"


def mmsim(*args, cwd=None):
    p = subprocess.run([mmsim_path(), *args], capture_output=True, text=True, timeout=600, cwd=cwd)
    return p.returncode, p.stdout, p.stderr


def absolute_scenario(doc, where):
    """the spec's scenario file, or its inline scenario's robot, named by its absolute path (the
    spec is rewritten elsewhere)"""
    scen = doc.get("scenario")
    if isinstance(scen, str):
        doc["scenario"] = str((where.parent / scen).resolve())
    elif isinstance(scen, dict) and isinstance(scen.get("robot"), str) and "/" not in scen["robot"]:
        name = scen["robot"]          # a plain robot name: in robots/ of the shipped tree
        scen["robot"] = str(ROOT / "robots" / (name if name.endswith(".json") else name + ".json"))


def schema_forms(doc):
    """the scenario schemas doc validates against"""
    forms = []
    for form in ("scenario", "scenario-short"):
        schema = json.loads((ROOT / "docs" / f"{form}.schema.json").read_text())
        try:
            jsonschema.validate(doc, schema)
            forms.append(form)
        except jsonschema.ValidationError:
            pass
    return forms


def main():
    files = sorted(SCENARIOS.rglob("*.json"))
    check(len(files) >= 20, f"only {len(files)} shipped files under scenarios/")
    counts = {}
    with tempfile.TemporaryDirectory(prefix="mmsim-shipped-") as tmp:
        for n, f in enumerate(files):
            doc = json.loads(f.read_text())
            kind = kind_of(doc)
            counts[kind] = counts.get(kind, 0) + 1
            out = os.path.join(tmp, f"out{n}")
            name = str(f.relative_to(ROOT))
            if kind == "scenario":
                check(len(schema_forms(doc)) == 1, f"{name}: validates against {schema_forms(doc)} of the scenario schemas")
                rc, _, err = mmsim("run", "--scenario", str(f), "--duration", "1", "--out", out)
                check(rc == 0, f"{name}: mmsim run exit {rc}: {err[-600:]}")
                continue
            absolute_scenario(doc, f)
            if kind == "sweep":
                spec = os.path.join(tmp, f"spec{n}.json")
                pathlib.Path(spec).write_text(json.dumps(doc))
                rc, run0, err = mmsim("sweep", spec, "--scenario-of", "0")
                check(rc == 0, f"{name}: mmsim sweep --scenario-of 0 exit {rc}: {err[-600:]}")
                scen = os.path.join(tmp, f"run0-{n}.json")
                pathlib.Path(scen).write_text(run0)
                rc, _, err = mmsim("run", "--scenario", scen, "--duration", "1", "--out", out)
                check(rc == 0, f"{name}: its run 0 exit {rc}: {err[-600:]}")
            elif kind == "tune":
                doc.update(max_evals=2, starts=1)
                spec = os.path.join(tmp, f"spec{n}.json")
                pathlib.Path(spec).write_text(json.dumps(doc))
                rc, _, err = mmsim("tune", spec, "--out", out)
                check(rc == 0 and os.path.exists(os.path.join(out, "best.json")),
                      f"{name}: mmsim tune (2 evaluations) exit {rc}: {err[-600:]}")
            else:
                for key in ("zenith_deg", "azimuth_deg"):
                    if key in doc.get("sky", {}):
                        doc["sky"][key] = [doc["sky"][key][0], doc["sky"][key][0], 1]
                for axis in doc.get("box", {}).values():
                    if isinstance(axis, list) and len(axis) == 3:
                        axis[1], axis[2] = axis[0], 1
                doc["hold_s"] = 1
                spec = os.path.join(tmp, f"spec{n}.json")
                pathlib.Path(spec).write_text(json.dumps(doc))
                rc, _, err = mmsim("workspace", spec, "--out", out)
                check(rc == 0, f"{name}: mmsim workspace (one point) exit {rc}: {err[-600:]}")
    for kind in ("scenario", "sweep", "tune", "workspace"):
        check(counts.get(kind, 0) >= 1, f"no shipped {kind} file found (kinds seen: {counts})")
    print(f"shipped files that work: {counts}")
    print("ok")


if __name__ == "__main__":
    main()
