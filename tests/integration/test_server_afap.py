"""Time scale 0 (as fast as possible) on the paper scenario (15 s, end_mode restart): the
frames show the run progressing (t grows frame to frame within a run and the end, t = 15, is
shown before each restart) instead of t = 0 in every frame; the server restarts at most
time_scale_max / duration times a second (not once a tick), and rtf reports the speed the
frames show; a run spans at least 5 frames. With end_mode hold, as fast as possible stops at the end and pauses."""
import asyncio

from mmsim_harness import STILL, Server, Validator, check, close, connect, hello, states

V = Validator()


async def restart(srv):
    ws = await connect(srv)
    h = await hello(ws)
    check(h["time_scale"] == 0 and h["scenario"]["end_mode"] == "restart", f"hello {h['time_scale']}")
    await states(ws, 0.3)
    seen = []
    fr = await states(ws, 3.0, seen)
    for m in seen:
        V.validate(m)
    ts = [m["t"] for _, m in fr]
    sk = [m["skipped"] for _, m in fr]      # frames this client missed, cumulative
    resets = [m for m in seen if m["type"] == "event" and m["event"] == "end_of_run"]
    # simulated seconds run, across restarts (t jumps back to the start of a new run)
    run = sum(b - a if b >= a else b for a, b in zip(ts, ts[1:]))
    wall = fr[-1][1]["wall_time"] - fr[0][1]["wall_time"]     # the server's own clock
    rtf = sorted(m["rtf"] for _, m in fr[len(fr) // 2:])
    print(f"time scale 0: {len(fr)} frames in {wall:.2f} s, {len(set(ts))} distinct t, "
          f"{len(resets)} restarts, {run / wall:.1f} sim s per server s, rtf reported "
          f"{min(rtf):.1f}..{max(rtf):.1f}; t of the first frames {[round(t, 2) for t in ts[:8]]}")
    check(len(fr) >= 80, f"only {len(fr)} frames in 3 s")
    check(sum(1 for t in ts if t > 0) >= 0.9 * len(ts), "frames show t = 0")
    # within a run t grows frame to frame and the run spans several frames
    # (a loaded client misses frames: a run spans its frames and the ones missed since the last
    # frame of the run before)
    runs, cur, ticks, missed0 = [], [ts[0]], [], sk[0]
    for k in range(1, len(ts)):
        if ts[k] < ts[k - 1]:
            runs.append(cur)
            ticks.append(len(cur) + sk[k - 1] - missed0)
            missed0 = sk[k - 1]
            cur = []
        cur.append(ts[k])
    full, ticks = runs[1:], ticks[1:]
    check(full and all(all(x < y for x, y in zip(r, r[1:])) for r in full), f"runs {full[:3]}")
    check(all(n >= 5 for n in ticks), f"a run spans fewer than 5 frames: {full[:3]}, with the missed ones {ticks[:3]}")
    check(ts.count(15.0) >= 2, "the end of the run (t = 15) never shows in a frame")
    check(len(resets) <= 3.0 * 100 / 15 + 2, f"{len(resets)} restarts in 3 s")
    check(len(resets) >= 3, f"only {len(resets)} restarts in 3 s at time scale 0")
    check(all(r["behaviour"] == "restart" and r["source"] == 0 for r in resets), f"{resets[:2]}")
    check([r["lap"] for r in resets] == list(range(resets[0]["lap"], resets[0]["lap"] + len(resets))),
          f"laps {[r['lap'] for r in resets]}")
    ups = sum(1 for a, b in zip(ts, ts[1:]) if b > a)
    check(ups >= 0.6 * len(ts), f"t grows in only {ups} of {len(ts)} frame steps")
    check(run / wall > 10, f"as fast as possible runs {run / wall:.1f}x real time")
    # rtf is measured over the server's short windows, which a loaded machine makes uneven:
    # their median is the speed the frames show, and none is off by a factor of 2
    med = rtf[len(rtf) // 2]
    check(abs(med - run / wall) < 0.2 * run / wall and all(0.5 < r / (run / wall) < 2 for r in rtf),
          f"rtf {min(rtf)}..{max(rtf)} (median {med:.1f}) is not the speed the frames show ({run / wall:.1f})")
    await close(ws)


async def hold(srv):
    ws = await connect(srv)
    await hello(ws)
    seen = []
    fr = await states(ws, 1.0, seen)
    ts = [m["t"] for _, m in fr]
    sk = [m["skipped"] for _, m in fr]      # frames this client missed, cumulative
    print(f"time scale 0, hold at 5 s: t {ts[:6]} ... {ts[-1]}")
    check(max(ts) == 5.0 and fr[-1][1]["paused"], f"hold: last frame {fr[-1][1]['t']}")
    check(any(m["type"] == "event" and m["event"] == "paused" and m["reason"] == "end_of_run"
              for m in seen), "no paused event at the end")
    check(any(t == 5.0 and not m["paused"] for (_, m), t in zip(fr, ts)) or ts[0] == 5.0,
          "the end was not shown before the pause")
    await close(ws)


def main():
    with Server("--time-scale", "0") as srv:
        asyncio.run(restart(srv))
        check(srv.alive(), "server died")
    with Server("--time-scale", "0", scenario=dict(STILL, duration=5.0, end="hold")) as srv:
        asyncio.run(hold(srv))
    print("ok")


if __name__ == "__main__":
    main()
