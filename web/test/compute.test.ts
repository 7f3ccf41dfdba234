// The DOM-free model: compute, comparison, scale bars, sessions and exports, on the real wasm.
import { describe, expect, it } from 'vitest';
import paper from '../../tests/golden/wang2014.json';
import { compute, modelOf } from '../src/app/compute';
import { exampleState } from '../src/app/example';
import { inputHash, residualCsv, resultJson, stringify } from '../src/app/exports';
import { fromSession, loadFrom, saveTo, toSession, STORAGE_KEY } from '../src/app/session';
import { emptyState } from '../src/app/state';
import { applyTransform } from '../src/lib/solver';

const um = 1000;

describe('compute on the example', () => {
  const c = compute(exampleState());

  it('fits the paper in µm', () => {
    expect(c.solved?.ok).toBe(true);
    if (!c.solved?.ok) return;
    const { rows, report } = c.solved.value;
    expect(rows).toHaveLength(9);
    expect(Math.abs(report.used.meanError * um - 17.1)).toBeLessThanOrEqual(0.05);
    // Rows are in µm: point 8's dy is the paper's 42.5 µm maximum.
    expect(Math.abs(Math.abs(rows[7].dy) - 42.5)).toBeLessThanOrEqual(0.05);
    expect(rows.every((r) => Number.isFinite(r.loo) && r.loo >= r.d)).toBe(true);
  });

  it('compares the three methods as the paper does', () => {
    const cmp = c.comparison!;
    expect(cmp.methods.map((m) => m.kind)).toEqual(['similarity', 'rigid', 'external']);
    const m = cmp.methods.map((x) => Math.round(x.stats!.meanError * um * 10) / 10);
    expect(m).toEqual([17.1, 28.7, 25.0]);
    expect(cmp.methods[2].stats!.maxAbs.map((v) => Math.round(v * um * 10) / 10)).toEqual([52.6, 71.9, 29.9]);
    expect(cmp.methods[0].stats!.maxAbs.map((v) => Math.round(v * um * 10) / 10)).toEqual([24.5, 42.5, 32.8]);
    expect(cmp.best.meanError).toEqual([0]);
    expect(cmp.best.maxZ).toEqual([2]);
  });

  it('excluding a point refits without it but still reports it', () => {
    const s = { ...exampleState(), excluded: ['8'] };
    const r = compute(s).solved;
    expect(r?.ok).toBe(true);
    if (!r?.ok) return;
    expect(r.value.report.used.count).toBe(8);
    expect(r.value.rows[7].inFit).toBe(false);
    // Point 8 out of the fit: its residual is its leave-one-out residual of the full fit.
    const full = compute(exampleState());
    if (!full.solved?.ok) throw new Error('no fit');
    expect(r.value.rows[7].d).toBeCloseTo(full.solved.value.rows[7].loo, 9);
  });
});

describe('model options', () => {
  it('reads a fixed scale in ppm or as a factor', () => {
    const s = { ...emptyState(), model: 'fixed_scale' as const, fixedScale: '12.5', fixedScaleUnit: 'ppm' as const };
    expect(modelOf(s)).toEqual({ ok: true, value: { kind: 'fixed_scale', scale: 1.0000125 } });
    expect(modelOf({ ...s, fixedScaleUnit: 'factor', fixedScale: '0.99' })).toEqual({ ok: true, value: { kind: 'fixed_scale', scale: 0.99 } });
    const bad = modelOf({ ...s, fixedScale: '1,5' });
    expect(bad.ok).toBe(false);
  });
});

describe('scale-bar check', () => {
  it('reports synthetic bars of known length, raw and after each method', () => {
    const base = exampleState();
    const c0 = compute(base);
    if (!c0.solved?.ok) throw new Error('no fit');
    // Bars built in B with lengths nominal + (−20, 0, +15) µm.
    const nominal = 1001.573;
    const offsets = [-0.02, 0, 0.015];
    const rows = offsets.map((d, i) => {
      const p = [100 * i, 200, -300];
      const len = nominal + d;
      const dir = [0.6, 0.8, 0];
      return [...p, p[0] + len * dir[0], p[1] + len * dir[1], p[2]].join(',');
    });
    const c = compute({ ...base, bars: { text: rows.join('\n'), nominal: String(nominal), uncertainty: '0.005' } });
    expect(c.bars?.ok).toBe(true);
    if (!c.bars?.ok) return;
    const check = c.bars.value;
    offsets.forEach((d, i) => expect(check.raw.errors[i]).toBeCloseTo(d, 9));
    expect(check.raw.range).toBeCloseTo(0.035, 9);
    const s = c0.solved.value.report.transform.scale;
    const seven = check.methods[0];
    offsets.forEach((d, i) => expect(seven.lengths[i]).toBeCloseTo((nominal + d) * s, 9));
    // A rigid transform keeps every length.
    offsets.forEach((d, i) => expect(check.methods[1].lengths[i]).toBeCloseTo(nominal + d, 9));
    // Table 3 has no bar-end points, so no lengths for it.
    expect(Number.isNaN(check.methods[2].lengths[0])).toBe(true);
  });

  it('uses an external result that carried the bar ends under their IDs', () => {
    const base = exampleState();
    const c0 = compute(base);
    if (!c0.solved?.ok) throw new Error('no fit');
    const ends = [[0, 0, 0], [1001.573, 0, 0]];
    const moved = applyTransform({ scale: 1, rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1], translation: [5, 5, 5] }, Float64Array.from(ends.flat()));
    const ext = `bar1-a,${moved.slice(0, 3).join(',')}\nbar1-b,${moved.slice(3).join(',')}\n`;
    const c = compute({
      ...base,
      externals: [{ name: 'vendor', text: paper.paper.table3_vendor.map((p, i) => `${i + 1},${p.join(',')}`).join('\n') + '\n' + ext }],
      bars: { text: `bar1-a,0,0,0\nbar1-b,1001.573,0,0\n`, nominal: '1001.573', uncertainty: '' },
    });
    if (!c.bars?.ok) throw new Error(String(c.bars && !c.bars.ok && c.bars.error.message));
    expect(c.bars.value.methods[2].lengths[0]).toBeCloseTo(1001.573, 9);
  });
});

describe('sessions', () => {
  it('round-trips the state and rejects foreign files', () => {
    const s = { ...exampleState(), excluded: ['3'], tolerance: 12 };
    expect(fromSession(toSession(s))).toEqual(s);
    expect(fromSession('{"format":"other"}')).toBeNull();
    expect(fromSession('not json')).toBeNull();
    expect(fromSession(JSON.stringify({ format: 'procrustes-calculator-session', version: 99, state: {} }))).toBeNull();
  });

  it('fills unknown or bad fields with defaults', () => {
    const s = fromSession(JSON.stringify({ format: 'procrustes-calculator-session', version: 1, state: { inputUnit: 'furlong', decimals: 99, a: { text: 'x' } } }));
    expect(s?.inputUnit).toBe('mm');
    expect(s?.decimals).toBe(8);
    expect(s?.a).toEqual({ name: '', text: 'x' });
  });

  it('persists through a store', () => {
    const map = new Map<string, string>();
    const store = { getItem: (k: string) => map.get(k) ?? null, setItem: (k: string, v: string) => void map.set(k, v), removeItem: (k: string) => void map.delete(k) };
    saveTo(store, exampleState());
    expect(map.has(STORAGE_KEY)).toBe(true);
    expect(loadFrom(store)).toEqual(exampleState());
  });
});

describe('exports', () => {
  const state = exampleState();
  const c = compute(state);
  if (!c.solved?.ok || !c.pairing?.ok) throw new Error('no fit');
  const solved = c.solved.value;
  const pairing = c.pairing.value;

  it('writes the result JSON with 17 significant digits and the documented fields', () => {
    const text = resultJson(state, solved, pairing, { tool: 't', version: '1', created: '2026-01-01T00:00:00Z', inputHash: 'abc' });
    const doc = JSON.parse(text);
    expect(doc.schema).toBe('procrustes-result');
    expect(doc.version).toBe(1);
    expect(doc.scale).toBe(solved.report.transform.scale);
    expect(text).toContain(solved.report.transform.scale.toPrecision(17));
    expect(doc.rotation).toHaveLength(3);
    expect(doc.homogeneous[3]).toEqual([0, 0, 0, 1]);
    expect(doc.residuals).toHaveLength(9);
    expect(doc.residuals[7].id).toBe('8');
    expect(doc.statistics.used.mean_error).toBe(solved.report.used.meanError);
    expect(doc.covariance).toHaveLength(7);
    expect(doc.inverse.scale).toBe(solved.report.inverse.scale);
  });

  it('writes the residual CSV', () => {
    const csv = residualCsv(solved.rows, 'um', 3).trim().split('\n');
    expect(csv[0]).toBe('id,in_fit,dx_um,dy_um,dz_um,d_um,loo_d_um');
    expect(csv).toHaveLength(10);
    expect(csv[8].startsWith('8,1,')).toBe(true);
  });

  it('stringify keeps every double exactly', () => {
    const v = [0.1, 1 / 3, 1e-300, -2.5e21];
    expect(JSON.parse(stringify(v))).toEqual(v);
    expect(stringify({ a: 0.1 })).toContain('0.10000000000000001');
  });

  it('hashes inputs, not names', () => {
    expect(inputHash(state)).toMatch(/^[0-9a-f]{12}$/);
    expect(inputHash({ ...state, a: { ...state.a, name: 'other' } })).toBe(inputHash(state));
    expect(inputHash({ ...state, excluded: ['1'] })).not.toBe(inputHash(state));
  });
});
