// Exports: the residual table as CSV and the result as JSON (schema in docs/result-schema.md),
// every number to 17 significant digits so scripts get exactly what the solver computed.
import type { MovedPoint, ResidualRow, Solved } from '../engine/pipeline';
import type { Rigorous } from '../engine/rigorous';
import type { Verdict } from '../engine/verdict';
import { csvRow } from '../lib/csv';
import { fixed, full } from '../lib/format';
import type { Pairing } from '../lib/pairing';
import type { FitReport, Statistics, TransformReport } from '../lib/types';
import type { AppState } from '../state/state';

export const RESULT_SCHEMA = 'procrustes-result';
/** 2: the rigorous adjustment, its tests and the verdict. */
export const RESULT_VERSION = 2;

/** Points carried into A, as CSV. */
export function othersCsv(points: MovedPoint[], decimals: number): string {
  // σ columns only where the adjustment gave them.
  const withSigma = points.some((p) => Number.isFinite(p.sigma[0]));
  const rows = points.map((p) => csvRow([p.id, ...p.xyz.map((c) => fixed(c, decimals)), ...(withSigma ? p.sigma.map((c) => fixed(c, decimals)) : [])]));
  return [withSigma ? 'id,x,y,z,sx,sy,sz' : 'id,x,y,z', ...rows].join('\n') + '\n';
}

export function residualCsv(rows: ResidualRow[], unit: string, decimals: number): string {
  const head = ['id', 'in_fit', `dx_${unit}`, `dy_${unit}`, `dz_${unit}`, `d_${unit}`, `loo_d_${unit}`, 'w_max', 't3_ratio', 'rejected', `mdb_${unit}`].join(',');
  const opt = (v: number, d: number) => (Number.isNaN(v) ? '' : fixed(v, d));
  const body = rows.map((r) =>
    csvRow([
      r.id,
      r.inFit ? '1' : '0',
      ...[r.dx, r.dy, r.dz, r.d].map((v) => fixed(v, decimals)),
      opt(r.loo, decimals),
      opt(r.w, 3),
      opt(r.test, 3),
      Number.isNaN(r.test) ? '' : r.rejected ? '1' : '0',
      opt(r.mdb, decimals),
    ]),
  );
  return [head, ...body].join('\n') + '\n';
}

/** A value tree whose numbers are written with 17 significant digits. */
type Json = number | string | boolean | null | Json[] | { [k: string]: Json };

export function stringify(v: Json, indent = ''): string {
  const next = indent + '  ';
  if (typeof v === 'number') return full(v);
  if (typeof v === 'string' || typeof v === 'boolean' || v === null) return JSON.stringify(v);
  if (Array.isArray(v)) {
    if (v.every((x) => typeof x === 'number')) return `[${v.map((x) => full(x as number)).join(', ')}]`;
    return `[\n${v.map((x) => next + stringify(x, next)).join(',\n')}\n${indent}]`;
  }
  const entries = Object.entries(v).map(([k, x]) => `${next}${JSON.stringify(k)}: ${stringify(x, next)}`);
  return `{\n${entries.join(',\n')}\n${indent}}`;
}

const rows3 = (m: number[], n: number) => Array.from({ length: m.length / n }, (_, r) => m.slice(r * n, r * n + n));
const nan = (x: number): number | null => (Number.isFinite(x) ? x : null);

function transformJson(t: TransformReport): Json {
  const [x, y, z] = t.cardanDegrees;
  const [qw, qx, qy, qz] = t.quaternion;
  return {
    scale: t.scale,
    scale_ppm: t.scalePpm,
    rotation: rows3(t.rotation, 3),
    translation: t.translation,
    cardan_degrees: { x, y, z },
    quaternion: { w: qw, x: qx, y: qy, z: qz },
    axis_angle: { axis: t.axisAngle.axis, angle_degrees: t.axisAngle.angle },
    homogeneous: rows3(t.homogeneous, 4),
  };
}

function statsJson(s: Statistics, ids: string[]): Json {
  return {
    count: s.count,
    mean_error: s.meanError,
    rms: s.rms,
    max_abs: s.maxAbs,
    max_distance: s.maxDistance,
    worst_point: s.worstPoint >= 0 ? ids[s.worstPoint] : null,
  };
}

export interface ResultMeta {
  tool: string;
  version: string;
  created: string;
  inputHash: string;
}

function adjustmentJson(rig: Rigorous, state: AppState, ids: string[]): Json {
  const a = rig.report;
  const g = a.global;
  return {
    primary: rig.primary,
    sigma0_known: rig.known,
    centre: { kind: state.centre.kind, point: state.centre.kind === 'point' ? state.centre.point : null },
    parameter_order: ['tx', 'ty', 'tz', 'ex_degrees', 'ey_degrees', 'ez_degrees', 'scale'],
    parameters: a.parameters,
    free: a.free,
    sigma: a.sigma.map(nan),
    covariance: rows3(a.covariance, 7),
    correlation: rows3(a.correlation.map((x) => (Number.isFinite(x) ? x : 0)), 7),
    iterations: a.iterations,
    redundancy: a.redundancy,
    omega: a.omega,
    sigma0: a.sigma0,
    global_test: { tested: g.tested, alpha: a.testOptions.alpha, critical: nan(g.critical), p_value: nan(g.pValue), passed: g.passed },
    outlier_tests: { alpha0: a.testOptions.alpha0, beta: a.testOptions.beta, w_critical: nan(a.tests.wCritical), t3_critical: nan(a.tests.t3Critical), largest: a.tests.largest >= 0 ? ids[a.tests.largest] : null },
    snooping: a.snooping.map((s) => ({ removed: ids[s.point] ?? null, statistic: s.statistic, critical: s.critical, omega: s.omega, sigma0: s.sigma0 })),
  };
}

function pointTestJson(rig: Rigorous | null, i: number): Record<string, Json> {
  if (!rig) return {};
  const a = rig.report;
  const three = (v: Float64Array) => [nan(v[3 * i]), nan(v[3 * i + 1]), nan(v[3 * i + 2])];
  return {
    w: three(a.tests.w),
    standardized: three(a.tests.standardized),
    t3: nan(a.tests.t3[i]),
    rejected: a.tests.rejected[i],
    mdb: three(a.tests.mdb),
    mdb3: nan(a.tests.mdb3[i]),
    redundancy_numbers: three(a.redundancyNumbers),
  };
}

export function resultJson(state: AppState, solved: Solved, pairing: Pairing, meta: ResultMeta, verdict: Verdict | null = null): string {
  const r: FitReport = solved.report;
  const rig = solved.rigorous;
  const ids = pairing.pairs.map((p) => p.id);
  const e = r.residuals;
  const doc: Json = {
    schema: RESULT_SCHEMA,
    version: RESULT_VERSION,
    tool: { name: meta.tool, version: meta.version },
    created: meta.created,
    input_hash: meta.inputHash,
    direction: 'B -> A',
    frames: { a: state.frames[0].name, b: state.frames[1].name },
    length_unit: state.inputUnit,
    model: { kind: r.model.kind, parameters: r.parameterCount, fixed_scale: r.model.kind === 'fixed_scale' ? r.model.scale : null },
    ...(transformJson(r.transform) as Record<string, Json>),
    inverse: transformJson(r.inverse),
    sigma: {
      translation: r.sigma.translation,
      cardan_arcsec: r.sigma.cardanArcsec.map(nan),
      rotation_arcsec: r.sigma.rotationArcsec,
      scale_ppm: nan(r.sigma.scalePpm),
    },
    // The closed form's covariance; the adjustment's, when it is the result shown, is in `adjustment`.
    covariance: rig?.primary ? null : rows3(r.covariance, r.parameterCount),
    statistics: {
      used: statsJson(r.used, ids),
      all: statsJson(r.all, ids),
      redundancy: r.redundancy,
      sigma0: r.sigma0,
    },
    residuals: pairing.pairs.map((p, i) => ({
      id: p.id,
      in_fit: r.inFit[i],
      dx: e[3 * i],
      dy: e[3 * i + 1],
      dz: e[3 * i + 2],
      d: r.distances[i],
      leave_one_out: r.leaveOneOut ? nan(r.leaveOneOut[i]) : null,
      ...pointTestJson(rig, i),
    })),
    adjustment: rig ? adjustmentJson(rig, state, ids) : null,
    verdict: verdict ? { passed: verdict.passed, rules: verdict.rules.map((x) => ({ code: x.code, passed: x.passed, value: x.value, limit: x.limit, point: x.point >= 0 ? ids[x.point] : null })) } : null,
    unmatched: { a: pairing.onlyA, b: pairing.onlyB.map((p) => p.id) },
    warnings: r.warnings.map((w) => ({ code: w.code, message: w.message })),
  };
  return stringify(doc) + '\n';
}

/** A short, stable hash of the inputs, to match a report to its data: FNV-1a over the UTF-16
 * code units in two 32-bit lanes with different primes, 12 hex digits. Cheap enough for every
 * redraw of large lists. */
export function inputHash(state: AppState): string {
  // Everything the result shown depends on: the lists, their uncertainties, the model, the held
  // parameters and their centre, the test levels and the exclusions.
  const text = JSON.stringify([
    state.frames.map((f) => [f.text, f.uncertainty]),
    state.inputUnit,
    state.model,
    state.fixedScale,
    state.fixedScaleUnit,
    [...state.excluded].sort(),
    state.locks,
    state.centre,
    state.statistics,
  ]);
  let h1 = 0x811c9dc5;
  let h2 = 0x050c5d1f;
  for (let i = 0; i < text.length; i++) {
    const c = text.charCodeAt(i);
    h1 = Math.imul(h1 ^ c, 0x01000193);
    h2 = Math.imul(h2 ^ c, 0x5bd1e995);
  }
  const hex = (h: number) => (h >>> 0).toString(16).padStart(8, '0');
  return (hex(h1) + hex(h2)).slice(0, 12);
}
