// The rigorous adjustment through the TypeScript facade and the real wasm: its reduction to the
// closed-form fit, held parameters, the golden cases of an independent 60-digit Newton solver
// (tests/golden/adjust/), and bad options refused by name.
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import paper from '../src/example/wang2014.json';
import { adjust, isotropicCovariances, sigmaCovariances, transformWithCovariance, type AdjustOptions, type Centre } from '../src/lib/adjust';
import { fit } from '../src/lib/solver';
import { failure } from './helpers';

const a = Float64Array.from(paper.a.flat());
const b = Float64Array.from(paper.b.flat());
const n = paper.ids.length;

/** |got − want| ≤ tol, with the figures in the message. */
function close(what: string, got: number, want: number, tol: number): void {
  if (!(Math.abs(got - want) <= tol)) throw new Error(`${what}: ${got} against ${want} (|Δ| ${Math.abs(got - want)}, tolerance ${tol})`);
}

const relative = (what: string, got: ArrayLike<number>, want: ArrayLike<number>, tol: number) => {
  const scale = Math.max(...Array.from(want, Math.abs));
  expect(got.length).toBe(want.length);
  for (let i = 0; i < want.length; i++) close(`${what}[${i}]`, got[i], want[i], tol * scale);
};

describe('the reduction to the closed form', () => {
  const closed = fit(a, b);

  for (const [name, options] of [
    ['B exact, σ = 0.02 mm in A', { covA: isotropicCovariances(n, 0.02), covB: null }],
    ['no covariances at all (unit weights in A)', {}],
    ['B exact, σ = 1 in A as σx, σy, σz', { covA: sigmaCovariances(new Float64Array(3 * n).fill(1)) }],
  ] as [string, AdjustOptions][]) {
    it(`${name}: the paper's data give fit()'s transform and residuals to 1e-12`, () => {
      const r = adjust(a, b, options);
      close('S', r.transform.scale, closed.transform.scale, 1e-12);
      relative('R', r.transform.rotation, closed.transform.rotation, 1e-12);
      relative('T', r.transform.translation, closed.transform.translation, 1e-12);
      relative('εXYZ', r.parameters.slice(3, 6), closed.transform.cardanDegrees, 1e-12);
      relative('residuals', r.residuals, closed.residuals, 1e-9);
      relative('|d|', r.distances, closed.distances, 1e-9);
      expect(r.redundancy).toBe(closed.redundancy);
      expect(r.free).toEqual([true, true, true, true, true, true, true]);
      // Ω = Σ|e|²/σ², so σ̂0 is fit()'s σ0 in units of σ.
      const sigma = options.covA ? Math.sqrt(options.covA[0]) : 1;
      close('σ0', r.sigma0 * sigma, closed.sigma0, 1e-9 * closed.sigma0);
      close('Ω', r.omega, r.sigma0 ** 2 * r.redundancy, 1e-12 * r.omega);
      expect(r.inFit).toEqual(new Array(n).fill(true));
    });
  }

  it("with unit weights (σ0 estimated) gives fit()'s σ of T, of the Cardan angles and of the scale", () => {
    const r = adjust(a, b);
    relative('σT', r.sigma.slice(0, 3), closed.sigma.translation, 1e-9);
    relative('σε″', r.sigma.slice(3, 6).map((v) => v * 3600), closed.sigma.cardanArcsec, 1e-9);
    close('σS ppm', r.sigma[6] * 1e6, closed.sigma.scalePpm, 1e-9 * closed.sigma.scalePpm);
    close('σ0', r.sigma0, closed.sigma0, 1e-9 * closed.sigma0);
  });

  it('scales the covariance by σ̂0² only when σ0 is estimated', () => {
    const known = adjust(a, b, { covA: isotropicCovariances(n, 0.02) });
    const estimated = adjust(a, b, { covA: isotropicCovariances(n, 0.02), tests: { alpha: 0.05, alpha0: 0.001, beta: 0.8, sigma0Known: false } });
    expect(known.testOptions.sigma0Known).toBe(true);
    expect(known.covariance).toEqual(known.cofactor);
    estimated.covariance.forEach((c, i) => close(`C${i}`, c, estimated.cofactor[i] * estimated.sigma0 ** 2, 1e-15 * Math.abs(c)));
    known.sigma.forEach((s, k) => close(`σ${k}`, s, Math.sqrt(known.cofactor[8 * k]), 0));
    // With unit weights and no σ given, σ0 is estimated by default.
    expect(adjust(a, b).testOptions.sigma0Known).toBe(false);
  });

  it('leaves points out of the fit out, and still carries them', () => {
    const inFit = paper.ids.map((_, i) => i !== 2);
    const r = adjust(a, b, { covA: isotropicCovariances(n, 0.02), inFit });
    const closed3 = fit(a, b, { weights: inFit.map((f) => (f ? 1 : 0)) });
    expect(r.inFit).toEqual(inFit);
    relative('T', r.transform.translation, closed3.transform.translation, 1e-12);
    relative('residuals', r.residuals, closed3.residuals, 1e-9);
    expect(r.redundancyNumbers[6]).toBe(0);
    expect(Number.isNaN(r.tests.t3[2])).toBe(true);
    expect(r.tests.rejected[2]).toBe(false);
  });
});

describe('held parameters', () => {
  const covA = isotropicCovariances(n, 0.02);

  it('a levelled tracker: εX = εY = 0 exactly, not estimated, no σ', () => {
    const r = adjust(a, b, { covA, locks: [null, null, null, 0, 0, null, null] });
    // Zero exactly (either sign), not merely small.
    expect([r.parameters[3], r.parameters[4], r.transform.cardanDegrees[0], r.transform.cardanDegrees[1]].map((v) => v + 0)).toEqual([0, 0, 0, 0]);
    expect(r.free).toEqual([true, true, true, false, false, true, true]);
    expect(r.redundancy).toBe(3 * n - 5);
    expect(Number.isNaN(r.sigma[3]) && Number.isNaN(r.sigma[4])).toBe(true);
    for (let k = 0; k < 7; k++) {
      expect(r.cofactor[7 * 3 + k]).toBe(0);
      expect(r.cofactor[7 * k + 4]).toBe(0);
    }
    // R = Rz(εZ) alone: its third row and column are those of the identity.
    expect([2, 5, 6, 7, 8].map((k) => r.transform.rotation[k] + 0)).toEqual([0, 0, 0, 0, 1]);
  });

  it('a held scale stays at its value', () => {
    const r = adjust(a, b, { covA, locks: [null, null, null, null, null, null, 1] });
    expect(r.parameters[6]).toBe(1);
    expect(r.transform.scale).toBe(1);
    expect(r.redundancy).toBe(3 * n - 6);
  });

  it('refuses locks that leave no redundancy, saying what to do', () => {
    const inFit = paper.ids.map((_, i) => i < 2);
    const e = failure(() => adjust(a, b, { covA, inFit, locks: [null, null, null, null, null, null, 1] }));
    expect(e.code).toBe('no_redundancy');
    expect(e.details).toMatchObject({ points: 2, free: 6 });
    expect(e.message).toMatch(/add points or hold parameters/);
  });

  it('a centre at a point held at t = 0 maps that point exactly', () => {
    const r = adjust(a, b, { covA, centre: { kind: 'point', index: 4 }, locks: [0, 0, 0, null, null, null, null] });
    [0, 1, 2].forEach((k) => close(`e5[${k}]`, r.residuals[12 + k], 0, 1e-9));
  });
});

describe('transformWithCovariance', () => {
  it('carries the common points onto S·R·b + T, with the prediction covariance of the parameters', () => {
    const covA = isotropicCovariances(n, 0.02);
    const r = adjust(a, b, { covA });
    const moved = transformWithCovariance(r, b);
    relative('xyz', moved.xyz, Float64Array.from(a, (v, i) => v + r.residuals[i]), 1e-12);
    expect(moved.cov.length).toBe(9 * n);
    for (let i = 0; i < n; i++) {
      const c = moved.cov.subarray(9 * i, 9 * i + 9);
      [0, 4, 8].forEach((d) => expect(c[d]).toBeGreaterThan(0));
      close('symmetric', c[1], c[3], 1e-18);
      // Fitted from points with σ = 0.02 each, a point's transform is known better than one point.
      expect(Math.sqrt(c[0] + c[4] + c[8])).toBeLessThan(0.02 * Math.sqrt(3));
    }
    const withOwn = transformWithCovariance(r, b, isotropicCovariances(n, 0.01));
    close('own σ added', withOwn.cov[0], moved.cov[0] + (r.transform.scale * 0.01) ** 2, 1e-15);
    const doubled = transformWithCovariance(r, b, null, 4);
    close('variance factor', doubled.cov[0], 4 * moved.cov[0], 1e-15);
  });
});

describe('bad options, refused by name', () => {
  const covA = isotropicCovariances(n, 0.02);
  const tests = { alpha: 0.05, alpha0: 0.001, beta: 0.8, sigma0Known: true };
  const cases: [string, AdjustOptions, string, Record<string, unknown>][] = [
    ['a covariance list one point short', { covA: covA.subarray(9) }, 'covariance_count_mismatch', { frame: 'A', covariances: n - 1, points: n }],
    ['a covariance list of the wrong shape', { covB: new Float64Array(10) }, 'shape', { per: 9 }],
    ['a NaN covariance', { covA: Float64Array.from(covA, (v, i) => (i === 13 ? NaN : v)) }, 'non_finite_covariance', { point: 1, frame: 'A' }],
    ['in-fit flags for too few points', { inFit: [true, true, true] }, 'in_fit_count_mismatch', { flags: 3, points: n }],
    ['six locks', { locks: [null, null, null, null, null, null] }, 'lock_count', { given: 6 }],
    ['a NaN lock', { locks: [NaN, null, null, null, null, null, null] }, 'invalid_lock', { parameter: 'tx' }],
    ['an infinite lock', { locks: [null, null, null, null, Infinity, null, null] }, 'invalid_lock', { parameter: 'εY', value: Infinity }],
    ['a scale held at 0', { locks: [null, null, null, null, null, null, 0] }, 'invalid_lock', { parameter: 'S', value: 0 }],
    ['a scale held below 0', { locks: [null, null, null, null, null, null, -1] }, 'invalid_lock', { parameter: 'S', value: -1 }],
    ['a centre point past the end', { centre: { kind: 'point', index: n } }, 'centre_out_of_range', { point: n, points: n }],
    ['a centre point −1', { centre: { kind: 'point', index: -1 } }, 'invalid_centre', {}],
    ['an unknown centre', { centre: { kind: 'middle' } as unknown as Centre }, 'invalid_centre', { given: 'middle' }],
    ['zero iterations', { maxIterations: 0 }, 'invalid_max_iterations', { value: '0' }],
    ['α = 0', { tests: { ...tests, alpha: 0 } }, 'invalid_test_option', { option: 'alpha', value: 0 }],
    ['α0 = 1', { tests: { ...tests, alpha0: 1 } }, 'invalid_test_option', { option: 'alpha0', value: 1 }],
    ['β = NaN', { tests: { ...tests, beta: NaN } }, 'invalid_test_option', { option: 'beta' }],
    ['β below α0', { tests: { ...tests, alpha0: 0.1, beta: 0.05 } }, 'power_below_level', { beta: 0.05, alpha0: 0.1 }],
  ];

  it('refuses coordinates that are not triples, or lists of different lengths', () => {
    expect(failure(() => adjust(a.subarray(1), b))).toMatchObject({ code: 'shape', details: { what: 'A', per: 3 } });
    expect(failure(() => adjust(a, b.subarray(2)))).toMatchObject({ code: 'shape', details: { what: 'B', per: 3 } });
    expect(failure(() => adjust(a, b.subarray(3))).code).toBe('length_mismatch');
    expect(failure(() => adjust(Float64Array.from(a, (v, i) => (i === 4 ? NaN : v)), b))).toMatchObject({ code: 'non_finite', details: { point: 1, frame: 'A' } });
  });

  it.each(cases)('%s → %s', (_, options, code, details) => {
    const e = failure(() => adjust(a, b, { covA, ...options }));
    expect(e.code).toBe(code);
    expect(e.details).toMatchObject(details);
    expect(e.message).not.toMatch(/\{\w+/);
    expect(e.message).not.toMatch(/^unexpected/);
  });

  it('refuses σ ≤ 0 and non-finite σ in the covariance helpers, naming the point and axis', () => {
    expect(failure(() => isotropicCovariances(3, 0))).toMatchObject({ code: 'invalid_sigma', details: { sigma: 0 } });
    expect(failure(() => isotropicCovariances(3, -0.01)).code).toBe('invalid_sigma');
    expect(failure(() => isotropicCovariances(3, NaN)).code).toBe('invalid_sigma');
    expect(failure(() => isotropicCovariances(3, Infinity)).code).toBe('invalid_sigma');
    expect(failure(() => isotropicCovariances(-1, 1)).code).toBe('invalid_point_count');
    expect(failure(() => sigmaCovariances([1, 1, 1, 1, 0, 1]))).toMatchObject({ code: 'invalid_point_sigma', details: { point: 1, axis: 'y', sigma: 0 } });
    expect(failure(() => sigmaCovariances([1, 1, NaN])).details).toMatchObject({ point: 0, axis: 'z' });
    expect(failure(() => sigmaCovariances([1, 1])).code).toBe('shape');
    expect(failure(() => sigmaCovariances([1, 1, 1, 1, 0, 1])).message).toBe('point 2: σy 0 is not allowed; a σ is a positive finite number');
    expect(sigmaCovariances([1, 2, 3])).toEqual(Float64Array.from([1, 0, 0, 0, 4, 0, 0, 0, 9]));
  });

  it('refuses a bad variance factor when carrying points', () => {
    const r = adjust(a, b, { covA });
    expect(failure(() => transformWithCovariance(r, b, null, -1)).code).toBe('invalid_variance_factor');
    expect(failure(() => transformWithCovariance(r, b, new Float64Array(9))).code).toBe('covariance_count_mismatch');
  });
});

// ---- The golden cases ----

const dir = join(__dirname, '../../tests/golden/adjust');
const goldens = existsSync(dir)
  ? readdirSync(dir)
      .filter((f) => f.endsWith('.json'))
      .sort()
      .map((f) => JSON.parse(readFileSync(join(dir, f), 'utf8')))
  : [];

type M3 = number[][];
const flatCov = (c: M3[] | null) => (c === null ? null : Float64Array.from(c.flat(2)));

/** Baarda's w and the 3-D statistic from a point's e, P and Q_ê, σ0 = 1, as the generator does. */
function statistics(e: number[], p: M3, q: M3): { w: number[]; t3: number } {
  const mul = (x: M3, y: M3) => x.map((r) => [0, 1, 2].map((j) => r.reduce((s, v, k) => s + v * y[k][j], 0)));
  const pe = p.map((r) => r.reduce((s, v, k) => s + v * e[k], 0));
  const pqp = mul(mul(p, q), p);
  const w = [0, 1, 2].map((k) => pe[k] / Math.sqrt(pqp[k][k]));
  const [[a0, a1, a2], [b0, b1, b2], [c0, c1, c2]] = pqp;
  const det = a0 * (b1 * c2 - b2 * c1) - a1 * (b0 * c2 - b2 * c0) + a2 * (b0 * c1 - b1 * c0);
  const inv = [
    [b1 * c2 - b2 * c1, a2 * c1 - a1 * c2, a1 * b2 - a2 * b1],
    [b2 * c0 - b0 * c2, a0 * c2 - a2 * c0, a2 * b0 - a0 * b2],
    [b0 * c1 - b1 * c0, a1 * c0 - a0 * c1, a0 * b1 - a1 * b0],
  ].map((r) => r.map((v) => v / det));
  const t3 = pe.reduce((s, v, j) => s + v * inv[j].reduce((t, u, k) => t + u * pe[k], 0), 0);
  return { w, t3 };
}

describe('golden adjustments (independent 60-digit Newton solver)', () => {
  it('has the cases', () => expect(goldens.length).toBeGreaterThanOrEqual(8));

  for (const g of goldens) {
    it(g.name, () => {
      const x = g.expected;
      const tol = g.tolerance;
      const count = g.a.length;
      const r = adjust(Float64Array.from(g.a.flat()), Float64Array.from(g.b.flat()), {
        covA: flatCov(g.cov_a),
        covB: flatCov(g.cov_b),
        inFit: g.in_fit ?? undefined,
        locks: g.locks,
        centre: g.centre,
        tests: { alpha: 0.05, alpha0: 0.001, beta: 0.8, sigma0Known: true },
      });
      expect(r.free).toEqual(x.free);
      x.parameters.forEach((v: number, j: number) => close(`parameter ${j}`, r.parameters[j], v, [tol.translation, tol.angle_deg, tol.scale][[0, 0, 0, 1, 1, 1, 2][j]]));
      x.translation.forEach((v: number, k: number) => close(`T${k}`, r.transform.translation[k], v, tol.translation));
      x.rotation.flat().forEach((v: number, k: number) => close(`R${k}`, r.transform.rotation[k], v, (tol.angle_deg * Math.PI) / 180));
      close('S', r.transform.scale, x.scale, tol.scale);
      close('Ω', r.omega, x.omega, tol.omega_relative * x.omega);
      expect(r.redundancy).toBe(x.redundancy);
      close('σ0', r.sigma0, x.sigma0, tol.omega_relative * x.sigma0);
      for (let j = 0; j < 7; j++) {
        for (let k = 0; k < 7; k++) {
          const want = x.cofactor[j][k];
          const scale = Math.sqrt(x.cofactor[j][j] * x.cofactor[k][k]);
          if (!(x.free[j] && x.free[k])) expect(r.cofactor[7 * j + k]).toBe(0);
          else close(`Qxx ${j}${k}`, r.cofactor[7 * j + k], want, tol.cofactor_relative * scale);
        }
      }
      const inFit: boolean[] = g.in_fit ?? new Array(count).fill(true);
      expect(r.inFit).toEqual(inFit);
      for (let i = 0; i < count; i++) {
        const id = g.ids[i];
        x.residuals[i].forEach((v: number, k: number) => close(`${id} e${k}`, r.residuals[3 * i + k], v, tol.residual));
        if (!inFit[i]) {
          expect(Number.isNaN(r.tests.t3[i]) && !r.tests.rejected[i]).toBe(true);
          continue;
        }
        x.redundancy_numbers[i].forEach((v: number, k: number) => close(`${id} r${k}`, r.redundancyNumbers[3 * i + k], v, tol.redundancy_number));
        x.w[i].forEach((v: number, k: number) => close(`${id} w${k}`, r.tests.w[3 * i + k], v, tol.w));
        close(`${id} 3-D`, r.tests.t3[i], x.test_3d[i], tol.test_3d_relative * Math.max(x.test_3d[i], 1));
        // The facade's figures are the generator's formulas on its own P and Q_ê.
        const own = statistics(x.residuals[i], x.weights[i], x.residual_cofactors[i]);
        own.w.forEach((v, k) => close(`${id} w${k} from P, Q_ê`, v, x.w[i][k], tol.w));
      }
      if (x.largest) {
        expect(r.tests.largest).toBe(x.largest.point);
        close('largest w', r.tests.w[3 * x.largest.point + [0, 1, 2].reduce((m, k) => (Math.abs(x.w[x.largest.point][k]) > Math.abs(x.w[x.largest.point][m]) ? k : m), 0)], x.largest.w, tol.w);
        expect(r.tests.rejected[x.largest.point]).toBe(true);
      }
      expect(r.global.tested).toBe(true);
      close('global Ω', r.global.omega, x.omega, tol.omega_relative * x.omega);
    });
  }
});

describe('tests and data snooping', () => {
  const g = goldens.find((c) => c.name === 'planted-bias');
  const input: { a: Float64Array; b: Float64Array; options: AdjustOptions } | undefined = g && {
    a: Float64Array.from(g.a.flat() as number[]),
    b: Float64Array.from(g.b.flat() as number[]),
    options: { covA: flatCov(g.cov_a), covB: flatCov(g.cov_b), centre: g.centre as Centre },
  };

  it('the planted bias fails the global test and P7 is the largest, rejected point', () => {
    expect(input).toBeDefined();
    const r = adjust(input!.a, input!.b, input!.options);
    expect(r.testOptions).toEqual({ alpha: 0.05, alpha0: 0.001, beta: 0.8, sigma0Known: true });
    expect(r.global.passed).toBe(false);
    expect(r.global.pValue).toBeLessThan(0.05);
    expect(r.global.critical).toBeGreaterThan(r.redundancy);
    expect(r.tests.largest).toBe(6);
    expect(r.tests.rejected[6]).toBe(true);
    expect(r.tests.t3Dof[6]).toBe(3);
    expect(r.tests.t3[6]).toBeGreaterThan(r.tests.t3Critical);
    close('w critical', r.tests.wCritical, 3.2905267314919, 1e-9);
    close('3-D critical', r.tests.t3Critical, 16.266236196238, 1e-9);
    expect(r.tests.controlled.every(Boolean)).toBe(true);
    // The MDB of P7 is a length of the order of its σ times √λ0, finite.
    expect(r.tests.mdb3[6]).toBeGreaterThan(Math.max(r.tests.mdb[18], r.tests.mdb[19], r.tests.mdb[20]) - 1e-12);
    expect(r.snooping).toEqual([]);
    expect(r.snoopEnd).toBeNull();
  });

  it('snooping takes P7 out first, ends clean, and the report is the last round', () => {
    const r = adjust(input!.a, input!.b, { ...input!.options, snooping: true });
    expect(r.snooping.length).toBeGreaterThanOrEqual(2);
    expect(r.snooping[0]).toMatchObject({ point: 6, removed: true });
    close('round 1 statistic', r.snooping[0].statistic, g.expected.test_3d[6], g.tolerance.test_3d_relative * g.expected.test_3d[6]);
    close('round 1 Ω', r.snooping[0].omega, g.expected.omega, g.tolerance.omega_relative * g.expected.omega);
    const last = r.snooping[r.snooping.length - 1];
    expect(last.removed).toBe(false);
    expect(r.snoopEnd).toBe('clean');
    expect(r.snoopError).toBeNull();
    const removed = r.snooping.filter((s) => s.removed).map((s) => s.point);
    r.inFit.forEach((f, i) => expect(f).toBe(!removed.includes(i)));
    expect(r.global.passed).toBe(true);
    expect(r.tests.rejected.some(Boolean)).toBe(false);
    close('last Ω', r.omega, last.omega, 1e-12 * last.omega);
    expect(Number.isNaN(r.tests.t3[6])).toBe(true);
    // Other points are carried by the final adjustment, without the removed points.
    const moved = transformWithCovariance(r, input!.b);
    relative('xyz', moved.xyz, Float64Array.from(input!.a, (v, i) => v + r.residuals[i]), 1e-12);
  });

  it('with σ0 estimated there is no global test, and the point tests are studentized', () => {
    const r = adjust(input!.a, input!.b, { ...input!.options, tests: { alpha: 0.05, alpha0: 0.001, beta: 0.8, sigma0Known: false } });
    expect(r.global.tested).toBe(false);
    expect(r.global.passed).toBe(true);
    expect(Number.isNaN(r.global.critical)).toBe(true);
    // √F(1, r − 1) exceeds the normal quantile; the planted point still stands out.
    expect(r.tests.wCritical).toBeGreaterThan(3.2905267314919);
    expect(r.tests.largest).toBe(6);
  });
});
