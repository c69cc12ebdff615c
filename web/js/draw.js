// The three canvas views: overview (base circle, macro cables), close-up of the macro platform
// (micro cables, micro platform) and the magnified tracking error. Every view keeps x and y at
// the same scale and carries a scale bar. Cables are drawn in their own colour (theme.js, the
// same as in the tension plot and its legend), thicker with tension, haloed when saturated and
// dashed when asked to push.

import { CanvasView } from './canvasview.js';
import { theme, alpha, CABLE_NAMES } from './theme.js';
import { quantity } from './format.js';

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

/** Geometry of the mechanism at one state (absolute, metres). */
export function geometry(hello, st) {
  const p = params(hello);
  const G = st && st.macro ? st.macro : { x: 0, y: 0, phi_deg: 0 };
  const g = st && st.micro ? st.micro : { x: G.x, y: G.y, psi_deg: G.phi_deg };
  const A = ring(p.R_A, p.theta_A_deg);
  const B = place(ring(p.R_B, p.theta_B_deg), G.x, G.y, G.phi_deg || 0);
  const a = place(ring(p.R_a, p.theta_a_deg), G.x, G.y, G.phi_deg || 0);
  const b = place(ring(p.R_b, p.theta_b_deg), g.x, g.y, g.psi_deg || 0);
  const out = { p, A, B, a, b, G: [G.x, G.y], g: [g.x, g.y], phi: G.phi_deg || 0 };
  if (st && st.desired && st.desired.macro) {
    const d = st.desired.macro, dm = st.desired.micro || { x: d.x, y: d.y, psi_deg: d.phi_deg };
    out.Bd = place(ring(p.R_B, p.theta_B_deg), d.x, d.y, d.phi_deg || 0);
    out.bd = place(ring(p.R_b, p.theta_b_deg), dm.x, dm.y, dm.psi_deg || 0);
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

/** Points sorted by angle around their centroid (a convex outline). */
function outline(pts) {
  const cx = pts.reduce((s, q) => s + q[0], 0) / pts.length;
  const cy = pts.reduce((s, q) => s + q[1], 0) / pts.length;
  return pts.slice().sort((u, v) => Math.atan2(u[1] - cy, u[0] - cx) - Math.atan2(v[1] - cy, v[0] - cx));
}

function arrowLen(F, ref) {
  const mag = Math.hypot(F[0], F[1]);
  return 14 + 46 * Math.sqrt(Math.min(2, mag / ref));
}

class MechanismView extends CanvasView {
  /** Cable i from p to q: its colour, width by tension; saturation / push marked at `markAt`. */
  cable(p, q, cab, i, tmax, baseWidth, markAt) {
    const T = cab && cab.tension ? cab.tension[i] : NaN;
    const r = Math.abs(T) / tmax;
    const sat = !!(cab && cab.saturated && cab.saturated[i]);
    const push = !!(cab && cab.push && cab.push[i]);
    const width = baseWidth * (0.7 + 2.3 * Math.min(1, Number.isFinite(r) ? r : 0));
    if (sat) this.line(p, q, alpha(theme.colors.saturated, 0.35), width + 6);
    this.line(p, q, theme.cables[i], width, push ? [7, 5] : null);
    if (sat || push) {
      const m = markAt || [(p[0] + q[0]) / 2, (p[1] + q[1]) / 2];
      const c = this.ctx;
      const col = sat ? theme.colors.saturated : theme.colors.push;
      c.lineWidth = 2; c.strokeStyle = col;
      c.beginPath(); c.arc(m[0], m[1], 6, 0, 2 * Math.PI); c.stroke();
      this.marker(m[0], m[1], 7);
      this.label(sat && push ? 'sat+push' : sat ? 'sat' : 'push', m[0], m[1], { color: col, bold: true, offsets: [[9, -4], [9, 12], [-9, -4], [-9, 12]] });
    }
  }

  widthKey(label) {
    this.note(`cable width ∝ tension (${label})`, this.w - 10, 16, { color: theme.colors.muted, size: 10, align: 'right' });
  }
}

export class OverviewView extends MechanismView {
  draw(hello, st) {
    const c = this.begin();
    if (!c) return;
    const C = theme.colors;
    const geo = geometry(hello, st);
    const p = geo.p;
    const R = p.R_A;
    const s = (Math.min(this.w, this.h) / 2 - 18) / (R * 1.04);
    this.setFrame(0, 0, s);
    c.strokeStyle = C.grid; c.lineWidth = 1;
    for (let r = 300; r < R; r += 300) { c.beginPath(); c.arc(this.X(0), this.Y(0), r * s, 0, 2 * Math.PI); c.stroke(); }
    this.line([this.X(-R), this.Y(0)], [this.X(R), this.Y(0)], C.grid, 1);
    this.line([this.X(0), this.Y(-R)], [this.X(0), this.Y(R)], C.grid, 1);
    c.strokeStyle = C.base; c.lineWidth = 1.5; c.setLineDash([6, 5]);
    c.beginPath(); c.arc(this.X(0), this.Y(0), R * s, 0, 2 * Math.PI); c.stroke(); c.setLineDash([]);
    this.note(`R_A = ${fmtLength(R)}`, 10, 16, { color: C.muted });
    this.widthKey(`max ${fmtForce(p.tau_A_max)}`);
    const cab = st && st.cables;
    for (let i = 0; i < 4; i++) this.cable(this.P(geo.A[i]), this.P(geo.B[i]), cab, i, p.tau_A_max, 2, this.P(geo.A[i]));
    const Gp = this.P(geo.G);
    const ringR = Math.max(10, p.R_B * s * 1.8);
    this.avoid(Gp[0], Gp[1], ringR + 2);
    // the winches first, so that no cable's name covers another's winch
    geo.A.forEach((q, i) => { const P = this.P(q); this.dot(P, 4, theme.cables[i]); this.marker(P[0], P[1], 5); });
    geo.A.forEach((q, i) => {
      const P = this.P(q);
      const ox = q[0] >= 0 ? -8 : 8, oy = q[1] >= 0 ? 16 : -8;
      this.label(CABLE_NAMES[i], P[0], P[1], { color: theme.cables[i], bold: true, offsets: [[ox, oy], [ox, -oy + 8], [ox * 2.5, oy]] });
    });
    this.poly(outline(geo.B).map((q) => this.P(q)), { fill: alpha(C.macro, 0.6), stroke: C.macro, width: 1 });
    c.strokeStyle = C.macro; c.lineWidth = 1.2;
    c.beginPath(); c.arc(Gp[0], Gp[1], ringR, 0, 2 * Math.PI); c.stroke();
    const half = Math.max(15 * s, 14);
    c.strokeStyle = alpha(C.micro, 0.7); c.lineWidth = 1; c.setLineDash([3, 3]);
    c.strokeRect(Gp[0] - half, Gp[1] - half, 2 * half, 2 * half);
    c.setLineDash([]);
    const FD = st && st.disturbance && st.disturbance.F_D;
    if (FD && Math.hypot(FD[0], FD[1]) > 0) this.arrow(Gp, FD, C.arrowMacro, `F_D ${fmtForce(Math.hypot(FD[0], FD[1]))}`, arrowLen(FD, p.tau_A_max) + 10);
    this.label('macro platform', Gp[0], Gp[1], { color: C.macro, offsets: [[ringR + 6, -ringR], [ringR + 6, ringR + 10], [-ringR - 6, -ringR], [-ringR - 6, ringR + 10]] });
    const bar = niceBelow((this.w * 0.28) / this.s);
    this.scaleBar(bar, fmtLength(bar));
    if (!st) this.label('waiting for the server…', this.w / 2, this.h / 2 + 40, { color: C.muted, offsets: [[0, 0, 'center']] });
    this.summary = st ? `Overview of the base circle (R_A ${fmtLength(R)}): macro platform at x ${fmtLength(geo.G[0])}, y ${fmtLength(geo.G[1])}; macro cable tensions ${CABLE_NAMES.slice(0, 4).map((n, i) => `${n} ${fmtForce(cab ? cab.tension[i] : NaN)}`).join(', ')}.` : 'Overview: waiting for the server.';
  }
}

export class CloseupView extends MechanismView {
  constructor(canvas) { super(canvas); this.center = null; }

  /** Centre on the scenario's waypoints (the motion stays visible); follow if it leaves. */
  frameFor(hello, geo) {
    const wps = hello && hello.scenario && Array.isArray(hello.scenario.waypoints) ? hello.scenario.waypoints : [];
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    for (const w of wps) {
      for (const k of ['macro', 'micro']) {
        const q = w[k];
        if (q && Number.isFinite(q.x) && Number.isFinite(q.y)) {
          x0 = Math.min(x0, q.x); x1 = Math.max(x1, q.x); y0 = Math.min(y0, q.y); y1 = Math.max(y1, q.y);
        }
      }
    }
    let cx = 0, cy = 0, half = 15;
    if (x0 <= x1 && (x1 - x0) < 200 && (y1 - y0) < 200) {
      cx = (x0 + x1) / 2; cy = (y0 + y1) / 2;
      half = Math.max(15, Math.max(x1 - x0, y1 - y0) / 2 + geo.p.R_B * 1.4);
    }
    if (Math.abs(geo.G[0] - cx) > half - geo.p.R_B || Math.abs(geo.G[1] - cy) > half - geo.p.R_B) { cx = geo.G[0]; cy = geo.G[1]; }
    return { cx, cy, half };
  }

  draw(hello, st) {
    const c = this.begin();
    if (!c) return;
    const C = theme.colors;
    const geo = geometry(hello, st);
    const p = geo.p;
    const { cx, cy, half } = this.frameFor(hello, geo);
    const s = (Math.min(this.w, this.h) / 2) / half;
    this.setFrame(cx, cy, s);
    c.strokeStyle = C.grid; c.lineWidth = 1;
    const step = 5;
    for (let x = Math.ceil((cx - half * 1.5) / step) * step; x <= cx + half * 1.5; x += step) this.line([this.X(x), 0], [this.X(x), this.h], C.grid, 1);
    for (let y = Math.ceil((cy - half * 1.5) / step) * step; y <= cy + half * 1.5; y += step) this.line([0, this.Y(y)], [this.w, this.Y(y)], C.grid, 1);
    this.note(`view ${fmtLength(2 * half)} wide`, 10, 16, { color: C.muted });
    this.note('- - desired', 10, 30, { color: C.desired });
    this.widthKey(`max ${fmtForce(p.tau_A_max)} / ${fmtForce(p.tau_a_max)}`);
    const use = workspaceUse(geo);
    if (use.micro > 0.8) this.note(`micro platform at ${(100 * use.micro).toFixed(0)} % of its workspace`, this.w / 2, this.h - 30, { color: C.warn, bold: true, align: 'center', up: true });
    const cab = st && st.cables;
    const G = this.P(geo.G);
    this.avoid(G[0], G[1], p.R_b * s * 1.5);
    for (let i = 0; i < 4; i++) {
      const B = this.P(geo.B[i]);
      const d = [geo.A[i][0] - geo.B[i][0], geo.A[i][1] - geo.B[i][1]];
      const L = Math.hypot(d[0], d[1]) || 1;
      const mark = this.P([geo.B[i][0] + d[0] / L * half * 0.3, geo.B[i][1] + d[1] / L * half * 0.3]);
      this.cable(this.P(geo.A[i]), B, cab, i, p.tau_A_max, 2.5, mark);
    }
    if (geo.Bd) this.poly(outline(geo.Bd).map((q) => this.P(q)), { stroke: alpha(C.desired, 0.55), width: 1, dash: [4, 4] });
    this.poly(outline(geo.B).map((q) => this.P(q)), { fill: alpha(C.macro, 0.16), stroke: C.macro, width: 2 });
    for (let i = 0; i < 4; i++) {
      const q = [geo.a[i][0] + 0.4 * (geo.b[i][0] - geo.a[i][0]), geo.a[i][1] + 0.4 * (geo.b[i][1] - geo.a[i][1])];
      this.cable(this.P(geo.a[i]), this.P(geo.b[i]), cab, 4 + i, p.tau_a_max, 1.6, this.P(q));
    }
    geo.a.forEach((q, i) => { const P = this.P(q); this.dot(P, 3.5, theme.cables[4 + i]); this.marker(P[0], P[1], 4.5); });
    if (geo.bd) this.poly(outline(geo.bd).map((q) => this.P(q)), { stroke: alpha(C.desired, 0.55), width: 1, dash: [3, 3] });
    this.poly(outline(geo.b).map((q) => this.P(q)), { fill: alpha(C.micro, 0.35), stroke: C.micro, width: 2 });
    this.dot(G, 2.5, C.macro);
    this.dot(this.P(geo.g), 2.5, C.micro);
    const dist = st && st.disturbance;
    if (dist && dist.F_D && Math.hypot(dist.F_D[0], dist.F_D[1]) > 0) {
      this.arrow(G, dist.F_D, C.arrowMacro, `F_D ${fmtForce(Math.hypot(dist.F_D[0], dist.F_D[1]))}`, arrowLen(dist.F_D, p.tau_A_max) + 40);
    }
    if (dist && dist.F_d && Math.hypot(dist.F_d[0], dist.F_d[1]) > 0) {
      this.arrow(this.P(geo.g), dist.F_d, C.arrowMicro, `F_d ${fmtForce(Math.hypot(dist.F_d[0], dist.F_d[1]))}`, arrowLen(dist.F_d, p.tau_a_max));
    }
    // cable names: a_i outward from the winch, A_i along the cable toward its base point
    geo.a.forEach((q, i) => {
      const P = this.P(q), out = [q[0] - geo.G[0], q[1] - geo.G[1]], L = Math.hypot(out[0], out[1]) || 1;
      const ux = out[0] / L, uy = -out[1] / L;
      this.label(CABLE_NAMES[4 + i], P[0], P[1], { color: theme.cables[4 + i], bold: true, offsets: [[ux * 14, uy * 14 + 4, 'center'], [ux * 26, uy * 26 + 4, 'center'], [ux * 14 + 14, uy * 14 + 4, 'center'], [ux * 14 - 14, uy * 14 + 4, 'center']] });
    });
    for (let i = 0; i < 4; i++) {
      const d = [geo.A[i][0] - geo.B[i][0], geo.A[i][1] - geo.B[i][1]];
      const L = Math.hypot(d[0], d[1]) || 1;
      const lab = this.P([geo.B[i][0] + d[0] / L * half * 0.55, geo.B[i][1] + d[1] / L * half * 0.55]);
      this.label(CABLE_NAMES[i], lab[0], lab[1], { color: theme.cables[i], bold: true, offsets: [[6, -4], [-6, -4], [6, 14], [-6, 14]] });
    }
    const bar = niceBelow((this.w * 0.28) / this.s);
    this.scaleBar(bar, fmtLength(bar));
    this.use = use;
    this.summary = st ? `Close-up of the macro platform, ${fmtLength(2 * half)} wide: micro platform at x ${fmtLength(geo.g[0])}, y ${fmtLength(geo.g[1])}, ${(100 * use.micro).toFixed(0)} % of its workspace; micro cable tensions ${CABLE_NAMES.slice(4).map((n, i) => `${n} ${fmtForce(cab ? cab.tension[4 + i] : NaN)}`).join(', ')}.` : 'Close-up: waiting for the server.';
  }
}

export class ErrorView extends CanvasView {
  constructor(canvas) { super(canvas); this.range = 1e-4; this.run = -1; this.fresh = 0; }

  /** @param run the state's run counter: a new run (reset) takes the new scale at once */
  draw(hello, st, trail, run) {
    const c = this.begin();
    if (!c) return;
    const C = theme.colors;
    // current offsets actual - desired (m)
    // a spatial frame: actual − desired in the world's x-y plane (a top view of the error)
    const sb = st && Array.isArray(st.bodies) && st.bodies.length >= 2 && st.bodies.every((b) => b.p && b.p_des) ? st.bodies : null;
    const xy = (b) => [b.p[0] - b.p_des[0], b.p[1] - b.p_des[1]];
    const cur = sb ? { macro: xy(sb[0]), micro: xy(sb[1]) }
      : st && st.error && st.error.macro && st.error.micro
        ? { macro: [-st.error.macro.x, -st.error.macro.y], micro: [-st.error.micro.x, -st.error.micro.y] }
        : null;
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
      sb.slice(0, 2).forEach((b, j) => this.note(`● ${b.name} |e| ${fx(b.err_mm / 1000, 'm')} (3-D), rotation ${fx(b.rot_err_deg, 'deg')}`, 10, 30 + 14 * j, { color: j ? C.micro : C.macro }));
      this.note('top view: x right, y up', 10, 58, { color: C.muted, size: 10 });
    } else if (st && st.error) {
      const em = st.error.macro, eu = st.error.micro;
      if (em) this.note(`● macro |e| ${fx(Math.hypot(em.x, em.y), 'm')}, φ ${fx(em.phi_deg, 'deg')}`, 10, 30, { color: C.macro });
      if (eu) this.note(`● micro |e| ${fx(Math.hypot(eu.x, eu.y), 'm')}, ψ ${fx(eu.psi_deg, 'deg')}`, 10, 44, { color: C.micro });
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
    this.summary = cur ? `Tracking error, actual relative to desired, ${fmtLength(R)} to the edge: macro ${fmtLength(Math.hypot(...cur.macro))}, micro ${fmtLength(Math.hypot(...cur.micro))}.` : 'Tracking error: waiting for the server.';
  }
}
