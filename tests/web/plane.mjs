// Browser tests of the 2-D views of dim-2 robots (web/js/plane.js) and of the one generic frame
// every view and plot reads (web/js/bodies.js): a paper frame that carries `bodies[]` and
// `cables` end points (as every frame does once the paper room runs on the generic engine) is
// drawn and plotted from those, not from its planar fields; a planar frame without them (an older
// recording) is read through the robot into the same form.

import fs from 'node:fs';
import path from 'node:path';
import { test, assert, waitFor, text, deltaE2000 } from './harness.mjs';

/** What the 2-D views of page p drew last (CSS px), with the frame's end points projected by
 *  the same view, the overview's pixels 20-50 % along each ground cable (3 x 3 device pixels
 *  around each point) and the labels' overlaps. */
export function plane(p) {
  return p.evaluate(() => {
    const m = window.__mmsim, ov = m.views.overview, cl = m.views.closeup, f = m.state.latest;
    const vis = (id) => !!document.getElementById(id).offsetParent;
    const pr = ov.projected;
    const ends = [], pixels = [];
    if (pr && f && f.cables && Array.isArray(f.cables.A)) {
      f.cables.A.forEach((A, i) => {
        const a = ov.P(A), b = ov.P(f.cables.B[i]);
        ends.push([i, Math.hypot(a[0] - pr.A[i][0], a[1] - pr.A[i][1]), Math.hypot(b[0] - pr.B[i][0], b[1] - pr.B[i][1])]);
      });
    }
    if (pr) {
      // each ground cable's pixels at 20, 30, 40 and 50 % of the way from its winch to the body,
      // 3 x 3 device pixels around each point (a line of low tension is about a pixel wide, so
      // the one pixel nearest the point may be an anti-aliased blend with the background)
      const g = ov.canvas.getContext('2d');
      m.state.hello.robot.cables.forEach((c, i) => {
        if (c.anchor !== 'ground') return;
        const A = pr.A[i], B = pr.B[i];
        pixels.push([0.2, 0.3, 0.4, 0.5].flatMap((k) => {
          const x = Math.round((A[0] + k * (B[0] - A[0])) * ov.dpr), y = Math.round((A[1] + k * (B[1] - A[1])) * ov.dpr);
          const d = g.getImageData(x - 1, y - 1, 3, 3).data, out = [];
          for (let q = 0; q < 9; q++) out.push(`rgb(${d[4 * q]},${d[4 * q + 1]},${d[4 * q + 2]})`);
          return out;
        }));
      });
    }
    const overlaps = [['overview', ov], ['closeup', cl]].flatMap(([k, v]) => {
      const ls = v.labels || [], bad = [];
      for (let i = 0; i < ls.length; i++) for (let j = i + 1; j < ls.length; j++) {
        const a = ls[i], b = ls[j];
        if (a.x < b.x + b.w - 0.5 && b.x < a.x + a.w - 0.5 && a.y < b.y + b.h - 0.5 && b.y < a.y + a.h - 0.5) bad.push(`${k}: "${a.text}" over "${b.text}"`);
      }
      return bad;
    });
    return { t: f && f.t, drawn: !!pr && !!cl.projected, overview: pr, closeup: cl.projected, w: ov.w, h: ov.h, ends, pixels, overlaps,
      visible: Object.fromEntries(['view-space', 'view-space-close', 'view-error', 'view-overview', 'view-closeup'].map((id) => [id, vis(id)])),
      cables: m.theme.cables.slice(), tension: m.plots.tension ? m.plots.tension.series.slice(1).map((s) => ({ label: s.label })) : [] };
  });
}

export async function planeUnitTests({ browser, URL_, root }) {
  const robot = JSON.parse(fs.readFileSync(path.join(root, 'robots/paper-2x4rpr.json'), 'utf8'));
  delete robot.description;
  const ctx = await browser.newContext({ viewport: { width: 1200, height: 900 }, deviceScaleFactor: 1 });
  const p = await ctx.newPage();
  const errors = [];
  p.on('pageerror', (e) => errors.push(e.message));
  p.on('console', (m) => { if (m.type() === 'error' && !/WebSocket/.test(m.text())) errors.push(m.text()); });
  try {
    await p.goto(URL_, { waitUntil: 'load', timeout: 15000 });
    await waitFor(async () => (await text(p, '#conn-status')) === 'connected', 6000, 'connected');
    await waitFor(() => p.evaluate(() => !!(window.__mmsim.state.latest && window.__mmsim.state.latest.macro)), 6000, 'a planar frame of the paper room');

    await test('paper robot, a frame with bodies[] and cable end points besides its planar fields: the 2-D views, the history and the error view read bodies[]; without them the planar fields', async () => {
      const r = await p.evaluate(async (robot) => {
        const { genericFrame, quatZ } = await import('/js/bodies.js');
        const { CloseupView, OverviewView, planeGeometry } = await import('/js/plane.js');
        const { robotColumns } = await import('/js/state.js');
        const m = window.__mmsim;
        const hello = { robot, scenario: m.state.hello.scenario };
        const planar = JSON.parse(JSON.stringify(m.state.latest));
        // the bodies 2 m / 1 m away from where the planar fields put them, turned 3° more
        const D = Math.PI / 180;
        const pose = (x, y, deg) => ({ p: [x, y, 0], q: quatZ(deg), deg });
        const P0 = pose(planar.macro.x + 2, planar.macro.y - 1, planar.macro.phi_deg + 3);
        const P1 = pose(planar.micro.x + 2.5, planar.micro.y - 1, planar.micro.psi_deg + 3);
        const world = (P, r) => { const c = Math.cos(P.deg * D), s = Math.sin(P.deg * D); return [P.p[0] + c * r[0] - s * r[1], P.p[1] + s * r[0] + c * r[1], 0]; };
        const byName = { macro: P0, micro: P1 };
        const A = robot.cables.map((c) => (c.anchor === 'ground' ? [c.anchor_point[0], c.anchor_point[1], 0] : world(byName[c.anchor], c.anchor_point)));
        const B = robot.cables.map((c) => world(byName[c.body], c.point));
        const f = JSON.parse(JSON.stringify(planar));
        f.bodies = [['macro', P0], ['micro', P1]].map(([name, P]) => ({ name, p: P.p, q: P.q, p_des: [P.p[0] + 0.001, P.p[1] - 0.002, 0], q_des: quatZ(P.deg + 0.5), err_mm: Math.hypot(1, 2), rot_err_deg: 0.5 }));
        f.cables = Object.assign({}, f.cables, { A, B, name: robot.cables.map((c) => c.name) });
        f.disturbance = { F_D: [1, 2, 0], F_d: [0, 0, 0], F_ext: [[111, -222, 0, 0, 0, 5], [0, 33, 0, 0, 0, 0]] };
        const same = genericFrame(hello, f) === f;
        const c = document.createElement('canvas');
        c.style.cssText = 'position:fixed;left:0;top:0;width:480px;height:480px;z-index:99';
        document.body.appendChild(c);
        const cl = new CloseupView(c);
        cl.resize();
        cl.draw(hello, f);
        const drawnB = cl.projected.B.map((q, i) => { const w = cl.P(B[i]); return Math.hypot(q[0] - w[0], q[1] - w[1]); });
        const drawnBody = cl.projected.bodies.map((b, j) => { const w = cl.P([f.bodies[j].p[0], f.bodies[j].p[1]]); return Math.hypot(b.p[0] - w[0], b.p[1] - w[1]); });
        const arrows = cl.labels.map((l) => l.text).filter((t) => /^F_/.test(t));
        const ov = new OverviewView(c);
        ov.resize();
        ov.draw(hello, f);
        const w0 = ov.P([P0.p[0], P0.p[1]]), drawnOv = Math.hypot(ov.projected.bodies[0].p[0] - w0[0], ov.projected.bodies[0].p[1] - w0[1]);
        const { ErrorView } = await import('/js/draw.js');
        const ev = new ErrorView(c);
        ev.resize();
        ev.draw(hello, f, [], 0);
        const errSummary = ev.summary;
        const cols = Object.fromEntries(robotColumns(robot).map(([n, g]) => [n, g(genericFrame(hello, f))]));
        const old = planeGeometry(hello, planar).bodies[0].c;
        const oldCols = Object.fromEntries(robotColumns(robot).map(([n, g]) => [n, g(genericFrame(hello, planar))]));
        c.remove();
        return { same, drawnB, drawnBody, drawnOv, arrows, errSummary, cols, old, oldCols, planar: { macro: planar.macro, error: planar.error, F_D: planar.disturbance && planar.disturbance.F_D }, P0: P0.p };
      }, robot);
      assert(r.same, 'genericFrame did not take the frame with bodies[] as it is');
      assert(r.drawnB.length === 8 && r.drawnB.every((d) => d < 1e-6), `the close-up's cable attachments are off the frame's cables.B by ${JSON.stringify(r.drawnB)} px`);
      assert(r.drawnBody.every((d) => d < 1e-6), `the close-up's bodies are off the frame's bodies[].p by ${JSON.stringify(r.drawnBody)} px`);
      assert(r.arrows.some((t) => /^F_D 248 N/.test(t)) && r.arrows.some((t) => /^F_d 33 N/.test(t)), `arrows drawn from F_ext: ${JSON.stringify(r.arrows)}`);
      assert(r.drawnOv < 1e-6, `the overview's macro platform is ${r.drawnOv} px off the frame's bodies[0].p`);
      // the error view: actual − desired of bodies[] (−1 mm, +2 mm: 2.24 mm), not the planar error
      assert(/macro 2\.24 mm/.test(r.errSummary), `error view "${r.errSummary}"`);
      const near = (a, b) => Math.abs(a - b) <= 1e-9 * Math.max(1, Math.abs(b));
      assert(near(r.cols.b0_ex, 0.001) && near(r.cols.b0_ey, -0.002) && near(r.cols.b0_rot, 0.5) && r.cols.F0_x === 111 && r.cols.F1_y === 33,
        `history columns from bodies[]: b0_ex ${r.cols.b0_ex}, b0_ey ${r.cols.b0_ey}, b0_rot ${r.cols.b0_rot}, F0_x ${r.cols.F0_x}, F1_y ${r.cols.F1_y}`);
      // the planar fields alone (no bodies): the same views and columns read them
      assert(near(r.old[0], r.planar.macro.x) && near(r.old[1], r.planar.macro.y), `planar frame: body 0 at ${JSON.stringify(r.old)}, macro at ${JSON.stringify(r.planar.macro)}`);
      assert(near(r.oldCols.b0_ex, r.planar.error.macro.x) && near(r.oldCols.b0_rot, r.planar.error.macro.phi_deg) && r.oldCols.F0_x === r.planar.F_D[0],
        `planar frame columns ${JSON.stringify([r.oldCols.b0_ex, r.oldCols.b0_rot, r.oldCols.F0_x])} vs error ${JSON.stringify(r.planar.error.macro)}, F_D ${JSON.stringify(r.planar.F_D)}`);
      assert(errors.length === 0, `page errors: ${JSON.stringify(errors)}`);
      return `bodies[] drawn to < 1e-6 px, arrows ${r.arrows.join(', ')}; columns b0_ex ${r.cols.b0_ex.toExponential(3)}, F0_x ${r.cols.F0_x}; planar fallback b0_ex ${r.oldCols.b0_ex.toExponential(3)}`;
    });

    await test('paper room (real server): the 2-D views are drawn from the robot file\'s cables, the ground winches on Table 1\'s circle, the ground cables in their colours', async () => {
      const s = await waitFor(async () => { const s = await plane(p); return s.drawn ? s : null; }, 4000, 'the 2-D views drawn');
      assert(s.visible['view-overview'] && s.visible['view-closeup'] && !s.visible['view-space'], `views ${JSON.stringify(s.visible)}`);
      const ov = s.overview;
      assert(ov.A.length === 8 && ov.B.length === 8 && ov.bodies.length === 2, `overview: ${ov.A.length} winch points, ${ov.B.length} attachments`);
      const pts = [...ov.A, ...ov.B, ...ov.bodies.map((b) => b.p)];
      const out = pts.filter(([x, y]) => !(x >= 0 && x <= s.w && y >= 0 && y <= s.h));
      assert(out.length === 0, `${out.length} of ${pts.length} points outside the canvas`);
      // the ground winches are Table 1's: R_A 900 m at −135, −45, 45, 135°
      const c = [s.w / 2, s.h / 2];
      const r = ov.A.slice(0, 4).map((a) => Math.hypot(a[0] - c[0], a[1] - c[1]));
      assert(Math.max(...r) - Math.min(...r) < 0.5, `ground winches at ${r.map((v) => v.toFixed(1))} px from the centre`);
      assert(s.tension.map((x) => x.label).join(',') === 'A1,A2,A3,A4,a1,a2,a3,a4', `tension series ${s.tension.map((x) => x.label)}`);
      assert(s.overlaps.length === 0, `labels overlap: ${s.overlaps.join('; ')}`);
      const dE = s.pixels.map((px, i) => Math.min(...px.map((c) => deltaE2000(c, s.cables[i]))));
      assert(dE.length === 4 && dE.every((d) => d < 12), `the ground cables' pixels differ from their colours by ΔE ${dE.map((d) => d.toFixed(1)).join(', ')}`);
      return `8 cables; winches ${r[0].toFixed(1)} px from the centre; ground cables ΔE ${dE.map((d) => d.toFixed(1)).join(', ')}`;
    });
  } finally {
    await ctx.close();
  }
}
