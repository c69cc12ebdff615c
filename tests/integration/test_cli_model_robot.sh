#!/usr/bin/env bash
# `mmsim model --robot` end to end: the robot files validate against docs/robot.schema.json, the
# paper's dim-2 robot file gives exactly today's planar output, the LAR at a random state prints
# the issue's JSON shapes with r = M [a; alpha] + h + W tau - F_ext, and bad robot files or
# states exit 2 naming the field. Uses Debian's /usr/bin/python3 (python3-jsonschema).
# usage: test_cli_model_robot.sh PATH/TO/mmsim
set -uo pipefail
mmsim=${1:?usage: $0 PATH/TO/mmsim}
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

$py - docs/robot.schema.json robots/*.json <<'PY' || fail "robot files do not validate against the schema"
import json, sys, jsonschema
schema = json.load(open(sys.argv[1]))
jsonschema.Draft7Validator.check_schema(schema)
for f in sys.argv[2:]:
    jsonschema.validate(json.load(open(f)), schema)
# the name "ground" is reserved: the schema refuses a body of that name, as the reader does
r = json.load(open("robots/paper-2x4rpr.json"))
r["bodies"][1]["name"] = "ground"
assert not jsonschema.Draft7Validator(schema).is_valid(r), "the schema takes a body named ground"
PY

# the paper's robot file is Table 1: the same bytes as the default parameters
state='{"q":[0.3,-0.2,0.01,0.25,-0.1,-0.02],"qd":[0.1,0.2,0.001,0.1,0.2,0.003],"qdd":[0.01,0.02,0.001,0.03,0.01,0.002],"tau_A":[100,200,300,400],"tau_a":[10,20,30,40]}'
echo "$state" | "$mmsim" model >"$tmp/params.json" 2>"$tmp/err" || fail "mmsim model: $(cat "$tmp/err")"
echo "$state" | "$mmsim" model --robot robots/paper-2x4rpr.json >"$tmp/robot.json" 2>"$tmp/err" ||
  fail "mmsim model --robot paper-2x4rpr: $(cat "$tmp/err")"
cmp -s "$tmp/params.json" "$tmp/robot.json" || fail "the paper robot file does not give the Table 1 output"

# the LAR at a random state
$py - >"$tmp/lar-state.json" <<'PY'
import json, math, random
random.seed(3)
def rnd(s): return [random.uniform(-s, s) for _ in range(3)]
def quat(rv):
    a = math.sqrt(sum(x * x for x in rv)); k = math.sin(a / 2) / a
    return [math.cos(a / 2)] + [k * x for x in rv]
bodies = [{"p": [p + d for p, d in zip(p0, rnd(1))], "q": quat(rnd(0.05)), "v": rnd(1), "w": rnd(0.1),
           "a": rnd(1), "alpha": rnd(0.1)} for p0 in ([0, 0, 500], [0, 0, 485])]
print(json.dumps({"bodies": bodies, "tau": [random.uniform(500, 5000) for _ in range(16)],
                  "F_ext": [[random.uniform(-100, 100) for _ in range(6)] for _ in range(2)]}))
PY
if ! "$mmsim" model --robot robots/lar-spatial.json --state "$tmp/lar-state.json" >"$tmp/lar.json" 2>"$tmp/err"; then
  fail "mmsim model --robot lar-spatial: $(cat "$tmp/err")"
else
  $py - "$tmp/lar-state.json" "$tmp/lar.json" <<'PY' || fail "LAR output shapes or r = M acc + h + W tau - F_ext"
import json, math, sys
st, out = (json.load(open(p)) for p in sys.argv[1:3])
assert len(out["cables"]) == 16
for c in out["cables"]:
    assert set(c) == {"A", "B", "L", "Ld", "Ldd", "model"} and c["model"] == "rigid", c.keys()
    assert abs(math.dist(c["A"], c["B"]) - c["L"]) <= 1e-9 * c["L"]
assert len(out["residual"]) == 2 and all(len(r) == 6 for r in out["residual"])
W, M, h = out["W"], out["mass_matrix"], out["bias"]
assert len(W) == 12 and all(len(r) == 16 for r in W)
assert len(M) == 12 and all(len(r) == 12 for r in M) and len(h) == 12
acc = [x for b in st["bodies"] for x in b["a"] + b["alpha"]]
F = [x for f in st["F_ext"] for x in f]
res = [x for r in out["residual"] for x in r]
for k in range(12):
    want = sum(M[k][j] * acc[j] for j in range(12)) + h[k] + sum(W[k][i] * st["tau"][i] for i in range(16)) - F[k]
    assert abs(want - res[k]) <= 1e-8 * max(1.0, abs(res[k])), (k, want, res[k])
# a ground tether pulls only the LCM: its column is zero in the CPM rows
assert all(W[6 + k][0] == 0 for k in range(6))
PY
fi

# bad input: exit 2 and the field in the message
check_bad() {   # expected-substring, robot file, state file
  local want=$1 robot=$2 st=$3 rc=0
  "$mmsim" model --robot "$robot" --state "$st" >/dev/null 2>"$tmp/err" || rc=$?
  [ "$rc" = 2 ] || fail "'$want': exit status $rc, want 2"
  grep -qF -- "$want" "$tmp/err" || fail "'$want' not in: $(cat "$tmp/err")"
}
$py - robots/lar-spatial.json "$tmp" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); d = sys.argv[2]
bad = json.loads(json.dumps(r)); bad["cables"][3]["density"] = -1
json.dump(bad, open(d + "/bad-density.json", "w"))
bad = json.loads(json.dumps(r)); bad["bodies"][1]["massx"] = 1
json.dump(bad, open(d + "/bad-key.json", "w"))
bad = json.loads(json.dumps(r)); bad["cables"][9]["anchor"] = "CPM"
json.dump(bad, open(d + "/bad-anchor.json", "w"))
PY
check_bad "cables[3].density: must be in [0, 100000] kg/m (got -1)" "$tmp/bad-density.json" "$tmp/lar-state.json"
check_bad "bodies[1].massx: unknown key" "$tmp/bad-key.json" "$tmp/lar-state.json"
check_bad "cables[9].anchor" "$tmp/bad-anchor.json" "$tmp/lar-state.json"
echo '{"bodies": [{"p": [0, 0, 500], "q": [1, 0, 0, 0]}]}' >"$tmp/one-body.json"
check_bad "state.bodies: expected a list of 2 bodies" robots/lar-spatial.json "$tmp/one-body.json"
echo '{"bodies": [{"p": [0, 0, 500], "q": [1, 0, 0, 0]}, {"p": [0, 0, 485], "q": [2, 0, 0, 0]}]}' >"$tmp/q.json"
check_bad "state.bodies[1].q: must be a unit quaternion" robots/lar-spatial.json "$tmp/q.json"
echo '{"bodies": [{"p": [0, 0, 500], "q": [1, 0, 0, 0]}, {"p": [0, 0, 485], "q": [1, 0, 0, 0]}], "tau": [1]}' >"$tmp/tau.json"
check_bad "state.tau: expected an array of 16 numbers" robots/lar-spatial.json "$tmp/tau.json"

[ "$fails" = 0 ] && echo "test_cli_model_robot: ok"
exit $((fails > 0))
