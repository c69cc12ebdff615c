"""hello carries the room's robot (issue 14): on the paper scenario the real server's hello has
a dim-2 robot whose points are Table 1 (radius 900 m at the printed angles, 8 cables, macro
then micro), it validates against protocol/schema/hello.json, and a scenario naming
robots/paper-2x4rpr.json gives the same robot. A spatial scenario's hello carries its dim-3 robot
(test_server_spatial.py serves it further)."""
import asyncio
import json
import math

from mmsim_harness import ROOT, Server, Validator, check, close, connect, hello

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
    with Server("--scenario", str(ROOT / "scenarios" / "lar-spatial.json")) as srv:
        r3 = asyncio.run(robot_of(srv))
        check(r3["dim"] == 3 and [b["name"] for b in r3["bodies"]] == ["LCM", "CPM"], f"spatial robot {r3['name']}")
        check(len(r3["cables"]) == 16 and len(r3["loads"]) == 1, "the LAR's 16 cables and its lift")
    print("ok")


if __name__ == "__main__":
    main()
