"""protocol/examples/client.py runs against a live server: it connects, injects a step
disturbance on the micro platform, changes the micro gains, records the micro error and prints
a finite, plausible maximum (the 20 N step moves the micro platform, but by less than 1 cm).
After a solver failure it fails with the server's reason instead of printing a maximum."""
import asyncio
import re
import subprocess
import sys

from mmsim_harness import ROOT, STILL, Server, check, connect, hello, request, wait_for


async def break_solver(srv):
    ws = await connect(srv)
    await hello(ws)
    await request(ws, {"type": "disturbance", "id": 1, "target": "micro", "kind": "step", "F": [1e5, 0, 0]})
    ev = await wait_for(ws, lambda m: m.get("event") == "solver_error", 10)
    await ws.close()
    return ev["message"]


def run_client(srv, *extra):
    cmd = [sys.executable, str(ROOT / "protocol" / "examples" / "client.py"), "--url", srv.url,
           "--seconds", "2.5", *extra]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    print(p.stdout, p.stderr, sep="")
    check(p.returncode == 0, f"client.py exited {p.returncode}")
    m = re.search(r"^max micro error: (\S+) m, (\S+) deg$", p.stdout, re.M)
    check(m, "client.py did not print the maximum")
    return float(m.group(1)), p.stdout


def main():
    # the paper scenario, as a user would run it
    with Server() as srv:
        err, out = run_client(srv)
        check(0 < err < 0.01, f"max micro error {err} m")
        check("set_gains applied" in out and "disturbance applied" in out, "commands not applied")
    # standing still, the error is the disturbance's doing: 20 N against kp 2e5 -> <= 0.1 mm
    with Server(scenario=STILL) as srv:
        err, _ = run_client(srv, "--kd", "2e4")
        check(1e-6 < err < 1.2e-4, f"max micro error {err} m standing still")
    # after a solver failure: exit 1 with the server's reason, no maximum
    with Server(scenario=STILL) as srv:
        reason = asyncio.run(break_solver(srv))
        cmd = [sys.executable, str(ROOT / "protocol" / "examples" / "client.py"), "--url", srv.url, "--seconds", "1"]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
        check(p.returncode == 1 and reason in p.stderr and "max micro error" not in p.stdout,
              f"client.py after a failure: exit {p.returncode}\n{p.stdout}{p.stderr}")
        print(f"after a solver failure client.py exits 1: {p.stderr.strip()[:120]}")
    print("ok")


if __name__ == "__main__":
    main()
