// The 2-D views of any dim-2 robot (hello.robot.dim 2), drawn from the robot's bodies and cables
// and the generic frame (bodies.js): the overview (the ground winches' circle, the cables from the
// ground) and the close-up of the bodies (their cables between bodies). A body is the outline of
// its cable points, its desired pose a dashed ghost; cables run between their world end points in
// their own colour (theme.js, cable i takes colour i mod 8, as in the tension plot), thicker with
// tension, haloed when saturated and dashed when asked to push. x and y keep one scale, with a
// scale bar. `projected` holds what the last frame drew, in CSS px (tests read it).

import { CanvasView } from './canvasview.js';
import { theme, alpha } from './theme.js';
import { spatialCables, spatialGeometry, quatRotate } from './space.js';
import { genericFrame, yawOf } from './bodies.js';
import { niceBelow, fmtLength, fmtForce } from './draw.js';

/** Points sorted by angle around their centroid (a convex outline). */
function outline(pts) {
  const cx = pts.reduce((s, q) => s + q[0], 0) / pts.length;
  const cy = pts.reduce((s, q) => s + q[1], 0) / pts.length;
  return pts.slice().sort((u, v) => Math.atan2(u[1] - cy, u[0] - cx) - Math.atan2(v[1] - cy, v[0] - cx));
}

/** Each body's cable points in its own frame (where its cables attach and its winches sit). */
function bodyPoints(robot) {
  return robot.bodies.map((b) => {
    const pts = [];
    for (const c of robot.cables) {
      if (c.body === b.name && Array.isArray(c.point)) pts.push([c.point[0], c.point[1], 0]);
      if (c.anchor === b.name && Array.isArray(c.anchor_point)) pts.push([c.anchor_point[0], c.anchor_point[1], 0]);
    }
    return pts.length >= 3 ? pts : [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]];
  });
}

/** The robot at one state, in the plane (m): bodies (centre, angle, outline, desired outline,
 *  force), cables (A, B, from the ground?, attached body and anchor body index). */
export function planeGeometry(hello, st) {
  const robot = hello.robot;
  const g = genericFrame(hello, st);
  const geo = spatialGeometry(hello, g);
  const pts = bodyPoints(robot);
  const F = g && g.disturbance && g.disturbance.F_ext;
  const bodies = geo.bodies.map((b, j) => {
    const place = (p, q) => outline(pts[j].map((r) => { const w = quatRotate(q, r); return [p[0] + w[0], p[1] + w[1]]; }));
    return {
      name: b.name, c: [b.p[0], b.p[1]], angle: yawOf(b.q), shape: place(b.p, b.q),
      ghost: b.pd && b.qd ? place(b.pd, b.qd) : null, cd: b.pd ? [b.pd[0], b.pd[1]] : null,
      radius: Math.max(...pts[j].map((r) => Math.hypot(r[0], r[1]))),
      F: Array.isArray(F) && Array.isArray(F[j]) ? [F[j][0], F[j][1]] : [0, 0],
    };
  });
  const index = (name) => robot.bodies.findIndex((b) => b.name === name);
  const cables = geo.cables.map((c, i) => ({
    A: [c.A[0], c.A[1]], B: [c.B[0], c.B[1]], ground: c.ground,
    body: index(robot.cables[i].body), anchor: c.ground ? -1 : index(robot.cables[i].anchor),
  }));
  return { bodies, cables, frame: g };
}

function arrowLen(F, ref) {
  const mag = Math.hypot(F[0], F[1]);
  return 14 + 46 * Math.sqrt(Math.min(2, mag / ref));
}

/** The paper's names of the disturbance on stage 0 and 1 (F_D, F_d); further bodies by name. */
const forceName = (j, name) => (j === 0 ? 'F_D' : j === 1 ? 'F_d' : `F ${name}`);
const bodyColor = (j) => (j === 0 ? theme.colors.macro : theme.colors.micro);

class PlaneView extends CanvasView {
  /** Cable i from p to q: its colour, width by tension; saturation / push marked at `markAt`. */
  cable(p, q, cab, i, info, baseWidth, markAt) {
    const T = cab && cab.tension ? cab.tension[i] : NaN;
    const r = Math.abs(T) / info.tmax;
    const sat = !!(cab && cab.saturated && cab.saturated[i]);
    const push = !!(cab && cab.push && cab.push[i]);
    const width = baseWidth * (0.7 + 2.3 * Math.min(1, Number.isFinite(r) ? r : 0));
    const color = theme.cables[info.color];
    if (sat) this.line(p, q, alpha(theme.colors.saturated, 0.35), width + 6);
    this.line(p, q, color, width, push ? [7, 5] : null);
    if (sat || push) {
      const m = markAt || [(p[0] + q[0]) / 2, (p[1] + q[1]) / 2];
      const c = this.ctx;
      const col = sat ? theme.colors.saturated : theme.colors.push;
      c.lineWidth = 2; c.strokeStyle = col;
      c.beginPath(); c.arc(m[0], m[1], 6, 0, 2 * Math.PI); c.stroke();
      this.marker(m[0], m[1], 7);
      this.label(sat && push ? 'sat+push' : sat ? 'sat' : 'push', m[0], m[1], { color: col, bold: true, offsets: [[9, -4], [9, 12], [-9, -4], [-9, 12]] });
    }
    return color;
  }

  widthKey(info) {
    const lim = [0, 1].map((k) => info.filter((c) => c.stage === k).reduce((m, c) => Math.max(m, c.tmax), 0)).filter((v) => v > 0);
    this.note(`cable width ∝ tension (max ${lim.map(fmtForce).join(' / ')})`, this.w - 10, 16, { color: theme.colors.muted, size: 10, align: 'right' });
  }

  /** Stage j's largest tension limit (the arrows' scale). */
  tmax(info, j) { return info.filter((c) => c.stage === Math.min(j, 1)).reduce((m, c) => Math.max(m, c.tmax), 0) || 1; }

  /** A body's outline (filled), its desired ghost when asked, its centre dot. */
  /* what both views draw from: the canvas, the colours, the bodies' and cables' plane geometry; null
   * before the canvas or the robot is known */
  scene(hello, st) {
    const c = this.begin();
    if (!c || !hello || !hello.robot) return null;
    return { c, C: theme.colors, geo: planeGeometry(hello, st), info: spatialCables(hello.robot) };
  }

  body(b, j, { ghost, fill, width }) {
    const C = theme.colors;
    if (ghost && b.ghost) this.poly(b.ghost.map((q) => this.P(q)), { stroke: alpha(C.desired, 0.55), width: 1, dash: [4, 4] });
    this.poly(b.shape.map((q) => this.P(q)), { fill: alpha(bodyColor(j), fill), stroke: bodyColor(j), width });
  }
}

export class OverviewView extends PlaneView {
  draw(hello, st) {
    const scene = this.scene(hello, st);
    if (!scene) return;
    const { c, C, geo, info } = scene;
    const anchors = geo.cables.filter((cb) => cb.ground).map((cb) => cb.A);
    const R = Math.max(1e-3, ...anchors.map((a) => Math.hypot(a[0], a[1])), ...geo.bodies.map((b) => Math.hypot(b.c[0], b.c[1]) + b.radius));
    const s = (Math.min(this.w, this.h) / 2 - 18) / (R * 1.04);
    this.setFrame(0, 0, s);
    const out = { A: [], B: [], bodies: [], cableColors: [] };
    c.strokeStyle = C.grid; c.lineWidth = 1;
    const ring = niceBelow(R / 3);
    for (let r = ring; r < R * 0.999; r += ring) { c.beginPath(); c.arc(this.X(0), this.Y(0), r * s, 0, 2 * Math.PI); c.stroke(); }
    this.line([this.X(-R), this.Y(0)], [this.X(R), this.Y(0)], C.grid, 1);
    this.line([this.X(0), this.Y(-R)], [this.X(0), this.Y(R)], C.grid, 1);
    c.strokeStyle = C.base; c.lineWidth = 1.5; c.setLineDash([6, 5]);
    c.beginPath(); c.arc(this.X(0), this.Y(0), R * s, 0, 2 * Math.PI); c.stroke(); c.setLineDash([]);
    this.note(`winch circle R = ${fmtLength(R)}`, 10, 16, { color: C.muted });
    this.widthKey(info);
    const cab = geo.frame && geo.frame.cables;
    geo.cables.forEach((cb, i) => {
      const A = this.P(cb.A), B = this.P(cb.B);
      out.A[i] = A; out.B[i] = B;
      if (cb.ground) out.cableColors[i] = this.cable(A, B, cab, i, info[i], 2, A);
    });
    const b0 = geo.bodies[0];
    const Gp = this.P(b0.c);
    const ringR = Math.max(10, b0.radius * s * 1.8);
    this.avoid(Gp[0], Gp[1], ringR + 2);
    // the winches first, so that no cable's name covers another's winch
    geo.cables.forEach((cb, i) => { if (cb.ground) { const P = out.A[i]; this.dot(P, 4, theme.cables[info[i].color]); this.marker(P[0], P[1], 5); } });
    geo.cables.forEach((cb, i) => {
      if (!cb.ground) return;
      const q = cb.A, P = out.A[i];
      const ox = q[0] >= 0 ? -8 : 8, oy = q[1] >= 0 ? 16 : -8;
      this.label(info[i].name, P[0], P[1], { color: theme.cables[info[i].color], bold: true, offsets: [[ox, oy], [ox, -oy + 8], [ox * 2.5, oy]] });
    });
    geo.bodies.forEach((b, j) => { this.body(b, j, { fill: 0.6, width: 1 }); out.bodies.push({ name: b.name, p: this.P(b.c) }); });
    c.strokeStyle = C.macro; c.lineWidth = 1.2;
    c.beginPath(); c.arc(Gp[0], Gp[1], ringR, 0, 2 * Math.PI); c.stroke();
    // where the close-up looks (the bodies are a few pixels here)
    const half = Math.max(1.5 * b0.radius * s, 14);
    c.strokeStyle = alpha(C.micro, 0.7); c.lineWidth = 1; c.setLineDash([3, 3]);
    c.strokeRect(Gp[0] - half, Gp[1] - half, 2 * half, 2 * half);
    c.setLineDash([]);
    if (Math.hypot(b0.F[0], b0.F[1]) > 0) this.arrow(Gp, b0.F, C.arrowMacro, `${forceName(0, b0.name)} ${fmtForce(Math.hypot(b0.F[0], b0.F[1]))}`, arrowLen(b0.F, this.tmax(info, 0)) + 10);
    this.label(`${b0.name} platform`, Gp[0], Gp[1], { color: C.macro, offsets: [[ringR + 6, -ringR], [ringR + 6, ringR + 10], [-ringR - 6, -ringR], [-ringR - 6, ringR + 10]] });
    const bar = niceBelow((this.w * 0.28) / this.s);
    this.scaleBar(bar, fmtLength(bar));
    if (!st) this.label('waiting for the server…', this.w / 2, this.h / 2 + 40, { color: C.muted, offsets: [[0, 0, 'center']] });
    this.projected = out;
    const ground = info.filter((x, i) => geo.cables[i].ground);
    this.summary = st ? `Overview of the winch circle (R ${fmtLength(R)}): ${b0.name} platform at x ${fmtLength(b0.c[0])}, y ${fmtLength(b0.c[1])}; ground cable tensions ${ground.map((x) => `${x.name} ${fmtForce(cab && cab.tension ? cab.tension[info.indexOf(x)] : NaN)}`).join(', ')}.` : 'Overview: waiting for the server.';
  }
}

export class CloseupView extends PlaneView {
  /** Centre on the scenario's trajectory (the motion stays visible); follow body 0 if it leaves.
   *  half: 1.5 body-0 radii, or the trajectory's extent and 1.4 radii. */
  frameFor(hello, geo) {
    const sc = hello && hello.scenario;
    const pts = [];
    for (const w of (sc && Array.isArray(sc.waypoints) ? sc.waypoints : [])) {
      for (const k of ['macro', 'micro']) if (w[k] && Number.isFinite(w[k].x) && Number.isFinite(w[k].y)) pts.push([w[k].x, w[k].y]);
      for (const b of Object.values(w.bodies || {})) if (Array.isArray(b.p)) pts.push(b.p);
    }
    for (const b of Object.values((sc && sc.trajectory && sc.trajectory.bodies) || {})) for (const k of ['from', 'to']) if (Array.isArray(b[k])) pts.push(b[k]);
    const r0 = geo.bodies[0].radius, G = geo.bodies[0].c;
    let cx = G[0], cy = G[1], half = 1.5 * r0;
    if (pts.length) {
      const xs = pts.map((q) => q[0]), ys = pts.map((q) => q[1]);
      const x0 = Math.min(...xs), x1 = Math.max(...xs), y0 = Math.min(...ys), y1 = Math.max(...ys);
      if (x1 - x0 < 20 * r0 && y1 - y0 < 20 * r0) {
        cx = (x0 + x1) / 2; cy = (y0 + y1) / 2;
        half = Math.max(1.5 * r0, Math.max(x1 - x0, y1 - y0) / 2 + 1.4 * r0);
      }
    }
    if (Math.abs(G[0] - cx) > half - r0 || Math.abs(G[1] - cy) > half - r0) { cx = G[0]; cy = G[1]; }
    return { cx, cy, half };
  }

  draw(hello, st) {
    const scene = this.scene(hello, st);
    if (!scene) return;
    const { c, C, geo, info } = scene;
    const { cx, cy, half } = this.frameFor(hello, geo);
    const s = (Math.min(this.w, this.h) / 2) / half;
    this.setFrame(cx, cy, s);
    const out = { A: [], B: [], bodies: [], cableColors: [] };
    c.strokeStyle = C.grid; c.lineWidth = 1;
    const step = niceBelow(half / 3);
    for (let x = Math.ceil((cx - half * 1.5) / step) * step; x <= cx + half * 1.5; x += step) this.line([this.X(x), 0], [this.X(x), this.h], C.grid, 1);
    for (let y = Math.ceil((cy - half * 1.5) / step) * step; y <= cy + half * 1.5; y += step) this.line([0, this.Y(y)], [this.w, this.Y(y)], C.grid, 1);
    this.note(`view ${fmtLength(2 * half)} wide`, 10, 16, { color: C.muted });
    this.note('- - desired', 10, 30, { color: C.desired });
    this.widthKey(info);
    const cab = geo.frame && geo.frame.cables;
    const G = this.P(geo.bodies[0].c);
    this.avoid(G[0], G[1], (geo.bodies[1] || geo.bodies[0]).radius * s * 1.5);
    // toward the ground winch from the attachment, a fraction of the view (its marks and names)
    const along = (cb, k) => {
      const d = [cb.A[0] - cb.B[0], cb.A[1] - cb.B[1]], L = Math.hypot(d[0], d[1]) || 1;
      return this.P([cb.B[0] + d[0] / L * half * k, cb.B[1] + d[1] / L * half * k]);
    };
    geo.cables.forEach((cb, i) => {
      out.A[i] = this.P(cb.A); out.B[i] = this.P(cb.B);
      if (cb.ground) out.cableColors[i] = this.cable(out.A[i], out.B[i], cab, i, info[i], 2.5, along(cb, 0.3));
    });
    // each body, then the cables it carries the winches of (drawn over it)
    geo.bodies.forEach((b, j) => {
      this.body(b, j, { ghost: true, fill: j === 0 ? 0.16 : 0.35, width: 2 });
      geo.cables.forEach((cb, i) => {
        if (cb.anchor !== j) return;
        const q = [cb.A[0] + 0.4 * (cb.B[0] - cb.A[0]), cb.A[1] + 0.4 * (cb.B[1] - cb.A[1])];
        out.cableColors[i] = this.cable(out.A[i], out.B[i], cab, i, info[i], 1.6, this.P(q));
      });
      geo.cables.forEach((cb, i) => { if (cb.anchor === j) { const P = out.A[i]; this.dot(P, 3.5, theme.cables[info[i].color]); this.marker(P[0], P[1], 4.5); } });
    });
    geo.bodies.forEach((b, j) => { const P = this.P(b.c); this.dot(P, 2.5, bodyColor(j)); out.bodies.push({ name: b.name, p: P }); });
    geo.bodies.forEach((b, j) => {
      if (!(Math.hypot(b.F[0], b.F[1]) > 0)) return;
      this.arrow(this.P(b.c), b.F, j === 0 ? C.arrowMacro : C.arrowMicro, `${forceName(j, b.name)} ${fmtForce(Math.hypot(b.F[0], b.F[1]))}`, arrowLen(b.F, this.tmax(info, j)) + (j === 0 ? 40 : 0));
    });
    // cable names: at a body's winch outward from that body's centre, a ground cable's along it
    geo.cables.forEach((cb, i) => {
      const col = theme.cables[info[i].color];
      if (cb.ground) {
        const lab = along(cb, 0.55);
        this.label(info[i].name, lab[0], lab[1], { color: col, bold: true, offsets: [[6, -4], [-6, -4], [6, 14], [-6, 14]] });
        return;
      }
      const o = geo.bodies[cb.anchor].c, P = out.A[i], d = [cb.A[0] - o[0], cb.A[1] - o[1]], L = Math.hypot(d[0], d[1]) || 1;
      const ux = d[0] / L, uy = -d[1] / L;
      this.label(info[i].name, P[0], P[1], { color: col, bold: true, offsets: [[ux * 14, uy * 14 + 4, 'center'], [ux * 26, uy * 26 + 4, 'center'], [ux * 14 + 14, uy * 14 + 4, 'center'], [ux * 14 - 14, uy * 14 + 4, 'center']] });
    });
    const bar = niceBelow((this.w * 0.28) / this.s);
    this.scaleBar(bar, fmtLength(bar));
    this.projected = out;
    const b1 = geo.bodies[1] || geo.bodies[0];
    const inner = info.filter((x, i) => !geo.cables[i].ground);
    this.summary = st ? `Close-up of the ${geo.bodies[0].name} platform, ${fmtLength(2 * half)} wide: ${b1.name} platform at x ${fmtLength(b1.c[0])}, y ${fmtLength(b1.c[1])}; tensions of the cables between bodies ${inner.map((x) => `${x.name} ${fmtForce(cab && cab.tension ? cab.tension[info.indexOf(x)] : NaN)}`).join(', ')}.` : 'Close-up: waiting for the server.';
  }
}
