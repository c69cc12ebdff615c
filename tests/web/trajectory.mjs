// The trajectory editor in a room of any robot (issue 20): "Load current" shows the trajectory in
// force as rows of every body; two rows typed for one body (t = 0 holding its pose, t = 1 the
// pose moved) go out as the body-named set_trajectory, are acknowledged and followed (the frames'
// desired pose of that body reaches the typed one; another body's holds still); a bad time and a bad
// rotation are refused by the server and the inputs its error names are marked; Load current then
// shows the trajectory sent.
import { assert, waitFor, sleep, text } from './harness.mjs';

/** Run the editor on page p in the room it is in; body: the body to move (its index j). */
export async function editorMoves(p, { body, j, loadRows, move, rot, badRot }) {
  await p.locator('#panel-traj').scrollIntoViewIfNeeded();
  const before = await p.locator('#traj-rows tr').count();
  await p.evaluate(() => { document.getElementById('traj-rows').textContent = ''; });   // to see the load land
  await p.click('#btn-traj-load');   // a spatial room's trajectory comes by get_scenario: wait for it
  const n = await waitFor(async () => { const k = await p.locator('#traj-rows tr').count(); return k ? k : null; }, 4000, 'Load current fills the rows');
  assert(n === loadRows, `Load current gives ${n} rows (${before} before), expected ${loadRows} (every body at every waypoint)`);
  const heads = await p.evaluate(() => [...document.querySelectorAll('#traj-head th')].map((th) => th.textContent));
  const bodies = await p.evaluate(() => [...document.querySelector('#traj-rows select').options].map((o) => o.value));
  for (let k = n - 1; k >= 0; k--) await p.locator('#traj-rows tr').nth(k).locator('button').click();
  await p.click('#btn-traj-add');
  await p.click('#btn-traj-add');
  await p.check('#traj-relative');
  const desired = () => p.evaluate((jj) => {
    const f = window.__mmsim.state.latest;
    if (!f) return null;
    if (f.bodies) return { p: f.bodies.map((b) => b.p_des) };
    return { p: [[f.desired.macro.x, f.desired.macro.y], [f.desired.micro.x, f.desired.micro.y]] };
  }, j);
  const d0 = await waitFor(desired, 3000, 'a frame');
  const target = d0.p[j].slice(0, move.length).map((v, i) => v + move[i]);   // frames carry z = 0 in 2-D
  const rows = p.locator('#traj-rows tr');
  const cell = (r, key) => rows.nth(r).locator(`[data-key="${key}"]`);
  await cell(0, 't').fill('0');
  await cell(0, 'body').selectOption(body);
  await cell(1, 't').fill('1');
  await cell(1, 'body').selectOption(body);
  for (let i = 0; i < target.length; i++) await cell(1, `p${i}`).fill(String(target[i]));
  for (let i = 0; i < rot.length; i++) await cell(1, `r${i}`).fill(String(rot[i]));
  // the values as typed go out as exact number texts (RawNumber {text}): read them as numbers
  const msg = await p.evaluate(() => JSON.parse(JSON.stringify(window.__mmsim.trajectory.message(),
    (k, v) => (v && typeof v === 'object' && Object.keys(v).length === 1 && typeof v.text === 'string' ? Number(v.text) : v))));
  const w1 = msg.waypoints[1] && msg.waypoints[1].bodies[body];
  assert(msg.relative === true && msg.waypoints.length === 2 && JSON.stringify(Object.keys(msg.waypoints[0].bodies)) === JSON.stringify([body]) &&
    JSON.stringify(msg.waypoints[0].bodies[body]) === '{}' && w1 && w1.p.length === target.length &&
    JSON.stringify(w1.rotation_deg) === JSON.stringify(rot.length === 1 ? rot[0] : rot), `the message ${JSON.stringify(msg)}`);
  await p.click('#btn-traj-send');
  await waitFor(async () => /sent \(acknowledged/.test(await text(p, '#traj-msg')), 4000, 'the editor says acknowledged');
  const d1 = await waitFor(async () => {
    const d = await desired();
    return d && target.every((v, i) => Math.abs(d.p[j][i] - v) <= 1e-6 * Math.max(1, Math.abs(v))) ? d : null;
  }, 6000, `the desired pose of ${body} reaches ${JSON.stringify(target)}`);
  // the body not named holds its desired pose of the command's moment: it stays
  const other = 1 - j;
  await sleep(400);
  const d2 = await desired();
  assert(d2.p[other].every((v, i) => Math.abs(v - d1.p[other][i]) <= 1e-9 * Math.max(1, Math.abs(v))),
    `the unnamed body moves: ${JSON.stringify(d1.p[other])} -> ${JSON.stringify(d2.p[other])}`);
  // a time out of order: the server names waypoints[1].t, the editor marks that input
  await cell(1, 't').fill('-1');
  await p.click('#btn-traj-send');
  const e1 = await waitFor(async () => { const t = await text(p, '#traj-msg'); return /waypoints\[1\]\.t/.test(t) ? t : null; }, 3000, 'the error names waypoints[1].t');
  assert((await cell(1, 't').getAttribute('aria-invalid')) === 'true', 'the offending t is not marked');
  // a rotation the robot cannot take (beyond 180 degrees): its rotation inputs are marked
  await cell(1, 't').fill('1');
  await cell(1, `r${rot.length - 1}`).fill(String(badRot));
  await p.click('#btn-traj-send');
  const e2 = await waitFor(async () => { const t = await text(p, '#traj-msg'); return /rotation_deg/.test(t) ? t : null; }, 3000, 'the error names rotation_deg');
  assert((await cell(1, `r${rot.length - 1}`).getAttribute('aria-invalid')) === 'true' && (await cell(1, 'p0').getAttribute('aria-invalid')) === null,
    'the rotation inputs are not marked (or the position is)');
  // Load current now shows the trajectory sent: every body at both waypoints, the moved pose in it
  await p.evaluate(() => { document.getElementById('traj-rows').textContent = ''; });
  await p.click('#btn-traj-load');
  const back = await waitFor(async () => {
    const rs = await p.evaluate(() => [...document.querySelectorAll('#traj-rows tr')].map((tr) => ({
      body: tr.querySelector('[data-key="body"]').value, x: Number(tr.querySelector('[data-key="p0"]').value) })));
    return rs.length === 2 * bodies.length ? rs : null;
  }, 3000, `Load current gives ${2 * bodies.length} rows`);
  assert(back.some((r) => r.body === body && Math.abs(r.x - target[0]) <= 1e-6 * Math.max(1, Math.abs(target[0]))),
    `the loaded rows ${JSON.stringify(back)} lack ${body} at x = ${target[0]}`);
  return `columns ${heads.join(' ')}; bodies ${bodies.join(', ')}; ${body} to ${target.map((v) => +v.toFixed(4)).join(', ')}; errors "${e1}", "${e2}"`;
}
