// Live plots (uPlot) of the room's robot (hello.robot, read from the generic frames): the tracking
// error of each body, every cable's tension, the disturbance force on each body, against
// simulation time. The x window follows the run: the whole run while it fits in the chosen
// window, else the last `window` seconds. Each plot has two y scales (position and angle, the
// force on body 0 and on the others) whose zeros sit at the same height; ticks carry SI prefixes and only the
// digits their spacing resolves. Event markers (disturbance on/off, gains, resolver, reset,
// failure) are drawn on every plot. u.data is exactly what a plot last drew (a copy of the
// History's columns in the window), so tests and the CSV export read the plotted numbers.

import uPlot from '../node_modules/uplot/dist/uPlot.esm.js';
import { axisTicks, valueOnSpan } from './format.js';
import { theme, alpha } from './theme.js';
import { spatialCables } from './space.js';

export const WINDOWS = [10, 30, 60, 120, 300, 600];
const HEIGHT = 190;

const stage = (k) => () => theme.colors[k];
const cable = (i) => () => theme.cables[i];
const muted = () => theme.colors.muted;

/** The plots of a room, from its robot (hello.robot): per body 0 and 1 the tracking error (in
 *  2-D e_x, e_y and the angle e_θ, as the paper's plots; in 3-D |e|, e_x, e_y, e_z and the
 *  rotation error); the tensions of every cable named as the robot names them (one axis per
 *  stage, the second stage dashed); per body f_x, f_y of the disturbance. The keys are the
 *  plots' boxes (their CSV and PNG buttons). */
export function robotDefs(robot) {
  const names = robot.bodies.map((b) => b.name);
  const info = spatialCables(robot);
  const plane = robot.dim === 2;
  const cap = (s) => (s ? s[0].toUpperCase() + s.slice(1) : '?');
  const err = (j, key, el) => {
    const col = stage(j === 0 ? 'macro' : 'micro');
    const b = `b${j}`;
    const series = plane ? [
      { label: 'e_x', scale: 'pos', stroke: col, col: `${b}_ex` },
      { label: 'e_y', scale: 'pos', stroke: col, dash: [6, 3], col: `${b}_ey` },
      { label: 'e_θ', scale: 'ang', stroke: muted, dash: [1, 3], width: 2, col: `${b}_rot` },
    ] : [
      { label: '|e|', scale: 'pos', stroke: col, width: 2.5, col: `${b}_err` },
      { label: 'e_x', scale: 'pos', stroke: col, dash: [6, 3], col: `${b}_ex` },
      { label: 'e_y', scale: 'pos', stroke: col, dash: [2, 3], col: `${b}_ey` },
      { label: 'e_z', scale: 'pos', stroke: col, dash: [10, 3, 2, 3], col: `${b}_ez` },
      { label: 'rot', scale: 'ang', stroke: muted, dash: [1, 3], width: 2, col: `${b}_rot` },
    ];
    return {
      key, el, title: `${names[j]} tracking error (desired − actual)`, heading: `${cap(names[j])} error`,
      cols: ['t', ...series.map((s) => s.col)], series,
      axes: [{ scale: 'pos', unit: 'm', empty: 1e-6 }, { scale: 'ang', unit: 'deg', empty: 1e-4, side: 1 }],
    };
  };
  const ini = (j, what) => `${what} ${names[j] || '?'}`;   // the axis titles name the bodies
  return [
    err(0, 'macroError', 'plot-macro-error'),
    err(1, 'microError', 'plot-micro-error'),
    // a plot of its own for each further body (its box made by Plots.boxes)
    ...names.slice(2).map((n, k) => Object.assign(err(k + 2, `body${k + 2}Error`, `plot-body${k + 2}-error`), { extra: true })),
    {
      key: 'tension', el: 'plot-tension', title: 'cable tensions', heading: `Cable tensions (${info.length})`,
      cols: ['t', ...info.map((c, i) => `tension${i}`)],
      series: info.map((c) => ({ label: c.name, scale: c.stage === 0 ? 'Nmacro' : 'Nmicro', stroke: cable(c.color), dash: c.stage === 0 ? null : [6, 3] })),
      axes: [{ scale: 'Nmacro', unit: 'N', empty: 1, title: ini(0, 'cables to') }, { scale: 'Nmicro', unit: 'N', empty: 0.1, side: 1, title: ini(1, 'cables to') }],
    },
    {
      key: 'disturbance', el: 'plot-disturbance', title: 'disturbance force', heading: 'Disturbance force',
      // body 0 on the left axis; bodies 1, 2, ... on the right one (further bodies dotted)
      cols: ['t', ...names.flatMap((n, j) => [`F${j}_x`, `F${j}_y`])],
      series: names.flatMap((n, j) => {
        const scale = j === 0 ? 'Nmacro' : 'Nmicro', stroke = stage(j === 0 ? 'macro' : 'micro'), more = j >= 2 ? [2, 3] : null;
        return [{ label: `${n} f_x`, scale, stroke, dash: more }, { label: `${n} f_y`, scale, stroke, dash: more ? [2, 3, 6, 3] : [6, 3] }];
      }),
      axes: [{ scale: 'Nmacro', unit: 'N', empty: 1, title: ini(0, 'force on') }, { scale: 'Nmicro', unit: 'N', empty: 0.1, side: 1, title: `force on ${names.slice(1).join(', ') || '?'}` }],
    },
  ];
}

/** Ranges for several scales, each containing 0 and its data, with their zeros at the same
 *  height: zero at the fraction z of every axis that keeps each axis's data on as large a share
 *  of it as possible (the worst axis first): an axis only above zero and one only below share
 *  the height half and half rather than one of them being squeezed to nothing.
 *  extents: [[lo, hi, empty]] with `empty` the half-span shown for an axis with no data. */
export function alignedRanges(extents, pad = 0.06) {
  const parts = extents.map(([lo, hi, empty]) => {
    let neg = Math.max(0, -lo), pos = Math.max(0, hi);
    // nothing, or only solver noise far below the axis' smallest span: show ± that span
    if (!(Math.max(neg, pos) > empty * 1e-3)) { neg = empty; pos = empty; }
    return [neg * (1 + pad), pos * (1 + pad)];
  });
  const span = (n, p, z) => Math.max(n > 0 ? (z > 0 ? n / z : Infinity) : 0, p > 0 ? (z < 1 ? p / (1 - z) : Infinity) : 0);
  const candidates = [0, 1, ...parts.map(([n, p]) => n / (n + p))];
  for (let k = 1; k < 50; k++) candidates.push(k / 50);
  let z = 0, best = [-1, -1];
  for (const c of candidates) {
    const use = parts.map(([n, p]) => (n + p) / span(n, p, c));
    const score = [Math.min(...use), use.reduce((a, b) => a + b, 0)];
    if (score[0] > best[0] + 1e-12 || (Math.abs(score[0] - best[0]) <= 1e-12 && score[1] > best[1] + 1e-12)) { best = score; z = c; }
  }
  return parts.map(([n, p]) => {
    const S = span(n, p, z);
    return [-z * S, (1 - z) * S];
  });
}

// room for the widest tick label (measured), the tick and the axis title
function axisSize(u, values, title) {
  if (!values || !values.length) return 50;
  const ctx = u.ctx;
  ctx.save();
  ctx.font = `${Math.round(11 * uPlot.pxRatio)}px system-ui, sans-serif`;
  let w = 0;
  for (const v of values) w = Math.max(w, ctx.measureText(String(v)).width / uPlot.pxRatio);
  ctx.restore();
  return Math.ceil(w + 14 + (title ? 12 : 0));
}

function extent(data, from, to) {
  let lo = Infinity, hi = -Infinity;
  for (const col of data) for (let i = from; i < to; i++) { const v = col[i]; if (v !== null && v !== undefined) { if (v < lo) lo = v; if (v > hi) hi = v; } }
  return lo <= hi ? [lo, hi] : [0, 0];
}

export class Plots {
  /** @param state SimState (history and markers) */
  constructor(state, root = document) {
    this.state = state;
    this.root = root;
    this.kind = null;     // the history kind the plots were made for (none before a hello)
    this.instances = {};
    this.defs = {};
    this.ranges = {};
    this.drawnMarkers = {};
    this.window = 30;
    this.xRange = [0, 1];
    this.tShown = null;   // simulation time of the newest plotted sample
    this.lastVersion = -1;
    this.lastMarkers = -1;
    this.lastUpdate = 0;
    this.dirty = true;
    this.observers = [];
    theme.onChange(() => { this.dirty = true; for (const u of Object.values(this.instances)) u.redraw(false, true); });
  }

  get history() { return this.state.history; }

  /** The plots of the room's robot (the state's history kind). */
  follow() {
    const st = this.state;
    if (st.kind === this.kind || !st.hello || !st.hello.robot) return;
    this.kind = st.kind;
    for (const u of Object.values(this.instances)) u.destroy();
    for (const ro of this.observers) ro.disconnect();
    this.instances = {}; this.defs = {}; this.ranges = {}; this.drawnMarkers = {}; this.observers = [];
    const defs = robotDefs(st.hello.robot);
    this.boxes(defs);
    for (const d of defs) {
      this.create(d, this.root);
      const h = this.root.getElementById(d.el).querySelector('h2 > span:first-child');
      if (h) h.textContent = d.heading;
    }
    this.dirty = true;
    this.lastVersion = -1;
  }

  /** The boxes of the plots of further bodies (after the micro error's): made for these defs,
   *  those of another robot removed. Their CSV and PNG buttons are handled as the others'. */
  boxes(defs) {
    for (const el of this.root.querySelectorAll('#plots .plot[data-extra]')) el.remove();
    let after = this.root.getElementById('plot-micro-error');
    for (const d of defs.filter((x) => x.extra)) {
      const el = document.createElement('div');
      el.className = 'plot'; el.id = d.el; el.dataset.extra = ''; el.dataset.testid = d.el;
      const h = document.createElement('h2'), title = document.createElement('span'), btns = document.createElement('span');
      btns.className = 'btns';
      for (const [attr, v, label] of [['csv', d.key, 'CSV'], ['png', d.el, 'PNG']]) {
        const b = document.createElement('button');
        b.type = 'button'; b.className = attr === 'png' ? 'mini png' : 'mini'; b.dataset[attr] = v; b.textContent = label;
        btns.appendChild(b);
      }
      h.append(title, btns);
      el.appendChild(h);
      after.after(el);
      after = el;
    }
  }

  create(d, root) {
    const el = root.getElementById(d.el);
    const width = Math.max(200, el.clientWidth - 12);
    this.ranges[d.key] = {};
    const axisFont = '11px system-ui, sans-serif';
    const axisStyle = () => ({ stroke: () => theme.colors.muted, ticks: { stroke: () => theme.colors.line, width: 1 }, font: axisFont, labelFont: axisFont });
    const opts = {
      width, height: HEIGHT,
      pxAlign: 0,
      cursor: { drag: { x: false, y: false }, points: { size: 6 } },
      legend: { live: true },
      scales: { x: { time: false, auto: false, range: () => this.xRange } },
      series: [
        { label: 't', value: (u, v) => (v === null || v === undefined ? '–' : `${v.toFixed(2)} s`) },
        ...d.series.map((s) => {
          const ax = d.axes.find((a) => a.scale === s.scale);
          return {
            label: s.label, scale: s.scale, stroke: s.stroke, width: s.width || 1.5, dash: s.dash || undefined, points: { show: false },
            value: (u, v) => valueOnSpan(v, ax.unit, this.span(d.key, s.scale)),
          };
        }),
      ],
      axes: [
        Object.assign(axisStyle(), {
          grid: { stroke: () => theme.colors.grid, width: 1 }, size: 30, space: 60,
          values: (u, splits) => axisTicks('s', splits).labels,
        }),
        ...d.axes.map((a) => Object.assign(axisStyle(), {
          scale: a.scale, side: a.side === 1 ? 1 : 3, space: 28,
          size: (u, values) => axisSize(u, values, a.title),
          label: a.title, labelSize: a.title ? 12 : 0, labelGap: 0,
          grid: a.side === 1 ? { show: false } : { stroke: () => theme.colors.grid, width: 1 },
          values: (u, splits) => axisTicks(a.unit, splits).labels,
        })),
      ],
      hooks: { draw: [(u) => this.drawMarkers(d.key, u)] },
    };
    for (const a of d.axes) opts.scales[a.scale] = { auto: false, range: () => this.ranges[d.key][a.scale] || [-a.empty, a.empty] };
    const u = new uPlot(opts, this.history.series(d.cols), el);
    u.root.querySelector('.u-over').setAttribute('aria-hidden', 'true');
    this.instances[d.key] = u;
    this.defs[d.key] = d;
    const ro = new ResizeObserver(() => {
      const w = Math.max(200, el.clientWidth - 12);
      if (Math.abs(w - u.width) > 1) u.setSize({ width: w, height: HEIGHT });
    });
    ro.observe(el);
    this.observers.push(ro);
  }

  span(key, scale) {
    const r = this.ranges[key][scale];
    return r ? r[1] - r[0] : 0;
  }

  setWindow(seconds) {
    this.window = seconds;
    this.dirty = true;
  }

  /** The x window for the history now: the whole run while it fits, else the last `window` s. */
  computeX() {
    const h = this.history;
    const t1 = h.lastT, t0 = h.firstT;
    if (t1 === null) return [0, 1];
    if (t1 - t0 <= this.window) return [t0, t1 > t0 ? t1 : t0 + 1e-3];
    return [t1 - this.window, t1];
  }

  drawMarkers(key, u) {
    const ctx = u.ctx;
    const { left, top, width, height } = u.bbox;
    const dpr = uPlot.pxRatio;
    const drawn = [];
    ctx.save();
    ctx.font = `${Math.round(10 * dpr)}px system-ui, sans-serif`;
    ctx.textBaseline = 'top';
    let lastLabelX = -Infinity, row = 0;
    for (const m of this.state.markers) {
      if (m.t < this.xRange[0] || m.t > this.xRange[1]) continue;
      const x = Math.round(u.valToPos(m.t, 'x', true)) + 0.5;
      const color = m.kind === 'failure' ? theme.colors.saturated : m.kind === 'reset' ? theme.colors.warn : theme.colors.text;
      ctx.strokeStyle = alpha(color.startsWith('#') && color.length === 7 ? color : '#888888', 0.75);
      ctx.lineWidth = dpr;
      ctx.setLineDash([3 * dpr, 3 * dpr]);
      ctx.beginPath(); ctx.moveTo(x, top); ctx.lineTo(x, top + height); ctx.stroke();
      // labels step down a row when they would overlap the previous one
      const w = ctx.measureText(m.label).width;
      row = x - lastLabelX < w + 4 * dpr ? (row + 1) % 3 : 0;
      lastLabelX = x;
      ctx.fillStyle = color;
      ctx.fillText(m.label, Math.min(x + 2 * dpr, left + width - w), top + 2 * dpr + row * 11 * dpr);
      drawn.push({ t: m.t, kind: m.kind, label: m.label, x: x / dpr });
    }
    ctx.restore();
    this.drawnMarkers[key] = drawn;
  }

  /** Redraw if the history or the markers changed (at most `maxHz` times a second). */
  update(now = performance.now(), maxHz = 20) {
    this.follow();
    const h = this.history;
    const changed = h.version !== this.lastVersion || this.state.markers.length !== this.lastMarkers || this.dirty;
    if (!changed || now - this.lastUpdate < 1000 / maxHz) return false;
    this.lastVersion = h.version;
    this.lastMarkers = this.state.markers.length;
    this.lastUpdate = now;
    this.dirty = false;
    this.xRange = this.computeX();
    this.tShown = h.lastT;
    const from = h.indexAt(this.xRange[0]);
    for (const [k, u] of Object.entries(this.instances)) {
      const d = this.defs[k];
      const data = h.series(d.cols, from);
      const n = data[0].length;
      const ext = d.axes.map((a) => {
        const cols = d.series.map((s, i) => (s.scale === a.scale ? data[i + 1] : null)).filter(Boolean);
        return [...extent(cols, 0, n), a.empty];
      });
      alignedRanges(ext).forEach((r, i) => { this.ranges[k][d.axes[i].scale] = r; });
      u.batch(() => {
        u.setData(data, false);
        u.setScale('x', { min: this.xRange[0], max: this.xRange[1] });
        for (const a of d.axes) { const r = this.ranges[k][a.scale]; u.setScale(a.scale, { min: r[0], max: r[1] }); }
      });
      // the legend shows the newest values unless the pointer is over the plot
      if (!(u.cursor.left >= 0) && n) u.setLegend({ idx: n - 1 });
    }
    return true;
  }

  /** CSV of what a plot shows now: header with units, one row per plotted sample. */
  csv(key) {
    const u = this.instances[key], d = this.defs[key];
    const unitOf = (s) => d.axes.find((a) => a.scale === s.scale).unit;
    const head = ['t_s', ...d.series.map((s) => `${s.label.replace(/\s+/g, '_')}_${unitOf(s).replace('·', '')}`)];
    const rows = [head.join(',')];
    const [t, ...cols] = u.data;
    for (let i = 0; i < t.length; i++) rows.push([t[i], ...cols.map((c) => (c[i] === null ? '' : c[i]))].map(String).join(','));
    return rows.join('\n') + '\n';
  }

  /** One CSV of every plotted series (the plots share their time column). */
  csvAll() {
    const keys = Object.keys(this.instances);
    const parts = keys.map((k) => this.csv(k).trimEnd().split('\n').map((l) => l.split(',')));
    const n = parts[0].length;
    const rows = [];
    for (let i = 0; i < n; i++) {
      const row = [parts[0][i][0]];
      parts.forEach((p, j) => row.push(...p[i].slice(1).map((c) => (i === 0 ? `${keys[j]}.${c}` : c))));
      rows.push(row.join(','));
    }
    return rows.join('\n') + '\n';
  }
}
