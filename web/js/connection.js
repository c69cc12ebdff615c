// Websocket connection to `mmsim serve` (protocol mmsim.v1, protocol/README.md).
// Reconnects by itself with a capped exponential backoff, and says so through onStatus.
// request() sends a command with a fresh id and resolves with the server's ack (or the
// state reply of get_state, the rooms reply of list_rooms, the scenario reply of get_scenario), rejects with the server's error (an Error carrying
// .server = the error message object).

export const SUBPROTOCOL = 'mmsim.v1';

const BACKOFF_MS = [250, 500, 1000, 1500, 2000]; // then stays at the last value
const REQUEST_TIMEOUT_MS = 10000;

// A number typed by the person, sent verbatim as a JSON number token when it is one (so that
// e.g. 1e999 reaches the server as typed and the server's own error comes back).
export class RawNumber {
  constructor(text) { this.text = text; }
}
const JSON_NUMBER = /^-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?$/;

/** Turn what the person typed into the value to send: a JSON number token if it is one,
 *  a JS number if JS reads it as a finite one ("+5", ".5"), else the text itself. */
export function typedValue(text) {
  const s = String(text).trim();
  if (JSON_NUMBER.test(s)) return new RawNumber(s);
  if (s !== '' && /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/.test(s) && Number.isFinite(Number(s))) return Number(s);
  return s;
}

/** The numeric value of a typed value (NaN when it is not a number). */
export function typedNumber(v) {
  if (v instanceof RawNumber) return Number(v.text);
  if (typeof v === 'number') return v;
  return NaN;
}

let rawNonce = 0;
/** JSON.stringify that writes RawNumber tokens verbatim. */
export function encode(msg) {
  const raws = [];
  const tag = `@@mmsim-raw-${Date.now().toString(36)}-${rawNonce++}-`;
  const text = JSON.stringify(msg, (k, v) => {
    if (v instanceof RawNumber) { raws.push(v.text); return `${tag}${raws.length - 1}@@`; }
    return v;
  });
  if (!raws.length) return text;
  return text.replace(new RegExp(`"${tag}(\\d+)@@"`, 'g'), (m, i) => raws[Number(i)]);
}

export class ServerError extends Error {
  constructor(msg, request) {
    super(msg.message || msg.code || 'server error');
    this.name = 'ServerError';
    this.server = msg;        // the error message as received
    this.request = request;   // the request it answers (if known)
  }
}

export class Connection {
  /**
   * @param {string} url ws:// URL of the /ws endpoint
   * @param {object} handlers onMessage(msg), onStatus({state, attempt, delayMs, code, reason}),
   *                          onUnmatched(msg) for replies to unknown ids
   */
  constructor(url, handlers = {}) {
    this.url = url;
    this.onMessage = handlers.onMessage || (() => {});
    this.onStatus = handlers.onStatus || (() => {});
    this.ws = null;
    this.state = 'idle';
    this.attempt = 0;
    this.nextId = 1;
    this.pending = new Map();
    this.timer = null;
    this.everConnected = false;
    this.stats = { opened: 0, closed: 0, messages: 0, bytes: 0 };
  }

  start() {
    this._open();
  }

  get connected() {
    return this.ws !== null && this.ws.readyState === WebSocket.OPEN && this.state === 'connected';
  }

  _setStatus(s) {
    this.state = s.state;
    try { this.onStatus(s); } catch (e) { console.warn('status handler', e); }
  }

  _open() {
    clearTimeout(this.timer);
    this.timer = null;
    let ws;
    this._setStatus({ state: this.everConnected ? 'reconnecting' : 'connecting', attempt: this.attempt, delayMs: 0, opening: true });
    try {
      ws = new WebSocket(this.url, SUBPROTOCOL);
    } catch (e) {
      this._scheduleReconnect(0, String(e && e.message || e));
      return;
    }
    this.ws = ws;
    ws.onopen = () => {
      if (ws !== this.ws) return;
      this.stats.opened++;
      if (ws.protocol !== SUBPROTOCOL) {
        this._setStatus({ state: 'reconnecting', attempt: this.attempt, delayMs: 0, reason: `server chose subprotocol "${ws.protocol}", expected ${SUBPROTOCOL}` });
        ws.close(1002, 'wrong subprotocol');
        return;
      }
      // "connected" is announced when hello arrives (first message on every connection).
    };
    ws.onmessage = (ev) => {
      if (ws !== this.ws) return;
      this.stats.messages++;
      if (typeof ev.data !== 'string') {
        this.onMessage({ type: '_client_error', message: 'the server sent a binary frame (the protocol uses text frames only)' });
        return;
      }
      this.stats.bytes += ev.data.length;
      let msg;
      try {
        msg = JSON.parse(ev.data);
      } catch (e) {
        this.onMessage({ type: '_client_error', message: `the server sent malformed JSON: ${e.message}` });
        return;
      }
      if (!msg || typeof msg !== 'object' || typeof msg.type !== 'string') {
        this.onMessage({ type: '_client_error', message: 'the server sent a message without "type"' });
        return;
      }
      if (msg.type === 'hello') {
        this.everConnected = true;
        this.attempt = 0;
        this._setStatus({ state: 'connected', clientId: msg.client_id });
      }
      if ((msg.type === 'ack' || msg.type === 'error' || msg.type === 'state' || msg.type === 'rooms' || msg.type === 'scenario') && msg.id !== undefined && this.pending.has(msg.id)) {
        const p = this.pending.get(msg.id);
        this.pending.delete(msg.id);
        clearTimeout(p.timer);
        if (msg.type === 'error') p.reject(new ServerError(msg, p.request));
        else p.resolve(msg);
        msg._request = p.request;
      }
      this.onMessage(msg);
    };
    ws.onerror = () => { /* the close event follows and carries the details */ };
    ws.onclose = (ev) => {
      if (ws !== this.ws) return;
      this.stats.closed++;
      this.ws = null;
      this._failPending(`connection closed (code ${ev.code}${ev.reason ? ', ' + ev.reason : ''})`);
      this._scheduleReconnect(ev.code, ev.reason);
    };
  }

  _scheduleReconnect(code, reason) {
    const delay = BACKOFF_MS[Math.min(this.attempt, BACKOFF_MS.length - 1)];
    this.attempt++;
    this._setStatus({ state: 'reconnecting', attempt: this.attempt, delayMs: delay, code, reason, at: performance.now() + delay });
    this.timer = setTimeout(() => this._open(), delay);
  }

  _failPending(why) {
    for (const [id, p] of this.pending) {
      clearTimeout(p.timer);
      p.reject(new Error(`${p.request.type}: no reply, ${why}`));
    }
    this.pending.clear();
  }

  /** Send a message without waiting for a reply. */
  send(msg) {
    if (!this.ws || this.ws.readyState !== WebSocket.OPEN) throw new Error('not connected to the server');
    this.ws.send(encode(msg));
  }

  /** Send a command with a fresh id; resolves with ack/state, rejects with ServerError. */
  request(msg) {
    const id = `c${this.nextId++}`;
    const full = Object.assign({ type: msg.type, id }, msg);
    full.id = id;
    return new Promise((resolve, reject) => {
      try {
        this.send(full);
      } catch (e) {
        reject(e);
        return;
      }
      const timer = setTimeout(() => {
        if (this.pending.has(id)) {
          this.pending.delete(id);
          reject(new Error(`${msg.type}: no reply from the server within ${REQUEST_TIMEOUT_MS / 1000} s`));
        }
      }, REQUEST_TIMEOUT_MS);
      this.pending.set(id, { resolve, reject, timer, request: full });
    });
  }

  /** Close for good (no reconnect). */
  stop() {
    clearTimeout(this.timer);
    const ws = this.ws;
    this.ws = null;
    if (ws) ws.close(1000, 'bye');
    this._failPending('connection stopped');
    this._setStatus({ state: 'closed' });
  }
}
