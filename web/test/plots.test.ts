// The charts' and the vector plot's data made in the engine (engine/plots.ts): against brute-force
// reductions of the same columns, bounded at any size, and remembered per fit.
import { describe, expect, it } from 'vitest';
import { exampleState } from '../src/app/example';
import { minMaxColumns } from '../src/engine/decimate';
import { createEngine } from '../src/engine/pipeline';
import {
  ALL_ARROWS, ARROW_BUDGET, CHART_COLUMNS, DECIMATE_ABOVE, FLAGGED_POINTS, POINT_FLAGGED, POINT_IN_FIT, WORST_POINTS,
  chartPlot, comparePlots, plotsOf, vectorPlot, type ChartSeries,
} from '../src/engine/plots';
import { IN_FIT, REJECTED } from '../src/engine/residuals';
import { pack } from '../src/lib/packed';
import { translator } from '../src/i18n/i18n';

/** n points with a deterministic spread of residuals, some out of the fit or rejected. */
function series(n: number, out = (i: number) => i % 97 === 5, rejected = (i: number) => i % 211 === 7): ChartSeries {
  const w = (i: number, k: number) => Math.sin(i * 12.9898 + k * 78.233) * 30;
  const flags = Uint8Array.from({ length: n }, (_, i) => (out(i) ? 0 : IN_FIT) | (rejected(i) ? REJECTED : 0));
  return {
    ids: pack(Array.from({ length: n }, (_, i) => `P${i + 1}`)),
    dx: Float64Array.from({ length: n }, (_, i) => w(i, 0)),
    dy: Float64Array.from({ length: n }, (_, i) => w(i, 1)),
    dz: Float64Array.from({ length: n }, (_, i) => (i === 3 ? NaN : w(i, 2))),
    flags,
  };
}

const dOf = (s: ChartSeries, i: number) => Math.hypot(s.dx[i], s.dy[i], s.dz[i]);

describe('chartPlot', () => {
  it('a few points: every point, in order, with its figures and mask', () => {
    const s = series(40);
    const p = chartPlot(s, 25);
    expect(p.columns).toBeNull();
    expect(Array.from(p.points.index)).toEqual(Array.from({ length: 40 }, (_, i) => i));
    for (let i = 0; i < 40; i++) {
      expect(p.points.ids[i]).toBe(`P${i + 1}`);
      if (Number.isNaN(dOf(s, i))) expect(p.points.d[i]).toBeNaN();
      else expect(p.points.d[i]).toBeCloseTo(dOf(s, i), 12);
      const used = (s.flags[i] & IN_FIT) !== 0;
      expect((p.points.mask[i] & POINT_IN_FIT) !== 0).toBe(used);
      const flag = !used || (s.flags[i] & REJECTED) !== 0 || dOf(s, i) > 25;
      expect((p.points.mask[i] & POINT_FLAGGED) !== 0).toBe(flag);
    }
    expect(p.outOfFit).toBe(true);
  });

  it('the scale holds every |d| in the fit and the tolerance', () => {
    const s = series(300);
    let top = 0;
    for (let i = 0; i < 300; i++) if (s.flags[i] & IN_FIT && dOf(s, i) > top) top = dOf(s, i);
    expect(chartPlot(s, 0).range).toBeCloseTo(top * 1.15, 10);
    expect(chartPlot(s, 1000).range).toBeCloseTo(1150, 10);
    expect(chartPlot(series(0), 0).range).toBe(1);
  });

  it('many points: the column extremes of the points in the fit, the worst and the flagged one by one', () => {
    const n = 20_000;
    const s = series(n);
    const tol = 45;
    const p = chartPlot(s, tol);
    expect(p.count).toBe(n);
    expect(p.columns).not.toBeNull();
    const c = p.columns!;
    expect(Array.from(c.dx.min)).toEqual(Array.from(minMaxColumns(s.dx, CHART_COLUMNS, s.flags, IN_FIT).min));
    expect(Array.from(c.dz.max)).toEqual(Array.from(minMaxColumns(s.dz, CHART_COLUMNS, s.flags, IN_FIT).max));
    // The worst point in the fit is drawn and named.
    let worst = -1;
    for (let i = 0; i < n; i++) if (s.flags[i] & IN_FIT && (worst < 0 || dOf(s, i) > dOf(s, worst))) worst = i;
    expect(p.points.index[p.worst]).toBe(worst);
    // Flagged: out of the fit, rejected or over the tolerance, with a finite |d|.
    let flagged = 0;
    for (let i = 0; i < n; i++) {
      const d = dOf(s, i);
      if (Number.isFinite(d) && (!(s.flags[i] & IN_FIT) || s.flags[i] & REJECTED || d > tol)) flagged++;
    }
    expect(p.flagged).toBe(flagged);
    expect(p.flaggedShown).toBe(Math.min(flagged, FLAGGED_POINTS));
    expect(p.points.index.length).toBeLessThanOrEqual(WORST_POINTS + FLAGGED_POINTS);
    // Drawn smallest |d| first.
    for (let j = 1; j < p.points.d.length; j++) expect(p.points.d[j]).toBeGreaterThanOrEqual(p.points.d[j - 1]);
    // The text alternative's extremes are the largest magnitudes.
    let mx = 0;
    for (let i = 0; i < n; i++) mx = Math.max(mx, Math.abs(s.dx[i]));
    expect(Math.abs(p.extremes[0]!.value)).toBe(mx);
  });

  it('switches to columns above DECIMATE_ABOVE', () => {
    expect(chartPlot(series(DECIMATE_ABOVE), 0).columns).toBeNull();
    expect(chartPlot(series(DECIMATE_ABOVE + 1), 0).columns).not.toBeNull();
  });
});

describe('vectorPlot', () => {
  /** B′ and residuals for n points on a grid. */
  function fit(n: number) {
    const transformed = new Float64Array(3 * n);
    const residuals = new Float64Array(3 * n);
    for (let i = 0; i < n; i++) {
      for (let k = 0; k < 3; k++) {
        residuals[3 * i + k] = Math.cos(i * 3.1 + k) * 0.01;
        transformed[3 * i + k] = (i % 100) * 50 + k * (i / 100) + residuals[3 * i + k];
      }
    }
    const flags = Uint8Array.from({ length: n }, (_, i) => (i % 50 === 1 ? 0 : IN_FIT));
    return { ids: pack(Array.from({ length: n }, (_, i) => `P${i + 1}`)), transformed, residuals, flags };
  }

  it('every arrow up to ALL_ARROWS, a bounded sample above with the worst and those out of the fit', () => {
    const small = fit(ALL_ARROWS);
    const v = vectorPlot(small.ids, small.transformed, small.residuals, small.flags, 2)!;
    expect(v.index.length).toBe(ALL_ARROWS);
    expect(v.worst).toBe(2);
    const n = 50_000;
    const big = fit(n);
    const w = vectorPlot(big.ids, big.transformed, big.residuals, big.flags, 12_345)!;
    expect(w.count).toBe(n);
    expect(w.index.length).toBeLessThanOrEqual(ARROW_BUDGET + 1);
    expect(w.index[w.worst]).toBe(12_345);
    expect(w.ids[w.worst]).toBe('P12346');
    expect(Array.from(w.index).filter((i) => i % 50 === 1).length).toBeGreaterThanOrEqual(50);
    // A coordinates: B′ − residual; the box holds every point and every exaggerated tip in the fit.
    for (let j = 0; j < w.index.length; j += 37) {
      const i = w.index[j];
      for (let k = 0; k < 3; k++) expect(w.a[3 * j + k]).toBe(big.transformed[3 * i + k] - big.residuals[3 * i + k]);
    }
    let outside = 0;
    for (let i = 0; i < n; i++) {
      for (let k = 0; k < 3; k++) {
        const a = big.transformed[3 * i + k] - big.residuals[3 * i + k];
        if (a < w.box[2 * k] || a > w.box[2 * k + 1]) outside++;
      }
    }
    expect(outside).toBe(0);
    expect(w.factor).toBeGreaterThan(1);
  });
});

describe('plots of a pipeline run', () => {
  it('are made with the fit, the same object while nothing changed, and the comparison charts share a scale', async () => {
    const engine = createEngine();
    const state = exampleState(translator('en'));
    const r = await engine(state);
    expect(r.plots).toBeTruthy();
    const plots = r.plots!;
    expect(plots.chart.count).toBe(9);
    expect(plots.vectors?.count).toBe(9);
    expect(plots.compare?.charts.length).toBe(r.comparison?.methods.length);
    for (const c of plots.compare!.charts) expect(plots.compare!.range).toBeGreaterThanOrEqual(c.range - 1e-12);
    const again = await engine({ ...state, sort: { column: 'd', descending: true } });
    expect(again.plots).toBe(plots);
    const s = r.fit!.ok ? r.fit!.value : null;
    expect(plotsOf(s!, r.comparison, r.tolerance)).toBe(plots);
    const first = r.fit!.ok ? r.fit!.value.residuals.ids : null;
    const fewer = await engine({ ...state, excluded: [first!.text.slice(0, first!.ends[0])] });
    expect(fewer.plots).not.toBe(plots);
    expect(fewer.plots!.chart.outOfFit).toBe(true);
    const cmp = comparePlots(r.comparison!, s!.residuals.ids, s!.residuals.flags, s!.residualFactor, r.tolerance);
    expect(cmp.range).toBeCloseTo(plots.compare!.range, 12);
  });
});
