// The solver facade: plain objects in and out, wasm objects freed at once.
import * as wasm from '../../pkg/procrustes_wasm.js';
import { decodeDetails, fromWasm, ProcrustesError } from './errors';
import { warningMessage } from './messages';
import type {
  BufferFitOptions,
  FitOptions,
  FitReport,
  Model,
  ScoreReport,
  Statistics,
  TransformParams,
  TransformReport,
  Warning,
} from './types';
import { ensureWasm, wasmMemory } from './wasm';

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
    const loo = r.leaveOneOut;
    return assemble(figures(r, model), r.transformed, r.residuals, r.distances, booleans(r.inFit), loo ?? null);
  } finally {
    r.free();
  }
}

/** 1/0 flags as booleans: filled, then the zeros set (at 10⁶ flags 7× faster than Array.from
 * with a map, 3× faster than pushing). */
function booleans(flags: Uint8Array): boolean[] {
  const out = new Array<boolean>(flags.length).fill(true);
  for (let i = 0; i < flags.length; i++) if (flags[i] !== 1) out[i] = false;
  return out;
}

/** A FitReport, its fields in the one order both kinds of fit give. */
function assemble(
  f: Figures,
  transformed: Float64Array,
  residuals: Float64Array,
  distances: Float64Array,
  inFit: boolean[],
  leaveOneOut: Float64Array | null,
): FitReport {
  const { model, transform, inverse, ...rest } = f;
  return { model, transform, inverse, transformed, residuals, distances, inFit, leaveOneOut, ...rest };
}

/** What a FitReport holds besides its per-point arrays, the same for both kinds of fit. */
type Figures = Omit<FitReport, 'transformed' | 'residuals' | 'distances' | 'inFit' | 'inFitFlags' | 'leaveOneOut'>;

function figures(r: wasm.FitResult, model: Model): Figures {
  const t = r.transform;
  const inv = t.inverse();
  try {
    return {
      model,
      transform: report(t),
      inverse: report(inv),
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
  } finally {
    t.free();
    inv.free();
  }
}

// ---------------------------------------------------------------------------------------------
// Zero-copy fits for large inputs.
//
// Lifetime of views: PointBuffer.a()/b()/weights() and the arrays of a fitBuffers report (unless
// `copy: true`) are Float64Array views on wasm memory. A view is valid until the object it points
// into is freed, and until the wasm memory next grows: any wasm call that allocates may grow it
// (a fit, a leave-one-out chunk, a new PointBuffer), and growth detaches the old buffer, whose
// views then have length 0. Take views right before use; slice() what must outlive the object
// or cross to another thread (a structured clone of a view copies all of wasm memory).
// ---------------------------------------------------------------------------------------------

const MAX_POINTS = 0xffff_ffff;

/**
 * Common points held in wasm memory: A and B (x, y, z per point, row i of each the same physical
 * point) and optionally one weight per point. Fill them through the views, fit them with
 * `fitBuffers` as often as needed (untick = write a weight of 0 and fit again), and `free()` the
 * buffer when done: wasm memory is not garbage-collected.
 */
export class PointBuffer {
  /** @internal */
  readonly inner: wasm.CommonPoints;
  readonly points: number;
  readonly weighted: boolean;

  /**
   * Room for `points` common points, all coordinates 0, and weights (all 0) when `weighted`.
   * @throws ProcrustesError `invalid_point_count` unless `points` is a whole number 0 … 2³²−1;
   * `internal` when wasm memory cannot grow that far (48 bytes a point, 56 weighted).
   */
  constructor(points: number, options: { weighted?: boolean } = {}) {
    if (typeof points !== 'number' || !Number.isInteger(points) || points < 0 || points > MAX_POINTS) {
      throw new ProcrustesError('invalid_point_count', { count: String(points) });
    }
    ensureWasm();
    this.inner = wasmCall(() => new wasm.CommonPoints(points, options.weighted === true));
    this.points = points;
    this.weighted = options.weighted === true;
  }

  /**
   * A buffer holding copies of `a`, `b` and the weights: the one copy into wasm memory.
   * @throws ProcrustesError `shape` for a length that is not a multiple of 3, `length_mismatch`
   * for lists of different lengths, `invalid_weights` / `invalid_weight` /
   * `weight_count_mismatch` for bad weights: the errors `fit` gives.
   */
  static from(a: Float64Array, b: Float64Array, weights?: ArrayLike<number>): PointBuffer {
    if (a.length % 3 !== 0) throw new ProcrustesError('shape', { what: 'A', per: 3 });
    if (b.length % 3 !== 0) throw new ProcrustesError('shape', { what: 'B', per: 3 });
    const n = a.length / 3;
    if (b.length !== a.length) throw new ProcrustesError('length_mismatch', { a: n, b: b.length / 3 });
    const w = weights === undefined ? undefined : checkWeights(weights);
    if (w && w.length !== n) throw new ProcrustesError('weight_count_mismatch', { weights: w.length, points: n });
    const buf = new PointBuffer(n, { weighted: w !== undefined });
    buf.a().set(a);
    buf.b().set(b);
    if (w) buf.weights()!.set(w);
    return buf;
  }

  /** A's 3·points coordinates: a view into wasm memory, to read or write (see the lifetime rule). */
  a(): Float64Array {
    return new Float64Array(wasmMemory().buffer, this.inner.aPtr(), 3 * this.points);
  }

  /** B's 3·points coordinates: a view into wasm memory, to read or write. */
  b(): Float64Array {
    return new Float64Array(wasmMemory().buffer, this.inner.bPtr(), 3 * this.points);
  }

  /** The weights (0 leaves a point out of the fit), a view into wasm memory; null if unweighted. */
  weights(): Float64Array | null {
    return this.weighted ? new Float64Array(wasmMemory().buffer, this.inner.weightsPtr(), this.points) : null;
  }

  /** Releases the wasm memory; the buffer and its views must not be used after. */
  free(): void {
    this.inner.free();
  }
}

/** A fit of a PointBuffer: its report, and what computes the deferred diagnostics. */
export class BufferFit {
  /** @internal */
  readonly inner: wasm.FitResult;
  /** The buffer fitted: leave-one-out reads its coordinates, which must not change meanwhile. */
  readonly buffer: PointBuffer;
  /** The same shape as `fit()`'s; see `fitBuffers` for which arrays are views. */
  readonly report: FitReport;

  /** @internal */
  constructor(inner: wasm.FitResult, buffer: PointBuffer, report: FitReport) {
    this.inner = inner;
    this.buffer = buffer;
    this.report = report;
  }

  /** Releases the wasm memory; view arrays of `report` must not be read after. */
  free(): void {
    this.inner.free();
  }
}

/**
 * Fits B → A to the common points of a PointBuffer: the same result as
 * `fit(buffer.a(), buffer.b(), { weights: buffer.weights() })`, bit for bit, without copying
 * the coordinates into wasm memory or the per-point arrays out.
 *
 * `report.transformed`, `residuals` and `distances` are views into wasm memory unless
 * `options.copy` (see the lifetime rule above: valid until `handle.free()` or the next growth of
 * wasm memory; `slice()` them to keep them). `report.inFitFlags` is a copy, and `report.inFit`
 * is built from it when first read. `report.leaveOneOut` is null when the diagnostics are
 * deferred (`diagnosticsLimit` below the number of points; 0 always defers): compute them with
 * `leaveOneOut(handle, start, end)` by chunks and `duplicateWarnings(handle)`.
 *
 * Posting a report to another thread: pass `copy: true` (or `slice()` the view arrays) first.
 * Structured cloning copies a view's whole buffer, here all of wasm memory, and wasm memory
 * cannot be transferred.
 *
 * The caller frees the handle; the buffer stays the caller's.
 * @throws ProcrustesError as `fit` does (a NaN coordinate or weight names its point,
 * `invalid_diagnostics_limit`, `invalid_scale`, geometry errors).
 */
export function fitBuffers(buffer: PointBuffer, options: BufferFitOptions = {}): BufferFit {
  ensureWasm();
  const model = options.model ?? { kind: 'similarity' };
  const [kind, scale] = modelArgs(model);
  const limit = checkLimit(options.diagnosticsLimit ?? DEFAULT_DIAGNOSTICS_LIMIT);
  const r = wasmCall(() => wasm.fitPoints(buffer.inner, kind, scale, limit));
  try {
    const n = buffer.points;
    const f = figures(r, model);
    const loo = r.leaveOneOut ?? null;
    // Views last, after every call that allocates.
    const mem = wasmMemory().buffer;
    const view = (ptr: number, len: number) => {
      const v = new Float64Array(mem, ptr, len);
      return options.copy ? v.slice() : v;
    };
    const flags = new Uint8Array(mem, r.inFitPtr(), n).slice();
    const out = assemble(f, view(r.transformedPtr(), 3 * n), view(r.residualsPtr(), 3 * n), view(r.distancesPtr(), n), [], loo);
    let inFit: boolean[] | null = null;
    Object.defineProperty(out, 'inFit', {
      enumerable: true,
      configurable: true,
      get: () => (inFit ??= booleans(flags)),
      set: (v: boolean[]) => {
        inFit = v;
      },
    });
    out.inFitFlags = flags;
    return new BufferFit(r, buffer, out);
  } catch (e) {
    r.free();
    throw e;
  }
}

/**
 * Leave-one-out |d| of points `start` … `end − 1` (0-based) of a fit, NaN where the other points
 * cannot be fitted: bit for bit the `leaveOneOut` that `fit` gives when it runs its diagnostics.
 * About 1–2 µs a point: call it by chunks (say 50 000 points) and report progress between.
 * @throws RangeError unless 0 ≤ start ≤ end ≤ the number of points (whole numbers), or when the
 * handle has been freed.
 */
export function leaveOneOut(handle: BufferFit, start: number, end: number): Float64Array {
  const n = handle.buffer.points;
  if (!(Number.isInteger(start) && Number.isInteger(end) && start >= 0 && start <= end && end <= n)) {
    throw new RangeError(`leave-one-out range ${start}…${end} is not within the fit's ${n} points (0 ≤ start ≤ end ≤ ${n})`);
  }
  try {
    return handle.inner.leaveOneOutRange(handle.buffer.inner, start, end);
  } catch (e) {
    throw new RangeError(e instanceof Error ? e.message : String(e));
  }
}

/**
 * The duplicate-point warnings `fit` gives when it runs its diagnostics (pairs of points in the
 * fit with identical coordinates, B first, then A, at most 5 per frame), at any size: expected
 * O(n), a hash pass, then a sort of the repeated points only.
 */
export function duplicateWarnings(handle: BufferFit): Warning[] {
  return warnings(wasmCall(() => handle.inner.duplicateWarningsJson(handle.buffer.inner)));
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
