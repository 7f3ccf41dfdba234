// The chart's reductions: per-column extremes against a brute-force second method, the k worst
// against a full sort, and the sample's determinism and spread.
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { columnOf, columnRange, drawnPoints, evenSample, minMaxColumns, worstK } from '../src/engine/decimate';

/** Values with NaN and ±∞ among them, which never count. */
const series = fc.array(fc.oneof({ weight: 8, arbitrary: fc.double({ noNaN: true, noDefaultInfinity: true, min: -1e9, max: 1e9 }) }, { weight: 1, arbitrary: fc.constantFrom(NaN, Infinity, -Infinity) }), { minLength: 0, maxLength: 400 });

describe('columns', () => {
  it('cover every index once, in order, in equal runs', () => {
    fc.assert(
      fc.property(fc.integer({ min: 1, max: 5000 }), fc.integer({ min: 1, max: 700 }), (n, cols) => {
        let next = 0;
        for (let c = 0; c < cols; c++) {
          const [s, e] = columnRange(c, n, cols);
          expect(s).toBe(next);
          let inside = true;
          for (let i = s; i < e; i++) inside &&= columnOf(i, n, cols) === c;
          expect(inside).toBe(true);
          expect(e - s).toBeLessThanOrEqual(Math.ceil(n / cols));
          next = e;
        }
        expect(next).toBe(n);
      }),
    );
  });
});

describe('minMaxColumns', () => {
  it('keeps the extremes of each column exactly (brute force per column as the second method)', () => {
    fc.assert(
      fc.property(series, fc.integer({ min: 1, max: 64 }), fc.option(fc.uint8Array({ minLength: 400, maxLength: 400 })), fc.integer({ min: 0, max: 7 }), (list, cols, maskOrNull, b) => {
        const values = Float64Array.from(list);
        const bit = 1 << b;
        const mask = maskOrNull ? maskOrNull.subarray(0, values.length) : null;
        const got = minMaxColumns(values, cols, mask, bit);
        const n = values.length;
        for (let c = 0; c < cols; c++) {
          // The second method: which values belong to column c, from its index range.
          const [s, e] = n === 0 ? [0, 0] : columnRange(c, n, cols);
          const members: number[] = [];
          for (let i = s; i < e; i++) if (Number.isFinite(values[i]) && (!mask || mask[i] & bit)) members.push(values[i]);
          if (members.length === 0) {
            expect(got.min[c]).toBeNaN();
            expect(got.max[c]).toBeNaN();
          } else {
            // == rather than Object.is: −0 and 0 are the same extreme.
            expect(got.min[c] === Math.min(...members)).toBe(true);
            expect(got.max[c] === Math.max(...members)).toBe(true);
            // The extremes are values of the series, bit for bit.
            expect(members).toContain(got.min[c]);
            expect(members).toContain(got.max[c]);
          }
        }
      }),
    );
  });

  it('the extremes of all columns are the extremes of the series', () => {
    fc.assert(
      fc.property(fc.array(fc.double({ noNaN: true, noDefaultInfinity: true }), { minLength: 1, maxLength: 2000 }), fc.integer({ min: 1, max: 720 }), (list, cols) => {
        const got = minMaxColumns(Float64Array.from(list), cols);
        const finite = (a: Float64Array) => Array.from(a).filter((v) => !Number.isNaN(v));
        expect(Math.min(...finite(got.min)) === Math.min(...list)).toBe(true);
        expect(Math.max(...finite(got.max)) === Math.max(...list)).toBe(true);
      }),
    );
  });

  it('a million points in a few milliseconds, without per-point objects', () => {
    const n = 1_000_000;
    const v = Float64Array.from({ length: n }, (_, i) => Math.sin(i) * (i === 777_777 ? 50 : 1));
    const t0 = performance.now();
    const { max } = minMaxColumns(v, 650);
    const ms = performance.now() - t0;
    expect(max[columnOf(777_777, n, 650)]).toBe(v[777_777]);
    expect(ms).toBeLessThan(500); // generous: a shared CI machine; it takes ~5 ms
  });
});

describe('worstK', () => {
  it('equals the first k of a full sort by |value| (ties by index), masked', () => {
    fc.assert(
      fc.property(series, fc.integer({ min: 0, max: 50 }), fc.option(fc.uint8Array({ minLength: 400, maxLength: 400 })), fc.boolean(), (list, k, maskOrNull, abs) => {
        const values = Float64Array.from(list);
        const mask = maskOrNull ? maskOrNull.subarray(0, values.length) : null;
        const key = (i: number) => (abs ? Math.abs(values[i]) : values[i]);
        const expected = values.length === 0 ? [] : [...values.keys()]
          .filter((i) => Number.isFinite(values[i]) && (!mask || mask[i] & 1))
          .sort((p, q) => key(q) - key(p) || p - q)
          .slice(0, k);
        expect(Array.from(worstK(values, k, mask, 1, abs))).toEqual(expected);
      }),
    );
  });

  it('finds planted outliers among a million', () => {
    const v = new Float64Array(1_000_000).fill(1);
    v[10] = -9;
    v[999_999] = 8;
    v[500_000] = 7;
    expect(Array.from(worstK(v, 3))).toEqual([10, 999_999, 500_000]);
  });
});

describe('evenSample and drawnPoints', () => {
  it('the sample is deterministic, ascending, unique, in range and evenly spread', () => {
    fc.assert(
      fc.property(fc.integer({ min: 0, max: 100_000 }), fc.integer({ min: 0, max: 3000 }), (n, count) => {
        const s = evenSample(n, count);
        expect(Array.from(evenSample(n, count))).toEqual(Array.from(s));
        expect(s.length).toBe(Math.min(n, count));
        let ascending = true;
        for (let j = 1; j < s.length; j++) ascending &&= s[j] > s[j - 1];
        expect(ascending).toBe(true);
        if (s.length) expect(s[s.length - 1]).toBeLessThan(n);
        // Evenly spread: consecutive picks n / count apart (rounded either way), the first and
        // last half a step from the ends.
        let spread = true;
        const step = n / count;
        if (count < n && count > 0) {
          for (let j = 1; j < s.length; j++) spread &&= s[j] - s[j - 1] >= Math.floor(step) && s[j] - s[j - 1] <= Math.ceil(step);
          spread &&= s[0] <= step / 2 && n - 1 - s[s.length - 1] <= step / 2;
        }
        expect(spread).toBe(true);
      }),
    );
  });

  it('draws the given points always, fills the budget with the sample, and is deterministic', () => {
    fc.assert(
      fc.property(fc.integer({ min: 1, max: 20_000 }), fc.integer({ min: 1, max: 2000 }), fc.array(fc.nat(), { maxLength: 50 }), (n, budget, raw) => {
        const always = raw.map((i) => i % n);
        const drawn = drawnPoints(n, always, budget);
        expect(Array.from(drawnPoints(n, always, budget))).toEqual(Array.from(drawn));
        const set = new Set(drawn);
        for (const i of always) expect(set.has(i)).toBe(true);
        expect(set.size).toBe(drawn.length);
        let ascending = true;
        for (let j = 1; j < drawn.length; j++) ascending &&= drawn[j] > drawn[j - 1];
        expect(ascending).toBe(true);
        const distinct = new Set(always).size;
        expect(drawn.length).toBeLessThanOrEqual(Math.max(budget, distinct));
        if (budget >= n) expect(drawn.length).toBe(n);
        else expect(drawn.length).toBeGreaterThanOrEqual(Math.min(n, Math.max(budget - distinct, distinct)));
      }),
    );
  });
});
