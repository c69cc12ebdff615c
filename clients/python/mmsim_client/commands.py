"""The commands that drive a room's simulation (protocol/README.md, "Client → server")."""
from __future__ import annotations

from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Union, cast

from .frames import Ack, State
from .rooms import Rooms

__all__ = ["Commands", "Gains", "waypoint"]

Gains = Union[float, Sequence[float]]
"""One gain for every axis of a body, or one per axis (3 planar, 6 spatial)."""

STAGES = ("macro", "micro")


def waypoint(t: float, **bodies: Mapping[str, Any]) -> Dict[str, Any]:
    """A body-named waypoint: ``waypoint(5, LCM={"p": [5, 0, 500], "rotation_deg": [0, 0, 2]})``
    gives ``{"t": 5, "bodies": {"LCM": {...}}}`` (a body not named holds its desired pose)."""
    return {"t": t, "bodies": {k: dict(v) for k, v in bodies.items()}}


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

    async def set_trajectory(self, waypoints: Sequence[Mapping[str, Any]], relative: bool = False) -> Ack:
        """A new desired trajectory: waypoints with ``t`` and the poses by body.

        The body-named form is ``[waypoint(0, LCM={"p": [...], "rotation_deg": [...]}), ...]``
        (``{"t", "bodies": {NAME: pose}}``); the planar form ``{"t", "macro": {"x", "y",
        "phi_deg"}, "micro": {...}}`` is sent as given too. ``relative``: times from now.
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
