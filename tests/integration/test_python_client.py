"""clients/python/mmsim_client against the real server: a lock-step room created, joined and
stepped (each step returns the state at the new time), replies matched by id when requests
overlap, typed errors with the server's code and field, a disturbance and gains in a room,
the blocking wrapper."""
import asyncio
import pathlib
import sys

from mmsim_harness import ROOT, Server, check

sys.path.insert(0, str(ROOT / "clients" / "python"))
from mmsim_client import BlockingClient, Client, MmsimError  # noqa: E402


async def lockstep(srv):
    async with Client(srv.url) as c:
        check(c.room == "main" and c.hello["run_state"] == "running", f"hello {c.room}")
        room = await c.create_room("paper", clock="lockstep", name="study")
        await c.join_room(room)
        check(c.room == room and c.hello["room"]["clock"] == "lockstep", f"joined {c.hello['room']}")
        ts = [(await c.step(dt=0.01))["t"] for _ in range(50)]
        check(all(abs(t - 0.01 * (k + 1)) < 1e-12 for k, t in enumerate(ts)), f"step times {ts[:4]}")
        # overlapping requests: each reply goes to its own request
        pong, gains, st = await asyncio.gather(c.ping(), c.set_gains("micro", [2e5] * 3, [1e4] * 3), c.step(dt=0.02))
        check(pong["command"] == "ping" and gains["command"] == "set_gains" and abs(st["t"] - 0.52) < 1e-12,
              f"replies {pong} {gains} {st['t']}")
        try:
            await c.set_gains("micro", [-5, 0, 0], [0, 0, 0])
            check(False, "negative gain accepted")
        except MmsimError as e:
            check(e.code == "out_of_range" and e.field == "kp[0]", f"error {e.code} {e.field}")
        try:
            await c.join_room("nope")
            check(False, "join_room nope accepted")
        except MmsimError as e:
            check(e.code == "not_found" and e.field == "room", f"error {e.code} {e.field}")
        await c.disturbance("micro", "step", F=[20, 0, 0], duration=0.1)
        st = await c.step(dt=0.05)
        check(st["disturbance"]["F_d"][0] == 20, f"disturbance not acting: {st['disturbance']}")
        rooms = await c.list_rooms()
        check([r["id"] for r in rooms] == ["main", room], f"rooms {rooms}")
        await c.close_room(room)
    print(f"python client: lock-step room {room} stepped 52 times, overlapping replies matched, "
          "typed errors, disturbance")


def blocking(srv):
    with BlockingClient(srv.url) as c:
        room = c.create_room({"name": "still", "disturbances": [], "duration": 2}, clock="lockstep")
        c.join_room(room)
        st = c.step(dt=0.25)
        check(st["t"] == 0.25, f"blocking step {st['t']}")
        try:
            c.step(dt=-1)
            check(False, "negative dt accepted")
        except MmsimError as e:
            check(e.code == "out_of_range" and e.field == "dt", f"error {e.code} {e.field}")
    print("blocking client ok")


def main():
    with Server("--scenario", "scenarios/paper.json") as srv:
        asyncio.run(lockstep(srv))
        blocking(srv)


if __name__ == "__main__":
    main()
