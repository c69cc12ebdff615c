// Browser tests of the dashboard's readability, honesty and tools, on the page of
// viewer.test.mjs (a live server; a 2 kN step on the macro platform is active, the gains and
// the resolver have been changed once). Each check reads what the page drew or produced.

import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { test, settled, assert, waitFor, sleep, text, request, deltaE2000 } from './harness.mjs';
import { editorMoves } from './trajectory.mjs';

const PLOTS = ['macroError', 'microError', 'tension', 'disturbance'];
const VIEWS = ['overview', 'closeup', 'error'];
// a tick label: a number with at most 4 significant digits, a space and an SI-prefixed unit
const TICK = /^-?\d{1,4}(\.\d{1,3})? (km|m|mm|µm|nm|°|mdeg|µdeg|kN|N|mN|µN|s|ms)$/;

export async function dashboardTests({ page, log, BIN }) {
  await test('plots: ≥ 3 labelled ticks per axis with SI prefixes, the window follows the run, one zero per pane', () => settled(async () => {
    const r = await page.evaluate((keys) => {
      const P = window.__mmsim.plotter;
      return keys.map((k) => {
        const u = P.instances[k];
        const d = P.defs[k];
        const zeros = d.axes.map((a) => u.valToPos(0, a.scale));
        return { k, ticks: u.axes.map((a) => (a._values || []).filter((v) => v !== '')), x: [u.scales.x.min, u.scales.x.max],
          t: [u.data[0][0], u.data[0][u.data[0].length - 1]], first: P.history.firstT, window: P.window, zeros, h: u.bbox.height / devicePixelRatio };
      });
    }, PLOTS);
    for (const p of r) {
      p.ticks.forEach((vals, i) => {
        assert(vals.length >= 3, `${p.k} axis ${i}: ${vals.length} tick labels (${JSON.stringify(vals)})`);
        for (const v of vals) assert(TICK.test(v), `${p.k} axis ${i}: tick "${v}" is not a short number with an SI unit`);
        const units = new Set(vals.map((v) => v.split(' ')[1]));
        assert(units.size === 1, `${p.k} axis ${i} mixes units: ${JSON.stringify(vals)}`);
      });
      // the window ends at the newest sample; it is the whole run while that fits in the window
      // (30 s), else the last 30 s filled from its start (a frame is 1/30 s)
      assert(Math.abs(p.x[1] - p.t[1]) < 1e-9, `${p.k}: x window ends at ${p.x[1]}, the newest sample is at ${p.t[1]}`);
      if (p.t[1] - p.first <= p.window) assert(Math.abs(p.x[0] - p.first) < 1e-9 && Math.abs(p.x[0] - p.t[0]) < 1e-9, `${p.k}: x window ${JSON.stringify(p.x)} is not the whole run ${JSON.stringify([p.first, p.t[1]])}`);
      else assert(Math.abs(p.x[1] - p.x[0] - p.window) < 1e-9 && p.t[0] >= p.x[0] && p.t[0] - p.x[0] < 0.1, `${p.k}: x window ${JSON.stringify(p.x)} for the last ${p.window} s, plotted from ${p.t[0]}`);
      assert(Math.abs(p.zeros[0] - p.zeros[1]) < 0.5, `${p.k}: the two y axes put 0 at ${p.zeros[0].toFixed(1)} and ${p.zeros[1].toFixed(1)} px`);
    }
    // the micro force is zero while F_D = 2 kN: its line lies on the zero line of the pane
    const z = await page.evaluate(() => {
      const u = window.__mmsim.plotter.instances.disturbance;
      const n = u.data[0].length - 1;
      return { FD: u.data[1][n], Fd: u.data[3][n], yFd: u.valToPos(u.data[3][n], 'Nmicro'), zero: u.valToPos(0, 'Nmacro'), yFD: u.valToPos(u.data[1][n], 'Nmacro') };
    });
    assert(z.FD === 2000 && z.Fd === 0, `expected F_D 2000 N and F_d 0, plotted ${z.FD}, ${z.Fd}`);
    assert(Math.abs(z.yFd - z.zero) < 0.5 && Math.abs(z.yFD - z.zero) > 40, `F_d = 0 drawn at ${z.yFd.toFixed(1)} px, the zero line at ${z.zero.toFixed(1)} px, 2 kN at ${z.yFD.toFixed(1)} px`);
    return r.map((p) => `${p.k}: ${p.ticks.map((v) => v.length).join('/')} ticks (${p.ticks[1].slice(0, 3).join(', ')}…)`).join('; ');
  }));

  await test('the 8 cable colours differ by ΔE2000 ≥ 20 and are the same in the views, the tension plot and its legend', () => settled(async () => {
    const c = await page.evaluate(() => {
      const m = window.__mmsim;
      const u = m.plotter.instances.tension;
      const markers = [...u.root.querySelectorAll('.u-legend .u-series')].slice(1).map((tr) => getComputedStyle(tr.querySelector('.u-marker')).borderColor);
      const strokes = u.series.slice(1).map((s, i) => s._stroke || s.stroke(u, i + 1));
      return { cables: m.theme.cables.slice(), markers, strokes };
    });
    let worst = Infinity, pair = '';
    for (let i = 0; i < 8; i++) for (let j = i + 1; j < 8; j++) {
      const d = deltaE2000(c.cables[i], c.cables[j]);
      if (d < worst) { worst = d; pair = `${i}/${j}`; }
    }
    assert(worst >= 20, `cables ${pair} differ by ΔE2000 ${worst.toFixed(1)} < 20`);
    for (let i = 0; i < 8; i++) {
      assert(deltaE2000(c.strokes[i], c.cables[i]) < 1, `tension plot series ${i} stroke ${c.strokes[i]} ≠ cable colour ${c.cables[i]}`);
      assert(deltaE2000(c.markers[i], c.cables[i]) < 1, `legend marker ${i} ${c.markers[i]} ≠ cable colour ${c.cables[i]}`);
    }
    // pixels: each cable of the close-up drawn in its colour somewhere along it
    const hits = await page.evaluate(() => {
      const m = window.__mmsim, v = m.views.closeup, st = m.state.latest;
      const p = Object.assign({ R_a: 10, R_b: 2, theta_a_deg: [-45, 45, 135, -135], theta_b_deg: [45, -45, -135, 135] }, m.state.hello.params);
      const D = Math.PI / 180, G = st.macro, g = st.micro;
      const rot = (R, deg, x, y, a) => [x + R * Math.cos((deg + a) * D), y + R * Math.sin((deg + a) * D)];
      const ctx = v.canvas.getContext('2d');
      const img = ctx.getImageData(0, 0, v.canvas.width, v.canvas.height);
      const out = [];
      for (let i = 0; i < 4; i++) {
        const a = rot(p.R_a, p.theta_a_deg[i], G.x, G.y, G.phi_deg), b = rot(p.R_b, p.theta_b_deg[i], g.x, g.y, g.psi_deg);
        const want = m.theme.cables[4 + i];
        const n = parseInt(want.slice(1), 16), W = [(n >> 16) & 255, (n >> 8) & 255, n & 255];
        let best = 1e9;
        for (let f = 0.15; f <= 0.85; f += 0.05) {
          const X = v.X(a[0] + f * (b[0] - a[0])) * v.dpr, Y = v.Y(a[1] + f * (b[1] - a[1])) * v.dpr;
          for (let dy = -2; dy <= 2; dy++) for (let dx = -2; dx <= 2; dx++) {
            const k = ((Math.round(Y) + dy) * img.width + Math.round(X) + dx) * 4;
            best = Math.min(best, Math.abs(img.data[k] - W[0]) + Math.abs(img.data[k + 1] - W[1]) + Math.abs(img.data[k + 2] - W[2]));
          }
        }
        out.push(best);
      }
      return out;
    });
    hits.forEach((d, i) => assert(d <= 30, `micro cable a${i + 1}: no pixel along it has its colour (closest differs by ${d})`));
    return `smallest ΔE2000 ${worst.toFixed(1)} (cables ${pair}); plot, legend and view pixels match`;
  }));

  await test('event markers on every plot: disturbance on, gains changed, resolver changed', async () => {
    const m = await page.evaluate((keys) => keys.map((k) => [k, window.__mmsim.plotter.drawnMarkers[k] || []]), PLOTS);
    for (const [k, list] of m) {
      const kinds = new Set(list.map((x) => x.kind));
      for (const want of ['disturbance', 'gains', 'resolver']) assert(kinds.has(want), `${k}: no "${want}" marker among ${JSON.stringify(list.map((x) => x.label))}`);
    }
    // the markers sit at the events' times
    const ev = log.received.filter((x) => x.type === 'event' && x.event === 'gains_changed').pop();
    const g = m[0][1].find((x) => x.kind === 'gains');
    assert(Math.abs(g.t - ev.t) < 1e-9, `gains marker at t = ${g.t}, the event at ${ev.t}`);
    return m.map(([k, l]) => `${k}: ${l.length}`).join(', ');
  });

  await test('hover readout: the legend shows the plotted values under the pointer', async () => {
    const box = await page.locator('#plot-tension .u-over').boundingBox();
    await page.mouse.move(box.x + box.width * 0.4, box.y + box.height / 2);
    const r = await waitFor(() => page.evaluate(() => {
      const u = window.__mmsim.plotter.instances.tension;
      const i = u.cursor.idx;
      if (i === null || i === undefined) return null;
      const vals = [...u.root.querySelectorAll('.u-legend .u-series .u-value')].map((e) => e.textContent);
      return { i, n: u.data[0].length, t: u.data[0][i], vals, A1: u.data[1][i], x: u.cursor.left, xt: u.valToPos(u.data[0][i], 'x') };
    }), 1000, 'cursor over the tension plot');
    await page.mouse.move(0, 0);
    assert(r.i < r.n - 1, `the legend still shows the newest sample (${r.i} of ${r.n})`);
    assert(r.vals[0] === `${r.t.toFixed(2)} s`, `legend time "${r.vals[0]}" is not the hovered sample's ${r.t}`);
    const shown = Number(r.vals[1].split(' ')[0]) * (r.vals[1].endsWith(' kN') ? 1000 : 1);
    assert(Math.abs(shown - r.A1) <= Math.max(1e-6, Math.abs(r.A1) * 0.01), `legend A1 "${r.vals[1]}" vs plotted ${r.A1}`);
    return `at t = ${r.t.toFixed(2)} s: ${r.vals.slice(1, 4).join(', ')}`;
  });

  await test('no two labels overlap in any view (with both disturbance arrows); captions and menus are not cut at 1440 px', async () => {
    await page.selectOption('#dist-target', 'micro');
    await page.selectOption('#dist-kind', 'step');
    await page.fill('#dist-magnitude', '20');
    await page.fill('#dist-direction', '45');
    await page.click('#btn-inject');
    await waitFor(async () => /added/.test(await text(page, '#dist-msg')), 2000, 'micro step acknowledged');
    await sleep(300);
    let checked = 0;
    for (let k = 0; k < 5; k++) {
      const boxes = await page.evaluate((ids) => ids.map((id) => [id, window.__mmsim.views[id].labels]), VIEWS);
      for (const [id, ls] of boxes) {
        for (let i = 0; i < ls.length; i++) for (let j = i + 1; j < ls.length; j++) {
          const a = ls[i], b = ls[j];
          const o = a.x < b.x + b.w - 0.5 && b.x < a.x + a.w - 0.5 && a.y < b.y + b.h - 0.5 && b.y < a.y + a.h - 0.5;
          assert(!o, `${id}: "${a.text}" overlaps "${b.text}"`);
        }
        if (id === 'closeup') assert(ls.some((l) => /^F_D/.test(l.text)) && ls.some((l) => /^F_d/.test(l.text)), `close-up lacks the F_D / F_d labels: ${ls.map((l) => l.text)}`);
        checked += ls.length;
      }
      await sleep(200);
    }
    const cut = await page.evaluate(() => {
      const bad = [];
      for (const el of document.querySelectorAll('figcaption, .plot h2, .panel h2, .panel h3, label, button')) {
        if (el.offsetParent && el.scrollWidth > el.clientWidth + 1) bad.push(el.textContent.trim());
      }
      const ctx = document.createElement('canvas').getContext('2d');
      for (const s of document.querySelectorAll('select')) {
        const cs = getComputedStyle(s);
        ctx.font = `${cs.fontSize} ${cs.fontFamily}`;
        for (const o of s.options) if (ctx.measureText(o.text).width > s.clientWidth - 28) bad.push(`${s.id}: "${o.text}"`);
      }
      return bad;
    });
    assert(cut.length === 0, `cut off at 1440 px: ${JSON.stringify(cut)}`);
    return `${checked} label boxes in 5 frames, none overlapping`;
  });

  await test('notices are transient and do not move the layout; a refused command is shown in one place only', async () => {
    const before = await page.evaluate(() => document.getElementById('views').getBoundingClientRect().toJSON());
    await page.evaluate(() => window.__mmsim.controls.onClientError('a test notice'));
    await waitFor(() => page.locator('#notices .notice').first().isVisible(), 1000, 'notice shown');
    const during = await page.evaluate(() => document.getElementById('views').getBoundingClientRect().toJSON());
    assert(JSON.stringify(before) === JSON.stringify(during), `the views moved: ${JSON.stringify(before)} → ${JSON.stringify(during)}`);
    await waitFor(async () => (await page.locator('#notices .notice').count()) === 0, 9000, 'the notice goes by itself');
    await page.fill('#gain-micro-kp', '-3');
    await page.click('#btn-gain-micro');
    const msg = await waitFor(async () => { const t = await text(page, '#gain-micro-msg'); return /kp\[0\]/.test(t) ? t : null; }, 2000, 'the form shows the server\'s error');
    const places = await page.evaluate((m) => [...document.querySelectorAll('body *')].filter((e) => e.children.length === 0 && e.textContent.includes(m)).map((e) => e.id || e.className || e.tagName), msg);
    assert(places.length === 1 && places[0] === 'gain-micro-msg', `the error "${msg}" is shown in ${JSON.stringify(places)}`);
    await page.fill('#gain-micro-kp', '1e5');
    return `layout unmoved; "${msg}" only in #gain-micro-msg`;
  });

  await test('canvases have role img and labels that describe the current state', async () => {
    const a = await waitFor(() => page.evaluate((ids) => {
      const out = ids.map((id) => { const c = document.getElementById(`view-${id}`); return [c.getAttribute('role'), c.getAttribute('aria-label')]; });
      return out.every(([r, l]) => r === 'img' && /(at|macro) /.test(l || '')) ? out : null;
    }, VIEWS), 2000, 'every canvas role="img" with a state description');
    assert(/macro platform at x/.test(a[0][1]) && /micro platform at x/.test(a[1][1]) && /macro .*micro/.test(a[2][1]), `labels: ${JSON.stringify(a)}`);
    return a.map((x) => `"${x[1].slice(0, 50)}…"`).join(' ');
  });

  await test('keyboard: space pauses and resumes, s steps, ? shows the help with the three scales, Esc closes it', async () => {
    await page.locator('#view-overview').click();
    await page.keyboard.press(' ');
    await waitFor(async () => (await text(page, '#run-state')) === 'paused', 1500, 'space paused');
    await sleep(200);
    const t1 = Number(await text(page, '#sim-time'));
    await page.fill('#step-dt', '0.2');
    await page.locator('#view-overview').click();
    await page.keyboard.press('s');
    const t2 = await waitFor(async () => { const v = Number(await text(page, '#sim-time')); return Math.abs(v - t1) > 1e-6 ? v : null; }, 2000, 's stepped');
    assert(Math.abs(t2 - t1 - 0.2) < 0.002, `s moved time ${t1} → ${t2}, not by 0.2`);
    await page.focus('#step-dt');
    await page.keyboard.press('s');   // typed into the field, not a step
    await sleep(400);
    assert(Number(await text(page, '#sim-time')) === t2, 'a key typed into a field stepped the simulation');
    await page.fill('#step-dt', '0.1');
    await page.locator('#view-overview').click();
    await page.keyboard.press('?');
    await waitFor(() => page.locator('#help').isVisible(), 1000, '? shows the help');
    const items = await page.locator('#help-scales li').allTextContents();
    assert(items.length === 3 && /Overview/.test(items[0]) && /Close-up/.test(items[1]) && /Tracking error/.test(items[2]), `help scales: ${JSON.stringify(items)}`);
    await page.keyboard.press('Escape');
    await waitFor(async () => !(await page.locator('#help').isVisible()), 1000, 'Esc closes the help');
    await page.keyboard.press(' ');
    await waitFor(async () => (await text(page, '#run-state')) === 'running', 1500, 'space resumed');
    return `paused at ${t1}, s → ${t2}; help: "${items[2].slice(0, 60)}…"`;
  });

  await test('trajectory editor (paper robot): rows by body sent as the body-named set_trajectory are followed; the server\'s error marks the field', async () => {
    // webtest has one waypoint: a row for macro and one for micro
    return editorMoves(page, { body: 'macro', j: 0, loadRows: 2, move: [0.3, -0.2], rot: [2], badRot: 200 });
  });

  await test('warning when the micro platform nears its workspace limit', async () => {
    // micro 4.6 m off the macro centre: its corners at 6.0 m, 85 % of the winch square
    const r = await request(page, { type: 'set_trajectory', relative: true, waypoints: [
      { t: 0, macro: { x: 0.3, y: -0.2, phi_deg: 2 } }, { t: 1, macro: { x: 0.3, y: -0.2, phi_deg: 2 }, micro: { x: 4.9, y: -0.2, psi_deg: 2 } }] });
    assert(r.type === 'ack', `set_trajectory: ${JSON.stringify(r)}`);
    const w = await waitFor(async () => { const t = await text(page, '#warnings'); return /desired micro pose at \d+ % of its workspace/.test(t) ? t : null; }, 3000, 'header warns about the micro workspace');
    // the actual platform, at that place, is warned about too (checked on the page's own geometry)
    const actual = await page.evaluate(() => {
      const m = window.__mmsim, f = m.state.latest;
      return m.views.closeup.constructor.name && m.workspaceUse(m.geometry(m.state.hello, { macro: f.macro, micro: { x: f.macro.x + 4.6, y: f.macro.y, psi_deg: f.macro.phi_deg } }));
    });
    assert(actual.micro > 0.8 && actual.micro < 1, `a micro platform 4.6 m off centre uses ${actual.micro} of its workspace`);
    const back = await request(page, { type: 'set_trajectory', relative: true, waypoints: [{ t: 0, macro: { x: 0.3, y: -0.2, phi_deg: 2 } }, { t: 1, macro: { x: 0, y: 0, phi_deg: 0 } }] });
    assert(back.type === 'ack', 'could not bring the micro platform back');
    await waitFor(async () => (await text(page, '#warnings')) === '', 5000, 'the warning goes when the desired pose is back');
    return `"${w}"; 4.6 m off centre: ${(100 * actual.micro).toFixed(0)} %`;
  });

  await test('export: CSV of a plot equals its plotted series; PNG of a view and a plot; the scenario as JSON that mmsim run accepts', async () => {
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'mmsim-export-'));
    try {
      await page.click('#btn-pause');
      await waitFor(async () => (await text(page, '#run-state')) === 'paused', 1500, 'paused for a still picture');
      await sleep(300);
      const get = async (sel) => {
        const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 10000 }), page.click(sel)]);
        const file = path.join(dir, dl.suggestedFilename());
        await dl.saveAs(file);
        return file;
      };
      const csvFile = await get('[data-csv="tension"]');
      const plotted = await page.evaluate(() => window.__mmsim.plotter.instances.tension.data);
      const lines = fs.readFileSync(csvFile, 'utf8').trimEnd().split('\n');
      const head = lines[0].split(',');
      assert(head.length === 9 && head[0] === 't_s' && head[1] === 'A1_N' && head[8] === 'a4_N', `CSV header ${lines[0]}`);
      assert(lines.length - 1 === plotted[0].length, `CSV has ${lines.length - 1} rows, the plot ${plotted[0].length}`);
      lines.slice(1).forEach((l, i) => {
        const v = l.split(',').map(Number);
        v.forEach((x, j) => assert(x === plotted[j][i], `CSV row ${i} column ${j}: ${x} ≠ plotted ${plotted[j][i]}`));
      });
      const allFile = await get('#btn-export-csv');
      const all = fs.readFileSync(allFile, 'utf8').trimEnd().split('\n');
      assert(all.length === lines.length && all[0].split(',').length === 1 + 3 + 3 + 8 + 4, `plotted CSV: ${all.length} lines, header ${all[0]}`);
      const png = [];
      for (const sel of ['[data-png="view-closeup"]', '[data-png="plot-macro-error"]']) {
        const f = await get(sel);
        const b = fs.readFileSync(f);
        assert(b.slice(1, 4).toString() === 'PNG' && b.length > 2000, `${path.basename(f)} is not a PNG (${b.length} bytes)`);
        png.push(`${path.basename(f)} ${b.readUInt32BE(16)}×${b.readUInt32BE(20)}`);
      }
      const scFile = await get('#btn-export-scenario');
      const sc = JSON.parse(fs.readFileSync(scFile, 'utf8'));
      const hello = log.received.filter((m) => m.type === 'hello').pop();
      assert(sc.gains.macro.kp[0] === 2e6 && sc.resolver === 'pinv' && sc.trajectory.waypoints.length === 2 && sc.duration === hello.scenario.duration,
        `scenario JSON does not carry the state in force: ${JSON.stringify(sc).slice(0, 300)}`);
      const short = path.join(dir, 'short.json');
      fs.writeFileSync(short, JSON.stringify(Object.assign({}, sc, { duration: 0.2 })));
      const run = spawnSync(BIN, ['run', '--scenario', short, '--out', path.join(dir, 'run')], { encoding: 'utf8', timeout: 20000 });
      assert(run.status === 0, `mmsim run refused the exported scenario: ${run.stderr}`);
      return `${lines.length - 1} CSV rows equal to the plot; ${png.join(', ')}; ${path.basename(scFile)} runs`;
    } finally {
      fs.rmSync(dir, { recursive: true, force: true });
      await page.click('#btn-resume').catch(() => {});
    }
  }, 30000);

  await test('time scale 0: frames at the top rate, the header\'s time is the plot\'s', async () => {
    // the frame rates are counts in the same sampling loop before (time scale 1) and after
    // (time scale 0), not frames per second of the page's clock: the machine may be loaded
    const sampleLoop = async () => {
      const s0 = log.states, samples = [];
      for (let k = 0; k < 10; k++) {
        samples.push(await page.evaluate(() => ({ head: Number(document.getElementById('sim-time').textContent), plot: window.__mmsim.plotter.xRange[1] })));
        await sleep(100);
      }
      return { frames: log.states - s0, samples };
    };
    const before = await sampleLoop();
    const n0 = log.sent.length;
    await page.fill('#time-scale', '0');
    await page.click('#btn-time-scale');
    const sub = await waitFor(() => log.sent.slice(n0).find((m) => m.type === 'subscribe'), 2000, 'the page subscribes at a higher rate');
    const hello = log.received.filter((m) => m.type === 'hello').pop();
    assert(sub.rate_hz === hello.rates.max_hz, `subscribed at ${sub.rate_hz} Hz, the server's top rate is ${hello.rates.max_hz}`);
    await sleep(800);
    const { frames, samples } = await sampleLoop();
    for (const s of samples) assert(Math.abs(s.head - s.plot) < 0.0015, `header t = ${s.head} while the plot ends at ${s.plot}`);
    const n1 = log.sent.length;
    await page.fill('#time-scale', '1');
    await page.click('#btn-time-scale');
    const back = await waitFor(() => log.sent.slice(n1).find((m) => m.type === 'subscribe'), 2000, 'back to the normal rate');
    assert(back.rate_hz === hello.rates.default_hz, `subscribed back at ${back.rate_hz} Hz`);
    assert(before.frames > 0 && frames > 1.3 * before.frames,
      `${frames} frames in the sampling loop at time scale 0, ${before.frames} at time scale 1`);
    return `${frames} frames in the sampling loop at time scale 0, ${before.frames} at 1; header = plot end in 10 samples (t ≈ ${samples[9].head})`;
  });

  await test('after a reset the tracking-error scale starts again from the new run', async () => {
    const before = await page.evaluate(() => window.__mmsim.views.error.range);
    assert(before >= 1e-4, `the error view's range ${before} m before the reset (the 2 kN step should have made it large)`);
    await page.fill('#gain-micro-kp', '2e5');
    await page.fill('#gain-micro-kd', '1e7');
    await page.click('#btn-gain-micro');
    await waitFor(async () => /applied/.test(await text(page, '#gain-micro-msg')), 2000, 'micro gains applied');
    await page.click('#btn-reset');
    await waitFor(async () => /reset at t = [0-9.]+ s: the scenario's own values are back/.test(await text(page, '#gain-micro-msg')), 2000, 'after the reset the gain form no longer says "applied"');
    await waitFor(async () => /k_p = 1e5/.test(await text(page, '#gain-micro-current')), 2000, 'the form shows the scenario\'s micro gains again');
    const after = await waitFor(async () => {
      const r = await page.evaluate(() => ({ range: window.__mmsim.views.error.range, e: window.__mmsim.state.latest.error, t: window.__mmsim.state.latest.t }));
      return r.t < 2 && r.range < before / 20 ? r : null;
    }, 2000, 'the error view range shrinks at once');
    const mag = Math.max(Math.hypot(after.e.macro.x, after.e.macro.y), Math.hypot(after.e.micro.x, after.e.micro.y));
    assert(after.range >= mag && after.range <= Math.max(20 * mag, 1e-6), `range ${after.range} m for an error of ${mag} m`);
    return `range ${before.toExponential(1)} m → ${after.range.toExponential(1)} m at t = ${after.t.toFixed(2)} s`;
  });
}
