// Rooms (protocol/README.md, Rooms): the room this page is in (named in the URL, ?room=ID, so
// the address can be shared), the list of rooms, joining one, and creating one from a file in
// the server's scenario folder or from a scenario file the person uploads.

const $ = (id) => document.getElementById(id);

/** The websocket URL for room `room` (main: the plain /ws). */
export function roomUrl(base, room) {
  const u = new URL(base);
  if (room && room !== 'main') u.searchParams.set('room', room); else u.searchParams.delete('room');
  return u.toString();
}

export class Rooms {
  constructor(conn, controls, baseUrl) {
    this.conn = conn;
    this.controls = controls;
    this.baseUrl = baseUrl;
    this.room = null;     // hello.room of the room we are in ({id, name, clock}), if the server has rooms
    this.list = [];
    this.created = {};    // room id → the scenario object this page created it from
    $('btn-rooms-refresh').addEventListener('click', () => this.refresh());
    $('room-create-form').addEventListener('submit', (e) => { e.preventDefault(); this.create(); });
    $('room-source').addEventListener('change', () => this.onSource());
    $('btn-room-leave').addEventListener('click', () => this.join('main'));
    this.onSource();
  }

  onSource() {
    const upload = $('room-source').value === 'upload';
    for (const id of ['room-file-row', 'room-file-label']) $(id).hidden = !upload;
    for (const id of ['room-scenario-row', 'room-scenario-label']) $(id).hidden = upload;
  }

  onHello(h) {
    this.room = h.room || null;
    const id = this.room ? this.room.id : 'main';
    $('room-current').textContent = this.room ? `${this.room.name}${this.room.name !== id ? ` (${id})` : ''} · ${this.room.clock}` : 'main (this server has one simulation)';
    $('room-name').textContent = this.room ? this.room.name : '–';
    $('btn-room-leave').disabled = id === 'main';
    // a server without rooms (its hello names none): the panel says so and offers nothing
    for (const el of document.querySelectorAll('#room-create-form input, #room-create-form select, #room-create-form button, #btn-rooms-refresh')) el.disabled = !this.room;
    // the URL names the room, and reconnecting comes back to it
    const q = new URLSearchParams(location.search);
    if (id === 'main') q.delete('room'); else q.set('room', id);
    const s = q.toString();
    history.replaceState(null, '', `${location.pathname}${s ? `?${s}` : ''}${location.hash}`);
    this.conn.url = roomUrl(this.baseUrl, id);
    if (this.room) this.refresh();
  }

  /** The scenario object the current room was created from by this page, if any. */
  knownScenario() {
    return this.room ? this.created[this.room.id] || null : null;
  }

  async refresh() {
    try {
      const r = await this.conn.request({ type: 'list_rooms' });
      this.list = r.rooms || [];
    } catch (e) {
      $('room-msg').className = 'form-msg bad';
      $('room-msg').textContent = e.server ? e.server.message : e.message;
      return;
    }
    const ul = $('room-list');
    ul.textContent = '';
    for (const r of this.list) {
      const li = document.createElement('li');
      li.dataset.room = r.id;
      const here = this.room && this.room.id === r.id;
      const t = typeof r.t === 'number' ? r.t.toFixed(1) : '?';
      li.textContent = `${r.name}${r.name !== r.id ? ` (${r.id})` : ''} · ${r.clock} · ${r.run_state || (r.failed ? 'failed' : '')} · t ${t} s · ${r.clients} client${r.clients === 1 ? '' : 's'}${r.failure ? ` · ${r.failure}` : ''} `;
      const b = document.createElement('button');
      b.type = 'button';
      b.className = 'mini';
      b.textContent = here ? 'here' : 'join';
      b.disabled = here;
      b.addEventListener('click', () => this.join(r.id));
      li.appendChild(b);
      ul.appendChild(li);
    }
  }

  async join(id) {
    const ack = await this.controls.command(id === 'main' && this.room && this.room.id !== 'main' ? { type: 'leave_room' } : { type: 'join_room', room: id }, 'room-msg', `joined ${id}`);
    return ack;
  }

  /** The scenario of the create form: a name in the server's folder, or the uploaded file's JSON. */
  async scenario() {
    if ($('room-source').value !== 'upload') return $('room-scenario').value.trim();
    const f = $('room-file').files[0];
    if (!f) throw new Error('choose a scenario file to upload');
    const text = await f.text();
    try { return JSON.parse(text); } catch (e) { throw new Error(`${f.name}: not JSON (${e.message})`); }
  }

  async create() {
    const out = $('room-msg');
    let scenario;
    try { scenario = await this.scenario(); } catch (e) { out.className = 'form-msg bad'; out.textContent = e.message; return; }
    const msg = { type: 'create_room', scenario, clock: $('room-clock').value };
    const name = $('room-new-name').value.trim();
    if (name) msg.name = name;
    const ack = await this.controls.command(msg, 'room-msg', 'room created');
    if (ack && ack.room && typeof scenario === 'object') this.created[ack.room] = scenario;
    if (ack && ack.room) await this.join(ack.room);
  }
}
