#!/usr/bin/env bash
# The "Control design in the design wind" part of docs/findings.md (issue 23), called by
# scripts/report.sh after report_control.sh: the LAR's LCM gains tuned by `mmsim tune` in the
# 10 m/s design wind (scenarios/tune/lar-wind-lcm-gains.json: rigid tethers, the tension LP),
# against the printed gains, on rigid tethers, on the 50 kW winches and on catenary tethers (the
# tuned gains are those of the rigid tune; the catenary runs take minutes each). Prints markdown
# (scripts/report_control_wind.py renders it from the runs).
# usage: scripts/report_control_wind.sh PATH/TO/mmsim TMPDIR
set -euo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim TMPDIR}
tmp=${2:?usage: $0 PATH/TO/mmsim TMPDIR}/control_wind
cd "$(dirname "$0")/.."
mkdir -p "$tmp"
say() { echo "report: $*" >&2; }
run() {   # name, then mmsim run arguments
  local name=$1; shift
  say "mmsim run $*"
  "$mmsim" run --out "$tmp/$name" "$@" >"$tmp/$name.log" 2>&1 || { echo "report: mmsim run $* failed:" >&2; cat "$tmp/$name.log" >&2; exit 1; }
}
say "mmsim tune scenarios/tune/lar-wind-lcm-gains.json"
"$mmsim" tune scenarios/tune/lar-wind-lcm-gains.json --out "$tmp/tune" >"$tmp/tune.log" 2>&1 ||
  { echo "report: mmsim tune failed:" >&2; cat "$tmp/tune.log" >&2; exit 1; }
# the same scenarios with the catenary tethers and the sag-compensating tension distribution
python3 - "$tmp" scenarios/lar-wind.json "$tmp/tune/best.json" <<'PY'
import json, sys
tmp = sys.argv[1]
for name, f in (("printed", sys.argv[2]), ("tuned", sys.argv[3])):
    s = json.load(open(f))
    s["robot"] = "robots/lar-catenary.json"
    s["controller"] = {"law": "pd", "cable_model": "robot"}
    json.dump(s, open(f"{tmp}/{name}-catenary.json", "w"))
PY
lp="--resolver feasible"
run printed_pinv --scenario scenarios/lar-wind.json
run printed_rigid --scenario scenarios/lar-wind.json $lp
run printed_winches --scenario scenarios/lar-wind.json --robot robots/lar-winches.json $lp
run tuned_rigid --scenario "$tmp/tune/best.json" $lp
run tuned_winches --scenario "$tmp/tune/best.json" --robot robots/lar-winches.json $lp
# the two catenary runs (minutes each) side by side
run printed_catenary --scenario "$tmp/printed-catenary.json" $lp &
run tuned_catenary --scenario "$tmp/tuned-catenary.json" $lp
wait
python3 scripts/report_control_wind.py "$tmp"
