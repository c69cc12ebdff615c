// A canvas view: HiDPI backing store that follows the element (ResizeObserver), a world frame
// with equal x and y scales, drawing helpers, and labels placed so that no two overlap (each
// label tries its candidate positions in order and takes the first free one inside the view;
// `labels` holds the boxes drawn in the last frame, which tests check).

import { theme } from './theme.js';

const FONT = 11;
const AROUND = [[8, -6], [8, 14], [-8, -6], [-8, 14], [0, -12], [0, 20], [16, 4], [-16, 4], [14, -18], [-14, -18], [14, 26], [-14, 26], [0, -26], [0, 34]];

function overlaps(a, b) {
  return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}

export class CanvasView {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.w = 0; this.h = 0; this.dpr = 0;
    this.labels = [];
    this.obstacles = [];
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
  /** Clear the canvas; null when it is too small to draw in. */
  begin() {
    if ((window.devicePixelRatio || 1) !== this.dpr) this.resize();
    const c = this.ctx;
    c.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    c.fillStyle = theme.colors.bg;
    c.fillRect(0, 0, this.w, this.h);
    c.lineCap = 'round';
    c.lineJoin = 'round';
    this.labels = [];
    this.obstacles = [];
    this.markers = [];
    return this.w < 40 || this.h < 40 ? null : c;   // not laid out yet: nothing to draw
  }
  // world (m or mm) → CSS px, y up
  setFrame(cx, cy, scale) { this.cx = cx; this.cy = cy; this.s = scale; }
  X(x) { return this.w / 2 + (x - this.cx) * this.s; }
  Y(y) { return this.h / 2 - (y - this.cy) * this.s; }
  P(q) { return [this.X(q[0]), this.Y(q[1])]; }

  /** Keep labels off a region (CSS px box around a point). */
  avoid(x, y, r) { this.obstacles.push({ x: x - r, y: y - r, w: 2 * r, h: 2 * r }); }

  /** A drawn mark (a cable's end, a saturation or push ring): labels keep off it as off other
   *  labels. `markers` holds their boxes for the tests. */
  marker(x, y, r) { this.markers.push({ x: x - r, y: y - r, w: 2 * r, h: 2 * r }); }

  box(str, x, y, align, size) {
    const c = this.ctx;
    const w = c.measureText(str).width;
    const left = align === 'right' ? x - w : align === 'center' ? x - w / 2 : x;
    return { x: left - 1, y: y - size, w: w + 2, h: size + 3 };
  }

  /**
   * Draw `str` near (x, y) at the first of `offsets` ([dx, dy] to the text's baseline start,
   * or [dx, dy, align]) whose box is inside the view and free of other labels (and, if it can
   * be, of obstacles). Returns the box used.
   */
  label(str, x, y, { color = theme.colors.text, bold = false, size = FONT, offsets = AROUND, align = 'left' } = {}) {
    const c = this.ctx;
    c.font = `${bold ? 'bold ' : ''}${size}px system-ui, sans-serif`;
    const inside = (b) => b.x >= 0 && b.y >= 0 && b.x + b.w <= this.w && b.y + b.h <= this.h;
    const tries = [...offsets, ...AROUND.map(([dx, dy]) => [dx * 1.8, dy * 1.8]), ...AROUND.map(([dx, dy]) => [dx * 3, dy * 3])];
    let best = null, bestCost = Infinity;
    for (const o of tries) {
      const al = o[2] || (o[0] < 0 ? 'right' : o[0] === 0 ? 'center' : align);
      const b = this.box(str, x + o[0], y + o[1], al, size);
      let cost = inside(b) ? 0 : 1000;
      for (const l of this.labels) if (overlaps(b, l)) cost += 100;
      for (const l of this.markers) if (overlaps(b, l)) cost += 100;
      for (const l of this.obstacles) if (overlaps(b, l)) cost += 1;
      if (cost < bestCost) { best = { b, o, al }; bestCost = cost; }
      if (cost === 0) break;
    }
    // nowhere free: clamp into the view at the least bad place
    const b = best.b;
    const dx = Math.min(0, this.w - (b.x + b.w)) - Math.min(0, b.x);
    const dy = Math.min(0, this.h - (b.y + b.h)) - Math.min(0, b.y);
    b.x += dx; b.y += dy;
    c.fillStyle = color; c.textAlign = best.al; c.textBaseline = 'alphabetic';
    c.fillText(str, x + best.o[0] + dx, y + best.o[1] + dy);
    b.text = str;
    this.labels.push(b);
    return b;
  }

  /** A label at a fixed place (corners, readouts); moves down if that place is taken. */
  note(str, x, y, opts = {}) {
    const step = (opts.size || FONT) + 3;
    return this.label(str, x, y, Object.assign({}, opts, { offsets: [0, 1, 2, 3, 4, 5].map((k) => [0, (opts.up ? -k : k) * step, opts.align || 'left']) }));
  }

  scaleBar(lengthWorld, label) {
    const c = this.ctx;
    const px = lengthWorld * this.s;
    const x0 = 12, y0 = this.h - 14;
    c.strokeStyle = theme.colors.text; c.lineWidth = 2;
    c.beginPath();
    c.moveTo(x0, y0 - 5); c.lineTo(x0, y0); c.lineTo(x0 + px, y0); c.lineTo(x0 + px, y0 - 5);
    c.stroke();
    this.label(label, x0 + px / 2, y0 - 7, { offsets: [[0, 0, 'center'], [px / 2 + 8, 4, 'left']] });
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

  /** An arrow of `lenPx` along F (world directions, y up) from `from`; its label at the tip. */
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
      const side = ux < -0.3 ? 'right' : ux > 0.3 ? 'left' : 'center';
      this.label(label, to[0] + ux * 8, to[1] + uy * 8 + 4, {
        color, bold: true,
        offsets: [[0, 0, side], [0, 14, side], [0, -14, side], [0, 28, side], [0, -28, side]],
      });
    }
  }
}
