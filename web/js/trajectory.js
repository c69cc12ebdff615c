// The trajectory editor, one for every robot: rows of (t, body, position, rotation) sent as the
// body-named set_trajectory (protocol/README.md): the rows of one t make one waypoint, a body a
// waypoint does not name holds its pose. Position x, y (z in 3-D) in m, world frame; rotation in
// degrees from the body's home orientation: the angle about z in 2-D, the rotation vector
// rx, ry, rz in 3-D. A cell left empty leaves that member out (it holds). The server validates
// the values as typed; its error names the field (`waypoints[2].bodies.LCM.p`), which is shown
// in the form's message line and marks those inputs.

import { typedValue } from './connection.js';
import { isSpatial } from './space.js';

const $ = (id) => document.getElementById(id);

export class TrajectoryEditor {
  constructor(controls, state) {
    this.controls = controls;
    this.state = state;
    this.body = $('traj-rows');
    this.groups = [];   // waypoint i of the last message: its rows
    $('btn-traj-add').addEventListener('click', () => this.addRow());
    $('btn-traj-load').addEventListener('click', () => this.current().then((rows) => this.load(rows)));
    $('traj-form').addEventListener('submit', (e) => { e.preventDefault(); this.send(); });
    this.body.addEventListener('input', (e) => e.target.removeAttribute('aria-invalid'));
  }

  /** The robot's dim and body names (the paper's stages in a planar room). */
  robot() {
    const h = this.state.hello;
    if (h && isSpatial(h)) return { dim: h.robot.dim, names: h.robot.bodies.map((b) => b.name) };
    return { dim: 2, names: ['macro', 'micro'] };
  }

  /** The table's columns for this robot (called on every hello; a new robot clears the rows). */
  setup() {
    const { dim, names } = this.robot();
    const key = `${dim}:${names.join(',')}`;
    if (key === this.shown) return;
    this.shown = key;
    const heads = ['t', 'body', 'x', 'y', ...(dim === 3 ? ['z', 'rx°', 'ry°', 'rz°'] : ['φ°']), ''];
    const tr = $('traj-head');
    tr.textContent = '';
    for (const h of heads) {
      const th = document.createElement('th');
      th.textContent = h;
      tr.appendChild(th);
    }
    $('traj-hint').textContent = dim === 3
      ? 'Rows: t (s), a body, its position x, y, z (m, world) and rotation vector rx, ry, rz (° from its home orientation). Rows of one t make a waypoint; a body or cell left out holds its pose. Cubic segments, zero end velocities.'
      : 'Rows: t (s), a body, its position x, y (m) and angle φ (°). Rows of one t make a waypoint; a body or cell left out holds its pose. Cubic segments, zero end velocities.';
    this.body.textContent = '';
  }

  /** The trajectory in force as rows {t, body, p, rot}: every body at every waypoint; a spatial
   * room's from its get_scenario (the hello holds its first and last waypoint only). */
  async current() {
    let sc = this.state.hello && this.state.hello.scenario;
    if (this.state.hello && isSpatial(this.state.hello)) {
      try {
        const r = await this.controls.conn.request({ type: 'get_scenario' });
        sc = { waypoints: r.scenario.trajectory.waypoints, trajectory: r.scenario.trajectory };
      } catch (e) {
        $('traj-msg').textContent = `could not read the trajectory in force: ${e.message || e}`;
      }
    }
    if (!sc) return [];
    const rows = [];
    const ws = Array.isArray(sc.waypoints) ? sc.waypoints : [];
    for (const w of ws) {
      if (w.bodies) {
        for (const [name, b] of Object.entries(w.bodies)) rows.push({ t: w.t, body: name, p: b.p, rot: b.rotation_deg });
      } else {
        // the planar form of a planar room: the micro pose defaults to the macro one
        for (const stage of ['macro', 'micro']) {
          const s = w[stage] || w.macro;
          const ang = w[stage] && stage === 'micro' ? 'psi_deg' : 'phi_deg';
          if (s) rows.push({ t: w.t, body: stage, p: [s.x, s.y], rot: s[ang] });
        }
      }
    }
    // a spatial room's scenario segment: from (home orientation) at 0, to and its rotation at duration
    if (!ws.length && sc.trajectory && sc.trajectory.bodies) {
      const dim = this.robot().dim;
      for (const [t, end] of [[0, false], [sc.trajectory.duration, true]])
        for (const [name, b] of Object.entries(sc.trajectory.bodies)) {
          const rot = end ? b.rotation_deg : [0, 0, 0];
          rows.push({ t, body: name, p: (end ? b.to : b.from).slice(0, dim), rot: dim === 2 ? rot[2] : rot });
        }
    }
    return rows;
  }

  addRow(r) {
    const { dim, names } = this.robot();
    const tr = document.createElement('tr');
    const n = this.body.children.length + 1;
    const cell = (el) => { const td = document.createElement('td'); td.appendChild(el); tr.appendChild(td); return el; };
    const input = (key, v, label) => {
      const inp = document.createElement('input');
      inp.type = 'text';
      inp.inputMode = 'decimal';
      inp.dataset.key = key;
      inp.value = typeof v === 'number' && Number.isFinite(v) ? String(+v.toPrecision(10)) : '';
      inp.setAttribute('aria-label', `waypoint row ${n} ${label}`);
      return cell(inp);
    };
    input('t', r ? r.t : 0, 't');
    const sel = document.createElement('select');
    sel.dataset.key = 'body';
    sel.setAttribute('aria-label', `waypoint row ${n} body`);
    for (const name of names) sel.add(new Option(name, name));
    sel.value = r && names.includes(r.body) ? r.body : names[0];
    cell(sel);
    const p = r && Array.isArray(r.p) ? r.p : [];
    ['x', 'y', 'z'].slice(0, dim).forEach((k, i) => input(`p${i}`, p[i], k));
    const rot = r ? (Array.isArray(r.rot) ? r.rot : [r.rot]) : [];
    (dim === 3 ? ['rx', 'ry', 'rz'] : ['φ']).forEach((k, i) => input(`r${i}`, rot[i], `${k} deg`));
    const del = document.createElement('button');
    del.type = 'button';
    del.textContent = '×';
    del.title = 'remove this row';
    del.addEventListener('click', () => tr.remove());
    cell(del);
    this.body.appendChild(tr);
    return tr;
  }

  /** Fill the rows (absolute times: "times from now" is unticked). */
  load(rows) {
    this.body.textContent = '';
    for (const r of rows) this.addRow(r);
    if (!rows.length) this.addRow();
    $('traj-relative').checked = false;
  }

  /** The set_trajectory message of the rows, values as typed: rows of one t text make one waypoint. */
  message() {
    const { dim } = this.robot();
    const byT = new Map();
    this.groups = [];
    for (const tr of this.body.children) {
      const get = (k) => tr.querySelector(`[data-key="${k}"]`);
      const tText = get('t').value.trim();
      if (!byT.has(tText)) {
        byT.set(tText, { t: typedValue(tText), bodies: {} });
        this.groups.push([]);
      }
      const w = byT.get(tText);
      this.groups[[...byT.keys()].indexOf(tText)].push(tr);
      const pose = {};
      const p = [...Array(dim).keys()].map((i) => get(`p${i}`).value.trim());
      if (p.some((s) => s !== '')) pose.p = p.map(typedValue);
      const r = [...Array(dim === 3 ? 3 : 1).keys()].map((i) => get(`r${i}`).value.trim());
      if (r.some((s) => s !== '')) pose.rotation_deg = dim === 3 ? r.map(typedValue) : typedValue(r[0]);
      w.bodies[get('body').value] = pose;
    }
    return { type: 'set_trajectory', relative: $('traj-relative').checked, waypoints: [...byT.values()] };
  }

  async send() {
    for (const inp of this.body.querySelectorAll('[aria-invalid]')) inp.removeAttribute('aria-invalid');
    const msg = this.message();
    const n = msg.waypoints.length;
    const ack = await this.controls.command(msg, 'traj-msg', `trajectory of ${n} waypoint${n === 1 ? '' : 's'} sent`);
    if (!ack) this.markField();
  }

  /** Mark the inputs the server's error names: `waypoints[i].t`, `waypoints[i].bodies.NAME(.p|.rotation_deg)`. */
  markField() {
    const text = $('traj-msg').textContent;
    const m = /waypoints\[(\d+)\](?:\.(t)|\.bodies\.([^.:\s[]+)(?:\.(p|rotation_deg))?)?/.exec(text);
    if (!m) return;
    const rows = this.groups[Number(m[1])] || [];
    for (const tr of rows) {
      if (m[3] && tr.querySelector('[data-key="body"]').value !== m[3]) continue;
      const sel = m[2] ? '[data-key="t"]' : m[4] === 'p' ? '[data-key^="p"]' : m[4] ? '[data-key^="r"]' : m[3] ? '[data-key="body"]' : '[data-key="t"]';
      for (const el of tr.querySelectorAll(sel)) el.setAttribute('aria-invalid', 'true');
    }
  }
}
