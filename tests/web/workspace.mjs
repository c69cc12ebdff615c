// Browser tests of the Workspace view (web/js/workspace.js): a real map of `mmsim workspace`
// (the LAR over a 800 m sky, 32 points, 16 of them infeasible), loaded into the panel, drawn as
// the polar map with every infeasible point crossed out; a click on a point opens a room of the
// real server whose desired poses are the point's (the LCM on the sphere, the CPM 15 m below).

import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { test, assert, waitFor, text } from './harness.mjs';

export async function workspaceTests({ browser, URL_, root, BIN, hello }) {
  if (!BIN) { console.log('SKIP  workspace view: no mmsim binary given (MMSIM_BIN)'); return; }
  const tmp = fs.mkdtempSync(path.join(process.env.TMPDIR || os.tmpdir(), 'mmsim-ws-'));
  const spec = { scenario: path.join(root, 'scenarios/lar-spatial.json'), body: 'LCM',
    sky: { radius: 800, zenith_deg: [0, 60, 4], azimuth_deg: [0, 315, 8] }, checks: ['static'], hold_s: 20 };
  fs.writeFileSync(path.join(tmp, 'spec.json'), JSON.stringify(spec));
  const run = spawnSync(BIN, ['workspace', path.join(tmp, 'spec.json'), '--out', path.join(tmp, 'out')], { encoding: 'utf8', timeout: 60000 });
  const ctx = await browser.newContext({ viewport: { width: 1440, height: 900 }, deviceScaleFactor: 1 });
  const p = await ctx.newPage();
  const errors = [];
  p.on('pageerror', (e) => errors.push(e.message));
  p.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  try {
    const csv = run.status === 0 ? fs.readFileSync(path.join(tmp, 'out/workspace.csv'), 'utf8') : '';
    const specOut = run.status === 0 ? fs.readFileSync(path.join(tmp, 'out/workspace.spec.json'), 'utf8') : '';
    const infeasible = csv.split('\n').filter((l) => /,ok,0,/.test(l)).length;

    await test('workspace view: a real workspace.csv is drawn as the polar map, its infeasible points crossed out, no console errors', async () => {
      assert(run.status === 0, `mmsim workspace failed: ${run.stderr}`);
      assert(infeasible === 16, `the map has ${infeasible} infeasible points, 16 expected`);
      await p.goto(URL_, { waitUntil: 'load', timeout: 15000 });
      await waitFor(async () => (await text(p, '#conn-status')) === 'connected', 6000, 'connected');
      await p.setInputFiles('#ws-spec', { name: 'workspace.spec.json', mimeType: 'application/json', buffer: Buffer.from(specOut) });
      await p.setInputFiles('#ws-csv', { name: 'workspace.csv', mimeType: 'text/csv', buffer: Buffer.from(csv) });
      await waitFor(async () => /32 points \(sky\), 16 of 32 feasible, 0 failed/.test(await text(p, '#ws-msg')), 4000, 'the map loaded');
      const s = await p.evaluate(() => {
        const v = window.__mmsim.workspace.view, cv = document.getElementById('ws-canvas');
        const g = cv.getContext('2d'), d = g.getImageData(0, 0, cv.width, cv.height).data;
        let viridis = 0, black = 0;
        for (let i = 0; i < d.length; i += 4) {
          const [r, gg, b] = [d[i], d[i + 1], d[i + 2]];
          if (r < 30 && gg < 30 && b < 30) black++;
          else if (!(r === gg && gg === b)) viridis++;
        }
        return { cells: v.cells.length, label: cv.getAttribute('aria-label'), viridis, total: d.length / 4,
          options: [...document.getElementById('ws-column').options].map((o) => o.value), column: document.getElementById('ws-column').value, black };
      });
      assert(s.cells === 32, `${s.cells} cells drawn`);
      assert(/16 infeasible/.test(s.label), `canvas label "${s.label}"`);
      assert(s.options.join() === 'feasible,tau_min_N,tau_max_N,margin_N,margin_frac' && s.column === 'margin_N', `columns ${s.options} (${s.column})`);
      assert(s.viridis > 0.2 * s.total && s.black > 100, `ink: ${s.viridis} coloured, ${s.black} black of ${s.total}`);
      // the feasible column is 1 inside, 0 outside: both ends of the scale
      await p.selectOption('#ws-column', 'feasible');
      const lbl = await p.getAttribute('#ws-canvas', 'aria-label');
      assert(/values 0\.00 to 1\.00/.test(lbl), `feasible map label "${lbl}"`);
      assert(errors.length === 0, `console errors: ${JSON.stringify(errors)}`);
      return `${s.cells} cells, ${infeasible} crossed out, ${(100 * s.viridis / s.total).toFixed(0)} % coloured`;
    }, 60000);

    await test('workspace view: a click on the point at zenith 20 deg, azimuth 0 opens a room of the real server holding that pose', async () => {
      if (!hello.room) return 'skipped: this server has no rooms';
      await p.selectOption('#ws-clock', 'lockstep');
      const at = await p.evaluate(() => {
        const m = window.__mmsim.workspace, i = m.map.rows.findIndex((r) => r.coord[0] === 20 && r.coord[1] === 0);
        return m.view.cells.find((c) => c.i === i);
      });
      await p.click('#ws-canvas', { position: { x: at.x, y: at.y } });
      await waitFor(async () => /zenith 20 deg, azimuth 0 deg/.test(await text(p, '#room-current')), 10000, 'joined the point\'s room');
      assert(/zenith_deg 20, azimuth_deg 0: ok; feasible 1/.test(await text(p, '#ws-point')), `readout "${await text(p, '#ws-point')}"`);
      await p.click('#btn-step');
      const b = await waitFor(async () => p.evaluate(() => { const l = window.__mmsim.state.latest; return l && l.bodies && l.bodies.length === 2 && l.bodies[0].name === 'LCM' ? l.bodies : null; }), 8000, 'a state of the room');
      const z = 20 * Math.PI / 180, want = [800 * Math.sin(z), 0, 800 * Math.cos(z)];
      for (let k = 0; k < 3; k++) {
        assert(Math.abs(b[0].p_des[k] - want[k]) < 1e-3, `LCM p_des ${b[0].p_des} vs ${want}`);
        assert(Math.abs(b[1].p_des[k] - (want[k] - (k === 2 ? 15 : 0))) < 1e-3, `CPM p_des ${b[1].p_des}`);
      }
      assert(errors.length === 0, `console errors: ${JSON.stringify(errors)}`);
      return `LCM desired at (${b[0].p_des.map((v) => v.toFixed(2)).join(', ')}) m`;
    }, 40000);
  } finally {
    await ctx.close();
    fs.rmSync(tmp, { recursive: true, force: true });
  }
}
