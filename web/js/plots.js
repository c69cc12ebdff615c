// Live plots (uPlot): macro and micro tracking error (mm, deg), cable tensions, disturbance
// force. x is simulation time; the last 30 s scroll by. Each update hands uPlot a copy of the
// History's columns (state.js), so a plot's data (u.data) is exactly what it last drew, taken
// from the frames the server sent.

import uPlot from '../node_modules/uplot/dist/uPlot.esm.js';
import { HISTORY_SECONDS } from './state.js';

const AXIS = { stroke: '#8b96a5', grid: { stroke: '#1f2733', width: 1 }, ticks: { stroke: '#2d3643', width: 1 }, font: '11px system-ui, sans-serif', labelFont: '11px system-ui, sans-serif' };
const MACRO = ['#58a6ff', '#a5d6ff', '#1f6feb', '#79c0ff'];
const MICRO = ['#ffa657', '#ffd8b5', '#f0883e', '#ffc680'];

function fmtNum(v, digits = 4) {
  if (v === null || v === undefined || !Number.isFinite(v)) return '–';
  const a = Math.abs(v);
  if (a !== 0 && (a >= 1e5 || a < 1e-3)) return v.toExponential(2);
  return +v.toPrecision(digits) + '';
}
// axis ticks: short ("-1e-4", "2.5e-5", "0.002")
function fmtTick(v) {
  if (v === null || !Number.isFinite(v)) return '';
  const a = Math.abs(v);
  if (a !== 0 && (a >= 1e5 || a < 1e-3)) return (+v.toExponential(2)).toExponential().replace('e+', 'e');
  return +v.toPrecision(4) + '';
}
// a constant series (e.g. no disturbance, all zeros) gets a range around it, not [0, 100]
function yRange(u, min, max) {
  if (min === null || max === null || !Number.isFinite(min) || !Number.isFinite(max)) return [-1, 1];
  if (min === max) { const d = Math.abs(min) > 0 ? Math.abs(min) * 0.1 : 1; return [min - d, max + d]; }
  return uPlot.rangeNum(min, max, 0.1, true);
}

const DEFS = [
  {
    key: 'macroError', el: 'plot-macro-error',
    cols: ['t', 'macro_ex', 'macro_ey', 'macro_ephi'],
    series: [
      { label: 'e_x', scale: 'mm', stroke: MACRO[0], unit: 'mm' },
      { label: 'e_y', scale: 'mm', stroke: MACRO[2], unit: 'mm', dash: [5, 3] },
      { label: 'e_φ', scale: 'deg', stroke: '#d2a8ff', unit: '°' },
    ],
    axes: [{ scale: 'mm', label: 'mm' }, { scale: 'deg', label: 'deg', side: 1 }],
  },
  {
    key: 'microError', el: 'plot-micro-error',
    cols: ['t', 'micro_ex', 'micro_ey', 'micro_epsi'],
    series: [
      { label: 'e_x', scale: 'mm', stroke: MICRO[0], unit: 'mm' },
      { label: 'e_y', scale: 'mm', stroke: MICRO[2], unit: 'mm', dash: [5, 3] },
      { label: 'e_ψ', scale: 'deg', stroke: '#d2a8ff', unit: '°' },
    ],
    axes: [{ scale: 'mm', label: 'mm' }, { scale: 'deg', label: 'deg', side: 1 }],
  },
  {
    key: 'tension', el: 'plot-tension',
    cols: ['t', 'tension0', 'tension1', 'tension2', 'tension3', 'tension4', 'tension5', 'tension6', 'tension7'],
    series: [
      ...[0, 1, 2, 3].map((i) => ({ label: `A${i + 1}`, scale: 'N', stroke: MACRO[i], unit: 'N' })),
      ...[0, 1, 2, 3].map((i) => ({ label: `a${i + 1}`, scale: 'Nm', stroke: MICRO[i], unit: 'N', dash: [4, 3] })),
    ],
    axes: [{ scale: 'N', label: 'macro N' }, { scale: 'Nm', label: 'micro N', side: 1 }],
  },
  {
    key: 'disturbance', el: 'plot-disturbance',
    cols: ['t', 'FD_x', 'FD_y', 'Fd_x', 'Fd_y'],
    series: [
      { label: 'F_D x', scale: 'N', stroke: '#7ee787', unit: 'N' },
      { label: 'F_D y', scale: 'N', stroke: '#3fb950', unit: 'N', dash: [5, 3] },
      { label: 'F_d x', scale: 'Nm', stroke: '#f2cc60', unit: 'N' },
      { label: 'F_d y', scale: 'Nm', stroke: '#bb8009', unit: 'N', dash: [5, 3] },
    ],
    axes: [{ scale: 'N', label: 'macro N' }, { scale: 'Nm', label: 'micro N', side: 1 }],
  },
];

export class Plots {
  constructor(history, root = document) {
    this.history = history;
    this.instances = {};
    this.cols = {};
    this.lastVersion = -1;
    this.lastUpdate = 0;
    this.tmax = 0;
    for (const d of DEFS) {
      const el = root.getElementById(d.el);
      const width = Math.max(200, el.clientWidth - 12);
      const opts = {
        width, height: 170,
        pxAlign: 0,
        cursor: { drag: { x: false, y: false } },
        legend: { live: true },
        scales: {
          x: { time: false, auto: false, range: () => [this.tmax - HISTORY_SECONDS, this.tmax] },
        },
        series: [
          { label: 't', value: (u, v) => (v === null || v === undefined ? '–' : v.toFixed(2) + ' s') },
          ...d.series.map((s) => ({
            label: s.label, scale: s.scale, stroke: s.stroke, width: 1.5, dash: s.dash, points: { show: false },
            value: (u, v) => `${fmtNum(v)} ${s.unit}`,
          })),
        ],
        axes: [
          Object.assign({}, AXIS, { label: 'simulation time (s)', size: 40, labelSize: 14 }),
          ...d.axes.map((a) => Object.assign({}, AXIS, {
            scale: a.scale, label: a.label, side: a.side === 1 ? 1 : 3, size: 60, labelSize: 14,
            grid: a.side === 1 ? { show: false } : AXIS.grid,
            values: (u, vals) => vals.map(fmtTick),
          })),
        ],
      };
      for (const a of d.axes) opts.scales[a.scale] = { auto: true, range: yRange };
      const data = history.series(d.cols).map((a) => a.slice());
      const u = new uPlot(opts, data, el);
      this.instances[d.key] = u;
      this.cols[d.key] = d.cols;
      const ro = new ResizeObserver(() => {
        const w = Math.max(200, el.clientWidth - 12);
        if (Math.abs(w - u.width) > 1) u.setSize({ width: w, height: 170 });
      });
      ro.observe(el);
    }
  }

  /** Redraw if the history changed (at most `maxHz` times a second). */
  update(now = performance.now(), maxHz = 20) {
    const h = this.history;
    if (h.version === this.lastVersion || now - this.lastUpdate < 1000 / maxHz) return false;
    this.lastVersion = h.version;
    this.lastUpdate = now;
    const t = h.lastT;
    this.tmax = t === null ? HISTORY_SECONDS : Math.max(t, HISTORY_SECONDS);
    for (const k of Object.keys(this.instances)) {
      const u = this.instances[k];
      const data = h.series(this.cols[k]).map((a) => a.slice());
      u.setData(data);
      // the legend shows the newest values unless the pointer is over the plot
      if (!(u.cursor.left >= 0) && data[0].length) u.setLegend({ idx: data[0].length - 1 });
    }
    return true;
  }
}
