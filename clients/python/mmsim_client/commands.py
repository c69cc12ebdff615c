"""The commands that drive a room's simulation (protocol/README.md, "Client → server")."""
from __future__ import annotations

from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, TypedDict, Union, cast

from .frames import Ack, State
from .rooms import Rooms

__all__ = ["BodyPose", "BodyWaypoint", "Commands", "Gains", "pose", "waypoint"]

Gains = Union[float, Sequence[float]]
"""One gain for every axis of a body, or one per axis (3 planar, 6 spatial)."""

STAGES = ("macro", "micro")


class BodyPose(TypedDict, total=False):
    """A body's pose at a waypoint (protocol/README.md, "set_trajectory"): ``p`` the position (m,
    world frame; ``[x, y, z]``, or ``[x, y]`` for a dim-2 robot) and ``rotation_deg`` the world-frame
    rotation vector from the body's home orientation (degrees, below 180 in norm; one number, the
    angle about z, for a dim-2 robot). A member left out holds its value of the waypoint before."""
    p: List[float]
    rotation_deg: Union[float, List[float]]


class BodyWaypoint(TypedDict):
    """A body-named waypoint: the time ``t`` (s) and the poses of the bodies it names; a body it
    does not name holds its pose of the waypoint before (at the first one, its desired pose of the
    moment the command takes effect)."""
    t: float
    bodies: Dict[str, BodyPose]


def pose(p: Optional[Sequence[float]] = None, rotation_deg: Union[None, float, Sequence[float]] = None) -> BodyPose:
    """A ``BodyPose`` of the members given: ``pose([5, 0, 500], [0, 0, 2])``, ``pose(rotation_deg=3)``."""
    out: BodyPose = {}
    if p is not None:
        out["p"] = [float(x) for x in p]
    if rotation_deg is not None:
        out["rotation_deg"] = (float(rotation_deg) if isinstance(rotation_deg, (int, float))
                               else [float(x) for x in rotation_deg])
    return out


def waypoint(t: float, bodies: Optional[Mapping[str, Mapping[str, Any]]] = None,
             **named: Mapping[str, Any]) -> BodyWaypoint:
    """A body-named waypoint: ``waypoint(5, LCM={"p": [5, 0, 500], "rotation_deg": [0, 0, 2]})``
    or ``waypoint(5, LCM=pose([5, 0, 500], [0, 0, 2]))`` gives ``{"t": 5, "bodies": {"LCM":
    {...}}}``; ``bodies`` takes names that are no Python identifiers. A body not named holds its
    desired pose."""
    poses: Dict[str, BodyPose] = {}
    for name, given in list((bodies or {}).items()) + list(named.items()):
        unknown = set(given) - {"p", "rotation_deg"}
        if unknown:
            raise TypeError(f"waypoint: {name}: unknown members {sorted(unknown)} (p, rotation_deg)")
        poses[name] = pose(given.get("p"), given.get("rotation_deg"))
    return {"t": float(t), "bodies": poses}


class Commands(Rooms):
    """Subscribing, stepping, gains, disturbances, trajectories and the other commands."""

    def _axes(self) -> int:
        robot = self.hello.get("robot", {}) if self.hello else {}
        return 6 if robot.get("dim") == 3 else 3

    def _gains(self, g: Gains) -> List[float]:
        if isinstance(g, (int, float)):
            return [float(g)] * self._axes()
        return [float(x) for x in g]

    async def subscribe(self, rate_hz: float = 30, fields: Optional[Iterable[str]] = None) -> Ack:
        """Frames at ``rate_hz`` (1..120) with the groups ``fields`` (None: all)."""
        msg: Dict[str, Any] = {"type": "subscribe", "rate_hz": rate_hz}
        if fields is not None:
            msg["fields"] = list(fields)
        return cast(Ack, await self.request(msg))

    async def step(self, dt: Optional[float] = None, n: Optional[int] = None) -> Dict[str, Any]:
        """Advance by ``dt`` seconds or ``n`` frame periods (default one).

        In a lock-step room: the State at the new time. In a paused realtime room: the ack.
        """
        msg: Dict[str, Any] = {"type": "step"}
        msg.update({"dt": dt} if dt is not None else {"n": n or 1})
        return await self.request(msg, wants_state=self.lockstep)

    async def set_gains(self, body: str, kp: Gains, kd: Gains) -> Ack:
        """PD gains of one body: ``macro``/``micro`` (bodies 0 and 1) or any body by name.

        ``kp``, ``kd``: one number for every axis, or 3 (planar: x, y, angle) or 6 (spatial:
        x, y, z, then about x, y, z) numbers, SI.
        """
        key = "stage" if body in STAGES else "body"
        return cast(Ack, await self.request({"type": "set_gains", key: body,
                                             "kp": self._gains(kp), "kd": self._gains(kd)}))

    async def disturbance(self, body: str, kind: str, F: Optional[Sequence[float]] = None,
                          **members: Any) -> Ack:
        """Add a disturbance on a body: ``disturbance("micro", "step", F=[20, 0, 0], duration=1)``.

        ``kind``: step, pulse, ramp, sine or gust. ``F``: the force, as many numbers as the
        server takes for the room ([fx, fy, mz] planar; the full wrench [fx, fy, fz, mx, my, mz]
        where the server takes it). ``members``: the kind's other members (``duration``,
        ``delay``, ``freq_hz``, ``mean``, ``sigma``, ``f_c_hz``, ``seed``, ...).
        """
        msg: Dict[str, Any] = {"type": "disturbance", "target": body, "kind": kind}
        if F is not None:
            msg["F"] = [float(x) for x in F]
        for k, v in members.items():
            msg[k] = [float(x) for x in v] if isinstance(v, (list, tuple)) else v
        return cast(Ack, await self.request(msg))

    async def clear_disturbances(self) -> Ack:
        """Remove every disturbance, the scenario's included."""
        return cast(Ack, await self.request({"type": "clear_disturbances"}))

    async def set_trajectory(self, waypoints: Sequence[Union[BodyWaypoint, Mapping[str, Any]]],
                             relative: bool = False) -> Ack:
        """A new desired trajectory (every room): waypoints with ``t`` and the poses by body.

        ``[waypoint(0, LCM=pose([0, 0, 500], [0, 0, 0])), waypoint(5, LCM=pose([5, 0, 500], [0, 0, 2]))]``
        sends ``{"t", "bodies": {NAME: {"p", "rotation_deg"}}}`` per waypoint; between waypoints
        the server moves each body by the cubic rest-to-rest law of the scenario's trajectory. The
        planar form ``{"t", "macro": {"x", "y", "phi_deg"}, "micro": {...}}`` (planar rooms) goes as
        given. ``relative``: every ``t`` from the moment the command takes effect. A refused
        trajectory (an unknown body, times out of order, a rotation of the wrong shape) raises
        ``MmsimError`` with the server's field (``waypoints[1].bodies.LXM``) and changes nothing.
        """
        return cast(Ack, await self.request({"type": "set_trajectory", "relative": relative,
                                             "waypoints": [dict(w) for w in waypoints]}))

    async def set_resolver(self, resolver: str) -> Ack:
        """``pinv`` or ``feasible`` (the tension-feasible resolver)."""
        return cast(Ack, await self.request({"type": "set_resolver", "resolver": resolver}))

    async def set_time_scale(self, scale: float) -> Ack:
        """Simulated seconds per wall second in a realtime room (0 = as fast as possible)."""
        return cast(Ack, await self.request({"type": "set_time_scale", "time_scale": scale}))

    async def pause(self) -> Ack:
        """Pause a realtime room."""
        return cast(Ack, await self.request({"type": "pause"}))

    async def resume(self) -> Ack:
        """Resume a paused realtime room."""
        return cast(Ack, await self.request({"type": "resume"}))

    async def reset(self) -> Ack:
        """Back to t = 0 with the scenario's gains, disturbances and trajectory."""
        return cast(Ack, await self.request({"type": "reset"}))

    async def get_state(self) -> State:
        """The latest state frame, every field (works while paused)."""
        return cast(State, await self.request({"type": "get_state"}))

    async def get_scenario(self) -> Dict[str, Any]:
        """The room's scenario file as it runs now (what ``mmsim run`` runs as the room does)."""
        return cast(Dict[str, Any], (await self.request({"type": "get_scenario"}))["scenario"])

    async def ping(self) -> Ack:
        """A round trip."""
        return cast(Ack, await self.request({"type": "ping"}))
