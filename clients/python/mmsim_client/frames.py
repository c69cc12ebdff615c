"""Typed messages of protocol mmsim.v1 (protocol/README.md) and the flattening of a state frame
into one row of numbers by column name.

The TypedDicts below describe what the server sends; they are ``total=False`` where planar
and spatial rooms differ (a planar state has ``macro``, ``micro``, ``desired`` and ``error``;
a spatial one ``bodies``), so a script reads ``frame["t"]`` and ``frame.get("bodies")``.
"""
from __future__ import annotations

from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, TypedDict, Union

__all__ = ["RoomInfo", "Hello", "Ack", "ErrorReply", "Event", "Rooms", "Pose", "BodyState",
           "Cables", "State", "Message", "flatten"]


class RoomInfo(TypedDict, total=False):
    """A room as ``hello``, ``rooms`` and the ``create_room`` ack describe it."""
    id: str
    name: str
    clock: str
    clients: int
    t: float


class Hello(TypedDict, total=False):
    """The first message of a connection, and again after ``join_room``/``leave_room``."""
    type: str
    protocol: str
    server: str
    client_id: int
    t: float
    paused: bool
    failed: bool
    time_scale: float
    resolver: str
    params: Dict[str, Any]
    robot: Dict[str, Any]
    scenario: Dict[str, Any]
    gains: Dict[str, Any]
    limits: Dict[str, Any]
    rates: Dict[str, Any]
    state_fields: List[str]
    room: RoomInfo
    run_state: str
    pause_reason: Optional[str]
    failure: Optional[str]
    lap: int


class Ack(TypedDict, total=False):
    """The reply to an accepted request (``command`` names it; ``t`` is when it took effect)."""
    type: str
    id: Union[int, str]
    command: str
    t: float
    room: str
    name: str
    clock: str


class ErrorReply(TypedDict, total=False):
    """The reply to a refused request: a stable ``code``, the ``field`` that was wrong."""
    type: str
    id: Union[int, str]
    code: str
    field: str
    message: str


class Event(TypedDict, total=False):
    """Something changed in the room (``event``: ``gains_changed``, ``end_of_run``, ...)."""
    type: str
    event: str
    t: float
    source: int
    stage: str
    body: str
    kp: List[float]
    kd: List[float]
    message: str
    reason: str
    room: str


class Rooms(TypedDict, total=False):
    """The reply to ``list_rooms``."""
    type: str
    id: Union[int, str]
    rooms: List[RoomInfo]


class Pose(TypedDict, total=False):
    """A planar pose (m, deg) and its rates: ``phi_deg`` for macro, ``psi_deg`` for micro."""
    x: float
    y: float
    phi_deg: float
    psi_deg: float
    xd: float
    yd: float
    phid_deg: float
    psid_deg: float


class BodyState(TypedDict, total=False):
    """A body of a spatial room: pose, rates, desired pose and error (3-D distance, angle)."""
    name: str
    p: List[float]
    q: List[float]
    euler_deg: List[float]
    v: List[float]
    w: List[float]
    p_des: List[float]
    q_des: List[float]
    err_mm: float
    rot_err_deg: float


class Cables(TypedDict, total=False):
    """Every cable, macro ones first: lengths, tensions, and which are at a limit or push."""
    A: List[List[float]]
    B: List[List[float]]
    name: List[str]
    length: List[float]
    angle_deg: List[float]
    tension: List[float]
    tension_cmd: List[float]
    saturated: List[bool]
    push: List[bool]
    infeasible: bool


class State(TypedDict, total=False):
    """A state frame (the groups present depend on the room's kind and the subscription)."""
    type: str
    id: Union[int, str]
    seq: int
    t: float
    wall_time: float
    paused: bool
    failed: bool
    time_scale: float
    rtf: float
    macro: Pose
    micro: Pose
    desired: Dict[str, Pose]
    error: Dict[str, Pose]
    bodies: List[BodyState]
    cables: Cables
    disturbance: Dict[str, Any]
    solver: Dict[str, Any]
    skipped: int


Message = Dict[str, Any]
"""Any message of the protocol, as parsed JSON."""

_SKIP = ("type", "id", "seq", "wall_time")


def _walk(prefix: str, v: Any, names: Optional[Sequence[str]]) -> Iterator[Tuple[str, float]]:
    if isinstance(v, bool):
        yield prefix, 1.0 if v else 0.0
    elif isinstance(v, (int, float)):
        yield prefix, float(v)
    elif isinstance(v, Mapping):
        for k, x in v.items():
            if k == "name" or isinstance(x, str):
                continue
            yield from _walk(f"{prefix}.{k}" if prefix else str(k), x, names)
    elif isinstance(v, (list, tuple)):
        for i, x in enumerate(v):
            label = names[i] if names is not None and i < len(names) else str(i)
            if isinstance(x, Mapping) and isinstance(x.get("name"), str):
                label = x["name"]
            yield from _walk(f"{prefix}[{label}]", x, None)


def flatten(frame: Mapping[str, Any], cable_names: Optional[Sequence[str]] = None) -> Dict[str, float]:
    """One row of a state frame: every number by a dotted column name.

    Nested groups join with ``.`` (``error.micro.x``); arrays index with ``[i]``, bodies by
    name (``bodies[CPM].err_mm``) and cables by ``cable_names`` when given (``cables.tension[L1]``),
    else by the frame's own ``cables.name``, else by index. Booleans become 0 and 1;
    strings and ``type``, ``id``, ``seq``, ``wall_time`` are left out.
    """
    cables = frame.get("cables")
    if cable_names is None and isinstance(cables, Mapping) and isinstance(cables.get("name"), list):
        cable_names = [str(n) for n in cables["name"]]
    row: Dict[str, float] = {}
    for k, v in frame.items():
        if k in _SKIP or isinstance(v, str):
            continue
        if k == "cables" and isinstance(v, Mapping):
            for ck, cv in v.items():
                if ck != "name":
                    row.update(_walk(f"cables.{ck}", cv, cable_names))
            continue
        row.update(_walk(k, v, None))
    return row
