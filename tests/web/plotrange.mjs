// Browser tests of the plots' y ranges and the header's wording, in rooms of the real server:
// every series of every plot lies inside its axis's range and spans a visible share of it (the
// paper run's micro error of a few µm must not read as zero beside an angle error of the other
// sign, before and after a restart); the header and the resolver name the paper only in a room
// of the paper's robot; six gains fit their fields; axis titles say what they are.

import fs from 'node:fs';
import path from 'node:path';
import { test, assert, waitFor, sleep, text, request } from './harness.mjs';

/** For every plot and series: [key, label, in range?, share of the axis spanned from 0, the
 *  series' peak over its axis's largest peak]. */
async function seriesOnAxes(p) {
  return p.evaluate(() => {
    const P = window.__mmsim.plotter, out = [];
    for (const [k, u] of Object.entries(P.instances)) {
      const d = P.defs[k];
      const peak = {};
      d.series.forEach((s, i) => {
        for (const v of u.data[i + 1]) if (v !== null) peak[s.scale] = Math.max(peak[s.scale] || 0, Math.abs(v));
      });
      d.series.forEach((s, i) => {
        const vals = u.data[i + 1].filter((v) => v !== null);
        if (!vals.length) return;
        const lo = u.scales[s.scale].min, hi = u.scales[s.scale].max, span = hi - lo;
        const vmin = Math.min(0, ...vals), vmax = Math.max(0, ...vals);
        out.push({ k, label: s.label, lo, hi, vmin, vmax, inside: vmin >= lo - 1e-9 * span && vmax <= hi + 1e-9 * span,
          share: (vmax - vmin) / span, rel: peak[s.scale] > 0 ? Math.max(-vmin, vmax) / peak[s.scale] : 0 });
      });
    }
    return out;
  });
}

function checkSeries(rows, when) {
  assert(rows.length >= 10, `${when}: only ${rows.length} series with data`);
  for (const r of rows) {
    assert(r.inside, `${when}: ${r.k} ${r.label} spans ${r.vmin.toExponential(3)}…${r.vmax.toExponential(3)}, outside its axis ${r.lo.toExponential(3)}…${r.hi.toExponential(3)}`);
    // a series as large as a fifth of its axis's largest one takes at least a tenth of the axis
    if (r.rel >= 0.2) assert(r.share >= 0.1, `${when}: ${r.k} ${r.label} (${r.vmin.toExponential(3)}…${r.vmax.toExponential(3)}) fills ${(100 * r.share).toFixed(2)} % of its axis ${r.lo.toExponential(3)}…${r.hi.toExponential(3)}`);
  }
  const least = rows.filter((r) => r.rel >= 0.2).reduce((a, r) => (r.share < a.share ? r : a));
  return `${rows.length} series inside their axes; the least filled ${least.k} ${least.label} ${(100 * least.share).toFixed(0)} %`;
}

export async function plotRangeTests({ browser, URL_, root }) {
  const paper = JSON.parse(fs.readFileSync(path.join(root, 'scenarios/paper.json'), 'utf8'));
  const ctx = await browser.newContext({ viewport: { width: 1440, height: 900 }, deviceScaleFactor: 1 });
  const p = await ctx.newPage();
  p.setDefaultTimeout(5000);
  let room = null;
  try {
    await p.goto(URL_, { waitUntil: 'load', timeout: 15000 });
    await waitFor(async () => (await text(p, '#conn-status')) === 'connected', 5000, 'connected');
    if (!(await p.evaluate(() => window.__mmsim.state.hello.room))) {
      console.log('SKIP  plot ranges in a paper room: the server has no rooms');
      return;
    }
    const ack = await request(p, { type: 'create_room', scenario: paper, clock: 'realtime', duration: 4, end: 'restart', name: 'plots' });
    assert(!ack.error, `create_room: ${JSON.stringify(ack.error)}`);
    room = ack.room;
    await p.goto(`${URL_}?room=${room}`, { waitUntil: 'load', timeout: 15000 });
    await waitFor(async () => (await text(p, '#conn-status')) === 'connected' && (await p.evaluate(() => window.__mmsim.state.hello.room.id)) === room, 5000, `joined ${room}`);

    await test('plots of the paper run: every series inside its axis and spanning a visible share of it (the µm micro error too)', async () => {
      await waitFor(async () => (await p.evaluate(() => window.__mmsim.plotter.tShown)) > 3.2, 8000, 'the paper run at 3.2 s');
      return checkSeries(await seriesOnAxes(p), 'at 3.2 s');
    }, 15000);

    await test('overview and close-up of the paper run: no label on a cable\'s winch or on a push or saturation ring', async () => {
      const r = await waitFor(() => p.evaluate(() => {
        const out = { bad: [], markers: 0, labels: 0 };
        for (const k of ['overview', 'closeup']) {
          const v = window.__mmsim.views[k];
          out.markers += v.markers.length; out.labels += v.labels.length;
          for (const l of v.labels) for (const m of v.markers) {
            if (l.x < m.x + m.w && m.x < l.x + l.w && l.y < m.y + m.h && m.y < l.y + l.h) out.bad.push(`${k}: "${l.text}" on a mark at ${m.x.toFixed(0)},${m.y.toFixed(0)}`);
          }
        }
        return out.markers >= 8 ? out : { ok: false, ...out };
      }), 5000, 'the views drew their marks');
      assert(r.bad.length === 0, r.bad.join('; '));
      return `${r.labels} labels clear of ${r.markers} marks`;
    });

    await test('plots after the run restarted: every series still inside its axis and visible', async () => {
      await waitFor(async () => (await p.evaluate(() => window.__mmsim.state.lap)) >= 1, 8000, 'the end of run (restart)');
      await waitFor(async () => { const t = await p.evaluate(() => window.__mmsim.plotter.tShown); return t > 1.5 && t < 3.9; }, 8000, 'the second lap at 1.5 s');
      return checkSeries(await seriesOnAxes(p), 'after the restart');
    }, 20000);

    await test('the header and the resolver of a paper room name the paper; axis titles are words, not A and a', async () => {
      const h = await text(p, 'h1 .sub');
      assert(/Taghirad/.test(h), `header "${h}"`);
      const pinv = await p.locator('#resolver option[value="pinv"]').textContent();
      assert(/paper/.test(pinv), `resolver label "${pinv}"`);
      const titles = await p.evaluate(() => {
        const P = window.__mmsim.plotter;
        return Object.values(P.defs).flatMap((d) => d.axes.map((a) => a.title).filter(Boolean));
      });
      for (const t of titles) assert(t.length >= 5 && /\s/.test(t), `axis title "${t}" is not words`);
      return `header "${h}"; resolver "${pinv}"; axis titles ${JSON.stringify(titles)}`;
    });
    if (room) await request(p, { type: 'close_room', room }).catch(() => {});
    room = null;

    const lar = JSON.parse(fs.readFileSync(path.join(root, 'scenarios/lar-spatial.json'), 'utf8'));
    lar.robot = JSON.parse(fs.readFileSync(path.join(root, 'robots/lar-spatial.json'), 'utf8'));
    lar.name = 'lar-plots';
    lar.robot.cables[0].name = 'T-north';   // a cable named in the robot file; the others by default
    await p.goto(URL_, { waitUntil: 'load', timeout: 15000 });
    await waitFor(async () => (await text(p, '#conn-status')) === 'connected', 5000, 'connected');
    const lack = await request(p, { type: 'create_room', scenario: lar, clock: 'realtime', name: 'lar plots' });
    assert(!lack.error, `create_room LAR: ${JSON.stringify(lack.error)}`);
    room = lack.room;
    await p.goto(`${URL_}?room=${room}`, { waitUntil: 'load', timeout: 15000 });
    await waitFor(async () => (await p.evaluate(() => window.__mmsim.state.spatial)) && (await p.evaluate(() => window.__mmsim.plotter.tShown)) > 1.5, 10000, 'LAR frames plotted to 1.5 s');

    await test('LAR room: the robot file\'s cable names (and the default L2…, C1…) in the frames and the tension legend; its header and resolver do not name the paper; the six gains fit their fields; every series inside its axis and visible', async () => {
      const h = await text(p, 'h1 .sub');
      assert(!/Taghirad|Nahon|2008|paper/i.test(h) && /LCM/.test(h), `header "${h}"`);
      const r = await p.evaluate(() => { const s = document.getElementById('resolver'); return { text: s.options[0].textContent, title: s.title }; });
      assert(!/paper/i.test(r.text + r.title), `resolver "${r.text}" / "${r.title}"`);
      await p.click('[data-tab="gains"]').catch(() => {});
      const fields = await p.evaluate(() => ['macro', 'micro'].flatMap((st) => ['kp', 'kd'].map((k) => {
        const el = document.getElementById(`gain-${st}-${k}`);
        return { id: el.id, value: el.value, sw: el.scrollWidth, cw: el.clientWidth };
      })));
      for (const f of fields) {
        assert(f.value.split(',').length === 6, `${f.id} shows "${f.value}", not six gains`);
        assert(f.cw > 0 && f.sw <= f.cw, `${f.id}: "${f.value}" needs ${f.sw} px, the field shows ${f.cw} px`);
      }
      const legend = await p.evaluate(() => window.__mmsim.plots.tension.series.slice(1).map((x) => x.label));
      const want = ['T-north', ...[2, 3, 4, 5, 6, 7, 8].map((k) => `L${k}`), ...[1, 2, 3, 4, 5, 6, 7, 8].map((k) => `C${k}`)];
      assert(JSON.stringify(legend) === JSON.stringify(want), `tension legend ${JSON.stringify(legend)}`);
      const named = await p.evaluate(() => window.__mmsim.state.latest.cables.name);
      assert(JSON.stringify(named) === JSON.stringify(want), `the frames' cable names ${JSON.stringify(named)}`);
      const note = checkSeries(await seriesOnAxes(p), 'LAR');
      return `legend and frames name the cables ${want.slice(0, 3).join(', ')}…; header "${h}"; resolver "${r.text}"; gains ${fields.map((f) => `${f.cw}/${f.sw} px`).join(', ')}; ${note}`;
    }, 20000);
  } finally {
    if (room) await request(p, { type: 'close_room', room }).catch(() => {});
    await ctx.close();
  }
}
