// Numbers for people: SI prefixes chosen from the span being shown, as many digits as the
// span resolves and no more (so solver noise of 1e-14 N on a kN axis reads "0 kN").

// unit → prefixed units from large to small: [symbol, factor to the base unit]
const UNITS = {
  m: [['km', 1e3], ['m', 1], ['mm', 1e-3], ['µm', 1e-6], ['nm', 1e-9]],
  deg: [['°', 1], ['mdeg', 1e-3], ['µdeg', 1e-6]],
  N: [['kN', 1e3], ['N', 1], ['mN', 1e-3], ['µN', 1e-6]],
  'N·m': [['kN·m', 1e3], ['N·m', 1], ['mN·m', 1e-3]],
  s: [['s', 1], ['ms', 1e-3]],
};

/** The prefixed unit for magnitudes around `mag` (in the base unit): [symbol, factor]. */
export function prefixFor(unit, mag) {
  const list = UNITS[unit];
  if (!list) return [unit, 1];
  const a = Math.abs(mag);
  if (!(a > 0) || !Number.isFinite(a)) return list.find((p) => p[1] === 1) || list[0];
  for (const p of list) if (a >= p[1] * 0.9995) return p;
  return list[list.length - 1];
}

/** Decimals needed to tell apart values `step` apart (step in the displayed unit). */
function decimalsFor(step) {
  if (!(step > 0) || !Number.isFinite(step)) return 0;
  return Math.max(0, Math.min(9, -Math.floor(Math.log10(step) + 1e-9)));
}

function fixed(v, dec) {
  const s = v.toFixed(dec);
  return /^-0(\.0*)?$/.test(s) ? s.slice(1) : s;   // no "-0"
}

/** Axis tick labels: one prefix for the whole axis (from its largest tick), digits from the
 *  tick spacing. Returns {labels, symbol, factor}. */
export function axisTicks(unit, splits) {
  const finite = splits.filter((v) => Number.isFinite(v));
  let mag = 0;
  for (const v of finite) mag = Math.max(mag, Math.abs(v));
  const [sym, f] = prefixFor(unit, mag);
  let step = Infinity;
  for (let i = 1; i < finite.length; i++) step = Math.min(step, Math.abs(finite[i] - finite[i - 1]));
  const dec = decimalsFor(step / f);
  const labels = splits.map((v) => (Number.isFinite(v) ? `${fixed(v / f, dec)} ${sym}` : ''));
  return { labels, symbol: sym, factor: f, decimals: dec };
}

/** A value read against a span (the axis range): the span's prefix, one digit finer than the
 *  span's ticks would need, so noise far below the span shows as 0. */
export function valueOnSpan(v, unit, span) {
  if (v === null || v === undefined || !Number.isFinite(v)) return '–';
  const ref = span > 0 ? span : Math.abs(v);
  const [sym, f] = prefixFor(unit, ref / 2);
  const dec = decimalsFor(ref / f / 10) + 1;
  return `${fixed(v / f, Math.min(9, dec))} ${sym}`;
}

/** A single quantity with 3 significant digits and its own prefix ("870 N", "1.25 kN"). */
export function quantity(v, unit, digits = 3) {
  if (v === null || v === undefined || !Number.isFinite(v)) return '–';
  const [sym, f] = prefixFor(unit, v);
  return `${+(v / f).toPrecision(digits)} ${sym}`;
}
