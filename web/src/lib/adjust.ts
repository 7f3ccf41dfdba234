// The rigorous adjustment facade (Gauss–Helmert, errors in both frames): plain data in and out,
// wasm objects freed at once. Covariances are flat Float64Arrays of 3×3 matrices, row by row,
// one per point, in the input's length unit squared.
import * as wasm from '../../pkg/procrustes_wasm.js';
import { fromWasm, ProcrustesError } from './errors';
import { report as transformReport, wasmCall } from './solver';
import type { TransformReport } from './types';
import { ensureWasm } from './wasm';

/** Where the translation parameters are taken: `a = S·R·(b − c_B) + c_A + t`. */
export type Centre = { kind: 'origin' } | { kind: 'centroid' } | { kind: 'point'; index: number };

/** Significance levels and power of the tests. */
export interface TestOptions {
  /** Level of the global test (5 % by default). */
  alpha: number;
  /** Level of each point's w and 3-D tests (0.1 % by default). */
  alpha0: number;
  /** Power at which the minimal detectable biases are stated (80 % by default). */
  beta: number;
  /** True when the covariances are the a-priori uncertainties (σ0 = 1); false when σ0 is
   * estimated. By default true when covA or covB is given. */
  sigma0Known: boolean;
}

export interface AdjustOptions {
  /** Covariance of each point in A (9 per point); null is exact, unless covB is null too: then
   * every point gets the unit covariance in A (the ordinary least-squares fit). */
  covA?: ArrayLike<number> | null;
  /** Covariance of each point in B (9 per point); null is exact. */
  covB?: ArrayLike<number> | null;
  /** Which points are in the fit; all by default. The others are still carried into A. */
  inFit?: ArrayLike<boolean>;
  /** Seven held values or null (free), order tx, ty, tz (length), εX, εY, εZ (degrees), S. */
  locks?: (number | null)[];
  /** The centre of the translation parameters; the origin by default. */
  centre?: Centre;
  /** Most Gauss–Helmert iterations (50 by default). */
  maxIterations?: number;
  tests?: TestOptions;
  /** Iterative data snooping: take the worst rejected point out and adjust again, while one is
   * rejected; the report is the final adjustment. */
  snooping?: boolean;
}

/** The global (variance factor) test: `Ω ~ χ²(r)` when σ0 is known. */
export interface GlobalTest {
  omega: number;
  redundancy: number;
  sigma0: number;
  /** `χ²_{1−α}(r)`; NaN when not tested. */
  critical: number;
  /** `P(χ²(r) > Ω)`; NaN when not tested. */
  pValue: number;
  /** Ω ≤ critical; true when not tested. */
  passed: boolean;
  /** False when σ0 is estimated: there is no a-priori σ0 to test against. */
  tested: boolean;
}

/** The tests of each point (NaN, or false, for points out of the fit). */
export interface PointTests {
  /** Baarda's w per coordinate, 3 per point (studentized when σ0 is estimated). */
  w: Float64Array;
  /** ê / (σ0·√Q_ê) per coordinate, 3 per point. */
  standardized: Float64Array;
  /** Whether each coordinate has a w-test (its redundancy is not ~0), 3 per point. */
  controlled: boolean[];
  /** The 3-D outlier statistic per point. */
  t3: Float64Array;
  /** Degrees of freedom of each point's 3-D test: 3, fewer where directions are not
   * controlled, 0 out of the fit. */
  t3Dof: Uint8Array;
  rejected: boolean[];
  /** Minimal detectable bias per coordinate, 3 per point, in the length unit. */
  mdb: Float64Array;
  /** Longest bias detected only with power β, per point. */
  mdb3: Float64Array;
  /** P(statistic > t3) under H0, per point. */
  pValue: Float64Array;
  wCritical: number;
  /** The 3-D test's critical value for the most degrees of freedom any point has (3 unless no
   * point is fully controlled); per point in t3Criticals. */
  t3Critical: number;
  t3Criticals: Float64Array;
  /** The point whose 3-D test is largest relative to its critical value, or −1. */
  largest: number;
}

/** One round of data snooping: the adjustment of the round, its worst point and whether that
 * point was taken out after it (the last round is clean, or ends the snooping). */
export interface SnoopStep {
  /** The point with the largest test, or −1. */
  point: number;
  /** Its 3-D statistic and critical value. */
  statistic: number;
  critical: number;
  /** Its largest |w|. */
  wMax: number;
  omega: number;
  sigma0: number;
  redundancy: number;
  removed: boolean;
}

/** What the adjustment was given, normalised; transformWithCovariance adjusts it again. */
export interface AdjustInput {
  a: Float64Array;
  b: Float64Array;
  covA: Float64Array | null;
  covB: Float64Array | null;
  inFit: Uint8Array;
  locks: Float64Array;
  centre: Centre;
  maxIterations: number;
}

export interface AdjustReport {
  /** `a = S·R·b + T`, B → A. */
  transform: TransformReport;
  inverse: TransformReport;
  /** tx, ty, tz, εX, εY, εZ (degrees), S; held ones at their value. */
  parameters: number[];
  free: boolean[];
  /** Q_xx, 7×7 row by row, for σ0 = 1; 0 in the rows and columns of held parameters. */
  cofactor: number[];
  /** The cofactor when σ0 is known, σ̂0²·cofactor otherwise. */
  covariance: number[];
  correlation: number[];
  /** σ of the 7 parameters from `covariance`; NaN for held ones. */
  sigma: number[];
  iterations: number;
  redundancy: number;
  omega: number;
  sigma0: number;
  /** `S·R·b + T − a` per point, 3 per point. */
  residuals: Float64Array;
  /** |residual| per point. */
  distances: Float64Array;
  inFit: boolean[];
  /** diag(Q_ê·P) per coordinate, 3 per point; 0 out of the fit. */
  redundancyNumbers: Float64Array;
  /** The tests as asked (or by default). */
  testOptions: TestOptions;
  global: GlobalTest;
  tests: PointTests;
  /** The rounds of data snooping, empty unless asked; the report is then the last round's. */
  snooping: SnoopStep[];
  /** How snooping ended: clean, no redundancy left to take out another point, or a refit that
   * failed (its error in snoopError); null without snooping. */
  snoopEnd: 'clean' | 'redundancy_exhausted' | 'refit_failed' | null;
  snoopError: ProcrustesError | null;
  input: AdjustInput;
}

/** Default levels: α = 5 %, α0 = 0.1 %, β = 80 % (Baarda's B-method). */
export const DEFAULT_TESTS = { alpha: 0.05, alpha0: 0.001, beta: 0.8 } as const;

const PARAMETERS = ['tx', 'ty', 'tz', 'εX', 'εY', 'εZ', 'S'];
const MAX_U32 = 0xffff_ffff;

const shown = (v: unknown): string | number => (typeof v === 'number' ? v : String(v));

function pointCount(a: Float64Array): number {
  return Math.floor(a.length / 3);
}

function checkCovariance(cov: ArrayLike<number> | null | undefined, frame: 'A' | 'B', points: number): Float64Array | null {
  if (cov === undefined || cov === null) return null;
  const length = (cov as ArrayLike<number>).length;
  if (typeof length !== 'number' || length % 9 !== 0) throw new ProcrustesError('shape', { what: `covariance (frame ${frame})`, per: 9 });
  if (length !== 9 * points) throw new ProcrustesError('covariance_count_mismatch', { frame, covariances: length / 9, points });
  return cov instanceof Float64Array ? cov : Float64Array.from(cov);
}

function checkInFit(inFit: ArrayLike<boolean> | undefined, points: number): Uint8Array {
  if (inFit === undefined) return new Uint8Array(points).fill(1);
  if (inFit.length !== points) throw new ProcrustesError('in_fit_count_mismatch', { flags: inFit.length, points });
  return Uint8Array.from({ length: points }, (_, i) => (inFit[i] ? 1 : 0));
}

function checkLocks(locks: (number | null)[] | undefined): Float64Array {
  if (locks === undefined) return new Float64Array(7).fill(NaN);
  if (!Array.isArray(locks) || locks.length !== 7) {
    throw new ProcrustesError('lock_count', { given: Array.isArray(locks) ? locks.length : String(locks) });
  }
  return Float64Array.from(locks, (v, k) => {
    if (v === null || v === undefined) return NaN;
    if (typeof v !== 'number' || !Number.isFinite(v) || (k === 6 && !(v >= 1e-150 && v <= 1e150))) {
      throw new ProcrustesError('invalid_lock', { parameter: PARAMETERS[k], value: shown(v) });
    }
    return v;
  });
}

function checkCentre(centre: Centre | undefined, points: number): Centre {
  if (centre === undefined) return { kind: 'origin' };
  const kind = (centre as { kind?: unknown } | null)?.kind;
  if (kind === 'origin' || kind === 'centroid') return { kind };
  if (kind !== 'point') throw new ProcrustesError('invalid_centre', { given: String(kind) });
  const index = (centre as { index: unknown }).index;
  if (typeof index !== 'number' || !Number.isInteger(index) || index < 0) {
    throw new ProcrustesError('invalid_centre', { given: `point ${String(index)}` });
  }
  if (index >= points) throw new ProcrustesError('centre_out_of_range', { point: index, points });
  return { kind, index };
}

function checkIterations(n: unknown): number {
  if (n === undefined) return 50;
  if (typeof n !== 'number' || !Number.isInteger(n) || n < 1 || n > MAX_U32) {
    throw new ProcrustesError('invalid_max_iterations', { value: String(n) });
  }
  return n;
}

function checkTests(tests: TestOptions | undefined, covGiven: boolean): TestOptions {
  const t = { ...DEFAULT_TESTS, sigma0Known: covGiven, ...tests };
  for (const option of ['alpha', 'alpha0', 'beta'] as const) {
    const v = t[option];
    if (typeof v !== 'number' || !(v > 0 && v < 1)) throw new ProcrustesError('invalid_test_option', { option, value: shown(v) });
  }
  if (!(t.beta > t.alpha0)) throw new ProcrustesError('power_below_level', { beta: t.beta, alpha0: t.alpha0 });
  return { alpha: t.alpha, alpha0: t.alpha0, beta: t.beta, sigma0Known: t.sigma0Known === true };
}

/** The inputs checked and normalised: the error names the option. */
function normalise(a: Float64Array, b: Float64Array, o: AdjustOptions): AdjustInput {
  // Checked first, so that the covariance counts below are counted against whole points.
  for (const [what, xyz] of [['A', a], ['B', b]] as const) {
    if (typeof xyz?.length !== 'number' || xyz.length % 3 !== 0) throw new ProcrustesError('shape', { what, per: 3 });
  }
  const n = pointCount(a);
  return {
    a,
    b,
    covA: checkCovariance(o.covA, 'A', n),
    covB: checkCovariance(o.covB, 'B', n),
    inFit: checkInFit(o.inFit, n),
    locks: checkLocks(o.locks),
    centre: checkCentre(o.centre, n),
    maxIterations: checkIterations(o.maxIterations),
  };
}

function run(input: AdjustInput): wasm.AdjustResult {
  const { a, b, covA, covB, inFit, locks, centre, maxIterations } = input;
  const index = centre.kind === 'point' ? centre.index : 0;
  return wasmCall(() => wasm.adjust(a, b, covA ?? undefined, covB ?? undefined, inFit, locks, centre.kind, index, maxIterations));
}

function distances(residuals: Float64Array): Float64Array {
  return Float64Array.from({ length: residuals.length / 3 }, (_, i) => Math.hypot(residuals[3 * i], residuals[3 * i + 1], residuals[3 * i + 2]));
}

function tests(s: wasm.Tests): { global: GlobalTest; tests: PointTests } {
  const dof = s.t3Dof;
  const criticals = s.t3Critical;
  // A loop, not Math.max(...dof): a spread of 10⁵ arguments overflows a worker's stack.
  let full = 0;
  for (const d of dof) if (d > full) full = d;
  const at = dof.indexOf(full);
  return {
    global: {
      omega: s.omega,
      redundancy: s.redundancy,
      sigma0: s.sigma0,
      critical: s.globalCritical,
      pValue: s.globalPValue,
      passed: s.globalPassed,
      tested: s.globalTested,
    },
    tests: {
      w: s.w,
      standardized: s.standardized,
      controlled: Array.from(s.controlled, (x) => x === 1),
      t3: s.t3,
      t3Dof: dof,
      rejected: Array.from(s.rejected, (x) => x === 1),
      mdb: s.mdb,
      mdb3: s.mdb3,
      pValue: s.pValue,
      wCritical: s.wCritical,
      t3Critical: full > 0 && at >= 0 ? criticals[at] : NaN,
      t3Criticals: criticals,
      largest: s.largest,
    },
  };
}

function snoopSteps(s: wasm.SnoopResult): SnoopStep[] {
  const point = s.stepPoint;
  const statistic = s.stepStatistic;
  const critical = s.stepCritical;
  const wMax = s.stepWMax;
  const omega = s.stepOmega;
  const sigma0 = s.stepSigma0;
  const redundancy = s.stepRedundancy;
  const removed = s.stepRemoved;
  return Array.from(point, (p, k) => ({
    point: p,
    statistic: statistic[k],
    critical: critical[k],
    wMax: wMax[k],
    omega: omega[k],
    sigma0: sigma0[k],
    redundancy: redundancy[k],
    removed: removed[k] === 1,
  }));
}

/**
 * Adjusts B → A rigorously (Gauss–Helmert): every point's covariance in A and in B weighs its
 * residual, parameters may be held, and the translation is taken at a chosen centre. With B
 * exact and equal isotropic σ in A it is the closed-form fit of {@link fit}.
 * @throws ProcrustesError naming the option (`covariance_count_mismatch`, `in_fit_count_mismatch`,
 * `lock_count`, `invalid_lock`, `invalid_centre`, `centre_out_of_range`, `invalid_max_iterations`,
 * `invalid_test_option`, `power_below_level`, `shape`) or what the adjustment found
 * (`no_redundancy`, `singular_covariance`, `not_converged`, …).
 */
export function adjust(a: Float64Array, b: Float64Array, options: AdjustOptions = {}): AdjustReport {
  ensureWasm();
  const given = normalise(a, b, options);
  const testOptions = checkTests(options.tests, given.covA !== null || given.covB !== null);
  const { alpha, alpha0, beta, sigma0Known } = testOptions;
  let r: wasm.AdjustResult;
  let s: wasm.Tests;
  let snooping: SnoopStep[] = [];
  let snoopEnd: AdjustReport['snoopEnd'] = null;
  let snoopError: ProcrustesError | null = null;
  if (options.snooping) {
    const { covA, covB, inFit, locks, centre, maxIterations } = given;
    const index = centre.kind === 'point' ? centre.index : 0;
    const sn = wasmCall(() => wasm.snoop(a, b, covA ?? undefined, covB ?? undefined, inFit, locks, centre.kind, index, maxIterations, alpha, alpha0, beta, sigma0Known));
    try {
      r = sn.result;
      s = sn.tests;
      snooping = snoopSteps(sn);
      snoopEnd = sn.end as NonNullable<AdjustReport['snoopEnd']>;
      const e = sn.endError;
      snoopError = e === undefined ? null : fromWasm(new Error(e));
    } finally {
      sn.free();
    }
  } else {
    r = run(given);
    try {
      s = wasmCall(() => wasm.testAdjustment(r, alpha, alpha0, beta, sigma0Known));
    } catch (e) {
      r.free();
      throw e;
    }
  }
  try {
    const t = r.transform;
    const inv = t.inverse();
    const cofactor = Array.from(r.cofactor);
    const free = Array.from(r.freeParameters, (x) => x === 1);
    const factor = sigma0Known ? 1 : r.sigma0 ** 2;
    const covariance = cofactor.map((q) => q * factor);
    const residuals = r.residuals;
    const inFit = r.inFit;
    const out: AdjustReport = {
      transform: transformReport(t),
      inverse: transformReport(inv),
      parameters: Array.from(r.parameters),
      free,
      cofactor,
      covariance,
      correlation: Array.from(r.correlation),
      sigma: free.map((f, k) => (f ? Math.sqrt(Math.max(covariance[8 * k], 0)) : NaN)),
      iterations: r.iterations,
      redundancy: r.redundancy,
      omega: r.omega,
      sigma0: r.sigma0,
      residuals,
      distances: distances(residuals),
      inFit: Array.from(inFit, (x) => x === 1),
      redundancyNumbers: r.redundancyNumbers,
      testOptions,
      ...tests(s),
      snooping,
      snoopEnd,
      snoopError,
      // After snooping, the points it took out are out of the fit for transformWithCovariance.
      input: { ...given, inFit },
    };
    t.free();
    inv.free();
    return out;
  } finally {
    r.free();
    s.free();
  }
}

/**
 * Carries points measured in B into A with their covariance `J·(s0²·Q_xx)·Jᵀ + S²·R·C_b·Rᵀ`:
 * `cov` (9 per point, null for exact points), `varianceFactor` s0² (by default 1 when σ0 was
 * known, σ̂0² when estimated). The adjustment is run again from `report.input`, in wasm.
 */
export function transformWithCovariance(
  report: AdjustReport,
  points: Float64Array,
  cov?: Float64Array | null,
  varianceFactor?: number,
): { xyz: Float64Array; cov: Float64Array } {
  ensureWasm();
  const n = pointCount(points);
  const c = checkCovariance(cov, 'B', n);
  const factor = varianceFactor ?? (report.testOptions.sigma0Known ? 1 : report.sigma0 ** 2);
  if (typeof factor !== 'number' || !(Number.isFinite(factor) && factor >= 0)) {
    throw new ProcrustesError('invalid_variance_factor', { value: shown(factor) });
  }
  const r = run(report.input);
  try {
    const moved = wasmCall(() => wasm.transformPoints(r, points, c ?? undefined, factor));
    try {
      return { xyz: moved.xyz, cov: moved.cov };
    } finally {
      moved.free();
    }
  } finally {
    r.free();
  }
}

/** An instrument's uncertainty model: distance σ = distanceA + distanceB·L (distanceA in the
 * length unit, distanceB a factor, L the distance), angle σ horizontally and vertically in
 * radians, the instrument at `position` (the origin by default) of frame `frame` (A by
 * default; it only names the frame in messages). */
export interface InstrumentModel {
  distanceA: number;
  distanceB: number;
  angleH: number;
  angleV: number;
  position?: [number, number, number];
  frame?: 'A' | 'B';
}

/** Each point's covariance (9 per point) from the instrument's σ, propagated from spherical to
 * Cartesian about the instrument.
 * @throws ProcrustesError `invalid_instrument` naming the field, `point_at_instrument`,
 * `point_at_zenith`, `shape`. */
export function instrumentCovariances(points: Float64Array, model: InstrumentModel): Float64Array {
  ensureWasm();
  const position = Float64Array.from(model.position ?? [0, 0, 0]);
  const { distanceA, distanceB, angleH, angleV } = model;
  return wasmCall(() => wasm.instrumentCovariances(points, distanceA, distanceB, angleH, angleV, position, model.frame === 'B'));
}

function checkSigma(sigma: unknown, point: number, axis: string): number {
  if (typeof sigma !== 'number' || !(Number.isFinite(sigma) && sigma > 0)) {
    throw new ProcrustesError('invalid_point_sigma', { point, axis, sigma: shown(sigma) });
  }
  return sigma;
}

/** `count` covariances σ²·I, one per point.
 * @throws ProcrustesError `invalid_sigma` unless σ is finite and > 0, `invalid_point_count`. */
export function isotropicCovariances(count: number, sigma: number): Float64Array {
  if (typeof count !== 'number' || !Number.isInteger(count) || count < 0) throw new ProcrustesError('invalid_point_count', { count: String(count) });
  if (typeof sigma !== 'number' || !(Number.isFinite(sigma) && sigma > 0)) throw new ProcrustesError('invalid_sigma', { sigma: shown(sigma) });
  const out = new Float64Array(9 * count);
  for (let i = 0; i < count; i++) out[9 * i] = out[9 * i + 4] = out[9 * i + 8] = sigma * sigma;
  return out;
}

/** Diagonal covariances from σx, σy, σz of each point (3 per point, as ParsedPoint.sigma).
 * @throws ProcrustesError `invalid_point_sigma` naming the point and axis, `shape`. */
export function sigmaCovariances(sigmas: ArrayLike<number>): Float64Array {
  if (typeof sigmas?.length !== 'number' || sigmas.length % 3 !== 0) throw new ProcrustesError('shape', { what: 'σ', per: 3 });
  const count = sigmas.length / 3;
  const out = new Float64Array(9 * count);
  for (let i = 0; i < count; i++) {
    for (let k = 0; k < 3; k++) out[9 * i + 4 * k] = checkSigma(sigmas[3 * i + k], i, 'xyz'[k]) ** 2;
  }
  return out;
}
