"""Robot files named over the network (issue 19, part 1): a create_room scenario, inline or from
--scenario-dir, names its robot only by a plain file name in the server's robot folder
(--robot-dir) or gives it inline. Paths (/etc/passwd, robots/../../../etc/shadow,
/proc/self/environ, /dev/zero, a FIFO) are refused with bad_field robot before anything is
opened, with one reply whether the file exists or not (a FIFO that were opened would hang the
server); "lar-spatial" and "lar-spatial.json" work; a file of the robot folder is read only if
it is a regular file of at most 64 kB; refusals are logged with the client; /healthz answers
while a client sends /dev/zero robots at the rate limit."""
import asyncio
import copy
import json
import os
import shutil
import tempfile
import threading
import time
import urllib.request

from mmsim_harness import ROOT, Server, Validator, check, connect, hello, wait_for

V = Validator()
LAR = json.load(open(ROOT / "scenarios" / "lar-spatial.json"))


async def create(ws, scenario, rid):
    await ws.send(json.dumps({"type": "create_room", "id": rid, "scenario": scenario, "clock": "lockstep"}))
    r = await wait_for(ws, lambda m: m.get("id") == rid and m["type"] in ("ack", "error"))
    V.validate(r)
    return r


def with_robot(robot):
    s = copy.deepcopy(LAR)
    s["robot"] = robot
    return s


async def paths(srv, tmp):
    fifo = os.path.join(tmp, "fifo.json")
    os.mkfifo(fifo)
    ws = await connect(srv)
    await hello(ws)
    refused = ["/etc/passwd", "robots/../../../etc/shadow", "/proc/self/environ", "/dev/zero",
               fifo, "../robots/lar-spatial.json", "/nonexistent/robot.json", "robots/../../nope",
               ".hidden", "", "a" * 128, "lar spatial", "..", "./lar-spatial.json"]
    replies = []
    for i, p in enumerate(refused):
        r = await create(ws, with_robot(p), i + 1)
        check(r["type"] == "error" and r["code"] == "bad_field" and r["field"] == "robot",
              f"robot {p!r}: {r}")
        check("plain file name" in r["message"], f"robot {p!r}: {r['message']}")
        replies.append({k: v for k, v in r.items() if k != "id"})
    # one reply, whether the file exists (/etc/passwd, the FIFO) or not (/nonexistent/...)
    check(all(x == replies[0] for x in replies), f"replies differ: {replies}")
    # a planar scenario's robot follows the same rule
    planar = json.load(open(ROOT / "scenarios" / "paper.json"))
    del planar["params"]
    planar["robot"] = str(ROOT / "robots" / "paper-2x4rpr.json")
    r = await create(ws, planar, 50)
    check(r["type"] == "error" and r["field"] == "robot", f"planar robot path {r}")
    planar["robot"] = "paper-2x4rpr"
    r = await create(ws, planar, 51)
    check(r["type"] == "ack", f"planar robot by name {r}")
    # plain names from the robot folder, with or without .json
    for i, name in enumerate(["lar-spatial", "lar-spatial.json"]):
        r = await create(ws, with_robot(name), 60 + i)
        check(r["type"] == "ack", f"robot {name!r}: {r}")
    r = await create(ws, with_robot("absent"), 70)
    check(r["type"] == "error" and r["field"] == "robot" and "no robot 'absent'" in r["message"], f"absent {r}")
    # the robot folder's own files: only regular files of at most 64 kB
    r = await create(ws, with_robot("fifo"), 71)
    check(r["type"] == "error" and r["field"] == "robot" and "not a regular file" in r["message"], f"fifo {r}")
    r = await create(ws, with_robot("big"), 72)
    check(r["type"] == "error" and r["field"] == "robot" and "larger than 65536 bytes" in r["message"], f"big {r}")
    # a scenario of --scenario-dir follows the rule too
    r = await create(ws, "lar-spatial", 80)
    check(r["type"] == "ack", f"served lar-spatial {r}")
    r = await create(ws, "bad-robot", 81)
    check(r["type"] == "error" and r["code"] == "bad_field" and r["field"] == "robot", f"served bad robot {r}")
    await ws.close()


def healthz_poller(port, stop, lat):
    while not stop.is_set():
        t0 = time.monotonic()
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/healthz", timeout=30) as r:
            check(r.status == 200, f"/healthz {r.status}")
            r.read()
        lat.append(time.monotonic() - t0)
        time.sleep(0.02)


async def dev_zero_flood(srv):
    """100 create_rooms with robot /dev/zero at the rate limit (50/s); /healthz meanwhile."""
    ws = await connect(srv)
    await hello(ws)
    stop, lat = threading.Event(), []
    th = threading.Thread(target=healthz_poller, args=(srv.port, stop, lat))
    th.start()
    n, got = 100, []
    for i in range(n):
        await ws.send(json.dumps({"type": "create_room", "id": i, "scenario": with_robot("/dev/zero")}))
        await asyncio.sleep(1 / 50)
    try:
        while len(got) < n:
            m = await wait_for(ws, lambda m: m["type"] == "error", timeout=10)
            got.append(m)
    finally:
        stop.set()
        th.join()
    check(all(m["field"] == "robot" or m["code"] == "rate_limited" for m in got), f"replies {got[:3]}")
    check(sum(m["field"] == "robot" for m in got) >= n // 2, f"robot refusals {len(got)}")
    check(len(lat) >= 10, f"/healthz answered only {len(lat)} times during the flood")
    lat.sort()
    print(f"/healthz during the /dev/zero flood: {len(lat)} requests, median {1e3 * lat[len(lat) // 2]:.2f} ms, "
          f"max {1e3 * lat[-1]:.2f} ms")
    await ws.close()


def main():
    tmp = tempfile.mkdtemp(prefix="mmsim-robots-")
    try:
        robots = os.path.join(tmp, "robots")
        scen = os.path.join(tmp, "scenarios")
        os.mkdir(robots)
        os.mkdir(scen)
        for r in ["lar-spatial.json", "paper-2x4rpr.json"]:
            shutil.copy(ROOT / "robots" / r, robots)
        os.mkfifo(os.path.join(robots, "fifo.json"))
        with open(os.path.join(robots, "big.json"), "w") as f:
            f.write(" " * 70000 + "{}")
        json.dump(LAR, open(os.path.join(scen, "lar-spatial.json"), "w"))
        json.dump(with_robot("../robots/lar-spatial.json"), open(os.path.join(scen, "bad-robot.json"), "w"))
        with Server("--scenario-dir", scen) as srv:      # --robot-dir: robots beside it
            asyncio.run(paths(srv, tmp))
            check(srv.alive(), "server died")
            log = srv.stderr()
            check("client 1: robot refused" in log and "client 1: scenario: 'bad-robot'" in log,
                  f"refusals not logged with the client:\n{log[-2000:]}")
        with Server("--robot-dir", robots) as srv:
            asyncio.run(dev_zero_flood(srv))
            check(srv.alive(), "server died")
    finally:
        shutil.rmtree(tmp)
    print("ok")


if __name__ == "__main__":
    main()
