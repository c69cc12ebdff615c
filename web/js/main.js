// Wiring: connection → state → views, plots, controls; the render loop.
// URL options: ?ws=ws://host:port/ws (another server), ?rate=60 (subscribe at that rate).

import { Connection } from './connection.js';
import { SimState } from './state.js';
import { OverviewView, CloseupView, ErrorView } from './draw.js';
import { Plots } from './plots.js';
import { Controls } from './controls.js';

const $ = (id) => document.getElementById(id);
const query = new URLSearchParams(location.search);
const wsUrl = query.get('ws') || `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`;
const wantRate = query.has('rate') ? Number(query.get('rate')) : null;

const state = new SimState();
const views = {
  overview: new OverviewView($('view-overview')),
  closeup: new CloseupView($('view-closeup')),
  error: new ErrorView($('view-error')),
};
const plots = new Plots(state.history);

let controls = null;
let connState = { state: 'connecting' };
let lostAt = null;

function onStatus(s) {
  connState = s;
  const el = $('conn-status');
  const det = $('conn-detail');
  el.dataset.state = s.state;
  if (s.state === 'connected') {
    el.textContent = 'connected';
    det.textContent = s.clientId !== undefined ? `client ${s.clientId}` : '';
    if (lostAt !== null && controls) {
      controls.log('conn', `reconnected after ${((performance.now() - lostAt) / 1000).toFixed(1)} s`);
      controls.hideBanner('conn');
    }
    lostAt = null;
  } else if (s.state === 'reconnecting') {
    el.textContent = 'reconnecting…';
    if (s.opening) det.textContent = `attempt ${s.attempt}`;
    else det.textContent = `attempt ${s.attempt}, next in ${(s.delayMs / 1000).toFixed(2)} s${s.code ? ` (closed ${s.code})` : ''}`;
    if (lostAt === null && !s.opening) {
      lostAt = performance.now();
      if (controls) {
        const why = s.reason ? `: ${s.reason}` : s.code ? ` (close code ${s.code})` : '';
        controls.log('conn', `connection lost${why}; reconnecting by itself`);
        controls.showBanner(`Connection to the server lost${why}. Reconnecting by itself…`, 'conn');
      }
    }
  } else if (s.state === 'connecting') {
    el.textContent = 'connecting…';
    det.textContent = '';
  } else {
    el.textContent = s.state;
    det.textContent = '';
  }
  if (controls) controls.setEnabled(s.state === 'connected', state.latest);
}

function onMessage(msg) {
  switch (msg.type) {
    case 'hello':
      state.onHello(msg);
      controls.onHello(msg);
      if (wantRate && Number.isFinite(wantRate)) {
        conn.request({ type: 'subscribe', rate_hz: wantRate }).then(() => { state.rateHz = wantRate; }).catch(() => {});
      }
      break;
    case 'state':
      if (msg.id !== undefined) break;   // reply to a get_state of ours: not part of the stream
      state.onFrame(msg);
      break;
    case 'event':
      state.onEvent(msg);
      controls.onEvent(msg);
      break;
    case 'error':
      controls.onServerError(msg);
      break;
    case 'ack':
      break;
    case '_client_error':
      controls.onClientError(msg.message);
      break;
    default:
      break;   // unknown types are ignored (protocol version rule)
  }
}

const conn = new Connection(wsUrl, { onMessage, onStatus });
controls = new Controls(conn, state);

// ------------------------------------------------------------------ render loop
let fpsFrames = 0, fpsSince = performance.now(), fps = 0;
let lastStats = 0;
let lastEnabledKey = '';
const perf = { viewsMs: 0, plotMs: 0 };   // smoothed cost of drawing the views / a plot update

function fmtSteps(n) { return typeof n === 'number' ? n.toLocaleString('en-US') : '–'; }

function updateStats(now) {
  const f = state.latest;
  $('fps').textContent = fps.toFixed(0);
  $('state-hz').textContent = state.frameRate().toFixed(1);
  if (!f) {
    for (const id of ['sim-time', 'rtf', 'time-scale-current', 'solver-steps', 'run-state']) $(id).textContent = '–';
    return;
  }
  $('sim-time').textContent = f.t.toFixed(3);
  $('rtf').textContent = typeof f.rtf === 'number' ? f.rtf.toFixed(2) : '–';
  $('time-scale-current').textContent = typeof f.time_scale === 'number' ? (f.time_scale === 0 ? '0 (max)' : String(f.time_scale)) : '–';
  $('solver-steps').textContent = fmtSteps(f.solver && f.solver.steps);
  $('skipped').textContent = f.skipped ? `(${f.skipped} skipped)` : '';
  const rs = $('run-state');
  const run = f.failed ? 'failed' : f.paused ? 'paused' : 'running';
  rs.textContent = run;
  rs.dataset.state = run;
  const key = `${connState.state}|${f.paused}|${f.failed}`;
  if (key !== lastEnabledKey) { lastEnabledKey = key; controls.setEnabled(connState.state === 'connected', f); }
  controls.showGains(false);
}

function frame() {
  const now = performance.now();
  fpsFrames++;
  if (now - fpsSince >= 1000) { fps = (fpsFrames * 1000) / (now - fpsSince); fpsFrames = 0; fpsSince = now; }
  const st = state.sample();
  try {
    views.overview.draw(state.hello, st);
    views.closeup.draw(state.hello, st);
    views.error.draw(state.hello, st, state.trail);
    const drawn = performance.now();
    if (plots.update(now)) perf.plotMs = perf.plotMs * 0.9 + (performance.now() - drawn) * 0.1;
    perf.viewsMs = perf.viewsMs * 0.95 + (drawn - now) * 0.05;
    if (now - lastStats > 100) { lastStats = now; updateStats(now); }
  } catch (e) {
    // keep the loop alive; show what broke once
    if (!frame.failed) { frame.failed = true; controls.onClientError(`drawing failed: ${e && e.message}`); console.warn(e); }
  }
  requestAnimationFrame(frame);
}

conn.start();
requestAnimationFrame(frame);

// Test and console hook: everything here is read-only use of the real frames.
window.__mmsim = {
  conn, state, views, controls,
  get history() { return state.history; },
  plots: plots.instances,
  get fps() { return fps; },
  perf,
  wsUrl,
};
