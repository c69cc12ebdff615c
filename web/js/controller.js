// The control-law picker (issue 23): pd, pd_ff or ctc (with ω_n and ζ), and the cable model of
// the tension distribution (rigid or the robot's own cables), sent with set_controller as
// typed. The server decides: a planar room (the paper's model) refuses every law but its pd and
// says so in the form's message line. The law in force is read from the room's scenario when a
// room is joined (get_scenario) and follows every controller_changed event, whoever sent it.

import { typedValue } from './connection.js';

const $ = (id) => document.getElementById(id);

/** The law as one line: "ctc (ω_n 20, ζ 1), cables robot". */
export function controllerText(c) {
  if (!c || typeof c !== 'object') return '–';
  const list = (v) => (Array.isArray(v) ? `[${v.join(', ')}]` : typeof v === 'object' && v ? JSON.stringify(v) : String(v));
  const parts = [];
  if (c.omega_n !== undefined) parts.push(`ω_n ${list(c.omega_n)}`);
  if (c.zeta !== undefined) parts.push(`ζ ${list(c.zeta)}`);
  return `${c.law || 'pd'}${parts.length ? ` (${parts.join(', ')})` : ''}, cables ${c.cable_model || 'rigid'}`;
}

/** A typed ω_n or ζ: one number, or numbers separated by commas (one per axis). */
function typedList(text) {
  const s = String(text).trim();
  return s.includes(',') ? s.split(',').map((p) => typedValue(p)) : typedValue(s);
}

export class ControllerPicker {
  constructor(controls, conn) {
    this.controls = controls;
    this.conn = conn;
    this.inForce = null;
    $('ctl-law').addEventListener('change', () => this.showGainInputs());
    $('ctl-form').addEventListener('submit', (e) => { e.preventDefault(); this.send(); });
    this.showGainInputs();
  }

  showGainInputs() {
    const ctc = $('ctl-law').value === 'ctc';
    for (const id of ['ctl-omega', 'ctl-zeta']) $(id).disabled = !ctc;
  }

  message() {
    const c = { law: $('ctl-law').value, cable_model: $('ctl-cables').value };
    if (c.law === 'ctc') {
      c.omega_n = typedList($('ctl-omega').value);
      c.zeta = typedList($('ctl-zeta').value);
    }
    return { type: 'set_controller', controller: c };
  }

  send() {
    const msg = this.message();
    return this.controls.command(msg, 'ctl-msg', `law ${msg.controller.law} set`);
  }

  show(c) {
    this.inForce = c;
    $('ctl-now').textContent = `law in force: ${controllerText(c)}`;
    if (document.activeElement !== $('ctl-law')) $('ctl-law').value = c.law || 'pd';
    if (document.activeElement !== $('ctl-cables')) $('ctl-cables').value = c.cable_model || 'rigid';
    const one = (v) => (Array.isArray(v) ? v.join(', ') : typeof v === 'number' ? String(v) : null);
    if (c.omega_n !== undefined && one(c.omega_n) !== null) $('ctl-omega').value = one(c.omega_n);
    if (c.zeta !== undefined && one(c.zeta) !== null) $('ctl-zeta').value = one(c.zeta);
    this.showGainInputs();
  }

  /** A new room: its scenario's law (no "controller" in the file: pd on rigid cables). */
  onHello() {
    $('ctl-msg').textContent = '';
    $('ctl-msg').className = 'form-msg';
    return this.refresh();
  }

  async refresh() {
    $('ctl-now').textContent = 'law in force: …';
    try {
      const r = await this.conn.request({ type: 'get_scenario' });
      this.show((r.scenario && r.scenario.controller) || { law: 'pd', cable_model: 'rigid' });
    } catch {
      $('ctl-now').textContent = 'law in force: unknown (the server gave no scenario)';
    }
  }

  /** controller_changed sets the law; reset goes back to the scenario's (it sends no event). */
  onEvent(ev) {
    if (ev.event === 'controller_changed') this.show(ev.controller || {});
    else if (ev.event === 'reset') this.refresh();
  }
}
