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
        - payload: {"type": "hello", "protocol": "mmsim.v1", "server": "mmsim 0.1.0", "client_id": 7, "t": 3.2, "paused": false, "failed": false, "time_scale": 1, "resolver": "pinv", "params": {"R_A": 900, "R_B": 10, "R_a": 10, "R_b": 2, "theta_A_deg": [-135, -45, 45, 135], "theta_B_deg": [-45, -135, 135, 45], "theta_a_deg": [-45, 45, 135, -135], "theta_b_deg": [45, -45, -135, 135], "M": 2500, "I_M": 350000, "rho_M": 0.215, "m": 500, "I_m": 2000, "rho_m": 0.1, "tau_A_max": 5000, "tau_a_max": 50}, "scenario": {"name": "paper", "duration": 15, "end_mode": "restart", "waypoints": [{"t": 0, "macro": {"x": 0, "y": 0, "phi_deg": 0}, "micro": {"x": 0, "y": 0, "psi_deg": 0}}, {"t": 10, "macro": {"x": 1, "y": 1, "phi_deg": -5}, "micro": {"x": 1, "y": 1, "psi_deg": -5}}], "disturbances": [{"target": "macro", "kind": "gust", "start": 0, "duration": 0}]}, "gains": {"macro": {"kp": [1000000.0, 1000000.0, 1000000.0], "kd": [100000000.0, 100000000.0, 100000000.0]}, "micro": {"kp": [100000.0, 100000.0, 100000.0], "kd": [10000000.0, 10000000.0, 10000000.0]}}, "limits": {"max_message_bytes": 65536, "gain_max": 10000000000.0, "force_limit": 100000, "time_scale_max": 100, "step_n_max": 10000, "step_dt_max": 60, "max_waypoints": 64, "max_disturbances": 16, "gust_max_components": 64, "tau_max": [5000, 50], "tau_min": [100, 1]}, "rates": {"default_hz": 30, "min_hz": 1, "max_hz": 120}, "state_fields": ["macro", "micro", "desired", "error", "cables", "disturbance", "solver"]}
    state:
      name: state
      title: "state: one simulation frame"
      schemaFormat: 'application/schema+json;version=draft-07'
      payload:
        $ref: './schema/state.json'
      examples:
        - payload: {"type": "state", "seq": 1024, "t": 4.233333, "wall_time": 1718000000.123456, "paused": false, "failed": false, "time_scale": 1, "rtf": 1.0, "macro": {"x": 0.2531, "y": 0.2533, "phi_deg": -1.2642, "xd": 0.1399, "yd": 0.1401, "phid_deg": -0.6996}, "micro": {"x": 0.2532, "y": 0.2532, "psi_deg": -1.2654, "xd": 0.14, "yd": 0.14, "psid_deg": -0.7}, "desired": {"macro": {"x": 0.2532, "y": 0.2532, "phi_deg": -1.2658}, "micro": {"x": 0.2532, "y": 0.2532, "psi_deg": -1.2658}}, "error": {"macro": {"x": 0.0001, "y": -0.0001, "phi_deg": -0.0016}, "micro": {"x": 1e-05, "y": 1e-05, "psi_deg": -0.0004}}, "cables": {"length": [1272.9, 1272.3, 1260.2, 1260.7, 8.013, 8.011, 7.986, 7.988], "angle_deg": [44.9, 134.9, -135.1, -45.1, 135.2, -134.8, -45.0, 45.2], "tension": [1520.3, 1377.1, 1623.8, 1732.5, 12.1, 9.8, 11.7, 10.3], "tension_cmd": [1520.3, 1377.1, 1623.8, 1732.5, 12.1, 9.8, 11.7, 10.3], "saturated": [false, false, false, false, false, false, false, false], "push": [false, false, false, false, false, false, false, false], "infeasible": false}, "disturbance": {"F_D": [812.5, 377.0, 0], "F_d": [0, 0, 0]}, "solver": {"steps": 5120, "residual_evals": 7311, "jacobian_evals": 402, "error_test_fails": 3, "nonlin_conv_fails": 0, "reinits": 2, "last_step": 0.0021, "wall_s": 0.93, "push_time": 0, "saturated_time": 0, "infeasible_time": 0}, "skipped": 0}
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
