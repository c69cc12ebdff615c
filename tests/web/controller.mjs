// Browser tests of the control-law picker (web/js/controller.js, issue 23) against the real
// server: in the planar paper room (main) the server refuses every law but its pd and the form
// shows its words; in a room of the LAR (spatial, generic model) and one of the paper robot on
// the generic model (scenarios/control/paper-pd.json), the picker switches the law live with
// set_controller: the ack, the controller_changed event in the log, the law in force shown, and
// the room's scenario (get_scenario) carrying the law; reset goes back to the scenario's.

import fs from 'node:fs';
import path from 'node:path';
import { test, assert, waitFor, text, watchPage } from './harness.mjs';

async function uploadRoom(p, name, scenario) {
  await p.selectOption('#room-source', 'upload');
  await p.setInputFiles('#room-file', { name: `${name}.json`, mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(scenario)) });
  await p.selectOption('#room-clock', 'realtime');
  await p.click('#btn-room-create');
  await waitFor(async () => (await text(p, '#scenario-name')) === name, 8000, `joined room ${name}`);
  await waitFor(async () => /law in force: pd/.test(await text(p, '#ctl-now')), 4000, 'the law in force read from the room');
}

/** pick a law in the form and send it */
async function setLaw(p, law, cables, omega, zeta) {
  await p.selectOption('#ctl-law', law);
  if (cables) await p.selectOption('#ctl-cables', cables);
  if (omega !== undefined) await p.fill('#ctl-omega', omega);
  if (zeta !== undefined) await p.fill('#ctl-zeta', zeta);
  await p.click('#btn-ctl');
}

/** the law the room runs now, from the server's own scenario file */
const roomLaw = (p) => p.evaluate(async () => (await window.__mmsim.conn.request({ type: 'get_scenario' })).scenario.controller || null);

export async function controllerTests({ browser, URL_, root, hello }) {
  const ctx = await browser.newContext({ viewport: { width: 1440, height: 900 }, deviceScaleFactor: 1 });
  const p = await ctx.newPage();
  const log = watchPage(p);
  try {
    await test('law picker, paper room (planar model): ctc is refused in the server\'s words, the law stays pd', async () => {
      await p.goto(URL_, { waitUntil: 'load', timeout: 15000 });
      await waitFor(async () => (await text(p, '#conn-status')) === 'connected', 6000, 'connected');
      await waitFor(async () => /law in force: pd, cables rigid/.test(await text(p, '#ctl-now')), 4000, 'law in force pd');
      assert(await p.isDisabled('#ctl-omega'), 'ω_n is editable under pd');
      await p.selectOption('#ctl-law', 'ctc');
      assert(!(await p.isDisabled('#ctl-omega')) && !(await p.isDisabled('#ctl-zeta')), 'ω_n, ζ not editable under ctc');
      await p.fill('#ctl-omega', '20');
      await p.click('#btn-ctl');
      const msg = await waitFor(async () => { const t = await text(p, '#ctl-msg'); return /planar room runs the paper's pd/.test(t) ? t : null; }, 4000, 'the refusal shown');
      assert(await p.evaluate(() => document.getElementById('ctl-msg').classList.contains('bad')), 'the refusal is not marked as an error');
      assert(/law in force: pd/.test(await text(p, '#ctl-now')), `law in force changed: ${await text(p, '#ctl-now')}`);
      return msg.slice(0, 110);
    }, 20000);

    if (!hello.room) { console.log('SKIP  law picker in rooms: this server has no rooms'); return; }
    const lar = JSON.parse(fs.readFileSync(path.join(root, 'scenarios/lar-spatial.json'), 'utf8'));
    lar.robot = JSON.parse(fs.readFileSync(path.join(root, 'robots/lar-spatial.json'), 'utf8'));
    lar.name = 'lar-law';
    await test('law picker, LAR room: ctc (ω_n 2, ζ 0.7) and then pd_ff on robot cables switch live; ack, controller_changed in the log, the room runs them', async () => {
      await uploadRoom(p, 'lar-law', lar);
      await setLaw(p, 'ctc', null, '2', '0.7');
      await waitFor(async () => /law ctc set \(acknowledged/.test(await text(p, '#ctl-msg')), 4000, 'ctc acknowledged');
      await waitFor(async () => /control law: ctc \(ω_n 2, ζ 0.7\), cables rigid/.test(await text(p, '#event-log')), 3000, 'controller_changed logged');
      assert(/law in force: ctc \(ω_n 2, ζ 0.7\)/.test(await text(p, '#ctl-now')), `law in force: ${await text(p, '#ctl-now')}`);
      let law = await roomLaw(p);
      assert(law && law.law === 'ctc', `the room's scenario has controller ${JSON.stringify(law)}`);
      await setLaw(p, 'pd_ff', 'robot');
      await waitFor(async () => /law pd_ff set \(acknowledged/.test(await text(p, '#ctl-msg')), 4000, 'pd_ff acknowledged');
      await waitFor(async () => /control law: pd_ff, cables robot/.test(await text(p, '#event-log')), 3000, 'second controller_changed logged');
      law = await roomLaw(p);
      assert(law && law.law === 'pd_ff' && law.cable_model === 'robot', `the room's scenario has controller ${JSON.stringify(law)}`);
      const sent = log.sent.filter((m) => m.type === 'set_controller').map((m) => m.controller);
      assert(sent.some((c) => c.law === 'ctc' && c.omega_n === 2 && c.zeta === 0.7) && sent.some((c) => c.law === 'pd_ff' && c.cable_model === 'robot'),
        `set_controller frames sent: ${JSON.stringify(sent)}`);
      const t0 = Number(await text(p, '#sim-time'));
      await waitFor(async () => Number(await text(p, '#sim-time')) > t0 + 0.5, 5000, 'the room runs on under pd_ff');
      return `the room's controller ${JSON.stringify(law)}`;
    }, 30000);

    await test('law picker: a bad ζ is refused naming the field, the law stays; reset goes back to the scenario\'s pd', async () => {
      await setLaw(p, 'ctc', null, '2', '-1');
      const msg = await waitFor(async () => { const t = await text(p, '#ctl-msg'); return /zeta/.test(t) && !/acknowledged/.test(t) ? t : null; }, 4000, 'the refusal of zeta shown');
      assert(/law in force: pd_ff/.test(await text(p, '#ctl-now')), `law in force after the refusal: ${await text(p, '#ctl-now')}`);
      await p.click('#btn-reset');
      await waitFor(async () => /law in force: pd, cables rigid/.test(await text(p, '#ctl-now')), 4000, 'pd again after reset');
      const law = await roomLaw(p);
      assert(!law || law.law === 'pd', `the room's scenario after reset has controller ${JSON.stringify(law)}`);
      return msg.slice(0, 110);
    }, 20000);

    const paper = JSON.parse(fs.readFileSync(path.join(root, 'scenarios/control/paper-pd.json'), 'utf8'));
    if (typeof paper.robot === 'string') paper.robot = JSON.parse(fs.readFileSync(path.join(root, 'robots', `${paper.robot.replace(/\.json$/, '')}.json`), 'utf8'));
    paper.name = 'paper-law';
    await test('law picker, paper robot on the generic model: ctc (ω_n 20 and ζ 1, one number for every body and axis) switches live', async () => {
      await uploadRoom(p, 'paper-law', paper);
      await setLaw(p, 'ctc', 'rigid', '20', '1');
      await waitFor(async () => /law ctc set \(acknowledged/.test(await text(p, '#ctl-msg')), 4000, 'ctc acknowledged');
      await waitFor(async () => /control law: ctc \(ω_n 20, ζ 1\)/.test(await text(p, '#event-log')), 3000, 'controller_changed logged');
      const law = await roomLaw(p);
      assert(law && law.law === 'ctc', `the room's scenario has controller ${JSON.stringify(law)}`);
      const errors = [...log.pageErrors, ...log.console].map((e) => e.text);
      assert(errors.length === 0, `console errors: ${JSON.stringify(errors)}`);
      return `the room's controller ${JSON.stringify(law).slice(0, 100)}`;
    }, 30000);
  } finally {
    await ctx.close();
  }
}
