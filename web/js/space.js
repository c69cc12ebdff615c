// The 3-D views of spatial robots (hello.robot.dim 3; frames as protocol/README.md, "Robots and
// spatial rooms"): an orthographic projection on a plain 2-D canvas, one camera shared by the
// whole-machine view and the close-up of the platforms (orbit by drag or arrow keys, zoom per
// view by wheel, pinch or +/-, preset top/front/side/iso views). Cables keep one colour each
// (theme.js, cable i takes colour i mod 8: the stage tells the two sets apart, dashed in the
// plots), thicker with tension, haloed when saturated, dashed when asked to push; bodies are
// boxes around their cable points with their frames, the desired pose a dashed ghost.

import { CanvasView } from './canvasview.js';
import { theme, alpha } from './theme.js';
import { quantity } from './format.js';
import { niceBelow } from './draw.js';

const D2R = Math.PI / 180;
const fmtLength = (m) => quantity(m, 'm');
const fmtForce = (n) => quantity(n, 'N');

/** Preset views: yaw (azimuth of the eye about world z from +x) and pitch (elevation), deg. */
export const VIEWS = {
  top: { yaw: -90, pitch: 90 },      // x right, y up, z toward the viewer
  front: { yaw: -90, pitch: 0 },     // from −y: x right, z up
  side: { yaw: 0, pitch: 0 },        // from +x: y right, z up
  iso: { yaw: -60, pitch: 28 },
};

const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const scale = (a, k) => [a[0] * k, a[1] * k, a[2] * k];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];

/** v rotated by the unit quaternion q = [w, x, y, z] (body → world); q is normalised first. */
export function quatRotate(q, v) {
  const n = Math.hypot(q[0], q[1], q[2], q[3]) || 1;
  const w = q[0] / n, u = [q[1] / n, q[2] / n, q[3] / n];
  const t = scale(cross(u, v), 2);
  return add(add(v, scale(t, w)), cross(u, t));
}

/** True when the room speaks the robot file's forms (a spatial room: no `params`; its hello's
 *  scenario, gains of 6 a body, get_scenario's spatial scenario): the protocol of the room, not a
 *  choice of model. Which views and header warnings show is the robot's data alone (main.js:
 *  hello.robot.dim, its bodies and cables), and every frame is read in its generic form (bodies.js). */
export function isSpatial(hello) {
  return !!(hello && hello.robot && (hello.robot.dim === 3 || !hello.params));
}

const xyz = (v) => [v[0], v[1], v.length > 2 ? v[2] : 0];   // a dim-2 robot's points lie in z = 0

/**
 * The cables of a robot for people: name (the attached body's initial and its number there:
 * L1..L8 on the LCM, C1..C8 on the CPM; bodies of one initial: M1.. on macro, m1.. on micro, as
 * the paper's A and a; else the body's name), stage (index of the attached body), colour index
 * and the larger tension limit (N).
 */
export function spatialCables(robot) {
  const bodies = (robot && robot.bodies) || [];
  const count = bodies.map(() => 0);
  const names = bodies.map((b) => (b.name || '?')[0].toUpperCase());
  const seen = new Set();
  const tags = names.map((n) => { const t = seen.has(n) ? n.toLowerCase() : n; seen.add(t); return t; });
  const tag = new Set(tags).size === tags.length ? tags : bodies.map((b) => b.name);
  return ((robot && robot.cables) || []).map((c, i) => {
    const stage = Math.max(0, bodies.findIndex((b) => b.name === c.body));
    count[stage]++;
    const lim = Array.isArray(c.tension_limits) ? Math.max(Math.abs(c.tension_limits[0]), Math.abs(c.tension_limits[1])) : 0;
    // the robot file's name (the server fills in the same default for a cable without one)
    return { name: c.name || `${tag[stage] || 'c'}${count[stage]}`, stage, color: i % 8, tmax: lim > 0 ? lim : 1 };
  });
}

/** Half extents (m, body frame) of the box drawn for each body: around its cable points. */
export function bodyBoxes(robot) {
  const bodies = (robot && robot.bodies) || [];
  return bodies.map((b) => {
    const h = [0, 0, 0];
    for (const c of robot.cables || []) {
      const pts = [];
      if (c.body === b.name && Array.isArray(c.point)) pts.push(c.point);
      if (c.anchor === b.name && Array.isArray(c.anchor_point)) pts.push(c.anchor_point);
      for (const p of pts) for (let k = 0; k < 3; k++) h[k] = Math.max(h[k], Math.abs(p[k] || 0));
    }
    const m = Math.max(...h);
    return m > 0 ? h.map((v) => Math.max(v, 0.12 * m)) : [1, 1, 1];
  });
}

/** The camera: eye direction e (toward the viewer), screen right r and up u, world frame. */
export class Camera {
  constructor() {
    this.yaw = VIEWS.iso.yaw;
    this.pitch = VIEWS.iso.pitch;
    this.view = 'iso';
    this.version = 0;
    this.listeners = [];
  }
  basis() {
    const y = this.yaw * D2R, p = this.pitch * D2R;
    const cy = Math.cos(y), sy = Math.sin(y), cp = Math.cos(p), sp = Math.sin(p);
    return { e: [cp * cy, cp * sy, sp], r: [-sy, cy, 0], u: [-sp * cy, -sp * sy, cp] };
  }
  set(yaw, pitch, view = null) {
    this.yaw = ((yaw + 180) % 360 + 360) % 360 - 180;
    this.pitch = Math.max(-90, Math.min(90, pitch));
    this.view = view;
    this.version++;
    for (const fn of this.listeners) fn(this);
  }
  setView(name) { const v = VIEWS[name]; if (v) this.set(v.yaw, v.pitch, name); }
  orbit(dyaw, dpitch) { this.set(this.yaw + dyaw, this.pitch + dpitch); }
}

/** The machine at one state: bodies (pose, desired pose, box) and cables (A, B in world; for a
 * catenary cable its curve, 17 world points from A to B, and whether it is slack). */
export function spatialGeometry(hello, st) {
  const robot = hello.robot;
  const boxes = bodyBoxes(robot);
  const bodies = robot.bodies.map((b, j) => {
    const f = st && st.bodies && st.bodies[j];
    const p = f && Array.isArray(f.p) ? f.p : xyz(b.position);
    const q = f && Array.isArray(f.q) ? f.q : b.orientation || [1, 0, 0, 0];
    return { name: b.name, p, q, pd: f && f.p_des, qd: f && f.q_des, half: boxes[j], err_mm: f && f.err_mm, rot_err_deg: f && f.rot_err_deg };
  });
  const at = (name, point) => {
    if (name === 'ground') return xyz(point);
    const b = bodies.find((x) => x.name === name);
    return b ? add(b.p, quatRotate(b.q, xyz(point))) : xyz(point);
  };
  const cab = st && st.cables;
  const curves = {};
  for (const e of (cab && Array.isArray(cab.catenary) ? cab.catenary : [])) curves[e.cable] = e;
  const cables = robot.cables.map((c, i) => ({
    A: cab && cab.A && cab.A[i] ? cab.A[i] : at(c.anchor, c.anchor_point),
    B: cab && cab.B && cab.B[i] ? cab.B[i] : at(c.body, c.point),
    ground: c.anchor === 'ground',
    shape: curves[i] && Array.isArray(curves[i].shape) ? curves[i].shape : null,
    slack: !!(curves[i] && curves[i].slack),
    sag: curves[i] ? curves[i].sag : null,
  }));
  return { bodies, cables };
}

/** The 8 corners of a box of half extents h at pose (p, q), world frame. */
function corners(p, q, h) {
  const out = [];
  for (const sx of [-1, 1]) for (const sy of [-1, 1]) for (const sz of [-1, 1]) out.push(add(p, quatRotate(q, [sx * h[0], sy * h[1], sz * h[2]])));
  return out;
}
// faces as corner indices (index bits: x 4, y 2, z 1), with their outward normals in the body frame
const FACES = [
  [[0, 1, 3, 2], [-1, 0, 0]], [[4, 6, 7, 5], [1, 0, 0]], [[0, 4, 5, 1], [0, -1, 0]],
  [[2, 3, 7, 6], [0, 1, 0]], [[0, 2, 6, 4], [0, 0, -1]], [[1, 5, 7, 3], [0, 0, 1]],
];
const EDGES = [[0, 1], [1, 3], [3, 2], [2, 0], [4, 5], [5, 7], [7, 6], [6, 4], [0, 4], [1, 5], [2, 6], [3, 7]];

export class SpatialView extends CanvasView {
  /** @param mode 'whole' (the machine, ground anchors included) or 'close' (the platforms) */
  constructor(canvas, camera, mode) {
    super(canvas);
    this.camera = camera;
    this.mode = mode;
    this.zoom = 1;          // the person's zoom over the automatic fit
    this.projected = null;  // CSS px of what the last frame drew (tests read it)
    this.bind();
  }

  bind() {
    const cv = this.canvas;
    const ptrs = new Map();
    let pinch = null;
    cv.addEventListener('pointerdown', (e) => {
      try { cv.setPointerCapture(e.pointerId); } catch { /* a pointer already gone */ }
      ptrs.set(e.pointerId, [e.clientX, e.clientY]);
      if (ptrs.size === 2) { const [a, b] = [...ptrs.values()]; pinch = { d: Math.hypot(a[0] - b[0], a[1] - b[1]), zoom: this.zoom }; }
    });
    cv.addEventListener('pointermove', (e) => {
      const last = ptrs.get(e.pointerId);
      if (!last) return;
      const now = [e.clientX, e.clientY];
      ptrs.set(e.pointerId, now);
      if (ptrs.size === 1) this.camera.orbit(-(now[0] - last[0]) * 0.4, (now[1] - last[1]) * 0.4);
      else if (ptrs.size === 2 && pinch && pinch.d > 0) {
        const [a, b] = [...ptrs.values()];
        this.setZoom(pinch.zoom * Math.hypot(a[0] - b[0], a[1] - b[1]) / pinch.d);
      }
    });
    const up = (e) => { ptrs.delete(e.pointerId); if (ptrs.size < 2) pinch = null; };
    cv.addEventListener('pointerup', up);
    cv.addEventListener('pointercancel', up);
    cv.addEventListener('wheel', (e) => { e.preventDefault(); this.setZoom(this.zoom * Math.exp(-e.deltaY * 0.0015)); }, { passive: false });
    cv.addEventListener('dblclick', () => this.setZoom(1));
    cv.addEventListener('keydown', (e) => {
      const k = e.key;
      if (k === 'ArrowLeft') this.camera.orbit(-5, 0);
      else if (k === 'ArrowRight') this.camera.orbit(5, 0);
      else if (k === 'ArrowUp') this.camera.orbit(0, 5);
      else if (k === 'ArrowDown') this.camera.orbit(0, -5);
      else if (k === '+' || k === '=') this.setZoom(this.zoom * 1.25);
      else if (k === '-' || k === '_') this.setZoom(this.zoom / 1.25);
      else if (k === '0') this.setZoom(1);
      else return;
      e.preventDefault();
      e.stopPropagation();
    });
  }

  setZoom(z) { this.zoom = Math.max(0.2, Math.min(z, this.mode === 'whole' ? 2000 : 200)); }

  /** World → [x, y] CSS px and depth (m toward the viewer) for the current frame. */
  proj(P) {
    const d = sub(P, this.center);
    return [this.w / 2 + dot(d, this.basis.r) * this.s, this.h / 2 - dot(d, this.basis.u) * this.s, dot(d, this.basis.e)];
  }

  /** The sphere the automatic fit keeps in view: everything, or the platforms. */
  fit(geo) {
    const pts = [];
    for (const b of geo.bodies) pts.push(...corners(b.p, b.q, b.half));
    if (this.mode === 'whole') for (const c of geo.cables) pts.push(c.A, c.B, ...(c.shape || []));
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (const p of pts) for (let k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], p[k]); hi[k] = Math.max(hi[k], p[k]); }
    const center = scale(add(lo, hi), 0.5);
    const radius = Math.max(1e-3, 0.5 * Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]));
    return { center, radius: this.mode === 'close' ? radius * 1.15 : radius };
  }

  draw(hello, st) {
    const c = this.begin();
    if (!c || !hello || !hello.robot) return;
    const C = theme.colors;
    const geo = spatialGeometry(hello, st);
    const info = spatialCables(hello.robot);
    this.basis = this.camera.basis();
    const { center, radius } = this.fit(geo);
    this.center = center;
    this.s = ((Math.min(this.w, this.h) / 2 - 14) / radius) * this.zoom;
    const out = { anchors: [], A: [], B: [], bodies: [], cableColors: [], curves: [], slack: [], center: this.proj(center), camera: this.camera.version };
    this.ground(geo, C);
    // cables back to front
    const order = geo.cables.map((cb, i) => i).sort((i, j) => this.proj(mid(geo.cables[i]))[2] - this.proj(mid(geo.cables[j]))[2]);
    const cab = st && st.cables;
    for (const i of order) {
      const cb = geo.cables[i];
      const A = this.proj(cb.A), B = this.proj(cb.B);
      const curve = cb.shape ? cb.shape.map((q) => this.proj(q)) : null;
      out.cableColors[i] = this.cable(A, B, cab, i, info[i], curve, cb.slack);
      out.A[i] = A; out.B[i] = B;
      if (curve) out.curves[i] = curve;
      if (cb.slack) out.slack.push(i);
      if (cb.ground) { this.dot(A, 3.5, theme.cables[info[i].color]); out.anchors.push(A); }
    }
    // bodies: ghost of the desired pose, then the box, its frame and its name
    geo.bodies.forEach((b, j) => {
      if (b.pd && b.qd) this.wire(corners(b.pd, b.qd, b.half), alpha(C.desired, 0.6), [4, 4]);
      const col = j === 0 ? C.macro : C.micro;
      this.solid(corners(b.p, b.q, b.half), b.q, col);
      this.frame(b, col);
      const P = this.proj(b.p);
      out.bodies.push({ name: b.name, p: P, axes: this.axesOf(b) });
      this.avoid(P[0], P[1], 8);
    });
    if (this.mode === 'whole') {
      // where the close-up looks (the platforms are a few pixels here)
      const P = this.proj(geo.bodies[0].p);
      const half = Math.max(14, 20 * this.s);
      c.strokeStyle = alpha(C.micro, 0.7); c.lineWidth = 1; c.setLineDash([3, 3]);
      c.strokeRect(P[0] - half, P[1] - half, 2 * half, 2 * half);
      c.setLineDash([]);
    }
    geo.bodies.forEach((b, j) => {
      const P = this.proj(b.p);
      this.label(b.name, P[0], P[1], { color: j === 0 ? C.macro : C.micro, bold: true, offsets: [[14, -14], [14, 22], [-14, -14], [-14, 22]] });
    });
    this.forces(hello, st, geo, C);
    this.labels3d(geo, info, out, C);
    this.gizmo(C);
    this.note(`${this.mode === 'whole' ? 'whole machine' : 'platforms'} · view ${fmtLength(2 * radius / this.zoom)} across`, 10, 16, { color: C.muted });
    this.note(`${this.camera.view || 'orbit'} · yaw ${this.camera.yaw.toFixed(0)}°, elevation ${this.camera.pitch.toFixed(0)}°`, 10, 30, { color: C.muted, size: 10 });
    if (this.mode === 'close') this.note('- - desired pose', 10, 44, { color: C.desired, size: 10 });
    const bar = niceBelow((this.w * 0.28) / this.s);
    this.scaleBar(bar, fmtLength(bar));
    if (!st) this.label('waiting for the server…', this.w / 2, this.h / 2 + 40, { color: C.muted, offsets: [[0, 0, 'center']] });
    this.projected = out;
    this.summary = this.describe(geo, info, st);
  }

  ground(geo, C) {
    const c = this.ctx;
    const anchors = geo.cables.filter((cb) => cb.ground).map((cb) => cb.A);
    const R = anchors.reduce((m, a) => Math.max(m, Math.hypot(a[0], a[1])), 0);
    if (!(R > 0)) return;
    c.strokeStyle = C.grid; c.lineWidth = 1;
    for (const k of [1 / 3, 2 / 3, 1]) {
      c.beginPath();
      for (let a = 0; a <= 72; a++) {
        const P = this.proj([R * k * Math.cos(a * 5 * D2R), R * k * Math.sin(a * 5 * D2R), 0]);
        if (a) c.lineTo(P[0], P[1]); else c.moveTo(P[0], P[1]);
      }
      if (k === 1) { c.strokeStyle = C.base; c.setLineDash([6, 5]); }
      c.stroke();
      c.setLineDash([]);
    }
    this.line(this.proj([-R, 0, 0]), this.proj([R, 0, 0]), C.grid, 1);
    this.line(this.proj([0, -R, 0]), this.proj([0, R, 0]), C.grid, 1);
  }

  /** Cable i between screen points A and B (along its curve, screen points, for a catenary; a slack
   * one dotted, haloed and labelled); returns the colour it was drawn in. */
  cable(A, B, cab, i, info, curve, slack) {
    const T = cab && cab.tension ? cab.tension[i] : NaN;
    const r = Math.abs(T) / info.tmax;
    const sat = !!(cab && cab.saturated && cab.saturated[i]);
    const push = !!(cab && cab.push && cab.push[i]);
    const width = 2 * (0.8 + 2.2 * Math.min(1, Number.isFinite(r) ? r : 0));
    const color = theme.cables[info.color];
    if (curve) {
      const c = this.ctx;
      const path = () => { c.beginPath(); curve.forEach((P, k) => (k ? c.lineTo(P[0], P[1]) : c.moveTo(P[0], P[1]))); };
      if (sat || slack) {
        path();
        c.strokeStyle = alpha(theme.colors.saturated, 0.35);
        c.lineWidth = width + 6; c.setLineDash([]); c.stroke();
      }
      path();
      c.strokeStyle = color; c.lineWidth = width; c.setLineDash(slack ? [2, 4] : push ? [7, 5] : []);
      c.stroke();
      c.setLineDash([]);
      if (slack) {
        const M = curve[curve.length >> 1];
        this.label('slack', M[0], M[1], { color: theme.colors.saturated, bold: true, size: 10, offsets: [[6, -6], [-6, -6], [6, 14], [-6, 14]] });
      }
      return color;
    }
    if (sat) this.line(A, B, alpha(theme.colors.saturated, 0.35), width + 6);
    this.line(A, B, color, width, push ? [7, 5] : null);
    return color;
  }

  solid(pts, q, col) {
    const P = pts.map((p) => this.proj(p));
    const e = this.basis.e;
    for (const [idx, n] of FACES) {
      if (dot(quatRotate(q, n), e) <= 1e-9) continue;   // facing away
      this.poly(idx.map((k) => P[k]), { fill: alpha(col, 0.28), stroke: col, width: 1.5 });
    }
  }

  wire(pts, color, dash) {
    const P = pts.map((p) => this.proj(p));
    for (const [a, b] of EDGES) this.line(P[a], P[b], color, 1, dash);
  }

  axesOf(b) {
    const L = 0.9 * Math.max(...b.half);
    return [[1, 0, 0], [0, 1, 0], [0, 0, 1]].map((v) => this.proj(add(b.p, quatRotate(b.q, scale(v, L)))));
  }

  /** A body's frame: x, y, z from its CoM (x solid, y dashed, z dotted), labelled. */
  frame(b, col) {
    const P = this.proj(b.p);
    const ax = this.axesOf(b);
    const dashes = [null, [5, 3], [1, 3]];
    ax.forEach((Q, k) => {
      this.line(P, Q, theme.colors.text, 1.5, dashes[k]);
      if (Math.hypot(Q[0] - P[0], Q[1] - P[1]) > 10) this.label('xyz'[k], Q[0], Q[1], { color: theme.colors.text, size: 10, offsets: [[4, -3], [-4, -3], [4, 10], [-4, 10]] });
    });
    this.dot(P, 2.5, col);
  }

  /** The disturbance force on each body (F_ext's force part), as an arrow in the view. */
  forces(hello, st, geo, C) {
    const F = st && st.disturbance && st.disturbance.F_ext;
    if (!Array.isArray(F)) return;
    geo.bodies.forEach((b, j) => {
      const f = F[j];
      if (!f) return;
      const mag = Math.hypot(f[0], f[1], f[2]);
      if (!(mag > 0)) return;
      const P = this.proj(b.p), Q = this.proj(add(b.p, scale(f, 1 / mag)));
      const d = [Q[0] - P[0], -(Q[1] - P[1])];
      if (Math.hypot(d[0], d[1]) < 1e-9 * this.s) return;   // along the line of sight
      this.arrow(P, d, j === 0 ? C.arrowMacro : C.arrowMicro, `F ${fmtForce(mag)}`, 40);
    });
  }

  labels3d(geo, info, out, C) {
    // whole view: the tethers' names at their ground winches; close-up: at the attachments
    geo.cables.forEach((cb, i) => {
      const at = this.mode === 'whole' ? (cb.ground ? out.A[i] : null) : (cb.ground ? null : out.B[i]);
      if (!at || at[0] < 0 || at[1] < 0 || at[0] > this.w || at[1] > this.h) return;
      this.label(info[i].name, at[0], at[1], { color: theme.cables[info[i].color], bold: true, size: 10 });
    });
  }

  /** The world axes in the bottom-right corner (z toward the viewer shows as a dot). */
  gizmo(C) {
    const o = [this.w - 34, this.h - 34];
    const { r, u } = this.basis;
    [[1, 0, 0], [0, 1, 0], [0, 0, 1]].forEach((v, k) => {
      const d = [dot(v, r) * 22, -dot(v, u) * 22];
      this.line(o, [o[0] + d[0], o[1] + d[1]], C.muted, 1.5);
      const q = [o[0] + d[0] * 1.25, o[1] + d[1] * 1.25 + 4];
      this.ctx.font = '10px system-ui, sans-serif';
      this.ctx.fillStyle = C.muted; this.ctx.textAlign = 'center';
      this.ctx.fillText(Math.hypot(d[0], d[1]) < 3 ? `${'XYZ'[k]}⊙` : 'XYZ'[k], q[0], q[1]);
    });
  }

  describe(geo, info, st) {
    if (!st) return `3-D view (${this.mode === 'whole' ? 'whole machine' : 'platforms'}): waiting for the server.`;
    const bodies = geo.bodies.map((b) => `${b.name} at (${b.p.map((v) => fmtLength(v)).join(', ')})${typeof b.err_mm === 'number' ? `, error ${fmtLength(b.err_mm / 1000)}` : ''}`).join('; ');
    const T = st.cables && st.cables.tension;
    const ten = T ? info.map((c, i) => `${c.name} ${fmtForce(T[i])}`).join(', ') : '';
    const sag = geo.cables.map((cb, i) => (cb.shape ? `${info[i].name} ${fmtLength(cb.sag)}${cb.slack ? ' (slack)' : ''}` : null)).filter((x) => x);
    return `3-D view (${this.mode === 'whole' ? 'whole machine' : 'platforms'}, ${this.camera.view || 'orbit'}): ${bodies}. Tensions ${ten}.${sag.length ? ` Sag ${sag.join(', ')}.` : ''}`;
  }
}

function mid(cb) { return scale(add(cb.A, cb.B), 0.5); }
