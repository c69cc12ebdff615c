// Browser tests of rooms (protocol/README.md, Rooms) in a second context, so the main page
// stays in room main: the URL names the room, create from the server's scenario folder or an
// uploaded file, join, lock-step stepping, and a late joiner's view of a failed room.

import { test, assert, waitFor, text, watchPage } from './harness.mjs';

export async function roomsTests({ browser, URL_, hello }) {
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
      await p.goto(URL_, { waitUntil: 'load', timeout: 5000 });
      await waitFor(async () => (await text(p, '#conn-status')) === 'connected', 3000, 'connected');
      await waitFor(async () => (await text(p, '#room-name')) === 'main', 2000, 'header says room main');
      await p.click('#btn-rooms-refresh');
      await waitFor(async () => /main/.test(await text(p, '#room-list')), 2000, 'the list shows main');
      await p.selectOption('#room-source', 'server');
      await p.fill('#room-scenario', 'webtest');
      await p.selectOption('#room-clock', 'lockstep');
      await p.fill('#room-new-name', 'dash lockstep');
      await p.click('#btn-room-create');
      const ack = await waitFor(() => l.received.find((m) => m.type === 'ack' && m.command === 'create_room'), 3000, 'create_room acknowledged');
      await waitFor(async () => (await text(p, '#room-name')) === 'dash lockstep', 3000, 'joined: the header names the room');
      assert(new URL(p.url()).searchParams.get('room') === ack.room, `the URL ${p.url()} does not name room ${ack.room}`);
      assert(/lock-step/.test(await text(p, '#run-state')), `run state "${await text(p, '#run-state')}" in a lock-step room`);
      assert(await p.locator('#btn-pause').isDisabled() && !(await p.locator('#btn-step').isDisabled()), 'in a lock-step room pause should be off and step on');
      const t0 = Number(await text(p, '#sim-time'));
      await p.fill('#step-dt', '0.5');
      await p.click('#btn-step');
      await waitFor(async () => Math.abs(Number(await text(p, '#sim-time')) - (t0 + 0.5)) < 1e-6, 3000, 'the step moved the room by 0.5 s');
      // the shared address opens the same room
      const q = await ctx.newPage();
      await q.goto(p.url(), { waitUntil: 'load', timeout: 5000 });
      await waitFor(async () => (await text(q, '#room-name')) === 'dash lockstep' && Number(await text(q, '#sim-time')) === t0 + 0.5, 3000, 'the shared URL shows the same room at the same time');
      await q.close();
      await p.click('#btn-room-leave');
      await waitFor(async () => (await text(p, '#room-name')) === 'main' && !new URL(p.url()).searchParams.has('room'), 3000, 'back in main, the URL without a room');
      return `room ${ack.room}: t ${t0} → ${t0 + 0.5} s by one step; shared URL ${new URL(p.url()).pathname}?room=${ack.room}`;
    }, 25000);

    await test('rooms: a room from an uploaded scenario; a late joiner after its solver failure sees the reason', async () => {
      // a scenario whose solver may take 1 step per advance: the first step fails
      const brittle = { name: 'brittle', duration: 60, disturbances: [], solver: { max_steps: 1, rtol: 1e-12, atol: 1e-12 },
        trajectory: { waypoints: [{ t: 0, X: [0, 0, 0] }, { t: 1, X: [1, 1, -5] }] } };
      await p.selectOption('#room-source', 'upload');
      await p.setInputFiles('#room-file', { name: 'brittle.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(brittle)) });
      await p.selectOption('#room-clock', 'lockstep');
      await p.fill('#room-new-name', '');
      const n0 = l.received.length;
      await p.click('#btn-room-create');
      const ack = await waitFor(() => l.received.slice(n0).find((m) => m.type === 'ack' && m.command === 'create_room'), 3000, 'create_room acknowledged');
      await waitFor(async () => (await text(p, '#scenario-name')) === 'brittle', 3000, 'joined the uploaded scenario\'s room');
      await p.click('#btn-step');
      const why = await waitFor(async () => ((await text(p, '#run-state')) === 'failed' ? text(p, '#run-reason') : null), 3000, 'the room failed');
      const late = await ctx.newPage();
      await late.goto(`${URL_}?room=${ack.room}`, { waitUntil: 'load', timeout: 5000 });
      const lateWhy = await waitFor(async () => ((await text(late, '#run-state')) === 'failed' ? text(late, '#run-reason') : null), 3000, 'the late joiner sees "failed"');
      assert(/IDA_TOO_MUCH_WORK/.test(lateWhy) && lateWhy === why, `late joiner's reason "${lateWhy}", the room's "${why}"`);
      await late.close();
      await p.click('#btn-room-leave');
      assert(l.pageErrors.length === 0, `page errors: ${JSON.stringify(l.pageErrors)}`);
      return `late joiner: "${lateWhy.slice(0, 70)}…"`;
    }, 20000);
  } finally {
    await ctx.close();
  }
}
