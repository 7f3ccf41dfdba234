// Number formatting. The same in every language: a dot for decimals and no digit grouping, so
// figures copy cleanly into other tools.

/** Fixed decimals; "—" for NaN and infinities; no "-0". */
export function fixed(x: number, decimals: number): string {
  if (!Number.isFinite(x)) return '—';
  const s = x.toFixed(decimals);
  return /^-0(\.0*)?$/.test(s) ? s.slice(1) : s;
}

/** Fixed decimals with an explicit sign, for residuals. */
export function signed(x: number, decimals: number): string {
  const s = fixed(x, decimals);
  return s === '—' || s.startsWith('-') || /^0(\.0*)?$/.test(s) ? s : `+${s}`;
}

/** A standard deviation to two significant digits (at least `minDecimals` decimals). */
export function sigma(x: number, minDecimals = 0): string {
  if (!Number.isFinite(x)) return '—';
  if (x === 0) return (0).toFixed(minDecimals);
  const digits = Math.max(minDecimals, 1 - Math.floor(Math.log10(Math.abs(x))));
  return x.toFixed(Math.min(digits, 20));
}

/** 17 significant digits, enough to restore any double exactly. */
export function full(x: number): string {
  return Number.isFinite(x) ? x.toPrecision(17) : 'null';
}
