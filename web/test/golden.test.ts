// Replays tests/golden/*.json through the TypeScript facade and the real wasm. The expected
// figures come from an independent pure-Python solver (tests/golden/generate.py).
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { fit } from '../src/lib/solver';
import type { Model, Statistics } from '../src/lib/types';

const dir = join(__dirname, '../../tests/golden');
const cases = readdirSync(dir)
  .filter((f) => f.endsWith('.json'))
  .map((f) => JSON.parse(readFileSync(join(dir, f), 'utf8')));

const close = (what: string, got: number, want: number, tol: number) => {
  if (!(Math.abs(got - want) <= tol)) throw new Error(`${what}: ${got} against ${want} (tolerance ${tol})`);
};

function stats(name: string, s: Statistics, want: Record<string, unknown>, tol: number) {
  expect(s.count).toBe(want.count);
  close(`${name} M`, s.meanError, want.mean_error as number, tol);
  close(`${name} max |d|`, s.maxDistance, want.max_distance as number, tol);
  [0, 1, 2].forEach((k) => {
    close(`${name} rms ${k}`, s.rms[k], (want.rms as number[])[k], tol);
    close(`${name} max ${k}`, s.maxAbs[k], (want.max_abs as number[])[k], tol);
  });
}

describe('golden vectors', () => {
  it('has the synthetic cases', () => expect(cases.length).toBeGreaterThanOrEqual(6));

  for (const g of cases) {
    it(g.name, () => {
      const model: Model = g.model.kind === 'fixed_scale' ? { kind: 'fixed_scale', scale: g.model.scale } : { kind: g.model.kind };
      const r = fit(Float64Array.from(g.a.flat()), Float64Array.from(g.b.flat()), { model, weights: g.weights ?? undefined });
      const x = g.expected;
      const tol = g.tolerance;
      close('S', r.transform.scale, x.scale, tol.scale);
      r.transform.rotation.forEach((v, i) => close(`R${i}`, v, x.rotation[Math.floor(i / 3)][i % 3], tol.rotation));
      x.residuals.flat().forEach((v: number, i: number) => close(`e${i}`, r.residuals[i], v, tol.length));
      stats('used', r.used, x.used, tol.length);
      stats('all', r.all, x.all, tol.length);
      expect(r.redundancy).toBe(x.redundancy);
      close('σ0', r.sigma0, x.sigma0, tol.length);
      x.leave_one_out.forEach((v: number, i: number) => close(`loo ${i}`, r.leaveOneOut![i], v, 10 * tol.length));
      const sd = (what: string, got: number, want: number) => close(what, got, want, tol.sigma_relative * want + tol.sigma_absolute);
      [0, 1, 2].forEach((k) => {
        sd(`σT${k}`, r.sigma.translation[k], x.sigma.translation[k]);
        sd(`σε${k}`, r.sigma.cardanArcsec[k], x.sigma.cardan_arcsec[k]);
      });
      if (x.sigma.scale_ppm === null) expect(Number.isNaN(r.sigma.scalePpm)).toBe(true);
      else sd('σS', r.sigma.scalePpm, x.sigma.scale_ppm);
      expect(r.warnings.map((w) => w.code).sort()).toEqual([...g.expected_warnings].sort());
    });
  }
});
