// The element's `result` event detail: the fit report as plain data (arrays, not typed arrays)
// plus the common points' IDs, a copy, so a listener cannot change what the calculator shows or
// exports. Built where the full result lives (the worker): the page's copy has no per-point arrays.
import { unpack } from '../lib/packed';
import type { Pairing } from '../lib/pairing';
import type { FitReport } from '../lib/types';
import type { Result } from './pipeline';

type Plain<T> = { [K in keyof T]: T[K] extends Float64Array ? number[] : T[K] extends Float64Array | null ? number[] | null : T[K] };

/** Lengths are in the input's unit; point i of every array is `ids[i]`. */
export type ResultDetail = Plain<FitReport> & { ids: string[] };

/** The detail of a result, or null without a fit. */
export function resultDetail(result: Result): ResultDetail | null {
  if (!result.fit?.ok || !result.pairing?.ok) return null;
  const r = result.fit.value.report;
  const pairing: Pairing = result.pairing.value;
  return structuredClone({
    ...r,
    transformed: Array.from(r.transformed),
    residuals: Array.from(r.residuals),
    distances: Array.from(r.distances),
    leaveOneOut: r.leaveOneOut && Array.from(r.leaveOneOut),
    ids: unpack(pairing.ids),
  });
}
