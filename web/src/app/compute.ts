// Everything derived from the state: parsed lists, pairing, the fit, the residual rows. DOM-free,
// so vitest runs it in Node against the real wasm.
import { parseBars } from '../lib/bars';
import { compareMethods, type Comparison } from '../lib/compare';
import { ProcrustesError } from '../lib/errors';
import { pairPoints, coordinates, type Pairing } from '../lib/pairing';
import { parsePoints, type ParsedList } from '../lib/parse';
import { checkBars, type BarCheck } from '../lib/scale-bars';
import { applyTransform, fit } from '../lib/solver';
import type { FitReport, Model } from '../lib/types';
import { lengthFactor } from '../lib/units';
import type { AppState } from './state';

export type Outcome<T> = { ok: true; value: T } | { ok: false; error: ProcrustesError };

export function attempt<T>(f: () => T): Outcome<T> {
  try {
    return { ok: true, value: f() };
  } catch (e) {
    if (e instanceof ProcrustesError) return { ok: false, error: e };
    throw e;
  }
}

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
}

export interface Computation {
  a: Outcome<ParsedList> | null;
  b: Outcome<ParsedList> | null;
  pairing: Outcome<Pairing> | null;
  solved: Outcome<Solved> | null;
  /** Parsed external results, in the state's order (null for an empty one). */
  externals: (Outcome<ParsedList> | null)[];
  comparison: Comparison | null;
  bars: Outcome<BarCheck> | null;
}

/** The model the state asks for. */
export function modelOf(state: AppState): Outcome<Model> {
  if (state.model !== 'fixed_scale') return { ok: true, value: { kind: state.model } };
  const v = Number(state.fixedScale.trim());
  const scale = state.fixedScaleUnit === 'ppm' ? 1 + v * 1e-6 : v;
  if (state.fixedScale.trim() === '' || !Number.isFinite(v) || !(scale > 0)) {
    return {
      ok: false,
      error: new ProcrustesError('invalid_scale_text', { text: state.fixedScale }),
    };
  }
  return { ok: true, value: { kind: 'fixed_scale', scale } };
}

function parsed(text: string): Outcome<ParsedList> | null {
  return text.trim() === '' ? null : attempt(() => parsePoints(text));
}

/** Fits a model to the paired points, honouring the excluded IDs. */
export function solve(state: AppState, a: ParsedList, b: ParsedList, pairing: Pairing, model: Model): Solved {
  const excluded = new Set(state.excluded);
  const ca = coordinates(a, pairing.pairs.map((p) => p.a));
  const cb = coordinates(b, pairing.pairs.map((p) => p.b));
  const weights = pairing.pairs.map((p) => (excluded.has(p.id) ? 0 : 1));
  const report = fit(ca, cb, { model, weights });
  const f = lengthFactor(state.inputUnit, state.residualUnit);
  const e = report.residuals;
  const rows = pairing.pairs.map((p, i): ResidualRow => {
    const d = report.distances[i] * f;
    return {
      order: i,
      id: p.id,
      inFit: report.inFit[i],
      dx: e[3 * i] * f,
      dy: e[3 * i + 1] * f,
      dz: e[3 * i + 2] * f,
      d,
      loo: report.leaveOneOut ? report.leaveOneOut[i] * f : NaN,
      overTolerance: state.tolerance > 0 && d > state.tolerance,
    };
  });
  return { report, rows, residualFactor: f };
}

export function compute(state: AppState): Computation {
  const a = parsed(state.a.text);
  const b = parsed(state.b.text);
  const externals = state.externals.map((e) => parsed(e.text));
  const out: Computation = { a, b, pairing: null, solved: null, externals, comparison: null, bars: null };
  if (!a?.ok || !b?.ok) return out;
  out.pairing = attempt(() => pairPoints(a.value, b.value));
  if (!out.pairing.ok) return out;
  const pairing = out.pairing.value;
  const model = modelOf(state);
  out.solved = model.ok ? attempt(() => solve(state, a.value, b.value, pairing, model.value)) : model;
  if (!out.solved.ok) return out;
  const excluded = new Set(state.excluded);
  const usable = state.externals.flatMap((e, i) => {
    const p = externals[i];
    return p?.ok ? [{ name: e.name, list: p.value }] : [];
  });
  out.comparison = compareMethods(a.value, b.value, pairing, {
    weights: pairing.pairs.map((p) => (excluded.has(p.id) ? 0 : 1)),
    fixedScale: model.ok && model.value.kind === 'fixed_scale' ? model.value.scale : undefined,
    externals: usable,
    fitted: out.solved.value.report,
  });
  const comparison = out.comparison;
  if (state.bars.text.trim() !== '') {
    out.bars = attempt(() => {
      const nominal = Number(state.bars.nominal.trim());
      if (state.bars.nominal.trim() === '' || !(nominal > 0) || !Number.isFinite(nominal)) {
        throw new ProcrustesError('invalid_nominal_text', { text: state.bars.nominal });
      }
      const u = state.bars.uncertainty.trim() === '' ? NaN : Number(state.bars.uncertainty);
      return checkBars(parseBars(state.bars.text), nominal, u, comparison.methods, usable);
    });
  }
  return out;
}

/** A point carried from B into A. */
export interface MovedPoint {
  id: string;
  line: number;
  xyz: [number, number, number];
}

/** Points measured in B (the "other points" pane and B-only points), carried into A. */
export function transformOthers(report: FitReport, list: ParsedList): MovedPoint[] {
  if (list.points.length === 0) return [];
  const moved = applyTransform(report.transform, coordinates(list, list.points.map((_, i) => i)));
  return list.points.map((p, i) => ({
    id: p.id ?? String(i + 1),
    line: p.line,
    xyz: [moved[3 * i], moved[3 * i + 1], moved[3 * i + 2]],
  }));
}
