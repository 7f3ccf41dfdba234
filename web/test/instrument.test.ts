// Point covariances from a tracker's σ (distance a + b·L, horizontal and vertical angle in
// radians) through the facade and the real wasm, against hand-derived cases, and bad models
// refused by field.
import { describe, expect, it } from 'vitest';
import paper from '../src/example/wang2014.json';
import { adjust, instrumentCovariances, type InstrumentModel } from '../src/lib/adjust';
import { failure } from './helpers';

const ARCSEC = Math.PI / (180 * 3600);
// 10 µm + 2 µm/m, 1″ horizontally, 2″ vertically, lengths in mm.
const tracker: InstrumentModel = { distanceA: 0.01, distanceB: 2e-6, angleH: ARCSEC, angleV: 2 * ARCSEC };

const rel = (got: number, want: number, tol = 1e-12) => expect(Math.abs(got - want)).toBeLessThanOrEqual(tol * Math.abs(want));

/** The 3×3 block of point i. */
const block = (c: Float64Array, i: number) => Array.from(c.subarray(9 * i, 9 * i + 9));

/** Positive definite by Sylvester's criterion: the leading minors are positive. */
function positiveDefinite([a, b, c, d, e, f, g, h, k]: number[]): boolean {
  const m2 = a * e - b * d;
  const m3 = a * (e * k - f * h) - b * (d * k - f * g) + c * (d * h - e * g);
  return a > 0 && m2 > 0 && m3 > 0;
}

describe('hand-derived cases', () => {
  it('a point on the x axis: σx = σ_d, σy = L·σ_h, σz = L·σ_v, no correlation', () => {
    const L = 5000;
    const c = block(instrumentCovariances(Float64Array.of(L, 0, 0), tracker), 0);
    const sd = 0.01 + 2e-6 * L;
    rel(Math.sqrt(c[0]), sd);
    rel(Math.sqrt(c[4]), L * ARCSEC);
    rel(Math.sqrt(c[8]), L * 2 * ARCSEC);
    for (const k of [1, 2, 3, 5, 6, 7]) expect(Math.abs(c[k])).toBeLessThanOrEqual(1e-15 * c[0]);
  });

  it('a point on the y axis: the distance along y, the horizontal angle along x', () => {
    const L = 3000;
    const c = block(instrumentCovariances(Float64Array.of(0, -L, 0), tracker), 0);
    rel(Math.sqrt(c[4]), 0.01 + 2e-6 * L);
    rel(Math.sqrt(c[0]), L * ARCSEC);
    rel(Math.sqrt(c[8]), L * 2 * ARCSEC);
  });

  it('measures from the instrument position, not from the origin', () => {
    const o: [number, number, number] = [100, -200, 50];
    const c = block(instrumentCovariances(Float64Array.of(o[0] + 4000, o[1], o[2]), { ...tracker, position: o }), 0);
    rel(Math.sqrt(c[0]), 0.01 + 2e-6 * 4000);
    rel(Math.sqrt(c[4]), 4000 * ARCSEC);
  });

  it('has eigenvalues σ_d², (ρσ_h)², (dσ_v)² anywhere: their sum is the trace, their product the determinant', () => {
    const pts = Float64Array.from(paper.a.flat());
    const c = instrumentCovariances(pts, tracker);
    expect(c.length).toBe(9 * paper.a.length);
    paper.a.forEach(([x, y, z], i) => {
      const m = block(c, i);
      const d = Math.hypot(x, y, z);
      const rho = Math.hypot(x, y);
      const ev = [(0.01 + 2e-6 * d) ** 2, (rho * ARCSEC) ** 2, (d * 2 * ARCSEC) ** 2];
      rel(m[0] + m[4] + m[8], ev[0] + ev[1] + ev[2], 1e-10);
      const det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
      rel(det, ev[0] * ev[1] * ev[2], 1e-6);
      expect(positiveDefinite(m)).toBe(true);
      [[1, 3], [2, 6], [5, 7]].forEach(([j, k]) => expect(Math.abs(m[j] - m[k])).toBeLessThanOrEqual(1e-15 * (m[0] + m[4] + m[8])));
    });
  });

  it('weights an adjustment: tracker σ in both frames give a finite, tested result', () => {
    const a = Float64Array.from(paper.a.flat());
    const b = Float64Array.from(paper.b.flat());
    const r = adjust(a, b, { covA: instrumentCovariances(a, tracker), covB: instrumentCovariances(b, { ...tracker, frame: 'B' }) });
    expect(r.global.tested).toBe(true);
    expect(Number.isFinite(r.omega) && r.omega > 0).toBe(true);
    expect(r.tests.w.length).toBe(3 * paper.a.length);
  });
});

describe('bad models, refused by field', () => {
  const one = Float64Array.of(1000, 0, 0);
  it.each([
    ['a negative distance term', { distanceA: -0.01 }, 'distance_a'],
    ['a NaN proportional term', { distanceB: NaN }, 'distance_b'],
    ['both distance terms 0', { distanceA: 0, distanceB: 0 }, 'distance_a'],
    ['a zero horizontal angle σ', { angleH: 0 }, 'angle_h'],
    ['an infinite vertical angle σ', { angleV: Infinity }, 'angle_v'],
    ['a NaN position', { position: [0, NaN, 0] }, 'position'],
  ] as [string, Partial<InstrumentModel>, string][])('%s → invalid_instrument %s', (_, change, field) => {
    const e = failure(() => instrumentCovariances(one, { ...tracker, ...change }));
    expect(e.code).toBe('invalid_instrument');
    expect(e.details).toMatchObject({ field, frame: 'A' });
    expect(e.message).not.toMatch(/\{\w+/);
  });

  it('names the frame, and the point at the instrument or straight above it', () => {
    expect(failure(() => instrumentCovariances(one, { ...tracker, angleH: -1, frame: 'B' })).details).toMatchObject({ frame: 'B' });
    expect(failure(() => instrumentCovariances(Float64Array.of(1, 2, 3, 0, 0, 0), tracker))).toMatchObject({ code: 'point_at_instrument', details: { point: 1 } });
    expect(failure(() => instrumentCovariances(Float64Array.of(0, 0, 2000), tracker))).toMatchObject({ code: 'point_at_zenith', details: { point: 0 } });
  });

  it('refuses coordinates that are not x, y, z triples, or not finite', () => {
    expect(failure(() => instrumentCovariances(Float64Array.of(1, 2), tracker)).code).toBe('shape');
    expect(failure(() => instrumentCovariances(Float64Array.of(1, NaN, 3), tracker)).code).toBe('non_finite');
  });
});
