"""mmsim serve --record-csv for spatial rooms (issue 20): a session of a spatial main room
(gains by body, a disturbance, pause / step / resume, reset) on the LAR, the three-body chain
and the 2x6 planar robot, with --record and --record-csv, stopped with SIGTERM: the live rows
have mmsim run's spatial header and `mmsim run --replay` of the recording gives a run.csv
byte-identical to them. A spatial main with --record-csv on a full disk reports the failure and
keeps streaming."""
import asyncio
import filecmp
import json
import os
import subprocess
import tempfile

from mmsim_harness import Server, check, close, connect, hello, mmsim_path, request, states

# the robot, a body to tune, its gains; a disturbance's target (any body by name) and its F: the full
# wrench [fx, fy, fz, mx, my, mz] in 3-D, [fx, fy, tau] in 2-D
CASES = [("scenarios/lar-spatial.json", "LCM", [2e4] * 3 + [1.6e6] * 3, "CPM", [300, 0, 80, 20, -15, 20]),
         ("scenarios/chain-3.json", "tip", [2e4] * 6, "tip", [30, -20, 40, 2, 3, -1]),
         ("scenarios/planar-2x6.json", "micro", [2e5, 2e5, 0, 0, 0, 2e5], "micro", [300, 0, 20])]   # dim 2: 6 gains, x, y, about z used


async def session(srv, body, kp, target, F):
    ws = await connect(srv)
    await hello(ws)
    n = 0

    async def req(msg):
        nonlocal n
        n += 1
        r = await request(ws, dict(msg, id=f"c{n}"))
        check(r["type"] == "ack", f"{msg}: {r}")

    await states(ws, 0.3)
    await req({"type": "set_gains", "body": body, "kp": kp, "kd": kp})
    await req({"type": "disturbance", "target": target, "kind": "pulse", "F": F, "duration": 0.4})
    await states(ws, 0.3)
    await req({"type": "pause"})
    await req({"type": "step", "n": 3})
    await req({"type": "step", "dt": 0.0123})
    await req({"type": "resume"})
    await states(ws, 0.3)
    await req({"type": "reset"})
    await states(ws, 0.3)
    await close(ws)
    return n


def one(path, body, kp, target, F, tmp):
    name = os.path.basename(path)[:-5]
    rec, live = os.path.join(tmp, name + ".jsonl"), os.path.join(tmp, name + ".csv")
    srv = Server("--scenario", path, "--time-scale", "10", "--record", rec, "--record-csv", live)
    try:
        n = asyncio.run(session(srv, body, kp, target, F))
    finally:
        srv.stop()
        err = srv.stderr()
        srv.tmp.cleanup()
    check("Sanitizer" not in err and "runtime error:" not in err, f"server stderr:\n{err[-3000:]}")
    out = os.path.join(tmp, name + "-replay")
    p = subprocess.run([mmsim_path(), "run", "--replay", rec, "--out", out], capture_output=True, text=True, timeout=120)
    check(p.returncode == 0, f"{name}: replay exit {p.returncode}: {p.stderr}")
    ref = os.path.join(tmp, name + "-run")
    q = subprocess.run([mmsim_path(), "run", "--scenario", path, "--duration", "0.1", "--out", ref],
                       capture_output=True, text=True, timeout=120)
    check(q.returncode == 0, f"{name}: mmsim run: {q.stderr}")
    head = open(live).readline()
    check(head == open(os.path.join(ref, "run.csv")).readline(), f"{name}: live header {head[:120]}")
    rows = sum(1 for _ in open(live)) - 1
    check(rows > 20, f"{name}: only {rows} live rows")
    a, b = open(os.path.join(out, "run.csv")).readlines(), open(live).readlines()
    if not filecmp.cmp(os.path.join(out, "run.csv"), live, shallow=False):
        first = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
        hdr = a[0].strip().split(",")
        if first < min(len(a), len(b)):
            cols = [f"{hdr[k]}: {x} vs {y}" for k, (x, y) in enumerate(zip(a[first].split(","), b[first].split(","))) if x != y]
            print(f"{name}: differing columns at line {first + 1}: {cols[:6]}")
        check(False, f"{name}: replayed run.csv differs from the live one at line {first + 1} ({len(a)} vs {len(b)} "
                     f"lines):\n  {a[first][:150] if first < len(a) else ''}\n  {b[first][:150] if first < len(b) else ''}")
    print(f"{name}: {n} commands, {rows} live rows with mmsim run's header, the replay's run.csv byte-identical")


async def full_disk_session(srv):
    ws = await connect(srv)
    await hello(ws)
    got = await states(ws, 0.5)
    await close(ws)
    return got


def full_disk():
    srv = Server("--scenario", "scenarios/lar-spatial.json", "--time-scale", "10", "--record-csv", "/dev/full")
    try:
        got = asyncio.run(full_disk_session(srv))
        check(len(got) > 3 and srv.alive(), f"{len(got)} frames on a full disk")
    finally:
        srv.stop()
        err = srv.stderr()
        srv.tmp.cleanup()
    check("--record-csv" in err, f"csv failure not reported: {err[-300:]}")
    print(f"--record-csv /dev/full on a spatial main: reported, {len(got)} frames streamed")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        for path, body, kp, target, F in CASES:
            one(path, body, kp, target, F, tmp)
    full_disk()
    print("ok")


if __name__ == "__main__":
    main()
