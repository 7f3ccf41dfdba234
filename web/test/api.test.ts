// The built package (web/dist/lib) through the example script, as a user runs it from Node.
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import paper from '../src/example/wang2014.json';

const root = fileURLToPath(new URL('../..', import.meta.url));
const lib = join(root, 'web', 'dist', 'lib');
const script = join(root, 'examples', 'fit-csv.mjs');
const csv = (points: number[][]) => ['id,x,y,z', ...points.map((p, i) => [paper.ids[i], ...p].join(','))].join('\n') + '\n';

let dir = '';
const file = (name: string, text: string) => {
  const path = join(dir, name);
  writeFileSync(path, text);
  return path;
};
let fileA = '';
let fileB = '';

beforeAll(() => {
  if (!existsSync(join(lib, 'procrustes.js'))) throw new Error(`${lib}/procrustes.js is missing: run \`npm run build\` first`);
  dir = mkdtempSync(join(tmpdir(), 'procrustes-api-'));
  fileA = file('a.csv', csv(paper.a));
  fileB = file('b.csv', csv(paper.b));
});
afterAll(() => rmSync(dir, { recursive: true, force: true }));

describe('examples/fit-csv.mjs on the built package', () => {
  it("prints the paper's S and M, and residuals per point ID", () => {
    const out = execFileSync('node', [script, fileA, fileB], { encoding: 'utf8' });
    const r = JSON.parse(out);
    expect(Math.abs(r.parameters.scale - 1.00001291755086)).toBeLessThanOrEqual(1e-12);
    expect(Math.abs(r.statistics.meanError * 1000 - 17.1)).toBeLessThanOrEqual(0.05);
    expect(r.statistics.count).toBe(9);
    expect(Object.keys(r.residuals)).toEqual(paper.ids);
    const worst = Math.max(...Object.values(r.residuals as Record<string, { d: number }>).map((e) => e.d));
    expect(worst).toBe(r.statistics.maxDistance);
  });

  it('fits the rigid model on request', () => {
    const out = execFileSync('node', [script, fileA, fileB, 'rigid'], { encoding: 'utf8' });
    const r = JSON.parse(out);
    expect(r.parameters.scale).toBe(1);
    expect(Math.abs(r.statistics.meanError * 1000 - paper.paper.mean_error_um.rigid)).toBeLessThanOrEqual(0.05);
  });

  it('names the worst point by its ID', () => {
    const r = JSON.parse(execFileSync('node', [script, fileA, fileB], { encoding: 'utf8' }));
    const byD = Object.entries(r.residuals as Record<string, { d: number }>).sort((p, q) => q[1].d - p[1].d);
    expect(r.statistics.worstPoint).toBe(byD[0][0]);
    expect(paper.ids).toContain(r.statistics.worstPoint);
  });

  it('fits a fixed scale given with a decimal comma, and leaves excluded points out', () => {
    const out = execFileSync('node', [script, fileA, fileB, '--fixed-scale', '1,0000129', '--exclude', `${paper.ids[0]},${paper.ids[1]}`], { encoding: 'utf8' });
    const r = JSON.parse(out);
    expect(r).toMatchObject({ model: 'fixed_scale', fixedScale: 1.0000129, excluded: paper.ids.slice(0, 2) });
    expect(r.parameters.scale).toBe(1.0000129);
    expect(r.statistics.count).toBe(7);
    expect(r.residuals[paper.ids[0]].inFit).toBe(false);
  });

  it.each([
    [['--fixed-scale', '0x1'], 2, /^error \(value_hex_number\): --fixed-scale: "0x1" is not a decimal number/],
    [['--exclude', 'nope'], 2, /^error: --exclude: no common point has the ID nope\n$/],
    [['--frobnicate'], 2, /^error: unknown option --frobnicate$/m],
  ])('refuses the arguments %j in one line', (extra, status, message) => {
    const r = spawnSync('node', [script, fileA, fileB, ...extra], { encoding: 'utf8' });
    expect(r.status).toBe(status);
    expect(r.stderr).toMatch(message);
    expect(r.stderr).not.toMatch(/\n\s+at /);
  });

  it('reports a missing file in one line, without a stack trace', () => {
    const r = spawnSync('node', [script, fileA, join(dir, 'missing.csv')], { encoding: 'utf8' });
    expect(r.status).toBe(1);
    expect(r.stderr).toBe(`error: cannot read ${join(dir, 'missing.csv')}: no such file\n`);
  });

  it('reads a UTF-16 file and refuses a PNG by name', () => {
    const utf16 = join(dir, 'b16.csv');
    writeFileSync(utf16, Buffer.from(`\uFEFF${csv(paper.b)}`, 'utf16le'));
    expect(JSON.parse(execFileSync('node', [script, fileA, utf16], { encoding: 'utf8' })).statistics.count).toBe(9);
    const png = join(dir, 'b.png');
    writeFileSync(png, Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 13]));
    const r = spawnSync('node', [script, fileA, png], { encoding: 'utf8' });
    expect(r.status).toBe(1);
    expect(r.stderr).toBe(`error (binary_file): ${png}: the file is in PNG format, not a point list; export the points as CSV or text\n`);
  });

  it('reports a typed error and exits with 1', () => {
    const other = file('c.csv', csv(paper.b).replace(/^(\d)/gm, 'Q$1'));
    const r = spawnSync('node', [script, fileA, other], { encoding: 'utf8' });
    expect(r.status).toBe(1);
    expect(r.stderr).toMatch(/^error \(no_common_points\): /);
  });
});

describe('the package', () => {
  it('declares an ES module with its types', () => {
    const pkg = JSON.parse(readFileSync(join(lib, 'package.json'), 'utf8'));
    expect(pkg.type).toBe('module');
    expect(pkg.exports['.']).toEqual({ types: pkg.types, default: './procrustes.js' });
    const types = readFileSync(join(lib, pkg.types), 'utf8');
    // Node's ES module resolution needs the extension on every relative import.
    expect(types.match(/from '\.[^']*'/g)?.every((m) => m.endsWith(".js'"))).toBe(true);
    for (const name of ['parsePoints', 'parseBars', 'pairPoints', 'coordinates', 'fit', 'applyTransform', 'invert', 'describeTransform', 'checkBars', 'compareMethods', 'score', 'ProcrustesError', 'FitReport', 'parseNumber', 'decodeFile', 'csvCell', 'csvRow', 'pointsCsv', 'warningMessage', 'ParseNote']) {
      expect(types).toContain(name);
    }
  });
});
