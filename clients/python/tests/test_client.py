"""mmsim_client against the real server: create_room's overrides (duration past the scenario's
and 0 = no end, end, robot), gains of any body, disturbances, the planar set_trajectory, frames(),
the Recorder, typed errors with code and field."""
from __future__ import annotations

import asyncio
import json
import math
import pathlib

import pytest
from typing import Any, cast

import mmsim_client
from mmsim_client import BlockingClient, Client, MmsimError, Recorder, State, pose, read_csv, waypoint


def test_installed_not_from_the_source_tree(root: pathlib.Path) -> None:
    # the tests run against the package pip installed (tests/integration/test_python_package.sh)
    if "MMSIM_CLIENT_INSTALLED" in __import__("os").environ:
        assert pathlib.Path(mmsim_client.__file__).resolve().parents[1] != root / "clients" / "python"
        assert (pathlib.Path(mmsim_client.__file__).parent / "py.typed").exists()


def test_lockstep_past_the_scenarios_duration(server) -> None:
    with BlockingClient(server.url) as c:
        short = {"name": "short", "duration": 1, "end": "hold", "disturbances": []}
        ended = c.create_room(short, clock="lockstep")
        c.join_room(ended)
        assert c.step(dt=0.6)["t"] == pytest.approx(0.6)
        assert c.step(dt=0.6)["t"] == pytest.approx(1.0)      # stops at the scenario's duration
        with pytest.raises(MmsimError) as e:
            c.step(dt=0.1)
        assert e.value.code == "end_of_run"
        longer = c.create_room(short, clock="lockstep", duration=2.5)
        c.join_room(longer)
        ts = [c.step(dt=1.0)["t"] for _ in range(3)]
        assert ts == pytest.approx([1.0, 2.0, 2.5])
        endless = c.create_room("paper", clock="lockstep", duration=0)   # the paper's 15 s
        c.join_room(endless)
        ts = [c.step(dt=6.0)["t"] for _ in range(4)]
        assert ts == pytest.approx([6.0, 12.0, 18.0, 24.0])
        for room in (ended, longer, endless):
            c.close_room(room)


def test_create_room_refuses_bad_overrides(server) -> None:
    with BlockingClient(server.url) as c:
        for kw, field in (({"duration": -1}, "duration"), ({"end": "stop"}, "end")):
            with pytest.raises(MmsimError) as e:
                c.create_room("paper", clock="lockstep", **kw)      # type: ignore[arg-type]
            assert e.value.field == field, e.value.message
        with pytest.raises(MmsimError) as e:
            c.create_room("paper", robot="robots/paper-2x4rpr.json")
        assert e.value.field == "robot"
        assert [r["id"] for r in c.list_rooms()] == ["main"]        # nothing was created


def test_robot_override_and_gains_of_any_body(server, root: pathlib.Path) -> None:
    with BlockingClient(server.url) as c:
        doc = json.loads((root / "scenarios" / "lar-spatial.json").read_text())
        room = c.create_room(doc, clock="lockstep", robot="lar-spatial")
        h = c.join_room(room)
        assert h["robot"]["dim"] == 3
        st = c.step(dt=0.05)
        assert st["cables"]["name"][:2] == ["L1", "L2"] and st["cables"]["name"][8] == "C1"   # default names
        rec = Recorder()
        rec.add(st)
        assert "cables.tension[C8]" in rec.columns and "bodies[LCM].err_mm" in rec.columns
        ack = c.set_gains("CPM", 6e4, 1.2e4)                        # one number: all six axes
        assert ack["command"] == "set_gains"
        ev = [e for e in c.events() if e["event"] == "gains_changed"]
        c.step(dt=0.05)
        ev += [e for e in c.events() if e["event"] == "gains_changed"]
        assert ev and ev[-1]["kp"] == [6e4] * 6 and ev[-1]["body"] == "CPM"
        with pytest.raises(MmsimError) as e:
            c.set_gains("nope", 1.0, 1.0)
        assert (e.value.code, e.value.field) == ("bad_field", "body")
        c.close_room(room)


def test_disturbance_trajectory_and_recorder(server, tmp_path: pathlib.Path) -> None:
    async def study() -> Recorder:
        rec = Recorder()
        async with Client(server.url) as c:
            room = await c.create_room({"name": "still", "disturbances": [], "duration": 5}, clock="lockstep")
            await c.join_room(room)
            await c.disturbance("micro", "step", F=[20, 0, 0], duration=0.2)
            # the planar form, which planar rooms take besides the body-named one
            await c.set_trajectory([{"t": 0, "macro": {"x": 0, "y": 0, "phi_deg": 0}},
                                    {"t": 1, "macro": {"x": 0.1, "y": 0, "phi_deg": 0}}], relative=True)
            for _ in range(20):
                rec.add(await c.step(dt=0.05))
            await c.close_room(room)
        return rec
    rec = asyncio.run(study())
    assert len(rec) == 20
    arr = rec.to_numpy()
    assert arr["t"][-1] == pytest.approx(1.0)
    assert arr["disturbance.F_d[0]"][0] == 20 and arr["disturbance.F_d[0]"][-1] == 0
    assert arr["desired.macro.x"][-1] == pytest.approx(0.1)
    assert "cables.tension[3]" in rec.columns
    path = tmp_path / "rec.csv"
    rec.to_csv(path)
    back = read_csv(path)
    assert back.columns == rec.columns and back["error.micro.x"] == rec["error.micro.x"]
    assert waypoint(5, LCM={"p": [5, 0, 500]}) == {"t": 5, "bodies": {"LCM": {"p": [5, 0, 500]}}}
    # make test installs Debian's python3-pandas (scripts/install-deps.sh), so the extra is checked
    df = rec.to_pandas()
    assert list(df["t"]) == rec["t"] and list(df.columns) == rec.columns
    assert list(df["error.micro.x"]) == rec["error.micro.x"]


def test_set_trajectory_by_body(server) -> None:
    """set_trajectory(waypoints by body), blocking on the LAR and async on the paper robot: the
    named body reaches its waypoint, the others hold, a refused one names the field."""
    with BlockingClient(server.url) as c:
        room = c.create_room("lar-spatial", clock="lockstep")
        c.join_room(room)
        st = c.step(dt=0.5)
        start = {b["name"]: b["p_des"] for b in st["bodies"]}
        p1 = [start["LCM"][0] + 2, start["LCM"][1], start["LCM"][2] - 1]
        ack = c.set_trajectory([waypoint(0, LCM=pose(start["LCM"])), waypoint(1, LCM=pose(p1, [0, 0, 1]))],
                               relative=True)
        assert ack["command"] == "set_trajectory"
        ev = [e for e in c.events() if e["event"] == "trajectory_changed"]
        for _ in range(15):
            st = c.step(dt=0.1)
        ev += [e for e in c.events() if e["event"] == "trajectory_changed"]
        assert ev and [w["t"] for w in ev[-1]["waypoints"]] == pytest.approx([0.5, 1.5])
        got = {b["name"]: b["p_des"] for b in st["bodies"]}
        assert st["t"] == pytest.approx(2.0)
        assert got["LCM"] == pytest.approx(p1, rel=1e-8) and got["CPM"] == pytest.approx(start["CPM"], rel=1e-8)
        with pytest.raises(MmsimError) as e:
            c.set_trajectory([waypoint(0), waypoint(1, bodies={"LXM": {"p": [0, 0, 500]}})])
        assert (e.value.code, e.value.field) == ("bad_field", "waypoints[1].bodies.LXM")
        with pytest.raises(MmsimError) as e:
            c.set_trajectory([waypoint(0, LCM=pose(rotation_deg=2))])   # one angle: a dim-2 robot's
        assert (e.value.code, e.value.field) == ("bad_field", "waypoints[0].bodies.LCM.rotation_deg")
        c.close_room(room)

    async def paper() -> State:
        async with Client(server.url) as c:
            room = await c.create_room("paper", clock="lockstep")
            await c.join_room(room)
            await c.set_trajectory([waypoint(0), waypoint(2, macro=pose([0.3, -0.2], -3))], relative=True)
            st: Any = None
            for _ in range(25):
                st = await c.step(dt=0.1)
            await c.close_room(room)
            return cast(State, st)
    st = asyncio.run(paper())
    assert st["desired"]["macro"]["x"] == pytest.approx(0.3) and st["desired"]["macro"]["phi_deg"] == pytest.approx(-3)
    assert st["desired"]["micro"]["x"] == pytest.approx(0.0, abs=1e-12)   # held at its pose of t = 0
    assert waypoint(1, bodies={"A-1": {"p": [1, 2]}}) == {"t": 1.0, "bodies": {"A-1": {"p": [1.0, 2.0]}}}
    with pytest.raises(TypeError):
        waypoint(1, LCM={"q": [1, 0, 0, 0]})


def test_frames_of_a_realtime_room(server) -> None:
    with BlockingClient(server.url) as c:
        c.subscribe(rate_hz=60, fields=["error"])
        ts = [f["t"] for f in c.frames(limit=10)]
        assert len(ts) == 10 and ts == sorted(ts) and ts[-1] > ts[0]


def test_errors_carry_code_and_field(server) -> None:
    with BlockingClient(server.url) as c:
        with pytest.raises(MmsimError) as e:
            c.set_gains("micro", [-5, 0, 0], [0, 0, 0])
        assert (e.value.code, e.value.field) == ("out_of_range", "kp[0]")
        with pytest.raises(MmsimError) as e:
            c.disturbance("micro", "step", F=[math.nan, 0, 0])
        assert (e.value.code, e.value.field) == ("not_finite", "F[0]")   # refused before sending
