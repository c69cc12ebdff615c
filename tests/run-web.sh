#!/usr/bin/env bash
# Browser tests of the viewer (web/) against the REAL server: `make webtest`.
#   tests/run-web.sh path/to/mmsim
# Starts `mmsim serve` on a free loopback port, runs tests/web/viewer.test.mjs in Debian's
# chromium (headless, via playwright-core), and stops the server on exit whatever happens.
# The test kills and restarts the server itself (same port); it writes the pid of the server
# it started to $MMSIM_PIDFILE so that the trap below stops that one too.
set -u

die() { echo "run-web: $*" >&2; exit 1; }
[ $# -ge 1 ] || die "usage: tests/run-web.sh path/to/mmsim"
root=$(cd "$(dirname "$0")/.." && pwd)
mmsim=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
[ -x "$mmsim" ] || die "not an executable: $1"
command -v node >/dev/null || die "node not found (scripts/install-deps.sh installs it)"
[ -x /usr/bin/chromium ] || die "/usr/bin/chromium not found (scripts/install-deps.sh installs it)"
[ -f "$root/web/node_modules/playwright-core/package.json" ] || die "web/node_modules/playwright-core missing: run make deps"
[ -f "$root/web/node_modules/uplot/dist/uPlot.esm.js" ] || die "web/node_modules/uplot missing: run make deps"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/mmsim-webtest.XXXXXX")
pidfile=$tmp/server.pid
server_pid=
cleanup() {
  local p
  for p in $server_pid $(cat "$pidfile" 2>/dev/null); do
    kill "$p" 2>/dev/null && { for _ in 1 2 3 4 5 6 7 8 9 10; do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done; kill -9 "$p" 2>/dev/null; }
  done
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# the server's arguments (the test restarts it with the same ones and --port of the first run)
scenario=$root/tests/web/webtest.json
web=${MMSIM_WEB_DIR:-$root/web}   # another copy of the viewer (to check that the tests can fail)
args=(serve --bind 127.0.0.1 --web "$web" --scenario "$scenario")

cd "$root"
"$mmsim" "${args[@]}" --port 0 >"$tmp/server.log" 2>&1 &
server_pid=$!
disown "$server_pid" 2>/dev/null || true   # the test may kill it: no "Killed" notice from bash
echo "$server_pid" >"$pidfile"

url=
for _ in $(seq 1 100); do
  url=$(sed -n 's|^mmsim: serving \(http://[^ ]*/\).*|\1|p' "$tmp/server.log" | head -n 1)
  [ -n "$url" ] && break
  kill -0 "$server_pid" 2>/dev/null || break
  sleep 0.1
done
if [ -z "$url" ]; then
  echo "run-web: the server did not print its URL within 10 s; its output:" >&2
  sed 's/^/  | /' "$tmp/server.log" >&2
  exit 1
fi
echo "run-web: server $url (pid $server_pid, scenario tests/web/webtest.json)"

export MMSIM_BIN=$mmsim MMSIM_PIDFILE=$pidfile MMSIM_SERVER_LOG=$tmp/server.log
export MMSIM_SERVER_ARGS_JSON
MMSIM_SERVER_ARGS_JSON=$(printf '%s\n' "${args[@]}" | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>console.log(JSON.stringify(s.split("\n").filter(x=>x!==""))))')
# the README's screenshot only when asked (make screenshot): make test writes no tracked file
export MMSIM_SCREENSHOT=${MMSIM_SCREENSHOT:-}
export MMSIM_PAPER_SCENARIO=$root/scenarios/paper.json

# a liveness bound, not a speed claim: 3 min 21 s at load about 15 here, 5 min 45 s at load 21
timeout -k 5 600 node "$root/tests/web/viewer.test.mjs" "$url"
rc=$?
if [ $rc -ne 0 ]; then
  [ $rc -eq 124 ] && echo "run-web: the browser test ran over 600 s and was stopped" >&2
  echo "run-web: server output (last 40 lines):" >&2
  tail -n 40 "$tmp/server.log" | sed 's/^/  | /' >&2
  echo "run-web: FAILED" >&2
  exit 1
fi
echo "run-web: all browser tests passed"
