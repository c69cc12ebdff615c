// Browser tests of rooms (protocol/README.md, Rooms) in a second context, so the main page
// stays in room main: the URL names the room, create from the server's scenario folder or an
// uploaded file, join, lock-step stepping, and a late joiner's view of a failed room.

import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { test, assert, waitFor, sleep, text, watchPage } from './harness.mjs';

// a recording as mmsim serve --record writes it: the scenario, then commands at their times
const REC_SCENARIO = { name: 'replayed', duration: 8, output_rate: 10, end: 'hold', disturbances: [],
  trajectory: { waypoints: [{ t: 0, X: [0, 0, 0] }, { t: 4, X: [0.5, 0.2, 1] }] } };
const REC_COMMANDS = [
  { t: 1, command: { type: 'disturbance', target: 'macro', kind: 'step', delay: 0, duration: 0, F: [1500, 0, 0] } },
  { t: 1.5, command: { type: 'pause' } },
  { t: 1.5, command: { type: 'step', dt: 0.5 } },
  { t: 2, command: { type: 'resume' } },
  { t: 2.5, command: { type: 'set_gains', stage: 'micro', kp: [2e5, 2e5, 2e5], kd: [1e7, 1e7, 1e7] } },
  { t: 3, command: { type: 'disturbance', target: 'micro', kind: 'pulse', delay: 0, duration: 1, F: [0, 10, 0] } },
];

// a recording of three runs: a restart at the end of the first (keeping the micro disturbance
// and gains it set), a reset in the second (back to the scenario's own step on macro)
const LAPS_SCENARIO = { name: 'laps', duration: 3, output_rate: 10, end: 'restart',
  disturbances: [{ kind: 'step', target: 'macro', start: 0.5, F: [300, 0, 0] }],
  trajectory: { waypoints: [{ t: 0, X: [0, 0, 0] }, { t: 2, X: [0.2, 0.1, 0.5] }] } };
const LAPS_LINES = [
  { type: 'command', t: 1, command: { type: 'disturbance', target: 'micro', kind: 'step', delay: 0, duration: 0, F: [0, 5, 0] } },
  { type: 'command', t: 2, command: { type: 'set_gains', stage: 'micro', kp: [2e5, 2e5, 2e5], kd: [1e7, 1e7, 1e7] } },
  { type: 'restart', t: 3 },
  { type: 'command', t: 0.5, command: { type: 'disturbance', target: 'macro', kind: 'step', delay: 0, duration: 0, F: [0, 400, 0] } },
  { type: 'command', t: 1.2, command: { type: 'clear_disturbances' } },
  { type: 'command', t: 2, command: { type: 'reset' } },
  { type: 'command', t: 0.5, command: { type: 'set_resolver', resolver: 'feasible' } },
  { type: 'end', t: 1.5 },
];

export async function roomsTests({ browser, URL_, hello, BIN }) {
  if (!hello.room) {
    // a server from before rooms (its hello names no room): nothing to test, and said so
    console.log('SKIP  rooms: this server\'s hello names no room (a server without rooms)');
    return;
  }
  const ctx = await browser.newContext({ viewport: { width: 1440, height: 900 } });
  const p = await ctx.newPage();
  const l = watchPage(p);
  try {
    await test('rooms: create a lock-step room from the server\'s folder, join it, the URL names it; step advances it', async () => {
      await p.goto(URL_, { waitUntil: 'load', timeout: 15000 });
      await waitFor(async () => (await text(p, '#conn-status')) === 'connected', 6000, 'connected');
      await waitFor(async () => (await text(p, '#room-name')) === 'main', 2000, 'header says room main');
      await p.click('#btn-rooms-refresh');
      await waitFor(async () => /main/.test(await text(p, '#room-list')), 2000, 'the list shows main');
      await p.selectOption('#room-source', 'server');
      await p.fill('#room-scenario', 'webtest');
      await p.selectOption('#room-clock', 'lockstep');
      await p.fill('#room-new-name', 'dash lockstep');
      await p.click('#btn-room-create');
      const ack = await waitFor(() => l.received.find((m) => m.type === 'ack' && m.command === 'create_room'), 6000, 'create_room acknowledged');
      await waitFor(async () => (await text(p, '#room-name')) === 'dash lockstep', 6000, 'joined: the header names the room');
      assert(new URL(p.url()).searchParams.get('room') === ack.room, `the URL ${p.url()} does not name room ${ack.room}`);
      // the header refreshes at least every 250 ms; hello already said the clock
      await waitFor(async () => /lock-step/.test(await text(p, '#run-state')), 2000, 'the run state says lock-step');
      assert(await p.locator('#btn-pause').isDisabled() && !(await p.locator('#btn-step').isDisabled()), 'in a lock-step room pause should be off and step on');
      // the room's time once its first state has arrived (the header shows '–' before)
      const t0 = await waitFor(async () => { const t = Number(await text(p, '#sim-time')); return Number.isFinite(t) ? { t } : null; }, 6000, 'the header shows the room\'s time').then((r) => r.t);
      await p.fill('#step-dt', '0.5');
      await p.click('#btn-step');
      await waitFor(async () => Math.abs(Number(await text(p, '#sim-time')) - (t0 + 0.5)) < 1e-6, 6000, 'the step moved the room by 0.5 s');
      // the shared address opens the same room
      const q = await ctx.newPage();
      await q.goto(p.url(), { waitUntil: 'load', timeout: 15000 });
      await waitFor(async () => (await text(q, '#room-name')) === 'dash lockstep' && Number(await text(q, '#sim-time')) === t0 + 0.5, 6000, 'the shared URL shows the same room at the same time');
      await q.close();
      await p.click('#btn-room-leave');
      await waitFor(async () => (await text(p, '#room-name')) === 'main' && !new URL(p.url()).searchParams.has('room'), 6000, 'back in main, the URL without a room');
      return `room ${ack.room}: t ${t0} → ${t0 + 0.5} s by one step; shared URL ${new URL(p.url()).pathname}?room=${ack.room}`;
    }, 45000);

    await test('rooms: a room from an uploaded scenario; a late joiner after its solver failure sees the reason', async () => {
      // a scenario whose solver may take 1 step per advance: the first step fails
      const brittle = { name: 'brittle', duration: 60, disturbances: [{ kind: 'step', target: 'micro', start: 5, F: [1, 0, 0] }], solver: { max_steps: 1, rtol: 1e-12, atol: 1e-12 },
        trajectory: { waypoints: [{ t: 0, X: [0, 0, 0] }, { t: 1, X: [1, 1, -5] }] } };
      await p.selectOption('#room-source', 'upload');
      await p.setInputFiles('#room-file', { name: 'brittle.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(brittle)) });
      await p.selectOption('#room-clock', 'lockstep');
      await p.fill('#room-new-name', '');
      const n0 = l.received.length;
      await p.click('#btn-room-create');
      const ack = await waitFor(() => l.received.slice(n0).find((m) => m.type === 'ack' && m.command === 'create_room'), 6000, 'create_room acknowledged');
      await waitFor(async () => (await text(p, '#scenario-name')) === 'brittle', 6000, 'joined the uploaded scenario\'s room');
      await p.click('#btn-step');
      const why = await waitFor(async () => ((await text(p, '#run-state')) === 'failed' ? text(p, '#run-reason') : null), 6000, 'the room failed');
      const late = await ctx.newPage();
      await late.goto(`${URL_}?room=${ack.room}`, { waitUntil: 'load', timeout: 15000 });
      const lateWhy = await waitFor(async () => ((await text(late, '#run-state')) === 'failed' ? text(late, '#run-reason') : null), 6000, 'the late joiner sees "failed"');
      assert(/IDA_TOO_MUCH_WORK/.test(lateWhy) && lateWhy === why, `late joiner's reason "${lateWhy}", the room's "${why}"`);
      await late.close();
      // the scenario export of a room made from an uploaded file carries its disturbances
      const [dl] = await Promise.all([p.waitForEvent('download', { timeout: 5000 }), p.click('#btn-export-scenario')]);
      const exported = JSON.parse(fs.readFileSync(await dl.path(), 'utf8'));
      const d = exported.disturbances;
      assert(d.length === 1 && d[0].kind === 'step' && d[0].target === 'micro' && d[0].start === 5 && JSON.stringify(d[0].F) === '[1,0,0]' && !/left out/.test(exported.description),
        `exported disturbances ${JSON.stringify(d)}, description "${exported.description}"`);
      await p.click('#btn-room-leave');
      assert(l.pageErrors.length === 0, `page errors: ${JSON.stringify(l.pageErrors)}`);
      return `late joiner: "${lateWhy.slice(0, 70)}…"`;
    }, 40000);

    await test('replay: a recording becomes a lock-step room; the slider reproduces mmsim run --replay at that time; play and pause', async () => {
      const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'mmsim-replay-'));
      try {
        const rec = path.join(dir, 'session.jsonl');
        const lines = [{ type: 'scenario', scenario: REC_SCENARIO }, ...REC_COMMANDS.map((c) => ({ type: 'command', t: c.t, command: c.command })), { type: 'end', t: 6 }];
        fs.writeFileSync(rec, lines.map((x) => JSON.stringify(x)).join('\n') + '\n');
        const run = spawnSync(BIN, ['run', '--replay', rec, '--out', dir], { encoding: 'utf8', timeout: 20000 });
        assert(run.status === 0, `mmsim run --replay: ${run.stderr}`);
        const csv = fs.readFileSync(path.join(dir, 'run.csv'), 'utf8').trim().split('\n');
        const head = csv[0].split(',');
        const rowAt = (t) => { const r = csv.slice(1).map((l) => l.split(',').map(Number)).find((v) => Math.abs(v[0] - t) < 1e-9); assert(r, `run.csv has no row at t = ${t}`); return Object.fromEntries(head.map((h, i) => [h, r[i]])); };
        await p.setInputFiles('#replay-file', rec);
        await waitFor(async () => /3 commands in 1 run, 6 s in all/.test(await text(p, '#replay-msg')) && (await text(p, '#scenario-name')) === 'replayed', 4000, 'the replay room is open');
        const seekTo = async (t) => {
          await p.evaluate((v) => { const s = document.getElementById('replay-slider'); s.value = String(v); s.dispatchEvent(new Event('input')); }, t);
          return waitFor(() => p.evaluate((v) => { const f = window.__mmsim.state.latest; return f && Math.abs(f.t - v) < 1e-9 ? f : null; }, t), 5000, `the room reaches t = ${t}`);
        };
        const cmp = (f, r, what) => {
          const pairs = [[f.macro.x, r.x_G_m, 'x_G'], [f.macro.y, r.y_G_m, 'y_G'], [f.micro.x, r.x_g_m, 'x_g'], [f.micro.psi_deg, r.psi_deg, 'psi'],
            [f.cables.tension[0], r.tau_A1_N, 'tau_A1'], [f.cables.tension[5], r.tau_a2_N, 'tau_a2'], [f.disturbance.F_D[0], r.F_Dx_N, 'F_Dx'], [f.disturbance.F_d[1], r.F_dy_N, 'F_dy']];
          for (const [a, b, n] of pairs) assert(Math.abs(a - b) <= 5e-9 * Math.abs(b) + 1e-12, `${what}: ${n} = ${a} in the browser, ${b} in mmsim run --replay`);
        };
        const f35 = await seekTo(3.5);
        cmp(f35, rowAt(3.5), 't = 3.5 s');
        assert(f35.disturbance.F_d[1] === 10 && f35.disturbance.F_D[0] === 1500, `the recorded disturbances are not applied: ${JSON.stringify(f35.disturbance)}`);
        const f15 = await seekTo(1.5);   // backwards: reset, then forwards again
        cmp(f15, rowAt(1.5), 't = 1.5 s after seeking back');
        await p.selectOption('#replay-speed', '2');
        await p.click('#btn-replay-play');
        await sleep(1000);
        await p.click('#btn-replay-play');
        await sleep(300);
        const tp = await p.evaluate(() => window.__mmsim.state.latest.t);
        await sleep(500);
        const tq = await p.evaluate(() => window.__mmsim.state.latest.t);
        assert(tp > 1.5 + 0.5 && tp < 1.5 + 3.5 && tq === tp, `play at 2× for 1 s went 1.5 → ${tp} s, then ${tq} s after pause`);
        await p.click('#btn-room-leave');
        return `t = 3.5 and 1.5 s equal run --replay's rows to the frames' 9 digits; 2× for 1 s: 1.5 → ${tp.toFixed(2)} s`;
      } finally {
        fs.rmSync(dir, { recursive: true, force: true });
      }
    }, 45000);

    await test('replay: every run of a recording (a restart keeping what was in force, then a reset) equals mmsim run --replay', async () => {
      const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'mmsim-replay-laps-'));
      try {
        const rec = path.join(dir, 'laps.jsonl');
        fs.writeFileSync(rec, [{ type: 'scenario', scenario: LAPS_SCENARIO }, ...LAPS_LINES].map((x) => JSON.stringify(x)).join('\n') + '\n');
        const run = spawnSync(BIN, ['run', '--replay', rec, '--out', dir], { encoding: 'utf8', timeout: 20000 });
        assert(run.status === 0, `mmsim run --replay: ${run.stderr}`);
        const csv = fs.readFileSync(path.join(dir, 'run.csv'), 'utf8').trim().split('\n');
        const head = csv[0].split(',');
        // run.csv starts again at t = 0 after a restart or a reset: its runs, in order
        const laps = [[]];
        for (const l of csv.slice(1)) {
          const v = l.split(',').map(Number);
          const lap = laps[laps.length - 1];
          if (lap.length && v[0] < lap[lap.length - 1][0]) laps.push([]);
          laps[laps.length - 1].push(v);
        }
        assert(laps.length === 3, `run --replay wrote ${laps.length} runs`);
        const rowAt = (k, t) => { const r = laps[k].find((v) => Math.abs(v[0] - t) < 1e-9); assert(r, `run ${k + 1} of run.csv has no row at t = ${t}`); return Object.fromEntries(head.map((h, i) => [h, r[i]])); };
        await p.setInputFiles('#replay-file', rec);
        await waitFor(async () => /5 commands in 3 runs, 6.5 s in all/.test(await text(p, '#replay-msg')) && (await text(p, '#scenario-name')) === 'laps', 6000, 'the replay room is open');
        // slider time g; the frame of run k at its time t, in run k's own room
        const seekTo = async (g, k, t) => {
          await p.evaluate((v) => { const s = document.getElementById('replay-slider'); s.value = String(v); s.dispatchEvent(new Event('input')); }, g);
          return waitFor(() => p.evaluate(([k, t]) => {
            const m = window.__mmsim, f = m.state.latest, r = m.replay;
            return r.inflight === 0 && r.run === k && m.state.hello.room.id === r.room && f && Math.abs(f.t - t) < 1e-9 ? f : null;
          }, [k, t]), 15000, `run ${k + 1} reaches t = ${t}`);
        };
        const cmp = (f, r, what) => {
          const pairs = [[f.macro.x, r.x_G_m, 'x_G'], [f.micro.y, r.y_g_m, 'y_g'], [f.micro.psi_deg, r.psi_deg, 'psi'],
            [f.cables.tension[1], r.tau_A2_N, 'tau_A2'], [f.cables.tension[6], r.tau_a3_N, 'tau_a3'],
            [f.disturbance.F_D[0], r.F_Dx_N, 'F_Dx'], [f.disturbance.F_D[1], r.F_Dy_N, 'F_Dy'], [f.disturbance.F_d[1], r.F_dy_N, 'F_dy']];
          for (const [a, b, n] of pairs) assert(Math.abs(a - b) <= 5e-9 * Math.abs(b) + 1e-12, `${what}: ${n} = ${a} in the browser, ${b} in mmsim run --replay`);
        };
        const a = await seekTo(4.0, 1, 1.0);   // run 2: the first run's micro step and gains kept, its own macro step
        cmp(a, rowAt(1, 1.0), 'run 2 at t = 1 s');
        assert(a.disturbance.F_d[1] === 5 && a.disturbance.F_D[0] === 300 && a.disturbance.F_D[1] === 400, `run 2 at 1 s: disturbances ${JSON.stringify(a.disturbance)}`);
        const b = await seekTo(4.5, 1, 1.5);   // after its clear_disturbances
        cmp(b, rowAt(1, 1.5), 'run 2 at t = 1.5 s');
        const c = await seekTo(6.0, 2, 1.0);   // run 3, after the reset: the scenario's own step only
        cmp(c, rowAt(2, 1.0), 'run 3 at t = 1 s');
        assert(c.disturbance.F_D[0] === 300 && c.disturbance.F_d[1] === 0, `run 3 at 1 s: disturbances ${JSON.stringify(c.disturbance)}`);
        const d = await seekTo(2.5, 0, 2.5);   // back to the first run
        cmp(d, rowAt(0, 2.5), 'run 1 at t = 2.5 s after seeking back');
        await waitFor(async () => /run 1 of 3/.test(await text(p, '#replay-time')), 2000, 'the time readout names the run');
        await p.click('#btn-room-leave');
        const rooms = await p.evaluate(() => window.__mmsim.conn.request({ type: 'list_rooms' }).then((r) => r.rooms.filter((x) => /^replay laps/.test(x.name)).length));
        assert(rooms <= 1, `${rooms} replay rooms left open (each run's room should close when the next opens)`);
        return `runs 2 and 3 and back to run 1 equal run --replay's rows to the frames' 9 digits (${laps.map((l) => l.length).join(' + ')} rows)`;
      } finally {
        fs.rmSync(dir, { recursive: true, force: true });
      }
    }, 60000);
  } finally {
    await ctx.close();
  }
}
