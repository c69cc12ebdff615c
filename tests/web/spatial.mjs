// Browser tests of the 3-D renderer (web/js/space.js) fed the documented frames: the LAR robot
// as a hello carries it (robots/lar-spatial.json) and protocol/examples/state_spatial.json (the
// codec's own output). They run in the page the real server serves, on a canvas of their own.

import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { test, assert, deltaE2000, waitFor, text, pixelCounts } from './harness.mjs';
import { editorMoves } from './trajectory.mjs';
import { plane } from './plane.mjs';

export async function spatialUnitTests({ browser, URL_, root }) {
  const robot = JSON.parse(fs.readFileSync(path.join(root, 'robots/lar-spatial.json'), 'utf8'));
  delete robot.description;
  const frame = JSON.parse(fs.readFileSync(path.join(root, 'protocol/examples/state_spatial.json'), 'utf8'));
  const ctx = await browser.newContext({ viewport: { width: 1200, height: 900 }, deviceScaleFactor: 1 });
  const p = await ctx.newPage();
  const errors = [];
  p.on('pageerror', (e) => errors.push(e.message));
  p.on('console', (m) => { if (m.type() === 'error' && !/WebSocket/.test(m.text())) errors.push(m.text()); });
  try {
    await p.goto(URL_, { waitUntil: 'load', timeout: 15000 });
    // a 480 px canvas of the test's own, on top of the page, and the renderer module
    await p.evaluate(async () => {
      const c = document.createElement('canvas');
      c.id = 'sp-test';
      c.style.cssText = 'position:fixed;left:0;top:0;width:480px;height:480px;z-index:99;touch-action:none';
      c.tabIndex = 0;
      document.body.appendChild(c);
      window.__sp = await import('/js/space.js');
    });
    const draw = (mode, setup) => p.evaluate(({ robot, frame, mode, setup }) => {
      const { Camera, SpatialView } = window.__sp;
      if (!window.__spView || window.__spView.mode !== mode) {
        window.__spCam = new Camera();
        window.__spView = new SpatialView(document.getElementById('sp-test'), window.__spCam, mode);
      }
      const v = window.__spView, cam = window.__spCam;
      if (setup && setup.view) cam.setView(setup.view);
      if (setup && setup.orbit) cam.orbit(setup.orbit[0], setup.orbit[1]);
      v.resize();
      v.draw({ robot }, frame);
      const c = v.canvas;
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      const hex = window.__mmsim.theme.colors.bg;
      const n0 = parseInt(hex.slice(1), 16), bg = [(n0 >> 16) & 255, (n0 >> 8) & 255, n0 & 255];
      let ink = 0;
      for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 24) ink++;
      return { projected: v.projected, basis: cam.basis(), yaw: cam.yaw, pitch: cam.pitch, view: cam.view, zoom: v.zoom, w: v.w, h: v.h, ink, total: c.width * c.height, cables: window.__mmsim.theme.cables.slice(), summary: v.summary };
    }, { robot, frame, mode, setup });

    await test('3-D view (documented frame): the LAR is drawn, every projected point inside the canvas', async () => {
      const r = await draw('whole', { view: 'iso' });
      const pr = r.projected;
      const pts = [...pr.A, ...pr.B, ...pr.bodies.map((b) => b.p)];
      assert(pr.A.length === 16 && pr.B.length === 16 && pr.bodies.length === 2, `projected ${pr.A.length} winch points, ${pr.B.length} attachments, ${pr.bodies.length} bodies`);
      const out = pts.filter(([x, y]) => !(x >= 0 && x <= r.w && y >= 0 && y <= r.h));
      assert(out.length === 0, `${out.length} projected points outside the ${r.w}×${r.h} canvas: ${JSON.stringify(out.slice(0, 3))}`);
      assert(r.ink > 0.02 * r.total, `only ${(100 * r.ink / r.total).toFixed(2)} % of the canvas is drawn`);
      assert(/LCM/.test(r.summary) && /C8/.test(r.summary), `summary "${r.summary.slice(0, 80)}"`);
      // the close-up fits the platforms: the CPM spans a fair part of it
      const c = await draw('close', { view: 'iso' });
      const [lcm, cpm] = c.projected.bodies.map((b) => b.p);
      const sep = Math.hypot(lcm[0] - cpm[0], lcm[1] - cpm[1]);
      assert(sep > 0.15 * c.w, `in the close-up LCM and CPM are only ${sep.toFixed(1)} px apart`);
      const sepWhole = Math.hypot(pr.bodies[0].p[0] - pr.bodies[1].p[0], pr.bodies[0].p[1] - pr.bodies[1].p[1]);
      return `${(100 * r.ink / r.total).toFixed(1)} % drawn; LCM–CPM ${sepWhole.toFixed(1)} px in the whole view, ${sep.toFixed(0)} px in the close-up`;
    });

    await test('3-D view: orbiting changes the projection; top view puts the LCM\'s z axis toward the viewer', async () => {
      const a = await draw('whole', { view: 'iso' });
      const b = await draw('whole', { orbit: [40, 0] });
      const moved = a.projected.A.map((q, i) => Math.hypot(q[0] - b.projected.A[i][0], q[1] - b.projected.A[i][1]));
      assert(Math.max(...moved) > 20 && b.view === null, `an orbit of 40° moved the winch points by at most ${Math.max(...moved).toFixed(1)} px (view ${b.view})`);
      const t = await draw('whole', { view: 'top' });
      const e = t.basis.e;
      assert(Math.abs(e[0]) < 1e-9 && Math.abs(e[1]) < 1e-9 && Math.abs(e[2] - 1) < 1e-9, `top view eye direction ${JSON.stringify(e)}`);
      const lcm = t.projected.bodies[0];
      const z = lcm.axes[2];
      const zlen = Math.hypot(z[0] - lcm.p[0], z[1] - lcm.p[1]);
      const xlen = Math.hypot(lcm.axes[0][0] - lcm.p[0], lcm.axes[0][1] - lcm.p[1]);
      assert(zlen < 0.05 * xlen && z[2] > lcm.p[2], `top view: the LCM's z axis spans ${zlen.toFixed(2)} px on screen (x: ${xlen.toFixed(1)}), depth ${z[2]} vs ${lcm.p[2]}`);
      // top view: world x to the right, y up
      const [A0, A1] = [t.projected.A[0], t.projected.A[1]];
      assert(A1[0] > A0[0] && A1[1] > A0[1], 'top view: winch 2 (more +x, less +y) should be right of and below winch 1');
      const s = await draw('whole', { view: 'side' });
      const zs = s.projected.bodies[0].axes[2];
      assert(zs[1] < s.projected.bodies[0].p[1] - 1, 'side view: the LCM\'s z axis should point up the screen');
      return `orbit moved points up to ${Math.max(...moved).toFixed(0)} px; top view z axis ${zlen.toFixed(2)} px long, x axis ${xlen.toFixed(1)} px`;
    });

    await test('3-D view: cable colours are the tension palette (cable i → colour i mod 8), also in the pixels', async () => {
      const r = await draw('whole', { view: 'top' });
      const want = r.projected.cableColors.map((c, i) => r.cables[i % 8]);
      assert(JSON.stringify(r.projected.cableColors) === JSON.stringify(want), `drawn ${JSON.stringify(r.projected.cableColors)}`);
      // the tension plot of a spatial room uses the same colours for the same cables
      const strokes = await p.evaluate((robot) => import('/js/plots.js').then((m) => m.robotDefs(robot).find((d) => d.key === 'tension').series.map((s) => s.stroke())), robot);
      assert(JSON.stringify(strokes) === JSON.stringify(want), `tension plot colours ${JSON.stringify(strokes)}`);
      // pixels: 30 % of the way from each ground winch to the LCM, the tether's colour
      const px = await p.evaluate((pts) => {
        const c = document.getElementById('sp-test'), g = c.getContext('2d');
        return pts.map(([x, y]) => { const d = g.getImageData(Math.round(x), Math.round(y), 1, 1).data; return `rgb(${d[0]},${d[1]},${d[2]})`; });
      }, r.projected.A.slice(0, 8).map((A, i) => { const B = r.projected.B[i]; return [A[0] + 0.3 * (B[0] - A[0]), A[1] + 0.3 * (B[1] - A[1])]; }));
      const dE = px.map((c, i) => deltaE2000(c, want[i]));
      const good = dE.filter((d) => d < 12).length;
      assert(good >= 7, `only ${good} of 8 tethers show their colour on the canvas (ΔE ${dE.map((d) => d.toFixed(1)).join(', ')})`);
      return `ΔE of the tether pixels to their palette colour: ${dE.map((d) => d.toFixed(1)).join(', ')}`;
    });

    await test('3-D view: drag orbits, the wheel and a pinch zoom, arrow keys orbit', async () => {
      await draw('whole', { view: 'iso' });
      const before = await p.evaluate(() => ({ yaw: window.__spCam.yaw, pitch: window.__spCam.pitch, zoom: window.__spView.zoom }));
      await p.mouse.move(200, 240);
      await p.mouse.down();
      await p.mouse.move(260, 260, { steps: 5 });
      await p.mouse.up();
      await p.mouse.wheel(0, -300);
      await p.focus('#sp-test');
      await p.keyboard.press('ArrowUp');
      const after = await p.evaluate(() => ({ yaw: window.__spCam.yaw, pitch: window.__spCam.pitch, zoom: window.__spView.zoom, view: window.__spCam.view }));
      assert(Math.abs(after.yaw - (before.yaw - 24)) < 1e-6, `a 60 px drag should turn the yaw by −24°: ${before.yaw} → ${after.yaw}`);
      assert(Math.abs(after.pitch - (before.pitch + 8 + 5)) < 1e-6, `drag 20 px down and ArrowUp should raise the elevation by 13°: ${before.pitch} → ${after.pitch}`);
      assert(after.zoom > before.zoom * 1.2, `the wheel did not zoom in: ${before.zoom} → ${after.zoom}`);
      // a pinch: two touch pointers moving apart from 100 to 200 px zoom in by 2
      const pinch = await p.evaluate(() => {
        const c = document.getElementById('sp-test'), v = window.__spView, z0 = v.zoom, yaw0 = window.__spCam.yaw;
        const ev = (type, id, x) => c.dispatchEvent(new PointerEvent(type, { pointerId: id, pointerType: 'touch', clientX: x, clientY: 200, bubbles: true }));
        ev('pointerdown', 11, 190); ev('pointerdown', 12, 290);
        for (let k = 1; k <= 5; k++) { ev('pointermove', 11, 190 - 10 * k); ev('pointermove', 12, 290 + 10 * k); }
        ev('pointerup', 11, 140); ev('pointerup', 12, 340);
        return { ratio: v.zoom / z0, yaw: window.__spCam.yaw - yaw0 };
      });
      assert(Math.abs(pinch.ratio - 2) < 1e-9 && pinch.yaw === 0, `a pinch from 100 to 200 px zoomed by ${pinch.ratio} and turned the yaw by ${pinch.yaw}°`);
      assert(errors.length === 0, `page errors: ${JSON.stringify(errors)}`);
      return `yaw ${before.yaw} → ${after.yaw}°, elevation ${before.pitch} → ${after.pitch}°, zoom ${before.zoom} → ${after.zoom.toFixed(2)}; pinch ×${pinch.ratio}`;
    });

    await test('3-D and side views of catenary tethers (protocol/examples/state_spatial_catenary.json): the curves hang below their chords, a slack one is flagged', async () => {
      const catRobot = JSON.parse(fs.readFileSync(path.join(root, 'robots/lar-catenary.json'), 'utf8'));
      delete catRobot.description;
      const catFrame = JSON.parse(fs.readFileSync(path.join(root, 'protocol/examples/state_spatial_catenary.json'), 'utf8'));
      const drawCat = (frameIn, view) => p.evaluate(({ robot, frame, view }) => {
        const { Camera, SpatialView } = window.__sp;
        const cam = new Camera();
        const v = new SpatialView(document.getElementById('sp-test'), cam, 'whole');
        cam.setView(view);
        v.resize();
        v.draw({ robot }, frame);
        return { projected: v.projected, summary: v.summary, w: v.w, h: v.h };
      }, { robot: catRobot, frame: frameIn, view });
      const s = await drawCat(catFrame, 'side');
      const curves = s.projected.curves.filter((c) => c);
      assert(curves.length === 8 && curves.every((c) => c.length === 17), `side view: ${curves.length} curves of ${curves.map((c) => c.length)} points`);
      // from the side (z up the screen) the middle of each tether's curve lies below its chord's middle
      let lowest = Infinity;
      for (let i = 0; i < 8; i++) {
        const c = s.projected.curves[i], A = s.projected.A[i], B = s.projected.B[i];
        assert(Math.hypot(c[0][0] - A[0], c[0][1] - A[1]) < 0.5 && Math.hypot(c[16][0] - B[0], c[16][1] - B[1]) < 0.5, `curve ${i} does not run from A to B`);
        const drop = c[8][1] - 0.5 * (A[1] + B[1]);   // screen y grows downward
        assert(drop > 1, `side view: tether ${i}'s middle is only ${drop.toFixed(2)} px below its chord`);
        lowest = Math.min(lowest, drop);
      }
      assert(s.projected.slack.length === 0 && /Sag /.test(s.summary), `slack ${s.projected.slack}, summary "${s.summary.slice(-120)}"`);
      const rigidCables = s.projected.curves.slice(8).filter((c) => c);
      assert(rigidCables.length === 0, `${rigidCables.length} curves for the rigid CPM cables`);
      // one tether slack: flagged in the drawing and the summary
      const slackFrame = JSON.parse(JSON.stringify(catFrame));
      slackFrame.cables.catenary[2].slack = true;
      const t = await drawCat(slackFrame, 'iso');
      assert(t.projected.slack.length === 1 && t.projected.slack[0] === 2 && /\(slack\)/.test(t.summary), `slack ${JSON.stringify(t.projected.slack)}, summary "${t.summary.slice(-160)}"`);
      const pts = [...t.projected.curves.filter((c) => c).flat()];
      const out = pts.filter(([x, y]) => !(x >= 0 && x <= t.w && y >= 0 && y <= t.h));
      assert(out.length === 0, `${out.length} curve points outside the canvas`);
      assert(errors.length === 0, `page errors: ${JSON.stringify(errors)}`);
      return `8 curves of 17 points; the side view shows each middle ≥ ${lowest.toFixed(1)} px below its chord; a slack tether flagged`;
    });

    await test('lumped-mass tethers (protocol/examples/state_spatial_lumped.json): each line drawn through its 21 nodes, hanging below its chord', async () => {
      const lumRobot = JSON.parse(fs.readFileSync(path.join(root, 'robots/lar-lumped.json'), 'utf8'));
      delete lumRobot.description;
      const lumFrame = JSON.parse(fs.readFileSync(path.join(root, 'protocol/examples/state_spatial_lumped.json'), 'utf8'));
      const s = await p.evaluate(({ robot, frame }) => {
        const { Camera, SpatialView } = window.__sp;
        const cam = new Camera();
        const v = new SpatialView(document.getElementById('sp-test'), cam, 'whole');
        cam.setView('side');
        v.resize();
        v.draw({ robot }, frame);
        return { projected: v.projected, summary: v.summary };
      }, { robot: lumRobot, frame: lumFrame });
      const curves = s.projected.curves.filter((c) => c);
      assert(curves.length === 8 && curves.every((c) => c.length === 21), `side view: ${curves.length} curves of ${curves.map((c) => c.length)} points`);
      let lowest = Infinity;
      for (let i = 0; i < 8; i++) {
        const c = s.projected.curves[i], A = s.projected.A[i], B = s.projected.B[i];
        assert(Math.hypot(c[0][0] - A[0], c[0][1] - A[1]) < 0.5 && Math.hypot(c[20][0] - B[0], c[20][1] - B[1]) < 0.5, `line ${i} does not run from A to B`);
        const drop = c[10][1] - 0.5 * (A[1] + B[1]);
        assert(drop > 1, `side view: line ${i}'s middle node is only ${drop.toFixed(2)} px below its chord`);
        lowest = Math.min(lowest, drop);
      }
      assert(/Sag /.test(s.summary), `summary "${s.summary.slice(-120)}"`);
      assert(errors.length === 0, `page errors: ${JSON.stringify(errors)}`);
      return `8 lines of 21 nodes; each middle node ≥ ${lowest.toFixed(1)} px below its chord`;
    });
  } finally {
    await ctx.close();
  }
}

/**
 * The dashboard in a spatial room of the real server: a room made from the LAR scenario (its robot
 * inline), uploaded in the Room panel. The 3-D views replace the planar ones, orbit and the preset
 * views change the projection, the cables carry the tension plot's colours, planar-only controls
 * are off with a reason, and back in the planar main room everything is as before.
 */
export async function spatialRoomTests({ browser, URL_, root, hello, BIN }) {
  if (!hello.room) { console.log('SKIP  spatial rooms: this server has no rooms'); return; }
  const scenario = JSON.parse(fs.readFileSync(path.join(root, 'scenarios/lar-spatial.json'), 'utf8'));
  scenario.robot = JSON.parse(fs.readFileSync(path.join(root, 'robots/lar-spatial.json'), 'utf8'));
  scenario.name = 'lar-live';
  // a long run held at the end (as tests/web/webtest.json): the scenario's 15 s run would restart
  // during these tests on a loaded machine and drop the disturbance or the trajectory they check
  Object.assign(scenario, { duration: 3600, end: 'hold' });
  const ctx = await browser.newContext({ viewport: { width: 1440, height: 900 }, deviceScaleFactor: 1 });
  const p = await ctx.newPage();
  const errors = [];
  p.on('pageerror', (e) => errors.push(e.message));
  p.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  const state = () => p.evaluate(() => {
    const m = window.__mmsim, v = m.space.whole;
    const vis = (id) => !!document.getElementById(id).offsetParent;
    return { spatial: m.state.spatial, t: m.state.latest && m.state.latest.t, projected: v.projected, w: v.w, h: v.h,
      yaw: m.camera.yaw, pitch: m.camera.pitch, view: m.camera.view, e: m.camera.basis().e, drawn: !!v.projected && v.projected.camera === m.camera.version && !!m.space.close.projected && m.space.close.projected.camera === m.camera.version,
      close: m.space.close.projected,
      overlaps: ['whole', 'close'].flatMap((k) => {
        const ls = m.space[k].labels, bad = [];
        for (let i = 0; i < ls.length; i++) for (let j = i + 1; j < ls.length; j++) {
          const a = ls[i], b = ls[j];
          if (a.x < b.x + b.w - 0.5 && b.x < a.x + a.w - 0.5 && a.y < b.y + b.h - 0.5 && b.y < a.y + a.h - 0.5) bad.push(`${k}: "${a.text}" over "${b.text}"`);
        }
        return bad;
      }),
      visible: Object.fromEntries(['view-space', 'view-space-close', 'view-error', 'view-overview', 'view-closeup'].map((id) => [id, vis(id)])),
      cables: m.theme.cables.slice(), tension: m.plots.tension.series.slice(1).map((s) => ({ label: s.label, stroke: s.stroke() })),
      plottedT: m.plots.tension.data[1].length ? m.plots.tension.data[1][m.plots.tension.data[1].length - 1] : null,
      heading: document.querySelector('#plot-macro-error h2 span').textContent };
  });
  try {
    await test('spatial room (real server): the LAR scenario uploaded, the page draws it in 3-D, every projected point inside the canvas, no console errors', async () => {
      await p.goto(URL_, { waitUntil: 'load', timeout: 15000 });
      await waitFor(async () => (await text(p, '#conn-status')) === 'connected', 6000, 'connected');
      await p.selectOption('#room-source', 'upload');
      await p.setInputFiles('#room-file', { name: 'lar-live.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(scenario)) });
      await p.selectOption('#room-clock', 'realtime');
      await p.click('#btn-room-create');
      await waitFor(async () => (await text(p, '#scenario-name')) === 'lar-live', 8000, 'joined the spatial room');
      const s = await waitFor(async () => { const s = await state(); return s.spatial && s.t > 0.3 && s.projected ? s : { ok: false, t: s.t }; }, 8000, 'spatial frames drawn');
      assert(s.visible['view-space'] && s.visible['view-space-close'] && s.visible['view-error'] && !s.visible['view-overview'] && !s.visible['view-closeup'], `views shown: ${JSON.stringify(s.visible)}`);
      const pts = [...s.projected.A, ...s.projected.B, ...s.projected.bodies.map((b) => b.p)];
      const out = pts.filter(([x, y]) => !(x >= 0 && x <= s.w && y >= 0 && y <= s.h));
      assert(pts.length === 34 && out.length === 0, `${out.length} of ${pts.length} projected points outside the canvas`);
      const counts = await pixelCounts(p, ['view-space', 'view-space-close', 'view-error']);
      assert(counts.every((c) => c.n > 0.01 * c.total), `a 3-D view is blank: ${JSON.stringify(counts.map((c) => [c.id, c.n]))}`);
      assert(/LCM error/.test(s.heading), `the first plot is headed "${s.heading}"`);
      assert(errors.length === 0, `console errors: ${JSON.stringify(errors)}`);
      return `t = ${s.t.toFixed(2)} s; ink ${counts.map((c) => `${c.id} ${(100 * c.n / c.total).toFixed(1)} %`).join(', ')}`;
    }, 30000);

    await test('spatial room: dragging orbits, Top puts the LCM\'s z axis toward the viewer, Side stands it up, keys orbit; no two labels overlap', async () => {
      await p.locator('#view-space').scrollIntoViewIfNeeded();
      const a = await state();
      const box = await p.locator('#view-space').boundingBox();
      await p.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
      await p.mouse.down();
      await p.mouse.move(box.x + box.width / 2 + 80, box.y + box.height / 2, { steps: 4 });
      await p.mouse.up();
      const b = await waitFor(async () => { const s = await state(); return s.drawn ? s : null; }, 2000, 'drawn after the drag');
      const moved = Math.max(...a.projected.A.map((q, i) => Math.hypot(q[0] - b.projected.A[i][0], q[1] - b.projected.A[i][1])));
      assert(Math.abs(b.yaw - (a.yaw - 32)) < 1e-6 && moved > 20, `drag of 80 px: yaw ${a.yaw} → ${b.yaw}, winch points moved ${moved.toFixed(1)} px`);
      await p.click('[data-cam="top"]');
      const t = await waitFor(async () => { const s = await state(); return s.view === 'top' && s.drawn && Math.abs(s.e[2] - 1) < 1e-12 ? s : null; }, 2000, 'top view');
      const lcm = t.close.bodies[0], z = lcm.axes[2], x = lcm.axes[0];   // the close-up: the LCM is large there
      const zl = Math.hypot(z[0] - lcm.p[0], z[1] - lcm.p[1]), xl = Math.hypot(x[0] - lcm.p[0], x[1] - lcm.p[1]);
      assert(zl < 0.05 * Math.max(xl, 1) && z[2] > lcm.p[2], `top view: LCM z axis ${zl.toFixed(2)} px on screen, depth ${z[2].toFixed(2)} vs ${lcm.p[2].toFixed(2)}`);
      assert(await p.getAttribute('[data-cam="top"]', 'aria-pressed') === 'true', 'the Top button is not marked pressed');
      assert(t.overlaps.length === 0 && b.overlaps.length === 0, `labels overlap in the 3-D views: ${[...t.overlaps, ...b.overlaps].join('; ')}`);
      await p.click('[data-cam="side"]');
      const sd = await waitFor(async () => { const s = await state(); return s.view === 'side' && s.drawn ? s : null; }, 2000, 'side view');
      const sl = sd.close.bodies[0];
      assert(sd.overlaps.length === 0, `labels overlap in the side views: ${sd.overlaps.join('; ')}`);
      assert(sl.axes[2][1] < sl.p[1] - 20 && Math.abs(sl.axes[2][0] - sl.p[0]) < 2, 'side view: the LCM\'s z axis does not point up the screen');
      await p.focus('#view-space');
      await p.keyboard.press('ArrowLeft');
      const k = await state();
      assert(Math.abs(k.yaw - (sd.yaw - 5)) < 1e-6 && k.view === null, `ArrowLeft: yaw ${sd.yaw} → ${k.yaw}`);
      await p.click('[data-cam="iso"]');
      return `drag: yaw ${a.yaw} → ${b.yaw}° (points moved ${moved.toFixed(0)} px); top: z axis ${zl.toFixed(2)} px, x axis ${xl.toFixed(1)} px`;
    }, 20000);

    await test('spatial room: cable colours match the tension plot (16 series, L1–L8 solid, C1–C8 dashed) and its data the frames\'', async () => {
      const s = await state();
      assert(s.tension.length === 16 && s.tension[0].label === 'L1' && s.tension[15].label === 'C8', `tension series ${s.tension.map((x) => x.label).join(',')}`);
      const bad = s.tension.map((x, i) => [i, x.stroke, s.projected.cableColors[i], s.cables[i % 8]]).filter(([, a, b, c]) => a !== b || b !== c);
      assert(bad.length === 0, `cable colour mismatches (plot, view, palette): ${JSON.stringify(bad)}`);
      const last = await p.evaluate(() => { const u = window.__mmsim.plots.tension; const n = u.data[0].length; return { t: u.data[0][n - 1], v: u.data.slice(1).map((c) => c[n - 1]) }; });
      const f = await p.evaluate((t) => { const h = window.__mmsim.state.history; return h.lastT; }, last.t);
      assert(last.v.every((v) => typeof v === 'number' && v > 0) && f >= last.t, `plotted tensions ${JSON.stringify(last.v)}`);
      return `16 cables; tensions at t = ${last.t.toFixed(2)} s from ${Math.min(...last.v).toFixed(0)} to ${Math.max(...last.v).toFixed(0)} N`;
    });

    await test('spatial room: a gain typed once is sent for all six axes and acknowledged', async () => {
      const n0 = await p.evaluate(() => window.__mmsim.conn.nextId);
      await p.fill('#gain-micro-kp', '6e4');
      await p.click('#btn-gain-micro');
      await waitFor(async () => /acknowledged/.test(await text(p, '#gain-micro-msg')), 4000, 'micro gains acknowledged');
      await waitFor(async () => /k_p = 6e4 ·/.test(await text(p, '#gain-micro-current')), 3000, 'the server\'s gains show kp 6e4 on every axis');
      assert(await p.evaluate((n) => window.__mmsim.conn.nextId > n, n0), 'no request was sent');
      return `"${await text(p, '#gain-micro-current')}"`;
    }, 15000);

    await test('spatial room: Scenario JSON is the server\'s spatial scenario (robot inline, the gains in force), and mmsim run runs it', async () => {
      const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'mmsim-export-spatial-'));
      try {
        const [dl] = await Promise.all([p.waitForEvent('download', { timeout: 10000 }), p.click('#btn-export-scenario')]);
        const file = path.join(dir, 'export.json');
        await dl.saveAs(file);
        const sc = JSON.parse(fs.readFileSync(file, 'utf8'));
        assert(sc.robot && sc.robot.dim === 3 && sc.robot.cables.length === 16, `exported robot ${JSON.stringify(sc.robot).slice(0, 120)}`);
        assert(sc.gains.CPM && sc.gains.CPM.kp.every((v) => v === 6e4) && sc.disturbances.some((d) => d.kind === 'gust' && d.components), `exported gains ${JSON.stringify(sc.gains)}, disturbances ${JSON.stringify(sc.disturbances).slice(0, 120)}`);
        fs.writeFileSync(file, JSON.stringify(Object.assign(sc, { duration: 0.2 })));
        const r = spawnSync(BIN, ['run', '--scenario', file, '--out', path.join(dir, 'run')], { encoding: 'utf8', timeout: 30000 });
        assert(r.status === 0, `mmsim run of the spatial export: ${r.stderr}`);
        return `${sc.name}: ${sc.robot.bodies.length} bodies, ${sc.robot.cables.length} cables; mmsim run took it`;
      } finally {
        fs.rmSync(dir, { recursive: true, force: true });
      }
    }, 40000);

    await test('spatial room: a 100 kN push on the LCM: the header warns of cables asked to push or at their limit, by name', async () => {
      assert((await text(p, '#warnings')) === '', `a warning before the push: "${await text(p, '#warnings')}"`);
      // the panel of a 3-D room: a target per body by name, the full wrench [fx, fy, fz, mx, my, mz]
      const targets = await p.evaluate(() => [...document.querySelectorAll('#dist-target option')].map((o) => o.value));
      assert(JSON.stringify(targets) === '["LCM","CPM"]', `disturbance targets ${JSON.stringify(targets)}`);
      assert(await p.locator('#dist-fz').isVisible() && await p.locator('#dist-mxy').isVisible(), 'no fz or mx, my inputs in a 3-D room');
      await p.selectOption('#dist-target', 'LCM');
      await p.selectOption('#dist-kind', 'step');
      await p.fill('#dist-magnitude', '100000');
      await p.fill('#dist-direction', '0');
      await p.fill('#dist-fz', '20000');
      await p.fill('#dist-mxy', '0, 500');
      await p.fill('#dist-duration', '0');
      await p.click('#btn-inject');
      await waitFor(async () => /added/.test(await text(p, '#dist-msg')), 4000, 'the push acknowledged');
      const Fx = await waitFor(async () => { const F = await p.evaluate(() => window.__mmsim.state.latest?.disturbance?.F_ext?.[0]); return F && F[2] === 20000 ? F : null; }, 4000, 'the wrench in a frame');
      assert(JSON.stringify(Fx.slice(2)) === '[20000,0,500,0]', `F_ext of the LCM ${JSON.stringify(Fx)}`);
      const w = await waitFor(async () => { const w = await text(p, '#warnings'); return /cables? [LC]\d.* (asked to push|at the tension limit)/.test(w) ? w : null; }, 8000, 'a warning naming cables');
      const f = await p.evaluate(() => window.__mmsim.state.latest.cables);
      const named = [...w.matchAll(/\b([LC]\d)\b/g)].map((m) => m[1]);
      assert(f.push.some(Boolean) || f.saturated.some(Boolean), `the warning "${w}" but no cable pushes or saturates in the latest frame`);
      return `"${w}" (${named.length} cables named)`;
    }, 20000);

    // after the push test: a moved CPM would change what the push asks of the cables
    await test('spatial room (LAR): the trajectory editor moves the CPM by rows of x, y, z and a rotation vector; refusals mark the field', async () => {
      return editorMoves(p, { body: 'CPM', j: 1, loadRows: 4, move: [2, -1, 0.5], rot: [0, 1, 2], badRot: 200 });
    }, 30000);

    await test('planar rooms unchanged after a spatial one: back in main the 2-D views and 8-cable plots return', async () => {
      await p.click('#btn-room-leave');
      const s = await waitFor(async () => { const s = await state(); return !s.spatial && s.t !== null && s.visible['view-overview'] && s.tension.length === 8 ? s : { ok: false, views: s.visible, series: s.tension.length }; }, 8000, 'back in the planar main room, its plots redrawn');
      assert(!s.visible['view-space'] && s.visible['view-closeup'] && s.tension.length === 8 && s.tension[0].label === 'A1' && /Macro error/.test(s.heading),
        `after leaving: views ${JSON.stringify(s.visible)}, ${s.tension.length} tension series, heading "${s.heading}"`);
      const counts = await pixelCounts(p, ['view-overview', 'view-closeup', 'view-error']);
      assert(counts.every((c) => c.n > 0.01 * c.total), `a planar view is blank: ${JSON.stringify(counts.map((c) => [c.id, c.n]))}`);
      const heads = await p.evaluate(() => [...document.querySelectorAll('#traj-head th')].map((th) => th.textContent).join(' '));
      assert(!(await p.locator('#btn-traj-send').isDisabled()) && heads === 't body x y φ° ', `the planar room's editor: columns "${heads}"`);
      assert(!/asked to push|tension limit/.test(await text(p, '#warnings')), `the spatial room's warning is still shown: "${await text(p, '#warnings')}"`);
      assert(errors.length === 0, `console errors: ${JSON.stringify(errors)}`);
      return `planar again at t = ${s.t.toFixed(2)} s`;
    }, 15000);

    await test('a dim-2 robot of another shape (planar-2x6): the 2-D views drawn from its bodies and cables (12 cables M1–M6 and m1–m6 between their projected end points, in their colours), gains in the plane, a wrench on a named body, the trajectory editor in the plane, export', async () => {
      const sc = JSON.parse(fs.readFileSync(path.join(root, 'scenarios/planar-2x6.json'), 'utf8'));
      sc.robot = JSON.parse(fs.readFileSync(path.join(root, 'robots/planar-2x6.json'), 'utf8'));
      sc.name = 'plane-live';
      await p.selectOption('#room-source', 'upload');
      await p.setInputFiles('#room-file', { name: 'plane-live.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(sc)) });
      await p.selectOption('#room-clock', 'realtime');
      await p.click('#btn-room-create');
      await waitFor(async () => (await text(p, '#scenario-name')) === 'plane-live', 8000, 'joined the planar-2x6 room');
      const s = await waitFor(async () => { const s = await plane(p); return s.t > 0.2 && s.drawn && s.tension.length === 12 ? s : { ok: false, t: s.t, n: s.tension.length }; }, 8000, 'its frames drawn in the 2-D views');
      assert(s.visible['view-overview'] && s.visible['view-closeup'] && !s.visible['view-space'] && !s.visible['view-space-close'], `views ${JSON.stringify(s.visible)}`);
      const labels = s.tension.map((x) => x.label).join(',');
      assert(labels === 'M1,M2,M3,M4,M5,M6,m1,m2,m3,m4,m5,m6', `tension series ${labels}`);
      const ov = s.overview;
      assert(ov.A.length === 12 && ov.B.length === 12 && ov.bodies.length === 2, `overview: ${ov.A.length} winch points, ${ov.B.length} attachments, ${ov.bodies.length} bodies`);
      const pts = [...ov.A, ...ov.B, ...ov.bodies.map((b) => b.p)];
      const out = pts.filter(([x, y]) => !(x >= 0 && x <= s.w && y >= 0 && y <= s.h));
      assert(pts.length === 26 && out.length === 0 && s.overlaps.length === 0, `${out.length} of ${pts.length} points outside the canvas; overlaps ${s.overlaps.join('; ')}`);
      // the frames' world end points, projected: each cable's A and B are the frame's cables.A, .B
      const bad = s.ends.filter(([i, dA, dB]) => dA > 0.5 || dB > 0.5);
      assert(s.ends.length === 12 && bad.length === 0, `end points off the frame's by ${JSON.stringify(bad)}`);
      // pixels: 20–50 % of the way from each ground winch to the macro platform, the cable's colour
      const dE = s.pixels.map((px, i) => Math.min(...px.map((c) => deltaE2000(c, s.cables[i % 8]))));
      assert(dE.length === 6 && dE.every((d) => d < 12), `the 6 ground cables' pixels differ from their colours by ΔE ${dE.map((d) => d.toFixed(1)).join(', ')}`);
      // the header's warnings are chosen by the robot (dim 2: its bodies' workspaces from its own
      // points), not by the room's form: none at rest; its micro body 6 m off its macro one is at
      // 0.23 + 6 x 0.1 of the outline of its winches there, and its macro at home at 0
      const ws = await p.evaluate(() => {
        const m = window.__mmsim, h = m.state.hello;
        const at = (dx) => m.workspaceUse(m.geometry(h, { bodies: h.robot.bodies.map((b, j) => ({ name: b.name, p: [j ? dx : 0, 0, 0], q: [1, 0, 0, 0] })) }));
        return { rest: at(0), off: at(6) };
      });
      assert(Math.abs(ws.rest.micro - 0.2309) < 1e-3 && Math.abs(ws.off.micro - 0.8309) < 1e-3 && ws.rest.macro === 0, `workspace use ${JSON.stringify(ws)}`);
      assert((await text(p, '#warnings')) === '', `a warning at rest: "${await text(p, '#warnings')}"`);
      // gains in the plane: one number is x, y and the angle
      await p.fill('#gain-macro-kd', '2e7');
      await p.click('#btn-gain-macro');
      await waitFor(async () => /acknowledged/.test(await text(p, '#gain-macro-msg')), 4000, 'macro gains acknowledged');
      const kd = await p.evaluate(() => window.__mmsim.state.gains.macro.kd);
      assert(JSON.stringify(kd) === '[20000000,20000000,0,0,0,20000000]', `macro kd in force ${JSON.stringify(kd)}`);
      // a wrench [fx, fy, tau] on the body named micro: acknowledged, in the frames' F_ext, drawn as F_d
      const targets = await p.evaluate(() => [...document.querySelectorAll('#dist-target option')].map((o) => o.value));
      assert(JSON.stringify(targets) === '["macro","micro"]', `disturbance targets ${JSON.stringify(targets)}`);
      await p.selectOption('#dist-target', 'micro');
      await p.selectOption('#dist-kind', 'step');
      await p.fill('#dist-magnitude', '30');
      await p.fill('#dist-direction', '90');
      await p.fill('#dist-torque', '2');
      await p.fill('#dist-duration', '0');
      await p.click('#btn-inject');
      await waitFor(async () => /added/.test(await text(p, '#dist-msg')), 4000, 'the wrench on micro acknowledged');
      const F1 = await waitFor(async () => { const F = await p.evaluate(() => window.__mmsim.state.latest?.disturbance?.F_ext?.[1]); return F && F[1] === 30 ? F : null; }, 4000, 'the wrench in a frame');
      assert(JSON.stringify(F1) === '[0,30,0,0,0,2]', `F_ext of micro ${JSON.stringify(F1)}`);
      await waitFor(() => p.evaluate(() => window.__mmsim.views.closeup.labels.some((l) => /^F_d 30 N/.test(l.text))), 3000, 'the close-up shows the F_d 30 N arrow');
      await p.click('#btn-clear');
      await waitFor(async () => /cleared/.test(await text(p, '#dist-msg')), 4000, 'cleared');
      const traj = await editorMoves(p, { body: 'macro', j: 0, loadRows: 4, move: [0.5, 0.3], rot: [3], badRot: 190 });
      // export: the plotted CSV has the robot's columns (3 + 3 errors, 12 tensions, 4 forces), the
      // scenario JSON is the room's dim-2 robot file scenario and mmsim run takes it
      const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'mmsim-export-plane-'));
      let exported;
      try {
        const get = async (sel) => {
          const [dl] = await Promise.all([p.waitForEvent('download', { timeout: 10000 }), p.click(sel)]);
          const file = path.join(dir, dl.suggestedFilename());
          await dl.saveAs(file);
          return file;
        };
        const head = fs.readFileSync(await get('#btn-export-csv'), 'utf8').split('\n')[0].split(',');
        assert(head.length === 1 + 3 + 3 + 12 + 4 && head.includes('tension.m6_N'), `plotted CSV header ${head.join(',')}`);
        const file = await get('#btn-export-scenario');
        const sc2 = JSON.parse(fs.readFileSync(file, 'utf8'));
        assert(sc2.robot && sc2.robot.dim === 2 && sc2.robot.cables.length === 12 && sc2.gains.macro.kd[0] === 2e7, `exported ${JSON.stringify(sc2).slice(0, 200)}`);
        fs.writeFileSync(file, JSON.stringify(Object.assign(sc2, { duration: 0.2 })));
        const r = spawnSync(BIN, ['run', '--scenario', file, '--out', path.join(dir, 'run')], { encoding: 'utf8', timeout: 30000 });
        assert(r.status === 0, `mmsim run of the planar-2x6 export: ${r.stderr}`);
        exported = `${head.length} CSV columns, ${sc2.name} runs`;
      } finally {
        fs.rmSync(dir, { recursive: true, force: true });
      }
      await p.click('#btn-room-leave');
      await waitFor(async () => { const s = await state(); return !s.spatial && s.visible['view-overview'] && s.tension.length === 8; }, 8000, 'back in the planar main room');
      assert(errors.length === 0, `console errors: ${JSON.stringify(errors)}`);
      return `t = ${s.t.toFixed(2)} s, 2-D views, 12 cables (ΔE ${dE.map((d) => d.toFixed(0)).join(', ')}); K_D 2e7 sent as ${JSON.stringify(kd)}; F_ext micro ${JSON.stringify(F1)}; export: ${exported}; editor: ${traj}`;
    }, 60000);

    await test('replay of a spatial recording: the LAR replayed in a lock-step room; the slider reproduces mmsim run --replay at that time', async () => {
      const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'mmsim-replay-lar-'));
      try {
        const sc = JSON.parse(JSON.stringify(scenario));
        Object.assign(sc, { name: 'lar-replayed', duration: 3, output_rate: 10, disturbances: [] });
        delete sc.end;   // the scenario's own end, as recorded
        const rec = path.join(dir, 'lar.jsonl');
        const lines = [{ type: 'scenario', scenario: sc },
          { type: 'command', t: 0.5, command: { type: 'disturbance', target: 'macro', kind: 'step', delay: 0, duration: 0, F: [2000, -1000, 0, 0, 0, 0] } },
          { type: 'command', t: 1, command: { type: 'set_gains', body: 'CPM', kp: [2e5, 2e5, 2e5, 4e5, 4e5, 4e5], kd: [2e4, 2e4, 2e4, 8e4, 8e4, 8e4] } },
          { type: 'end', t: 2.5 }];
        fs.writeFileSync(rec, lines.map((x) => JSON.stringify(x)).join('\n') + '\n');
        const run = spawnSync(BIN, ['run', '--replay', rec, '--out', dir], { encoding: 'utf8', timeout: 30000 });
        assert(run.status === 0, `mmsim run --replay: ${run.stderr}`);
        const csv = fs.readFileSync(path.join(dir, 'run.csv'), 'utf8').trim().split('\n');
        const head = csv[0].split(',');
        const rowAt = (t) => { const r = csv.slice(1).map((l) => l.split(',').map(Number)).find((v) => Math.abs(v[0] - t) < 1e-9); assert(r, `run.csv has no row at t = ${t}`); return Object.fromEntries(head.map((h, i) => [h, r[i]])); };
        await p.setInputFiles('#replay-file', rec);
        await waitFor(async () => /in 1 run/.test(await text(p, '#replay-msg')) && (await text(p, '#scenario-name')) === 'lar-replayed', 8000, 'the spatial replay room is open');
        const seekTo = async (t) => {
          await p.evaluate((v) => { const el = document.getElementById('replay-slider'); el.value = String(v); el.dispatchEvent(new Event('input')); }, t);
          return waitFor(() => p.evaluate((v) => { const f = window.__mmsim.state.latest; return f && f.bodies && Math.abs(f.t - v) < 1e-9 ? f : null; }, t), 8000, `the room reaches t = ${t}`);
        };
        const cmp = (f, r, what) => {
          const pairs = [];
          for (const [j, b] of [[0, 'LCM'], [1, 'CPM']]) {
            ['x_m', 'y_m', 'z_m'].forEach((k, i) => pairs.push([f.bodies[j].p[i], r[`${b}.${k}`], `${b}.${k}`]));
            ['qw', 'qx', 'qy', 'qz'].forEach((k, i) => pairs.push([f.bodies[j].q[i], r[`${b}.${k}`], `${b}.${k}`]));
          }
          for (const [a, b, n] of pairs) assert(Number.isFinite(b) && Math.abs(a - b) <= 5e-9 * Math.abs(b) + 1e-12, `${what}: ${n} = ${a} in the browser, ${b} in mmsim run --replay`);
        };
        const f2 = await seekTo(2);
        cmp(f2, rowAt(2), 't = 2 s');
        const f08 = await seekTo(0.8);      // backwards: the room starts over, then forwards again
        cmp(f08, rowAt(0.8), 't = 0.8 s after seeking back');
        const s = await state();
        assert(s.spatial && s.drawn, 'the replayed spatial room is not drawn in 3-D');
        await p.click('#btn-room-leave');
        assert(errors.length === 0, `console errors: ${JSON.stringify(errors)}`);
        return 't = 2 and 0.8 s equal run --replay\'s LCM and CPM poses and quaternions to the frames\' 9 digits';
      } finally {
        fs.rmSync(dir, { recursive: true, force: true });
      }
    }, 45000);
  } finally {
    await ctx.close();
  }
}
