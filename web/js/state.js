// Simulation state as received from the server: the hello, the latest state frames (an
// interpolation buffer placed on the local clock through the frames' wall_time), up to
// HISTORY_SECONDS of history in columns ready for uPlot (from the generic frames, bodies.js), and
// the event markers of the run.

import { isSpatial } from './space.js';
import { genericFrame, yawOf, angleDiff } from './bodies.js';

export const HISTORY_SECONDS = 600;

const nowMs = () => performance.timeOrigin + performance.now();

function num(v) { return typeof v === 'number' && Number.isFinite(v) ? v : null; }

/** History columns of a room, from its robot (hello.robot), read from generic frames
 *  (bodies.js): per body j e = p_des − p (m) along x, y (and z and |e| in 3-D) and the rotation
 *  error (deg: in 2-D the signed angle desired − actual about z, in 3-D the angle of
 *  q_des ⊗ q⁻¹); every cable's tension (N); per body the disturbance's f_x, f_y (N). */
export function robotColumns(robot) {
  const nb = robot.bodies.length, nc = robot.cables.length, plane = robot.dim === 2;
  const cols = [['t', (f) => f.t]];
  for (let j = 0; j < nb; j++) {
    const b = (f) => (f.bodies ? f.bodies[j] : null);
    const e = (k) => (f) => { const x = b(f); return x && x.p && x.p_des ? num(x.p_des[k] - x.p[k]) : null; };
    const rot = plane
      ? (f) => { const x = b(f); return x && x.q && x.q_des ? num(angleDiff(yawOf(x.q_des), yawOf(x.q))) : null; }
      : (f) => num(b(f)?.rot_err_deg);
    if (!plane) cols.push([`b${j}_err`, (f) => { const x = b(f); return x && typeof x.err_mm === 'number' ? num(x.err_mm / 1000) : null; }]);
    cols.push([`b${j}_ex`, e(0)], [`b${j}_ey`, e(1)]);
    if (!plane) cols.push([`b${j}_ez`, e(2)]);
    cols.push([`b${j}_rot`, rot]);
  }
  for (let i = 0; i < nc; i++) cols.push([`tension${i}`, (f) => num(f.cables?.tension?.[i])]);
  for (let j = 0; j < nb; j++) for (const [k, ax] of [[0, 'x'], [1, 'y']]) cols.push([`F${j}_${ax}`, (f) => num(f.disturbance?.F_ext?.[j]?.[k])]);
  return cols;
}

// events drawn as markers on every plot: event name → [kind, short label]
const MARKERS = {
  disturbance_started: ['disturbance', 'D on'], disturbance_ended: ['disturbance', 'D off'],
  disturbances_cleared: ['disturbance', 'D clear'], gains_changed: ['gains', 'gains'],
  resolver_changed: ['resolver', 'resolver'], reset: ['reset', 'reset'], solver_error: ['failure', 'failed'],
  trajectory_changed: ['trajectory', 'path'], end_of_run: ['reset', 'end of run'],
};

export class History {
  constructor(seconds = HISTORY_SECONDS, columns = [['t', (f) => f.t]]) {
    this.seconds = seconds;
    this.columns = columns;
    this.names = columns.map((c) => c[0]);
    this.cols = {};
    for (const n of this.names) this.cols[n] = [];
    this.version = 0;   // bumps on every change (plots redraw when it moved)
    this.resets = 0;
  }
  get length() { return this.cols.t.length; }
  get lastT() { const t = this.cols.t; return t.length ? t[t.length - 1] : null; }
  get firstT() { const t = this.cols.t; return t.length ? t[0] : null; }
  clear() {
    for (const n of this.names) this.cols[n].length = 0;
    this.version++;
    this.resets++;
  }
  push(frame) {
    const t = frame.t;
    if (typeof t !== 'number' || !Number.isFinite(t)) return;
    const last = this.lastT;
    if (last !== null) {
      if (t === last) {
        // paused: same time, keep the newest values (a step/gain change may not move t)
        const k = this.length - 1;
        for (const [n, g] of this.columns) this.cols[n][k] = g(frame);
        this.version++;
        return;
      }
      if (t < last) this.clear();   // reset or a new server run: start a new history
    }
    for (const [n, g] of this.columns) this.cols[n].push(g(frame));
    // drop what fell out of the window (in batches so the arrays are not shifted every frame)
    const tmin = t - this.seconds;
    const tc = this.cols.t;
    if (tc.length > 16 && tc[16] < tmin) {
      let k = 0;
      while (k < tc.length && tc[k] < tmin) k++;
      for (const n of this.names) this.cols[n].splice(0, k);
    }
    this.version++;
  }
  /** Columns as an array in the given order (uPlot data), from index `from` on (copies). */
  series(names, from = 0) { return names.map((n) => this.cols[n].slice(from)); }
  /** Index of the first sample with t >= t0. */
  indexAt(t0) {
    const tc = this.cols.t;
    let lo = 0, hi = tc.length;
    while (lo < hi) { const m = (lo + hi) >> 1; if (tc[m] < t0) lo = m + 1; else hi = m; }
    return lo;
  }
}

// Interpolate two frames: numbers linearly, *_deg angles of cables along the short way,
// everything else (booleans, strings) from the newer frame.
function lerpValue(a, b, u, key) {
  if (typeof a === 'number' && typeof b === 'number') {
    if (key === 'angle_deg') {
      let d = b - a;
      d -= 360 * Math.round(d / 360);
      return a + u * d;
    }
    return a + u * (b - a);
  }
  if (Array.isArray(a) && Array.isArray(b) && a.length === b.length) {
    return b.map((bv, i) => lerpValue(a[i], bv, u, key));
  }
  if (a && b && typeof a === 'object' && typeof b === 'object' && !Array.isArray(a) && !Array.isArray(b)) {
    const out = {};
    for (const k of Object.keys(b)) out[k] = k in a ? lerpValue(a[k], b[k], u, k) : b[k];
    return out;
  }
  return b;
}

export class SimState {
  constructor() {
    this.hello = null;
    this.gains = null;          // {macro:{kp,kd}, micro:{kp,kd}, NAME:{kp,kd} of further bodies} as last told by the server
    this.timeScale = null;
    this.resolver = null;
    this.rateHz = 30;
    this.latest = null;         // newest state frame
    this.buffer = [];           // [{frame, at}] at = local display time (ms)
    this.history = new History();
    this.kind = '';             // the room robot's dim, body and cable names (the history's columns, the plots)
    this.spatial = false;       // the room takes the robot file's command forms (6 gains a body)
    this.dim = 2;               // the robot's dim: 2-D views for 2, 3-D views for 3
    this.offset = null;         // local_ms - server wall_time_ms (lower envelope)
    this.frameTimes = [];       // arrival times for the frame-rate figure
    this.framesReceived = 0;
    this.lastArrival = 0;
    this.trail = [];            // [{t, macro:[dx,dy], micro:[dx,dy]}] of bodies 0 and 1 for the error view (m)
    this.markers = [];          // [{t, kind, label}] events of this run, drawn on the plots
    this.runs = 0;              // bumps when a new run starts (reset, new server run)
    this.failure = null;        // {t, message} while the solver is failed
  }

  newRun() {
    this.runs++;
    this.trail.length = 0;
    this.markers.length = 0;
  }

  marker(ev) {
    const m = MARKERS[ev.event];
    if (!m || typeof ev.t !== 'number') return;
    let label = m[1];
    if (ev.event === 'gains_changed') label = `${ev.stage || ev.body} gains`;
    if (ev.event === 'resolver_changed') label = ev.resolver;
    // a restart at the end of a run is drawn where the new run starts
    const t = ev.event === 'end_of_run' && ev.behaviour === 'restart' ? 0 : ev.t;
    this.markers.push({ t, kind: m[0], label, event: ev.event });
    if (this.markers.length > 500) this.markers.splice(0, this.markers.length - 500);
  }

  onHello(h) {
    this.hello = h;
    // the columns follow the robot's dim and names; a room of another robot starts a new history
    this.spatial = isSpatial(h);
    this.dim = h.robot && h.robot.dim === 3 ? 3 : 2;
    const kind = h.robot ? JSON.stringify([h.robot.dim, h.robot.bodies.map((b) => b.name), h.robot.cables.map((c) => c.name || '')]) : '';
    if (kind !== this.kind) {
      this.kind = kind;
      this.history = new History(HISTORY_SECONDS, h.robot ? robotColumns(h.robot) : undefined);
    }
    // the scenario's own trajectory, restored on reset (trajectory_changed replaces it meanwhile)
    this.scenarioWaypoints = h.scenario && Array.isArray(h.scenario.waypoints) ? h.scenario.waypoints : [];
    this.gains = h.gains ? JSON.parse(JSON.stringify(h.gains)) : null;
    this.timeScale = h.time_scale;
    this.resolver = h.resolver;
    this.rateHz = (h.rates && h.rates.default_hz) || 30;
    this.buffer.length = 0;
    this.offset = null;
    this.trail.length = 0;
    this.frameTimes.length = 0;
    this.latest = null;   // numbers show the new server's frames only
    this.newRun();
    // servers with rooms tell a late joiner the room's run state and the failure's reason
    this.failure = h.failed ? { t: h.t, message: typeof h.failure === 'string' ? h.failure : null } : null;
    this.pauseReason = h.pause_reason || (h.run_state === 'ended' ? 'end_of_run' : null);
    this.lockstep = !!(h.room && h.room.clock === 'lockstep');
    this.lap = typeof h.lap === 'number' ? h.lap : null;
    this.resetSeen = false;
  }

  onEvent(ev) {
    if (ev.event === 'gains_changed' && this.gains && (ev.stage === 'macro' || ev.stage === 'micro' || typeof ev.body === 'string')) {
      // bodies 0 and 1 by stage, the further ones by name (the hello's gains keys)
      this.gains[ev.stage === 'macro' || ev.stage === 'micro' ? ev.stage : ev.body] = { kp: ev.kp, kd: ev.kd };
    } else if (ev.event === 'time_scale_changed') {
      this.timeScale = ev.time_scale;
    } else if (ev.event === 'resolver_changed') {
      this.resolver = ev.resolver;
    } else if (ev.event === 'trajectory_changed' && Array.isArray(ev.waypoints) && this.hello && this.hello.scenario) {
      this.hello.scenario.waypoints = ev.waypoints;
    } else if (ev.event === 'reset') {
      this.newRun();
      this.resetSeen = true;   // the frames of the new run clear the history without a 2nd newRun
      this.failure = null;
      if (this.hello && this.hello.scenario) this.hello.scenario.waypoints = this.scenarioWaypoints;
    } else if (ev.event === 'solver_error') {
      this.failure = { t: ev.t, message: ev.message };
    } else if (ev.event === 'resumed') {
      this.failure = null;
      this.pauseReason = null;
    } else if (ev.event === 'paused') {
      this.pauseReason = ev.reason || null;
    } else if (ev.event === 'end_of_run') {
      this.lap = ev.lap;
      if (ev.behaviour === 'restart') { this.newRun(); this.resetSeen = true; }
      else this.pauseReason = 'end_of_run';
    }
    this.marker(ev);
  }

  onFrame(f) {
    const arrival = nowMs();
    this.framesReceived++;
    this.lastArrival = arrival;
    // the server's build times of the frames (wall_time), so bursts in delivery (a busy tab)
    // do not show as a higher rate
    const built = typeof f.wall_time === 'number' ? f.wall_time * 1000 : arrival;
    this.frameTimes.push(built);
    while (this.frameTimes.length && this.frameTimes[0] < built - 2000) this.frameTimes.shift();
    if (typeof f.time_scale === 'number') this.timeScale = f.time_scale;
    const prev = this.latest;
    this.latest = f;

    // Place the frame on the local clock: wall_time (server) + offset, where offset follows
    // the lower envelope of (arrival - wall_time) so network jitter does not shake the motion.
    let at = arrival;
    if (typeof f.wall_time === 'number') {
      const sample = arrival - f.wall_time * 1000;
      if (this.offset === null || sample < this.offset || Math.abs(sample - this.offset) > 1000) this.offset = sample;
      else this.offset += 0.05;   // creep up slowly to follow drift
      at = f.wall_time * 1000 + this.offset;
    }
    if (prev && typeof prev.t === 'number' && f.t < prev.t) {
      this.buffer.length = 0;   // time went back (reset): no interpolation across it
      if (!this.resetSeen) this.newRun();
    }
    if (prev && f.t > 0) this.resetSeen = false;
    if (!f.failed) this.failure = null;
    else if (!this.failure) this.failure = { t: f.t, message: null };
    const last = this.buffer[this.buffer.length - 1];
    if (last && at <= last.at) at = last.at + 0.001;
    this.buffer.push({ frame: f, at });
    if (this.buffer.length > 32) this.buffer.splice(0, this.buffer.length - 32);

    // everything below reads the generic form (bodies[], cables, F_ext)
    const g = genericFrame(this.hello, f);
    this.history.push(g);
    const sb = g.bodies;
    if (Array.isArray(sb) && sb.length >= 2 && sb[0].p && sb[0].p_des && sb[1].p && sb[1].p_des) {
      // actual − desired in the world's x-y plane (the error view is a top view)
      const tl = this.trail[this.trail.length - 1];
      if (!tl || g.t !== tl.t) {
        const d = (b) => [b.p[0] - b.p_des[0], b.p[1] - b.p_des[1]];
        this.trail.push({ t: g.t, macro: d(sb[0]), micro: d(sb[1]) });
        while (this.trail.length && this.trail[0].t < g.t - 3) this.trail.shift();
      }
    }
  }

  /** Frames received per second over the last 2 s (by the server's clock). */
  frameRate() {
    const n = this.frameTimes.length;
    if (n < 2 || nowMs() - this.lastArrival > 1000) return 0;
    const span = this.frameTimes[n - 1] - this.frameTimes[0];
    return span > 0 ? ((n - 1) * 1000) / span : 0;
  }

  /** The state to draw now: interpolated between the two frames around (now - delay). */
  sample(now = nowMs()) {
    const b = this.buffer;
    if (!b.length) return null;
    const period = 1000 / Math.max(1, this.rateHz);
    const target = now - (1.5 * period + 5);
    if (target >= b[b.length - 1].at) return b[b.length - 1].frame;
    if (target <= b[0].at) return b[0].frame;
    let k = b.length - 1;
    while (k > 0 && b[k - 1].at > target) k--;
    const A = b[k - 1], B = b[k];
    const u = (target - A.at) / (B.at - A.at);
    if (!(u > 0)) return A.frame;
    if (u >= 1) return B.frame;
    return lerpValue(A.frame, B.frame, u, '');
  }
}
