// Common points of two lists (A: the target frame, B: the frame measured in), as columns: a
// million pairs are a few arrays, which cross a worker boundary cheaply.
import { ProcrustesError } from './errors';
import { pack, type PackedStrings } from './packed';
import type { ParsedList } from './parse';

export interface Pairing {
  byId: boolean;
  count: number;
  /** Each common point's ID (the 1-based row number when pairing by order). */
  ids: PackedStrings;
  /** Index of each common point in list A and in list B. */
  a: Uint32Array;
  b: Uint32Array;
  /** IDs (or row numbers) in A without a partner. */
  onlyA: PackedStrings;
  /** Points only in B, still transformed as "other points": their IDs and indices in B. */
  onlyB: { ids: PackedStrings; b: Uint32Array };
}

/**
 * Pairs by ID when both lists have IDs, otherwise by row order (also when only one list
 * has IDs). IDs are compared exactly, case-sensitively: `p1` and `P1` are different points.
 * parsePoints has already trimmed them and rejected duplicates.
 */
export function pairPoints(a: ParsedList, b: ParsedList): Pairing {
  return a.ids && b.ids ? pairById(a.ids, b.ids) : pairByOrder(a.count, b.count);
}

function pairById(idsA: string[], idsB: string[]): Pairing {
  const inB = new Map<string, number>();
  idsB.forEach((id, j) => inB.set(id, j));
  const ia: number[] = [];
  const ib: number[] = [];
  const ids: string[] = [];
  const onlyA: string[] = [];
  const paired = new Uint8Array(idsB.length);
  idsA.forEach((id, i) => {
    const j = inB.get(id);
    if (j === undefined) {
      onlyA.push(id);
      return;
    }
    ia.push(i);
    ib.push(j);
    ids.push(id);
    paired[j] = 1;
  });
  if (ids.length === 0) {
    // Usually the same names written differently; say so if the case is all that differs.
    const upperB = new Set(idsB.map((id) => id.toUpperCase()));
    const ignoringCase = idsA.filter((id) => upperB.has(id.toUpperCase())).length;
    throw new ProcrustesError('no_common_points', { countA: idsA.length, countB: idsB.length, ignoringCase });
  }
  const onlyB: number[] = [];
  paired.forEach((p, j) => {
    if (!p) onlyB.push(j);
  });
  return {
    byId: true,
    count: ids.length,
    ids: pack(ids),
    a: Uint32Array.from(ia),
    b: Uint32Array.from(ib),
    onlyA: pack(onlyA),
    onlyB: { ids: pack(onlyB.map((j) => idsB[j])), b: Uint32Array.from(onlyB) },
  };
}

function pairByOrder(countA: number, countB: number): Pairing {
  const n = Math.min(countA, countB);
  const range = (from: number, to: number) => Uint32Array.from({ length: Math.max(0, to - from) }, (_, k) => from + k);
  const names = (rows: Uint32Array) => pack(Array.from(rows, (i) => String(i + 1)));
  const common = range(0, n);
  const onlyB = range(n, countB);
  return { byId: false, count: n, ids: names(common), a: common, b: common, onlyA: names(range(n, countA)), onlyB: { ids: names(onlyB), b: onlyB } };
}

/** Flat x, y, z of the chosen points, in the order given. */
export function coordinates(list: ParsedList, indices: ArrayLike<number>): Float64Array {
  const out = new Float64Array(3 * indices.length);
  const xyz = list.xyz;
  for (let k = 0; k < indices.length; k++) {
    const i = 3 * indices[k];
    out[3 * k] = xyz[i];
    out[3 * k + 1] = xyz[i + 1];
    out[3 * k + 2] = xyz[i + 2];
  }
  return out;
}

/** The per-point columns of the chosen points, in the order given (σ likewise, where present). */
export function sigmas(list: ParsedList, indices: ArrayLike<number>): Float64Array | null {
  if (!list.sigma) return null;
  const s = list.sigma;
  const out = new Float64Array(3 * indices.length);
  for (let k = 0; k < indices.length; k++) out.set(s.subarray(3 * indices[k], 3 * indices[k] + 3), 3 * k);
  return out;
}
