// The magnified tracking error view (every robot, a top view: x right, y up), the workspace of
// a dim-2 robot's bodies from its own points (the header's warnings) and the scale helpers of the
// views. The robot views are plane.js (dim 2) and space.js (dim 3).

import { CanvasView } from './canvasview.js';
import { theme } from './theme.js';
import { quantity } from './format.js';
import { genericFrame, yawOf, angleDiff } from './bodies.js';

/** A nice round number (1, 2, 5 × 10^k) not above x. */
export function niceBelow(x) {
  if (!(x > 0)) return 1;
  const p = Math.pow(10, Math.floor(Math.log10(x)));
  const m = x / p;
  return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
}
/** A nice round number (1, 2, 5 × 10^k) not below x. */
export function niceAbove(x) {
  if (!(x > 0)) return 1;
  const p = Math.pow(10, Math.floor(Math.log10(x)));
  const m = x / p;
  return (m <= 1 ? 1 : m <= 2 ? 2 : m <= 5 ? 5 : 10) * p;
}

export const fmtLength = (m) => quantity(m, 'm');
export const fmtForce = (n) => quantity(n, 'N');

const D2R = Math.PI / 180;
const yawRot = (v, a) => [Math.cos(a) * v[0] - Math.sin(a) * v[1], Math.sin(a) * v[0] + Math.cos(a) * v[1]];   // a in rad

/** Each body of a dim-2 robot at one state, in the frame that carries its cables (the ground, or
 *  the one body all its cables are anchored on), from the robot's own points (hello.robot) and
 *  the frame's bodies (bodies.js reads a planar frame into them): its centre c, its cable points
 *  att and their winches anc (m). Bodies whose cables leave from more than one frame, and every
 *  body of a dim-3 robot, have none. */
export function geometry(hello, st) {
  const robot = hello && hello.robot;
  const g = genericFrame(hello, st);
  const sb = g && Array.isArray(g.bodies) ? g.bodies : [];
  if (!robot || robot.dim !== 2 || !Array.isArray(robot.bodies)) return { bodies: [] };
  const index = (name) => robot.bodies.findIndex((b) => b.name === name);
  const pose = (j) => (j < 0 ? { c: [0, 0], a: 0 } : sb[j] && Array.isArray(sb[j].p) ? { c: [sb[j].p[0], sb[j].p[1]], a: yawOf(sb[j].q) * D2R } : null);
  const bodies = [];
  robot.bodies.forEach((b, j) => {
    const mine = (robot.cables || []).filter((c) => c.body === b.name && Array.isArray(c.point) && Array.isArray(c.anchor_point));
    const carriers = new Set(mine.map((c) => c.anchor));
    if (mine.length < 3 || carriers.size !== 1) return;
    const name = [...carriers][0], k = name === 'ground' ? -1 : index(name);
    const me = pose(j), on = pose(k);
    if (!me || !on || (k >= 0 && k === j)) return;
    // the body's points in the carrier's frame: rotate into the world, then back by the carrier's yaw
    const local = (w) => yawRot([w[0] - on.c[0], w[1] - on.c[1]], -on.a);
    const world = (v) => { const r = yawRot(v, me.a); return [me.c[0] + r[0], me.c[1] + r[1]]; };
    bodies.push({
      name: b.name, carrier: k < 0 ? null : name, c: local(me.c),
      att: mine.map((c) => local(world(c.point))), anc: mine.map((c) => [c.anchor_point[0], c.anchor_point[1]]),
    });
  });
  return { bodies };
}

/** The largest of the gauges of the points pts in the convex outline of the winches anc (1 = on it). */
function outlineGauge(anc, pts) {
  const cx = anc.reduce((s, q) => s + q[0], 0) / anc.length, cy = anc.reduce((s, q) => s + q[1], 0) / anc.length;
  const v = anc.map((q) => [q[0] - cx, q[1] - cy]).sort((u, w) => Math.atan2(u[1], u[0]) - Math.atan2(w[1], w[0]));
  let use = 0;
  for (let i = 0; i < v.length; i++) {
    const p = v[i], q = v[(i + 1) % v.length], n = [q[1] - p[1], p[0] - q[0]];   // outward normal of edge p -> q
    const h = n[0] * p[0] + n[1] * p[1];
    if (!(h > 0)) continue;
    for (const r of pts) use = Math.max(use, (n[0] * (r[0] - cx) + n[1] * (r[1] - cy)) / h);
  }
  return use;
}

/**
 * How close each body of a dim-2 robot is to the edge of its workspace, as a fraction (1 = at
 * the edge), keyed by body name. A body hung on the ground: its centre against the disc of its
 * winches (paper §2, |G| < R_A - R_B: the anchors' least distance from their centroid less the
 * attachments' largest distance from the body's centre, as the server's sim/spatial_ws.h); a body
 * hung on another: its cable points against the outline of its winches on that body (the paper's
 * micro corners b_i within the square of the a_i).
 */
export function workspaceUse(geo) {
  const use = {};
  for (const b of geo.bodies) {
    if (b.carrier) { use[b.name] = outlineGauge(b.anc, b.att); continue; }
    const cx = b.anc.reduce((s, q) => s + q[0], 0) / b.anc.length, cy = b.anc.reduce((s, q) => s + q[1], 0) / b.anc.length;
    const R = Math.min(...b.anc.map((q) => Math.hypot(q[0] - cx, q[1] - cy)));
    const r = Math.max(...b.att.map((q) => Math.hypot(q[0] - b.c[0], q[1] - b.c[1])));
    use[b.name] = Math.hypot(b.c[0] - cx, b.c[1] - cy) / Math.max(1e-9, R - r);
  }
  return use;
}

export class ErrorView extends CanvasView {
  constructor(canvas) { super(canvas); this.range = 1e-4; this.run = -1; this.fresh = 0; }

  /** @param run the state's run counter: a new run (reset) takes the new scale at once */
  draw(hello, st, trail, run) {
    const c = this.begin();
    if (!c) return;
    const C = theme.colors;
    // current offsets actual − desired (m) in the world's x-y plane (a top view of the error)
    const g = genericFrame(hello, st);
    const sb = g && Array.isArray(g.bodies) && g.bodies.length >= 2 && g.bodies.slice(0, 2).every((b) => b.p && b.p_des) ? g.bodies : null;
    const xy = (b) => [b.p[0] - b.p_des[0], b.p[1] - b.p_des[1]];
    const cur = sb ? { macro: xy(sb[0]), micro: xy(sb[1]) } : null;
    let m = 0;
    for (const q of trail) m = Math.max(m, Math.hypot(q.macro[0], q.macro[1]), Math.hypot(q.micro[0], q.micro[1]));
    if (cur) m = Math.max(m, Math.hypot(...cur.macro), Math.hypot(...cur.micro));
    const target = niceAbove(Math.max(m * 1.15, 1e-7));
    // ease the range so the scale does not jump every frame (grow at once, shrink slowly);
    // a new run starts from its own scale
    // (the run counter moves at the reset event, a frame or two before the new run's frames:
    // follow the target at once for the first half second of drawing)
    if (run !== this.run) { this.run = run; this.fresh = 30; }
    if (this.fresh > 0) { this.fresh--; this.range = target; }
    this.range = target > this.range ? target : this.range + (target - this.range) * 0.03;
    const R = this.range;
    const s = (Math.min(this.w, this.h) / 2 - 16) / R;
    this.setFrame(0, 0, s);
    this.note('+ desired', 10, 16, { color: C.desired });
    const fx = (v, unit) => quantity(v, unit, 3);
    if (sb) {
      const plane = !!(hello && hello.robot && hello.robot.dim === 2);
      sb.slice(0, 2).forEach((b, j) => {
        const text = plane ? `● ${b.name} |e| ${fx(Math.hypot(...xy(b)), 'm')}, θ ${fx(angleDiff(yawOf(b.q), yawOf(b.q_des)), 'deg')}`
          : `● ${b.name} |e| ${fx(b.err_mm / 1000, 'm')} (3-D), rotation ${fx(b.rot_err_deg, 'deg')}`;
        this.note(text, 10, 30 + 14 * j, { color: j ? C.micro : C.macro });
      });
      this.note('top view: x right, y up', 10, 58, { color: C.muted, size: 10 });
    }
    this.note('trail: last 3 s', this.w - 10, this.h - 10, { color: C.muted, align: 'right', up: true });
    const ringStep = niceBelow(R / 2);
    c.lineWidth = 1;
    for (let r = ringStep; r <= R * 1.001; r += ringStep) {
      c.strokeStyle = C.grid;
      c.beginPath(); c.arc(this.X(0), this.Y(0), r * s, 0, 2 * Math.PI); c.stroke();
      const k = r * s * Math.SQRT1_2;
      this.label(fmtLength(r), this.X(0) + k, this.Y(0) - k, { color: C.gridText, size: 10, offsets: [[3, -3], [3, 12], [-3, -3]] });
    }
    this.line([this.X(-R), this.Y(0)], [this.X(R), this.Y(0)], C.grid, 1);
    this.line([this.X(0), this.Y(-R)], [this.X(0), this.Y(R)], C.grid, 1);
    const o = this.P([0, 0]);
    this.line([o[0] - 9, o[1]], [o[0] + 9, o[1]], C.desired, 1.5);
    this.line([o[0], o[1] - 9], [o[0], o[1] + 9], C.desired, 1.5);
    for (const [key, color] of [['macro', C.macro], ['micro', C.micro]]) {
      const n = trail.length;
      if (n > 1) {
        c.lineWidth = 1.5;
        for (let i = 1; i < n; i++) {
          c.strokeStyle = color;
          c.globalAlpha = 0.15 + 0.75 * (i / n);
          c.beginPath();
          c.moveTo(this.X(trail[i - 1][key][0]), this.Y(trail[i - 1][key][1]));
          c.lineTo(this.X(trail[i][key][0]), this.Y(trail[i][key][1]));
          c.stroke();
        }
        c.globalAlpha = 1;
      }
      if (cur) {
        const P = this.P(cur[key]);
        this.dot(P, 5, color);
        c.strokeStyle = C.bg; c.lineWidth = 1; c.beginPath(); c.arc(P[0], P[1], 5, 0, 2 * Math.PI); c.stroke();
      }
    }
    const bar = niceBelow((this.w * 0.28) / this.s);
    this.scaleBar(bar, fmtLength(bar));
    this.summary = cur ? `Tracking error, actual relative to desired, ${fmtLength(R)} to the edge: ${sb[0].name} ${fmtLength(Math.hypot(...cur.macro))}, ${sb[1].name} ${fmtLength(Math.hypot(...cur.micro))}.` : 'Tracking error: waiting for the server.';
  }
}
