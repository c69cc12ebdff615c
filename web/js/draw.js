// The three canvas views: overview (base circle, macro cables), close-up of the macro platform
// (micro cables, micro platform) and the magnified tracking error (mm). Every view keeps x and
// y at the same scale and carries a scale bar. HiDPI: the backing store follows
// devicePixelRatio and the element size (ResizeObserver).

const TABLE1 = {
  R_A: 900, R_B: 10, R_a: 10, R_b: 2,
  theta_A_deg: [-135, -45, 45, 135], theta_B_deg: [-45, -135, 135, 45],
  theta_a_deg: [-45, 45, 135, -135], theta_b_deg: [45, -45, -135, 135],
  tau_A_max: 5000, tau_a_max: 50,
};

export const COLORS = {
  bg: '#0b0f15',
  grid: '#1b2430',
  gridText: '#6e7a8a',
  text: '#c9d1d9',
  muted: '#8b96a5',
  macro: '#58a6ff',
  micro: '#ffa657',
  desired: '#e6edf3',
  base: '#3d4856',
  saturated: '#ff3b30',
  push: '#e040fb',
  arrowMacro: '#7ee787',
  arrowMicro: '#f2cc60',
};

const D2R = Math.PI / 180;

// Tension colour: dark blue (slack) → cyan → green → yellow → red (at the actuator limit).
const STOPS = [
  [0.0, [40, 70, 160]], [0.25, [30, 160, 220]], [0.5, [70, 200, 110]],
  [0.75, [240, 210, 60]], [1.0, [240, 70, 50]],
];
export function tensionColor(r) {
  const x = Math.max(0, Math.min(1, Number.isFinite(r) ? r : 0));
  for (let i = 1; i < STOPS.length; i++) {
    if (x <= STOPS[i][0]) {
      const [x0, c0] = STOPS[i - 1], [x1, c1] = STOPS[i];
      const u = (x - x0) / (x1 - x0);
      const c = c0.map((v, k) => Math.round(v + u * (c1[k] - v)));
      return `rgb(${c[0]},${c[1]},${c[2]})`;
    }
  }
  return 'rgb(240,70,50)';
}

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

export function fmtLength(m) {
  const a = Math.abs(m);
  if (a >= 1000) return `${+(m / 1000).toPrecision(3)} km`;
  if (a >= 1) return `${+m.toPrecision(3)} m`;
  if (a >= 1e-3) return `${+(m * 1e3).toPrecision(3)} mm`;
  return `${+(m * 1e6).toPrecision(3)} µm`;
}
export function fmtForce(n) {
  const a = Math.abs(n);
  if (a >= 1000) return `${+(n / 1000).toPrecision(3)} kN`;
  return `${+n.toPrecision(3)} N`;
}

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
  const out = { p, A, B, a, b, G: [G.x, G.y], g: [g.x, g.y] };
  if (st && st.desired && st.desired.macro) {
    const d = st.desired.macro, dm = st.desired.micro || { x: d.x, y: d.y, psi_deg: d.phi_deg };
    out.Bd = place(ring(p.R_B, p.theta_B_deg), d.x, d.y, d.phi_deg || 0);
    out.bd = place(ring(p.R_b, p.theta_b_deg), dm.x, dm.y, dm.psi_deg || 0);
    out.Gd = [d.x, d.y];
    out.gd = [dm.x, dm.y];
  }
  return out;
}

/** Points sorted by angle around their centroid (a convex outline). */
function outline(pts) {
  const cx = pts.reduce((s, q) => s + q[0], 0) / pts.length;
  const cy = pts.reduce((s, q) => s + q[1], 0) / pts.length;
  return pts.slice().sort((u, v) => Math.atan2(u[1] - cy, u[0] - cx) - Math.atan2(v[1] - cy, v[0] - cx));
}

class CanvasView {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.w = 0; this.h = 0; this.dpr = 0;
    this.ro = new ResizeObserver(() => this.resize());
    this.ro.observe(canvas);
    this.resize();
  }
  resize() {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, this.canvas.clientWidth), h = Math.max(1, this.canvas.clientHeight);
    const bw = Math.round(w * dpr), bh = Math.round(h * dpr);
    if (this.canvas.width !== bw || this.canvas.height !== bh) { this.canvas.width = bw; this.canvas.height = bh; }
    this.w = w; this.h = h; this.dpr = dpr;
  }
  begin() {
    if ((window.devicePixelRatio || 1) !== this.dpr) this.resize();
    const c = this.ctx;
    c.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    c.fillStyle = COLORS.bg;
    c.fillRect(0, 0, this.w, this.h);
    c.lineCap = 'round';
    c.lineJoin = 'round';
    return c;
  }
  // world (m or mm) → CSS px, y up
  setFrame(cx, cy, scale) { this.cx = cx; this.cy = cy; this.s = scale; }
  X(x) { return this.w / 2 + (x - this.cx) * this.s; }
  Y(y) { return this.h / 2 - (y - this.cy) * this.s; }
  P(q) { return [this.X(q[0]), this.Y(q[1])]; }

  text(str, x, y, { color = COLORS.text, align = 'left', base = 'alphabetic', font = '12px system-ui, sans-serif' } = {}) {
    const c = this.ctx;
    c.font = font; c.fillStyle = color; c.textAlign = align; c.textBaseline = base;
    c.fillText(str, x, y);
  }

  scaleBar(lengthWorld, label) {
    const c = this.ctx;
    const px = lengthWorld * this.s;
    const x0 = 12, y0 = this.h - 14;
    c.strokeStyle = COLORS.text; c.lineWidth = 2;
    c.beginPath();
    c.moveTo(x0, y0 - 5); c.lineTo(x0, y0); c.lineTo(x0 + px, y0); c.lineTo(x0 + px, y0 - 5);
    c.stroke();
    this.text(label, x0 + px / 2, y0 - 7, { align: 'center', font: '11px system-ui, sans-serif' });
  }

  /** A bar of about a quarter of the view width with a round length. */
  autoScaleBar(unitToMetres, fmt) {
    const len = niceBelow((this.w * 0.28) / this.s);
    this.scaleBar(len, fmt(len * unitToMetres));
  }

  line(p, q, color, width, dash) {
    const c = this.ctx;
    c.strokeStyle = color; c.lineWidth = width;
    c.setLineDash(dash || []);
    c.beginPath(); c.moveTo(p[0], p[1]); c.lineTo(q[0], q[1]); c.stroke();
    c.setLineDash([]);
  }

  poly(pts, { fill, stroke, width = 1, dash } = {}) {
    const c = this.ctx;
    c.beginPath();
    pts.forEach((q, i) => (i ? c.lineTo(q[0], q[1]) : c.moveTo(q[0], q[1])));
    c.closePath();
    if (fill) { c.fillStyle = fill; c.fill(); }
    if (stroke) { c.strokeStyle = stroke; c.lineWidth = width; c.setLineDash(dash || []); c.stroke(); c.setLineDash([]); }
  }

  dot(q, r, color) {
    const c = this.ctx;
    c.fillStyle = color; c.beginPath(); c.arc(q[0], q[1], r, 0, 2 * Math.PI); c.fill();
  }

  arrow(from, F, color, label, lenPx) {
    const mag = Math.hypot(F[0], F[1]);
    if (!(mag > 0)) return;
    const ux = F[0] / mag, uy = -F[1] / mag;   // screen y is down
    const to = [from[0] + ux * lenPx, from[1] + uy * lenPx];
    const c = this.ctx;
    c.strokeStyle = color; c.fillStyle = color; c.lineWidth = 2.5;
    c.beginPath(); c.moveTo(from[0], from[1]); c.lineTo(to[0] - ux * 6, to[1] - uy * 6); c.stroke();
    const h = 10, wv = 5;
    c.beginPath();
    c.moveTo(to[0], to[1]);
    c.lineTo(to[0] - ux * h - uy * wv, to[1] - uy * h + ux * wv);
    c.lineTo(to[0] - ux * h + uy * wv, to[1] - uy * h - ux * wv);
    c.closePath(); c.fill();
    if (label) {
      const font = 'bold 11px system-ui, sans-serif';
      c.font = font;
      const w = c.measureText(label).width;
      let x = ux < -0.3 ? to[0] + ux * 6 - w : to[0] + ux * 6;
      x = Math.max(4, Math.min(this.w - 4 - w, x));   // keep it inside the view
      const y = Math.max(12, Math.min(this.h - 4, to[1] + uy * 6 + 4));
      this.text(label, x, y, { color, align: 'left', font });
    }
  }

  /** A cable coloured and thickened by tension; saturation / push marked at `markAt`. */
  cable(p, q, cab, i, tmax, baseWidth, markAt) {
    const T = cab && cab.tension ? cab.tension[i] : NaN;
    const r = Math.abs(T) / tmax;
    const sat = !!(cab && cab.saturated && cab.saturated[i]);
    const push = !!(cab && cab.push && cab.push[i]);
    const width = baseWidth * (0.6 + 2.4 * Math.min(1, Number.isFinite(r) ? r : 0));
    if (sat) this.line(p, q, 'rgba(255,59,48,0.35)', width + 5);
    this.line(p, q, Number.isFinite(T) ? tensionColor(r) : COLORS.base, width, push ? [6, 4] : null);
    if (push) this.line(p, q, COLORS.push, 1.2, [2, 8]);
    if (sat || push) {
      const m = markAt || [(p[0] + q[0]) / 2, (p[1] + q[1]) / 2];
      const c = this.ctx;
      c.lineWidth = 2;
      c.strokeStyle = sat ? COLORS.saturated : COLORS.push;
      c.beginPath(); c.arc(m[0], m[1], 6, 0, 2 * Math.PI); c.stroke();
      this.text(sat && push ? 'sat+push' : sat ? 'sat' : 'push', m[0] + 8, m[1] - 5, { color: sat ? COLORS.saturated : COLORS.push, font: 'bold 11px system-ui, sans-serif' });
    }
  }

  tensionLegend(label) {
    const c = this.ctx;
    const w = 90, h = 8, x = this.w - w - 12, y = 14;
    const gr = c.createLinearGradient(x, 0, x + w, 0);
    for (const [s] of STOPS) gr.addColorStop(s, tensionColor(s));
    c.fillStyle = gr; c.fillRect(x, y, w, h);
    this.text('0', x, y + h + 11, { color: COLORS.muted, align: 'left', font: '10px system-ui, sans-serif' });
    this.text(label, x + w, y + h + 11, { color: COLORS.muted, align: 'right', font: '10px system-ui, sans-serif' });
    this.text('tension', x + w / 2, y - 3, { color: COLORS.muted, align: 'center', font: '10px system-ui, sans-serif' });
  }
}

function arrowLen(F, ref) {
  const mag = Math.hypot(F[0], F[1]);
  return 14 + 46 * Math.sqrt(Math.min(2, mag / ref));
}

export class OverviewView extends CanvasView {
  draw(hello, st) {
    const c = this.begin();
    const geo = geometry(hello, st);
    const p = geo.p;
    const R = p.R_A;
    const s = (Math.min(this.w, this.h) / 2 - 18) / (R * 1.04);
    this.setFrame(0, 0, s);
    // grid: rings every 300 m, axes
    c.strokeStyle = COLORS.grid; c.lineWidth = 1;
    for (let r = 300; r < R; r += 300) { c.beginPath(); c.arc(this.X(0), this.Y(0), r * s, 0, 2 * Math.PI); c.stroke(); }
    this.line([this.X(-R), this.Y(0)], [this.X(R), this.Y(0)], COLORS.grid, 1);
    this.line([this.X(0), this.Y(-R)], [this.X(0), this.Y(R)], COLORS.grid, 1);
    // base circle
    c.strokeStyle = COLORS.base; c.lineWidth = 1.5; c.setLineDash([6, 5]);
    c.beginPath(); c.arc(this.X(0), this.Y(0), R * s, 0, 2 * Math.PI); c.stroke(); c.setLineDash([]);
    // macro cables A_i → B_i
    const cab = st && st.cables;
    for (let i = 0; i < 4; i++) this.cable(this.P(geo.A[i]), this.P(geo.B[i]), cab, i, p.tau_A_max, 2, this.P(geo.A[i]));
    // fixed points
    geo.A.forEach((q, i) => {
      const P = this.P(q);
      this.dot(P, 4, COLORS.text);
      const ox = q[0] >= 0 ? -8 : 8, oy = q[1] >= 0 ? 16 : -8;
      this.text(`A${i + 1}`, P[0] + ox, P[1] + oy, { align: q[0] >= 0 ? 'right' : 'left', color: COLORS.muted });
    });
    // platform, true size, and a marker ring since 10 m is a few pixels at this scale
    const Gp = this.P(geo.G);
    this.poly(outline(geo.B).map((q) => this.P(q)), { fill: 'rgba(88,166,255,0.6)', stroke: COLORS.macro, width: 1 });
    c.strokeStyle = COLORS.macro; c.lineWidth = 1.2;
    c.beginPath(); c.arc(Gp[0], Gp[1], Math.max(10, p.R_B * s * 1.8), 0, 2 * Math.PI); c.stroke();
    // the close-up's window (30 m)
    const half = 15 * s;
    c.strokeStyle = 'rgba(255,166,87,0.7)'; c.lineWidth = 1; c.setLineDash([3, 3]);
    c.strokeRect(Gp[0] - Math.max(half, 14), Gp[1] - Math.max(half, 14), 2 * Math.max(half, 14), 2 * Math.max(half, 14));
    c.setLineDash([]);
    this.text('macro platform', Gp[0] + 18, Gp[1] - 18, { color: COLORS.macro, font: '11px system-ui, sans-serif' });
    // disturbance on the macro platform
    const FD = st && st.disturbance && st.disturbance.F_D;
    if (FD && Math.hypot(FD[0], FD[1]) > 0) this.arrow(Gp, FD, COLORS.arrowMacro, `F_D ${fmtForce(Math.hypot(FD[0], FD[1]))}`, arrowLen(FD, p.tau_A_max) + 10);
    this.autoScaleBar(1, fmtLength);
    this.tensionLegend(fmtForce(p.tau_A_max));
    this.text(`R_A = ${fmtLength(R)}`, 12, 16, { color: COLORS.muted, font: '11px system-ui, sans-serif' });
    if (!st) this.text('waiting for the server…', this.w / 2, this.h / 2 + 40, { align: 'center', color: COLORS.muted });
  }
}

export class CloseupView extends CanvasView {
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
    const geo = geometry(hello, st);
    const p = geo.p;
    const { cx, cy, half } = this.frameFor(hello, geo);
    const s = (Math.min(this.w, this.h) / 2) / half;
    this.setFrame(cx, cy, s);
    // grid every 5 m
    c.strokeStyle = COLORS.grid; c.lineWidth = 1;
    const step = 5;
    for (let x = Math.ceil((cx - half * 1.5) / step) * step; x <= cx + half * 1.5; x += step) this.line([this.X(x), 0], [this.X(x), this.h], COLORS.grid, 1);
    for (let y = Math.ceil((cy - half * 1.5) / step) * step; y <= cy + half * 1.5; y += step) this.line([0, this.Y(y)], [this.w, this.Y(y)], COLORS.grid, 1);
    const cab = st && st.cables;
    // macro cables leave the view toward A_i
    for (let i = 0; i < 4; i++) {
      const B = this.P(geo.B[i]);
      const d = [geo.A[i][0] - geo.B[i][0], geo.A[i][1] - geo.B[i][1]];
      const L = Math.hypot(d[0], d[1]) || 1;
      const mark = this.P([geo.B[i][0] + d[0] / L * half * 0.3, geo.B[i][1] + d[1] / L * half * 0.3]);
      this.cable(this.P(geo.A[i]), B, cab, i, p.tau_A_max, 2.5, mark);
      const lab = this.P([geo.B[i][0] + d[0] / L * half * 0.55, geo.B[i][1] + d[1] / L * half * 0.55]);
      this.text(`A${i + 1}`, lab[0] + 6, lab[1] - 4, { color: COLORS.muted, font: '11px system-ui, sans-serif' });
    }
    // desired outlines
    if (geo.Bd) this.poly(outline(geo.Bd).map((q) => this.P(q)), { stroke: 'rgba(230,237,243,0.55)', width: 1, dash: [4, 4] });
    // macro platform
    this.poly(outline(geo.B).map((q) => this.P(q)), { fill: 'rgba(88,166,255,0.16)', stroke: COLORS.macro, width: 2 });
    // micro cables a_i → b_i (with tension_max of the micro stage)
    for (let i = 0; i < 4; i++) {
      // mark at 40 % of the way from the winch a_i, clear of the labels
      const q = [geo.a[i][0] + 0.4 * (geo.b[i][0] - geo.a[i][0]), geo.a[i][1] + 0.4 * (geo.b[i][1] - geo.a[i][1])];
      this.cable(this.P(geo.a[i]), this.P(geo.b[i]), cab, 4 + i, p.tau_a_max, 1.6, this.P(q));
    }
    geo.a.forEach((q) => this.dot(this.P(q), 3, COLORS.micro));
    if (geo.bd) this.poly(outline(geo.bd).map((q) => this.P(q)), { stroke: 'rgba(230,237,243,0.55)', width: 1, dash: [3, 3] });
    this.poly(outline(geo.b).map((q) => this.P(q)), { fill: 'rgba(255,166,87,0.35)', stroke: COLORS.micro, width: 2 });
    this.dot(this.P(geo.G), 2.5, COLORS.macro);
    this.dot(this.P(geo.g), 2.5, COLORS.micro);
    // labels a_i (offset outward)
    geo.a.forEach((q, i) => {
      const P = this.P(q), out = [q[0] - geo.G[0], q[1] - geo.G[1]], L = Math.hypot(out[0], out[1]) || 1;
      this.text(`a${i + 1}`, P[0] + (out[0] / L) * 14, P[1] - (out[1] / L) * 14 + 4, { color: COLORS.micro, align: 'center', font: '11px system-ui, sans-serif' });
    });
    // disturbances
    const dist = st && st.disturbance;
    if (dist && dist.F_D && Math.hypot(dist.F_D[0], dist.F_D[1]) > 0) {
      const G = this.P(geo.G);
      this.arrow([G[0] + 0, G[1] + 0], dist.F_D, COLORS.arrowMacro, `F_D ${fmtForce(Math.hypot(dist.F_D[0], dist.F_D[1]))}`, arrowLen(dist.F_D, p.tau_A_max) + 40);
    }
    if (dist && dist.F_d && Math.hypot(dist.F_d[0], dist.F_d[1]) > 0) {
      this.arrow(this.P(geo.g), dist.F_d, COLORS.arrowMicro, `F_d ${fmtForce(Math.hypot(dist.F_d[0], dist.F_d[1]))}`, arrowLen(dist.F_d, p.tau_a_max));
    }
    this.autoScaleBar(1, fmtLength);
    this.tensionLegend(`${fmtForce(p.tau_A_max)} / ${fmtForce(p.tau_a_max)}`);
    this.text(`view ${fmtLength(2 * half)} wide`, 12, 16, { color: COLORS.muted, font: '11px system-ui, sans-serif' });
    this.text('- - desired', 12, 30, { color: 'rgba(230,237,243,0.7)', font: '11px system-ui, sans-serif' });
  }
}

export class ErrorView extends CanvasView {
  constructor(canvas) { super(canvas); this.range = 0.1; }

  draw(hello, st, trail) {
    const c = this.begin();
    // current offsets actual - desired (mm)
    const cur = st && st.error && st.error.macro && st.error.micro
      ? { macro: [-st.error.macro.x * 1000, -st.error.macro.y * 1000], micro: [-st.error.micro.x * 1000, -st.error.micro.y * 1000] }
      : null;
    let m = 0;
    for (const q of trail) m = Math.max(m, Math.hypot(q.macro[0], q.macro[1]), Math.hypot(q.micro[0], q.micro[1]));
    if (cur) m = Math.max(m, Math.hypot(...cur.macro), Math.hypot(...cur.micro));
    const target = niceAbove(Math.max(m * 1.15, 0.001));
    // ease the range so the scale does not jump every frame (grow at once, shrink slowly)
    this.range = target > this.range ? target : this.range + (target - this.range) * 0.03;
    const R = this.range;
    const s = (Math.min(this.w, this.h) / 2 - 16) / R;
    this.setFrame(0, 0, s);
    // rings at round values
    const ringStep = niceBelow(R / 2);
    c.lineWidth = 1;
    for (let r = ringStep; r <= R * 1.001; r += ringStep) {
      c.strokeStyle = COLORS.grid;
      c.beginPath(); c.arc(this.X(0), this.Y(0), r * s, 0, 2 * Math.PI); c.stroke();
      this.text(`${+r.toPrecision(3)} mm`, this.X(0) + r * s * 0.7071 + 3, this.Y(0) - r * s * 0.7071 - 3, { color: COLORS.gridText, font: '10px system-ui, sans-serif' });
    }
    this.line([this.X(-R), this.Y(0)], [this.X(R), this.Y(0)], COLORS.grid, 1);
    this.line([this.X(0), this.Y(-R)], [this.X(0), this.Y(R)], COLORS.grid, 1);
    // desired: the origin
    const o = this.P([0, 0]);
    this.line([o[0] - 9, o[1]], [o[0] + 9, o[1]], COLORS.desired, 1.5);
    this.line([o[0], o[1] - 9], [o[0], o[1] + 9], COLORS.desired, 1.5);
    // trails
    for (const [key, color] of [['macro', COLORS.macro], ['micro', COLORS.micro]]) {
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
        c.strokeStyle = COLORS.bg; c.lineWidth = 1; c.beginPath(); c.arc(P[0], P[1], 5, 0, 2 * Math.PI); c.stroke();
      }
    }
    // readout
    const fx = (v) => (Number.isFinite(v) ? v.toFixed(Math.abs(v) < 0.1 ? 4 : 3) : '–');
    let y = 16;
    this.text('+ desired', 12, y, { color: COLORS.desired, font: '11px system-ui, sans-serif' }); y += 14;
    if (st && st.error) {
      const em = st.error.macro, eu = st.error.micro;
      if (em) { this.text(`● macro |e| ${fx(Math.hypot(em.x, em.y) * 1000)} mm, φ ${fx(em.phi_deg)}°`, 12, y, { color: COLORS.macro, font: '11px system-ui, sans-serif' }); y += 14; }
      if (eu) { this.text(`● micro |e| ${fx(Math.hypot(eu.x, eu.y) * 1000)} mm, ψ ${fx(eu.psi_deg)}°`, 12, y, { color: COLORS.micro, font: '11px system-ui, sans-serif' }); }
    }
    this.text('trail: last 3 s', this.w - 12, 16, { align: 'right', color: COLORS.muted, font: '11px system-ui, sans-serif' });
    this.autoScaleBar(1e-3, fmtLength);
  }
}
