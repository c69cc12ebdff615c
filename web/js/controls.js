// The person's controls: run control, disturbances, gains, and the event log. Values are sent
// to the server as typed (connection.typedValue): the server validates them and its error
// message is shown in words, never a local guess, in one place: the message line of the form
// that sent the command. Errors with no form are transient notices (ui.js).

import { typedValue, typedNumber } from './connection.js';
import { notify } from './ui.js';
import { controllerText } from './controller.js';

const LOG_MAX = 120;

const $ = (id) => document.getElementById(id);

export function fmtGainValue(v) {
  if (typeof v !== 'number' || !Number.isFinite(v)) return String(v);
  if (v !== 0 && (Math.abs(v) >= 1e4 || Math.abs(v) < 1e-3)) {
    return v.toExponential().replace('e+', 'e');
  }
  return String(+v.toPrecision(6));
}
export function fmtGainArray(a, sep = ', ') {
  if (!Array.isArray(a)) return '–';
  if (a.length >= 3 && a.every((v) => v === a[0])) return fmtGainValue(a[0]);
  return a.map(fmtGainValue).join(sep);
}
function fmtVec(a, unit) {
  if (!Array.isArray(a)) return '–';
  return `[${a.map((v) => (typeof v === 'number' ? +v.toPrecision(4) : v)).join(', ')}]${unit ? ' ' + unit : ''}`;
}
function fmtT(t) { return typeof t === 'number' && Number.isFinite(t) ? t.toFixed(2) : '?'; }

// which gain inputs the person typed into (kept while the server's gains come in)
const cleanForms = () => ({ macro: { kp: false, kd: false }, micro: { kp: false, kd: false }, body: { kp: false, kd: false } });
/** The robot's body names, in its order (the paper's macro and micro before robots were sent). */
const bodyNames = (h) => (h && h.robot && Array.isArray(h.robot.bodies) ? h.robot.bodies.map((b) => b.name) : ['macro', 'micro']);

const REASONS = {
  command: 'by command', solver_failed: 'the solver failed', end_of_run: 'end of the run',
  reset: 'after reset', gains_changed: 'after a gain change',
};

const KIND_HINT = {
  step: 'constant force F = magnitude along direction, from now on (duration 0 = forever).',
  pulse: 'force F during duration (must be > 0).',
  ramp: 'force rising from 0 to F over duration (> 0), then held.',
  sine: 'F · sin(2π f t); magnitude = amplitude, f = frequency (duration 0 = forever).',
  gust: 'random wind: mean = magnitude along direction, σ per axis (x, y), f_c 0.1 Hz.',
};

export class Controls {
  constructor(conn, state) {
    this.conn = conn;
    this.state = state;
    this.clientId = null;
    this.dirty = cleanForms();
    this.lastGains = null;
    this.bind();
    this.onKindChange();
    this.setEnabled(false, null);
  }

  // ---------------------------------------------------------------- wiring
  bind() {
    $('btn-pause').addEventListener('click', () => this.command({ type: 'pause' }, 'run-msg', 'paused'));
    $('btn-resume').addEventListener('click', () => this.command({ type: 'resume' }, 'run-msg', 'resumed'));
    $('btn-reset').addEventListener('click', () => this.command({ type: 'reset' }, 'run-msg', 'reset'));
    $('step-form').addEventListener('submit', (e) => {
      e.preventDefault();
      this.command({ type: 'step', dt: typedValue($('step-dt').value) }, 'run-msg', 'stepped');
    });
    $('time-scale-form').addEventListener('submit', (e) => {
      e.preventDefault();
      this.command({ type: 'set_time_scale', time_scale: typedValue($('time-scale').value) }, 'run-msg', 'time scale set');
    });
    $('resolver-form').addEventListener('submit', (e) => {
      e.preventDefault();
      this.command({ type: 'set_resolver', resolver: $('resolver').value }, 'run-msg', 'resolver set');
    });
    $('dist-kind').addEventListener('change', () => this.onKindChange());
    $('dist-form').addEventListener('submit', (e) => { e.preventDefault(); this.inject(); });
    $('btn-clear').addEventListener('click', () => this.command({ type: 'clear_disturbances' }, 'dist-msg', 'disturbances cleared'));
    // the forms of bodies 0 and 1 (stages macro, micro) and of any further body, picked by name
    $('gain-body').addEventListener('change', () => { this.dirty.body = { kp: false, kd: false }; this.showGains(true); });
    for (const stage of ['macro', 'micro', 'body']) {
      $(`gain-form-${stage}`).addEventListener('submit', (e) => { e.preventDefault(); this.applyGains(stage); });
      for (const k of ['kp', 'kd']) {
        $(`gain-${stage}-${k}`).addEventListener('input', () => { this.dirty[stage][k] = true; });
      }
    }
  }

  onKindChange() {
    const kind = $('dist-kind').value;
    for (const el of document.querySelectorAll('#dist-form .kind-sine')) el.classList.toggle('hidden', kind !== 'sine');
    for (const el of document.querySelectorAll('#dist-form .kind-gust')) el.classList.toggle('hidden', kind !== 'gust');
    $('dist-hint').textContent = KIND_HINT[kind] || '';
    const dur = $('dist-duration');
    if ((kind === 'pulse' || kind === 'ramp') && dur.value.trim() === '0') dur.value = '1';
  }

  setEnabled(connected, latest) {
    const paused = !!(latest && latest.paused);
    const failed = !!(latest && latest.failed);
    for (const el of document.querySelectorAll('#controls button:not(#panel-room button)')) el.disabled = !connected;   // the room panel: rooms.js
    if (connected && this.state.lockstep) {
      // a lock-step room advances only with step; pause, resume and time scale do not apply
      for (const id of ['btn-pause', 'btn-resume', 'btn-time-scale']) $(id).disabled = true;
      $('btn-step').disabled = failed;
    } else if (connected) {
      $('btn-pause').disabled = paused;
      $('btn-resume').disabled = !paused || failed;
      $('btn-step').disabled = !paused || failed;
    }
  }

  // ---------------------------------------------------------------- commands
  /** Send a command; on ack show `okText` in the form's message line, on error the server's
   *  words there (or, for a command without a form, as a notice). */
  async command(msg, msgId, okText) {
    const out = msgId ? $(msgId) : null;
    if (out) { out.className = 'form-msg'; out.textContent = `sending ${msg.type}…`; }
    try {
      const ack = await this.conn.request(msg);
      if (out) { out.className = 'form-msg ok'; out.textContent = `${okText} (acknowledged at t = ${fmtT(ack.t)} s)`; }
      else notify(`${okText} (t = ${fmtT(ack.t)} s)`, 'ok');
      return ack;
    } catch (err) {
      const text = err.server ? this.errorText(err.server) : `${msg.type} not sent: ${err.message}`;
      if (out) { out.className = 'form-msg bad'; out.textContent = text; } else notify(text, 'error');
      return null;
    }
  }

  errorText(e) {
    return e.field && !e.message.startsWith(e.field) ? `${e.field}: ${e.message}` : e.message;
  }

  inject() {
    const kind = $('dist-kind').value;
    const target = $('dist-target').value;
    const mag = typedValue($('dist-magnitude').value);
    const dirText = $('dist-direction').value;
    const dir = typedNumber(typedValue(dirText));
    const torque = typedValue($('dist-torque').value);
    const out = $('dist-msg');
    if (!Number.isFinite(dir)) {
      // the direction is the page's own input (the protocol wants F components), so this one
      // check is local: there is nothing the server could be told
      out.className = 'form-msg bad';
      out.textContent = `direction: "${dirText}" is not a number of degrees`;
      return;
    }
    let vec;
    const m = typedNumber(mag);
    if (Number.isFinite(m)) {
      const c = Math.cos(dir * Math.PI / 180), s = Math.sin(dir * Math.PI / 180);
      const fx = Math.abs(c) < 1e-12 ? 0 : m * c, fy = Math.abs(s) < 1e-12 ? 0 : m * s;
      // keep the typed token when the direction leaves it unchanged (so 1e999 reaches the server)
      vec = [dir === 0 ? mag : +fx.toPrecision(12), dir === 90 ? mag : +fy.toPrecision(12)];
    } else {
      vec = [mag, 0];   // not a number: let the server say so
    }
    const msg = { type: 'disturbance', target, kind };
    // a 3-D robot takes the full wrench [fx, fy, fz, mx, my, mz]; the others [fx, fy, tau]
    const full = this.full();
    const mxy = $('dist-mxy').value.split(/[\s,;]+/).filter((x) => x !== '').map(typedValue);
    const F = full ? [vec[0], vec[1], typedValue($('dist-fz').value), mxy[0] ?? 0, mxy[1] ?? 0, torque] : [vec[0], vec[1], torque];
    if (kind === 'gust') {
      const sg = typedValue($('dist-sigma').value);
      msg.mean = F;
      msg.sigma = full ? [sg, sg, 0, 0, 0, 0] : [sg, sg, 0];
    } else {
      msg.F = F;
    }
    if (kind === 'sine') msg.freq_hz = typedValue($('dist-freq').value);
    const dur = $('dist-duration').value.trim();
    if (dur !== '') msg.duration = typedValue(dur);
    const delay = $('dist-delay').value.trim();
    if (delay !== '' && delay !== '0') msg.delay = typedValue(delay);
    this.command(msg, 'dist-msg', `${kind} on ${target} added`);
  }

  /** A room of a dim-3 robot: disturbances are full wrenches. */
  full() { return !!(this.state.hello && this.state.hello.robot && this.state.hello.robot.dim === 3); }

  /** The disturbance panel for the room's robot: a target per body by name (in 2-D bodies 0 and
   *  1 with the paper's F_D, F_d), the wrench's inputs of its dim. */
  distForm(h) {
    const sel = $('dist-target'), was = sel.value;
    const bodies = bodyNames(h);
    const paperName = ['F_D', 'F_d'];
    const opts = bodies.map((n, j) => [n, !this.full() && j < 2 ? `${n} (${paperName[j]})` : n]);
    sel.replaceChildren(...opts.map(([v, t]) => { const o = document.createElement('option'); o.value = v; o.textContent = t; return o; }));
    if (opts.some(([v]) => v === was)) sel.value = was;
    for (const el of document.querySelectorAll('#dist-form .dim3')) el.classList.toggle('hidden', !this.full());
    $('dist-torque-label').textContent = this.full() ? 'moment z' : 'torque';
  }

  /** How many gains a body takes in this room: the hello's (3 of a planar stage; 6 of a robot
   *  file's body, in 2-D with the out-of-plane ones 0). */
  gainCount() {
    const g = this.state.hello && this.state.hello.gains, s = g && (g.macro || Object.values(g)[0]);
    return s && Array.isArray(s.kp) ? s.kp.length : 3;
  }

  /** A dim-2 robot whose room takes 6 gains a body: x, y and the angle are typed and shown. */
  plane() { return !!(this.state.hello && this.state.hello.robot && this.state.hello.robot.dim === 2 && this.gainCount() === 6); }

  /** Gains as shown: a dim-2 robot's x, y and angle (its 6 with the out-of-plane ones 0). */
  shown(a) { return this.plane() && Array.isArray(a) && a.length === 6 ? [a[0], a[1], a[5]] : a; }

  /** The key of the gains a form edits: the stage, or the body picked in the third form. */
  gainKey(form) { return form === 'body' ? $('gain-body').value : form; }

  applyGains(stage) {
    const key = this.gainKey(stage);
    const cur = this.state.gains && this.state.gains[key];
    const parse = (k) => {
      const text = $(`gain-${stage}-${k}`).value.trim();
      if (text === '' && cur) return cur[k];
      const toks = text.split(/[\s,;]+/).filter((x) => x !== '').map(typedValue);
      // one number: every axis (as many as the room takes); a dim-2 robot's room of 6 gains takes
      // the out-of-plane ones 0 (x, y, 0, 0, 0, angle)
      if (this.plane()) {
        if (toks.length === 1) return [toks[0], toks[0], 0, 0, 0, toks[0]];
        if (toks.length === 3) return [toks[0], toks[1], 0, 0, 0, toks[2]];
      }
      return toks.length === 1 ? new Array(this.gainCount()).fill(toks[0]) : toks;
    };
    const msg = stage === 'body' ? { type: 'set_gains', body: key, kp: parse('kp'), kd: parse('kd') } : { type: 'set_gains', stage, kp: parse('kp'), kd: parse('kd') };
    this.command(msg, `gain-${stage}-msg`, `${key} gains applied`).then((ack) => {
      if (ack) { this.dirty[stage].kp = false; this.dirty[stage].kd = false; this.showGains(true); }
    });
  }

  // ---------------------------------------------------------------- server → person
  onHello(h) {
    this.clientId = h.client_id;
    $('scenario-name').textContent = h.scenario && h.scenario.name ? h.scenario.name : '–';
    this.dirty = cleanForms();
    this.gainForms(h);
    this.showGains(true);
    // messages about commands to the previous connection no longer apply
    for (const id of ['run-msg', 'dist-msg', 'gain-macro-msg', 'gain-micro-msg', 'gain-body-msg', 'traj-msg']) { $(id).textContent = ''; $(id).className = 'form-msg'; }
    if (typeof h.time_scale === 'number' && document.activeElement !== $('time-scale')) $('time-scale').value = String(h.time_scale);
    if (h.resolver) $('resolver').value = h.resolver;
    this.distForm(h);
    const lim = h.limits || {};
    const hints = [];
    if (lim.force_limit) hints.push(`force components up to ${lim.force_limit} N`);
    if (lim.max_disturbances) hints.push(`at most ${lim.max_disturbances} disturbances`);
    $('dist-magnitude').title = hints.join(', ');
    if (lim.gain_max) for (const el of document.querySelectorAll('.gain-form input')) el.title = `0 … ${fmtGainValue(lim.gain_max)}`;
    this.log('conn', `connected to ${h.server || 'mmsim'} (${h.protocol}) as client ${h.client_id}; scenario "${h.scenario && h.scenario.name}", t = ${fmtT(h.t)} s${h.paused ? ', paused' : ''}${h.failed ? ', solver failed' : ''}`, h.t);
  }

  /** A gain form per body: bodies 0 and 1 named as the robot names them, the others by a picker. */
  gainForms(h) {
    const bodies = bodyNames(h);
    $('gain-macro-name').textContent = bodies[0] || 'macro';
    $('gain-micro-name').textContent = bodies[1] || 'micro';
    const sel = $('gain-body'), was = sel.value, more = bodies.slice(2);
    sel.replaceChildren(...more.map((n) => { const o = document.createElement('option'); o.value = n; o.textContent = n; return o; }));
    if (more.includes(was)) sel.value = was;
    $('gain-form-body').hidden = more.length === 0;
  }

  showGains(force) {
    const g = this.state.gains;
    if (!g) return;
    const key = `${JSON.stringify(g)}|${$('gain-body').value}`;
    if (!force && key === this.lastGains) return;
    this.lastGains = key;
    for (const stage of ['macro', 'micro', 'body']) {
      const s = g[this.gainKey(stage)];
      if (!s) continue;
      const P = stage === 'macro' ? 'K_P' : 'k_p', D = stage === 'macro' ? 'K_D' : 'k_d';
      $(`gain-${stage}-current`).textContent = `${P} = ${fmtGainArray(this.shown(s.kp))} · ${D} = ${fmtGainArray(this.shown(s.kd))}`;
      for (const k of ['kp', 'kd']) {
        const el = $(`gain-${stage}-${k}`);
        // the field: six gains of a spatial body without the spaces, so that they fit it
        if (!this.dirty[stage][k] && document.activeElement !== el) el.value = fmtGainArray(this.shown(s[k]), ',');
      }
    }
  }

  who(source) {
    if (source === 0) return 'server';
    if (source === this.clientId) return 'you';
    return `client ${source}`;
  }

  onEvent(ev) {
    const by = ev.source !== undefined ? ` — ${this.who(ev.source)}` : '';
    let text;
    switch (ev.event) {
      case 'disturbance_added': {
        const d = ev.disturbance || {};
        const f = d.F ? `F = ${fmtVec(d.F, 'N')}` : d.mean ? `mean ${fmtVec(d.mean, 'N')}, σ ${fmtVec(d.sigma, 'N')}`
          : d.velocity ? `wind ${fmtVec(d.velocity, 'm/s')}, σ ${fmtVec(d.sigma, 'm/s')}` : '';
        const dur = d.duration > 0 ? `for ${d.duration} s` : 'no end';
        text = `disturbance added: ${d.kind} on ${d.target}, ${f}, from t = ${fmtT(d.start)} s, ${dur}`;
        break;
      }
      case 'disturbance_started': text = `disturbance ${ev.index} (${ev.kind} on ${ev.target}) started`; break;
      case 'disturbance_ended': text = `disturbance ${ev.index} (${ev.kind} on ${ev.target}) ended`; break;
      case 'disturbances_cleared': text = 'all disturbances cleared'; break;
      case 'gains_changed': {
        const P = ev.stage === 'macro' ? 'K_P' : 'k_p', D = ev.stage === 'macro' ? 'K_D' : 'k_d';
        text = `${ev.stage || ev.body} gains: ${P} = ${fmtGainArray(this.shown(ev.kp))}, ${D} = ${fmtGainArray(this.shown(ev.kd))}`;
        break;
      }
      case 'paused': text = `paused (${REASONS[ev.reason] || ev.reason})`; break;
      case 'resumed': text = `resumed (${REASONS[ev.reason] || ev.reason})`; break;
      case 'reset':
        text = `reset (${REASONS[ev.reason] || ev.reason})`;
        // what the forms said was applied is undone: say so instead of "applied"
        for (const id of ['dist-msg', 'gain-macro-msg', 'gain-micro-msg', 'gain-body-msg', 'traj-msg']) {
          if ($(id).classList.contains('ok')) { $(id).className = 'form-msg'; $(id).textContent = `reset at t = ${fmtT(ev.t)} s: the scenario's own values are back`; }
        }
        break;
      case 'stepped': text = `stepped ${ev.dt} s`; break;
      case 'time_scale_changed':
        text = `time scale ${ev.time_scale}${ev.time_scale === 0 ? ' (as fast as possible)' : ''}`;
        if (document.activeElement !== $('time-scale')) $('time-scale').value = String(ev.time_scale);
        break;
      case 'trajectory_changed': {
        const w = ev.waypoints || [];
        text = `new trajectory: ${w.length} waypoint${w.length === 1 ? '' : 's'}${w.length ? `, t = ${fmtT(w[0].t)} … ${fmtT(w[w.length - 1].t)} s` : ''}`;
        break;
      }
      case 'resolver_changed':
        text = `tension resolver: ${ev.resolver}`;
        if (document.activeElement !== $('resolver')) $('resolver').value = ev.resolver;
        break;
      case 'controller_changed': text = `control law: ${controllerText(ev.controller)}`; break;
      case 'end_of_run':
        text = ev.behaviour === 'restart'
          ? `end of run ${ev.lap}: restarted from t = 0 keeping the gains, resolver and trajectory in force (reset goes back to the scenario's)`
          : `end of run ${ev.lap}: held at the end (resume goes on, reset starts over)`;
        break;
      case 'room_closing': text = `room ${ev.room} closing (${ev.reason})`; break;
      case 'solver_error':
        text = `solver error: ${ev.message}`;
        break;
      default: {
        const rest = Object.assign({}, ev);
        for (const k of ['type', 'event', 't', 'source']) delete rest[k];
        text = `${ev.event} ${JSON.stringify(rest)}`;
      }
    }
    this.log(ev.event === 'solver_error' ? 'error' : 'event', text + by, ev.t);
    if (ev.event === 'gains_changed') this.showGains(false);
  }

  /** A server error that answers no request of ours (a reply to a request was shown by the
   *  form that sent it): a notice. */
  onServerError(msg) {
    if (msg._request) return;
    notify(`The server reported: ${this.errorText(msg)}${msg.code ? ` (${msg.code})` : ''}`, 'error');
  }

  onClientError(message) {
    notify(message, 'error');
  }

  log(kind, text, t, title) {
    const ol = $('event-log');
    const clock = new Date().toLocaleTimeString([], { hour12: false });
    const stamp = typeof t === 'number' ? `${clock} t=${fmtT(t)}` : clock;
    // the same line again (e.g. a run restarting many times a second): count it
    const top = ol.firstElementChild;
    if (top && top.dataset.kind === kind && top.dataset.text === text) {
      const n = Number(top.dataset.count || 1) + 1;
      top.dataset.count = String(n);
      top.querySelector('.time').textContent = stamp + ' ';
      top.querySelector('.count').textContent = ` ×${n}`;
      return;
    }
    const li = document.createElement('li');
    li.dataset.kind = kind;
    li.dataset.text = text;
    const time = document.createElement('span');
    time.className = 'time';
    time.textContent = stamp + ' ';
    li.appendChild(time);
    li.appendChild(document.createTextNode(text));
    const count = document.createElement('span');
    count.className = 'count';
    li.appendChild(count);
    if (title) li.title = title;
    ol.insertBefore(li, ol.firstChild);
    while (ol.children.length > LOG_MAX) ol.removeChild(ol.lastChild);
  }
}
