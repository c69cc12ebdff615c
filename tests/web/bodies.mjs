// Browser tests of the per-body controls in a room of a robot with a third body (the three-body
// chain, robots/chain-3.json, uploaded with its scenario): the gain editor has a form for every
// body (bodies 0 and 1 by their names, the third by a picker), and the disturbance panel puts a
// full wrench on the third body by name; the server acknowledges both and its frames and events
// show them.

import fs from 'node:fs';
import path from 'node:path';
import { test, assert, waitFor, text } from './harness.mjs';

export async function bodyPanelTests({ browser, URL_, root, hello }) {
  if (!hello.room) { console.log('SKIP  per-body controls: this server has no rooms'); return; }
  const sc = JSON.parse(fs.readFileSync(path.join(root, 'scenarios/chain-3.json'), 'utf8'));
  sc.robot = JSON.parse(fs.readFileSync(path.join(root, 'robots/chain-3.json'), 'utf8'));
  sc.name = 'chain-live';
  const ctx = await browser.newContext({ viewport: { width: 1440, height: 900 }, deviceScaleFactor: 1 });
  const p = await ctx.newPage();
  const errors = [];
  p.on('pageerror', (e) => errors.push(e.message));
  p.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  try {
    await test('a robot of three bodies (chain-3): a gain form and an error plot per body, the third\'s gains acknowledged; a wrench [fx, fy, fz, mx, my, mz] on the third body by name in the frames', async () => {
      await p.goto(URL_, { waitUntil: 'load', timeout: 15000 });
      await waitFor(async () => (await text(p, '#conn-status')) === 'connected', 6000, 'connected');
      await p.selectOption('#room-source', 'upload');
      await p.setInputFiles('#room-file', { name: 'chain-live.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(sc)) });
      await p.selectOption('#room-clock', 'realtime');
      await p.click('#btn-room-create');
      await waitFor(async () => (await text(p, '#scenario-name')) === 'chain-live', 8000, 'joined the chain-3 room');
      await waitFor(() => p.evaluate(() => { const f = window.__mmsim.state.latest; return f && f.bodies && f.bodies.length === 3 && f.t > 0.1; }), 8000, 'its frames');
      const vis = await p.evaluate(() => ['view-space', 'view-overview'].map((id) => !!document.getElementById(id).offsetParent));
      assert(vis[0] && !vis[1], `a dim-3 robot should show the 3-D views: ${JSON.stringify(vis)}`);
      const forms = await p.evaluate(() => ({ names: [document.getElementById('gain-macro-name').textContent, document.getElementById('gain-micro-name').textContent],
        more: [...document.querySelectorAll('#gain-body option')].map((o) => o.value), shown: !document.getElementById('gain-form-body').hidden }));
      assert(JSON.stringify(forms.names) === '["LCM","CPM"]' && JSON.stringify(forms.more) === '["tip"]' && forms.shown, `gain forms ${JSON.stringify(forms)}`);
      // the third body's error has a plot of its own, with CSV and PNG buttons
      const tipPlot = await waitFor(() => p.evaluate(() => {
        const u = window.__mmsim.plots.body2Error, el = document.getElementById('plot-body2-error');
        if (!u || !el || u.data[0].length < 3) return null;
        return { heading: el.querySelector('h2 span').textContent, labels: u.series.slice(1).map((x) => x.label), last: u.data.slice(1).map((c) => c[c.length - 1]) };
      }), 4000, 'the tip\'s error plot');
      assert(tipPlot.heading === 'Tip error' && tipPlot.labels.join(',') === '|e|,e_x,e_y,e_z,rot' && tipPlot.last.every((v) => typeof v === 'number'), `the tip's plot ${JSON.stringify(tipPlot)}`);
      const [dl] = await Promise.all([p.waitForEvent('download', { timeout: 10000 }), p.click('#plot-body2-error [data-csv]')]);
      const csvHead = fs.readFileSync(await dl.path(), 'utf8').split('\n')[0];
      assert(csvHead === 't_s,|e|_m,e_x_m,e_y_m,e_z_m,rot_deg', `the tip plot's CSV header ${csvHead}`);
      await p.locator('#panel-gains').scrollIntoViewIfNeeded();
      await p.selectOption('#gain-body', 'tip');
      await p.fill('#gain-body-kp', '3e4');
      await p.click('#btn-gain-body');
      await waitFor(async () => /acknowledged/.test(await text(p, '#gain-body-msg')), 4000, 'the tip\'s gains acknowledged');
      const kp = await waitFor(() => p.evaluate(() => { const g = window.__mmsim.state.gains.tip; return g && g.kp.every((v) => v === 3e4) ? g.kp : null; }), 3000, 'the tip\'s gains in force');
      assert(kp.length === 6, `tip kp ${JSON.stringify(kp)}`);
      await waitFor(async () => /k_p = 3e4 ·/.test(await text(p, '#gain-body-current')), 3000, 'the form shows the server\'s gains');
      await waitFor(async () => /tip gains: k_p = 3e4/.test(await text(p, '#event-log')), 3000, 'the event log names the tip');
      // the disturbance panel: a target per body, the full wrench on the third
      const targets = await p.evaluate(() => [...document.querySelectorAll('#dist-target option')].map((o) => o.value));
      assert(JSON.stringify(targets) === '["LCM","CPM","tip"]', `disturbance targets ${JSON.stringify(targets)}`);
      await p.locator('#panel-dist').scrollIntoViewIfNeeded();
      await p.selectOption('#dist-target', 'tip');
      await p.selectOption('#dist-kind', 'step');
      await p.fill('#dist-magnitude', '100');
      await p.fill('#dist-direction', '0');
      await p.fill('#dist-fz', '500');
      await p.fill('#dist-mxy', '10, 20');
      await p.fill('#dist-torque', '30');
      await p.fill('#dist-duration', '0');
      await p.click('#btn-inject');
      await waitFor(async () => /added/.test(await text(p, '#dist-msg')), 4000, 'the wrench on the tip acknowledged');
      const F = await waitFor(() => p.evaluate(() => { const F = window.__mmsim.state.latest?.disturbance?.F_ext?.[2]; return F && F[2] === 500 ? F : null; }), 4000, 'the wrench in a frame');
      assert(JSON.stringify(F) === '[100,0,500,10,20,30]', `F_ext of the tip ${JSON.stringify(F)}`);
      // the disturbance plot has the tip's f_x, f_y too (the right axis, with the CPM's)
      const plotted = await waitFor(() => p.evaluate(() => {
        const u = window.__mmsim.plots.disturbance, k = u.series.findIndex((x) => x.label === 'tip f_x');
        return k > 0 && u.data[k][u.data[k].length - 1] === 100 ? { labels: u.series.slice(1).map((x) => x.label), scale: u.series[k].scale } : null;
      }), 4000, 'the tip\'s f_x = 100 N plotted');
      assert(plotted.labels.length === 6 && plotted.scale === 'Nmicro', `disturbance series ${JSON.stringify(plotted)}`);
      const F0 = await p.evaluate(() => window.__mmsim.state.latest.disturbance.F_ext.slice(0, 2).map((w) => w.slice(2)));
      assert(F0.every((w) => w.every((v) => v === 0)), `the other bodies got a wrench too: ${JSON.stringify(F0)}`);
      await p.click('#btn-room-leave');
      await waitFor(async () => (await p.evaluate(() => document.getElementById('gain-form-body').hidden && !document.getElementById('plot-body2-error'))), 8000, 'back in main: no third gain form, no third error plot');
      assert(errors.length === 0, `console errors: ${JSON.stringify(errors)}`);
      return `tip plot ${tipPlot.labels.length} series, CSV "${csvHead}"; gain forms LCM, CPM, tip; tip kp ${JSON.stringify(kp)}; F_ext of the tip ${JSON.stringify(F)}`;
    }, 40000);
  } finally {
    await ctx.close();
  }
}
