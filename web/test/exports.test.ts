// Exports: the residual and other-points CSV neutralise formula triggers in user IDs, the result
// JSON keeps every double, and the input hash follows the inputs.
import { describe, expect, it } from 'vitest';
import paper from '../src/example/wang2014.json';
import { exampleState } from '../src/app/example';
import { othersCsv, residualCsv, resultJson, stringify } from '../src/engine/exports';
import { inputHash as hasher } from '../src/engine/hash';
import { createEngine, type MovedPoints } from '../src/engine/pipeline';
import { IN_FIT, emptyResiduals, type Residuals } from '../src/engine/residuals';
import { pack } from '../src/lib/packed';
import { translator } from '../src/i18n/i18n';
import { parsePoints } from '../src/lib/parse';
import type { AppState } from '../src/state/state';

const example = exampleState(translator('en'));
const result = await createEngine()(example);
if (!result.fit?.ok || !result.pairing?.ok) throw new Error('no fit');
const solved = result.fit.value;
const pairing = result.pairing.value;
const meta = { tool: 't', version: '1', created: '2026-01-01T00:00:00Z', inputHash: 'abc' };

/** IDs a spreadsheet would run as a formula, and what each cell must read. */
const HOSTILE: [string, string][] = [
  ['=1+1', "'=1+1"],
  ['+1+1', "'+1+1"],
  ['-1+1', "'-1+1"],
  ['@SUM(1)', "'@SUM(1)"],
  ['=HYPERLINK("http://x")', `"'=HYPERLINK(""http://x"")"`],
  ['\t=1+1', `"'\t=1+1"`],
  ['\r=1+1', `"'\r=1+1"`],
  ['\tplain', `"'\tplain"`],
  [' =1+1', "' =1+1"],
];

/** Residual columns with one row per ID: in the fit, dx = v, dy = 0, dz = 1, d = 12.54, no LOO and no tests. */
function rows(ids: string[], v = -12.5): Residuals {
  const r = emptyResiduals(pack(ids), () => true);
  r.dx.fill(v);
  r.dy.fill(0);
  r.dz.fill(1);
  r.d.fill(12.54);
  return r;
}

/** Moved points, as columns, without σ. */
function moved(points: { id: string; line: number; xyz: [number, number, number] }[]): MovedPoints {
  return {
    count: points.length,
    ids: pack(points.map((p) => p.id)),
    lines: Uint32Array.from(points, (p) => p.line),
    xyz: Float64Array.from(points.flatMap((p) => p.xyz)),
    sigma: new Float64Array(3 * points.length).fill(NaN),
  };
}

/** Each call, a fresh hasher: its text cache must not decide the result. */
const inputHash = (s: AppState) => hasher()(s);

/** The first cell of a CSV line, quotes and all (a quoted cell may hold commas and CR). */
function firstCell(line: string): string {
  if (!line.startsWith('"')) return line.split(',')[0];
  const m = /^"(?:[^"]|"")*"/.exec(line);
  return m ? m[0] : line;
}

describe('CSV exports neutralise formula IDs', () => {
  it.each(HOSTILE)('residualCsv: %j', (id, cell) => {
    const csv = residualCsv(rows([id]), 'um', 1);
    const body = csv.slice(csv.indexOf('\n') + 1);
    expect(firstCell(body)).toBe(cell);
    // The numbers stay plain numbers, -12.5 without an apostrophe.
    expect(body.slice(cell.length)).toBe(',1,-12.5,0.0,1.0,12.5,,,,,\n'); // loo, w, T/Tcrit, rejected and MDB empty without tests
  });

  it.each(HOSTILE)('othersCsv: %j', (id, cell) => {
    const csv = othersCsv(moved([{ id, line: 1, xyz: [-12.5, 0, 3] }]), 1);
    const body = csv.slice(csv.indexOf('\n') + 1);
    expect(firstCell(body)).toBe(cell);
    expect(body.slice(cell.length)).toBe(',-12.5,0.0,3.0\n');
  });

  it('leaves plain IDs and numeric IDs alone, and quotes commas and quotes', () => {
    const csv = residualCsv(rows(['P1', '-12.5', '+3', '1e5', 'a,b', 'say "hi"']), 'um', 1).split('\n');
    expect(csv.slice(1, -1).map(firstCell)).toEqual(['P1', '-12.5', '+3', '1e5', '"a,b"', '"say ""hi"""']);
  });

  it('no cell of either export starts with a trigger unless it is a plain number', () => {
    const ids = HOSTILE.map(([id]) => id);
    const csvs = [residualCsv(rows(ids), 'um', 2), othersCsv(moved(ids.map((id) => ({ id, line: 1, xyz: [-1, -2, -3] }))), 2)];
    for (const csv of csvs) {
      for (const line of csv.split('\n').slice(1, -1)) {
        const first = firstCell(line).replace(/^"/, '');
        expect(first.startsWith("'"), line).toBe(true);
      }
    }
  });

  it('the other-points CSV reads back with the same IDs (the apostrophe is dropped again)', () => {
    const ids = ['=1+1', '@SUM(1)', '-1+1', 'P 1'];
    const csv = othersCsv(moved(ids.map((id, i) => ({ id, line: i + 1, xyz: [i, -i, 0.5] }))), 4);
    const back = parsePoints(csv);
    expect(back.ids).toEqual(ids);
    expect(Array.from({ length: back.count }, (_, i) => back.xyz[3 * i + 1])).toEqual([0, -1, -2, -3]);
  });
});

describe('residualCsv on the example', () => {
  it('writes the header and one row per common point, in the residual unit', () => {
    const csv = residualCsv(solved.residuals, 'um', 3).trim().split('\n');
    expect(csv[0]).toBe('id,in_fit,dx_um,dy_um,dz_um,d_um,loo_d_um,w_max,t3_ratio,rejected,mdb_um');
    expect(csv).toHaveLength(10);
    expect(csv[8].startsWith('8,1,')).toBe(true);
    // The unit-weight adjustment's tests fill the last four cells of every row.
    for (const line of csv.slice(1)) {
      const cells = line.split(',');
      expect(cells).toHaveLength(11);
      expect(Number(cells[7])).toBeGreaterThanOrEqual(0);
      expect(Number(cells[8])).toBeGreaterThan(0);
      expect(['0', '1']).toContain(cells[9]);
      expect(Number(cells[10])).toBeGreaterThan(0);
    }
    // Point 8's dy: the paper's 42.5 µm maximum.
    expect(Math.abs(Number(csv[8].split(',')[3]))).toBeCloseTo(42.5, 1);
  });

  it('marks points out of the fit with 0', async () => {
    const r = await createEngine()({ ...example, excluded: ['8'] });
    if (!r.fit?.ok) throw new Error('no fit');
    expect(r.fit.value.residuals.flags[7] & IN_FIT).toBe(0);
    const csv = residualCsv(r.fit.value.residuals, 'um', 1).split('\n');
    expect(csv[8].startsWith('8,0,')).toBe(true);
    expect(csv[1].startsWith('1,1,')).toBe(true);
  });

  it('leaves an unknown leave-one-out residual empty', () => {
    expect(residualCsv(rows(['P1']), 'mm', 2).split('\n')[1].endsWith(',')).toBe(true);
  });
});

describe('resultJson', () => {
  const text = resultJson(example, solved, pairing, meta);
  const doc = JSON.parse(text);

  it('parses as JSON, with the documented fields', () => {
    expect(doc.schema).toBe('procrustes-result');
    expect(doc.version).toBe(2);
    expect(doc.tool).toEqual({ name: 't', version: '1' });
    expect(doc.input_hash).toBe('abc');
    expect(doc.direction).toBe('B -> A');
    expect(doc.frames).toEqual({ a: example.frames[0].name, b: example.frames[1].name });
    expect(doc.length_unit).toBe('mm');
    expect(doc.model).toEqual({ kind: 'similarity', parameters: 7, fixed_scale: null });
    expect(doc.rotation).toHaveLength(3);
    expect(doc.homogeneous[3]).toEqual([0, 0, 0, 1]);
    expect(doc.residuals).toHaveLength(9);
    expect(doc.residuals[7].id).toBe('8');
    expect(doc.covariance).toHaveLength(7);
    expect(doc.covariance[0]).toHaveLength(7);
    expect(doc.unmatched).toEqual({ a: [], b: [] });
    // Without σ or locks the adjustment only tests: it is there, but not the result shown.
    expect(doc.adjustment.primary).toBe(false);
    expect(doc.adjustment.sigma0_known).toBe(false);
    expect(doc.adjustment.parameters).toHaveLength(7);
    expect(doc.residuals[0].w).toHaveLength(3);
    expect(doc.residuals[0].mdb).toHaveLength(3);
    expect(typeof doc.residuals[0].rejected).toBe('boolean');
    expect(doc.verdict).toBeNull(); // none passed to resultJson
  });

  it('writes numbers with 17 significant digits, so they read back exactly', () => {
    expect(doc.scale).toBe(solved.report.transform.scale);
    expect(text).toContain(solved.report.transform.scale.toPrecision(17));
    expect(doc.statistics.used.mean_error).toBe(solved.report.used.meanError);
    expect(doc.inverse.scale).toBe(solved.report.inverse.scale);
    expect(doc.translation).toEqual(solved.report.transform.translation);
    expect(doc.residuals[7].dy).toBe(solved.report.residuals[22]);
    // Every number in the text has 17 significant digits (integers such as 7 and 0 too).
    const numbers = text.replace(/"(?:[^"\\]|\\.)*"/g, '""').match(/-?\d[\d.e+-]*/g) ?? [];
    expect(numbers.length).toBeGreaterThan(100);
    for (const n of numbers) expect(Number(n).toPrecision(17), n).toBe(n);
  });

  it('the numbers agree with the independent fit', () => {
    expect(Math.abs(doc.scale - paper.independent.scale)).toBeLessThan(1e-12);
    expect(Math.abs(doc.inverse.scale - paper.independent.inverse.scale)).toBeLessThan(1e-11);
    expect(Math.round(doc.statistics.used.mean_error * 1e4) / 10).toBe(17.1);
  });

  it('keeps user text exact and escaped', () => {
    const s: AppState = { ...example, frames: [{ ...example.frames[0], name: '</script><b>"A"</b>\n🛰' }, example.frames[1]] };
    expect(JSON.parse(resultJson(s, solved, pairing, meta)).frames.a).toBe('</script><b>"A"</b>\n🛰');
  });

  it('writes an unknown leave-one-out residual and a scale σ of a fixed-scale fit as null', async () => {
    const r = await createEngine()({ ...example, model: 'rigid' });
    if (!r.fit?.ok || !r.pairing?.ok) throw new Error('no fit');
    const d = JSON.parse(resultJson(example, r.fit.value, r.pairing.value, meta));
    expect(d.model.parameters).toBe(6);
    expect(d.sigma.scale_ppm).toBeNull();
    expect(d.scale).toBe(1);
  });

  it('stringify keeps every double exactly', () => {
    const v = [0.1, 1 / 3, 1e-300, -2.5e21, 5e-324, Number.MAX_VALUE];
    expect(JSON.parse(stringify(v))).toEqual(v);
    expect(stringify({ a: 0.1 })).toContain('0.10000000000000001');
    expect(stringify([NaN, Infinity])).toBe('[null, null]');
  });
});

describe('inputHash', () => {
  const h = inputHash(example);

  it('is 12 hex digits, stable', () => {
    expect(h).toMatch(/^[0-9a-f]{12}$/);
    expect(inputHash(JSON.parse(JSON.stringify(example)))).toBe(h);
  });

  it('changes with every input of the fit', () => {
    const f = example.frames;
    const changed: AppState[] = [
      { ...example, frames: [{ ...f[0], text: f[0].text.replace('3260.8706', '3260.8707') }, f[1]] },
      { ...example, frames: [f[0], { ...f[1], text: f[1].text + '10,1,2,3\n' }] },
      { ...example, frames: [f[1], f[0]] },
      { ...example, inputUnit: 'm' },
      { ...example, model: 'rigid' },
      { ...example, model: 'fixed_scale', fixedScale: '1' },
      { ...example, model: 'fixed_scale', fixedScale: '1', fixedScaleUnit: 'factor' },
      { ...example, excluded: ['1'] },
    ];
    const hashes = changed.map(inputHash);
    for (const x of hashes) expect(x).not.toBe(h);
    expect(new Set(hashes).size).toBe(hashes.length);
    // One hasher used for them all (its per-text cache warm) gives the same hashes.
    const shared = hasher();
    expect(shared(example)).toBe(h);
    expect(changed.map(shared)).toEqual(hashes);
    expect(shared(example)).toBe(h);
  });

  it('does not change with names, display options or the order of exclusions', () => {
    const f = example.frames;
    expect(inputHash({ ...example, frames: [{ ...f[0], name: 'other' }, f[1]] })).toBe(h);
    expect(inputHash({ ...example, decimals: 5, residualUnit: 'mm', sort: { column: 'd', descending: true } })).toBe(h);
    expect(inputHash({ ...example, excluded: ['2', '1'] })).toBe(inputHash({ ...example, excluded: ['1', '2'] }));
  });
});
