"""A client for the mmsim simulation server (protocol mmsim.v1, protocol/README.md).

Standard library plus Debian's python3-websockets; run it with Debian's /usr/bin/python3.

    import asyncio
    from mmsim_client import Client

    async def main():
        async with Client("ws://127.0.0.1:8080/ws") as c:
            room = await c.create_room("paper", clock="lockstep")
            await c.join_room(room)
            state = await c.step(dt=0.01)      # the state at the new time

    asyncio.run(main())

Replies are matched to requests by id (they may arrive out of order); a refused request
raises MmsimError carrying the server's code, field and message. BlockingClient wraps the
same calls for scripts that do not use asyncio.
"""
import asyncio
import itertools
import json
import threading

import websockets

__all__ = ["Client", "BlockingClient", "MmsimError"]

SUBPROTOCOL = "mmsim.v1"


class MmsimError(Exception):
    """The server refused a request: code (e.g. "out_of_range"), field ("kp[0]" or ""), message."""

    def __init__(self, code, field, message, reply=None):
        super().__init__(f"{code}: {message}")
        self.code, self.field, self.message, self.reply = code, field or "", message, reply


class Client:
    """One websocket connection to the server (asyncio). Use `async with Client(url) as c`."""

    def __init__(self, url="ws://127.0.0.1:8080/ws", token=None, room=None, timeout=30.0,
                 keep_states=False):
        q = [f"token={token}"] if token else []
        q += [f"room={room}"] if room else []
        self.url = url + ("?" + "&".join(q) if q else "")
        self.timeout = timeout
        self.hello = None               # the latest hello (a new one after join/leave)
        self.latest = None              # the latest state frame
        self.events = asyncio.Queue()   # every event, in order
        # keep_states: every state frame that answers no request, in order (else only latest)
        self.states = asyncio.Queue() if keep_states else None
        self._ws = None
        self._ids = itertools.count(1)
        self._pending = {}              # id -> [future, wants_state]
        self._hello = None
        self._reader = None

    async def __aenter__(self):
        await self.connect()
        return self

    async def __aexit__(self, *exc):
        await self.close()

    async def connect(self):
        self._ws = await websockets.connect(self.url, subprotocols=[SUBPROTOCOL], max_size=2 ** 22,
                                            compression=None, open_timeout=self.timeout)
        self._hello = asyncio.get_running_loop().create_future()
        self._reader = asyncio.ensure_future(self._read())
        self.hello = await asyncio.wait_for(self._hello, self.timeout)
        return self.hello

    async def close(self):
        if self._ws is not None:
            await self._ws.close()
        if self._reader is not None:
            await asyncio.gather(self._reader, return_exceptions=True)

    @property
    def room(self):
        """the id of the room this client is in"""
        return self.hello.get("room", {}).get("id", "main") if self.hello else None

    async def _read(self):
        try:
            async for text in self._ws:
                self._dispatch(json.loads(text))
        except websockets.ConnectionClosed:
            pass
        finally:
            for fut, _ in self._pending.values():
                if not fut.done():
                    fut.set_exception(ConnectionError("the connection closed"))
            self._pending.clear()

    def _dispatch(self, m):
        t = m.get("type")
        if t == "hello":
            self.hello = m
            if self._hello is not None and not self._hello.done():
                self._hello.set_result(m)
            return
        if t == "event":
            self.events.put_nowait(m)
            return
        if t == "state":
            self.latest = m
            if self.states is not None and "id" not in m:
                self.states.put_nowait(m)
        p = self._pending.get(m.get("id")) if "id" in m else None
        if p is None:
            return
        fut, wants_state = p
        if t == "error":
            fut.set_exception(MmsimError(m.get("code"), m.get("field"), m.get("message"), m))
        elif t == "ack" and wants_state:
            return                      # the state with the same id follows
        else:
            fut.set_result(m)
        del self._pending[m["id"]]

    async def request(self, msg, wants_state=False):
        """Send msg with a fresh id; the reply (ack, rooms or state), or MmsimError."""
        msg = dict(msg, id=next(self._ids))
        loop = asyncio.get_running_loop()
        fut = loop.create_future()
        self._pending[msg["id"]] = [fut, wants_state]
        await self._ws.send(json.dumps(msg))
        # a timer rather than asyncio.wait_for: no task per request (lock-step scripts step fast)
        timer = loop.call_later(self.timeout, self._expire, msg["id"])
        try:
            return await fut
        finally:
            timer.cancel()

    def _expire(self, rid):
        p = self._pending.pop(rid, None)
        if p and not p[0].done():
            p[0].set_exception(TimeoutError(f"no reply to request {rid} in {self.timeout} s"))

    # rooms
    async def create_room(self, scenario="paper", clock="realtime", name=None):
        """a new room on a scenario (a dict, or a file name in the server's folder); its id"""
        msg = {"type": "create_room", "scenario": scenario, "clock": clock}
        if name:
            msg["name"] = name
        return (await self.request(msg))["room"]

    async def join_room(self, room):
        loop = asyncio.get_running_loop()
        self._hello = loop.create_future()
        await self.request({"type": "join_room", "room": room})
        return await asyncio.wait_for(self._hello, self.timeout)

    async def leave_room(self):
        self._hello = asyncio.get_running_loop().create_future()
        await self.request({"type": "leave_room"})
        return await asyncio.wait_for(self._hello, self.timeout)

    async def list_rooms(self):
        return (await self.request({"type": "list_rooms"}))["rooms"]

    async def close_room(self, room):
        return await self.request({"type": "close_room", "room": room})

    # the simulation
    async def subscribe(self, rate_hz=30, fields=None):
        msg = {"type": "subscribe", "rate_hz": rate_hz}
        if fields is not None:
            msg["fields"] = list(fields)
        return await self.request(msg)

    async def step(self, dt=None, n=None):
        """Advance by dt seconds or n frame periods. In a lock-step room: the state at the new
        time; in a paused realtime room: the ack."""
        msg = {"type": "step"}
        msg.update({"dt": dt} if dt is not None else {"n": n or 1})
        lockstep = bool(self.hello) and self.hello.get("room", {}).get("clock") == "lockstep"
        return await self.request(msg, wants_state=lockstep)

    async def set_gains(self, stage, kp, kd):
        return await self.request({"type": "set_gains", "stage": stage, "kp": list(kp), "kd": list(kd)})

    async def disturbance(self, target, kind, **members):
        """inject a disturbance: disturbance("micro", "step", F=[20, 0, 0], duration=1)"""
        return await self.request(dict({"type": "disturbance", "target": target, "kind": kind}, **members))

    async def clear_disturbances(self):
        return await self.request({"type": "clear_disturbances"})

    async def pause(self):
        return await self.request({"type": "pause"})

    async def resume(self):
        return await self.request({"type": "resume"})

    async def reset(self):
        return await self.request({"type": "reset"})

    async def set_resolver(self, resolver):
        return await self.request({"type": "set_resolver", "resolver": resolver})

    async def get_state(self):
        return await self.request({"type": "get_state"})

    async def get_scenario(self):
        """The room's scenario file as it runs now (the reply's "scenario" object)."""
        return (await self.request({"type": "get_scenario"}))["scenario"]

    async def ping(self):
        return await self.request({"type": "ping"})


class BlockingClient:
    """The same calls without asyncio: a Client on an event loop in a background thread.

        with BlockingClient("ws://127.0.0.1:8080/ws") as c:
            c.join_room(c.create_room("paper", clock="lockstep"))
            print(c.step(dt=0.01)["t"])
    """

    def __init__(self, url="ws://127.0.0.1:8080/ws", **kw):
        self._loop = asyncio.new_event_loop()
        self._thread = threading.Thread(target=self._loop.run_forever, daemon=True)
        self._thread.start()
        self._client = self._call(self._make(url, kw))
        self._call(self._client.connect())

    async def _make(self, url, kw):
        return Client(url, **kw)

    def _call(self, coro):
        return asyncio.run_coroutine_threadsafe(coro, self._loop).result()

    def __getattr__(self, name):
        attr = getattr(self._client, name)
        if not asyncio.iscoroutinefunction(attr):
            return attr
        return lambda *a, **kw: self._call(attr(*a, **kw))

    def close(self):
        self._call(self._client.close())
        self._loop.call_soon_threadsafe(self._loop.stop)
        self._thread.join(5)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
