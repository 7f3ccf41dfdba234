// Common points of two lists (A: the target frame, B: the frame measured in).
import { ProcrustesError } from './errors';
import type { ParsedList } from './parse';

export interface Pairing {
  byId: boolean;
  /** Common points: index into list A and list B, and the ID (the 1-based row number when pairing by order). */
  pairs: { id: string; a: number; b: number }[];
  /** IDs (or row numbers) in A without a partner. */
  onlyA: string[];
  /** Points only in B: still transformed as "other points". */
  onlyB: { id: string; b: number }[];
}

/**
 * Pairs by ID when both lists have IDs, otherwise by row order (also when only one list
 * has IDs). IDs are compared exactly, case-sensitively: `p1` and `P1` are different points.
 * parsePoints has already trimmed them and rejected duplicates.
 */
export function pairPoints(a: ParsedList, b: ParsedList): Pairing {
  return a.hasIds && b.hasIds ? pairById(a, b) : pairByOrder(a.points.length, b.points.length);
}

function pairById(a: ParsedList, b: ParsedList): Pairing {
  const idsA = a.points.map((p) => p.id as string);
  const idsB = b.points.map((p) => p.id as string);
  const inB = new Map(idsB.map((id, j) => [id, j]));
  const pairs = idsA.flatMap((id, i) => {
    const j = inB.get(id);
    return j === undefined ? [] : [{ id, a: i, b: j }];
  });
  if (pairs.length === 0) {
    // Usually the same names written differently; say so if the case is all that differs.
    const upperB = new Set(idsB.map((id) => id.toUpperCase()));
    const ignoringCase = idsA.filter((id) => upperB.has(id.toUpperCase())).length;
    throw new ProcrustesError('no_common_points', { countA: idsA.length, countB: idsB.length, ignoringCase });
  }
  const paired = new Set(pairs.map((p) => p.b));
  return {
    byId: true,
    pairs,
    onlyA: idsA.filter((id) => !inB.has(id)),
    onlyB: idsB.flatMap((id, j) => (paired.has(j) ? [] : [{ id, b: j }])),
  };
}

function pairByOrder(countA: number, countB: number): Pairing {
  const n = Math.min(countA, countB);
  const rows = (from: number, to: number) => Array.from({ length: Math.max(0, to - from) }, (_, k) => from + k);
  const row = (i: number) => String(i + 1);
  return {
    byId: false,
    pairs: rows(0, n).map((i) => ({ id: row(i), a: i, b: i })),
    onlyA: rows(n, countA).map(row),
    onlyB: rows(n, countB).map((j) => ({ id: row(j), b: j })),
  };
}

/** Flat x, y, z of the chosen points, in the order given. */
export function coordinates(list: ParsedList, indices: number[]): Float64Array {
  const out = new Float64Array(3 * indices.length);
  indices.forEach((i, k) => out.set(list.points[i].xyz, 3 * k));
  return out;
}
