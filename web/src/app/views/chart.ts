// Grouped bars of dx, dy and dz per point with |d| and the tolerance band, as in the paper's
// Figs 2-4, drawn as plain SVG: it scales to the page and to paper alike, and the colour key is
// ours (HTML), so it prints. Hovering a point shows its ID and figures; a text summary stands in
// for the picture. Above DECIMATE_ABOVE points the bars become the range of dx, dy and dz per
// pixel column (and the largest |d|), and only the worst and flagged points are drawn one by
// one, so the drawing costs the same at 10⁴ points as at 10⁶.
import { CHART_COLUMNS, POINT_FLAGGED, POINT_IN_FIT, columnRange, niceStep, type ChartPlot, type ChartPoints } from '../../engine/plots';
import { fixed } from '../../lib/format';
import type { T } from '../../i18n/i18n';
import { h } from '../dom';

export { DECIMATE_ABOVE } from '../../engine/plots';

export interface ChartOptions {
  /** Drawn above the chart as HTML, so user text stays marked as data. */
  title: HTMLElement;
  unit: string;
  tolerance: number;
  decimals: number;
  /** Half-height of the y scale (the plot's own, or one that charts side by side share). */
  range: number;
}

/** dx, dy, dz, |d| and out of the fit; the same colours are in styles.css for the key. */
const COLORS = ['#1f5fa8', '#d0731d', '#2e8b57'];
const D_COLOR = '#1b1f24';
const OUT_COLOR = '#8a939c';
const SVG = 'http://www.w3.org/2000/svg';
const W = 720;
const H = 300;
/** Plot area inside the SVG: room for the y axis on the left (styles.css indents the title by
 * the same 60 px) and the point IDs below. */
const BOX = { left: 60, right: 10, top: 10, bottom: 46 };
const BAR = 0.26;

function el(tag: string, attrs: Record<string, string | number>, text?: string): SVGElement {
  const e = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
  if (text !== undefined) e.textContent = text;
  return e;
}

/** The plot's scale: grid, y ticks and axis labels (before the data). */
function axes(t: T, svg: SVGElement, o: ChartOptions, xLabel: string, Y: (v: number) => number): void {
  const pw = W - BOX.left - BOX.right;
  const ph = H - BOX.top - BOX.bottom;
  const step = niceStep(o.range / 2.5);
  for (let v = -Math.floor(o.range / step) * step; v <= o.range + 1e-12; v += step) {
    svg.append(el('line', { x1: BOX.left, x2: W - BOX.right, y1: Y(v), y2: Y(v), stroke: v === 0 ? '#999' : '#e3e6ea' }));
    svg.append(el('text', { x: BOX.left - 6, y: Y(v) + 4, 'text-anchor': 'end', class: 'chart-tick', 'data-raw': 'true' }, fixed(v, o.decimals)));
  }
  svg.append(el('text', { x: 14, y: BOX.top + ph / 2, transform: `rotate(-90 14 ${BOX.top + ph / 2})`, 'text-anchor': 'middle', class: 'chart-label' }, t('chart.axis', { unit: o.unit })));
  svg.append(el('text', { x: BOX.left + pw / 2, y: H - 6, 'text-anchor': 'middle', class: 'chart-label' }, xLabel));
}

/** The tolerance lines and the plot's frame (after the data). */
function frame(svg: SVGElement, o: ChartOptions, Y: (v: number) => number): void {
  const pw = W - BOX.left - BOX.right;
  const ph = H - BOX.top - BOX.bottom;
  if (o.tolerance > 0) {
    for (const v of [o.tolerance, -o.tolerance]) {
      svg.append(el('line', { x1: BOX.left, x2: W - BOX.right, y1: Y(v), y2: Y(v), stroke: '#b00020', 'stroke-width': 1.5, 'stroke-dasharray': '6 4' }));
    }
  }
  svg.append(el('rect', { x: BOX.left, y: BOX.top, width: pw, height: ph, fill: 'none', stroke: '#d5dae0' }));
}

/** Point j's figures for the hover read-out (IDs and numbers: data, the same in every language);
 * built when hovered, not per point drawn. */
function pointFigures(p: ChartPoints, o: ChartOptions, j: number): string {
  return `${p.ids[j]}: dx ${fixed(p.dx[j], o.decimals)}, dy ${fixed(p.dy[j], o.decimals)}, dz ${fixed(p.dz[j], o.decimals)}, |d| ${fixed(p.d[j], o.decimals)} ${o.unit}`;
}

/** Hover read-outs of the marks under `svg`: one pair of listeners for the whole chart, each
 * mark naming its point in data-j. */
function readOut(svg: SVGElement, p: ChartPoints, o: ChartOptions, readout: HTMLElement): void {
  svg.addEventListener('mouseover', (e) => {
    const j = (e.target as Element).getAttribute?.('data-j');
    if (j !== null && j !== undefined) readout.replaceChildren(pointFigures(p, o, Number(j)));
  });
  svg.addEventListener('mouseout', (e) => {
    if ((e.target as Element).getAttribute?.('data-j') !== null) readout.replaceChildren();
  });
}

/** A few points: grouped bars of dx, dy and dz and |d| per point, every point's ID while they fit. */
function draw(t: T, plot: ChartPlot, o: ChartOptions, readout: HTMLElement): SVGElement {
  const p = plot.points;
  const n = plot.count;
  const pw = W - BOX.left - BOX.right;
  const ph = H - BOX.top - BOX.bottom;
  const X = (x: number) => BOX.left + ((x + 0.5) / Math.max(n, 1)) * pw;
  const Y = (v: number) => BOX.top + ph / 2 - (v / o.range) * (ph / 2);
  const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, width: W, height: H, class: 'bars-chart' });
  axes(t, svg, o, t('chart.point'), Y);
  // Every ID while they fit; beyond that every k-th.
  const every = Math.max(1, Math.ceil(n / 40));
  const slot = pw / Math.max(n, 1);
  for (let j = 0; j < p.index.length; j++) {
    const i = p.index[j];
    const used = (p.mask[j] & POINT_IN_FIT) !== 0;
    const g = el('g', { class: 'chart-point' });
    if (used) {
      [p.dx[j], p.dy[j], p.dz[j]].forEach((v, k) => {
        if (!Number.isFinite(v)) return;
        const x = X(i) + ((k - 1) * BAR - BAR / 2 + 0.04) * slot;
        const y0 = Y(Math.max(v, 0));
        const y1 = Y(Math.min(v, 0));
        g.append(el('rect', { x, y: y0, width: BAR * 0.92 * slot, height: Math.max(y1 - y0, 0.5), fill: COLORS[k] }));
      });
    }
    const d = p.d[j];
    if (Number.isFinite(d)) {
      // Points out of the fit are held inside the scale so they stay visible.
      g.append(used
        ? el('circle', { cx: X(i), cy: Y(d), r: 3.2, fill: D_COLOR })
        : el('circle', { cx: X(i), cy: Y(Math.min(d, o.range * 0.97)), r: 3.2, fill: '#fff', stroke: OUT_COLOR, 'stroke-width': 1.5 }));
    }
    // A transparent column over the point catches the hover for the read-out.
    g.append(el('rect', { x: X(i) - slot / 2, y: BOX.top, width: slot, height: ph, fill: 'transparent', 'data-j': j }));
    svg.append(g);
    if (i % every === 0) svg.append(el('text', { x: X(i), y: BOX.top + ph + 16, 'text-anchor': 'middle', class: 'chart-tick', 'data-raw': 'true' }, p.ids[j]));
  }
  readOut(svg, p, o, readout);
  frame(svg, o, Y);
  return svg;
}

const FLAG_COLOR = '#b00020';
const round1 = (v: number) => Math.round(v * 10) / 10;

/**
 * The chart of many points: per pixel column the range of dx, dy and dz (from 0, as the bars
 * are) and the largest |d| of the points in the fit, and one by one the worst points and the
 * flagged ones (out of the fit, over the tolerance or rejected), each with its hover read-out;
 * hovering elsewhere reads out the column. A few hundred SVG nodes at any n, from the plot the
 * engine reduced.
 */
function drawDecimated(t: T, plot: ChartPlot, o: ChartOptions, readout: HTMLElement): SVGElement {
  const columns = plot.columns as NonNullable<ChartPlot['columns']>;
  const n = plot.count;
  const p = plot.points;
  const pw = W - BOX.left - BOX.right;
  const ph = H - BOX.top - BOX.bottom;
  const cols = CHART_COLUMNS;
  const colW = pw / cols;
  const X = (x: number) => BOX.left + ((x + 0.5) / n) * pw;
  const Y = (v: number) => BOX.top + ph / 2 - (v / o.range) * (ph / 2);
  const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, width: W, height: H, class: 'bars-chart decimated' });
  axes(t, svg, o, t('chart.pointNumber'), Y);
  // Point numbers along the x axis, at a round step.
  const step = Math.max(1, niceStep(n / 6));
  // The last number may stand at the right edge: it ends there rather than running past it.
  for (let k = step; k <= n; k += step) svg.append(el('text', { x: X(k - 1), y: BOX.top + ph + 16, 'text-anchor': X(k - 1) > W - BOX.right - 20 ? 'end' : 'middle', class: 'chart-tick', 'data-raw': 'true' }, String(k)));

  const ranges = [columns.dx, columns.dy, columns.dz];
  const dMax = columns.dMax;
  ranges.forEach((r, k) => {
    let path = '';
    const x = (c: number) => (BOX.left + c * colW + ((k + 0.5) * colW) / 3).toFixed(2);
    for (let c = 0; c < cols; c++) {
      if (Number.isNaN(r.min[c])) continue;
      const top = Y(Math.max(r.max[c], 0));
      const bottom = Math.max(Y(Math.min(r.min[c], 0)), top + 0.5);
      path += `M${x(c)} ${round1(top)}V${round1(bottom)}`;
    }
    if (path) svg.append(el('path', { d: path, stroke: COLORS[k], 'stroke-width': ((colW / 3) * 0.92).toFixed(2), fill: 'none', class: 'chart-range' }));
  });
  let top = '';
  for (let c = 0; c < cols; c++) if (!Number.isNaN(dMax[c])) top += `M${(BOX.left + c * colW).toFixed(2)} ${round1(Y(dMax[c]))}h${colW.toFixed(2)}`;
  if (top) svg.append(el('path', { d: top, stroke: D_COLOR, 'stroke-width': 1.5, fill: 'none', class: 'chart-dmax' }));

  // The column read-out: one listener for the whole plot, under the points' own.
  const hit = el('rect', { x: BOX.left, y: BOX.top, width: pw, height: ph, fill: 'transparent' });
  const range = (r: { min: Float64Array; max: Float64Array }, c: number) => (Number.isNaN(r.min[c]) ? '—' : `${fixed(r.min[c], o.decimals)} … ${fixed(r.max[c], o.decimals)}`);
  hit.addEventListener('mousemove', (e) => {
    const box = (svg as SVGGraphicsElement).getBoundingClientRect();
    const x = ((e.clientX - box.left) / (box.width || W)) * W;
    const c = Math.min(cols - 1, Math.max(0, Math.floor((x - BOX.left) / colW)));
    const [from, to] = columnRange(c, n, cols);
    readout.replaceChildren(t('chart.column', { from: from + 1, to, dx: range(ranges[0], c), dy: range(ranges[1], c), dz: range(ranges[2], c), d: Number.isNaN(dMax[c]) ? '—' : fixed(dMax[c], o.decimals), unit: o.unit }));
  });
  hit.addEventListener('mouseleave', () => readout.replaceChildren());
  svg.append(hit);

  // The marked points, smallest |d| first so that the worst lie on top.
  for (let j = 0; j < p.index.length; j++) {
    const i = p.index[j];
    const used = (p.mask[j] & POINT_IN_FIT) !== 0;
    const flag = (p.mask[j] & POINT_FLAGGED) !== 0;
    const cx = X(i);
    const cy = Y(used ? p.d[j] : Math.min(p.d[j], o.range * 0.97));
    const g = el('g', { class: 'chart-point', 'data-index': i });
    g.append(used
      ? el('circle', { cx, cy, r: 3.2, fill: flag ? FLAG_COLOR : D_COLOR })
      : el('circle', { cx, cy, r: 3.2, fill: '#fff', stroke: OUT_COLOR, 'stroke-width': 1.5 }));
    g.append(el('circle', { cx, cy, r: 7, fill: 'transparent', 'data-j': j }));
    svg.append(g);
  }
  readOut(svg, p, o, readout);
  // The worst point in the fit by name.
  if (plot.worst >= 0) {
    const j = plot.worst;
    const x = X(p.index[j]);
    svg.append(el('text', { x: Math.min(x + 6, W - BOX.right - 2), y: Math.max(Y(p.d[j]) - 6, BOX.top + 10), 'text-anchor': x > W - 120 ? 'end' : 'start', class: 'chart-tick chart-worst', 'data-raw': 'true' }, p.ids[j]));
  }
  frame(svg, o, Y);
  return svg;
}

/** The chart's content in words, for screen readers and as the picture's text alternative. */
function describe(t: T, plot: ChartPlot, o: ChartOptions): string {
  const [x, y, z] = plot.extremes.map((e) => (e ? `${fixed(e.value, o.decimals)} ${o.unit} (${e.id})` : '—'));
  return t('chart.summary', { count: plot.count, x, y, z });
}

/**
 * The per-axis chart of one set of residuals from its plot (engine/plots.ts), drawn decimated
 * above DECIMATE_ABOVE points. `testId` names the figure for the tests (charts compared side by
 * side have their own).
 */
export function errorChart(t: T, plot: ChartPlot, o: ChartOptions, testId = 'chart'): HTMLElement {
  const n = plot.count;
  const readout = h('p', { class: 'chart-readout no-print', attrs: { 'aria-hidden': 'true' } });
  const picture = h('div', { class: 'chart-picture', attrs: { 'aria-hidden': 'true' } });
  const many = plot.columns !== null;
  picture.append(many ? drawDecimated(t, plot, o, readout) : draw(t, plot, o, readout));
  const key = h('ul', { class: 'chart-key', attrs: { 'aria-hidden': 'true' } },
    (['residuals.dx', 'residuals.dy', 'residuals.dz'] as const).map((k, i) => h('li', {}, h('span', { class: `swatch swatch-${i}` }), t(k))),
    many ? h('li', {}, h('span', { class: 'swatch swatch-dmax' }), t('chart.dMax')) : null,
    h('li', {}, h('span', { class: 'swatch swatch-d' }), t('residuals.d')),
    many && plot.flagged > 0 ? h('li', {}, h('span', { class: 'swatch swatch-flag' }), t('chart.flagged')) : null,
    plot.outOfFit ? h('li', {}, h('span', { class: 'swatch swatch-out' }), t('chart.outOfFit')) : null,
    o.tolerance > 0 ? h('li', {}, h('span', { class: 'swatch tolerance-line' }), t('chart.tolerance', { value: `${fixed(o.tolerance, o.decimals)} ${o.unit}` })) : null,
  );
  return h('figure', { class: 'chart', attrs: { 'data-testid': testId, 'data-decimated': many ? 'true' : undefined, role: 'img', 'aria-label': describe(t, plot, o) } },
    h('div', { class: 'chart-title' }, o.title),
    picture,
    readout,
    key,
    many
      ? h('p', { class: 'hint chart-note', attrs: { 'data-testid': `${testId}-note` } },
          t('chart.decimated', { count: n, per: Math.round(n / CHART_COLUMNS), marked: plot.points.index.length }),
          plot.flaggedShown < plot.flagged ? ` ${t('chart.capped', { flagged: plot.flagged, shown: plot.flaggedShown })}` : null,
        )
      : null,
  );
}
