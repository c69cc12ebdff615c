// Browser tests of the mmsim viewer against the REAL server (tests/run-web.sh starts it).
//   node tests/web/viewer.test.mjs http://127.0.0.1:PORT/
// Environment (set by tests/run-web.sh): MMSIM_BIN, MMSIM_SERVER_ARGS_JSON (the server's
// arguments without --port), MMSIM_PIDFILE (pid of the running server; rewritten when this test
// restarts it), MMSIM_SERVER_LOG,
// MMSIM_PAPER_SCENARIO (the scenario of the restarted server), MMSIM_SCREENSHOT (if set, the
// dashboard screenshot is written there: `make screenshot`).
// Every wait is bounded; one line PASS/FAIL per test, a summary line, exit 1 on any failure.
// dashboard.mjs and layout.mjs hold the dashboard's further checks, harness.mjs the helpers.

import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { results, SLACK, sleep, test, assert, waitFor, watchPage, text, replyTo, pixelCounts } from './harness.mjs';
import { dashboardTests } from './dashboard.mjs';
import { layoutTests } from './layout.mjs';
import { roomsTests } from './rooms.mjs';
import { spatialUnitTests, spatialRoomTests } from './spatial.mjs';
import { planeUnitTests } from './plane.mjs';
import { bodyPanelTests } from './bodies.mjs';
import { workspaceTests } from './workspace.mjs';
import { controllerTests } from './controller.mjs';
import { plotRangeTests } from './plotrange.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../..');
const { chromium } = await import(path.join(root, 'web/node_modules/playwright-core/index.mjs'));

const URL_ = process.argv[2];
if (!URL_ || !/^http:\/\/[^/]+\/$/.test(URL_)) {
  console.error('usage: node tests/web/viewer.test.mjs http://HOST:PORT/');
  process.exit(2);
}
const PORT = Number(new URL(URL_).port);
const BIN = process.env.MMSIM_BIN || '';
const SERVER_ARGS = process.env.MMSIM_SERVER_ARGS_JSON ? JSON.parse(process.env.MMSIM_SERVER_ARGS_JSON) : null;
const PIDFILE = process.env.MMSIM_PIDFILE || '';
const SERVER_LOG = process.env.MMSIM_SERVER_LOG || '';
const SCREENSHOT = process.env.MMSIM_SCREENSHOT || '';
const PAPER = process.env.MMSIM_PAPER_SCENARIO || path.join(root, 'scenarios/paper.json');

const LAUNCH = {
  executablePath: '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  timeout: 20000,
};
const CANVASES = ['view-overview', 'view-closeup', 'view-error'];

// ------------------------------------------------------------------ server control
let restarted = null;   // the child this test started

function currentPid() {
  try { return Number(fs.readFileSync(PIDFILE, 'utf8').trim()) || null; } catch { return null; }
}

function startServer(args) {
  return new Promise((resolve, reject) => {
    const out = SERVER_LOG ? fs.openSync(SERVER_LOG, 'a') : 'ignore';
    const child = spawn(BIN, [...args, '--port', String(PORT)], { cwd: root, stdio: ['ignore', 'pipe', out] });
    let buf = '';
    const timer = setTimeout(() => { child.kill('SIGKILL'); reject(new Error(`restarted server printed no URL within ${5 * SLACK} s`)); }, 5000 * SLACK);
    child.stdout.on('data', (d) => {
      buf += d;
      if (SERVER_LOG) fs.appendFileSync(SERVER_LOG, d);
      if (/mmsim: serving http:\/\//.test(buf)) { clearTimeout(timer); resolve(child); }
    });
    child.on('exit', (code, sig) => { clearTimeout(timer); reject(new Error(`restarted server exited (${code ?? sig}): ${buf.trim()}`)); });
    if (PIDFILE) fs.writeFileSync(PIDFILE, String(child.pid));
  });
}

function processAlive(pid) { try { process.kill(pid, 0); return true; } catch { return false; } }

// ------------------------------------------------------------------ page helpers
/** The plotted macro error: [t, |e| m, e_x m] from the uPlot instance's own data. */
async function plottedMacroError(page) {
  return page.evaluate(() => {
    const u = window.__mmsim.plots.macroError;
    const [t, ex, ey] = u.data;
    const out = [];
    for (let i = 0; i < t.length; i++) if (ex[i] !== null && ey[i] !== null) out.push([t[i], Math.hypot(ex[i], ey[i]), ex[i]]);
    return out;
  });
}

function lastSent(log, type) { for (let i = log.sent.length - 1; i >= 0; i--) if (log.sent[i].type === type) return log.sent[i]; return null; }

// ------------------------------------------------------------------ the tests
const browser = await chromium.launch(LAUNCH);
let page, log;
let exitCode = 0;

try {
  const context = await browser.newContext({ viewport: { width: 1440, height: 900 }, deviceScaleFactor: 1 });
  page = await context.newPage();
  page.setDefaultTimeout(5000);
  log = watchPage(page);

  await test('page loads with no console errors; connects; every view drawn (pixel check)', async () => {
    const t0 = Date.now();
    await page.goto(URL_, { waitUntil: 'load', timeout: 3000 * SLACK });
    await waitFor(async () => (await text(page, '#conn-status')) === 'connected', 3000 - (Date.now() - t0), 'connection indicator says "connected"');
    const tConn = Date.now() - t0;
    const counts = await waitFor(async () => {
      const frames = await page.evaluate(() => window.__mmsim.state.framesReceived);
      if (frames < 2) return { ok: false, frames };
      const c = await pixelCounts(page, CANVASES);
      return c.every((v) => v.total > 0 && v.n > 0.01 * v.total) ? c : { ok: false, c };
    }, Math.max(0, 3000 - (Date.now() - t0)), 'each canvas has > 1 % non-background pixels after the first frames');
    await sleep(500);
    const errs = [...log.console, ...log.pageErrors].map((e) => e.text);
    assert(errs.length === 0, `console errors: ${JSON.stringify(errs)}`);
    const hello = log.received.find((m) => m.type === 'hello');
    assert(hello && hello.protocol === 'mmsim.v1', 'no hello with protocol mmsim.v1 received');
    return `connected after ${tConn} ms; non-background pixels ${counts.map((c) => `${c.id} ${(100 * c.n / c.total).toFixed(1)} %`).join(', ')}`;
  }, 8000);

  await test('numbers shown: sim time advances, real-time factor, solver steps, frame rates', async () => {
    // rates are judged against what this page received in the same interval, not the wall clock:
    // the real-time factor against the newest frames' own t and wall_time (the server's clock when
    // it built them), since the shown sim time lags while a loaded page skips its renders
    const seen = () => page.evaluate(() => window.__mmsim.state.framesReceived);
    const newest = () => page.evaluate(() => { const f = window.__mmsim.state.latest; return [f.t, f.wall_time]; });
    const t1 = Number(await text(page, '#sim-time')), f1 = await seen(), [s1, b1] = await newest();
    await sleep(1200);
    const t2 = Number(await text(page, '#sim-time')), f2 = await seen(), [s2, b2] = await newest();
    assert(Number.isFinite(t1) && t2 > t1, `sim time did not advance: ${t1} → ${t2}`);
    const rtf = Number(await text(page, '#rtf'));
    const rtfSeen = (s2 - s1) / (b2 - b1);
    assert(rtf > 0 && rtf < 1.5 && rtf > rtfSeen / 2 && rtf < 2 * rtfSeen,
      `real-time factor shown ${rtf}, while the frames' sim time advanced ${rtfSeen.toFixed(2)} s per s of their wall_time`);
    const steps = Number((await text(page, '#solver-steps')).replace(/,/g, ''));
    assert(steps > 0, `solver steps "${steps}"`);
    const fps = Number(await text(page, '#fps'));
    assert(fps > 0, `render fps ${fps}`);
    const hz = Number(await text(page, '#state-hz'));
    const hzSeen = (f2 - f1) / (b2 - b1);
    assert(hz > 0 && hz < 45 && hz > hzSeen / 2 && hz < 2 * hzSeen,
      `state frames shown ${hz} Hz (default 30), while the page received ${hzSeen.toFixed(1)} a second`);
    assert((await text(page, '#run-state')) === 'running', 'run state is not "running"');
    return `t ${t1} → ${t2} s, rtf ${rtf}, ${steps} steps, ${fps} fps, ${hz} Hz`;
  });

  await test('renders at display rate, interpolating between state frames', async () => {
    const r = await page.evaluate(() => new Promise((res) => {
      const sampled = [];
      const tick = () => {
        const s = window.__mmsim.state.sample();
        if (s) sampled.push(s.t);
        if (sampled.length < 40) requestAnimationFrame(tick);
        else res({ sampled, frames: window.__mmsim.state.buffer.map((b) => b.frame.t) });
      };
      requestAnimationFrame(tick);
    }));
    const frameTs = new Set(r.frames);
    const between = r.sampled.filter((t) => !frameTs.has(t)).length;
    const distinct = new Set(r.sampled).size;
    assert(between >= 8, `only ${between} of 40 drawn states lie between received frames (interpolation not working?)`);
    const fps = Number(await text(page, '#fps'));
    return `${distinct} distinct drawn states in 40 animation frames, ${between} interpolated; ${fps} fps`;
  });

  await test('HiDPI backing store and resize (devicePixelRatio 2)', async () => {
    const ctx2 = await browser.newContext({ viewport: { width: 1280, height: 900 }, deviceScaleFactor: 2 });
    const p2 = await ctx2.newPage();
    const l2 = watchPage(p2);
    try {
      await p2.goto(URL_, { waitUntil: 'load', timeout: 5000 });
      await waitFor(async () => (await text(p2, '#conn-status')) === 'connected', 3000, 'second client connected');
      const sizes = () => p2.evaluate((ids) => ids.map((id) => { const c = document.getElementById(id); return [c.width, c.height, c.clientWidth, c.clientHeight]; }), CANVASES);
      const ok = (s) => s.every(([w, h, cw, ch]) => cw > 50 && Math.abs(w - 2 * cw) <= 1 && Math.abs(h - 2 * ch) <= 1);
      const s1 = await waitFor(async () => { const s = await sizes(); return ok(s) ? s : { ok: false, s }; }, 2000, 'backing store = 2 × CSS size');
      await p2.setViewportSize({ width: 900, height: 800 });
      const s2 = await waitFor(async () => { const s = await sizes(); return ok(s) && s[0][2] !== s1[0][2] ? s : { ok: false, s }; }, 2000, 'canvases follow the new window size');
      const plotW = await p2.evaluate(() => window.__mmsim.plots.macroError.width);
      const boxW = await p2.evaluate(() => document.getElementById('plot-macro-error').clientWidth);
      assert(Math.abs(plotW - (boxW - 12)) <= 2, `plot width ${plotW} does not follow its box ${boxW}`);
      assert(l2.console.length === 0 && l2.pageErrors.length === 0, `console errors: ${JSON.stringify([...l2.console, ...l2.pageErrors])}`);
      return `overview ${s1[0][0]}×${s1[0][1]} px for ${s1[0][2]}×${s1[0][3]} CSS px, then ${s2[0][2]} CSS px wide`;
    } finally {
      await ctx2.close();
    }
  });

  await test('inject disturbance (macro, step, 2 kN): the plotted macro error rises', async () => {
    await page.selectOption('#dist-target', 'macro');
    await page.selectOption('#dist-kind', 'step');
    await page.fill('#dist-magnitude', '2000');
    await page.fill('#dist-direction', '0');
    await page.fill('#dist-duration', '0');
    const before = await plottedMacroError(page);
    assert(before.length > 10, `too few plotted points before the injection (${before.length})`);
    const tEnd = before[before.length - 1][0];
    const base = Math.max(...before.filter((p) => p[0] > tEnd - 1).map((p) => p[1]));
    const nSent = log.sent.length;
    const tClick = Date.now();
    await page.click('#btn-inject');
    const sent = await waitFor(() => log.sent.slice(nSent).find((m) => m.type === 'disturbance'), 1000, 'disturbance command sent');
    assert(sent.target === 'macro' && sent.kind === 'step' && JSON.stringify(sent.F) === '[2000,0,0]', `sent ${JSON.stringify(sent)}`);
    const ack = await waitFor(() => replyTo(log, sent.id), 1000, 'ack of the disturbance');
    assert(ack.type === 'ack', `the server answered ${JSON.stringify(ack)}`);
    // the rise, read from the plot's data: error magnitude beyond the quiet baseline
    const rise = await waitFor(async () => {
      const pts = await plottedMacroError(page);
      const after = pts.filter((p) => p[0] > ack.t);
      if (after.length < 2) return { ok: false, n: after.length };
      const peak = Math.max(...after.map((p) => p[1]));
      const threshold = Math.max(3 * base, base + 2e-6);
      return peak > threshold && after[after.length - 1][1] > after[0][1] ? { peak, threshold, n: after.length } : { ok: false, peak, threshold };
    }, 1000 - (Date.now() - tClick), 'plotted macro error rises');
    const dt = Date.now() - tClick;
    // the disturbance plot and the log saw it too
    await waitFor(() => page.evaluate(() => { const d = window.__mmsim.plots.disturbance.data; return d[1].length && d[1][d[1].length - 1] === 2000; }), 1500, 'plotted F_D x = 2000 N');
    await waitFor(async () => /disturbance added: step on macro/.test(await text(page, '#event-log')), 1000, 'event log shows "disturbance added"');
    return `baseline ${base.toExponential(2)} m → ${rise.peak.toExponential(2)} m within ${dt} ms of the click (${rise.n} frames)`;
  });

  await test('changing K_P (macro) in the form is acknowledged and shown', async () => {
    const nSent = log.sent.length;
    await page.fill('#gain-macro-kp', '2e6');
    await page.click('#btn-gain-macro');
    const sent = await waitFor(() => log.sent.slice(nSent).find((m) => m.type === 'set_gains'), 1000, 'set_gains sent');
    assert(sent.stage === 'macro' && JSON.stringify(sent.kp) === '[2000000,2000000,2000000]', `sent ${JSON.stringify(sent)}`);
    const hello = log.received.find((m) => m.type === 'hello');
    assert(JSON.stringify(sent.kd) === JSON.stringify(hello.gains.macro.kd), `K_D should stay the server's ${JSON.stringify(hello.gains.macro.kd)}, sent ${JSON.stringify(sent.kd)}`);
    const reply = await waitFor(() => replyTo(log, sent.id), 2000, 'reply to set_gains');
    assert(reply.type === 'ack', `the server answered ${JSON.stringify(reply)}`);
    await waitFor(async () => /acknowledged/.test(await text(page, '#gain-macro-msg')), 1000, 'form says acknowledged');
    await waitFor(async () => /K_P = 2e6/.test(await text(page, '#gain-macro-current')), 1000, 'current gains show K_P = 2e6');
    await waitFor(async () => /macro gains: K_P = 2e6/.test(await text(page, '#event-log')), 1000, 'event log shows gains_changed');
    const ev = log.received.find((m) => m.type === 'event' && m.event === 'gains_changed');
    assert(ev && ev.kp[0] === 2e6, 'no gains_changed event with kp 2e6 from the server');
    return `shown: "${await text(page, '#gain-macro-current')}"`;
  });

  await test('switching the tension resolver to feasible: the server acknowledges, no cable is asked to push', async () => {
    const nSent = log.sent.length;
    await page.selectOption('#resolver', 'feasible');
    await page.click('#btn-resolver');
    const sent = await waitFor(() => log.sent.slice(nSent).find((m) => m.type === 'set_resolver'), 1000, 'set_resolver sent');
    assert(sent.resolver === 'feasible', `sent ${JSON.stringify(sent)}`);
    const reply = await waitFor(() => replyTo(log, sent.id), 2000, 'reply to set_resolver');
    assert(reply.type === 'ack', `the server answered ${JSON.stringify(reply)}`);
    const tSwitch = log.lastState.t;
    const st = await waitFor(() => (log.lastState.t > tSwitch && !log.lastState.cables.push.some((p) => p)) ? log.lastState : null, 2000, 'a frame with no cable pushing');
    const tens = st.cables.tension;
    assert(tens.slice(0, 4).every((v) => v >= 99.999) && tens.slice(4).every((v) => v >= 0.99999), `tensions below the pretension: ${JSON.stringify(tens)}`);
    await waitFor(async () => /tension resolver: feasible/.test(await text(page, '#event-log')), 1000, 'event log shows resolver_changed');
    await page.selectOption('#resolver', 'pinv');
    await page.click('#btn-resolver');
    await waitFor(async () => /tension resolver: pinv/.test(await text(page, '#event-log')), 2000, 'back to pinv');
    return `tensions ${tens.map((v) => v.toFixed(1)).join(', ')} N`;
  });

  await test('bad values typed in the forms are sent as typed and the server\'s error message is shown by the form', async () => {
    const cases = [
      { what: 'negative K_P', fill: [['#gain-macro-kp', '-5']], click: '#btn-gain-macro', type: 'set_gains', msg: '#gain-macro-msg', check: (m) => m.kp[0] === -5 },
      { what: 'K_D that is not a number', fill: [['#gain-micro-kd', 'fast']], click: '#btn-gain-micro', type: 'set_gains', msg: '#gain-micro-msg', check: (m) => m.kd[0] === 'fast' },
      { what: 'force beyond the limit', fill: [['#dist-magnitude', '1e9'], ['#dist-direction', '0']], click: '#btn-inject', type: 'disturbance', msg: '#dist-msg', check: (m) => m.F[0] === 1e9 },
      { what: 'negative time scale', fill: [['#time-scale', '-1']], click: '#btn-time-scale', type: 'set_time_scale', msg: '#run-msg', check: (m) => m.time_scale === -1 },
    ];
    const notes = [];
    for (const c of cases) {
      const nSent = log.sent.length;
      for (const [sel, v] of c.fill) await page.fill(sel, v);
      await page.click(c.click);
      const sent = await waitFor(() => log.sent.slice(nSent).find((m) => m.type === c.type), 1000, `${c.what}: command sent`);
      assert(c.check(sent), `${c.what}: not sent as typed: ${JSON.stringify(sent)}`);
      const reply = await waitFor(() => replyTo(log, sent.id), 2000, `${c.what}: server reply`);
      assert(reply.type === 'error', `${c.what}: the server accepted it: ${JSON.stringify(reply)}`);
      assert(typeof reply.message === 'string' && reply.message.length > 0, `${c.what}: server error without message`);
      await waitFor(async () => (await text(page, c.msg)).includes(reply.message), 1000, `${c.what}: the form shows the server's message`);
      assert(!(await text(page, '#event-log')).includes(reply.message) && !(await text(page, '#notices')).includes(reply.message), `${c.what}: the message is repeated outside the form`);
      notes.push(`${c.what} → ${reply.code}: "${reply.message}"`);
    }
    // put the forms back
    await page.fill('#dist-magnitude', '2000');
    await page.fill('#time-scale', '1');
    return notes.join('; ');
  });

  await dashboardTests({ page, log, BIN });
  await layoutTests({ browser, URL_ });
  await spatialUnitTests({ browser, URL_, root });
  await planeUnitTests({ browser, URL_, root });
  await roomsTests({ browser, URL_, BIN, hello: log.received.find((m) => m.type === 'hello') });
  await spatialRoomTests({ browser, URL_, root, BIN, hello: log.received.find((m) => m.type === 'hello') });
  await bodyPanelTests({ browser, URL_, root, hello: log.received.find((m) => m.type === 'hello') });
  await workspaceTests({ browser, URL_, root, BIN, hello: log.received.find((m) => m.type === 'hello') });
  await controllerTests({ browser, URL_, root, hello: log.received.find((m) => m.type === 'hello') });
  await plotRangeTests({ browser, URL_, root });

  await test('pause stops sim time; step advances it by dt; resume restarts it', async () => {
    await page.click('#btn-pause');
    await waitFor(async () => (await text(page, '#run-state')) === 'paused', 1500, 'run state "paused"');
    await sleep(300);
    const t1 = await text(page, '#sim-time');
    await sleep(1500);
    const t2 = await text(page, '#sim-time');
    assert(t1 === t2, `sim time moved while paused: ${t1} → ${t2}`);
    const tPlot = await page.evaluate(() => window.__mmsim.history.lastT);
    assert(Math.abs(tPlot - Number(t1)) < 1e-3, `plotted time ${tPlot} is not the shown ${t1}`);
    await page.fill('#step-dt', '0.1');
    await page.click('#btn-step');
    const t3 = await waitFor(async () => { const v = Number(await text(page, '#sim-time')); return v !== Number(t1) ? v : null; }, 2000, 'sim time changes after step');
    assert(Math.abs(t3 - Number(t1) - 0.1) < 0.002, `step of 0.1 s moved time ${t1} → ${t3}`);
    await sleep(700);
    assert(Number(await text(page, '#sim-time')) === t3, 'sim time moved after the step while still paused');
    await page.click('#btn-resume');
    await waitFor(async () => Number(await text(page, '#sim-time')) > t3 + 0.3, 2000, 'sim time advances after resume');
    return `paused at ${t1} s (held 1.5 s), step → ${t3} s, resumed`;
  });

  await test('killing and restarting the server (same port): the page reconnects', async () => {
    assert(BIN && SERVER_ARGS && PIDFILE, 'MMSIM_BIN / MMSIM_SERVER_ARGS_JSON / MMSIM_PIDFILE not set (run through tests/run-web.sh)');
    const pid = currentPid();
    assert(pid && processAlive(pid), `server pid ${pid} not running`);
    process.kill(pid, 'SIGKILL');
    await waitFor(() => !processAlive(pid), 2000, 'server process gone');
    const tKill = Date.now();
    await waitFor(async () => (await text(page, '#conn-status')) === 'reconnecting…', 3000, 'indicator says "reconnecting…"');
    const tNoticed = Date.now() - tKill;
    await waitFor(async () => /lost/i.test(await text(page, '#notices')), 1000, 'a notice says the connection was lost');
    const rs = await text(page, '#run-state');
    assert(rs !== 'running' && /not connected/.test(rs), `while disconnected the run state says "${rs}"`);
    assert((await text(page, '#rtf')) === '–', 'while disconnected the real-time factor is still shown');
    await sleep(1500);   // a few failed attempts, so the backoff has grown
    // same arguments and port, but the paper scenario (for the screenshot; a different run)
    const args = [...SERVER_ARGS];
    const k = args.indexOf('--scenario');
    if (k >= 0) args[k + 1] = PAPER;
    let lastErr;
    for (let attempt = 0; attempt < 10 && !restarted; attempt++) {
      try { restarted = await startServer(args); } catch (e) { lastErr = e; await sleep(300); }
    }
    assert(restarted, `could not restart the server on port ${PORT}: ${lastErr && lastErr.message}`);
    const tStart = Date.now();
    await waitFor(async () => (await text(page, '#conn-status')) === 'connected', 5000, 'indicator says "connected" again');
    const tBack = Date.now() - tStart;
    await waitFor(async () => (await text(page, '#scenario-name')) === 'paper', 1000, 'the new server\'s hello is shown (scenario paper)');
    // the numbers now come from the new server's frames (its run started at t = 0)
    const a = await waitFor(async () => { const v = Number(await text(page, '#sim-time')); return Number.isFinite(v) && v < 5 ? v : null; }, 1000, 'sim time of the new run shown');
    await sleep(700);
    const b = Number(await text(page, '#sim-time'));
    assert(b > a + 0.3, `sim time does not advance after reconnecting (${a} → ${b})`);
    await waitFor(async () => /reconnected after/.test(await text(page, '#event-log')), 1000, 'event log says reconnected');
    await waitFor(async () => (await text(page, '#run-state')) === 'running', 1000, 'run state "running" again');
    return `noticed the loss after ${tNoticed} ms; reconnected ${tBack} ms after the restart`;
  }, 25000);

  await test('scenario export of main (the server\'s get_scenario): the paper gust with its components; mmsim run of it gives paper.json\'s run.csv byte for byte', async () => {
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'mmsim-export-main-'));
    try {
      const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 10000 }), page.click('#btn-export-scenario')]);
      const file = path.join(dir, 'export.json');
      await dl.saveAs(file);
      const sc = JSON.parse(fs.readFileSync(file, 'utf8'));
      const gust = sc.disturbances.find((d) => d.kind === 'gust');
      assert(gust && JSON.stringify(gust.mean) === '[800,400,0]' && gust.components.x.amp.length > 0, `the export lacks main's gust: ${JSON.stringify(sc.disturbances).slice(0, 200)}`);
      const runOf = (scenario, out) => {
        const r = spawnSync(BIN, ['run', '--scenario', scenario, '--duration', '2', '--out', out], { encoding: 'utf8', timeout: 30000 });
        assert(r.status === 0, `mmsim run ${scenario}: ${r.stderr}`);
        return fs.readFileSync(path.join(out, 'run.csv'), 'utf8');
      };
      const a = runOf(file, path.join(dir, 'a')), b = runOf(PAPER, path.join(dir, 'b'));
      assert(a === b, 'mmsim run of the export differs from mmsim run of scenarios/paper.json');
      return `${sc.disturbances.length} disturbance(s); ${a.trim().split('\n').length - 1} identical rows over 2 s`;
    } finally {
      fs.rmSync(dir, { recursive: true, force: true });
    }
  }, 40000);

  if (SCREENSHOT) await test('dashboard screenshot saved (make screenshot)', async () => {
    // a micro disturbance too, so both arrows show; the paper run moves and has its gust
    await page.selectOption('#dist-target', 'micro');
    await page.selectOption('#dist-kind', 'sine');
    await page.fill('#dist-magnitude', '20');
    await page.fill('#dist-direction', '60');
    await page.fill('#dist-freq', '0.4');
    await page.fill('#dist-duration', '0');
    await page.click('#btn-inject');
    await waitFor(async () => /added/.test(await text(page, '#dist-msg')), 2000, 'sine disturbance acknowledged');
    await waitFor(async () => Number(await text(page, '#sim-time')) > 6, 9000, 'paper run past 6 s');
    await waitFor(async () => (await page.locator('#notices .notice').count()) === 0, 9000, 'no notice left over');
    fs.mkdirSync(path.dirname(SCREENSHOT), { recursive: true });
    await page.screenshot({ path: SCREENSHOT, fullPage: true, timeout: 5000 });
    const size = fs.statSync(SCREENSHOT).size;
    assert(size > 20000, `screenshot only ${size} bytes`);
    const counts = await pixelCounts(page, CANVASES);
    assert(counts.every((v) => v.n > 0.01 * v.total), `a view is blank after reconnecting: ${JSON.stringify(counts)}`);
    return `${path.relative(root, SCREENSHOT)} (${(size / 1024).toFixed(0)} KiB)`;
  }, 20000);

  await test('no console errors during the run (apart from the failed connection attempts while the server was down)', async () => {
    const unexpected = [...log.console.filter((e) => !/WebSocket connection to .* failed/.test(e.text)), ...log.pageErrors].map((e) => e.text);
    assert(unexpected.length === 0, `console errors: ${JSON.stringify(unexpected)}`);
    const drawFail = await page.evaluate(() => document.getElementById('event-log').textContent.includes('drawing failed'));
    assert(!drawFail, 'the page reported a drawing failure');
    return `${log.states} state frames received, ${log.sent.length} commands sent`;
  });
} catch (e) {
  console.log(`FAIL  harness: ${e.stack || e.message}`);
  exitCode = 1;
} finally {
  await browser.close().catch(() => {});
  if (restarted && restarted.exitCode === null) {
    restarted.kill('SIGTERM');
    await Promise.race([new Promise((r) => restarted.once('exit', r)), sleep(2000)]);
    if (restarted.exitCode === null) restarted.kill('SIGKILL');
  }
}

const failed = results.filter((r) => !r.ok);
console.log(`webtest: ${results.length - failed.length} passed, ${failed.length} failed${failed.length ? ' — ' + failed.map((r) => r.name).join('; ') : ''}`);
process.exit(failed.length || exitCode ? 1 : 0);
