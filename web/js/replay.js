// Replay of a recording (`mmsim serve --record`, protocol/README.md, Recording) on the server:
// the recording's scenario becomes a lock-step room, and the page steps that room to each
// recorded command's time and sends the command, so every frame shown is the server's own
// simulation (the page computes no physics). The time slider seeks (backwards: reset, then
// forwards again), play steps on at `speed` × real time. The recording's first run is replayed:
// up to its first reset or restart, or its end.

const $ = (id) => document.getElementById(id);
// recorded commands that only steer the wall clock: a lock-step room advances by our steps
const CLOCK_ONLY = new Set(['pause', 'resume', 'step', 'set_time_scale']);
const PLAY_HZ = 20;

/** The recording's scenario, the commands of its first run, and its end time. */
export function parseRecording(text) {
  const lines = text.split('\n').map((l) => l.trim()).filter((l) => l !== '');
  if (!lines.length) throw new Error('the file is empty');
  const rows = lines.map((l, i) => { try { return JSON.parse(l); } catch (e) { throw new Error(`line ${i + 1}: not JSON (${e.message})`); } });
  if (!rows[0] || rows[0].type !== 'scenario' || typeof rows[0].scenario !== 'object') throw new Error('line 1: expected {"type":"scenario", ...} (a file written by mmsim serve --record)');
  const scenario = rows[0].scenario;
  const commands = [];
  let end = typeof scenario.duration === 'number' ? scenario.duration : Infinity, cut = null;
  for (let i = 1; i < rows.length; i++) {
    const r = rows[i];
    if (r.type === 'restart' || (r.type === 'command' && r.command && r.command.type === 'reset')) { end = Math.min(end, r.t); cut = `a ${r.type === 'restart' ? 'restart' : 'reset'} at t = ${r.t} s`; break; }
    if (r.type === 'end' || r.type === 'failure') { end = Math.min(end, r.t); break; }
    if (r.type !== 'command' || !r.command || typeof r.t !== 'number') continue;
    if (!CLOCK_ONLY.has(r.command.type)) commands.push({ t: r.t, command: r.command });
  }
  return { scenario, commands, end, cut };
}

export class Replay {
  /** @param rooms rooms.js's Rooms (it learns the scenario of the replay room) */
  constructor(conn, controls, state, rooms) {
    this.rooms = rooms;
    this.conn = conn;
    this.controls = controls;
    this.state = state;
    this.rec = null;
    this.room = null;
    this.t = 0;          // the room's time, as its last ack said
    this.next = 0;       // index of the next command to send
    this.busy = Promise.resolve();
    this.want = null;    // the latest seek target not yet reached
    this.inflight = 0;   // seeks under way
    this.timer = null;
    $('replay-file').addEventListener('change', () => this.open($('replay-file').files[0]));
    $('replay-slider').addEventListener('input', () => this.seek(Number($('replay-slider').value)));
    $('btn-replay-play').addEventListener('click', () => (this.timer ? this.pause() : this.play()));
    this.show();
  }

  get speed() { return Number($('replay-speed').value); }

  msg(text, kind) { const o = $('replay-msg'); o.className = `form-msg${kind ? ` ${kind}` : ''}`; o.textContent = text; }

  show() {
    const on = !!this.rec && this.state.hello && this.state.hello.room && this.state.hello.room.id === this.room;
    for (const id of ['replay-slider', 'btn-replay-play', 'replay-speed']) $(id).disabled = !on;
    $('replay-file').disabled = !(this.state.hello && this.state.hello.room);   // needs a server with rooms
    $('replay-time').textContent = this.rec ? `${this.t.toFixed(2)} / ${this.rec.end.toFixed(2)} s` : '–';
    $('btn-replay-play').textContent = this.timer ? 'Pause' : 'Play';
  }

  async open(file) {
    if (!file) return;
    this.pause();
    let rec;
    try { rec = parseRecording(await file.text()); } catch (e) { this.msg(`${file.name}: ${e.message}`, 'bad'); return; }
    if (!Number.isFinite(rec.end)) { this.msg(`${file.name}: the recording's scenario has no duration`, 'bad'); return; }
    const ack = await this.controls.command({ type: 'create_room', scenario: rec.scenario, clock: 'lockstep', name: `replay ${file.name}`.slice(0, 63) }, 'replay-msg', 'replay room created');
    if (!ack || !ack.room) return;
    this.rooms.created[ack.room] = rec.scenario;
    const joined = await this.controls.command({ type: 'join_room', room: ack.room }, 'replay-msg', `replaying ${file.name}`);
    if (!joined) return;
    this.rec = rec;
    this.room = ack.room;
    this.t = 0;
    this.next = 0;
    const s = $('replay-slider');
    s.min = '0'; s.max = String(rec.end); s.step = 'any'; s.value = '0';
    this.msg(`${file.name}: ${rec.commands.length} command${rec.commands.length === 1 ? '' : 's'} up to t = ${rec.end} s${rec.cut ? ` (stops at ${rec.cut})` : ''}`, 'ok');
    this.show();
  }

  /** Bring the room to simulation time t (serialised: the latest request wins). */
  seek(t) {
    this.want = Math.max(0, Math.min(this.rec ? this.rec.end : 0, t));
    this.inflight++;
    this.busy = this.busy.then(() => this.reach()).catch((e) => this.msg(e.server ? e.server.message : e.message, 'bad'))
      .finally(() => { this.inflight--; });
    return this.busy;
  }

  async reach() {
    if (this.want === null || !this.rec) return;
    const target = this.want;
    this.want = null;
    if (target < this.t - 1e-12) {
      await this.conn.request({ type: 'reset' });
      this.t = 0;
      this.next = 0;
    }
    const cmds = this.rec.commands;
    const dtMax = (this.state.hello && this.state.hello.limits && this.state.hello.limits.step_dt_max) || 60;
    for (;;) {
      // commands due now (at the room's time) first, then step to the next command or the target
      while (this.next < cmds.length && cmds[this.next].t <= this.t + 1e-12 && cmds[this.next].t <= target + 1e-12) {
        await this.conn.request(Object.assign({}, cmds[this.next].command));
        this.next++;
      }
      const stop = this.next < cmds.length ? Math.min(target, cmds[this.next].t) : target;
      if (!(stop > this.t + 1e-12)) break;
      const ack = await this.conn.request({ type: 'step', dt: Math.min(dtMax, stop - this.t) });
      this.t = typeof ack.t === 'number' ? ack.t : stop;
      $('replay-slider').value = String(this.t);
      this.show();
    }
    this.show();
  }

  play() {
    if (!this.rec) return;
    if (this.t >= this.rec.end - 1e-9) this.seek(0);
    this.timer = setInterval(() => {
      if (this.inflight) return;   // still getting there
      if (this.t >= this.rec.end - 1e-9) { this.pause(); return; }
      this.seek(this.t + this.speed / PLAY_HZ);
    }, 1000 / PLAY_HZ);
    this.show();
  }

  pause() {
    clearInterval(this.timer);
    this.timer = null;
    this.show();
  }

  onHello() {
    // left the replay room (or reconnected elsewhere): stop playing
    if (this.room && !(this.state.hello.room && this.state.hello.room.id === this.room)) this.pause();
    this.show();
  }
}
