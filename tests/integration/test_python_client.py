"""clients/python/mmsim_client against the real server: a lock-step room created, joined and
stepped (each step returns the state at the new time), replies matched by id when requests
overlap, typed errors with the server's code and field, a disturbance and gains in a room,
the blocking wrapper; on the LAR and the three-body chain a full wrench on a body by name,
and a lock-step room of a scenario with body-named disturbances equal to `mmsim run` of it."""
import asyncio
import csv
import json
import os
import pathlib
import subprocess
import sys
import tempfile

from mmsim_harness import ROOT, Server, check, mmsim_path

sys.path.insert(0, str(ROOT / "clients" / "python"))
from mmsim_client import BlockingClient, Client, MmsimError  # noqa: E402


async def lockstep(srv):
    async with Client(srv.url) as c:
        check(c.room == "main" and c.hello["run_state"] == "running", f"hello {c.room}")
        room = await c.create_room("paper", clock="lockstep", name="study")
        await c.join_room(room)
        check(c.room == room and c.hello["room"]["clock"] == "lockstep", f"joined {c.hello['room']}")
        ts = [(await c.step(dt=0.01))["t"] for _ in range(50)]
        check(all(abs(t - 0.01 * (k + 1)) < 1e-12 for k, t in enumerate(ts)), f"step times {ts[:4]}")
        # overlapping requests: each reply goes to its own request
        pong, gains, st = await asyncio.gather(c.ping(), c.set_gains("micro", [2e5] * 3, [1e4] * 3), c.step(dt=0.02))
        check(pong["command"] == "ping" and gains["command"] == "set_gains" and abs(st["t"] - 0.52) < 1e-12,
              f"replies {pong} {gains} {st['t']}")
        try:
            await c.set_gains("micro", [-5, 0, 0], [0, 0, 0])
            check(False, "negative gain accepted")
        except MmsimError as e:
            check(e.code == "out_of_range" and e.field == "kp[0]", f"error {e.code} {e.field}")
        try:
            await c.join_room("nope")
            check(False, "join_room nope accepted")
        except MmsimError as e:
            check(e.code == "not_found" and e.field == "room", f"error {e.code} {e.field}")
        await c.disturbance("micro", "step", F=[20, 0, 0], duration=0.1)
        st = await c.step(dt=0.05)
        check(st["disturbance"]["F_d"][0] == 20, f"disturbance not acting: {st['disturbance']}")
        rooms = await c.list_rooms()
        check([r["id"] for r in rooms] == ["main", room], f"rooms {rooms}")
        await c.close_room(room)
    print(f"python client: lock-step room {room} stepped 52 times, overlapping replies matched, "
          "typed errors, disturbance")


def blocking(srv):
    with BlockingClient(srv.url) as c:
        room = c.create_room({"name": "still", "disturbances": [], "duration": 2}, clock="lockstep")
        c.join_room(room)
        st = c.step(dt=0.25)
        check(st["t"] == 0.25, f"blocking step {st['t']}")
        try:
            c.step(dt=-1)
            check(False, "negative dt accepted")
        except MmsimError as e:
            check(e.code == "out_of_range" and e.field == "dt", f"error {e.code} {e.field}")
    print("blocking client ok")


async def wrench(srv):
    async with Client(srv.url) as c:
        # the LAR: a 3-number F is refused naming the 6-number form; six on the CPM by name act
        room = await c.create_room("lar-spatial", clock="lockstep")
        await c.join_room(room)
        try:
            await c.disturbance("CPM", "step", F=[20, 0, 0])
            check(False, "a 3-number F accepted in 3-D")
        except MmsimError as e:
            check(e.field == "F" and "[fx, fy, fz, mx, my, mz]" in str(e), f"error {e.code} {e.field} {e}")
        await c.disturbance("CPM", "step", F=[0, 0, 300, 10, -20, 5])
        st = await c.step(dt=0.05)
        check(st["disturbance"]["F_ext"][1] == [0, 0, 300, 10, -20, 5], f"F_ext {st['disturbance']['F_ext']}")
        await c.close_room(room)
    # a lock-step room of a scenario with wrenches on bodies by name equals mmsim run of it
    cases = [("chain-3", [{"kind": "pulse", "target": "tip", "start": 0.05, "duration": 0.1, "F": [30, -20, 40, 2, 3, -1]},
                          {"kind": "sine", "target": "CPM", "F": [0, 0, 50, 0, 4, 0], "freq_hz": 3}]),
             ("lar-spatial", [{"kind": "ramp", "target": "CPM", "duration": 0.2, "F": [0, 50, -80, 5, 0, 0]}]),
             ("planar-2x6", [{"kind": "step", "target": "micro", "start": 0.05, "F": [40, -30, 6]}])]
    worst = {}
    for name, dists in cases:
        sc = json.load(open(ROOT / "scenarios" / f"{name}.json"))
        sc.update(duration=0.3, disturbances=dists)
        async with Client(srv.url) as c:
            room = await c.create_room(sc, clock="lockstep")
            await c.join_room(room)
            frames = [await c.step(dt=0.1) for _ in range(3)]
            await c.close_room(room)
        with tempfile.TemporaryDirectory() as tmp:
            sc["robot"] = str(ROOT / "robots" / f"{name}.json")
            path = os.path.join(tmp, "sc.json")
            json.dump(sc, open(path, "w"))
            p = subprocess.run([mmsim_path(), "run", "--scenario", path, "--out", tmp], capture_output=True, text=True, timeout=120)
            check(p.returncode == 0, f"{name}: mmsim run: {p.stderr}")
            rows = {round(float(r["t_s"]), 9): r for r in csv.DictReader(open(os.path.join(tmp, "run.csv")))}
        w = 0.0
        for f in frames:
            r = rows[round(f["t"], 9)]
            for b in f["bodies"]:
                for k, ax in enumerate("xyz"):
                    x, y = b["p"][k], float(r[f"{b['name']}.{ax}_m"])
                    w = max(w, abs(x - y) / (1e-3 + abs(y)))
        # the frames' numbers are rounded for the wire
        check(w < 1e-6, f"{name}: lock-step room vs mmsim run: worst relative difference {w:.3g}")
        worst[name] = f"{w:.2g}"
    print(f"python client: full wrench on the LAR's CPM; lock-step rooms = mmsim run at 3 times, worst relative "
          f"differences {worst}")


def main():
    with Server("--scenario", "scenarios/paper.json") as srv:
        asyncio.run(lockstep(srv))
        blocking(srv)
        asyncio.run(wrench(srv))


if __name__ == "__main__":
    main()
