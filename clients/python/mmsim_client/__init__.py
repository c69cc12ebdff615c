"""mmsim_client: the Python toolkit of mmsim, a simulator of macro–micro cable-driven robots.

- ``Client`` (asyncio) and ``BlockingClient``: the websocket protocol mmsim.v1
  (protocol/README.md) — rooms, lock-step stepping, gains, disturbances, trajectories, frames;
- ``Recorder``: state frames into columns (``to_numpy``, ``to_pandas``, ``to_csv``);
- ``run``, ``sweep``, ``tune`` and ``workspace``: the ``mmsim`` binary headless, its summaries
  and CSVs as tables;
- ``MmsimError``: the one exception, with ``code`` and ``field``.

    from mmsim_client import BlockingClient, Recorder

    with BlockingClient("ws://127.0.0.1:8080/ws") as c:
        c.join_room(c.create_room("paper", clock="lockstep"))
        rec = Recorder()
        for _ in range(100):
            rec.add(c.step(dt=0.01))
        rec.to_csv("paper.csv")
"""
from .client import BlockingClient, Client
from .commands import BodyPose, BodyWaypoint, Gains, pose, waypoint
from .connection import SUBPROTOCOL
from .errors import MmsimError
from .frames import Ack, BodyState, Cables, ErrorReply, Event, Hello, Pose, RoomInfo, Rooms, State, flatten
from .headless import RunResult, SweepResult, TuneResult, WorkspaceResult, find_mmsim, run, sweep, tune, workspace
from .recorder import Recorder, Table, read_csv

__version__ = "0.2.0"
"""The package's version."""

__all__ = ["Ack", "BlockingClient", "BodyPose", "BodyState", "BodyWaypoint", "Cables", "Client", "ErrorReply", "Event", "Gains",
           "Hello", "MmsimError", "Pose", "Recorder", "RoomInfo", "Rooms", "RunResult", "State",
           "SUBPROTOCOL", "SweepResult", "Table", "TuneResult", "WorkspaceResult", "find_mmsim", "flatten", "pose",
           "read_csv", "run", "sweep", "tune", "waypoint", "workspace"]
