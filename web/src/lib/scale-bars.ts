// The scale-bar check of the paper's §4: a calibrated bar measured at several positions from B,
// its length after each method against the nominal length.
import type { Bar } from './bars';
import type { ExternalInput, MethodResult } from './compare';
import { barLengths } from './solver';

export interface BarSummary {
  /** Length of each bar position; NaN where the method gave no such point. */
  lengths: Float64Array;
  /** Length − nominal. */
  errors: Float64Array;
  /** Largest and smallest error (signed) and their difference; NaN without any length. */
  maxError: number;
  minError: number;
  range: number;
}

export interface BarMethod extends BarSummary {
  kind: MethodResult['kind'];
  name: string;
}

export interface BarCheck {
  nominal: number;
  /** Uncertainty of the nominal length, as given (may be NaN). */
  uncertainty: number;
  bars: Bar[];
  /** Lengths from B's raw coordinates. */
  raw: BarSummary;
  methods: BarMethod[];
}

/** Errors against nominal and their extremes; NaN lengths are skipped. */
export function summarise(lengths: Float64Array, nominal: number): BarSummary {
  const errors = lengths.map((l) => l - nominal);
  const known = Array.from(errors).filter(Number.isFinite);
  const maxError = known.length ? Math.max(...known) : NaN;
  const minError = known.length ? Math.min(...known) : NaN;
  return { lengths, errors, maxError, minError, range: maxError - minError };
}

const distance = (p: readonly number[], q: readonly number[]) => Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);

/** Bar lengths from an external result, when it carried the bar ends into A under their IDs. */
function externalLengths(bars: Bar[], ext: ExternalInput): Float64Array {
  const byId = new Map(ext.list.points.map((p) => [p.id, p.xyz]));
  return Float64Array.from(bars, (bar) => {
    const ends = bar.endIds?.map((id) => byId.get(id));
    return ends?.[0] && ends[1] ? distance(ends[0], ends[1]) : NaN;
  });
}

/**
 * The scale-bar check: each bar's length raw and after each method of `compareMethods(...).methods`
 * against the nominal length (uncertainty may be NaN). External results give lengths only when
 * they carried the bar ends under their IDs.
 */
export function checkBars(bars: Bar[], nominal: number, uncertainty: number, methods: MethodResult[], externals: ExternalInput[]): BarCheck {
  const ends = Float64Array.from(bars.flatMap((b) => [...b.end1, ...b.end2]));
  const raw = Float64Array.from(bars, (b) => distance(b.end1, b.end2));
  let e = 0;
  const rows = methods.map((m): BarMethod => {
    const lengths = m.transform
      ? barLengths(m.transform, ends, nominal).transformed
      : m.kind === 'external'
        ? externalLengths(bars, externals[e++])
        : new Float64Array(bars.length).fill(NaN);
    return { kind: m.kind, name: m.name, ...summarise(lengths, nominal) };
  });
  return { nominal, uncertainty, bars, raw: summarise(raw, nominal), methods: rows };
}
