"""hello carries the room's robot (issue 14): on the paper scenario the real server's hello has
a dim-2 robot whose points are Table 1 (radius 900 m at the printed angles, 8 cables, macro
then micro), it validates against protocol/schema/hello.json, and a scenario naming
robots/paper-2x4rpr.json gives the same robot. `mmsim serve` refuses a spatial scenario with a
message saying so (spatial rooms wait for the room module; their frames are specified)."""
import asyncio
import json
import math
import os
import subprocess

from mmsim_harness import ROOT, Server, Validator, check, close, connect, hello, mmsim_path

V = Validator()


async def robot_of(srv):
    ws = await connect(srv)
    h = await hello(ws)
    V.validate(h)
    await close(ws)
    return h["robot"]


def check_paper_robot(r):
    check(r["dim"] == 2, f"dim {r['dim']}")
    check([b["name"] for b in r["bodies"]] == ["macro", "micro"], f"bodies {r['bodies']}")
    check(len(r["cables"]) == 8, f"{len(r['cables'])} cables")
    for i, c in enumerate(r["cables"][:4]):
        x, y = c["anchor_point"]
        check(abs(math.hypot(x, y) - 900) < 1e-9, f"cable {i} winch radius {math.hypot(x, y)}")
        check(c["anchor"] == "ground" and c["body"] == "macro", f"cable {i}: {c}")
    for c in r["cables"][4:]:
        check(c["anchor"] == "macro" and c["body"] == "micro", f"micro cable {c}")
    angles = [round(math.degrees(math.atan2(c["anchor_point"][1], c["anchor_point"][0]))) for c in r["cables"][:4]]
    check(angles == [-135, -45, 45, 135], f"theta_A {angles}")
    check(r["cables"][0]["tension_limits"] == [-5000, 5000], f"limits {r['cables'][0]['tension_limits']}")


def main():
    with Server() as srv:
        r = asyncio.run(robot_of(srv))
        check_paper_robot(r)
        check(srv.alive(), "server died")
    scen = json.load(open(ROOT / "scenarios" / "paper.json"))
    del scen["params"]
    scen["robot"] = str(ROOT / "robots" / "paper-2x4rpr.json")
    with Server(scenario=scen) as srv:
        r2 = asyncio.run(robot_of(srv))
        check(r2 == r, "the robot file's scenario sends another robot")
    p = subprocess.run([mmsim_path(), "serve", "--bind", "127.0.0.1", "--port", "0", "--scenario",
                        str(ROOT / "scenarios" / "lar-spatial.json")], capture_output=True, text=True, timeout=20)
    check(p.returncode == 2, f"serve on a spatial scenario: exit {p.returncode}")
    check("spatial" in p.stderr, f"serve on a spatial scenario says: {p.stderr!r}")
    print("ok")


if __name__ == "__main__":
    main()
