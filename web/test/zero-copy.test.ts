// The zero-copy facade (PointBuffer, fitBuffers) and the chunked leave-one-out against the
// copying fit(), bit for bit, on the paper's example and the golden cases; and its errors.
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import paper from '../src/example/wang2014.json';
import { ProcrustesError } from '../src/lib/errors';
import { duplicateWarnings, fit, fitBuffers, leaveOneOut, PointBuffer } from '../src/lib/solver';
import type { FitReport, Model } from '../src/lib/types';
import { wasmMemory } from '../src/lib/wasm';
import { failure } from './helpers';

interface Case {
  name: string;
  a: number[][];
  b: number[][];
  weights?: number[] | null;
  model?: { kind: string; scale?: number };
}

const dir = join(__dirname, '../../tests/golden');
const golden: Case[] = readdirSync(dir)
  .filter((f) => f.endsWith('.json'))
  .map((f) => JSON.parse(readFileSync(join(dir, f), 'utf8')) as Case);
const cases: Case[] = [paper as Case, ...golden];

const modelOf = (c: Case): Model =>
  c.model?.kind === 'fixed_scale' ? { kind: 'fixed_scale', scale: c.model.scale! } : { kind: (c.model?.kind ?? 'similarity') as 'similarity' | 'rigid' };

/** The same number, NaN included, and +0 told from −0. */
const bits = (x: number) => (Number.isNaN(x) ? 'NaN' : Object.is(x, -0) ? '-0' : x);
const same = (got: ArrayLike<number>, want: ArrayLike<number>) => expect(Array.from(got, bits)).toEqual(Array.from(want, bits));

/** Every field compared bit for bit (typed arrays as lists, so views and copies compare alike). */
function expectSameReport(got: FitReport, want: FitReport) {
  const plain = (r: FitReport) =>
    JSON.parse(
      JSON.stringify({ ...r, inFitFlags: undefined }, (_, v: unknown) =>
        v instanceof Float64Array ? Array.from(v, bits) : typeof v === 'number' ? bits(v) : v,
      ),
    ) as unknown;
  expect(Object.keys(got).filter((k) => k !== 'inFitFlags')).toEqual(Object.keys(want));
  expect(plain(got)).toEqual(plain(want));
  same(got.transformed, want.transformed);
  same(got.residuals, want.residuals);
  same(got.distances, want.distances);
}

function chunkedLeaveOneOut(c: Case, chunk: number): { loo: Float64Array; dups: ReturnType<typeof duplicateWarnings> } {
  const a = Float64Array.from(c.a.flat());
  const b = Float64Array.from(c.b.flat());
  const buf = PointBuffer.from(a, b, c.weights ?? undefined);
  const h = fitBuffers(buf, { model: modelOf(c), diagnosticsLimit: 0 });
  try {
    expect(h.report.leaveOneOut).toBeNull();
    expect(h.report.warnings.map((w) => w.code)).toContain('diagnostics_skipped');
    const n = a.length / 3;
    const loo = new Float64Array(n);
    for (let s = 0; s < n; s += chunk) loo.set(leaveOneOut(h, s, Math.min(n, s + chunk)), s);
    return { loo, dups: duplicateWarnings(h) };
  } finally {
    h.free();
    buf.free();
  }
}

describe('fitBuffers equals fit bit for bit', () => {
  it('has the paper and the golden cases', () => expect(cases.length).toBeGreaterThanOrEqual(7));

  for (const c of cases) {
    it(c.name, () => {
      const a = Float64Array.from(c.a.flat());
      const b = Float64Array.from(c.b.flat());
      const options = { model: modelOf(c), weights: c.weights ?? undefined };
      const want = fit(a, b, options);
      for (const copy of [false, true]) {
        const buf = PointBuffer.from(a, b, c.weights ?? undefined);
        const h = fitBuffers(buf, { model: options.model, copy });
        try {
          expectSameReport(h.report, want);
          expect(h.report.inFit).toEqual(want.inFit);
          same(h.report.inFitFlags!, want.inFit.map(Number));
        } finally {
          h.free();
          buf.free();
        }
      }
    });

    it(`${c.name}: chunked leave-one-out and the duplicate check equal the fit's diagnostics`, () => {
      const a = Float64Array.from(c.a.flat());
      const b = Float64Array.from(c.b.flat());
      const want = fit(a, b, { model: modelOf(c), weights: c.weights ?? undefined });
      const wantDups = want.warnings.filter((w) => w.code === 'duplicate_point');
      for (const chunk of [1, 4, 1000]) {
        const { loo, dups } = chunkedLeaveOneOut(c, chunk);
        same(loo, want.leaveOneOut!);
        expect(dups).toEqual(wantDups);
      }
    });
  }

  it('finds repeated points above the limit the fit keeps', () => {
    // 20 000 points, beyond fit's default diagnostics limit; rows 7 and 19 000 repeat in B.
    const n = 20_000;
    const b = new Float64Array(3 * n);
    for (let i = 0; i < n; i++) b.set([1000 * Math.sin(i * 0.61), 800 * Math.cos(i * 0.37), 300 * Math.sin(i * 0.13) + i * 1e-3], 3 * i);
    b.copyWithin(3 * 19_000, 3 * 7, 3 * 8);
    const a = b.map((x, k) => x + (k % 3) * 10);
    const buf = PointBuffer.from(a, b);
    const h = fitBuffers(buf, { diagnosticsLimit: 0 });
    try {
      expect(duplicateWarnings(h).map((w) => [w.code, w.frame, w.first, w.second])).toEqual([
        ['duplicate_point', 'B', 7, 19_000],
        ['duplicate_point', 'A', 7, 19_000],
      ]);
      // The same as the copying fit with its diagnostics on.
      const want = fit(a, b, { diagnosticsLimit: n });
      same(leaveOneOut(h, 0, n), want.leaveOneOut!);
    } finally {
      h.free();
      buf.free();
    }
  });

  it('refits after a weight is written through the view (untick)', () => {
    const a = Float64Array.from(paper.a.flat());
    const b = Float64Array.from(paper.b.flat());
    const w = new Float64Array(9).fill(1);
    const buf = PointBuffer.from(a, b, w);
    try {
      buf.weights()![3] = 0;
      w[3] = 0;
      const h = fitBuffers(buf);
      expectSameReport(h.report, fit(a, b, { weights: w }));
      expect(h.report.inFit[3]).toBe(false);
      h.free();
    } finally {
      buf.free();
    }
  });

  it('views read the wasm memory; copies survive the handle', () => {
    const buf = PointBuffer.from(Float64Array.from(paper.a.flat()), Float64Array.from(paper.b.flat()));
    const view = fitBuffers(buf);
    const copy = fitBuffers(buf, { copy: true });
    expect(view.report.residuals.buffer).toBe(wasmMemory().buffer);
    expect(copy.report.residuals.buffer).not.toBe(wasmMemory().buffer);
    const kept = Array.from(copy.report.residuals);
    view.free();
    copy.free();
    buf.free();
    expect(Array.from(copy.report.residuals)).toEqual(kept);
  });
});

describe('bad input is a clear error, never a panic', () => {
  const a = Float64Array.from(paper.a.flat());
  const b = Float64Array.from(paper.b.flat());

  it('lengths', () => {
    expect(failure(() => PointBuffer.from(a.subarray(0, 26), b)).code).toBe('shape');
    expect(failure(() => PointBuffer.from(a, b.subarray(0, 24))).details).toEqual({ a: 9, b: 8 });
    expect(failure(() => PointBuffer.from(a, b, [1, 1])).code).toBe('weight_count_mismatch');
    expect(failure(() => PointBuffer.from(a, b, [1, 1, 1, 1, -1, 1, 1, 1, 1])).details).toEqual({ point: 4, weight: -1 });
    expect(failure(() => new PointBuffer(-1)).code).toBe('invalid_point_count');
    expect(failure(() => new PointBuffer(2.5)).code).toBe('invalid_point_count');
    const two = PointBuffer.from(a.subarray(0, 6), b.subarray(0, 6));
    expect(failure(() => fitBuffers(two)).code).toBe('too_few_points');
    two.free();
  });

  it('NaN coordinates and weights name the point', () => {
    const buf = PointBuffer.from(a, b, new Float64Array(9).fill(1));
    try {
      buf.b()[3 * 5 + 1] = Number.NaN;
      expect(failure(() => fitBuffers(buf)).details).toEqual({ frame: 'B', point: 5, axis: 'y' });
      buf.b()[3 * 5 + 1] = b[3 * 5 + 1];
      buf.weights()![2] = Number.NaN;
      const e = failure(() => fitBuffers(buf));
      expect(e.code).toBe('invalid_weight');
      expect(e.details.point).toBe(2);
      buf.weights()![2] = 1;
      expect(failure(() => fitBuffers(buf, { diagnosticsLimit: -1 })).code).toBe('invalid_diagnostics_limit');
      expect(failure(() => fitBuffers(buf, { model: { kind: 'fixed_scale', scale: Number.NaN } })).code).toBe('invalid_scale');
      // The buffer still fits once the values are mended.
      const h = fitBuffers(buf);
      expect(h.report.used.count).toBe(9);
      h.free();
    } finally {
      buf.free();
    }
  });

  it('chunk ranges out of bounds', () => {
    const buf = PointBuffer.from(a, b);
    const h = fitBuffers(buf, { diagnosticsLimit: 0 });
    try {
      for (const [s, e] of [[-1, 2], [0, 10], [5, 4], [0.5, 3], [Number.NaN, 3], [9, 10]]) {
        expect(() => leaveOneOut(h, s, e)).toThrow(RangeError);
      }
      expect(leaveOneOut(h, 9, 9)).toHaveLength(0);
      expect(leaveOneOut(h, 0, 9)).toHaveLength(9);
    } finally {
      h.free();
      buf.free();
    }
  });

  it('a fit refuses the leave-one-out of other points', () => {
    const buf = PointBuffer.from(a, b);
    const other = PointBuffer.from(a, b);
    const h = fitBuffers(buf, { diagnosticsLimit: 0 });
    try {
      const stranger = Object.assign(Object.create(Object.getPrototypeOf(h) as object) as typeof h, { ...h, buffer: other });
      expect(() => leaveOneOut(stranger, 0, 3)).toThrow(/not the ones this fit was made from/);
      expect(() => duplicateWarnings(stranger)).toThrow(ProcrustesError);
    } finally {
      h.free();
      buf.free();
      other.free();
    }
  });
});
