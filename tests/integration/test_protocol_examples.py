"""protocol/: every schema is a valid draft-07 schema, every example validates against the
schema of its type, every message type has an example and an AsyncAPI entry, the README shows
every message type and error code, and schemas reject what they should (the checks are
claims that can fail: a schema that accepts anything would pass the example check)."""
import copy
import json
import re
import sys

import jsonschema

from mmsim_harness import ROOT, Validator, check

PROTO = ROOT / "protocol"
SERVER_TYPES = ["hello", "state", "event", "ack", "error", "rooms", "scenario"]
CLIENT_TYPES = ["subscribe", "set_gains", "disturbance", "clear_disturbances", "pause", "resume",
                "reset", "step", "set_time_scale", "set_trajectory", "set_resolver", "get_state",
                "ping", "auth", "create_room", "join_room", "leave_room", "list_rooms", "close_room",
                "get_scenario", "set_controller"]
EVENTS = ["disturbance_added", "disturbance_started", "disturbance_ended", "disturbances_cleared",
          "gains_changed", "paused", "resumed", "reset", "stepped", "time_scale_changed",
          "trajectory_changed", "resolver_changed", "solver_error", "end_of_run", "step_progress",
          "room_closing", "controller_changed"]
CODES = ["bad_json", "bad_type", "unknown_field", "bad_field", "not_finite", "out_of_range",
         "too_large", "not_paused", "solver_failed", "internal", "forbidden", "rate_limited",
         "not_found", "limit_reached", "wrong_clock", "end_of_run", "unsupported"]


def main():
    v = Validator()
    types = sorted(v.by_type)
    check(types == sorted(SERVER_TYPES + CLIENT_TYPES), f"schema files {types}")

    examples = {}
    for p in sorted((PROTO / "examples").glob("*.json")):
        m = json.loads(p.read_text())
        try:
            v.validate(m)
        except AssertionError as e:
            check(False, f"{p.name}: {e}")
        examples.setdefault(m["type"], []).append(m)
    for t in SERVER_TYPES + CLIENT_TYPES:
        check(t in examples, f"no example of {t}")
    got_events = {m["event"] for m in examples["event"]}
    check(got_events == set(EVENTS), f"event examples {sorted(got_events)}")
    kinds = {m["kind"] for m in examples["disturbance"]}
    check(kinds == {"step", "pulse", "ramp", "sine", "gust", "wind"}, f"disturbance examples {kinds}")

    # the README documents every message, event and error code
    readme = (PROTO / "README.md").read_text()
    for t in SERVER_TYPES + CLIENT_TYPES:
        check(re.search(rf"^### .*\b{t}\b", readme, re.M), f"README has no section for {t}")
    for name in EVENTS + CODES:
        check(f"`{name}`" in readme, f"README does not mention {name}")
    # and its JSON blocks are valid messages too
    blocks = re.findall(r"```json\n(.*?)```", readme, re.S)
    n_msgs = 0
    dec = json.JSONDecoder()
    for b in blocks:
        pos, b = 0, b.strip()
        while pos < len(b):
            m, end = dec.raw_decode(b, pos)
            pos = end
            while pos < len(b) and b[pos].isspace():
                pos += 1
            try:
                v.validate(m)
            except AssertionError as e:
                check(False, f"README example: {e}")
            n_msgs += 1
    check(n_msgs >= 30, f"only {n_msgs} messages in README examples")

    # AsyncAPI names every message and points at its schema
    api = (PROTO / "asyncapi.yaml").read_text()
    check("asyncapi: '2.6.0'" in api and "  /ws:" in api, "asyncapi.yaml is not AsyncAPI 2.6 for /ws")
    for t in SERVER_TYPES + CLIENT_TYPES:
        check(f"$ref: './schema/{t}.json'" in api, f"asyncapi.yaml lacks {t}")

    # the schemas refuse what the server refuses
    bad = [
        ({"type": "set_gains", "stage": "micro", "kp": [1, 2], "kd": [1, 2, 3]}, "short kp"),
        ({"type": "set_gains", "stage": "micro", "kp": [1, 2, -3], "kd": [1, 2, 3]}, "negative gain"),
        ({"type": "set_gains", "stage": "nano", "kp": [1, 2, 3], "kd": [1, 2, 3]}, "unknown stage"),
        ({"type": "subscribe", "rate_hz": 121}, "rate too high"),
        ({"type": "subscribe", "rate_hz": 30, "extra": 1}, "unknown member"),
        ({"type": "disturbance", "target": "micro", "kind": "pulse", "F": [1, 0, 0]}, "pulse without duration"),
        ({"type": "disturbance", "target": "micro", "kind": "step", "F": [1, 0, 0], "freq_hz": 2}, "step with freq"),
        ({"type": "disturbance", "target": "micro", "kind": "step", "F": [1e6, 0, 0]}, "force too big"),
        ({"type": "disturbance", "target": "LCM", "kind": "step", "F": [1, 0, 0, 0]}, "F of 4 numbers"),
        ({"type": "step", "n": 1, "dt": 0.1}, "both n and dt"),
        ({"type": "step"}, "neither n nor dt"),
        ({"type": "ping", "id": 1.5}, "fractional id"),
        ({"type": "set_trajectory", "waypoints": []}, "no waypoints"),
    ]
    for msg, why in bad:
        ok = not list(v.by_type[msg["type"]].iter_errors(msg))
        check(not ok, f"schema accepts a bad {msg['type']} ({why})")
    # a frame's arrays have one entry per cable (at most 64: JSON Schema cannot tie them to the
    # robot's count), and every frame has the cables' end points
    state = copy.deepcopy(examples["state"][0])
    state["cables"]["tension"] = state["cables"]["tension"] * 9
    check(list(v.by_type["state"].iter_errors(state)), "state schema accepts 72 tensions")
    state = copy.deepcopy(examples["state"][0])
    del state["cables"]["A"]
    check(list(v.by_type["state"].iter_errors(state)), "state schema accepts cables without A")
    ev = copy.deepcopy(examples["event"][0])
    ev["reason"] = "command"
    check(list(v.by_type["event"].iter_errors(ev)), "event schema accepts a stray member")
    print(f"ok: {len(types)} schemas, {sum(len(x) for x in examples.values())} examples, "
          f"{n_msgs} README messages")


if __name__ == "__main__":
    main()
