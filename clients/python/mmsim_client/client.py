"""The clients: ``Client`` (asyncio) and ``BlockingClient`` (the same calls, no asyncio)."""
from __future__ import annotations

import asyncio
import threading
from typing import Any, Coroutine, Dict, Iterable, Iterator, List, Mapping, Optional, Sequence, TypeVar, Union

from .commands import BodyWaypoint, Commands, Gains
from .frames import Ack, Event, Hello, Message, RoomInfo, State

__all__ = ["Client", "BlockingClient"]

T = TypeVar("T")


class Client(Commands):
    """One websocket connection to an mmsim server (asyncio)::

        async with Client("ws://127.0.0.1:8080/ws") as c:
            room = await c.create_room("paper", clock="lockstep", duration=0)
            await c.join_room(room)
            state = await c.step(dt=0.01)      # the state at the new time

    Replies are matched to requests by id (they may arrive out of order); a refused request
    raises MmsimError with the server's ``code``, ``field`` and ``message``.
    """

    async def __aenter__(self) -> "Client":
        await self.connect()
        return self


class BlockingClient:
    """The calls of Client without asyncio: a Client on an event loop in a background thread::

        with BlockingClient("ws://127.0.0.1:8080/ws") as c:
            c.join_room(c.create_room("paper", clock="lockstep"))
            print(c.step(dt=0.01)["t"])
    """

    def __init__(self, url: str = "ws://127.0.0.1:8080/ws", token: Optional[str] = None,
                 room: Optional[str] = None, timeout: float = 30.0, keep_states: bool = False) -> None:
        self._loop = asyncio.new_event_loop()
        self._thread = threading.Thread(target=self._loop.run_forever, daemon=True)
        self._thread.start()
        self.client: Client = self._call(self._make(url, token, room, timeout, keep_states))
        """the asyncio Client underneath"""
        self._call(self.client.connect())

    @staticmethod
    async def _make(url: str, token: Optional[str], room: Optional[str], timeout: float,
                    keep_states: bool) -> Client:
        return Client(url, token=token, room=room, timeout=timeout, keep_states=keep_states)

    def _call(self, coro: Coroutine[Any, Any, T]) -> T:
        return asyncio.run_coroutine_threadsafe(coro, self._loop).result()

    def close(self) -> None:
        """Close the connection and stop the background loop."""
        self._call(self.client.close())
        self._loop.call_soon_threadsafe(self._loop.stop)
        self._thread.join(5)

    def __enter__(self) -> "BlockingClient":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def hello(self) -> Optional[Hello]:
        """The latest hello."""
        return self.client.hello

    @property
    def latest(self) -> Optional[State]:
        """The latest state frame."""
        return self.client.latest

    @property
    def room(self) -> Optional[str]:
        """The id of the room this client is in."""
        return self.client.room

    def events(self) -> List[Event]:
        """Every event received and not yet taken, in order."""
        return self._call(self.client.drain_events())

    def frames(self, limit: Optional[int] = None, timeout: Optional[float] = None) -> Iterator[State]:
        """The state frames as they arrive (see Client.frames)."""
        agen = self.client.frames(limit, timeout)
        while True:
            try:
                yield asyncio.run_coroutine_threadsafe(agen.__anext__(), self._loop).result()
            except StopAsyncIteration:
                return

    def request(self, msg: Message, wants_state: bool = False) -> Message:
        """Client.request."""
        return self._call(self.client.request(msg, wants_state))

    def create_room(self, scenario: Union[str, Mapping[str, Any]] = "paper", clock: str = "realtime",
                    name: Optional[str] = None, duration: Optional[float] = None,
                    end: Optional[str] = None, robot: Union[str, Mapping[str, Any], None] = None) -> str:
        """Client.create_room."""
        return self._call(self.client.create_room(scenario, clock, name, duration, end, robot))

    def join_room(self, room: str) -> Hello:
        """Client.join_room."""
        return self._call(self.client.join_room(room))

    def leave_room(self) -> Hello:
        """Client.leave_room."""
        return self._call(self.client.leave_room())

    def list_rooms(self) -> List[RoomInfo]:
        """Client.list_rooms."""
        return self._call(self.client.list_rooms())

    def close_room(self, room: str) -> Dict[str, Any]:
        """Client.close_room."""
        return self._call(self.client.close_room(room))

    def subscribe(self, rate_hz: float = 30, fields: Optional[Iterable[str]] = None) -> Ack:
        """Client.subscribe."""
        return self._call(self.client.subscribe(rate_hz, fields))

    def step(self, dt: Optional[float] = None, n: Optional[int] = None) -> Dict[str, Any]:
        """Client.step."""
        return self._call(self.client.step(dt, n))

    def set_gains(self, body: str, kp: Gains, kd: Gains) -> Ack:
        """Client.set_gains."""
        return self._call(self.client.set_gains(body, kp, kd))

    def disturbance(self, body: str, kind: str, F: Optional[Sequence[float]] = None, **members: Any) -> Ack:
        """Client.disturbance."""
        return self._call(self.client.disturbance(body, kind, F, **members))

    def clear_disturbances(self) -> Ack:
        """Client.clear_disturbances."""
        return self._call(self.client.clear_disturbances())

    def set_trajectory(self, waypoints: Sequence[Union[BodyWaypoint, Mapping[str, Any]]],
                       relative: bool = False) -> Ack:
        """Client.set_trajectory: waypoints by body (``waypoint``, ``pose``), times from now with
        ``relative``; ``MmsimError`` naming the field when refused."""
        return self._call(self.client.set_trajectory(waypoints, relative))

    def set_resolver(self, resolver: str) -> Ack:
        """Client.set_resolver."""
        return self._call(self.client.set_resolver(resolver))

    def set_time_scale(self, scale: float) -> Ack:
        """Client.set_time_scale."""
        return self._call(self.client.set_time_scale(scale))

    def pause(self) -> Ack:
        """Client.pause."""
        return self._call(self.client.pause())

    def resume(self) -> Ack:
        """Client.resume."""
        return self._call(self.client.resume())

    def reset(self) -> Ack:
        """Client.reset."""
        return self._call(self.client.reset())

    def get_state(self) -> State:
        """Client.get_state."""
        return self._call(self.client.get_state())

    def get_scenario(self) -> Dict[str, Any]:
        """Client.get_scenario."""
        return self._call(self.client.get_scenario())

    def ping(self) -> Ack:
        """Client.ping."""
        return self._call(self.client.ping())
