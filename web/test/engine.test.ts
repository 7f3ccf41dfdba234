// The engine (state → result) on the real wasm: the paper's figures against the independent fit
// in tests/golden/wang2014.json, option fields, stage caches, externals, bars and other points.
import { describe, expect, it } from 'vitest';
import paper from '../src/example/wang2014.json';
import { exampleState } from '../src/app/example';
import { createEngine, modelOf, type Result, type Solved } from '../src/engine/pipeline';
import { translator } from '../src/i18n/i18n';
import { applyTransform } from '../src/lib/solver';
import { emptyState, type AppState, emptyUncertainty } from '../src/state/state';

const um = 1000;
const example = (): AppState => exampleState(translator('en'));
const VENDOR = translator('en')('example.vendor');
const round1 = (v: number) => Math.round(v * 10) / 10;

function solvedOf(r: Result): Solved {
  if (!r.fit?.ok) throw new Error(`no fit: ${JSON.stringify(r.fit)}`);
  return r.fit.value;
}

describe('the paper\'s example (Wang et al. 2014)', () => {
  const r = createEngine()(example());
  const s = solvedOf(r);
  const ind = paper.independent;

  it('fits S, R and T of the independent fit', () => {
    const t = s.report.transform;
    expect(Math.abs(t.scale - ind.scale)).toBeLessThan(1e-12);
    // The paper prints S to 15 digits.
    expect(Math.abs(t.scale - paper.paper.scale)).toBeLessThan(1e-13);
    t.translation.forEach((v, i) => expect(Math.abs(v - ind.translation[i])).toBeLessThan(1e-6));
    t.rotation.forEach((v, i) => expect(Math.abs(v - ind.rotation[Math.floor(i / 3)][i % 3])).toBeLessThan(1e-11));
    t.cardanDegrees.forEach((v, i) => expect(Math.abs(v - ind.cardan_deg[i])).toBeLessThan(1e-7));
  });

  it('gives M = 17.1 µm and the maxima 24.5, 42.5, 32.8 µm, rows in µm', () => {
    expect(s.rows).toHaveLength(9);
    expect(s.residualFactor).toBe(1000);
    expect(round1(s.report.used.meanError * um)).toBe(paper.paper.mean_error_um.similarity);
    expect(s.report.used.maxAbs.map((v) => round1(v * um))).toEqual(paper.paper.max_abs_um.similarity);
    s.report.used.maxAbs.forEach((v, i) => expect(Math.abs(v * um - ind.max_abs_um.similarity[i])).toBeLessThan(0.006));
    // Point 8's dy is the 42.5 µm maximum; the rows are in µm.
    expect(round1(Math.abs(s.rows[7].dy))).toBe(42.5);
    expect(s.rows.map((q) => q.id)).toEqual(paper.ids);
    // Each point predicted from the other eight is further off than when it is in the fit.
    expect(s.rows.every((q) => Number.isFinite(q.loo) && q.loo >= q.d)).toBe(true);
    expect(s.rows.every((q) => q.inFit)).toBe(true);
    const largest = Math.max(...s.rows.map((q) => q.d));
    expect(s.rows[s.worst].d).toBe(largest);
  });

  it('compares the three methods as the paper does: rigid M 28.7, Table 3 M 25.0 with maxima 52.6, 71.9, 29.9', () => {
    const cmp = r.comparison!;
    expect(cmp.methods.map((m) => m.kind)).toEqual(['similarity', 'rigid', 'external']);
    expect(cmp.methods[2].name).toBe(VENDOR);
    expect(cmp.methods.map((m) => round1(m.stats!.meanError * um))).toEqual([17.1, 28.7, 25.0]);
    expect(Math.abs(cmp.methods[1].stats!.meanError * um - ind.mean_error_um.rigid)).toBeLessThan(0.001);
    expect(Math.abs(cmp.methods[2].stats!.meanError * um - ind.mean_error_um.vendor)).toBeLessThan(0.001);
    expect(cmp.methods[2].stats!.maxAbs.map((v) => round1(v * um))).toEqual(paper.paper.max_abs_um.vendor);
    expect(cmp.methods[0].stats!.maxAbs.map((v) => round1(v * um))).toEqual(paper.paper.max_abs_um.similarity);
    expect(cmp.best.meanError).toEqual([0]);
    expect(cmp.best.maxZ).toEqual([2]);
    // The comparison reuses the main fit rather than fitting again.
    expect(cmp.methods[0].residuals).toBe(s.report.residuals);
  });

  it('the rigid model alone gives M 28.7 µm and scale 1', () => {
    const rigid = solvedOf(createEngine()({ ...example(), model: 'rigid' }));
    expect(rigid.report.transform.scale).toBe(1);
    expect(Math.abs(rigid.report.used.meanError * um - ind.mean_error_um.rigid)).toBeLessThan(0.001);
  });

  it('reads the coordinates in the input unit: the same numbers in metres give residuals 1000 times larger in µm', () => {
    const m = solvedOf(createEngine()({ ...example(), inputUnit: 'm' }));
    expect(m.residualFactor).toBe(1e6);
    expect(m.rows[7].dy).toBeCloseTo(s.rows[7].dy * 1000, 6);
    const mm = solvedOf(createEngine()({ ...example(), residualUnit: 'mm' }));
    expect(mm.rows[7].dy).toBeCloseTo(s.rows[7].dy / 1000, 12);
  });
});

describe('excluding points', () => {
  it('refits without the point but still reports it, with its leave-one-out residual', () => {
    const engine = createEngine();
    const full = solvedOf(engine(example()));
    const out = solvedOf(engine({ ...example(), excluded: ['8'] }));
    expect(out.report.used.count).toBe(8);
    expect(out.report.all.count).toBe(9);
    expect(out.rows[7].inFit).toBe(false);
    expect(out.rows.filter((q) => q.inFit)).toHaveLength(8);
    expect(out.rows[7].d).toBeCloseTo(full.rows[7].loo, 9);
    expect(out.report.used.meanError).toBeLessThan(full.report.used.meanError);
  });

  it('ignores IDs that are not common points', () => {
    const a = solvedOf(createEngine()({ ...example(), excluded: ['nope'] }));
    expect(a.report.used.count).toBe(9);
  });

  it('every point excluded: a fit failure, but still the pairing so the table can list the points', () => {
    const r = createEngine()({ ...example(), excluded: [...paper.ids] });
    expect(r.fit).toEqual({ ok: false, error: { code: 'all_weights_zero', details: {} } });
    expect(r.pairing?.ok).toBe(true);
    if (r.pairing?.ok) expect(r.pairing.value.pairs.map((p) => p.id)).toEqual(paper.ids);
    expect(r.comparison).toBeNull();
    expect(r.others).toBeNull();
  });

  it('too few points left: the code names it', () => {
    const r = createEngine()({ ...example(), excluded: paper.ids.slice(0, 7) });
    expect(r.fit?.ok === false && r.fit.error.code).toBe('too_few_used_points');
  });
});

describe('fixed scale', () => {
  const fixed = (fixedScale: string, fixedScaleUnit: 'ppm' | 'factor' = 'ppm') => ({ model: 'fixed_scale' as const, fixedScale, fixedScaleUnit });

  it('reads ppm and factors', () => {
    expect(modelOf(fixed('12.5'))).toEqual({ ok: true, value: { kind: 'fixed_scale', scale: 1.0000125 } });
    expect(modelOf(fixed('0.99', 'factor'))).toEqual({ ok: true, value: { kind: 'fixed_scale', scale: 0.99 } });
    expect(modelOf(fixed('0'))).toEqual({ ok: true, value: { kind: 'fixed_scale', scale: 1 } });
    expect(modelOf(fixed(' -8.5 '))).toEqual({ ok: true, value: { kind: 'fixed_scale', scale: 1 - 8.5e-6 } });
    expect(modelOf(fixed('1,5'))).toEqual({ ok: true, value: { kind: 'fixed_scale', scale: 1.0000015 } });
    expect(modelOf({ model: 'similarity', fixedScale: 'garbage', fixedScaleUnit: 'ppm' })).toEqual({ ok: true, value: { kind: 'similarity' } });
  });

  it.each<[string, 'ppm' | 'factor', string]>([
    ['1,500', 'ppm', 'value_ambiguous'],
    ['0x1F', 'ppm', 'value_hex_number'],
    ['0', 'factor', 'field_range'],
    ['-0.5', 'factor', 'field_range'],
    ['-1000000', 'ppm', 'field_range'],
    ['-2e6', 'ppm', 'field_range'],
    ['', 'ppm', 'field_empty'],
    ['   ', 'factor', 'field_empty'],
    ['abc', 'ppm', 'value_not_a_number'],
    ['1e400', 'ppm', 'value_range'],
  ])('refuses %j %s with %s, as a field error and as the fit', (text, unit, code) => {
    const m = modelOf(fixed(text, unit));
    expect(m.ok === false && m.error.code).toBe(code);
    const r = createEngine()({ ...example(), ...fixed(text, unit) });
    expect(r.fields.fixedScale?.code).toBe(code);
    expect(r.fit?.ok === false && r.fit.error.code).toBe(code);
    expect(r.pairing?.ok).toBe(true);
  });

  it('a fixed-scale error shows only with the fixed-scale model', () => {
    expect(createEngine()({ ...example(), fixedScale: '0x1F' }).fields.fixedScale).toBeNull();
  });

  it('the fixed-scale fit has that scale, and the comparison adds it', () => {
    const r = createEngine()({ ...example(), ...fixed(String((paper.independent.scale - 1) * 1e6)) });
    const s = solvedOf(r);
    expect(s.report.transform.scale).toBeCloseTo(paper.independent.scale, 14);
    // At the free fit's own scale, the fixed-scale fit is the free fit.
    expect(s.report.used.meanError * um).toBeCloseTo(17.1, 1);
    expect(r.comparison!.methods.map((m) => m.kind)).toEqual(['similarity', 'rigid', 'fixed_scale', 'external']);
  });
});

describe('tolerance', () => {
  it.each([
    ['-5', 'field_range'],
    ['abc', 'value_not_a_number'],
    ['0x10', 'value_hex_number'],
  ])('refuses %j with %s and turns the highlight off', (text, code) => {
    const r = createEngine()({ ...example(), tolerance: { text, unit: 'µm' } });
    expect(r.fields.tolerance?.code).toBe(code);
    expect(r.tolerance).toBe(0);
    expect(solvedOf(r).rows.some((q) => q.overTolerance)).toBe(false);
  });

  it('empty or 0 is off, without an error', () => {
    for (const text of ['', '0']) {
      const r = createEngine()({ ...example(), tolerance: { text, unit: 'µm' } });
      expect(r.fields.tolerance).toBeNull();
      expect(r.tolerance).toBe(0);
    }
  });

  it('is converted into the residual unit', () => {
    const tol = (text: string, unit: AppState['residualUnit'], residualUnit: AppState['residualUnit']) =>
      createEngine()({ ...example(), residualUnit, tolerance: { text, unit } }).tolerance;
    expect(tol('50', 'µm', 'µm')).toBe(50);
    expect(tol('0.05', 'mm', 'µm')).toBeCloseTo(50, 12);
    expect(tol('50', 'µm', 'mm')).toBeCloseTo(0.05, 15);
    expect(tol('2', 'mil', 'µm')).toBeCloseTo(50.8, 12);
    expect(tol('1', 'in', 'mm')).toBeCloseTo(25.4, 12);
  });

  it('flags the rows whose |d| is above it: 40 µm flags only point 8 (dy 42.5 µm)', () => {
    const rows = solvedOf(createEngine()({ ...example(), tolerance: { text: '0.04', unit: 'mm' } })).rows;
    expect(rows.filter((q) => q.overTolerance).map((q) => q.id)).toEqual(['8']);
    expect(rows.every((q) => q.overTolerance === q.d > 40)).toBe(true);
  });
});

describe('stage caches', () => {
  it('an equal state gives the identical fit, pairing, parse and comparison objects', () => {
    const engine = createEngine();
    const r1 = engine(example());
    const r2 = engine(example());
    expect(r2.fit).toBe(r1.fit);
    expect(r2.pairing).toBe(r1.pairing);
    expect(r2.frames[0]).toBe(r1.frames[0]);
    expect(r2.frames[1]).toBe(r1.frames[1]);
    expect(r2.comparison).toBe(r1.comparison);
    expect(r2.externals[0]).toBe(r1.externals[0]);
  });

  it('sort, decimals and frame names keep the fit object', () => {
    const engine = createEngine();
    const base = example();
    const r1 = engine(base);
    expect(engine({ ...base, sort: { column: 'd', descending: true } }).fit).toBe(r1.fit);
    expect(engine({ ...base, decimals: 4 }).fit).toBe(r1.fit);
    expect(engine({ ...base, frames: [{ ...base.frames[0], name: 'renamed' }, base.frames[1]] }).fit).toBe(r1.fit);
  });

  it('a residual unit or tolerance change keeps the fit report, with new rows', () => {
    const engine = createEngine();
    const r1 = solvedOf(engine(example()));
    const r2 = solvedOf(engine({ ...example(), residualUnit: 'mm' }));
    expect(r2.report).toBe(r1.report);
    expect(r2.rows).not.toBe(r1.rows);
    const r3 = solvedOf(engine({ ...example(), tolerance: { text: '10', unit: 'µm' } }));
    expect(r3.report).toBe(r1.report);
  });

  it('changing the exclusions refits; the same exclusions in another order do not', () => {
    const engine = createEngine();
    const r1 = solvedOf(engine(example()));
    const r2 = solvedOf(engine({ ...example(), excluded: ['8', '2'] }));
    expect(r2.report).not.toBe(r1.report);
    expect(r2.report.used.count).toBe(7);
    expect(solvedOf(engine({ ...example(), excluded: ['2', '8'] })).report).toBe(r2.report);
  });

  it('changing one frame\'s text reparses only that frame', () => {
    const engine = createEngine();
    const base = example();
    const r1 = engine(base);
    const text = base.frames[1].text.replace('2062.2185', '2062.2186');
    const r2 = engine({ ...base, frames: [base.frames[0], { ...base.frames[1], text }] });
    expect(r2.frames[0]).toBe(r1.frames[0]);
    expect(r2.frames[1]).not.toBe(r1.frames[1]);
    expect(solvedOf(r2).report).not.toBe(solvedOf(r1).report);
    expect(r2.externals[0]).toBe(r1.externals[0]);
  });

  it('a changed and restored state gives the first results again', () => {
    const engine = createEngine();
    const r1 = engine(example());
    engine({ ...example(), model: 'rigid' });
    const r3 = engine(example());
    expect(r3.frames[0]).toBe(r1.frames[0]);
    expect(solvedOf(r3).report.used.meanError).toBe(solvedOf(r1).report.used.meanError);
  });
});

describe('inputs that give no fit', () => {
  it('empty panes give nulls, no failures', () => {
    const r = createEngine()(emptyState());
    expect(r.frames).toEqual([null, null]);
    expect(r.pairing).toBeNull();
    expect(r.fit).toBeNull();
    expect(r.fields).toEqual({ fixedScale: null, tolerance: null, barNominal: null, barUncertainty: null });
  });

  it('a frame that does not parse reports its code; the other frame still parses', () => {
    const base = example();
    const r = createEngine()({ ...base, frames: [base.frames[0], { name: '', text: 'P1,1,2,3\nP2,4,5\n', uncertainty: emptyUncertainty() }] });
    expect(r.frames[0]?.ok).toBe(true);
    expect(r.frames[1]?.ok === false && r.frames[1].error.code).toBe('columns');
    expect(r.pairing).toBeNull();
  });

  it('lists without a common ID give a pairing failure', () => {
    const r = createEngine()({ ...emptyState(), frames: [{ name: '', text: 'a,0,0,0\nb,1,0,0\nc,0,1,0\n', uncertainty: emptyUncertainty() }, { name: '', text: 'A,0,0,0\nB,1,0,0\nC,0,1,0\n', uncertainty: emptyUncertainty() }] });
    expect(r.pairing).toEqual({ ok: false, error: { code: 'no_common_points', details: { countA: 3, countB: 3, ignoringCase: 3 } } });
    expect(r.fit).toBeNull();
  });
});

describe('external results', () => {
  it('an unreadable one is reported in result.externals with its code and left out of the comparison', () => {
    const base = example();
    const r = createEngine()({ ...base, externals: [...base.externals, { name: 'junk', text: 'hello world' }] });
    expect(r.externals).toHaveLength(2);
    expect(r.externals[0]?.ok).toBe(true);
    expect(r.externals[1]).toEqual({ ok: false, error: { code: 'empty', details: {} } });
    expect(r.comparison!.methods.map((m) => m.name)).toEqual(['', '', VENDOR]);
  });

  it('an empty one is null', () => {
    const r = createEngine()({ ...example(), externals: [{ name: 'x', text: '  \n' }] });
    expect(r.externals).toEqual([null]);
    expect(r.comparison!.methods).toHaveLength(2);
  });

  it('one with none of the common IDs says so in its method', () => {
    const r = createEngine()({ ...example(), externals: [{ name: 'other job', text: 'Q1,0,0,0\nQ2,1,1,1\n' }] });
    const m = r.comparison!.methods[2];
    expect(m.stats).toBeNull();
    expect(m.error?.code).toBe('external_no_match');
    expect(m.error?.details).toMatchObject({ name: 'other job', count: 2, ids: 'Q1, Q2' });
  });

  it('one that lacks some points names them and is scored on the rest', () => {
    const rows = paper.paper.table3_vendor.slice(0, 7).map((p, i) => `${i + 1},${p.join(',')}`);
    const m = createEngine()({ ...example(), externals: [{ name: 'partial', text: rows.join('\n') }] }).comparison!.methods[2];
    expect(m.missing).toEqual(['8', '9']);
    expect(m.stats!.count).toBe(7);
  });
});

describe('scale-bar check', () => {
  it('reports synthetic bars of known length, raw and after each method', () => {
    const base = example();
    const s0 = solvedOf(createEngine()(base));
    // Bars built in B with lengths nominal + (−20, 0, +15) µm.
    const nominal = 1001.573;
    const offsets = [-0.02, 0, 0.015];
    const rows = offsets.map((d, i) => {
      const p = [100 * i, 200, -300];
      const len = nominal + d;
      return [...p, p[0] + len * 0.6, p[1] + len * 0.8, p[2]].join(',');
    });
    const r = createEngine()({ ...base, bars: { text: rows.join('\n'), nominal: String(nominal), uncertainty: '0.005' } });
    if (!r.bars?.ok) throw new Error(JSON.stringify(r.bars));
    const check = r.bars.value;
    offsets.forEach((d, i) => expect(check.raw.errors[i]).toBeCloseTo(d, 9));
    expect(check.raw.range).toBeCloseTo(0.035, 9);
    expect(check.raw.maxAbsError).toBeCloseTo(0.02, 9);
    expect(check.raw.uncertaintyRatio).toBeCloseTo(4, 6);
    const scale = s0.report.transform.scale;
    offsets.forEach((d, i) => expect(check.methods[0].lengths[i]).toBeCloseTo((nominal + d) * scale, 9));
    // A rigid transform keeps every length.
    offsets.forEach((d, i) => expect(check.methods[1].lengths[i]).toBeCloseTo(nominal + d, 9));
    // Table 3 has no bar-end points, and one-row bars have no end IDs to look up.
    expect(Number.isNaN(check.methods[2].lengths[0])).toBe(true);
    expect(check.methods[2].reason?.code).toBe('bar_ends_unnamed');
  });

  it('uses an external result that carried the bar ends under their IDs', () => {
    const ends = [
      [0, 0, 0],
      [1001.573, 0, 0],
    ];
    const moved = applyTransform({ scale: 1, rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1], translation: [5, 5, 5] }, Float64Array.from(ends.flat()));
    const ext = `bar1-a,${Array.from(moved.slice(0, 3)).join(',')}\nbar1-b,${Array.from(moved.slice(3)).join(',')}\n`;
    const r = createEngine()({
      ...example(),
      externals: [{ name: 'vendor', text: paper.paper.table3_vendor.map((p, i) => `${i + 1},${p.join(',')}`).join('\n') + '\n' + ext }],
      bars: { text: 'bar1-a,0,0,0\nbar1-b,1001.573,0,0\n', nominal: '1001.573', uncertainty: '' },
    });
    if (!r.bars?.ok) throw new Error(JSON.stringify(r.bars));
    expect(r.bars.value.methods[2].lengths[0]).toBeCloseTo(1001.573, 9);
    expect(r.bars.value.methods[2].reason).toBeNull();
    expect(Number.isNaN(r.bars.value.raw.uncertaintyRatio)).toBe(true);
  });

  it('needs a nominal length, and checks the fields', () => {
    const bars = (nominal: string, uncertainty = '') => createEngine()({ ...example(), bars: { text: '0,0,0,1000,0,0', nominal, uncertainty } });
    expect(bars('').bars).toEqual({ ok: false, error: { code: 'bar_nominal_missing', details: {} } });
    const neg = bars('-1');
    expect(neg.fields.barNominal?.code).toBe('field_range');
    expect(neg.bars?.ok === false && neg.bars.error.code).toBe('field_range');
    expect(bars('1000', 'abc').fields.barUncertainty?.code).toBe('value_not_a_number');
    expect(bars('1000', '-1').fields.barUncertainty?.code).toBe('field_range');
    expect(bars('1000', '0').fields.barUncertainty).toBeNull();
    expect(bars('0').fields.barNominal?.code).toBe('field_range');
  });

  it('no bar text, no check', () => {
    expect(createEngine()(example()).bars).toBeNull();
  });
});

describe('other points', () => {
  /** B's point carried into A by the independent transform of the golden file. */
  function independent(b: number[]): number[] {
    const { rotation: R, scale: S, translation: T } = paper.independent;
    return [0, 1, 2].map((i) => S * (R[i][0] * b[0] + R[i][1] * b[1] + R[i][2] * b[2]) + T[i]);
  }

  it('carries the other points into A with the fitted transform', () => {
    const q = [[100, 200, 300], [-4796.1897, -714.1886, -1241.2844]];
    const r = createEngine()({ ...example(), otherPoints: `T1,${q[0].join(',')}\nT2,${q[1].join(',')}\n` });
    if (!r.others?.ok) throw new Error(JSON.stringify(r.others));
    expect(r.others.value.map((p) => [p.id, p.line])).toEqual([['T1', 1], ['T2', 2]]);
    r.others.value.forEach((p, k) => p.xyz.forEach((v, i) => expect(Math.abs(v - independent(q[k])[i])).toBeLessThan(1e-6)));
    // T2 is B's point 9: it lands on A's point 9 up to its residual (< 0.05 mm).
    r.others.value[1].xyz.forEach((v, i) => expect(Math.abs(v - paper.a[8][i])).toBeLessThan(0.05));
  });

  it('B-only points of the common lists come first, then the pane', () => {
    const base = example();
    const r = createEngine()({ ...base, frames: [base.frames[0], { ...base.frames[1], text: base.frames[1].text + 'X1, 1, 2, 3\n' }], otherPoints: 'T1,0,0,0' });
    if (!r.others?.ok) throw new Error(JSON.stringify(r.others));
    expect(r.others.value.map((p) => p.id)).toEqual(['X1', 'T1']);
    r.others.value[0].xyz.forEach((v, i) => expect(Math.abs(v - independent([1, 2, 3])[i])).toBeLessThan(1e-6));
  });

  it('an unreadable pane gives its code; none gives null', () => {
    expect(createEngine()(example()).others).toBeNull();
    const r = createEngine()({ ...example(), otherPoints: 'T1,1,2,abc' });
    expect(r.others?.ok === false && r.others.error.code).toBe('not_a_number');
  });
});
