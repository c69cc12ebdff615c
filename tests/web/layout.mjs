// Browser tests of the layout in other browsers' shapes: a 390×844 phone and the light theme,
// each in its own context on the same live server.

import { test, assert, waitFor, text, pixelCounts, watchPage, deltaE2000 } from './harness.mjs';

export async function layoutTests({ browser, URL_ }) {
  await test('phone 390×844: no sideways scroll, the controls one tab from the views, Inject visibly acts', async () => {
    const ctx = await browser.newContext({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 2, isMobile: true, hasTouch: true });
    const p = await ctx.newPage();
    const l = watchPage(p);
    try {
      await p.goto(URL_, { waitUntil: 'load', timeout: 15000 });
      await waitFor(async () => (await text(p, '#conn-status')) === 'connected', 3000, 'phone connected');
      const over = async (what) => {
        const r = await p.evaluate(() => ({ sw: document.documentElement.scrollWidth, cw: document.documentElement.clientWidth,
          wide: [...document.querySelectorAll('body *')].filter((e) => e.offsetParent && e.getBoundingClientRect().right > document.documentElement.clientWidth + 0.5).map((e) => e.id || e.className || e.tagName).slice(0, 5) }));
        assert(r.sw <= r.cw && r.wide.length === 0, `${what}: page ${r.sw} px wide in a ${r.cw} px window; beyond the edge: ${JSON.stringify(r.wide)}`);
      };
      await over('views');
      const views = await p.locator('#view-overview').boundingBox();
      assert(views && views.width >= 340 && views.y + views.height <= 844, `the view is ${JSON.stringify(views)}`);
      for (const tab of ['gains', 'path', 'plots', 'log', 'run']) { await p.click(`#tabs [data-tab="${tab}"]`); await over(`tab ${tab}`); }
      await p.click('#tabs [data-tab="plots"]');
      const plotW = await p.evaluate(() => window.__mmsim.plotter.instances.tension.width);
      assert(plotW >= 330, `plots ${plotW} px wide on the phone`);
      // one tab press from the views: the disturbance controls, Inject within the screen, the view still there
      await p.click('#tabs [data-tab="dist"]');
      const btn = await p.locator('#btn-inject').boundingBox();
      assert(btn && btn.y >= 0 && btn.y + btn.height <= 844, `Inject at ${JSON.stringify(btn)} is off the 844 px screen`);
      const v2 = await p.locator('#view-overview').boundingBox();
      assert(v2 && v2.y + v2.height <= btn.y, 'the view is not above the controls');
      await p.selectOption('#dist-target', 'macro');
      await p.selectOption('#dist-kind', 'pulse');
      await p.fill('#dist-magnitude', '1000');
      await p.fill('#dist-duration', '3');
      await p.tap('#btn-inject');
      const msg = await waitFor(async () => { const t = await text(p, '#dist-msg'); return /added/.test(t) ? t : null; }, 2000, 'the phone\'s form says the pulse was added');
      const m = await p.locator('#dist-msg').boundingBox();
      assert(m.y + m.height <= 844, `the acknowledgement is off screen (${JSON.stringify(m)})`);
      await waitFor(() => p.evaluate(() => window.__mmsim.views.overview.labels.some((x) => /^F_D/.test(x.text))), 4000, 'the view shows the F_D arrow');
      assert(l.pageErrors.length === 0, `page errors: ${JSON.stringify(l.pageErrors)}`);
      return `Inject at y ${btn.y.toFixed(0)}–${(btn.y + btn.height).toFixed(0)} px; view ${views.width.toFixed(0)}×${views.height.toFixed(0)}; plots ${plotW} px; "${msg}"`;
    } finally {
      await ctx.close();
    }
  }, 45000);

  await test('light and dark themes follow the system setting, views and cables included', async () => {
    const seen = [];
    for (const scheme of ['light', 'dark']) {
      const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 }, colorScheme: scheme });
      const p = await ctx.newPage();
      try {
        await p.goto(URL_, { waitUntil: 'load', timeout: 15000 });
        await waitFor(async () => (await text(p, '#conn-status')) === 'connected', 3000, `${scheme}: connected`);
        await waitFor(async () => (await pixelCounts(p, ['view-overview']))[0].n > 1000, 2000, `${scheme}: overview drawn`);
        const r = await p.evaluate(() => {
          const c = document.getElementById('view-overview');
          const d = c.getContext('2d').getImageData(2, 2, 1, 1).data;
          return { body: getComputedStyle(document.body).backgroundColor, corner: `rgb(${d[0]}, ${d[1]}, ${d[2]})`, bg: window.__mmsim.theme.colors.bg, dark: window.__mmsim.theme.dark, cables: window.__mmsim.theme.cables.slice() };
        });
        const lum = (css) => { const m = /(\d+), (\d+), (\d+)/.exec(css); return (Number(m[1]) + Number(m[2]) + Number(m[3])) / 3; };
        assert(scheme === 'light' ? lum(r.body) > 200 && !r.dark : lum(r.body) < 60 && r.dark, `${scheme}: page background ${r.body}`);
        assert(deltaE2000(r.corner, r.bg) < 2, `${scheme}: the canvas is drawn on ${r.corner}, not the theme's ${r.bg}`);
        for (const c of r.cables) assert(deltaE2000(c, r.bg) >= 20, `${scheme}: cable colour ${c} too close to the background ${r.bg}`);
        seen.push(`${scheme}: page ${r.body}, canvas ${r.bg}`);
      } finally {
        await ctx.close();
      }
    }
    return seen.join('; ');
  }, 45000);
}
