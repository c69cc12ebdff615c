"""Rooms (protocol/README.md, "Rooms"): create, join, leave, list and close them."""
from __future__ import annotations

from typing import Any, Dict, List, Mapping, Optional, Union, cast

from .connection import Connection
from .errors import MmsimError
from .frames import Hello, RoomInfo

__all__ = ["Rooms"]


class Rooms(Connection):
    """The room requests of a Client."""

    async def create_room(self, scenario: Union[str, Mapping[str, Any]] = "paper",
                          clock: str = "realtime", name: Optional[str] = None,
                          duration: Optional[float] = None, end: Optional[str] = None,
                          robot: Union[str, Mapping[str, Any], None] = None) -> str:
        """Create a room and return its id (it is not joined: see ``join_room``).

        Args:
            scenario: a scenario object (docs/scenario.md) or the name of a file in the
                server's scenario folder (``"paper"``, ``"lar-spatial"``).
            clock: ``"realtime"`` or ``"lockstep"`` (advances only on ``step``).
            name: a label for the room (1..63 bytes).
            duration: replaces the scenario's duration (s); ``0`` = the run never ends, so a
                lock-step room steps on past the scenario's end.
            end: ``"hold"`` or ``"restart"``: what happens at the end of the run.
            robot: a robot object or the plain name of a file in the server's robot folder (docs/robot.md)
                replacing the scenario's robot; needs ``scenario`` as an object.
        """
        msg: Dict[str, Any] = {"type": "create_room", "clock": clock}
        if robot is not None:
            if not isinstance(scenario, Mapping):
                raise MmsimError("bad_field", "robot", "robot= replaces the robot of a scenario "
                                 "object; give the scenario as a dict, not a file name")
            scenario = {k: v for k, v in scenario.items() if k != "params"}
            scenario["robot"] = robot
        msg["scenario"] = scenario if isinstance(scenario, str) else dict(scenario)
        if name:
            msg["name"] = name
        if duration is not None:
            msg["duration"] = duration
        if end is not None:
            msg["end"] = end
        return str((await self.request(msg))["room"])

    async def join_room(self, room: str) -> Hello:
        """Join a room: its hello (also in ``self.hello``); its frames follow."""
        return await self.wait_hello({"type": "join_room", "room": room})

    async def leave_room(self) -> Hello:
        """Go back to ``main``: its hello."""
        return await self.wait_hello({"type": "leave_room"})

    async def list_rooms(self) -> List[RoomInfo]:
        """Every room of the server, ``main`` first."""
        return cast(List[RoomInfo], (await self.request({"type": "list_rooms"}))["rooms"])

    async def close_room(self, room: str) -> Dict[str, Any]:
        """Close a room (its clients go back to ``main``): the ack."""
        return await self.request({"type": "close_room", "room": room})
