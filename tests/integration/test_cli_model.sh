#!/usr/bin/env bash
# `mmsim model` end to end: the central pose (equal macro cables, zero residual at rest),
# a state file and a params file, and bad input (exit 2, the key named on stderr).
# usage: test_cli_model.sh PATH/TO/mmsim
set -uo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

# central pose at rest, state on stdin
if ! echo '{"q":[0,0,0,0,0,0]}' | "$mmsim" model >"$tmp/central.json" 2>"$tmp/err"; then
  fail "mmsim model on the central pose: $(cat "$tmp/err")"
else
  /usr/bin/python3 - "$tmp/central.json" <<'PY' || fail "central pose checks"
import json, sys
out = json.load(open(sys.argv[1]))
keys = ["L", "alpha", "l", "beta", "Ld", "alphad", "ld", "betad", "Ldd", "alphadd", "ldd",
        "betadd", "J_M", "J_m", "J_Mm", "J_t", "residual", "mass_matrix", "bias"]
missing = [k for k in keys if k not in out]
assert not missing, f"missing keys {missing}"
for k in keys[:12]:
    assert len(out[k]) == 4, f"{k} has {len(out[k])} values"
for k in ["J_M", "J_m", "J_Mm"]:
    assert len(out[k]) == 4 and all(len(r) == 3 for r in out[k]), f"{k} is not 4x3"
assert len(out["J_t"]) == 8 and all(len(r) == 6 for r in out["J_t"]), "J_t is not 8x6"
assert len(out["mass_matrix"]) == 6 and all(len(r) == 6 for r in out["mass_matrix"]), "mass_matrix is not 6x6"
L = out["L"]
# symmetry of Table 1 at the central pose: every macro cable has the same length
assert all(abs(x - L[0]) <= 1e-12 * L[0] for x in L), f"L not all equal: {L}"
assert 800 < L[0] < 1000, f"L = {L[0]} m is not about R_A"
l = out["l"]
assert all(abs(x - l[0]) <= 1e-12 * l[0] for x in l), f"l not all equal: {l}"
# at rest, no tension, no disturbance: nothing moves, eq (89) holds with zero residual
assert all(abs(r) <= 1e-9 for r in out["residual"]), f"residual at rest {out['residual']}"
for k in ["Ld", "alphad", "ld", "betad", "Ldd", "alphadd", "ldd", "betadd", "bias"]:
    assert all(v == 0 for v in out[k]), f"{k} not zero at rest: {out[k]}"
M = out["mass_matrix"]
assert all(M[i][i] > 0 for i in range(6)), "mass matrix diagonal not positive"
PY
fi

# the same state from a file, and a params file: the macro cables scale with R_A
echo '{"q":[0,0,0,0,0,0],"qd":[0,0,0,0,0,0]}' >"$tmp/state.json"
echo '{"R_A": 450}' >"$tmp/params.json"
if ! "$mmsim" model --state "$tmp/state.json" --params "$tmp/params.json" >"$tmp/half.json" 2>"$tmp/err"; then
  fail "mmsim model --state --params: $(cat "$tmp/err")"
else
  /usr/bin/python3 - "$tmp/central.json" "$tmp/half.json" <<'PY' || fail "params file not applied"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert b["L"][0] < 0.6 * a["L"][0], (a["L"][0], b["L"][0])
assert b["l"] == a["l"]
PY
fi

# bad input: exit status 2 and the key in the message
check_bad() {   # expected-substring, then the mmsim model arguments; stdin from $input
  local want=$1; shift
  printf '%s' "$input" | "$mmsim" model "$@" >/dev/null 2>"$tmp/err"
  local rc=$?
  [ $rc -eq 2 ] || fail "input '$input' $*: exit $rc, expected 2"
  grep -qF -- "$want" "$tmp/err" || fail "input '$input' $*: stderr '$(cat "$tmp/err")' lacks '$want'"
}
input='{"q":[0,0,0,0,0]}';                 check_bad 'state.q: expected an array of 6 numbers'
input='{"qd":[0,0,0,0,0,0]}';              check_bad 'state.q: missing'
input='{"q":[0,0,0,0,0,0],"tau_A":[1,2]}'; check_bad 'state.tau_A: expected an array of 4 numbers'
input='{"q":[0,0,0,0,0,0],"F_d":[0,"x",0]}'; check_bad 'state.F_d'
input='{"q":[0,0,0,0,0,0],"speed":1}';     check_bad 'state.speed: unknown key'
input='{"q":[0,0,0,0,0,0]';                check_bad 'malformed JSON'
input='{"q":[0,0,0,0,0,0]}'
echo '{"M": -1}' >"$tmp/bad_params.json"
check_bad 'params.M: must be > 0 (got -1)' --params "$tmp/bad_params.json"
check_bad "cannot read '$tmp/none.json'" --state "$tmp/none.json"
check_bad "unknown option '--frobnicate'" --frobnicate
check_bad '--params needs a file name' --params

"$mmsim" model --help >/dev/null || fail "mmsim model --help"
"$mmsim" --version | grep -q '^mmsim ' || fail "mmsim --version"
"$mmsim" no-such-command 2>/dev/null; [ $? -eq 2 ] || fail "unknown command: exit status not 2"

if [ $fails -ne 0 ]; then echo "test_cli_model: $fails failure(s)" >&2; exit 1; fi
echo "test_cli_model: ok"
