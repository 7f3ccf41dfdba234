// The solver facade: plain objects in and out, wasm objects freed at once.
import * as wasm from '../../pkg/procrustes_wasm.js';
import { decodeDetails, fromWasm, ProcrustesError } from './errors';
import { warningMessage } from './messages';
import type {
  FitOptions,
  FitReport,
  Model,
  ScoreReport,
  Statistics,
  TransformParams,
  TransformReport,
  Warning,
} from './types';
import { ensureWasm } from './wasm';

export const DEFAULT_DIAGNOSTICS_LIMIT = 10_000;

const triple = (a: ArrayLike<number>): [number, number, number] => [a[0], a[1], a[2]];

/** Runs a wasm call and turns its failure into a ProcrustesError with an English message. */
export function wasmCall<T>(f: () => T): T {
  try {
    return f();
  } catch (e) {
    throw fromWasm(e);
  }
}

function warnings(json: string): Warning[] {
  return (JSON.parse(json) as { code: string }[]).map(({ code, ...rest }) => {
    const figures = decodeDetails(rest);
    return { ...figures, code, message: warningMessage(code, figures) };
  });
}

function stats(s: wasm.Stats): Statistics {
  const out: Statistics = {
    count: s.count,
    meanError: s.meanError,
    rms: triple(s.rms),
    maxAbs: triple(s.maxAbs),
    maxDistance: s.maxDistance,
    worstPoint: s.worstPoint,
  };
  s.free();
  return out;
}

/** All forms of a wasm transform, as plain data. */
export function report(t: wasm.Transform): TransformReport {
  const aa = t.axisAngle;
  const q = t.quaternion;
  return {
    scale: t.scale,
    scalePpm: t.scalePpm,
    rotation: Array.from(t.rotation),
    translation: triple(t.translation),
    cardanDegrees: triple(t.cardanDegrees),
    quaternion: [q[0], q[1], q[2], q[3]],
    axisAngle: { axis: triple(aa), angle: aa[3] },
    homogeneous: Array.from(t.homogeneous),
  };
}

function withTransform<T>(p: TransformParams, f: (t: wasm.Transform) => T): T {
  ensureWasm();
  const t = wasmCall(() => new wasm.Transform(p.scale, Float64Array.from(p.rotation), Float64Array.from(p.translation)));
  try {
    return wasmCall(() => f(t));
  } finally {
    t.free();
  }
}

function modelArgs(model: Model): [string, number] {
  if (model.kind !== 'fixed_scale') return [model.kind, 1];
  // Checked here too, so the message names NaN or Infinity whatever the wasm build sends.
  if (typeof model.scale !== 'number' || !(Number.isFinite(model.scale) && model.scale > 0)) {
    throw new ProcrustesError('invalid_scale', { scale: typeof model.scale === 'number' ? model.scale : String(model.scale) });
  }
  return ['fixed_scale', model.scale];
}

/** The wasm takes a u32, where -1 would wrap round to "no limit". */
const MAX_LIMIT = 0xffff_ffff;

function checkLimit(limit: unknown): number {
  if (typeof limit !== 'number' || !Number.isInteger(limit) || limit < 0 || limit > MAX_LIMIT) {
    // As given, not rounded for display: 2.5 must not read as 2.50 nor 2**32 as 4.29e+9.
    throw new ProcrustesError('invalid_diagnostics_limit', { limit: String(limit) });
  }
  return limit;
}

/** Weights as the wasm takes them, or the error naming the first bad one (0-based point). */
function checkWeights(weights: unknown): Float64Array {
  const list = weights as ArrayLike<unknown> | null;
  if (typeof weights !== 'object' || list === null || typeof list.length !== 'number') {
    throw new ProcrustesError('invalid_weights', { given: weights === null ? 'null' : typeof weights });
  }
  const out = new Float64Array(list.length);
  for (let point = 0; point < list.length; point++) {
    const w = list[point];
    if (typeof w !== 'number' || !Number.isFinite(w) || w < 0) {
      throw new ProcrustesError('invalid_weight', { point, weight: typeof w === 'number' ? w : String(w) });
    }
    out[point] = w;
  }
  return out;
}

/**
 * Fits B → A to common points: `a` and `b` hold x, y, z of each point in turn, row i of each
 * being the same physical point.
 * @throws ProcrustesError naming the problem and, where there is one, the point (0-based index);
 * `invalid_diagnostics_limit` unless the limit is a whole number 0 … 2³²−1, `invalid_weights` /
 * `invalid_weight` unless the weights are a list of finite numbers ≥ 0.
 */
export function fit(a: Float64Array, b: Float64Array, options: FitOptions = {}): FitReport {
  ensureWasm();
  const model = options.model ?? { kind: 'similarity' };
  const [kind, scale] = modelArgs(model);
  const weights = options.weights === undefined ? undefined : checkWeights(options.weights);
  const limit = checkLimit(options.diagnosticsLimit ?? DEFAULT_DIAGNOSTICS_LIMIT);
  const r = wasmCall(() => wasm.fit(a, b, weights, kind, scale, limit));
  try {
    const t = r.transform;
    const inv = t.inverse();
    const loo = r.leaveOneOut;
    const out: FitReport = {
      model,
      transform: report(t),
      inverse: report(inv),
      transformed: r.transformed,
      residuals: r.residuals,
      distances: r.distances,
      inFit: Array.from(r.inFit, (x) => x === 1),
      leaveOneOut: loo ?? null,
      used: stats(r.used),
      all: stats(r.all),
      redundancy: r.redundancy,
      parameterCount: r.parameterCount,
      sigma0: r.sigma0,
      sigma: {
        translation: triple(r.sigmaTranslation),
        cardanArcsec: triple(r.sigmaCardanArcsec),
        rotationArcsec: triple(r.sigmaRotationArcsec),
        scalePpm: r.sigmaScalePpm,
        rotationMatrix: Array.from(r.sigmaRotationMatrix),
        quaternion: Array.from(r.sigmaQuaternion) as [number, number, number, number],
      },
      covariance: Array.from(r.covariance),
      warnings: warnings(r.warningsJson),
    };
    t.free();
    inv.free();
    return out;
  } finally {
    r.free();
  }
}

/** Scores points already carried into A by any method against A's coordinates. */
export function score(transformed: Float64Array, reference: Float64Array): ScoreReport {
  ensureWasm();
  const s = wasmCall(() => wasm.score(transformed, reference));
  try {
    return { residuals: s.residuals, stats: stats(s.stats) };
  } finally {
    s.free();
  }
}

/** Carries points (x, y, z triples) through a transform. */
export function applyTransform(t: TransformParams, points: Float64Array): Float64Array {
  return withTransform(t, (w) => w.apply(points));
}

/** The inverse transform, A → B, with all its forms. */
export function invert(t: TransformParams): TransformReport {
  return withTransform(t, (w) => {
    const inv = w.inverse();
    try {
      return report(inv);
    } finally {
      inv.free();
    }
  });
}

/** All forms (Cardan angles, quaternion, 4×4) of a transform given by S, R and T. */
export function describeTransform(t: TransformParams): TransformReport {
  return withTransform(t, report);
}

export interface BarLengths {
  /** Lengths from B's raw coordinates. */
  raw: Float64Array;
  /** Lengths after the transform. */
  transformed: Float64Array;
}

/** Bar lengths before and after a transform; `ends` holds 6 numbers per bar, measured in B. */
export function barLengths(t: TransformParams, ends: Float64Array, nominal: number): BarLengths {
  return withTransform(t, (w) => {
    const r = wasm.checkScaleBars(w, ends, nominal);
    try {
      return { raw: r.rawLengths, transformed: r.lengths };
    } finally {
      r.free();
    }
  });
}
