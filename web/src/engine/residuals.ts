// The residual table's data as columns (one typed array per figure), so that a million common
// points cost a few arrays rather than a million objects, cross the worker boundary cheaply, and
// sort in the worker. DOM-free.
import { packedAt, type PackedStrings } from '../lib/packed';
import type { SortColumn } from '../state/state';

/** Bits of `Residuals.flags`. */
export const IN_FIT = 1;
export const OVER_TOLERANCE = 2;
export const REJECTED = 4;

/** One entry per common point, in pairing order; lengths in the residual unit, NaN where undefined. */
export interface Residuals {
  count: number;
  /** The common points' IDs (the pairing's). */
  ids: PackedStrings;
  dx: Float64Array;
  dy: Float64Array;
  dz: Float64Array;
  d: Float64Array;
  /** Leave-one-out |d|; NaN until computed or where the other points cannot be fitted. */
  loo: Float64Array;
  /** The largest |w| of the point's three coordinates; NaN out of the fit or untested. */
  w: Float64Array;
  /** The 3-D outlier statistic over its critical value (> 1 is rejected); NaN where untested. */
  test: Float64Array;
  /** The 3-D minimal detectable bias. */
  mdb: Float64Array;
  /** IN_FIT | OVER_TOLERANCE | REJECTED. */
  flags: Uint8Array;
}

/** Columns without figures (no fit): every point listed, so that it can be ticked back in. */
export function emptyResiduals(ids: PackedStrings, inFit: (i: number) => boolean): Residuals {
  const n = ids.ends.length;
  const nan = () => new Float64Array(n).fill(NaN);
  const flags = new Uint8Array(n);
  for (let i = 0; i < n; i++) flags[i] = inFit(i) ? IN_FIT : 0;
  return { count: n, ids, dx: nan(), dy: nan(), dz: nan(), d: nan(), loo: nan(), w: nan(), test: nan(), mdb: nan(), flags };
}

const collator = new Intl.Collator(undefined, { numeric: true });

/**
 * Row indices in the sort order: error columns by magnitude, NaN last either way, ties in
 * pairing order; IDs in natural order (P2 before P10).
 */
export function sortOrder(r: Residuals, column: SortColumn, descending: boolean): Uint32Array {
  const n = r.count;
  const order = new Uint32Array(n);
  for (let i = 0; i < n; i++) order[i] = i;
  if (column === 'order') return descending ? order.reverse() : order;
  const dir = descending ? -1 : 1;
  if (column === 'id') {
    const ids = Array.from({ length: n }, (_, i) => packedAt(r.ids, i));
    return order.sort((p, q) => dir * collator.compare(ids[p], ids[q]) || p - q);
  }
  const values = r[column];
  const key = new Float64Array(n);
  for (let i = 0; i < n; i++) key[i] = Math.abs(values[i]);
  return order.sort((p, q) => {
    const a = key[p];
    const b = key[q];
    const na = a !== a;
    const nb = b !== b;
    if (na || nb) return na === nb ? p - q : na ? 1 : -1;
    return dir * (a - b) || p - q;
  });
}
