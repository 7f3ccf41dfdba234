// Method comparison and the scale-bar check on the paper's points: external results that give
// no common point, and methods that give no bar lengths, say why.
import { describe, expect, it } from 'vitest';
import paper from '../src/example/wang2014.json';
import { parseBars } from '../src/lib/bars';
import { compareMethods } from '../src/lib/compare';
import { pack, packedHead } from '../src/lib/packed';
import { pairPoints, type Pairing } from '../src/lib/pairing';
import { parsePoints } from '../src/lib/parse';
import { checkBars } from '../src/lib/scale-bars';
import { applyTransform } from '../src/lib/solver';

const list = (pts: number[][], ids: string[] = paper.ids) => parsePoints(pts.map((p, i) => [ids[i], ...p].join(',')).join('\n'));
const a = list(paper.a);
const b = list(paper.b);
const pairing = pairPoints(a, b);
const weights = Array.from({ length: pairing.count }, () => 1);

describe('external results', () => {
  it('names the situation when none of the IDs matches a common point', () => {
    const ext = { name: 'SA', list: list(paper.a, paper.ids.map((id) => `Q${id}`)) };
    const m = compareMethods(a, b, pairing, { weights, externals: [ext] }).methods[2];
    expect(m.stats).toBeNull();
    expect(m.error).toMatchObject({ code: 'external_no_match', details: { name: 'SA', count: 9, ids: 'Q1, Q2, Q3, …' } });
    expect(m.error?.message).toBe('external result "SA": none of its 9 IDs match a common point; first IDs: Q1, Q2, Q3, …');
  });

  it('says so when an external result without IDs is shorter than every common row of B', () => {
    // The common points from the sixth on (B rows 5…8, past the external result's two rows).
    const ids = packedHead(pairing.ids, pairing.count).slice(5);
    const late: Pairing = { ...pairing, count: ids.length, ids: pack(ids), a: pairing.a.slice(5), b: pairing.b.slice(5) };
    const ext = { name: 'SA', list: parsePoints(paper.a.slice(0, 2).map((p) => p.join(' ')).join('\n')) };
    const m = compareMethods(a, b, late, { weights: Array.from({ length: late.count }, () => 1), externals: [ext] }).methods[2];
    expect(m.error).toMatchObject({ code: 'external_no_rows', details: { name: 'SA', count: 2 } });
    expect(m.error?.message).toMatch(/^external result "SA" has 2 rows and no point ID/);
  });

  it('says so when the matching points are all out of the fit', () => {
    const ext = { name: 'SA', list: list(paper.a.slice(0, 2)) };
    const w = weights.map((_: number, i: number) => (i < 2 ? 0 : 1));
    expect(compareMethods(a, b, pairing, { weights: w, externals: [ext] }).methods[2].error?.code).toBe('external_none_in_fit');
  });

  it('still scores an external result that gives some of the points', () => {
    const ext = { name: 'SA', list: list(paper.a.slice(0, 5)) };
    const m = compareMethods(a, b, pairing, { weights, externals: [ext] }).methods[2];
    expect(m).toMatchObject({ error: null, missing: paper.ids.slice(5), stats: { count: 5, meanError: 0 } });
  });
});

describe('the scale-bar check', () => {
  const bars = parseBars('bar1-a,0,0,0\nbar1-b,1000,0,0\nbar2-a,0,0,0\nbar2-b,0,1000.02,0');
  const comparison = compareMethods(a, b, pairing, { weights, externals: [] });

  it("gives each method's largest |error| and its ratio to the stated uncertainty", () => {
    const check = checkBars(bars, 1000, 0.01, comparison.methods, []);
    expect(check.raw.maxAbsError).toBeCloseTo(0.02, 9);
    expect(check.raw.uncertaintyRatio).toBeCloseTo(2, 6);
    for (const m of check.methods) {
      const worst = Math.max(...Array.from(m.errors, Math.abs));
      expect(m.maxAbsError).toBe(worst);
      expect(m.uncertaintyRatio).toBe(worst / 0.01);
      expect(m.reason).toBeNull();
    }
    // The similarity fit scales the bars by S: the error is about S − 1 times the length.
    const s = comparison.methods[0].transform?.scale as number;
    expect(check.methods[0].maxAbsError).toBeCloseTo(Math.abs(1000.02 * s - 1000), 6);
  });

  it('gives a NaN ratio without an uncertainty', () => {
    for (const u of [NaN, 0, -1, Infinity]) expect(checkBars(bars, 1000, u, comparison.methods, []).methods[0].uncertaintyRatio).toBeNaN();
  });

  it('names the bar ends an external result lacks', () => {
    const t = comparison.methods[0].transform!;
    const ends = applyTransform(t, Float64Array.from([0, 0, 0, 1000, 0, 0]));
    const ext = { name: 'SA', list: parsePoints(`${paper.ids.map((id, i) => [id, ...paper.a[i]].join(',')).join('\n')}\nbar1-a,${Array.from(ends.subarray(0, 3)).join(',')}\nbar1-b,${Array.from(ends.subarray(3)).join(',')}`) };
    const c = compareMethods(a, b, pairing, { weights, externals: [ext] });
    const m = checkBars(bars, 1000, 0.01, c.methods, [ext]).methods[2];
    expect(m.lengths[0]).toBeCloseTo(1000 * t.scale, 6);
    expect(m.lengths[1]).toBeNaN();
    expect(m.reason).toMatchObject({ code: 'bar_ends_missing', details: { name: 'SA', count: 2, ids: 'bar2-a, bar2-b' } });
    expect(m.reason?.message).toBe('external result "SA" lacks 2 bar ends bar2-a, bar2-b');
  });

  it('says why one-row bars give an external result no lengths', () => {
    const rowBars = parseBars('0,0,0,1000,0,0');
    const ext = { name: 'SA', list: a };
    const c = compareMethods(a, b, pairing, { weights, externals: [ext] });
    const m = checkBars(rowBars, 1000, NaN, c.methods, [ext]).methods[2];
    expect(m.maxAbsError).toBeNaN();
    expect(m.reason?.code).toBe('bar_ends_unnamed');
  });

  it("carries a failed method's error as the reason", () => {
    const c = compareMethods(a, b, pairing, { weights: weights.map((_: number, i: number) => (i < 7 ? 0 : 1)), externals: [] });
    const m = checkBars(bars, 1000, NaN, c.methods, []).methods[0];
    expect(m.reason?.code).toBe('too_few_used_points');
    expect(m.maxError).toBeNaN();
  });
});
