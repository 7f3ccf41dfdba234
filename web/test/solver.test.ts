// The facade against the real wasm, on the paper's data (Wang et al. 2014).
import { describe, expect, it } from 'vitest';
import paper from '../src/example/wang2014.json';
import { applyTransform, fit, invert, score } from '../src/lib/solver';
import { fromWasm, ProcrustesError } from '../src/lib/errors';

const flat = (pts: number[][]) => Float64Array.from(pts.flat());
const um = (mm: number) => mm * 1000;

describe('fit on the paper data', () => {
  const a = flat(paper.a);
  const b = flat(paper.b);

  it('reproduces S, M and the per-axis maxima', () => {
    const r = fit(a, b);
    expect(Math.abs(r.transform.scale - paper.paper.scale)).toBeLessThanOrEqual(1e-12);
    expect(Math.abs(um(r.used.meanError) - 17.1)).toBeLessThanOrEqual(0.05);
    [24.5, 42.5, 32.8].forEach((want, k) => expect(Math.abs(um(r.used.maxAbs[k]) - want)).toBeLessThanOrEqual(0.05));
    expect(r.redundancy).toBe(20);
    expect(r.leaveOneOut).toHaveLength(9);
    expect(r.warnings).toEqual([]);
    expect(r.sigma.scalePpm).toBeGreaterThan(0);
  });

  it('gives the rigid mean error of the centre method', () => {
    const r = fit(a, b, { model: { kind: 'rigid' } });
    expect(r.transform.scale).toBe(1);
    expect(Math.abs(um(r.used.meanError) - 28.7)).toBeLessThanOrEqual(0.05);
    expect(Number.isNaN(r.sigma.scalePpm)).toBe(true);
  });

  it('scores Table 3 as an external result', () => {
    const s = score(flat(paper.paper.table3_vendor), a);
    expect(Math.abs(um(s.stats.meanError) - 25.0)).toBeLessThanOrEqual(0.05);
    [52.6, 71.9, 29.9].forEach((want, k) => expect(Math.abs(um(s.stats.maxAbs[k]) - want)).toBeLessThanOrEqual(0.05));
  });

  it('inverts and round-trips', () => {
    const r = fit(a, b);
    const inv = invert(r.transform);
    expect(Math.abs(inv.scale - paper.independent.inverse.scale)).toBeLessThan(1e-13);
    const back = applyTransform(inv, applyTransform(r.transform, b));
    back.forEach((v, i) => expect(Math.abs(v - b[i])).toBeLessThan(1e-9));
  });
});

describe('errors', () => {
  it('names the point of a non-finite coordinate', () => {
    const a = flat(paper.a);
    const b = flat(paper.b);
    b[3 * 4 + 1] = NaN;
    try {
      fit(a, b);
      expect.unreachable();
    } catch (e) {
      expect(e).toBeInstanceOf(ProcrustesError);
      const err = e as ProcrustesError;
      expect(err.code).toBe('non_finite');
      expect(err.details).toEqual({ frame: 'B', point: 4, axis: 'y' });
      expect(err.message).toBe('point 5 in frame B: the y coordinate is not a finite number');
    }
  });

  it('rejects collinear points with a typed error', () => {
    const line = Float64Array.from([0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3]);
    expect(() => fit(line, line)).toThrowError(/lie on one line in frame B/);
  });

  it('rejects a ragged array', () => {
    expect(() => fit(new Float64Array(8), new Float64Array(9))).toThrowError(ProcrustesError);
  });
});

describe('options the facade refuses', () => {
  const a = flat(paper.a);
  const b = flat(paper.b);
  const refused = (options: Parameters<typeof fit>[2]) => {
    try {
      fit(a, b, options);
    } catch (e) {
      expect(e).toBeInstanceOf(ProcrustesError);
      return e as ProcrustesError;
    }
    throw new Error('expected a ProcrustesError');
  };

  it.each([-1, NaN, 2.5, Infinity, 2 ** 32])('refuses diagnosticsLimit %s instead of treating it as unlimited', (limit) => {
    const e = refused({ diagnosticsLimit: limit });
    expect(e.code).toBe('invalid_diagnostics_limit');
    expect(e.message).toBe(`diagnostics limit ${String(limit)} is not allowed; it must be a whole number from 0 to 4294967295`);
  });

  it('accepts the limits at both ends', () => {
    expect(fit(a, b, { diagnosticsLimit: 0 }).leaveOneOut).toBeNull();
    expect(fit(a, b, { diagnosticsLimit: 2 ** 32 - 1 }).leaveOneOut).toHaveLength(9);
  });

  it.each([
    [NaN, 'NaN'],
    [-1, '-1'],
    [Infinity, 'Infinity'],
    ['1', '1'],
    [null, 'null'],
    [undefined, 'undefined'],
  ])('names the point with weight %s', (bad, shown) => {
    const weights = [1, 1, 1, 1, bad, 1, 1, 1, 1] as unknown as number[];
    const e = refused({ weights });
    expect(e).toMatchObject({ code: 'invalid_weight', details: { point: 4 } });
    expect(e.message).toBe(`point 5: weight ${shown} is not allowed; a weight is a finite number ≥ 0`);
  });

  it('refuses weights that are not a list', () => {
    for (const weights of ['111111111', 1, null]) {
      expect(refused({ weights: weights as unknown as number[] }).code).toBe('invalid_weights');
    }
  });

  it('still takes typed arrays and leaves zero weights out', () => {
    expect(fit(a, b, { weights: Float64Array.from([0, 1, 1, 1, 1, 1, 1, 1, 1]) }).used.count).toBe(8);
  });
});

describe('figures the wasm sends as bit patterns', () => {
  it.each([
    ['7ff8000000000000', 'NaN'],
    ['7ff0000000000000', 'Infinity'],
    ['fff0000000000000', '-Infinity'],
    ['bff0000000000000', '-1'],
  ])('prints f64:%s as %s', (bits, shown) => {
    const e = fromWasm(new Error(`invalid_scale\t{"scale":"f64:${bits}"}`));
    expect(e.message).toMatch(new RegExp(`^fixed scale ${shown} is not allowed`));
  });

  it.each([NaN, Infinity, 0, -1])('refuses a fixed scale of %s, naming it', (scale) => {
    expect(() => fit(flat(paper.a), flat(paper.b), { model: { kind: 'fixed_scale', scale } })).toThrowError(new RegExp(`^fixed scale ${scale} is not allowed`));
  });
});
