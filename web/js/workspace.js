// The Workspace view (docs/workspace.md): load a workspace.csv of `mmsim workspace` (and its
// folder's workspace.spec.json), draw the map of one column as the command's SVGs do (a sky as a
// polar map, zenith as the radius and azimuth as the angle from +x toward +y, seen from above; a
// box as x-y cells of one z), infeasible points crossed out, failed ones grey; a click on a point
// opens a room of the spec's scenario holding that pose (every body at its home offset).

const $ = (id) => document.getElementById(id);
const DEG = Math.PI / 180;
const VIRIDIS = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];

/** Viridis at f in [0, 1], as the command's maps (server/cli/sweep_fig.c). */
export function viridis(f) {
  const x = Number.isFinite(f) ? Math.min(1, Math.max(0, f)) * 4 : 0;
  const i = x >= 4 ? 3 : Math.floor(x), u = x - i;
  const c = VIRIDIS[i].map((v, k) => Math.round(v + u * (VIRIDIS[i + 1][k] - v)));
  return `rgb(${c[0]}, ${c[1]}, ${c[2]})`;
}

/** workspace.csv → {kind: 'sky'|'box', coords: [names], columns: [value names], rows: [{coord, status, v}]}. */
export function parseWorkspaceCsv(text) {
  const lines = text.split(/\r?\n/).filter((l) => l !== '');
  if (!lines.length) throw new Error('workspace.csv: empty');
  const head = lines[0].split(',');
  const kind = head[0] === 'zenith_deg' && head[1] === 'azimuth_deg' ? 'sky' : (head[0] === 'x_m' && head[1] === 'y_m' && head[2] === 'z_m' ? 'box' : null);
  if (!kind) throw new Error('workspace.csv: the header starts with neither zenith_deg, azimuth_deg nor x_m, y_m, z_m (not a map of mmsim workspace)');
  const nc = kind === 'sky' ? 2 : 3;
  if (head[nc] !== 'status') throw new Error(`workspace.csv: column ${nc + 1} is "${head[nc]}", not status`);
  const columns = head.slice(nc + 1);
  const rows = lines.slice(1).map((l, i) => {
    const c = l.split(',');
    if (c.length !== head.length) throw new Error(`workspace.csv: row ${i + 2} has ${c.length} cells, the header ${head.length}`);
    const v = {};
    columns.forEach((name, k) => { v[name] = c[nc + 1 + k] === '' ? NaN : Number(c[nc + 1 + k]); });
    return { coord: c.slice(0, nc).map(Number), status: c[nc], v };
  });
  return { kind, coords: head.slice(0, nc), columns, rows };
}

/** Rotation matrix (row-major) of the rotation vector rv (rad). */
function rotOf(rv) {
  const a = Math.hypot(rv[0], rv[1], rv[2]);
  if (a < 1e-300) return [1, 0, 0, 0, 1, 0, 0, 0, 1];
  const [x, y, z] = rv.map((v) => v / a), c = Math.cos(a), s = Math.sin(a), t = 1 - c;
  return [t * x * x + c, t * x * y - s * z, t * x * z + s * y, t * x * y + s * z, t * y * y + c, t * y * z - s * x,
    t * x * z - s * y, t * y * z + s * x, t * z * z + c];
}

/**
 * The scenario of a room holding a map point: the spec's scenario (written whole, its robot inline)
 * with its trajectory replaced by a hold of every body at the pose (`mmsim workspace`'s placement:
 * the mapped body at the point, orientation home or radial, the others at their home offsets),
 * for the spec's hold_s.
 */
export function holdScenario(spec, kind, coord) {
  const sc = JSON.parse(JSON.stringify(spec.scenario));
  const robot = sc.robot, bodies = robot.bodies, j = bodies.findIndex((b) => b.name === spec.body);
  if (j < 0) throw new Error(`workspace.spec.json: no body named ${spec.body} in its scenario's robot`);
  const dim = robot.dim, home = (b) => [...b.position, 0, 0, 0].slice(0, 3);
  let p, rv = [0, 0, 0];
  if (kind === 'sky') {
    const sky = spec.sky, c = sky.centre || [0, 0, 0], z = coord[0] * DEG, a = coord[1] * DEG;
    p = [0, 1, 2].map((k) => c[k] + sky.radius * [Math.sin(z) * Math.cos(a), Math.sin(z) * Math.sin(a), Math.cos(z)][k]);
    if (sky.orientation === 'radial') rv = [-z * Math.sin(a), z * Math.cos(a), 0];
  } else {
    p = [coord[0], coord[1], dim === 2 ? 0 : coord[2]];
  }
  const R = rotOf(rv), p0 = home(bodies[j]), out = {};
  for (const b of bodies) {
    const off = home(b).map((v, k) => v - p0[k]);
    const pk = [0, 1, 2].map((k) => p[k] + R[3 * k] * off[0] + R[3 * k + 1] * off[1] + R[3 * k + 2] * off[2]);
    const deg = rv.map((v) => v / DEG);
    out[b.name] = dim === 2 ? { from: pk.slice(0, 2), to: pk.slice(0, 2), rotation_deg: deg[2] } : { from: pk, to: pk, rotation_deg: deg };
  }
  const hold = spec.hold_s || 30;
  sc.trajectory = { duration: hold, bodies: out };
  sc.duration = hold;
  const where = kind === 'sky' ? `zenith ${coord[0]} deg, azimuth ${coord[1]} deg` : `x ${coord[0]}, y ${coord[1]}${dim === 3 ? `, z ${coord[2]}` : ''} m`;
  sc.name = `${spec.body} at ${where}`.slice(0, 60);
  sc.description = `mmsim workspace point: ${spec.body} held at ${where} for ${hold} s (the map's scenario ${spec.scenario.name || ''})`;
  return sc;
}

/** The map on a canvas: draw(map, column, z index) and pick(x, y) → the row index under (x, y) css px. */
export class WorkspaceMap {
  constructor(canvas) { this.canvas = canvas; this.cells = []; this.scale = null; }

  scaleOf(rows, col) {
    let lo = Infinity, hi = -Infinity;
    for (const r of rows) { const v = r.v[col]; if (r.status === 'ok' && Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); } }
    if (!(lo <= hi)) { lo = 0; hi = 1; }
    const log = lo > 0 && hi / lo > 100;
    if (log) { lo = Math.log10(lo); hi = Math.log10(hi); }
    if (hi - lo < 1e-12 * (1 + Math.abs(lo))) { lo -= 0.5; hi += 0.5; }
    return { lo, hi, log, frac: (v) => ((log ? (v > 0 ? Math.log10(v) : NaN) : v) - lo) / (hi - lo), value: (f) => { const x = lo + f * (hi - lo); return log ? 10 ** x : x; } };
  }

  draw(map, col, zi = 0) {
    const cv = this.canvas, dpr = window.devicePixelRatio || 1, w = cv.clientWidth || 340, h = cv.clientHeight || 340;
    cv.width = Math.round(w * dpr); cv.height = Math.round(h * dpr);
    const g = cv.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = '#ffffff'; g.fillRect(0, 0, w, h);
    const rows = map.rows, sc = this.scaleOf(rows, col);
    this.scale = sc; this.cells = [];
    const fill = (r) => (r.status !== 'ok' || !Number.isFinite(r.v[col]) ? '#bbbbbb' : viridis(sc.frac(r.v[col])));
    const barW = 14, plotW = w - 70, cx = plotW / 2, cy = h / 2;
    if (map.kind === 'sky') {
      const zs = [...new Set(rows.map((r) => r.coord[0]))].sort((a, b) => a - b), as = [...new Set(rows.map((r) => r.coord[1]))].sort((a, b) => a - b);
      const dz = zs.length > 1 ? zs[1] - zs[0] : Math.max(zs[0], 1), da = as.length > 1 ? as[1] - as[0] : 360;
      const zmax = zs[zs.length - 1] > 0 ? zs[zs.length - 1] : 1, R = Math.min(cx, cy) - 22;
      const rad = (z) => z / (zmax + 0.5 * dz) * R;
      rows.forEach((r, i) => {
        const z0 = Math.max(0, r.coord[0] - dz / 2), z1 = r.coord[0] + dz / 2, a0 = (r.coord[1] - da / 2) * DEG, a1 = (r.coord[1] + da / 2) * DEG;
        g.beginPath();
        g.arc(cx, cy, rad(z1), -a0, -a1, true);
        g.arc(cx, cy, rad(z0), -a1, -a0, false);
        g.closePath();
        g.fillStyle = fill(r); g.fill();
        g.strokeStyle = '#ffffff'; g.lineWidth = 0.5; g.stroke();
        const rr = rad(r.coord[0]), a = r.coord[1] * DEG;
        this.cells.push({ i, x: cx + rr * Math.cos(a), y: cy - rr * Math.sin(a) });
      });
      g.strokeStyle = '#555'; g.fillStyle = '#333'; g.font = '10px sans-serif'; g.textAlign = 'center';
      for (let a = 0; a < 360; a += 90) {
        const t = a * DEG;
        g.fillText(`${a}°`, cx + (R + 12) * Math.cos(t), cy - (R + 12) * Math.sin(t) + 3);
      }
      g.fillText(`rim: zenith ${zmax}°`, cx, h - 4);
    } else {
      const zsAll = [...new Set(rows.map((r) => r.coord[2]))].sort((a, b) => a - b), z = zsAll[Math.min(zi, zsAll.length - 1)];
      const xs = [...new Set(rows.map((r) => r.coord[0]))].sort((a, b) => a - b), ys = [...new Set(rows.map((r) => r.coord[1]))].sort((a, b) => a - b);
      const side = Math.min(plotW, h) - 30, x0 = (plotW - side) / 2, y0 = (h - side) / 2, cw = side / xs.length, ch = side / ys.length;
      rows.forEach((r, i) => {
        if (r.coord[2] !== z) return;
        const x = x0 + xs.indexOf(r.coord[0]) * cw, y = y0 + side - (ys.indexOf(r.coord[1]) + 1) * ch;
        g.fillStyle = fill(r); g.fillRect(x, y, cw + 0.3, ch + 0.3);
        this.cells.push({ i, x: x + cw / 2, y: y + ch / 2 });
      });
      g.strokeStyle = '#000'; g.strokeRect(x0, y0, side, side);
      g.fillStyle = '#333'; g.font = '10px sans-serif'; g.textAlign = 'center';
      g.fillText(`x ${xs[0]} … ${xs[xs.length - 1]} m, y ${ys[0]} … ${ys[ys.length - 1]} m, z ${z} m`, plotW / 2, h - 4);
    }
    // infeasible points crossed out, black on a white halo
    for (const c of this.cells) {
      const f = rows[c.i].v.feasible;
      if (!(Number.isFinite(f) && f < 0.5)) continue;
      for (const [style, lw] of [['#ffffff', 3], ['#000000', 1.3]]) {
        g.strokeStyle = style; g.lineWidth = lw; g.beginPath();
        g.moveTo(c.x - 3, c.y - 3); g.lineTo(c.x + 3, c.y + 3); g.moveTo(c.x + 3, c.y - 3); g.lineTo(c.x - 3, c.y + 3); g.stroke();
      }
    }
    // the colour bar
    const bx = w - 60, top = 14, bot = h - 14;
    for (let k = 0; k < 50; k++) { g.fillStyle = viridis((k + 0.5) / 50); g.fillRect(bx, bot - (k + 1) * (bot - top) / 50, barW, (bot - top) / 50 + 0.5); }
    g.fillStyle = '#333'; g.textAlign = 'left';
    for (let k = 0; k <= 4; k++) g.fillText(Number(sc.value(k / 4).toPrecision(3)).toString(), bx + barW + 3, bot - k / 4 * (bot - top) + 3);
    cv.setAttribute('aria-label', `map of ${col}: ${rows.length} points, ${rows.filter((r) => r.v.feasible === 0).length} infeasible, values ${sc.value(0).toPrecision(3)} to ${sc.value(1).toPrecision(3)}`);
  }

  /** The row index nearest (x, y) (css px of the canvas) within 20 px, or -1. */
  pick(x, y) {
    let best = -1, d2 = 400;
    for (const c of this.cells) { const d = (c.x - x) ** 2 + (c.y - y) ** 2; if (d < d2) { d2 = d; best = c.i; } }
    return best;
  }
}

/** The panel: file inputs, the column and z pickers, the map, and a click that opens a room. */
export class WorkspacePanel {
  constructor(controls, rooms) {
    this.controls = controls;
    this.rooms = rooms;
    this.map = null;
    this.spec = null;
    this.view = new WorkspaceMap($('ws-canvas'));
    $('ws-csv').addEventListener('change', () => this.loadFiles());
    $('ws-spec').addEventListener('change', () => this.loadFiles());
    $('ws-column').addEventListener('change', () => this.draw());
    $('ws-z').addEventListener('change', () => this.draw());
    $('ws-canvas').addEventListener('click', (e) => {
      const b = e.target.getBoundingClientRect();
      this.open(this.view.pick(e.clientX - b.left, e.clientY - b.top));
    });
  }

  say(text, cls = '') { const m = $('ws-msg'); m.className = `form-msg ${cls}`; m.textContent = text; }

  async loadFiles() {
    try {
      const csv = $('ws-csv').files[0], spec = $('ws-spec').files[0];
      if (spec) this.spec = JSON.parse(await spec.text());
      if (!csv) { this.say('choose a workspace.csv'); return; }
      this.load(parseWorkspaceCsv(await csv.text()), this.spec);
    } catch (e) { this.say(e.message, 'bad'); }
  }

  /** A parsed map (and its spec, or null) into the view. */
  load(map, spec) {
    this.map = map;
    this.spec = spec;
    const sel = $('ws-column'), keep = sel.value;
    sel.textContent = '';
    for (const c of map.columns) if (map.rows.some((r) => Number.isFinite(r.v[c]))) sel.add(new Option(c, c));
    sel.value = [...sel.options].some((o) => o.value === keep) ? keep : (sel.options.length > 3 ? 'margin_N' : sel.options[0].value);
    const zs = map.kind === 'box' ? [...new Set(map.rows.map((r) => r.coord[2]))].sort((a, b) => a - b) : [];
    const zsel = $('ws-z');
    zsel.textContent = '';
    zs.forEach((z, i) => zsel.add(new Option(`z = ${z} m`, String(i))));
    zsel.hidden = zs.length < 2;
    const feas = map.rows.filter((r) => Number.isFinite(r.v.feasible));
    this.say(`${map.rows.length} points (${map.kind}), ${feas.filter((r) => r.v.feasible > 0.5).length} of ${feas.length} feasible, ${map.rows.filter((r) => r.status !== 'ok').length} failed.${spec ? ' Click a point to open a room there.' : ' Add its workspace.spec.json to open rooms.'}`);
    this.draw();
  }

  draw() { if (this.map) this.view.draw(this.map, $('ws-column').value, Number($('ws-z').value || 0)); }

  async open(i) {
    if (i < 0 || !this.map) return;
    const r = this.map.rows[i], col = $('ws-column').value;
    const where = this.map.coords.map((c, k) => `${c} ${r.coord[k]}`).join(', ');
    $('ws-point').textContent = `${where}: ${r.status}; ${col} ${Number.isFinite(r.v[col]) ? r.v[col] : '–'}`;
    if (!this.spec) { this.say('add the map\'s workspace.spec.json to open a room at a point', 'bad'); return; }
    let scenario;
    try { scenario = holdScenario(this.spec, this.map.kind, r.coord); } catch (e) { this.say(e.message, 'bad'); return; }
    const ack = await this.controls.command({ type: 'create_room', scenario, clock: $('ws-clock').value, name: scenario.name }, 'ws-msg', `room at ${where} created`);
    if (ack && ack.room) {
      this.rooms.created[ack.room] = scenario;
      await this.rooms.join(ack.room);
    }
  }
}
