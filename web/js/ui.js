// Page furniture: transient notices (fixed in a corner, so the layout never moves), the phone's
// tab bar and view picker, keyboard shortcuts and the help overlay, and file downloads.

const $ = (id) => document.getElementById(id);
const NOTICE_MS = 6000;
const NOTICE_MAX = 4;

/** A transient notice: kind 'info' | 'ok' | 'error'; the same text again restarts its timer. */
export function notify(text, kind = 'info') {
  const box = $('notices');
  if (!box) return;
  for (const el of box.children) {
    if (el.dataset.text === text) { clearTimeout(el._timer); el._timer = setTimeout(() => drop(el), NOTICE_MS); return; }
  }
  const el = document.createElement('div');
  el.className = 'notice';
  el.dataset.kind = kind;
  el.dataset.text = text;
  el.setAttribute('role', kind === 'error' ? 'alert' : 'status');
  el.textContent = text;
  box.appendChild(el);
  while (box.children.length > NOTICE_MAX) box.removeChild(box.firstElementChild);
  el._timer = setTimeout(() => drop(el), NOTICE_MS);
}

function drop(el) {
  el.classList.add('fading');
  setTimeout(() => el.remove(), 400);
}

/** The phone layout's tab bar (panels) and view picker; on a wide screen everything shows. */
export function setupTabs() {
  const tabs = [...document.querySelectorAll('#tabs [data-tab]')];
  const show = (name) => {
    for (const b of tabs) b.setAttribute('aria-selected', String(b.dataset.tab === name));
    for (const p of document.querySelectorAll('[data-pane]')) p.classList.toggle('active', p.dataset.pane === name);
  };
  for (const b of tabs) b.addEventListener('click', () => show(b.dataset.tab));
  show('run');
  const picks = [...document.querySelectorAll('#view-picker [data-view]')];
  const pick = (name) => {
    for (const b of picks) b.setAttribute('aria-selected', String(b.dataset.view === name));
    for (const f of document.querySelectorAll('#views .view')) f.classList.toggle('active', f.dataset.view === name);
  };
  for (const b of picks) b.addEventListener('click', () => pick(b.dataset.view));
  pick('overview');
}

/**
 * Keyboard: space pause/resume, s step, r reset, ? help, Esc closes it. Keys typed into a field
 * stay there. `actions` = {toggle, step, reset, help}.
 */
export function setupKeys(actions) {
  const help = $('help');
  let before = null;   // the element focused before the help opened gets the focus back
  const open = () => { before = document.activeElement; actions.help(); help.hidden = false; $('help-close').focus(); };
  const close = () => {
    help.hidden = true;
    if (before && before.focus && before !== document.body) before.focus(); else document.activeElement.blur();
  };
  $('btn-help').addEventListener('click', open);
  $('help-close').addEventListener('click', close);
  help.addEventListener('click', (e) => { if (e.target === help) close(); });
  document.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    if (e.key === 'Escape' && !help.hidden) { close(); e.preventDefault(); return; }
    const t = e.target;
    if (t && (t.tagName === 'INPUT' || t.tagName === 'SELECT' || t.tagName === 'TEXTAREA' || t.isContentEditable)) return;
    if (e.key === '?') { if (help.hidden) open(); else close(); e.preventDefault(); return; }
    if (!help.hidden) return;
    if (e.key === ' ') { actions.toggle(); e.preventDefault(); }
    else if (e.key === 's') { actions.step(); e.preventDefault(); }
    else if (e.key === 'r') { actions.reset(); e.preventDefault(); }
  });
  // space on a focused button would also press it (on key up): the shortcut is all it does
  document.addEventListener('keyup', (e) => {
    if (e.key === ' ' && e.target && e.target.tagName === 'BUTTON' && help.hidden) e.preventDefault();
  });
}

/** Offer `data` (a string or a Blob) as a file download. */
export function download(name, data, type = 'text/plain') {
  const blob = data instanceof Blob ? data : new Blob([data], { type });
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** A PNG of one canvas (a view) or of a plot's canvas with its title and legend values. */
export function canvasPng(canvas) {
  return new Promise((resolve) => canvas.toBlob(resolve, 'image/png'));
}
