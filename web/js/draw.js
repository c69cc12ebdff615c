// The magnified tracking error view (every robot, a top view: x right, y up), the paper's
// workspace bounds of its Table 1 robot (the header's warnings in a room with `params`) and the
// scale helpers of the views. The robot views are plane.js (dim 2) and space.js (dim 3).

import { CanvasView } from './canvasview.js';
import { theme } from './theme.js';
import { quantity } from './format.js';
import { genericFrame, yawOf, angleDiff } from './bodies.js';

const TABLE1 = {
  R_A: 900, R_B: 10, R_a: 10, R_b: 2,
  theta_A_deg: [-135, -45, 45, 135], theta_B_deg: [-45, -135, 135, 45],
  theta_a_deg: [-45, 45, 135, -135], theta_b_deg: [45, -45, -135, 135],
  tau_A_max: 5000, tau_a_max: 50,
};

const D2R = Math.PI / 180;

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

function params(hello) {
  return Object.assign({}, TABLE1, hello && hello.params ? hello.params : {});
}

function ring(R, degs) { return degs.map((d) => [R * Math.cos(d * D2R), R * Math.sin(d * D2R)]); }

function place(pts, x, y, angDeg) {
  const c = Math.cos(angDeg * D2R), s = Math.sin(angDeg * D2R);
  return pts.map(([px, py]) => [x + c * px - s * py, y + s * px + c * py]);
}

/** Geometry of the paper's mechanism at one state (absolute, metres), from the frame's bodies
 *  0 and 1 (bodies.js reads a planar frame into them). */
export function geometry(hello, st) {
  const p = params(hello);
  const g0 = genericFrame(hello, st);
  const sb = g0 && Array.isArray(g0.bodies) ? g0.bodies : [];
  const pose = (b, pk, qk) => (b && Array.isArray(b[pk]) ? { x: b[pk][0], y: b[pk][1], ang: yawOf(b[qk]) } : null);
  const G = pose(sb[0], 'p', 'q') || { x: 0, y: 0, ang: 0 };
  const g = pose(sb[1], 'p', 'q') || G;
  const A = ring(p.R_A, p.theta_A_deg);
  const B = place(ring(p.R_B, p.theta_B_deg), G.x, G.y, G.ang);
  const a = place(ring(p.R_a, p.theta_a_deg), G.x, G.y, G.ang);
  const b = place(ring(p.R_b, p.theta_b_deg), g.x, g.y, g.ang);
  const out = { p, A, B, a, b, G: [G.x, G.y], g: [g.x, g.y], phi: G.ang };
  const d = pose(sb[0], 'p_des', 'q_des');
  if (d) {
    const dm = pose(sb[1], 'p_des', 'q_des') || d;
    out.Bd = place(ring(p.R_B, p.theta_B_deg), d.x, d.y, d.ang);
    out.bd = place(ring(p.R_b, p.theta_b_deg), dm.x, dm.y, dm.ang);
    out.Gd = [d.x, d.y];
    out.gd = [dm.x, dm.y];
  }
  return out;
}

/**
 * How close each platform is to the edge of its workspace, as a fraction (1 = at the edge):
 * the macro platform's centre against the base circle R_A, the micro platform's corners b_i
 * against the square of its winches a_i on the macro platform (in the macro frame).
 */
export function workspaceUse(geo) {
  const p = geo.p;
  const macro = Math.hypot(geo.G[0], geo.G[1]) / Math.max(1e-9, p.R_A - p.R_B);
  const c = Math.cos(-geo.phi * D2R), s = Math.sin(-geo.phi * D2R);
  const half = p.R_a * Math.SQRT1_2;
  let micro = 0;
  for (const q of geo.b) {
    const dx = q[0] - geo.G[0], dy = q[1] - geo.G[1];
    const x = c * dx - s * dy, y = s * dx + c * dy;
    micro = Math.max(micro, Math.abs(x) / half, Math.abs(y) / half);
  }
  return { macro, micro };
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
