"""One websocket connection to an mmsim server: the handshake, requests matched to replies by
id, and the messages that answer no request (state frames, events)."""
from __future__ import annotations

import asyncio
import itertools
import json
import math
from typing import Any, AsyncIterator, Dict, List, Optional, Tuple, cast
from urllib.parse import quote

import websockets
from websockets.exceptions import ConnectionClosed

from .errors import MmsimError
from .frames import Event, Hello, Message, State

__all__ = ["SUBPROTOCOL", "Connection"]

SUBPROTOCOL = "mmsim.v1"
"""The websocket subprotocol the server speaks."""


def _non_finite(v: Any, path: str) -> Optional[str]:
    """The path of the first NaN or infinity in v (``F[0]``, ``mean[2]``), else None."""
    if isinstance(v, float) and not math.isfinite(v):
        return path
    items: Any = v.items() if isinstance(v, dict) else enumerate(v) if isinstance(v, (list, tuple)) else ()
    for k, x in items:
        sub = _non_finite(x, f"{path}.{k}" if isinstance(k, str) and path else
                          k if isinstance(k, str) else f"{path}[{k}]")
        if sub is not None:
            return sub
    return None


class Connection:
    """The transport of a Client (asyncio): ``await connect()``, ``await request(msg)``.

    Attributes:
        url: the websocket URL, with ``token`` and ``room`` in its query when given.
        timeout: seconds to wait for the handshake and for each reply.
        hello: the latest ``hello`` (a new one arrives after ``join_room`` and ``leave_room``).
        latest: the latest state frame.
        events: every event, in order (an asyncio.Queue).
        states: when ``keep_states``, every state frame that answers no request, in order.
    """

    def __init__(self, url: str = "ws://127.0.0.1:8080/ws", token: Optional[str] = None,
                 room: Optional[str] = None, timeout: float = 30.0, keep_states: bool = False) -> None:
        q = [f"token={quote(token)}"] if token else []
        q += [f"room={quote(room)}"] if room else []
        self.url: str = url + ("?" + "&".join(q) if q else "")
        self.timeout: float = timeout
        self.hello: Optional[Hello] = None
        self.latest: Optional[State] = None
        self.events: "asyncio.Queue[Event]" = asyncio.Queue()
        self.states: Optional["asyncio.Queue[State]"] = asyncio.Queue() if keep_states else None
        self._ws: Any = None
        self._ids = itertools.count(1)
        self._pending: Dict[int, Tuple["asyncio.Future[Message]", bool]] = {}
        self._hello: Optional["asyncio.Future[Hello]"] = None
        self._reader: Optional["asyncio.Future[None]"] = None
        self._closed = False

    async def __aenter__(self) -> "Connection":
        await self.connect()
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.close()

    async def connect(self) -> Hello:
        """Open the connection and wait for the server's hello (returned)."""
        # websockets 10.4 (Debian 12) to 16: connect(uri, subprotocols=, max_size=,
        # compression=, open_timeout=), send, close and async iteration exist in all of them
        # (typed Any: the two implementations' type hints differ)
        ws_lib: Any = websockets
        self._ws = await ws_lib.connect(self.url, subprotocols=[SUBPROTOCOL], max_size=2 ** 22,
                                        compression=None, open_timeout=self.timeout)
        self._hello = asyncio.get_running_loop().create_future()
        self._reader = asyncio.ensure_future(self._read())
        self.hello = await asyncio.wait_for(self._hello, self.timeout)
        return self.hello

    async def close(self) -> None:
        """Close the connection; requests still waiting fail with code ``closed``."""
        if self._ws is not None:
            await self._ws.close()
        if self._reader is not None:
            await asyncio.gather(self._reader, return_exceptions=True)

    @property
    def room(self) -> Optional[str]:
        """The id of the room this client is in (``main`` at first), None before the hello."""
        if not self.hello:
            return None
        return self.hello.get("room", {}).get("id", "main")

    @property
    def lockstep(self) -> bool:
        """True when the current room advances only on ``step``."""
        return bool(self.hello) and self.hello is not None and \
            self.hello.get("room", {}).get("clock") == "lockstep"

    async def _read(self) -> None:
        try:
            async for text in self._ws:
                self._dispatch(json.loads(text))
        except ConnectionClosed:
            pass
        finally:
            self._closed = True
            for fut, _ in self._pending.values():
                if not fut.done():
                    fut.set_exception(MmsimError("closed", "", "the connection closed"))
            self._pending.clear()
            if self.states is not None:
                self.states.put_nowait(cast(State, {"type": "closed"}))

    def _dispatch(self, m: Message) -> None:
        t = m.get("type")
        if t == "hello":
            self.hello = cast(Hello, m)
            if self._hello is not None and not self._hello.done():
                self._hello.set_result(self.hello)
            return
        if t == "event":
            self.events.put_nowait(cast(Event, m))
            return
        if t == "state":
            self.latest = cast(State, m)
            if self.states is not None and "id" not in m:
                self.states.put_nowait(self.latest)
        rid = m.get("id")
        p = self._pending.get(rid) if isinstance(rid, int) else None
        if p is None or not isinstance(rid, int):
            return
        fut, wants_state = p
        if t == "error":
            fut.set_exception(MmsimError(str(m.get("code")), m.get("field"), str(m.get("message")), m))
        elif t == "ack" and wants_state:
            return                      # the state with the same id follows
        else:
            fut.set_result(m)
        del self._pending[rid]

    async def request(self, msg: Message, wants_state: bool = False) -> Message:
        """Send ``msg`` with a fresh id and return the reply (ack, rooms, scenario or, with
        ``wants_state``, the state after the ack); raises MmsimError when it is refused, when
        no reply comes within ``timeout`` (code ``timeout``) or the connection closes."""
        if self._ws is None or self._closed:
            raise MmsimError("closed", "", "not connected")
        bad = _non_finite(msg, "")
        if bad is not None:
            raise MmsimError("not_finite", bad, f"{bad}: not a finite number (JSON has no NaN or Inf)")
        rid = next(self._ids)
        msg = dict(msg, id=rid)
        loop = asyncio.get_running_loop()
        fut: "asyncio.Future[Message]" = loop.create_future()
        self._pending[rid] = (fut, wants_state)
        await self._ws.send(json.dumps(msg))
        # a timer rather than asyncio.wait_for: no task per request (lock-step scripts step fast)
        timer = loop.call_later(self.timeout, self._expire, rid)
        try:
            return await fut
        finally:
            timer.cancel()

    def _expire(self, rid: int) -> None:
        p = self._pending.pop(rid, None)
        if p and not p[0].done():
            p[0].set_exception(MmsimError("timeout", "", f"no reply to request {rid} in {self.timeout} s"))

    async def wait_hello(self, msg: Message) -> Hello:
        """Send ``msg`` (join_room, leave_room) and return the hello that follows its ack."""
        self._hello = asyncio.get_running_loop().create_future()
        await self.request(msg)
        return await asyncio.wait_for(self._hello, self.timeout)

    async def frames(self, limit: Optional[int] = None,
                     timeout: Optional[float] = None) -> AsyncIterator[State]:
        """The state frames the server sends (those that answer no request), in order.

        Ends after ``limit`` frames, when no frame came for ``timeout`` seconds (default: the
        client's timeout), or when the connection closes. Frames that arrived before the first
        call are yielded only with ``keep_states``.
        """
        if self.states is None:
            self.states = asyncio.Queue()
        wait = self.timeout if timeout is None else timeout
        n = 0
        while limit is None or n < limit:
            try:
                st = await asyncio.wait_for(self.states.get(), wait)
            except asyncio.TimeoutError:
                return
            if st.get("type") == "closed":
                return
            n += 1
            yield st

    async def drain_events(self) -> List[Event]:
        """Every event received so far and not yet taken, in order."""
        out: List[Event] = []
        while not self.events.empty():
            out.append(self.events.get_nowait())
        return out
