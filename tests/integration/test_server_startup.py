"""How `mmsim serve` starts: `--bind localhost` listens on 127.0.0.1; on a port in use it
exits 2 and its own message comes first (libwebsockets' lines after it); started outside the
repository without --web it still serves the viewer (the web/ of the tree it was built in)."""
import os
import re
import subprocess
import tempfile
import urllib.request

from mmsim_harness import ROOT, Server, check, fail, mmsim_path


def serve(args, cwd):
    """start mmsim serve; (process, port) once it says where it serves"""
    p = subprocess.Popen([os.path.abspath(mmsim_path()), "serve", "--port", "0", *args], cwd=cwd, text=True,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    line = p.stdout.readline()
    if not line.startswith("mmsim: serving http://"):
        p.kill()
        fail(f"serve {args} in {cwd}: {line!r}, stderr {p.communicate()[1][-500:]!r}")
    return p, int(re.match(r"mmsim: serving http://[^/]*:(\d+)/", line).group(1))


def stop(p):
    p.terminate()
    check(p.wait(10) == 0, "serve did not exit 0 on SIGTERM")


def main():
    index = (ROOT / "web" / "index.html").read_bytes()
    with tempfile.TemporaryDirectory(prefix="mmsim-startup-") as tmp:
        p, port = serve(["--bind", "localhost"], tmp)
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=5) as r:
            check(r.read() == index, "outside the repository, / is not web/index.html")
        stop(p)
    with Server() as srv:
        r = subprocess.run([mmsim_path(), "serve", "--port", str(srv.port)], capture_output=True,
                           text=True, timeout=30, cwd=str(ROOT))
        print(r.stderr)
        check(r.returncode == 2, f"port in use: exit {r.returncode}")
        first = r.stderr.splitlines()[0] if r.stderr else ""
        check(first.startswith("mmsim serve: --bind/--port: cannot listen on"),
              f"port in use: the first line is {first!r}")
    print("ok")


if __name__ == "__main__":
    main()
