// Replay of a recording (`mmsim serve --record`, protocol/README.md, Recording) on the server,
// every run of it: the recording's runs (laps ended by a restart at the end of the run, or by a
// reset) lie one after the other on the time slider. Each run is replayed in a lock-step room of
// its own, created from the scenario that run started from: the recording's for the first run
// and after a reset; after a restart, the scenario in force when the previous run ended, which
// the server gives (get_scenario: what the room runs, bit for bit, and what a restart keeps). The
// page steps that room to each recorded command's time and sends the command, so every frame
// shown is the server's own simulation (the page computes no physics). The slider seeks
// (backwards: reset, or the earlier run's room, then forwards again); play steps on at `speed`
// × real time.

const $ = (id) => document.getElementById(id);
// recorded commands that only steer the wall clock: a lock-step room advances by our steps
const CLOCK_ONLY = new Set(['pause', 'resume', 'step', 'set_time_scale']);
const PLAY_HZ = 20;
const EPS = 1e-12;

/**
 * The recording's scenario and its runs: [{start (s on the slider), length (s), commands
 * [{t, command}] in the run's own time, cause ('start' | 'restart' | 'reset')}], the slider's
 * length, and what ended the last run ('end', 'failure' or the scenario's duration).
 */
export function parseRecording(text) {
  const lines = text.split('\n').map((l) => l.trim()).filter((l) => l !== '');
  if (!lines.length) throw new Error('the file is empty');
  const rows = lines.map((l, i) => { try { return JSON.parse(l); } catch (e) { throw new Error(`line ${i + 1}: not JSON (${e.message})`); } });
  if (!rows[0] || rows[0].type !== 'scenario' || typeof rows[0].scenario !== 'object') throw new Error('line 1: expected {"type":"scenario", ...} (a file written by mmsim serve --record)');
  const scenario = rows[0].scenario;
  const duration = typeof scenario.duration === 'number' ? scenario.duration : Infinity;
  const runs = [];
  let run = { start: 0, length: duration, commands: [], cause: 'start' };
  let ended = 'duration';
  const close = (t) => { run.length = Math.min(duration, t); runs.push(run); return run.start + run.length; };
  for (let i = 1; i < rows.length; i++) {
    const r = rows[i];
    if (typeof r.t !== 'number') continue;
    const reset = r.type === 'command' && r.command && r.command.type === 'reset';
    if (r.type === 'restart' || reset) {
      const next = close(r.t);
      run = { start: next, length: duration, commands: [], cause: reset ? 'reset' : 'restart' };
      continue;
    }
    if (r.type === 'end' || r.type === 'failure') { ended = r.type; close(r.t); run = null; break; }
    if (r.type === 'command' && r.command && !CLOCK_ONLY.has(r.command.type)) run.commands.push({ t: r.t, command: r.command });
  }
  // no end line (the server was killed): the run's duration, or its last command
  if (run) close(Number.isFinite(duration) ? duration : run.commands.reduce((m, c) => Math.max(m, c.t), 0));
  const last = runs[runs.length - 1];
  return { scenario, runs, end: last.start + last.length, ended, commands: runs.reduce((n, r) => n + r.commands.length, 0) };
}

export class Replay {
  /** @param rooms rooms.js's Rooms (it learns the scenario of each replay room) */
  constructor(conn, controls, state, rooms) {
    this.rooms = rooms;
    this.conn = conn;
    this.controls = controls;
    this.state = state;
    this.rec = null;
    this.name = '';
    this.room = null;    // the lock-step room replaying run `run`
    this.run = 0;
    this.starts = [];    // the scenario each run starts from (known once reached)
    this.t = 0;          // the room's time, as its last ack said
    this.next = 0;       // index of the run's next command to send
    this.busy = Promise.resolve();
    this.want = null;    // the latest seek target not yet reached (slider time)
    this.inflight = 0;   // seeks under way
    this.timer = null;
    $('replay-file').addEventListener('change', () => this.open($('replay-file').files[0]));
    $('replay-slider').addEventListener('input', () => this.seek(Number($('replay-slider').value)));
    $('btn-replay-play').addEventListener('click', () => (this.timer ? this.pause() : this.startPlaying()));
    this.show();
  }

  get speed() { return Number($('replay-speed').value); }
  /** The slider's time now. */
  get at() { return this.rec ? this.rec.runs[this.run].start + this.t : 0; }

  msg(text, kind) { const o = $('replay-msg'); o.className = `form-msg${kind ? ` ${kind}` : ''}`; o.textContent = text; }

  show() {
    const on = !!this.rec && this.state.hello && this.state.hello.room && this.state.hello.room.id === this.room;
    for (const id of ['replay-slider', 'btn-replay-play', 'replay-speed']) $(id).disabled = !on;
    $('replay-file').disabled = !(this.state.hello && this.state.hello.room);   // needs a server with rooms
    const n = this.rec ? this.rec.runs.length : 0;
    $('replay-time').textContent = this.rec
      ? `${n > 1 ? `run ${this.run + 1} of ${n} · ` : ''}${this.t.toFixed(2)} / ${this.rec.runs[this.run].length.toFixed(2)} s`
      : '–';
    $('btn-replay-play').textContent = this.timer ? 'Pause' : 'Play';
  }

  async open(file) {
    if (!file) return;
    this.pause();
    let rec;
    try { rec = parseRecording(await file.text()); } catch (e) { this.msg(`${file.name}: ${e.message}`, 'bad'); return; }
    if (!Number.isFinite(rec.end)) { this.msg(`${file.name}: the recording's scenario has no duration`, 'bad'); return; }
    this.name = file.name;
    this.starts = [rec.scenario];
    if (!(await this.enter(0, rec))) return;   // (the previous replay's room is closed)
    const s = $('replay-slider');
    s.min = '0'; s.max = String(rec.end); s.step = 'any'; s.value = '0';
    const runs = rec.runs.length;
    this.msg(`${file.name}: ${rec.commands} command${rec.commands === 1 ? '' : 's'} in ${runs} run${runs === 1 ? '' : 's'}, ${rec.end} s in all${rec.ended === 'failure' ? ' (up to the solver failure)' : ''}`, 'ok');
    this.show();
  }

  /** A lock-step room for run k from the scenario it starts from, joined; the previous one closed. */
  async enter(k, rec = this.rec) {
    const scenario = this.starts[k];
    const label = rec.runs.length > 1 ? `replay ${this.name} run ${k + 1}` : `replay ${this.name}`;
    const ack = await this.controls.command({ type: 'create_room', scenario, clock: 'lockstep', name: label.slice(0, 63) }, 'replay-msg', 'replay room created');
    if (!ack || !ack.room) return false;
    this.rooms.created[ack.room] = scenario;
    const joined = await this.controls.command({ type: 'join_room', room: ack.room }, 'replay-msg', `replaying ${this.name}, run ${k + 1}`);
    if (!joined) return false;
    const old = this.room;
    this.rec = rec;
    this.room = ack.room;
    this.run = k;
    this.t = 0;
    this.next = 0;
    if (old && old !== ack.room) this.conn.request({ type: 'close_room', room: old }).catch(() => {});
    return true;
  }

  /** Bring the replay to slider time g (serialised: the latest request wins). */
  seek(g) {
    this.want = Math.max(0, Math.min(this.rec ? this.rec.end : 0, g));
    this.inflight++;
    this.busy = this.busy.then(() => this.reach()).catch((e) => this.msg(e.server ? e.server.message : e.message, 'bad'))
      .finally(() => { this.inflight--; });
    return this.busy;
  }

  /** The run a slider time lies in (a boundary belongs to the later run) and its time there. */
  locate(g) {
    const runs = this.rec.runs;
    let k = 0;
    while (k + 1 < runs.length && runs[k + 1].start <= g + EPS) k++;
    return [k, Math.min(runs[k].length, Math.max(0, g - runs[k].start))];
  }

  async reach() {
    if (this.want === null || !this.rec) return;
    const [k, local] = this.locate(this.want);
    this.want = null;
    if (k < this.run) {
      if (!(await this.enter(k))) return;
    } else if (k === this.run && local < this.t - EPS) {
      await this.conn.request({ type: 'reset' });   // back to the scenario this run's room started from
      this.t = 0;
      this.next = 0;
    }
    // earlier runs first, each to its end; a restart keeps what was in force: the server says what
    while (this.run < k) {
      await this.play(this.rec.runs[this.run].length);
      const cause = this.rec.runs[this.run + 1].cause;
      if (!this.starts[this.run + 1]) this.starts[this.run + 1] = cause === 'restart' ? (await this.conn.request({ type: 'get_scenario' })).scenario : this.rec.scenario;
      if (!(await this.enter(this.run + 1))) return;
    }
    await this.play(local);
    this.show();
  }

  /** Step the current run's room to its time `target`, sending the run's commands on the way. */
  async play(target) {
    const cmds = this.rec.runs[this.run].commands;
    const dtMax = (this.state.hello && this.state.hello.limits && this.state.hello.limits.step_dt_max) || 60;
    for (;;) {
      // commands due now (at the room's time) first, then step to the next command or the target
      while (this.next < cmds.length && cmds[this.next].t <= this.t + EPS && cmds[this.next].t <= target + EPS) {
        await this.conn.request(Object.assign({}, cmds[this.next].command));
        this.next++;
      }
      const stop = this.next < cmds.length ? Math.min(target, cmds[this.next].t) : target;
      if (!(stop > this.t + EPS)) break;
      const ack = await this.conn.request({ type: 'step', dt: Math.min(dtMax, stop - this.t) });
      this.t = typeof ack.t === 'number' ? ack.t : stop;
      $('replay-slider').value = String(this.at);
      this.show();
    }
  }

  startPlaying() {
    if (!this.rec) return;
    if (this.at >= this.rec.end - 1e-9) this.seek(0);
    this.timer = setInterval(() => {
      if (this.inflight) return;   // still getting there
      if (this.at >= this.rec.end - 1e-9) { this.pause(); return; }
      this.seek(this.at + this.speed / PLAY_HZ);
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
