// The trajectory editor: rows of waypoints (t; macro x, y, φ; micro x, y, ψ optional) sent as
// typed with set_trajectory. The server validates them; its error names the field
// (`waypoints[2].macro.x`), which is shown in the form's message line and marks that input.

import { typedValue } from './connection.js';

const $ = (id) => document.getElementById(id);
const FIELDS = [['t', null], ['x', 'macro'], ['y', 'macro'], ['phi_deg', 'macro'], ['x', 'micro'], ['y', 'micro'], ['psi_deg', 'micro']];

export class TrajectoryEditor {
  constructor(controls, state) {
    this.controls = controls;
    this.state = state;
    this.body = $('traj-rows');
    $('btn-traj-add').addEventListener('click', () => this.addRow());
    $('btn-traj-load').addEventListener('click', () => this.load(this.current()));
    $('traj-form').addEventListener('submit', (e) => { e.preventDefault(); this.send(); });
    this.body.addEventListener('input', (e) => e.target.removeAttribute('aria-invalid'));
  }

  current() {
    const sc = this.state.hello && this.state.hello.scenario;
    return sc && Array.isArray(sc.waypoints) ? sc.waypoints : [];
  }

  addRow(w) {
    const tr = document.createElement('tr');
    FIELDS.forEach(([k, stage], j) => {
      const td = document.createElement('td');
      const inp = document.createElement('input');
      inp.type = 'text';
      inp.inputMode = 'decimal';
      inp.dataset.key = k;
      if (stage) inp.dataset.stage = stage;
      const v = w ? (stage ? w[stage] && w[stage][k] : w[k]) : (j < 4 ? 0 : '');
      inp.value = typeof v === 'number' && Number.isFinite(v) ? String(+v.toPrecision(10)) : '';
      inp.setAttribute('aria-label', `waypoint ${this.body.children.length + 1} ${stage ? stage + ' ' : ''}${k}`);
      td.appendChild(inp);
      tr.appendChild(td);
    });
    const td = document.createElement('td');
    const del = document.createElement('button');
    del.type = 'button';
    del.textContent = '×';
    del.title = 'remove this waypoint';
    del.addEventListener('click', () => tr.remove());
    td.appendChild(del);
    tr.appendChild(td);
    this.body.appendChild(tr);
    return tr;
  }

  /** Fill the rows with waypoints (absolute times: "times from now" is unticked). */
  load(waypoints) {
    this.body.textContent = '';
    for (const w of waypoints) this.addRow(w);
    if (!waypoints.length) this.addRow();
    $('traj-relative').checked = false;
  }

  /** The set_trajectory message of the rows, values as typed. */
  message() {
    const waypoints = [...this.body.children].map((tr) => {
      const w = { t: null, macro: {} };
      const micro = {};
      for (const inp of tr.querySelectorAll('input')) {
        const text = inp.value.trim();
        if (!inp.dataset.stage) w.t = typedValue(text);
        else if (inp.dataset.stage === 'macro') w.macro[inp.dataset.key] = typedValue(text);
        else if (text !== '') micro[inp.dataset.key] = typedValue(text);
      }
      if (Object.keys(micro).length) w.micro = micro;
      return w;
    });
    return { type: 'set_trajectory', relative: $('traj-relative').checked, waypoints };
  }

  async send() {
    for (const inp of this.body.querySelectorAll('[aria-invalid]')) inp.removeAttribute('aria-invalid');
    const n = this.body.children.length;
    const ack = await this.controls.command(this.message(), 'traj-msg', `trajectory of ${n} waypoint${n === 1 ? '' : 's'} sent`);
    if (!ack) this.markField();
  }

  /** Mark the input the server's error names (`waypoints[i].stage.key` or `waypoints[i].t`). */
  markField() {
    const text = $('traj-msg').textContent;
    const m = /waypoints\[(\d+)\](?:\.(macro|micro))?(?:\.(\w+))?/.exec(text);
    if (!m) return;
    const tr = this.body.children[Number(m[1])];
    if (!tr) return;
    let sel = m[2] ? `input[data-stage="${m[2]}"]` : 'input:not([data-stage])';
    if (m[2] && m[3]) sel += `[data-key="${m[3]}"]`;
    const inp = tr.querySelector(sel);
    if (inp) inp.setAttribute('aria-invalid', 'true');
  }
}
