#!/usr/bin/env bash
# Load bench of `mmsim serve` (issues 5 and 7), called by `make bench` with the mmsim binary.
# First the paper scenario on this build beside a build of the previous release
# (bench/run-prev-bench.sh, issue 20). Then for each N in BENCH_CLIENTS (default "100 500 1000")
# start the server on the paper scenario on a free loopback port, connect N watching websocket
# clients at the default 30 Hz plus BENCH_COMMANDERS (default 5) commanding clients sending
# BENCH_RATE (default 10) commands a second each (bench/fanout_client.c, compiled here), and
# report frames per second received, p50/p99 frame age (state built -> client receipt), whether
# the simulation kept real time, the command round trip (sent -> ack, p50/p99), server CPU (% of
# one core) and RSS.
# Then SIGTERM with 1000 clients connected (the time to exit), and 300 watchers at 120 Hz over
# 1..32 distinct subscriptions (server CPU, encodes per tick).
# Then the rooms: lock-step round trips with bench/lockstep_client.c and bench/python_lockstep.py,
# and 16 realtime rooms plus a lock-step room at once (bench/rooms_bench.py: frame rate, real
# time, CPU per room); /healthz under a flood of "/dev/zero" robots (bench/robot_flood_bench.py);
# a realtime spatial LAR room (bench/spatial_room_bench.py: rate, real time, CPU) and lock-step
# LAR round trips (lockstep_client.c); the LAR on catenary and on lumped tethers with 100 watchers
# (server CPU);
# frame gaps, /healthz and SIGTERM during a 60 s step at gains 1e10 (bench/budget_bench.py).
# Loopback only, bounded: BENCH_SECONDS (default 10) of measurement per run, about 3 minutes in all.
# Fails if a client could not connect or the server died; otherwise it reports.
# usage: bench/run-bench.sh PATH/TO/mmsim
set -euo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
case "$mmsim" in /*) ;; *) mmsim="$PWD/$mmsim" ;; esac
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
clients=${BENCH_CLIENTS:-100 500 1000}
seconds=${BENCH_SECONDS:-10}
commanders=${BENCH_COMMANDERS:-5}
rate=${BENCH_RATE:-10}
out=$(dirname "$mmsim")/bench
mkdir -p "$out"
client=$out/fanout_client
cc -std=c11 -Wall -Wextra -pedantic -Wmissing-prototypes -Werror -O2 -D_POSIX_C_SOURCE=200809L \
  bench/fanout_client.c -o "$client" $(pkg-config --libs libwebsockets) -lm
tmp=$(mktemp -d)
srv_pid=
cleanup() { [ -n "$srv_pid" ] && kill "$srv_pid" 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT

ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
# `mmsim serve ARGS` on a free loopback port: sets srv_pid and port (exits if it does not start)
start_server() {
  "$mmsim" serve --bind 127.0.0.1 --port 0 "$@" >"$tmp/serve.out" 2>"$tmp/serve.err" &
  srv_pid=$!
  port=
  for _ in $(seq 100); do
    port=$(sed -n 's|^mmsim: serving http://127.0.0.1:\([0-9]*\)/.*|\1|p' "$tmp/serve.out")
    [ -n "$port" ] && break
    sleep 0.1
  done
  [ -n "$port" ] || { echo "run-bench: server did not start: $(cat "$tmp/serve.err")" >&2; exit 1; }
}
hz=$(getconf CLK_TCK)
status=0
# the paper scenario against a build of the previous release (issue 20: the one model at least
# as fast as the planar stack was)
bash bench/run-prev-bench.sh "$mmsim" || status=1
echo
echo "load bench: $(nproc) cores, ${seconds} s per run, watchers at 30 Hz on the paper scenario," \
  "plus $commanders commanding clients at $rate commands/s each"
echo "(the rows marked LAR room: the same on scenarios/lar-spatial.json, 16 cables and two 6-DOF bodies a frame)"
printf '%7s %11s %9s %9s %9s %9s %9s %9s %8s %8s %9s\n' clients frames/s "Hz min" "age p50" "age p99" \
  "sim/wall" "rtt p50" "rtt p99" "CPU %" "RSS MB" "peak MB"
# the paper room at each N, then the LAR room (issue 20: 1000 clients at 30 Hz within one core)
lar_clients=${BENCH_LAR_CLIENTS:-1000}
runs=""
for n in $clients; do runs="$runs paper:$n"; done
for n in $lar_clients; do runs="$runs lar:$n"; done
for run in $runs; do
  n=${run#*:}
  scen=()
  [ "${run%%:*}" = lar ] && scen=(--scenario scenarios/lar-spatial.json)
  start_server "${scen[@]}"
  c0=$(ticks "$srv_pid"); w0=$(date +%s%N)
  if ! "$client" "$port" "$n" "$seconds" "$commanders" "$rate" >"$tmp/run.json" 2>"$tmp/run.err"; then
    echo "run-bench: N=$n: $(tail -n 3 "$tmp/run.err")" >&2
    status=1
  fi
  c1=$(ticks "$srv_pid"); w1=$(date +%s%N)
  rss=$(awk '/^VmRSS/ {print $2}' "/proc/$srv_pid/status")
  hwm=$(awk '/^VmHWM/ {print $2}' "/proc/$srv_pid/status")
  kill -TERM "$srv_pid"
  wait "$srv_pid" || { echo "run-bench: server exited $? (N=$n)" >&2; status=1; }
  srv_pid=
  python3 - "$tmp/run.json" "$n" "$c0" "$c1" "$w0" "$w1" "$hz" "$rss" "$hwm" "${run%%:*}" <<'PY' || status=1
import json, sys
run, n, c0, c1, w0, w1, hz, rss, hwm, room = sys.argv[1:]
r = json.loads(open(run).read())
cpu = 100.0 * (float(c1) - float(c0)) / float(hz) / ((int(w1) - int(w0)) / 1e9)
print(f"{int(n):7d} {r['frames_per_s']:11.0f} {r['client_hz_min']:9.2f} {r['age_p50_ms']:7.2f}ms "
      f"{r['age_p99_ms']:7.2f}ms {r['sim_s_per_wall_s']:9.4f} {r['rtt_p50_ms']:7.2f}ms "
      f"{r['rtt_p99_ms']:7.2f}ms {cpu:8.1f} {int(rss) / 1024:8.1f} {int(hwm) / 1024:9.1f}"
      f"{'  (LAR room)' if room == 'lar' else ''}")
notes = []
if r["connected"] < int(n):
    notes.append(f"only {r['connected']} of {n} connected")
if r["frames_per_s"] < 0.95 * 30 * int(n):
    notes.append(f"frames/s below 95% of {30 * int(n)}")
if abs(r["sim_s_per_wall_s"] - 1) > 0.02:
    notes.append("simulation not real time")
if r["acks"] < 0.95 * r["commands"] - r["commanders"] or r["errors"]:
    notes.append(f"{r['acks']} acks and {r['errors']} errors for {r['commands']} commands")
if r["rtt_p99_ms"] > 2 * 1000 / 30 + r["age_p99_ms"]:
    notes.append("command round trip p99 above two frame periods")
for x in notes:
    print(f"        N={n}: {x}")
sys.exit(1 if r["connected"] < int(n) else 0)
PY
done
echo "frames/s: state frames received by the watching clients; age: client receipt minus the"
echo "frame's wall_time; sim/wall: simulated seconds per wall second seen by client 0; rtt: a"
echo "command (set_time_scale, applied at the next tick) sent until its ack arrived (one frame"
echo "period = 33.3 ms); CPU: of one core."

# SIGTERM under load (issue 11): BENCH_SIGTERM_N (default 1000) watchers and 5 commanders on
# the server, then SIGTERM: how long until it exited, and its exit status (0 expected)
sig_n=${BENCH_SIGTERM_N:-1000}
start_server
"$client" "$port" "$sig_n" 10 5 10 >"$tmp/sig.json" 2>"$tmp/sig.err" &
client_pid=$!
for _ in $(seq 150); do
  [ "$(curl -s "http://127.0.0.1:$port/healthz" | sed -n 's/.*"clients":\([0-9]*\).*/\1/p')" = "$((sig_n + 5))" ] && break
  sleep 0.1
done
sleep 2
clients=$(curl -s "http://127.0.0.1:$port/healthz" | sed -n 's/.*"clients":\([0-9]*\).*/\1/p')
t0=$(date +%s%N)
kill -TERM "$srv_pid"
rc=0
wait "$srv_pid" || rc=$?
t1=$(date +%s%N)
srv_pid=
wait "$client_pid" || true
echo
echo "SIGTERM with $clients clients connected (load average $(cut -d' ' -f1 /proc/loadavg)):" \
  "exit $rc after $(( (t1 - t0) / 1000000 )) ms"
[ "$rc" = 0 ] || status=1

# distinct subscriptions (issue 11): BENCH_FANOUT_N (default 300) watchers at 120 Hz split
# over 1..32 distinct field sets; a state frame is encoded once per set and tick, so CPU should
# barely grow with the number of sets
fan_n=${BENCH_FANOUT_N:-300}
echo
echo "fan-out at 120 Hz: $fan_n watchers (--rate 120) over SETS distinct subscriptions, ${seconds} s each:"
echo "(the rows marked LAR room: the same on scenarios/lar-spatial.json, 16 cables and two 6-DOF bodies a frame)"
printf '%7s %11s %9s %9s %8s %14s\n' sets frames/s "Hz min" "age p99" "CPU %" "encodes/tick"
for sets in ${BENCH_FANOUT_SETS:-1 8 16 32}; do
  start_server --rate 120
  m0=$(curl -s "http://127.0.0.1:$port/metrics")
  c0=$(ticks "$srv_pid"); w0=$(date +%s%N)
  if ! "$client" "$port" "$fan_n" "$seconds" 1 1 "$sets" 120 >"$tmp/run.json" 2>"$tmp/run.err"; then
    echo "run-bench: sets=$sets: $(tail -n 3 "$tmp/run.err")" >&2
    status=1
  fi
  c1=$(ticks "$srv_pid"); w1=$(date +%s%N)
  m1=$(curl -s "http://127.0.0.1:$port/metrics")
  kill -TERM "$srv_pid"
  wait "$srv_pid" || { echo "run-bench: server exited $? (sets=$sets)" >&2; status=1; }
  srv_pid=
  /usr/bin/python3 - "$tmp/run.json" "$sets" "$c0" "$c1" "$w0" "$w1" "$hz" "$m0" "$m1" <<'PY' || status=1
import json, sys
run, sets, c0, c1, w0, w1, hz, m0, m1 = sys.argv[1:]
r = json.loads(open(run).read())
cpu = 100.0 * (float(c1) - float(c0)) / float(hz) / ((int(w1) - int(w0)) / 1e9)
def metric(text, name):
    for line in text.splitlines():
        if line.startswith(name + " "):
            return float(line.split()[1])
    return None
e0, e1 = metric(m0, "mmsim_frames_encoded_total"), metric(m1, "mmsim_frames_encoded_total")
t0, t1 = metric(m0, "mmsim_ticks_total"), metric(m1, "mmsim_ticks_total")
per_tick = f"{(e1 - e0) / (t1 - t0):14.2f}" if e0 is not None and t1 > t0 else f"{'-':>14}"
print(f"{int(sets):7d} {r['frames_per_s']:11.0f} {r['client_hz_min']:9.2f} {r['age_p99_ms']:7.2f}ms "
      f"{cpu:8.1f} {per_tick}")
PY
done
echo "encodes/tick: mmsim_frames_encoded_total over mmsim_ticks_total across the run (connects"
echo "and the warm-up included)."

# rooms (issue 12): lock-step round trips with a C client and through the Python client, then
# 16 realtime paper rooms plus a stepped lock-step room at once
lockstep=$out/lockstep_client
cc -std=c11 -Wall -Wextra -pedantic -Wmissing-prototypes -Werror -O2 bench/lockstep_client.c -o "$lockstep"
py=python3
for cand in /usr/bin/python3 python3; do
  if "$cand" -c 'import websockets' 2>/dev/null; then py=$cand; break; fi
done
start_server
echo
echo "lock-step step round trips (dt = 10 ms, paper scenario, one client, ${seconds} s; targets:"
echo "C client >= 5000/s, Python client >= 1000/s):"
"$lockstep" "$port" "$seconds" | sed 's/^/  C client:      /' || status=1
"$py" bench/python_lockstep.py "$port" "$seconds" | sed 's/^/  Python client: /' || status=1
echo "16 realtime rooms (main + 15 created, a 30 Hz watcher each) + 1 lock-step room stepped:"
"$py" bench/rooms_bench.py "$port" "$srv_pid" "$seconds" | sed 's/^/  /' || status=1
rss=$(awk '/^VmRSS/ {print $2}' "/proc/$srv_pid/status")
echo "  server RSS after closing them: $((rss / 1024)) MB"
echo "/healthz while a client sends robot \"/dev/zero\" at the rate limit (issue 19; target <= 50 ms):"
"$py" bench/robot_flood_bench.py "$port" "$seconds" | sed 's/^/  /' || status=1
kill -TERM "$srv_pid"
wait "$srv_pid" || { echo "run-bench: server exited $? (rooms)" >&2; status=1; }
srv_pid=

# spatial rooms (issue 14): the LAR realtime in main with one 30 Hz watcher, then a lock-step
# LAR room stepped by the C client beside it
start_server --scenario scenarios/lar-spatial.json
echo
echo "spatial LAR (scenarios/lar-spatial.json, 2 bodies, 16 cables), ${seconds} s each:"
"$py" bench/spatial_room_bench.py "$port" "$srv_pid" "$seconds" | sed 's/^/  realtime main room, 30 Hz watcher: /' || status=1
"$lockstep" "$port" "$seconds" lar-spatial | sed 's/^/  lock-step LAR room, C client:      /' || status=1
kill -TERM "$srv_pid"
wait "$srv_pid" || { echo "run-bench: server exited $? (spatial)" >&2; status=1; }
srv_pid=

# the LAR on catenary tethers (issue 21) and on lumped-mass tethers (issue 22): a realtime room
# whose every frame carries the eight curves (17 points, or the 21 nodes of a lumped line), 100
# watchers at 30 Hz and one commanding client; targets: within 10 % of one core (catenary),
# within one core (lumped)
for tethers in catenary lumped; do
start_server --scenario "scenarios/lar-$tethers.json"
c0=$(ticks "$srv_pid"); w0=$(date +%s%N)
"$client" "$port" 100 "$seconds" 1 1 >"$tmp/cat.json" 2>"$tmp/cat.err" || { echo "run-bench: $tethers room: $(tail -n 3 "$tmp/cat.err")" >&2; status=1; }
c1=$(ticks "$srv_pid"); w1=$(date +%s%N)
kill -TERM "$srv_pid"
wait "$srv_pid" || { echo "run-bench: server exited $? ($tethers)" >&2; status=1; }
srv_pid=
python3 - "$tmp/cat.json" "$c0" "$c1" "$w0" "$w1" "$hz" "$tethers" <<'PY' || status=1
import json, sys
run, c0, c1, w0, w1, hz, tethers = sys.argv[1:]
r = json.loads(open(run).read())
cpu = 100.0 * (float(c1) - float(c0)) / float(hz) / ((int(w1) - int(w0)) / 1e9)
target = "<= 10 %" if tethers == "catenary" else "<= 100 %"
print(f"\nLAR on {tethers} tethers (scenarios/lar-{tethers}.json, curves in every frame): 100 watchers at 30 Hz: "
      f"{r['frames_per_s']:.0f} frames/s, slowest {r['client_hz_min']:.2f} Hz, {r['sim_s_per_wall_s']:.4f} simulated s per wall s, "
      f"server {cpu:.1f} % of one core (target {target})")
PY
done

# the worst legal command sequence (issue 11, item 1): frame gaps, /healthz and SIGTERM during a
# 60 s step at gains 1e10; the test (tests/integration/test_server_budget.py) asserts its counts
echo
echo "a 60 s step at gains 1e10 with --record-csv (targets: frame gap p99 < 100 ms, max < 250 ms;"
echo "/healthz < 50 ms; SIGTERM < 2 s):"
"$py" bench/budget_bench.py "$mmsim" | sed 's/^/  /' || status=1
exit $status
