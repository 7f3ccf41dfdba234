// The pipeline: state → result, as plain data. Each stage is cached on its own inputs (parse per
// text, pairing per parsed lists, fit per pairing, model and exclusions, ...), so a sort click or a
// unit change reruns nothing, and unticking a point refits without reparsing. DOM-free.
import { parseBars } from '../lib/bars';
import { compareMethods, type Comparison, type ExternalInput } from '../lib/compare';
import { coordinates, pairPoints, type Pairing } from '../lib/pairing';
import { parseNumber, parsePoints, type ParsedList } from '../lib/parse';
import { checkBars, type BarCheck } from '../lib/scale-bars';
import { applyTransform, fit } from '../lib/solver';
import type { FitReport, Model } from '../lib/types';
import { lengthFactor, type ResidualUnit } from '../lib/units';
import { attempt, failure, type Failure, type Outcome } from '../state/outcome';
import type { AppState } from '../state/state';
import { memoLast, memoText } from './memo';

/** One common point in the residual table, residuals in the residual unit. */
export interface ResidualRow {
  order: number;
  id: string;
  inFit: boolean;
  dx: number;
  dy: number;
  dz: number;
  d: number;
  /** NaN where undefined or skipped. */
  loo: number;
  overTolerance: boolean;
}

export interface Solved {
  report: FitReport;
  rows: ResidualRow[];
  /** Input unit → residual unit. */
  residualFactor: number;
  /** The row with the largest |d| among the points in the fit, or −1. */
  worst: number;
}

/** A point carried from B into A. */
export interface MovedPoint {
  id: string;
  line: number;
  xyz: [number, number, number];
}

/** The typed option fields, checked: null where the text is fine (or not needed). */
export interface FieldChecks {
  fixedScale: Failure | null;
  tolerance: Failure | null;
  barNominal: Failure | null;
  barUncertainty: Failure | null;
}

export interface Result {
  /** Parse outcome per frame; null for an empty pane. */
  frames: (Outcome<ParsedList> | null)[];
  pairing: Outcome<Pairing> | null;
  fit: Outcome<Solved> | null;
  /** Parse outcome per external result; null for an empty one. */
  externals: (Outcome<ParsedList> | null)[];
  comparison: Comparison | null;
  bars: Outcome<BarCheck> | null;
  others: Outcome<MovedPoint[]> | null;
  fields: FieldChecks;
  /** The tolerance in the residual unit; 0 when off or invalid. */
  tolerance: number;
}

type Field = { ok: true; value: number | null } | { ok: false; error: Failure };

/** A typed number field: null when empty, the value, or why it is refused (code `field_*` from
 * the number reader, or `field_range` with the allowed bound). */
function numberField(text: string, allow: (v: number) => boolean, bound: string): Field {
  if (text.trim() === '') return { ok: true, value: null };
  const r = attempt(() => parseNumber(text));
  if (!r.ok) return r;
  return allow(r.value) ? r : failure('field_range', { text, bound });
}

const parseCached = memoText((text: string): Outcome<ParsedList> | null => (text.trim() === '' ? null : attempt(() => parsePoints(text))));
const barsCached = memoText((text: string) => attempt(() => parseBars(text)));

/** The model the state asks for, or why its fixed scale is refused. */
export function modelOf(state: Pick<AppState, 'model' | 'fixedScale' | 'fixedScaleUnit'>): Outcome<Model> {
  if (state.model !== 'fixed_scale') return { ok: true, value: { kind: state.model } };
  const ppm = state.fixedScaleUnit === 'ppm';
  const f = numberField(state.fixedScale, (v) => (ppm ? v > -1e6 : v > 0), ppm ? '> −1000000' : '> 0');
  if (!f.ok) return f;
  if (f.value === null) return failure('field_empty');
  return { ok: true, value: { kind: 'fixed_scale', scale: ppm ? 1 + f.value * 1e-6 : f.value } };
}

function rowsOf(report: FitReport, pairing: Pairing, unit: { input: AppState['inputUnit']; residual: ResidualUnit }, tolerance: number): Solved {
  const f = lengthFactor(unit.input, unit.residual);
  const e = report.residuals;
  let worst = -1;
  const rows = pairing.pairs.map((p, i): ResidualRow => {
    const d = report.distances[i] * f;
    if (report.inFit[i] && (worst < 0 || d > report.distances[worst] * f)) worst = i;
    return {
      order: i,
      id: p.id,
      inFit: report.inFit[i],
      dx: e[3 * i] * f,
      dy: e[3 * i + 1] * f,
      dz: e[3 * i + 2] * f,
      d,
      loo: report.leaveOneOut ? report.leaveOneOut[i] * f : NaN,
      overTolerance: tolerance > 0 && d > tolerance,
    };
  });
  return { report, rows, residualFactor: f, worst };
}

/** Points measured in B (B-only points of the common lists, then the "other points" pane),
 * carried into A. */
export function transformOthers(report: FitReport, lists: ParsedList[]): MovedPoint[] {
  return lists.flatMap((list) => {
    if (list.points.length === 0) return [];
    const moved = applyTransform(report.transform, coordinates(list, list.points.map((_, i) => i)));
    return list.points.map((p, i): MovedPoint => ({ id: p.id ?? String(i + 1), line: p.line, xyz: [moved[3 * i], moved[3 * i + 1], moved[3 * i + 2]] }));
  });
}

/** A pipeline with its own stage caches; call it with each new state. */
export function createEngine(): (state: AppState) => Result {
  const pairing = memoLast((a: ParsedList, b: ParsedList) => attempt(() => pairPoints(a, b)));
  const fitted = memoLast((a: ParsedList, b: ParsedList, p: Pairing, model: Model, excludedKey: string) => {
    const excluded = new Set(excludedKey === '' ? [] : (JSON.parse(excludedKey) as string[]));
    const weights = p.pairs.map((q) => (excluded.has(q.id) ? 0 : 1));
    return attempt(() => fit(coordinates(a, p.pairs.map((q) => q.a)), coordinates(b, p.pairs.map((q) => q.b)), { model, weights }));
  });
  // The outcome itself is cached, not only the rows: views redraw when `result.fit` changes.
  const solved = memoLast(
    (r: FitReport, p: Pairing, input: AppState['inputUnit'], residual: ResidualUnit, tolerance: number): Outcome<Solved> => ({
      ok: true,
      value: rowsOf(r, p, { input, residual }, tolerance),
    }),
  );
  const compared = memoLast((a: ParsedList, b: ParsedList, p: Pairing, r: FitReport, fixedScale: number | undefined, externals: ExternalInput[]) =>
    compareMethods(a, b, p, { weights: Array.from(r.inFit, (x) => (x ? 1 : 0)), fixedScale, externals, fitted: r }),
  );
  const bars = memoLast((c: Comparison, list: Outcome<ReturnType<typeof parseBars>>, nominal: Field, u: Field, externals: ExternalInput[]): Outcome<BarCheck> => {
    if (!list.ok) return list;
    if (!nominal.ok) return nominal;
    if (nominal.value === null) return failure('bar_nominal_missing');
    if (!u.ok) return u;
    const uv = u.value ?? NaN;
    return attempt(() => checkBars(list.value, nominal.value as number, uv, c.methods, externals));
  });
  const others = memoLast((r: FitReport, b: ParsedList, p: Pairing, text: Outcome<ParsedList> | null): Outcome<MovedPoint[]> | null => {
    const onlyB = { ...b, points: p.onlyB.map((q) => b.points[q.b]) };
    if (!text && onlyB.points.length === 0) return null;
    if (text && !text.ok) return text;
    return attempt(() => transformOthers(r, text ? [onlyB, text.value] : [onlyB]));
  });
  // External lists keep their identity while their texts do, so the comparison stays cached.
  const externalInputs = memoLast((names: string, ...lists: (Outcome<ParsedList> | null)[]): ExternalInput[] => {
    const n = JSON.parse(names) as string[];
    return lists.flatMap((l, i) => (l?.ok ? [{ name: n[i], list: l.value }] : []));
  });

  // Fields and the model are cached on their texts, so that the stages below see the same
  // objects while nothing changed.
  const modelCached = memoLast((model: AppState['model'], fixedScale: string, fixedScaleUnit: AppState['fixedScaleUnit']) =>
    modelOf({ model, fixedScale, fixedScaleUnit }),
  );
  const positive = memoLast((text: string) => numberField(text, (v) => v > 0, '> 0'));
  const nonNegative = memoText((text: string) => numberField(text, (v) => v >= 0, '≥ 0'));

  return (state) => {
    const frames = state.frames.map((f) => parseCached(f.text));
    const externals = state.externals.map((e) => parseCached(e.text));
    const tol = nonNegative(state.tolerance.text);
    const tolerance = tol.ok && tol.value !== null ? tol.value * lengthFactor(state.tolerance.unit, state.residualUnit) : 0;
    const model = modelCached(state.model, state.fixedScale, state.fixedScaleUnit);
    const nominal = positive(state.bars.nominal);
    const uncertainty = nonNegative(state.bars.uncertainty);
    const fields: FieldChecks = {
      fixedScale: state.model === 'fixed_scale' && !model.ok ? model.error : null,
      tolerance: tol.ok ? null : tol.error,
      barNominal: nominal.ok ? null : nominal.error,
      barUncertainty: uncertainty.ok ? null : uncertainty.error,
    };
    const out: Result = { frames, pairing: null, fit: null, externals, comparison: null, bars: null, others: null, fields, tolerance };
    const [a, b] = frames;
    if (!a?.ok || !b?.ok) return out;
    out.pairing = pairing(a.value, b.value);
    if (!out.pairing.ok) return out;
    const p = out.pairing.value;
    if (!model.ok) {
      out.fit = model;
      return out;
    }
    const excludedKey = state.excluded.length ? JSON.stringify([...state.excluded].sort()) : '';
    const f = fitted(a.value, b.value, p, model.value, excludedKey);
    if (!f.ok) {
      out.fit = f;
      return out;
    }
    const report = f.value;
    out.fit = solved(report, p, state.inputUnit, state.residualUnit, tolerance);
    const ext = externalInputs(JSON.stringify(state.externals.map((e) => e.name)), ...externals);
    const fixedScale = model.value.kind === 'fixed_scale' ? model.value.scale : undefined;
    out.comparison = compared(a.value, b.value, p, report, fixedScale, ext);
    if (state.bars.text.trim() !== '') out.bars = bars(out.comparison, barsCached(state.bars.text), nominal, uncertainty, ext);
    out.others = others(report, b.value, p, parseCached(state.otherPoints));
    return out;
  };
}
