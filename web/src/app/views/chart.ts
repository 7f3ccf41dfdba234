// Grouped bars of dx, dy and dz per point with the tolerance band, as in the paper's Figs 2-4.
// Drawn with uPlot from columnar Float64Arrays. Each chart is drawn twice: at screen size, and at
// twice the size for print, where CSS scales it down so lines and text stay sharp on paper. The
// colour key is ours (HTML), so it prints, and a text summary stands in for the canvas.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { fixed } from '../../lib/format';
import type { T } from '../../i18n/i18n';
import { h } from '../dom';

export interface ChartData {
  ids: string[];
  dx: Float64Array;
  dy: Float64Array;
  dz: Float64Array;
  /** Points out of the fit are drawn apart (their |d| hollow, no bars) and do not set the scale. */
  inFit: boolean[];
}

export interface ChartOptions {
  /** Drawn above the chart by us, not by uPlot, so user text stays marked as data. */
  title: HTMLElement;
  unit: string;
  tolerance: number;
  decimals: number;
  /** Half-height of the y scale; charts compared side by side share it. */
  range: number;
}

/** Half-height that shows every residual of the points in the fit (and their |d|) and the
 * tolerance, with a margin. */
export function chartRange(sets: ChartData[], tolerance: number): number {
  let m = tolerance;
  for (const s of sets) {
    s.ids.forEach((_, i) => {
      if (!s.inFit[i]) return;
      const d = Math.hypot(s.dx[i], s.dy[i], s.dz[i]);
      if (Number.isFinite(d)) m = Math.max(m, d);
    });
  }
  return m > 0 ? m * 1.15 : 1;
}

/** The four columns drawn: bars of dx, dy, dz and |d| of the points in the fit, and the |d| of
 * points out of the fit, held inside the scale so they stay visible. */
function columns(data: ChartData, range: number): Float64Array[] {
  const n = data.ids.length;
  const pick = (arr: Float64Array) => Float64Array.from({ length: n }, (_, i) => (data.inFit[i] ? arr[i] : NaN));
  const d = Float64Array.from({ length: n }, (_, i) => Math.hypot(data.dx[i], data.dy[i], data.dz[i]));
  const dIn = Float64Array.from(d, (v, i) => (data.inFit[i] ? v : NaN));
  const dOut = Float64Array.from(d, (v, i) => (data.inFit[i] ? NaN : Math.min(v, range * 0.97)));
  return [pick(data.dx), pick(data.dy), pick(data.dz), dIn, dOut];
}

/** dx, dy, dz, |d| and out of the fit; the same colours are in styles.css for the key. */
const COLORS = ['#1f5fa8', '#d0731d', '#2e8b57'];
const D_COLOR = '#1b1f24';
const OUT_COLOR = '#8a939c';
const BAR = 0.26;
/** Width of the y axis at screen scale; styles.css indents the title by it to centre it over the plot. */
const Y_AXIS = 60;

function build(t: T, data: ChartData, o: ChartOptions, target: HTMLElement, scale: number): uPlot {
  const n = data.ids.length;
  const xs = Float64Array.from({ length: n }, (_, i) => i + 1);
  const value = (_u: uPlot, v: number | null) => (v === null || !Number.isFinite(v) ? '' : fixed(v, o.decimals));
  const series = (label: string, k: number): uPlot.Series => ({
    label,
    fill: COLORS[k],
    stroke: COLORS[k],
    width: 0,
    value,
    points: { show: false },
    paths: uPlot.paths.bars!({
      disp: {
        x0: { unit: 1, values: () => Array.from(xs, (x) => x + (k - 1) * BAR - BAR / 2) },
        size: { unit: 1, values: () => Array.from(xs, () => BAR * 0.92) },
      },
    }),
  });
  const font = `${12 * scale}px system-ui, sans-serif`;
  const axis = { font, stroke: '#222', grid: { stroke: '#ddd', width: scale }, ticks: { stroke: '#999', width: scale } };
  const tolerance = (u: uPlot) => {
    if (!(o.tolerance > 0)) return;
    const ctx = u.ctx;
    ctx.save();
    ctx.strokeStyle = '#b00020';
    ctx.lineWidth = 1.5 * scale * uPlot.pxRatio;
    ctx.setLineDash([6 * scale * uPlot.pxRatio, 4 * scale * uPlot.pxRatio]);
    // Drawn at +tolerance for |d| and at ±tolerance for the components it bounds.
    for (const v of [o.tolerance, -o.tolerance]) {
      const y = u.valToPos(v, 'y', true);
      ctx.beginPath();
      ctx.moveTo(u.bbox.left, y);
      ctx.lineTo(u.bbox.left + u.bbox.width, y);
      ctx.stroke();
    }
    ctx.restore();
  };
  return new uPlot(
    {
      width: 720 * scale,
      height: 300 * scale,
      legend: { show: scale === 1, live: true },
      cursor: { show: scale === 1, drag: { x: false, y: false } },
      scales: { x: { time: false, range: [0.5, n + 0.5] }, y: { range: [-o.range, o.range] } },
      axes: [
        { ...axis, label: t('chart.point'), labelFont: font, splits: () => Array.from(xs), values: (_u, splits) => splits.map((v) => data.ids[v - 1] ?? '') },
        { ...axis, label: t('chart.axis', { unit: o.unit }), labelFont: font, size: Y_AXIS * scale, values: (_u, splits) => splits.map((v) => fixed(v, o.decimals)) },
      ],
      series: [
        // The hover label names the point, not its row number; idle, it is blank.
        { label: t('chart.point'), value: (_u, v) => (v === null ? '' : (data.ids[Math.round(v) - 1] ?? '')) },
        series(t('residuals.dx'), 0),
        series(t('residuals.dy'), 1),
        series(t('residuals.dz'), 2),
        { label: t('residuals.d'), stroke: D_COLOR, width: 0, value, points: { show: true, size: 7 * scale, fill: D_COLOR, stroke: D_COLOR }, paths: () => null },
        { label: t('chart.outOfFit'), stroke: OUT_COLOR, width: 0, value, points: { show: true, size: 7 * scale, fill: '#fff', stroke: OUT_COLOR, width: 1.5 * scale }, paths: () => null },
      ],
      hooks: { draw: [tolerance] },
    },
    [xs, ...columns(data, o.range)] as unknown as uPlot.AlignedData,
    target,
  );
}

/** The chart's content in words, for screen readers and as the canvas's text alternative. */
function describe(t: T, data: ChartData, o: ChartOptions): string {
  const worst = (arr: Float64Array) => {
    let k = -1;
    arr.forEach((v, i) => {
      if (Number.isFinite(v) && (k < 0 || Math.abs(v) > Math.abs(arr[k]))) k = i;
    });
    return k < 0 ? '—' : `${fixed(arr[k], o.decimals)} ${o.unit} (${data.ids[k]})`;
  };
  return t('chart.summary', { count: data.ids.length, x: worst(data.dx), y: worst(data.dy), z: worst(data.dz) });
}

export interface ChartHandle {
  element: HTMLElement;
  destroy(): void;
}

export function errorChart(t: T, data: ChartData, o: ChartOptions, testId = 'chart'): ChartHandle {
  const screen = h('div', { class: 'chart-screen no-print', attrs: { 'aria-hidden': 'true' } });
  const print = h('div', { class: 'chart-print print-only', attrs: { 'aria-hidden': 'true' } });
  const key = h('ul', { class: 'chart-key', attrs: { 'aria-hidden': 'true' } },
    (['residuals.dx', 'residuals.dy', 'residuals.dz'] as const).map((k, i) => h('li', {}, h('span', { class: `swatch swatch-${i}` }), t(k))),
    h('li', {}, h('span', { class: 'swatch swatch-d' }), t('residuals.d')),
    data.inFit.some((x) => !x) ? h('li', {}, h('span', { class: 'swatch swatch-out' }), t('chart.outOfFit')) : null,
    o.tolerance > 0 ? h('li', {}, h('span', { class: 'swatch tolerance-line' }), t('chart.tolerance', { value: `${fixed(o.tolerance, o.decimals)} ${o.unit}` })) : null,
  );
  const element = h('figure', { class: 'chart', attrs: { 'data-testid': testId, role: 'img', 'aria-label': describe(t, data, o) } },
    h('div', { class: 'chart-title' }, o.title),
    screen,
    print,
    key,
  );
  const plots = [build(t, data, o, screen, 1), build(t, data, o, print, 2)];
  return { element, destroy: () => plots.forEach((p) => p.destroy()) };
}
