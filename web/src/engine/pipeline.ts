// The pipeline: state → result, as plain data. Each stage is cached on its own inputs (parse per
// text, pairing per parsed lists, fit per pairing, model and exclusions, ...), so a sort click or a
// unit change reruns nothing, and unticking a point refits without reparsing. DOM-free.
import { parseBars } from '../lib/bars';
import { compareMethods, type Comparison, type ExternalInput } from '../lib/compare';
import { coordinates, pairPoints, type Pairing } from '../lib/pairing';
import { parsePoints, type ParsedList } from '../lib/parse';
import { checkBars, type BarCheck } from '../lib/scale-bars';
import { applyTransform, fit } from '../lib/solver';
import type { FitReport, Model, Statistics } from '../lib/types';
import { lengthFactor, type ResidualUnit } from '../lib/units';
import { attempt, failure, type Failure, type Outcome } from '../state/outcome';
import type { AppState } from '../state/state';
import { numberField, type Field } from './field';
import { memoLast, memoText } from './memo';
import { frameCovariances, rigorous, type Rigorous } from './rigorous';
import { transformWithCovariance } from '../lib/adjust';
import { verdictOf, type Verdict } from './verdict';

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
  /** The largest |w| of the point's three coordinates; NaN out of the fit or untested. */
  w: number;
  /** The 3-D outlier statistic over its critical value (> 1 is rejected); NaN where untested. */
  test: number;
  rejected: boolean;
  /** The 3-D minimal detectable bias, in the residual unit. */
  mdb: number;
}

export interface Solved {
  report: FitReport;
  /** The rigorous adjustment: its tests always, its transform where it is the one shown. */
  rigorous: Rigorous | null;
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
  /** 1σ in A from the transform's covariance and the point's own (input unit); NaN without one. */
  sigma: [number, number, number];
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
  /** Why the rigorous adjustment failed, where the closed form is shown in its place. */
  rigorousError: Failure | null;
  /** Pass or fail against the user's rules and the tests; null when no rule applies. */
  verdict: Verdict | null;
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

function rowsOf(report: FitReport, rig: Rigorous | null, pairing: Pairing, unit: { input: AppState['inputUnit']; residual: ResidualUnit }, tolerance: number): Solved {
  const f = lengthFactor(unit.input, unit.residual);
  const e = report.residuals;
  const tests = rig?.report.tests;
  let worst = -1;
  const rows = pairing.pairs.map((p, i): ResidualRow => {
    const d = report.distances[i] * f;
    if (report.inFit[i] && (worst < 0 || d > report.distances[worst] * f)) worst = i;
    return {
      w: tests ? Math.max(...[0, 1, 2].map((k) => Math.abs(tests.w[3 * i + k]))) : NaN,
      // Each point against its own critical value: one with fewer controlled directions has fewer dof.
      test: tests ? tests.t3[i] / tests.t3Criticals[i] : NaN,
      rejected: tests?.rejected[i] ?? false,
      mdb: tests ? tests.mdb3[i] * f : NaN,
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
  return { report, rigorous: rig, rows, residualFactor: f, worst };
}

/** Residual statistics over the points of `mask` (the closed form's Statistics, from any residuals). */
function statisticsOf(e: Float64Array, mask: boolean[]): Statistics {
  let n = 0;
  let sq = 0;
  let maxDistance = 0;
  let worstPoint = -1;
  const ss = [0, 0, 0];
  const maxAbs: [number, number, number] = [0, 0, 0];
  mask.forEach((used, i) => {
    if (!used) return;
    n++;
    const d2 = e[3 * i] ** 2 + e[3 * i + 1] ** 2 + e[3 * i + 2] ** 2;
    sq += d2;
    for (let k = 0; k < 3; k++) {
      ss[k] += e[3 * i + k] ** 2;
      maxAbs[k] = Math.max(maxAbs[k], Math.abs(e[3 * i + k]));
    }
    if (worstPoint < 0 || Math.sqrt(d2) > maxDistance) [maxDistance, worstPoint] = [Math.sqrt(d2), i];
  });
  const rms = ss.map((v) => Math.sqrt(v / n)) as [number, number, number];
  return { count: n, meanError: Math.sqrt(sq / (3 * n)), rms, maxAbs, maxDistance, worstPoint };
}

/** The adjustment in the closed form's report shape, so every view shows whichever is primary.
 * Leave-one-out residuals belong to the closed form and are not carried over. */
function adjustedReport(r: Rigorous, closed: FitReport, a: Float64Array): FitReport {
  const adj = r.report;
  const arcsec = (k: number) => adj.sigma[k] * 3600;
  return {
    ...closed,
    transform: adj.transform,
    inverse: adj.inverse,
    transformed: Float64Array.from(a, (v, k) => v + adj.residuals[k]),
    residuals: adj.residuals,
    distances: adj.distances,
    inFit: adj.inFit,
    leaveOneOut: null,
    used: statisticsOf(adj.residuals, adj.inFit),
    all: statisticsOf(adj.residuals, adj.inFit.map(() => true)),
    redundancy: adj.redundancy,
    parameterCount: adj.free.filter(Boolean).length,
    sigma0: adj.sigma0,
    sigma: {
      translation: [adj.sigma[0], adj.sigma[1], adj.sigma[2]],
      cardanArcsec: [arcsec(3), arcsec(4), arcsec(5)],
      rotationArcsec: [arcsec(3), arcsec(4), arcsec(5)],
      scalePpm: adj.sigma[6] * 1e6,
      rotationMatrix: closed.sigma.rotationMatrix.map(() => NaN),
      quaternion: [NaN, NaN, NaN, NaN],
    },
    covariance: adj.covariance,
  };
}

/** Sets each moved point's σ in A: the transform's covariance and the point's own (σ columns of
 * its list, else frame B's uncertainty model; exact where there is none). */
function withSigma(moved: MovedPoint[], rig: Rigorous, lists: ParsedList[], state: AppState): void {
  let k = 0;
  for (const list of lists) {
    if (list.points.length === 0) continue;
    const all = list.points.map((_, i) => i);
    const own = frameCovariances(state.frames[1].uncertainty, list, all, state.inputUnit, 'B');
    const cov = own.ok && own.value !== 'unknown' ? own.value : null;
    const out = transformWithCovariance(rig.report, coordinates(list, all), cov);
    all.forEach((i) => {
      const c = out.cov;
      moved[k + i].sigma = [Math.sqrt(c[9 * i]), Math.sqrt(c[9 * i + 4]), Math.sqrt(c[9 * i + 8])];
    });
    k += list.points.length;
  }
}

/** Points measured in B (B-only points of the common lists, then the "other points" pane),
 * carried into A. */
export function transformOthers(report: FitReport, lists: ParsedList[]): MovedPoint[] {
  return lists.flatMap((list) => {
    if (list.points.length === 0) return [];
    const moved = applyTransform(report.transform, coordinates(list, list.points.map((_, i) => i)));
    return list.points.map((p, i): MovedPoint => ({ id: p.id ?? String(i + 1), line: p.line, xyz: [moved[3 * i], moved[3 * i + 1], moved[3 * i + 2]], sigma: [NaN, NaN, NaN] }));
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
    (r: FitReport, rig: Rigorous | null, p: Pairing, input: AppState['inputUnit'], residual: ResidualUnit, tolerance: number): Outcome<Solved> => ({
      ok: true,
      value: rowsOf(r, rig, p, { input, residual }, tolerance),
    }),
  );
  const verdicts = memoLast((s: Solved | null, tolerance: number, meanError: string, barRatio: string, bars: BarCheck | null) =>
    s ? verdictOf(s, tolerance, meanError, barRatio, bars) : null,
  );
  // Keyed on the texts of everything the adjustment reads (`key`), so it reruns only when they
  // change; the state it reads them from is the current one.
  let current: AppState;
  const adjusted = memoLast((a: ParsedList, b: ParsedList, p: Pairing, model: Model, closed: FitReport, key: string) => {
    void key;
    const r = rigorous({ a, b, pairing: p, model, inFit: closed.inFit, state: current });
    if (!r.ok || !r.value.primary) return { rig: r, report: closed };
    return { rig: r, report: adjustedReport(r.value, closed, coordinates(a, p.pairs.map((q) => q.a))) };
  });
  const adjustKey = (s: AppState) => JSON.stringify([s.frames.map((f) => f.uncertainty), s.locks, s.centre, s.statistics, s.inputUnit]);
  // Whether the user asked for the rigorous result (σ, locks or snooping), so that its failure is
  // shown as the result rather than the closed form in its place.
  const wanted = (s: AppState, a: ParsedList, b: ParsedList) =>
    s.frames.some((f) => f.uncertainty.kind !== 'none') || a.hasSigma || b.hasSigma || s.locks.held.some(Boolean) || s.statistics.snooping;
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
  const others = memoLast((r: FitReport, rig: Rigorous | null, b: ParsedList, p: Pairing, text: Outcome<ParsedList> | null, key: string): Outcome<MovedPoint[]> | null => {
    void key;
    const onlyB = { ...b, points: p.onlyB.map((q) => b.points[q.b]) };
    if (!text && onlyB.points.length === 0) return null;
    if (text && !text.ok) return text;
    const lists = text ? [onlyB, text.value] : [onlyB];
    return attempt(() => {
      const moved = transformOthers(r, lists);
      if (rig) withSigma(moved, rig, lists, current);
      return moved;
    });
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
    const out: Result = { frames, pairing: null, fit: null, externals, comparison: null, bars: null, others: null, fields, tolerance, rigorousError: null, verdict: null };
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
    current = state;
    const adj = adjusted(a.value, b.value, p, model.value, f.value, adjustKey(state));
    if (!adj.rig.ok && wanted(state, a.value, b.value)) {
      out.fit = adj.rig;
      return out;
    }
    out.rigorousError = adj.rig.ok ? null : adj.rig.error;
    const report = adj.report;
    out.fit = solved(report, adj.rig.ok ? adj.rig.value : null, p, state.inputUnit, state.residualUnit, tolerance);
    const ext = externalInputs(JSON.stringify(state.externals.map((e) => e.name)), ...externals);
    const fixedScale = model.value.kind === 'fixed_scale' ? model.value.scale : undefined;
    out.comparison = compared(a.value, b.value, p, report, fixedScale, ext);
    if (state.bars.text.trim() !== '') out.bars = bars(out.comparison, barsCached(state.bars.text), nominal, uncertainty, ext);
    out.others = others(report, adj.rig.ok ? adj.rig.value : null, b.value, p, parseCached(state.otherPoints), adjustKey(state));
    out.verdict = verdicts(out.fit.ok ? out.fit.value : null, tolerance, state.verdict.meanError, state.verdict.barRatio, out.bars?.ok ? out.bars.value : null);
    return out;
  };
}
