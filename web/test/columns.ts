// Test helpers: the engine's columns read back row by row, so that assertions can name a row's
// figures. Each read checks that every column has the length its count says.
import { expect } from 'vitest';
import type { MovedPoints, Solved } from '../src/engine/pipeline';
import { IN_FIT, OVER_TOLERANCE, REJECTED } from '../src/engine/residuals';
import { packedAt } from '../src/lib/packed';
import type { ParsedList } from '../src/lib/parse';

/** The residual columns read row by row (pairing order), flags as booleans. */
export function rowsOf(s: Solved) {
  const r = s.residuals;
  for (const c of [r.dx, r.dy, r.dz, r.d, r.loo, r.w, r.test, r.mdb, r.flags]) expect(c).toHaveLength(r.count);
  expect(r.ids.ends).toHaveLength(r.count);
  return Array.from({ length: r.count }, (_, i) => ({
    id: packedAt(r.ids, i),
    inFit: (r.flags[i] & IN_FIT) !== 0,
    overTolerance: (r.flags[i] & OVER_TOLERANCE) !== 0,
    rejected: (r.flags[i] & REJECTED) !== 0,
    dx: r.dx[i],
    dy: r.dy[i],
    dz: r.dz[i],
    d: r.d[i],
    loo: r.loo[i],
    w: r.w[i],
    test: r.test[i],
    mdb: r.mdb[i],
  }));
}

/** Moved points read row by row. */
export function othersOf(m: MovedPoints) {
  expect(m.xyz).toHaveLength(3 * m.count);
  expect(m.sigma).toHaveLength(3 * m.count);
  expect(m.lines).toHaveLength(m.count);
  expect(m.ids.ends).toHaveLength(m.count);
  const three = (a: Float64Array, i: number) => Array.from(a.subarray(3 * i, 3 * i + 3));
  return Array.from({ length: m.count }, (_, i) => ({ id: packedAt(m.ids, i), line: m.lines[i], xyz: three(m.xyz, i), sigma: three(m.sigma, i) }));
}

/** A parsed list's points one by one, as the parser tests read them: a view of the columns. */
export function withPoints(l: ParsedList) {
  const points = Array.from({ length: l.count }, (_, i) => ({
    id: l.ids?.[i] ?? null,
    xyz: [...l.xyz.subarray(3 * i, 3 * i + 3)],
    line: l.lines[i],
    sigma: l.sigma ? [...l.sigma.subarray(3 * i, 3 * i + 3)] : null,
  }));
  return { ...l, points };
}
