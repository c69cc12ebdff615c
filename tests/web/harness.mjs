// The browser tests' small harness: one PASS/FAIL line per test, bounded waits, page watchers,
// and the colour arithmetic (CIEDE2000) the colour checks use.

export const results = [];
// Waits are liveness bounds, never speed claims (a loaded machine may be slow): every bound a test
// names is stretched by SLACK, and the times measured are reported in the PASS lines instead.
export const SLACK = Number(process.env.MMSIM_WAIT_SLACK || 4);
export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

function withTimeout(p, ms, what) {
  let timer;
  return Promise.race([
    p.finally(() => clearTimeout(timer)),
    new Promise((_, rej) => { timer = setTimeout(() => rej(new Error(`${what}: timed out after ${ms} ms`)), ms); }),
  ]);
}

export async function test(name, fn, timeoutMs = 20000) {
  const t0 = Date.now();
  try {
    const note = await withTimeout(Promise.resolve().then(fn), timeoutMs * SLACK, name);
    const ms = Date.now() - t0;
    results.push({ name, ok: true });
    console.log(`PASS  ${name} (${ms} ms)${note ? ' — ' + note : ''}`);
  } catch (e) {
    results.push({ name, ok: false, why: e.message });
    console.log(`FAIL  ${name}: ${e.message}`);
  }
}

export function assert(cond, msg) { if (!cond) throw new Error(msg); }

/** Run a check of what the page shows until it holds (at most `tries` times, 250 ms apart): a
 * loaded machine may read the page between a frame's data and its redraw. The last failure is
 * thrown. */
export async function settled(fn, tries = 6) {
  for (let k = 1; ; k++) {
    try { return await fn(); } catch (e) { if (k >= tries) throw e; }
    await sleep(250);
  }
}

/** Poll `fn` until it returns a truthy value; throws with `what` (and the last value) when SLACK times
 * `ms` have passed. */
export async function waitFor(fn, ms, what, every = 50) {
  ms = Math.max(ms, 250) * SLACK;
  const end = Date.now() + ms;
  let last;
  for (;;) {
    try { last = await fn(); } catch (e) { last = `(${e.message})`; }
    if (last && !(typeof last === 'object' && last.ok === false)) return last;
    if (Date.now() >= end) throw new Error(`${what} (not within ${ms} ms; last: ${JSON.stringify(last)})`);
    await sleep(every);
  }
}

export function watchPage(page) {
  const log = { console: [], pageErrors: [], sent: [], received: [], states: 0 };
  page.on('console', (m) => { if (m.type() === 'error') log.console.push({ text: m.text(), at: Date.now() }); });
  page.on('pageerror', (e) => log.pageErrors.push({ text: e.message, at: Date.now() }));
  page.on('websocket', (ws) => {
    ws.on('framesent', (f) => { try { log.sent.push(JSON.parse(f.payload)); } catch { log.sent.push({ raw: String(f.payload) }); } });
    ws.on('framereceived', (f) => {
      let m;
      try { m = JSON.parse(f.payload); } catch { return; }
      if (m.type === 'state') { log.states++; log.lastState = m; } else log.received.push(m);
    });
  });
  return log;
}

export const text = (page, sel) => page.locator(sel).first().textContent({ timeout: 2000 });
export function replyTo(log, id) { return log.received.find((m) => m.id === id && (m.type === 'ack' || m.type === 'error')); }

/** Send through the page's own connection and wait for the reply (ack or error). */
export function request(page, msg) {
  return page.evaluate((m) => window.__mmsim.conn.request(m).then((a) => a, (e) => ({ error: e.server || { message: e.message } })), msg);
}

/** Non-background pixels of each canvas (background = the theme's canvas colour). */
export async function pixelCounts(page, ids) {
  return page.evaluate((list) => {
    const hex = window.__mmsim.theme.colors.bg;
    const n0 = parseInt(hex.slice(1), 16), bg = [(n0 >> 16) & 255, (n0 >> 8) & 255, n0 & 255];
    return list.map((id) => {
      const c = document.getElementById(id);
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) {
        if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 24) n++;
      }
      return { id, n, total: c.width * c.height, w: c.width, h: c.height };
    });
  }, ids);
}

// ------------------------------------------------------------------ colour
function lin(c) { c /= 255; return c <= 0.04045 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4); }
export function rgbOf(css) {
  const m = /^#([0-9a-f]{6})$/i.exec(css.trim());
  if (m) { const n = parseInt(m[1], 16); return [(n >> 16) & 255, (n >> 8) & 255, n & 255]; }
  const r = /rgba?\(\s*(\d+)[ ,]+(\d+)[ ,]+(\d+)/.exec(css);
  if (r) return [Number(r[1]), Number(r[2]), Number(r[3])];
  throw new Error(`not a colour: ${css}`);
}
function lab([R, G, B]) {
  const r = lin(R), g = lin(G), b = lin(B);
  const X = 0.4124 * r + 0.3576 * g + 0.1805 * b, Y = 0.2126 * r + 0.7152 * g + 0.0722 * b, Z = 0.0193 * r + 0.1192 * g + 0.9505 * b;
  const f = (t) => (t > 216 / 24389 ? Math.cbrt(t) : (24389 / 27 * t + 16) / 116);
  const fx = f(X / 0.95047), fy = f(Y), fz = f(Z / 1.08883);
  return [116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)];
}
/** CIEDE2000 colour difference of two CSS colours (Sharma, Wu & Dalal 2005). */
export function deltaE2000(c1, c2) {
  const [L1, a1, b1] = lab(rgbOf(c1)), [L2, a2, b2] = lab(rgbOf(c2));
  const rad = Math.PI / 180, p7 = (x) => Math.pow(x, 7);
  const Cb = (Math.hypot(a1, b1) + Math.hypot(a2, b2)) / 2;
  const G = 0.5 * (1 - Math.sqrt(p7(Cb) / (p7(Cb) + p7(25))));
  const a1p = (1 + G) * a1, a2p = (1 + G) * a2;
  const C1p = Math.hypot(a1p, b1), C2p = Math.hypot(a2p, b2);
  const hue = (b, a) => { if (a === 0 && b === 0) return 0; const x = Math.atan2(b, a) / rad; return x < 0 ? x + 360 : x; };
  const h1p = hue(b1, a1p), h2p = hue(b2, a2p);
  let dh = 0;
  if (C1p * C2p !== 0) { dh = h2p - h1p; if (dh > 180) dh -= 360; else if (dh < -180) dh += 360; }
  const dL = L2 - L1, dC = C2p - C1p, dH = 2 * Math.sqrt(C1p * C2p) * Math.sin((dh / 2) * rad);
  const Lb = (L1 + L2) / 2, Cbp = (C1p + C2p) / 2;
  let hb = h1p + h2p;
  if (C1p * C2p !== 0) hb = Math.abs(h1p - h2p) <= 180 ? hb / 2 : (h1p + h2p < 360 ? (hb + 360) / 2 : (hb - 360) / 2);
  const T = 1 - 0.17 * Math.cos((hb - 30) * rad) + 0.24 * Math.cos(2 * hb * rad) + 0.32 * Math.cos((3 * hb + 6) * rad) - 0.2 * Math.cos((4 * hb - 63) * rad);
  const dth = 30 * Math.exp(-Math.pow((hb - 275) / 25, 2));
  const RC = 2 * Math.sqrt(p7(Cbp) / (p7(Cbp) + p7(25)));
  const SL = 1 + (0.015 * Math.pow(Lb - 50, 2)) / Math.sqrt(20 + Math.pow(Lb - 50, 2)), SC = 1 + 0.045 * Cbp, SH = 1 + 0.015 * Cbp * T;
  const RT = -Math.sin(2 * dth * rad) * RC;
  return Math.sqrt(Math.pow(dL / SL, 2) + Math.pow(dC / SC, 2) + Math.pow(dH / SH, 2) + RT * (dC / SC) * (dH / SH));
}
