// The `result` event's detail: the fit report as plain data (arrays, not typed arrays) plus the
// common points' IDs, a copy, so a listener cannot change what the calculator shows or exports.
import { unpack } from '../lib/packed';
import type { Pairing } from '../lib/pairing';
import type { FitReport } from '../lib/types';
import type { Solved } from '../engine/pipeline';

type Plain<T> = { [K in keyof T]: T[K] extends Float64Array ? number[] : T[K] extends Float64Array | null ? number[] | null : T[K] };

/** Lengths are in the input's unit; point i of every array is `ids[i]`. */
export type ResultDetail = Plain<FitReport> & { ids: string[] };

export function resultDetail(solved: Solved, pairing: Pairing): ResultDetail {
  const r = solved.report;
  return structuredClone({
    ...r,
    transformed: Array.from(r.transformed),
    residuals: Array.from(r.residuals),
    distances: Array.from(r.distances),
    leaveOneOut: r.leaveOneOut && Array.from(r.leaveOneOut),
    ids: unpack(pairing.ids),
  });
}
