// Plain data shapes of the API. Points are flat Float64Arrays of x, y, z triples.

/** The models, each listed once. */
export const MODEL_KINDS = ['similarity', 'rigid', 'fixed_scale'] as const;
export type ModelKind = (typeof MODEL_KINDS)[number];

/** The model fitted, always B → A: a = S·R·b + T. */
export type Model =
  | { kind: 'similarity' }
  | { kind: 'rigid' }
  | { kind: 'fixed_scale'; scale: number };

export interface FitOptions {
  /** 7-parameter similarity by default. */
  model?: Model;
  /** One weight ≥ 0 per common point; 0 leaves the point out of the fit. */
  weights?: ArrayLike<number>;
  /** Most points for which leave-one-out residuals are computed (10 000 by default). */
  diagnosticsLimit?: number;
}

/** Options of `fitBuffers`: the weights live in the `PointBuffer`. */
export interface BufferFitOptions {
  /** 7-parameter similarity by default. */
  model?: Model;
  /**
   * Most points for which the fit itself computes leave-one-out residuals and the duplicate
   * check (10 000 by default, as `fit`). 0 defers them: the report then carries the
   * `diagnostics_skipped` warning, as `fit`'s does, and `leaveOneOut(handle, start, end)` and
   * `duplicateWarnings(handle)` compute them afterwards at any size.
   */
  diagnosticsLimit?: number;
  /**
   * Copy the per-point arrays out of wasm memory (false by default: they are views, valid until
   * the handle is freed or the wasm memory grows; see `fitBuffers`).
   */
  copy?: boolean;
}

/** Residual statistics, in the input's length unit. */
export interface Statistics {
  count: number;
  /** M = √(Σ|e|²/3n), the paper's mean error. */
  meanError: number;
  rms: [number, number, number];
  maxAbs: [number, number, number];
  maxDistance: number;
  /** 0-based index of the point with the largest |d|, or −1. */
  worstPoint: number;
}

/** A similarity transform a = S·R·b + T. */
export interface TransformParams {
  scale: number;
  /** R row by row. */
  rotation: number[];
  translation: [number, number, number];
}

/** A transform with all its forms. */
export interface TransformReport extends TransformParams {
  scalePpm: number;
  /** εX, εY, εZ in degrees, R = Rx·Ry·Rz. */
  cardanDegrees: [number, number, number];
  /** w, x, y, z with w ≥ 0. */
  quaternion: [number, number, number, number];
  /** Unit axis and angle in degrees. */
  axisAngle: { axis: [number, number, number]; angle: number };
  /** 4×4 row by row. */
  homogeneous: number[];
}

export interface Warning {
  code: string;
  /** English text; the interface translates from code and figures. */
  message: string;
  [figure: string]: string | number | null;
}

export interface Sigma {
  translation: [number, number, number];
  /** NaN at gimbal lock. */
  cardanArcsec: [number, number, number];
  rotationArcsec: [number, number, number];
  /** NaN when the scale is not fitted. */
  scalePpm: number;
  /** σ of R's elements, row by row. */
  rotationMatrix: number[];
  /** σ of the quaternion's w, x, y, z. */
  quaternion: [number, number, number, number];
}

export interface FitReport {
  model: Model;
  transform: TransformReport;
  inverse: TransformReport;
  transformed: Float64Array;
  residuals: Float64Array;
  distances: Float64Array;
  inFit: boolean[];
  /** The same flags as bytes, 1 in the fit and 0 not (set by `fitBuffers`, which builds `inFit`
   * only when it is first read). */
  inFitFlags?: Uint8Array;
  /** NaN where the other points cannot be fitted; null when skipped. */
  leaveOneOut: Float64Array | null;
  used: Statistics;
  all: Statistics;
  redundancy: number;
  parameterCount: number;
  sigma0: number;
  sigma: Sigma;
  /** Row by row, order Tx, Ty, Tz, ωx, ωy, ωz[, S]. */
  covariance: number[];
  warnings: Warning[];
}

export interface ScoreReport {
  residuals: Float64Array;
  stats: Statistics;
}
