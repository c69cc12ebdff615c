# AsyncAPI description of the mmsim websocket channel; the prose is in README.md.
asyncapi: '2.6.0'
id: 'urn:mmsim:protocol:mmsim.v1'
info:
  title: mmsim simulation server
  version: 'mmsim.v1'
  description: >-
    Real-time closed-loop simulation of the planar macro-micro cable robot of Taghirad and
    Nahon (2008). The server streams state frames at each client's rate and accepts
    commands (gains, disturbances, pause/step/resume/reset, time scale, trajectory,
    resolver). Angles are in degrees in members named *_deg, everything else is SI.
defaultContentType: application/json
servers:
  local:
    url: '127.0.0.1:8080'
    protocol: ws
    description: mmsim serve --bind 127.0.0.1 --port 8080
    bindings:
      ws:
        bindingVersion: '0.1.0'
channels:
  /ws:
    description: >-
      One websocket per client, subprotocol mmsim.v1 (Sec-WebSocket-Protocol), text frames
      holding one JSON object each, at most 65536 bytes (larger: error too_large, close 1009).
      With mmsim serve --token, the query string ?token=TOKEN (or an auth message) lets a
      client change the simulation; the server closes every client with 1001 when it stops.
      /ws joins the room main; /ws?room=ID joins room ID (404 if there is none).
    bindings:
      ws:
        bindingVersion: '0.1.0'
        method: GET
        headers:
          type: object
          properties:
            Sec-WebSocket-Protocol:
              type: string
              const: mmsim.v1
    subscribe:
      operationId: receiveFromServer
      summary: Messages the server sends (hello first, then state frames, events and replies).
      message:
        oneOf:
          - $ref: '#/components/messages/hello'
          - $ref: '#/components/messages/state'
          - $ref: '#/components/messages/event'
          - $ref: '#/components/messages/ack'
          - $ref: '#/components/messages/error'
          - $ref: '#/components/messages/rooms'
          - $ref: '#/components/messages/scenario'
    publish:
      operationId: sendToServer
      summary: Requests a client may send; each may carry an id echoed by the reply.
      message:
        oneOf:
          - $ref: '#/components/messages/subscribe'
          - $ref: '#/components/messages/set_gains'
          - $ref: '#/components/messages/disturbance'
          - $ref: '#/components/messages/clear_disturbances'
          - $ref: '#/components/messages/pause'
          - $ref: '#/components/messages/resume'
          - $ref: '#/components/messages/reset'
          - $ref: '#/components/messages/step'
          - $ref: '#/components/messages/set_time_scale'
          - $ref: '#/components/messages/set_trajectory'
          - $ref: '#/components/messages/set_resolver'
          - $ref: '#/components/messages/set_controller'
          - $ref: '#/components/messages/get_state'
          - $ref: '#/components/messages/ping'
          - $ref: '#/components/messages/auth'
          - $ref: '#/components/messages/create_room'
          - $ref: '#/components/messages/join_room'
          - $ref: '#/components/messages/leave_room'
          - $ref: '#/components/messages/list_rooms'
          - $ref: '#/components/messages/close_room'
          - $ref: '#/components/messages/get_scenario'
components:
  messages:
    hello:
      name: hello
      title: "hello: first message on every connection"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/hello.json'
      examples:
        - payload: {"type": "hello", "protocol": "mmsim.v1", "server": "mmsim 0.1.0", "client_id": 7, "t": 3.2, "paused": false, "failed": false, "time_scale": 1, "resolver": "pinv", "params": {"R_A": 900, "R_B": 10, "R_a": 10, "R_b": 2, "theta_A_deg": [-135, -45, 45, 135], "theta_B_deg": [-45, -135, 135, 45], "theta_a_deg": [-45, 45, 135, -135], "theta_b_deg": [45, -45, -135, 135], "M": 2500, "I_M": 350000, "rho_M": 0.215, "m": 500, "I_m": 2000, "rho_m": 0.1, "tau_A_max": 5000, "tau_a_max": 50}, "robot": {"name": "paper-2x4rpr", "dim": 2, "gravity": [0, 0], "workspace": true, "bodies": [{"name": "macro", "mass": 2500, "inertia": 350000, "position": [0, 0]}, {"name": "micro", "mass": 500, "inertia": 2000, "position": [0, 0]}], "cables": [{"name": "A1", "anchor": "ground", "anchor_point": [-636.3961030678927, -636.3961030678928], "body": "macro", "point": [7.0710678118654755, -7.071067811865475], "density": 0.215, "tension_limits": [-5000, 5000]}, {"name": "A2", "anchor": "ground", "anchor_point": [636.3961030678928, -636.3961030678927], "body": "macro", "point": [-7.071067811865475, -7.0710678118654755], "density": 0.215, "tension_limits": [-5000, 5000]}, {"name": "A3", "anchor": "ground", "anchor_point": [636.3961030678928, 636.3961030678927], "body": "macro", "point": [-7.071067811865475, 7.0710678118654755], "density": 0.215, "tension_limits": [-5000, 5000]}, {"name": "A4", "anchor": "ground", "anchor_point": [-636.3961030678927, 636.3961030678928], "body": "macro", "point": [7.0710678118654755, 7.071067811865475], "density": 0.215, "tension_limits": [-5000, 5000]}, {"name": "a1", "anchor": "macro", "anchor_point": [7.0710678118654755, -7.071067811865475], "body": "micro", "point": [1.4142135623730951, 1.414213562373095], "density": 0.1, "tension_limits": [-50, 50]}, {"name": "a2", "anchor": "macro", "anchor_point": [7.0710678118654755, 7.071067811865475], "body": "micro", "point": [1.4142135623730951, -1.414213562373095], "density": 0.1, "tension_limits": [-50, 50]}, {"name": "a3", "anchor": "macro", "anchor_point": [-7.071067811865475, 7.0710678118654755], "body": "micro", "point": [-1.414213562373095, -1.4142135623730951], "density": 0.1, "tension_limits": [-50, 50]}, {"name": "a4", "anchor": "macro", "anchor_point": [-7.071067811865475, -7.0710678118654755], "body": "micro", "point": [-1.414213562373095, 1.4142135623730951], "density": 0.1, "tension_limits": [-50, 50]}], "loads": []}, "scenario": {"name": "paper", "duration": 15, "end_mode": "restart", "waypoints": [{"t": 0, "macro": {"x": 0, "y": 0, "phi_deg": 0}, "micro": {"x": 0, "y": 0, "psi_deg": 0}}, {"t": 10, "macro": {"x": 1, "y": 1, "phi_deg": -5}, "micro": {"x": 1, "y": 1, "psi_deg": -5}}], "disturbances": [{"target": "macro", "kind": "gust", "start": 0, "duration": 0}]}, "gains": {"macro": {"kp": [1000000.0, 1000000.0, 1000000.0], "kd": [100000000.0, 100000000.0, 100000000.0]}, "micro": {"kp": [100000.0, 100000.0, 100000.0], "kd": [10000000.0, 10000000.0, 10000000.0]}}, "limits": {"max_message_bytes": 65536, "gain_max": 10000000000.0, "force_limit": 100000, "time_scale_max": 100, "step_n_max": 10000, "step_dt_max": 60, "max_waypoints": 64, "max_disturbances": 16, "gust_max_components": 64, "tau_max": [5000, 50], "tau_min": [100, 1]}, "rates": {"default_hz": 30, "min_hz": 1, "max_hz": 120}, "state_fields": ["macro", "micro", "desired", "error", "cables", "disturbance", "solver"], "room": {"id": "main", "name": "main", "clock": "realtime"}, "run_state": "running", "pause_reason": null, "failure": null, "lap": 0}
    state:
      name: state
      title: "state: one simulation frame"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/state.json'
      examples:
        - payload: {"type": "state", "seq": 1024, "t": 0.75, "wall_time": 1718000000.123456, "paused": false, "failed": false, "time_scale": 1, "rtf": 1.0, "macro": {"x": 0.0160369, "y": 0.0160344, "phi_deg": -0.0793539, "xd": 0.0416333, "yd": 0.0416309, "phid_deg": -0.207141}, "micro": {"x": 0.0160292, "y": 0.0160292, "psi_deg": -0.0801145, "xd": 0.0416225, "yd": 0.0416225, "psid_deg": -0.208074}, "desired": {"macro": {"x": 0.0160313, "y": 0.0160313, "phi_deg": -0.0801562}, "micro": {"x": 0.0160313, "y": 0.0160313, "psi_deg": -0.0801562}}, "error": {"macro": {"x": -5.63554e-06, "y": -3.19239e-06, "phi_deg": -0.000802343}, "micro": {"x": 2.08419e-06, "y": 2.08744e-06, "psi_deg": -4.17298e-05}}, "bodies": [{"name": "macro", "p": [0.0160369, 0.0160344, 0], "q": [1.0, 0, 0, -0.000692493], "euler_deg": [0, 0, -0.0793539], "v": [0.0416333, 0.0416309, 0], "w": [0, 0, -0.00361528], "p_des": [0.0160313, 0.0160313, 0], "q_des": [1.0, 0, 0, -0.000699495], "err_mm": 0.00647694, "rot_err_deg": 0.000802343}, {"name": "micro", "p": [0.0160292, 0.0160292, 0], "q": [1.0, 0, 0, -0.000699131], "euler_deg": [0, 0, -0.0801145], "v": [0.0416225, 0.0416225, 0], "w": [0, 0, -0.00363158], "p_des": [0.0160313, 0.0160313, 0], "q_des": [1.0, 0, 0, -0.000699495], "err_mm": 0.00294979, "rot_err_deg": 4.17298e-05}], "cables": {"A": [[-636.396, -636.396, 0], [636.396, -636.396, 0], [636.396, 636.396, 0], [-636.396, 636.396, 0], [7.0773, -7.06482, 0], [7.09689, 7.0773, 0], [-7.04523, 7.09689, 0], [-7.06482, -7.04523, 0]], "B": [[7.0773, -7.06482, 0], [-7.06482, -7.04523, 0], [-7.04523, 7.09689, 0], [7.09689, 7.0773, 0], [1.43222, 1.42826, 0], [1.42826, -1.40016, 0], [-1.40016, -1.39621, 0], [-1.39621, 1.43222, 0]], "length": [900.064, 900.069, 900.019, 900.07, 10.198, 10.1981, 10.198, 10.1981], "angle_deg": [44.3634, 135.635, -135.637, -44.362, 123.611, -123.769, -56.3894, 56.2306], "tension": [532.568, -124.32, -445.493, 37.2721, 4.95495, 18.1213, -2.67037, -20.4059], "tension_cmd": [532.568, -124.32, -445.493, 37.2721, 4.95495, 18.1213, -2.67037, -20.4059], "saturated": [false, false, false, false, false, false, false, false], "push": [false, true, true, false, false, false, true, true], "infeasible": false}, "disturbance": {"F_D": [984.1, 739.859, 0], "F_d": [0, 0, 0], "F_ext": [[984.1, 739.859, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0]]}, "solver": {"steps": 80, "residual_evals": 120, "jacobian_evals": 18, "error_test_fails": 4, "nonlin_conv_fails": 0, "reinits": 0, "last_step": 0.0410144, "wall_s": 0.000692714, "push_time": 0.75, "saturated_time": 0, "infeasible_time": 0, "quat_drift": 1.11022e-16}, "skipped": 0}
    event:
      name: event
      title: "event: a change, broadcast to every client"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/event.json'
      examples:
        - payload: {"type": "event", "event": "gains_changed", "t": 5.1, "source": 7, "stage": "micro", "kp": [200000.0, 200000.0, 200000.0], "kd": [10000000.0, 10000000.0, 10000000.0]}
        - summary: trajectory_changed in a spatial room (every body by name, absolute times)
          payload: {"type": "event", "event": "trajectory_changed", "t": 2.0, "source": 3, "waypoints": [{"t": 2, "bodies": {"LCM": {"p": [0, 0, 500], "rotation_deg": [0, 0, 0]}, "CPM": {"p": [0, 0, 500], "rotation_deg": [0, 0, 0]}}}, {"t": 7, "bodies": {"LCM": {"p": [5, 0, 500], "rotation_deg": [0, 0, 2]}, "CPM": {"p": [0, 0, 500], "rotation_deg": [0, 0, 0]}}}]}
        - payload: {"type": "event", "event": "controller_changed", "t": 9.0, "source": 7, "controller": {"law": "pd", "cable_model": "robot"}}
    ack:
      name: ack
      title: "ack: reply to an accepted command"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/ack.json'
      examples:
        - payload: {"type": "ack", "id": 12, "command": "set_gains", "t": 5.1}
    error:
      name: error
      title: "error: reply to a rejected message"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/error.json'
      examples:
        - payload: {"type": "error", "code": "out_of_range", "field": "kp[0]", "message": "kp[0]: must be in [0, 1e+10] (got -5)", "id": 12}
        - summary: set_controller in a planar room
          payload: {"type": "error", "code": "unsupported", "field": "controller", "message": "controller: a planar room runs the paper's pd; other laws run in rooms of scenarios with a \"controller\" (the generic model)", "id": 22}
        - summary: set_trajectory naming a body the robot does not have
          payload: {"type": "error", "code": "bad_field", "field": "waypoints[0].bodies.LXM", "message": "waypoints[0].bodies.LXM: the robot has no body of that name (bodies: LCM CPM)", "id": 23}
    subscribe:
      name: subscribe
      title: "subscribe: set this client's frame rate and fields"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/subscribe.json'
      examples:
        - payload: {"type": "subscribe", "id": 1, "rate_hz": 60, "fields": ["macro", "micro", "error", "cables"]}
    set_gains:
      name: set_gains
      title: "set_gains: PD gains of one stage (SI per radian)"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/set_gains.json'
      examples:
        - payload: {"type": "set_gains", "id": 2, "stage": "micro", "kp": [200000.0, 200000.0, 200000.0], "kd": [10000000.0, 10000000.0, 10000000.0]}
        - summary: a spatial room (kp, kd of 6 per body, by stage or body name)
          payload: {"type": "set_gains", "id": 21, "body": "CPM", "kp": [50000, 50000, 50000, 200000, 200000, 200000], "kd": [10000, 10000, 10000, 40000, 40000, 40000]}
    disturbance:
      name: disturbance
      title: "disturbance: add a force/torque (a wrench) on a body"
      summary: "target: macro, micro (bodies 0 and 1) or, in a spatial room, any body's name; F, mean, sigma: [fx, fy, tau], or in a room of a 3-D robot the full wrench [fx, fy, fz, mx, my, mz] (3 numbers are refused there, field F or mean)"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/disturbance.json'
      examples:
        - payload: {"type": "disturbance", "id": 3, "target": "micro", "kind": "step", "F": [20, 0, 0]}
        - payload: {"type": "disturbance", "id": 4, "target": "LCM", "kind": "step", "F": [0, 0, 500, 0, 0, 20]}
    clear_disturbances:
      name: clear_disturbances
      title: "clear_disturbances: remove every disturbance"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/clear_disturbances.json'
      examples:
        - payload: {"type": "clear_disturbances", "id": 4}
    pause:
      name: pause
      title: "pause: stop the clock"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/pause.json'
      examples:
        - payload: {"type": "pause", "id": 5}
    resume:
      name: resume
      title: "resume: restart the clock"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/resume.json'
      examples:
        - payload: {"type": "resume", "id": 6}
    reset:
      name: reset
      title: "reset: back to the scenario's initial state"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/reset.json'
      examples:
        - payload: {"type": "reset", "id": 7}
    step:
      name: step
      title: "step: advance while paused"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/step.json'
      examples:
        - payload: {"type": "step", "id": 8, "n": 3}
    set_time_scale:
      name: set_time_scale
      title: "set_time_scale: simulation seconds per wall second"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/set_time_scale.json'
      examples:
        - payload: {"type": "set_time_scale", "id": 10, "time_scale": 0.5}
    set_trajectory:
      name: set_trajectory
      title: "set_trajectory: new desired motion"
      summary: "waypoints of the paper's stages (macro, micro: planar rooms) or body-named ones for any robot: {t, bodies: {NAME: {p, rotation_deg}}}, p in m (world; [x, y] in 2-D), rotation_deg the world rotation vector from the home orientation (one angle about z in 2-D); a body a waypoint does not name holds its pose of the waypoint before (at the first one, its desired pose of now); between waypoints the cubic rest-to-rest law of the scenario's trajectory; relative: t from now"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/set_trajectory.json'
      examples:
        - summary: body-named (every robot)
          payload: {"type": "set_trajectory", "id": 12, "relative": true, "waypoints": [{"t": 0, "bodies": {"LCM": {"p": [0, 0, 500], "rotation_deg": [0, 0, 0]}}}, {"t": 5, "bodies": {"LCM": {"p": [5, 0, 500], "rotation_deg": [0, 0, 2]}}}]}
        - payload: {"type": "set_trajectory", "id": 11, "relative": true, "waypoints": [{"t": 0, "macro": {"x": 1, "y": 1, "phi_deg": -5}}, {"t": 5, "macro": {"x": 0, "y": 0, "phi_deg": 0}, "micro": {"x": 0, "y": 0, "psi_deg": 0}}]}
    set_resolver:
      name: set_resolver
      title: "set_resolver: redundancy resolution"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/set_resolver.json'
      examples:
        - payload: {"type": "set_resolver", "id": 12, "resolver": "feasible"}
    set_controller:
      name: set_controller
      title: "set_controller: the control law of a room on the generic model (announced as the event controller_changed)"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/set_controller.json'
      examples:
        - payload: {"type": "set_controller", "id": "ctl-1", "controller": {"law": "ctc", "omega_n": {"LCM": [1, 1, 1, 2, 2, 2], "CPM": 4}, "zeta": 1}}
        - payload: {"type": "set_controller", "id": "ctl-2", "controller": {"law": "pd", "cable_model": "robot"}}
    get_state:
      name: get_state
      title: "get_state: ask for the latest state"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/get_state.json'
      examples:
        - payload: {"type": "get_state", "id": 13}
    get_scenario:
      name: get_scenario
      title: "get_scenario: the room's scenario as it runs now (reply: scenario)"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/get_scenario.json'
      examples:
        - payload: {"type": "get_scenario", "id": "gs-1"}
    scenario:
      name: scenario
      title: "scenario: the room's scenario file as it runs now (reply to get_scenario)"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/scenario.json'
      examples:
        - payload: {"type": "scenario", "id": "gs-1", "room": "main", "t": 7.25, "scenario": {"name": "still", "trajectory": {"waypoints": [{"t": 0, "X": [0, 0, 0]}]}, "disturbances": [{"kind": "step", "target": "micro", "start": 1, "duration": 0, "F": [20, 0, 0]}], "gains": {"macro": {"kp": [1e6, 1e6, 1e6], "kd": [1e8, 1e8, 1e8]}, "micro": {"kp": [1e5, 1e5, 1e5], "kd": [1e7, 1e7, 1e7]}}, "resolver": "pinv", "duration": 15, "end": "restart"}}
    ping:
      name: ping
      title: "ping: round-trip check"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/ping.json'
      examples:
        - payload: {"type": "ping", "id": "p-1"}
    auth:
      name: auth
      title: "auth: present the access token (mmsim serve --token)"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/auth.json'
      examples:
        - payload: {"type": "auth", "id": "a-1", "token": "correct-horse-battery-staple"}
    rooms:
      name: rooms
      title: "rooms: the rooms of the server (reply to list_rooms)"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/rooms.json'
      examples:
        - payload: {"type": "rooms", "id": "ls-1", "rooms": [{"id": "main", "name": "main", "clock": "realtime", "t": 7.25, "clients": 2, "failed": false, "run_state": "running", "failure": null, "lap": 3}, {"id": "r1", "name": "gain study", "clock": "lockstep", "t": 0.5, "clients": 1, "failed": false, "run_state": "ready", "failure": null, "lap": 0}]}
    create_room:
      name: create_room
      title: "create_room: a room with its own simulation, realtime or lock-step"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/create_room.json'
      examples:
        - payload: {"type": "create_room", "id": "c-1", "scenario": "paper", "clock": "lockstep", "name": "gain study"}
    join_room:
      name: join_room
      title: "join_room: watch and command another room"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/join_room.json'
      examples:
        - payload: {"type": "join_room", "id": "j-1", "room": "r1"}
    leave_room:
      name: leave_room
      title: "leave_room: back to main"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/leave_room.json'
      examples:
        - payload: {"type": "leave_room", "id": "l-1"}
    list_rooms:
      name: list_rooms
      title: "list_rooms: ask for the room list"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/list_rooms.json'
      examples:
        - payload: {"type": "list_rooms", "id": "ls-1"}
    close_room:
      name: close_room
      title: "close_room: close a room (not main)"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/close_room.json'
      examples:
        - payload: {"type": "close_room", "id": "x-1", "room": "r1"}
