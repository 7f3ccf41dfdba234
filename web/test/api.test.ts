// The built package (web/dist/lib) through the example script, as a user runs it from Node.
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import paper from '../../tests/golden/wang2014.json';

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
    for (const name of ['parsePoints', 'parseBars', 'pairPoints', 'coordinates', 'fit', 'applyTransform', 'invert', 'describeTransform', 'checkBars', 'compareMethods', 'score', 'ProcrustesError', 'FitReport']) {
      expect(types).toContain(name);
    }
  });
});
