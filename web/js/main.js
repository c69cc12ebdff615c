// Wiring: connection → state → views, plots, controls; the render loop; the header's numbers.
// URL options: ?ws=ws://host:port/ws (another server), ?rate=60 (subscribe at that rate).

import { Connection } from './connection.js';
import { SimState } from './state.js';
import { ErrorView, geometry, workspaceUse, fmtLength } from './draw.js';
import { OverviewView, CloseupView, planeGeometry } from './plane.js';
import { Plots } from './plots.js';
import { Controls } from './controls.js';
import { TrajectoryEditor } from './trajectory.js';
import { ControllerPicker } from './controller.js';
import { watchTheme, theme } from './theme.js';
import { notify, setupTabs, setupKeys, download, canvasPng } from './ui.js';
import { scenarioOf } from './export.js';
import { Rooms, roomUrl } from './rooms.js';
import { Replay } from './replay.js';
import { WorkspacePanel } from './workspace.js';
import { Camera, SpatialView, isSpatial, spatialCables } from './space.js';
import { genericFrame } from './bodies.js';

const $ = (id) => document.getElementById(id);
const query = new URLSearchParams(location.search);
const wsBase = query.get('ws') || `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`;
// ?room=ID: that room (the URL a person shares)
const wsUrl = roomUrl(wsBase, query.get('room'));
const wantRate = query.has('rate') ? Number(query.get('rate')) : null;

watchTheme();
const state = new SimState();
let controls = null;
let connState = { state: 'connecting' };
let lostAt = null;
let fastRate = false;   // subscribed at the top rate because the time scale is 0
let ready = false;      // the page below is set up (messages are handled only after that anyway)
// connect first: the handshake and the hello overlap the page's set-up below
const conn = new Connection(wsUrl, { onMessage, onStatus });
conn.start();
const views = {
  overview: new OverviewView($('view-overview')),
  closeup: new CloseupView($('view-closeup')),
  error: new ErrorView($('view-error')),
};
// the 3-D views of a spatial room share one camera
const camera = new Camera();
const space = {
  whole: new SpatialView($('view-space'), camera, 'whole'),
  close: new SpatialView($('view-space-close'), camera, 'close'),
};
let shownKind = null;   // 'dim2' or 'dim3': which views show
const plots = new Plots(state);

function onStatus(s) {
  connState = s;
  const el = $('conn-status');
  const det = $('conn-detail');
  el.dataset.state = s.state;
  if (s.state === 'connected') {
    el.textContent = 'connected';
    det.textContent = s.clientId !== undefined ? `client ${s.clientId}` : '';
    if (lostAt !== null && controls) controls.log('conn', `reconnected after ${((performance.now() - lostAt) / 1000).toFixed(1)} s`);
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
        notify(`Connection to the server lost${why}. Reconnecting by itself…`, 'error');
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
  if (ready) updateStats();
}

function subscribe(rate) {
  return conn.request({ type: 'subscribe', rate_hz: rate }).then(() => { state.rateHz = rate; });
}

function onMessage(msg) {
  switch (msg.type) {
    case 'hello':
      state.onHello(msg);
      showKind();
      showRobotTitle();
      controls.onHello(msg);
      controller.onHello(msg);
      // the room's clock decides the run controls at once, not at its first frame (a lock-step
      // room may send none before a step)
      lastEnabledKey = '';
      controls.setEnabled(conn.connected, null);
      rooms.onHello(msg);
      replay.onHello(msg);
      fastRate = false;
      if (wantRate && Number.isFinite(wantRate)) subscribe(wantRate).catch(() => {});
      break;
    case 'state':
      // a reply to a get_state is not part of the stream (a lock-step room's frame after a
      // step carries the step's id and is)
      if (msg._request && msg._request.type === 'get_state') break;
      state.onFrame(msg);
      followTimeScale(msg.time_scale);
      break;
    case 'event':
      state.onEvent(msg);
      controls.onEvent(msg);
      controller.onEvent(msg);
      break;
    case 'error':
      controls.onServerError(msg);
      break;
    case '_client_error':
      controls.onClientError(msg.message);
      break;
    default:
      break;   // ack, and unknown types (protocol version rule)
  }
}

/** At time scale 0 a run takes a few ticks: take frames at the top rate to see it. */
function followTimeScale(ts) {
  if (!state.hello || !conn.connected) return;
  const top = (state.hello.rates && state.hello.rates.max_hz) || 120;
  const normal = wantRate || (state.hello.rates && state.hello.rates.default_hz) || 30;
  if (ts === 0 && !fastRate) { fastRate = true; subscribe(top).catch(() => { fastRate = false; }); }
  else if (ts !== 0 && fastRate) { fastRate = false; subscribe(normal).catch(() => {}); }
}

controls = new Controls(conn, state);
const trajectory = new TrajectoryEditor(controls, state);
const controller = new ControllerPicker(controls, conn);
const rooms = new Rooms(conn, controls, wsBase);
const replay = new Replay(conn, controls, state, rooms);
const workspace = new WorkspacePanel(controls, rooms);

// ------------------------------------------------------------------ 2-D or 3-D
/** Show the views of the room's robot by its dim alone: 2-D views for a dim-2 robot, 3-D for dim 3. */
function showKind() {
  const kind = state.dim === 3 ? 'dim3' : 'dim2';
  trajectory.setup();
  if (kind === 'dim2') captions2d(state.hello.robot);
  if (kind === shownKind) return;
  shownKind = kind;
  const d3 = kind === 'dim3';
  for (const el of document.querySelectorAll('#views [data-spatial]')) el.hidden = !d3;
  for (const el of document.querySelectorAll('#views [data-planar]')) el.hidden = d3;
  // the phone's picker: keep a view that exists here selected
  const sel = document.querySelector('#view-picker [aria-selected="true"]');
  if (sel && sel.hidden) document.querySelector(`#view-picker [data-view="${d3 ? 'space' : 'overview'}"]`).click();
  $('gains-hint').textContent = d3
    ? 'One number for all six axes (along x, y, z, then about x, y, z, world frame) or six separated by commas. SI, angles per radian.'
    : 'One number for all three axes (x, y, angle) or three separated by commas. SI, angles per radian.';
}

/** The 2-D views' captions from the robot: the ground cables in the overview, the others in the
 *  close-up of body 0. */
function captions2d(robot) {
  const info = spatialCables(robot);
  const span = (list) => (list.length ? `${list[0].name}–${list[list.length - 1].name}` : 'none');
  const ground = info.filter((c, i) => robot.cables[i].anchor === 'ground');
  const inner = info.filter((c, i) => robot.cables[i].anchor !== 'ground');
  $('cap-overview').textContent = `ground winches, cables ${span(ground)}`;
  $('cap-closeup').textContent = `${robot.bodies[0].name} platform, cables ${span(inner)}`;
}

/** The header's subtitle and the resolver's wording name the paper only in a room of the
 *  paper's robot (a planar room with its params); other robots are named by their file. */
function showRobotTitle() {
  const h = state.hello, r = h && h.robot;
  const paper = !isSpatial(h);
  const bodies = r && Array.isArray(r.bodies) ? r.bodies.map((b) => b.name).join(', ') : '';
  const cables = r && Array.isArray(r.cables) ? r.cables.length : 0;
  document.querySelector('h1 .sub').textContent = paper ? 'macro–micro cable robot · Taghirad & Nahon 2008'
    : `cable robot · ${(r && r.name) || (h.scenario && h.scenario.name) || 'robot file'}: ${bodies} on ${cables} cables`;
  const pinv = document.querySelector('#resolver option[value="pinv"]');
  pinv.textContent = paper ? 'pinv (paper)' : 'pinv (pseudo-inverse)';
  $('resolver').title = paper ? "pinv: pseudo-inverse of J_t, the paper's choice; feasible: tensions kept within [τ_min, τ_max]"
    : 'pinv: pseudo-inverse of the wrench matrix, clipped to the tension limits; feasible: the tension LP within the limits';
}

function camButtons() {
  for (const b of document.querySelectorAll('[data-cam]')) if (b.dataset.cam !== 'fit') b.setAttribute('aria-pressed', String(camera.view === b.dataset.cam));
}
for (const b of document.querySelectorAll('[data-cam]')) {
  b.addEventListener('click', () => {
    if (b.dataset.cam === 'fit') { space.whole.setZoom(1); space.close.setZoom(1); } else camera.setView(b.dataset.cam);
  });
}
camera.listeners.push(camButtons);

// ------------------------------------------------------------------ header
function fmtSteps(n) { return typeof n === 'number' ? n.toLocaleString('en-US') : '–'; }
let lastEnabledKey = '';

function runState() {
  const f = state.latest;
  if (connState.state !== 'connected') return ['unknown', 'unknown (not connected)'];
  // before the room's first frame, what hello said (a lock-step room may send none until a step)
  if (f ? f.failed : state.failure) return ['failed', 'failed'];
  if (!f && !state.lockstep) return ['unknown', '–'];
  if (state.lockstep) return ['paused', state.pauseReason === 'end_of_run' ? 'ended (lock-step)' : 'lock-step: advances on step'];
  if (f.paused && state.pauseReason === 'end_of_run') return ['paused', 'ended (held at the end)'];
  return f.paused ? ['paused', 'paused'] : ['running', 'running'];
}

function updateStats() {
  const f = state.latest;
  $('fps').textContent = fps.toFixed(0);
  $('state-hz').textContent = state.frameRate().toFixed(1);
  const [run, runText] = runState();
  const rs = $('run-state');
  rs.textContent = runText;
  rs.dataset.state = run;
  const fail = state.failure;
  $('run-reason').textContent = run === 'failed' ? (fail && fail.message ? fail.message : 'reason not known (the server did not say)') : '';
  if (!f) {
    for (const id of ['sim-time', 'rtf', 'time-scale-current', 'solver-steps']) $(id).textContent = '–';
    return;
  }
  // the newest plotted time (the newest frame's, once the plots caught up), so header and plots agree
  $('sim-time').textContent = (plots.tShown !== null ? plots.tShown : f.t).toFixed(3);
  const live = connState.state === 'connected';
  $('rtf').textContent = live && typeof f.rtf === 'number' ? f.rtf.toFixed(2) : '–';
  $('time-scale-current').textContent = typeof f.time_scale === 'number' ? (f.time_scale === 0 ? '0 (max)' : String(f.time_scale)) : '–';
  $('solver-steps').textContent = fmtSteps(f.solver && f.solver.steps);
  $('skipped').textContent = f.skipped ? `(${f.skipped} skipped)` : '';
  const key = `${connState.state}|${f.paused}|${f.failed}`;
  if (key !== lastEnabledKey) { lastEnabledKey = key; controls.setEnabled(live, f); }
  controls.showGains(false);
  // chosen by the robot (its dim and its own points), not by the room's form: a dim-2 robot's
  // bodies near the edges of their workspaces (the paper's §2 bounds, draw.js), a dim-3 robot's
  // cables at their limits
  if (!(state.hello.robot && state.hello.robot.dim === 2)) { showWarnings(spatialWarnings(f)); return; }
  const warn = [];
  const g = genericFrame(state.hello, f);
  const geo = geometry(state.hello, g), use = workspaceUse(geo);
  const where = (b) => (b.carrier ? `its workspace on the ${b.carrier} platform` : 'the base circle');
  for (const b of geo.bodies) if (use[b.name] > 0.8) warn.push(`${b.name} platform at ${(100 * use[b.name]).toFixed(0)} % of ${where(b)}`);
  if (g && Array.isArray(g.bodies) && g.bodies[0] && g.bodies[0].p_des) {
    // where the trajectory asks the bodies to go (warned before they get there)
    const want = workspaceUse(geometry(state.hello, Object.assign({}, g, { bodies: g.bodies.map((b) => Object.assign({}, b, { p: b.p_des, q: b.q_des })) })));
    for (const b of geo.bodies)
      if (want[b.name] > 0.8 && !(use[b.name] > 0.8)) warn.push(`desired ${b.name} pose at ${(100 * want[b.name]).toFixed(0)} % of ${b.carrier ? 'its workspace' : 'the base circle'}`);
  }
  showWarnings(warn);
}

function showWarnings(warn) {
  const w = warn.length ? `⚠ ${warn.join('; ')}` : '';
  if ($('warnings').textContent !== w) $('warnings').textContent = w;
}

/** A robot's cables: at their tension limit, asked to push, slack, or no feasible tensions. */
function spatialWarnings(f) {
  const cab = f.cables;
  if (!cab || !Array.isArray(cab.tension)) return [];
  const info = spatialCables(state.hello.robot);
  const names = (flags) => info.filter((c, i) => flags && flags[i]).map((c) => c.name);
  const warn = [];
  const sat = names(cab.saturated), push = names(cab.push);
  if (sat.length) warn.push(`${sat.length === 1 ? 'cable' : 'cables'} ${sat.join(', ')} at the tension limit`);
  if (push.length) warn.push(`${push.length === 1 ? 'cable' : 'cables'} ${push.join(', ')} asked to push`);
  if (cab.infeasible) warn.push('no feasible tensions (the tension LP is infeasible)');
  const slack = info.filter((c, i) => (cab.catenary || []).some((e) => e.cable === i && e.slack)).map((c) => c.name);
  if (slack.length) warn.push(`${slack.length === 1 ? 'cable' : 'cables'} ${slack.join(', ')} slack (below the least tension of the curve)`);
  return warn;
}

// ------------------------------------------------------------------ render loop
let fpsFrames = 0, fpsSince = performance.now(), fps = 0;
let lastStats = 0, lastAria = 0;
const perf = { viewsMs: 0, plotMs: 0 };   // smoothed cost of drawing the views / a plot update

// keep the loop alive whatever breaks; say so once
function guard(fn) {
  try { fn(); } catch (e) {
    if (!guard.failed) { guard.failed = true; controls.onClientError(`drawing failed: ${e && e.message}`); console.warn(e); }
  }
}

function frame() {
  const now = performance.now();
  fpsFrames++;
  if (now - fpsSince >= 1000) { fps = (fpsFrames * 1000) / (now - fpsSince); fpsFrames = 0; fpsSince = now; }
  const st = state.sample();
  guard(() => {
    // a view hidden by the phone layout (or by the room's kind of robot) is not drawn
    if (state.dim === 3) {
      if (space.whole.canvas.offsetParent) space.whole.draw(state.hello, st);
      if (space.close.canvas.offsetParent) space.close.draw(state.hello, st);
    } else {
      if (views.overview.canvas.offsetParent) views.overview.draw(state.hello, st);
      if (views.closeup.canvas.offsetParent) views.closeup.draw(state.hello, st);
    }
    if (views.error.canvas.offsetParent) views.error.draw(state.hello, st, state.trail, state.runs);
  });
  const drawn = performance.now();
  perf.viewsMs = perf.viewsMs * 0.95 + (drawn - now) * 0.05;
  guard(() => {
    const replotted = plots.update(now);
    if (replotted) perf.plotMs = perf.plotMs * 0.9 + (performance.now() - drawn) * 0.1;
    // the header's time changes together with the plots, so the two always agree
    if (replotted || now - lastStats > 250) { lastStats = now; updateStats(); }
    if (now - lastAria > 1000) {
      lastAria = now;
      for (const v of [...Object.values(views), ...Object.values(space)]) if (v.summary && v.canvas.getAttribute('aria-label') !== v.summary) v.canvas.setAttribute('aria-label', v.summary);
    }
  });
  requestAnimationFrame(frame);
}

// ------------------------------------------------------------------ tabs, keys, export
setupTabs();
setupKeys({
  toggle: () => (state.latest && state.latest.paused ? $('btn-resume') : $('btn-pause')).click(),
  step: () => { if (state.latest && !state.latest.paused) $('btn-pause').click(); else $('btn-step').click(); },
  reset: () => $('btn-reset').click(),
  help: () => {
    const ul = $('help-scales');
    const items = state.dim === 3 ? [
      '3-D: the whole machine (ground winches, tethers, both platforms), fitted to the view; drag or the arrow keys orbit, the wheel, a pinch or +/− zoom, 0 fits again; Top, Front, Side and Iso set the camera of both 3-D views.',
      'Platforms: the same camera close to the two platforms: boxes around their cable points with their frames (x solid, y dashed, z dotted); dashed boxes are the desired poses.',
      `Tracking error: actual minus desired in the x-y plane (a top view), magnified: the edge of the view is ${fmtLength(views.error.range)} from the desired pose (+); the notes give the 3-D distance and the rotation angle.`,
    ] : [
      `Overview: every ground winch, within ${fmtLength(2 * Math.max(...planeGeometry(state.hello, state.latest).cables.filter((c) => c.ground).map((c) => Math.hypot(...c.A))))} across; the ${state.hello.robot.bodies[0].name} platform is the small ringed outline, the dashed box the close-up's window.`,
      `Close-up: ${fmtLength(2 * views.closeup.frameFor(state.hello, planeGeometry(state.hello, state.latest)).half)} around the ${state.hello.robot.bodies[0].name} platform: the cables between bodies and every body as the outline of its cable points; dashed outlines are the desired poses.`,
      `Tracking error: actual minus desired, magnified: the edge of the view is ${fmtLength(views.error.range)} from the desired pose (+); trails show the last 3 s.`,
    ];
    ul.textContent = '';
    for (const t of items) { const li = document.createElement('li'); li.textContent = t; ul.appendChild(li); }
  },
});
$('plot-window').addEventListener('change', (e) => plots.setWindow(Number(e.target.value)));

const stamp = () => (state.latest ? `t${state.latest.t.toFixed(2)}` : 'nostate');
// one listener for every PNG and CSV button, the plots made for a robot's further bodies too
document.addEventListener('click', async (e) => {
  const b = e.target instanceof Element ? e.target.closest('[data-png], [data-csv]') : null;
  if (!b) return;
  if (b.dataset.csv) { download(`mmsim-${b.dataset.csv}-${stamp()}.csv`, plots.csv(b.dataset.csv), 'text/csv'); return; }
  const id = b.dataset.png;
  const el = $(id);
  const key = Object.keys(plots.instances).find((k) => plots.instances[k].root.parentElement === el);
  const canvas = el.tagName === 'CANVAS' ? el : plots.instances[key].ctx.canvas;
  download(`mmsim-${id}-${stamp()}.png`, await canvasPng(canvas));
});
$('btn-export-csv').addEventListener('click', () => download(`mmsim-plots-${stamp()}.csv`, plots.csvAll(), 'text/csv'));
$('btn-export-scenario').addEventListener('click', async () => {
  if (!state.hello) { notify('no scenario yet: not connected', 'error'); return; }
  let sc;
  try {
    // the server's own scenario file of the room, everything in force (get_scenario)
    const r = await conn.request({ type: 'get_scenario' });
    sc = Object.assign({ name: r.scenario.name, description: `exported by the mmsim viewer from room ${r.room} at t = ${r.t.toFixed(3)} s: the scenario as the room runs it, with the gains, resolver, trajectory and disturbances in force` }, r.scenario);
  } catch (e) {
    // a server from before get_scenario: built from its hello (without the scenario's own disturbances)
    if (!(e.server && e.server.code === 'bad_type') || state.spatial) { notify(`scenario export: ${e.server ? e.server.message : e.message}`, 'error'); return; }
    sc = scenarioOf(state, rooms.knownScenario());
  }
  download(`${sc.name || 'scenario'}.json`, JSON.stringify(sc, null, 2) + '\n', 'application/json');
});

ready = true;
updateStats();
requestAnimationFrame(frame);

// Test and console hook: everything here is read-only use of the real frames.
window.__mmsim = {
  conn, state, views, space, camera, controls, trajectory, controller, rooms, replay, workspace, theme, geometry, workspaceUse,
  get history() { return state.history; },
  get plots() { return plots.instances; },   // replaced when a room of the other kind is joined
  plotter: plots,
  get fps() { return fps; },
  perf,
  wsUrl,
};
