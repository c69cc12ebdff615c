// Colours: the 8 cable colours (Okabe & Ito's colour-blind-safe palette; every pair differs by
// CIEDE2000 ΔE ≥ 20, tests/web checks it) shared by the views, the plots and their legends, and
// the theme colours read from the CSS (light or dark, following the system setting).

// cables in the robot's order, cable i in colour i mod 8 (the paper's A1..A4, a1..a4). The eighth Okabe–Ito colour is
// black; on the dark theme it is a light grey.
const CABLES_DARK = ['#0072B2', '#56B4E9', '#009E73', '#CC79A7', '#E69F00', '#D55E00', '#F0E442', '#BBBBBB'];
const CABLES_LIGHT = ['#0072B2', '#56B4E9', '#009E73', '#CC79A7', '#E69F00', '#D55E00', '#F0E442', '#000000'];

const VARS = {
  bg: '--canvas-bg', grid: '--canvas-grid', gridText: '--canvas-grid-text', text: '--text', muted: '--muted',
  macro: '--macro', micro: '--micro', desired: '--desired', base: '--canvas-base', saturated: '--bad',
  push: '--push', arrowMacro: '--arrow-macro', arrowMicro: '--arrow-micro', panel: '--panel', line: '--line',
  warn: '--warn',
};

/** The theme in force; `colors` is refreshed in place when the system setting changes. */
export const theme = {
  dark: true,
  colors: {},
  cables: CABLES_DARK.slice(),
  version: 0,
  listeners: [],
  onChange(fn) { this.listeners.push(fn); },
};

export function refreshTheme() {
  const cs = getComputedStyle(document.documentElement);
  for (const [k, v] of Object.entries(VARS)) theme.colors[k] = cs.getPropertyValue(v).trim() || '#888';
  theme.dark = cs.getPropertyValue('--scheme').trim() !== 'light';
  const cables = theme.dark ? CABLES_DARK : CABLES_LIGHT;
  for (let i = 0; i < 8; i++) theme.cables[i] = cables[i];
  theme.version++;
  for (const fn of theme.listeners) fn(theme);
}

export function watchTheme() {
  refreshTheme();
  const mq = window.matchMedia('(prefers-color-scheme: light)');
  mq.addEventListener('change', () => refreshTheme());
}

/** '#rrggbb' → 'rgba(r,g,b,a)'. */
export function alpha(hex, a) {
  const n = parseInt(hex.slice(1), 16);
  return `rgba(${(n >> 16) & 255},${(n >> 8) & 255},${n & 255},${a})`;
}
