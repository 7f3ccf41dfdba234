// Grouped bars of dx, dy and dz per point with |d| and the tolerance band, as in the paper's
// Figs 2-4, drawn as plain SVG: it scales to the page and to paper alike, and the colour key is
// ours (HTML), so it prints. Hovering a point shows its ID and figures; a text summary stands in
// for the picture. Above DECIMATE_ABOVE points the bars become the range of dx, dy and dz per
// pixel column (and the largest |d|), and only the worst and flagged points are drawn one by
// one, so the drawing costs the same at 10⁴ points as at 10⁶.
import { IN_FIT, REJECTED } from '../../engine/residuals';
import { fixed } from '../../lib/format';
import { packedAt, type PackedStrings } from '../../lib/packed';
import type { T } from '../../i18n/i18n';
import { h } from '../dom';
import { columnRange, minMaxColumns, worstK } from '../../engine/decimate';
import { niceStep } from './vectors';

/** The points of one chart as columns, one entry per point in the order drawn (the pairing's):
 * the residual table's own arrays can be passed as they are. */
export interface ChartData {
  ids: PackedStrings;
  dx: Float64Array;
  dy: Float64Array;
  dz: Float64Array;
  /** Bits of engine/residuals: IN_FIT (points out of the fit are drawn apart, their |d| hollow,
   * no bars, and do not set the scale) and REJECTED (always drawn one by one). Whether a point
   * is over the tolerance is read from this chart's own |d|. */
  flags: Uint8Array;
}

/** Above this many points the chart is drawn decimated: a bar is then under 1.5 px wide anyway,
 * and the per-point drawing costs about 65 ms per 1000 points and chart in Chromium. */
export const DECIMATE_ABOVE = 500;
/** Points in the fit with the largest |d| drawn one by one in the decimated chart. */
const WORST = 10;
/** At most this many flagged points (out of the fit, over the tolerance, rejected) drawn one by
 * one, the largest |d| first. */
const FLAGGED = 100;

export interface ChartOptions {
  /** Drawn above the chart as HTML, so user text stays marked as data. */
  title: HTMLElement;
  unit: string;
  tolerance: number;
  decimals: number;
  /** Half-height of the y scale; charts compared side by side share it. */
  range: number;
}

const inFit = (data: ChartData, i: number) => (data.flags[i] & IN_FIT) !== 0;

/** Half-height that shows every residual of the points in the fit (and their |d|) and the
 * tolerance, with a margin. */
export function chartRange(sets: ChartData[], tolerance: number): number {
  let m = tolerance;
  for (const s of sets) {
    const n = s.dx.length;
    for (let i = 0; i < n; i++) {
      if (!(s.flags[i] & IN_FIT)) continue;
      const d = Math.sqrt(s.dx[i] * s.dx[i] + s.dy[i] * s.dy[i] + s.dz[i] * s.dz[i]);
      if (d > m) m = d;
    }
  }
  return m > 0 && Number.isFinite(m) ? m * 1.15 : 1;
}

/** The four columns drawn: bars of dx, dy, dz and |d| of the points in the fit, and the |d| of
 * points out of the fit, held inside the scale so they stay visible. */
function columns(data: ChartData, range: number): Float64Array[] {
  const n = data.dx.length;
  const pick = (arr: Float64Array) => Float64Array.from({ length: n }, (_, i) => (inFit(data, i) ? arr[i] : NaN));
  const d = Float64Array.from({ length: n }, (_, i) => Math.hypot(data.dx[i], data.dy[i], data.dz[i]));
  const dIn = Float64Array.from(d, (v, i) => (inFit(data, i) ? v : NaN));
  const dOut = Float64Array.from(d, (v, i) => (inFit(data, i) ? NaN : Math.min(v, range * 0.97)));
  return [pick(data.dx), pick(data.dy), pick(data.dz), dIn, dOut];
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

/** One point's figures for the hover read-out (IDs and numbers: data, the same in every language). */
function pointFigures(data: ChartData, o: ChartOptions, i: number): string {
  return `${packedAt(data.ids, i)}: dx ${fixed(data.dx[i], o.decimals)}, dy ${fixed(data.dy[i], o.decimals)}, dz ${fixed(data.dz[i], o.decimals)}, |d| ${fixed(Math.hypot(data.dx[i], data.dy[i], data.dz[i]), o.decimals)} ${o.unit}`;
}

function draw(t: T, data: ChartData, o: ChartOptions, readout: HTMLElement): SVGElement {
  const n = data.dx.length;
  const [dx, dy, dz, dIn, dOut] = columns(data, o.range);
  const pw = W - BOX.left - BOX.right;
  const ph = H - BOX.top - BOX.bottom;
  const X = (x: number) => BOX.left + ((x + 0.5) / Math.max(n, 1)) * pw;
  const Y = (v: number) => BOX.top + ph / 2 - (v / o.range) * (ph / 2);
  const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, width: W, height: H, class: 'bars-chart' });
  axes(t, svg, o, t('chart.point'), Y);
  // Every ID while they fit; beyond that every k-th.
  const every = Math.max(1, Math.ceil(n / 40));
  const slot = pw / Math.max(n, 1);
  for (let i = 0; i < n; i++) {
    const id = packedAt(data.ids, i);
    const g = el('g', { class: 'chart-point' });
    [dx, dy, dz].forEach((col, k) => {
      const v = col[i];
      if (!Number.isFinite(v)) return;
      const x = X(i) + ((k - 1) * BAR - BAR / 2 + 0.04) * slot;
      const [y0, y1] = [Y(Math.max(v, 0)), Y(Math.min(v, 0))];
      g.append(el('rect', { x, y: y0, width: BAR * 0.92 * slot, height: Math.max(y1 - y0, 0.5), fill: COLORS[k] }));
    });
    if (Number.isFinite(dIn[i])) g.append(el('circle', { cx: X(i), cy: Y(dIn[i]), r: 3.2, fill: D_COLOR }));
    if (Number.isFinite(dOut[i])) g.append(el('circle', { cx: X(i), cy: Y(dOut[i]), r: 3.2, fill: '#fff', stroke: OUT_COLOR, 'stroke-width': 1.5 }));
    // A transparent column over the point catches the hover for the read-out.
    const hit = el('rect', { x: X(i) - slot / 2, y: BOX.top, width: slot, height: ph, fill: 'transparent' });
    const figures = pointFigures(data, o, i);
    hit.addEventListener('mouseenter', () => readout.replaceChildren(figures));
    hit.addEventListener('mouseleave', () => readout.replaceChildren());
    g.append(hit);
    svg.append(g);
    if (i % every === 0) svg.append(el('text', { x: X(i), y: BOX.top + ph + 16, 'text-anchor': 'middle', class: 'chart-tick', 'data-raw': 'true' }, id));
  }
  frame(svg, o, Y);
  return svg;
}

/** What the decimated chart drew one by one, for its note. */
interface Decimated {
  svg: SVGElement;
  /** Points per column, about. */
  per: number;
  marked: number;
  /** Points out of the fit, over the tolerance or rejected, and how many of them are drawn. */
  flagged: number;
  flaggedShown: number;
}

const FLAG_COLOR = '#b00020';
const round1 = (v: number) => Math.round(v * 10) / 10;

/**
 * The chart of many points: per pixel column the range of dx, dy and dz (from 0, as the bars
 * are) and the largest |d| of the points in the fit, and one by one the WORST largest |d| and
 * up to FLAGGED points out of the fit, over the tolerance or rejected, each with its hover
 * read-out; hovering elsewhere reads out the column. A few thousand SVG nodes at any n.
 */
function drawDecimated(t: T, data: ChartData, o: ChartOptions, readout: HTMLElement): Decimated {
  const n = data.dx.length;
  const pw = W - BOX.left - BOX.right;
  const ph = H - BOX.top - BOX.bottom;
  const cols = Math.floor(pw / 3);
  const colW = pw / cols;
  const X = (x: number) => BOX.left + ((x + 0.5) / n) * pw;
  const Y = (v: number) => BOX.top + ph / 2 - (v / o.range) * (ph / 2);
  const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, width: W, height: H, class: 'bars-chart decimated' });
  axes(t, svg, o, t('chart.pointNumber'), Y);
  // Point numbers along the x axis, at a round step.
  const step = Math.max(1, niceStep(n / 6));
  for (let k = step; k <= n; k += step) svg.append(el('text', { x: X(k - 1), y: BOX.top + ph + 16, 'text-anchor': 'middle', class: 'chart-tick', 'data-raw': 'true' }, String(k)));

  const ranges = [data.dx, data.dy, data.dz].map((a) => minMaxColumns(a, cols, data.flags, IN_FIT));
  const d = new Float64Array(n);
  // Bit 1: in the fit; bit 2: flagged (out of the fit, over the tolerance or rejected).
  const mask = new Uint8Array(n);
  let flagged = 0;
  for (let i = 0; i < n; i++) {
    d[i] = Math.sqrt(data.dx[i] * data.dx[i] + data.dy[i] * data.dy[i] + data.dz[i] * data.dz[i]);
    const used = (data.flags[i] & IN_FIT) !== 0;
    const flag = !used || (data.flags[i] & REJECTED) !== 0 || (o.tolerance > 0 && d[i] > o.tolerance);
    mask[i] = (used ? 1 : 0) | (flag ? 2 : 0);
    if (flag && Number.isFinite(d[i])) flagged++;
  }
  const dMax = minMaxColumns(d, cols, mask, 1).max;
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

  const worst = worstK(d, WORST, mask, 1);
  const marks = worstK(d, FLAGGED, mask, 2);
  // Drawn smallest |d| first, so that the worst lie on top.
  const drawn = [...new Set([...worst, ...marks])].sort((p, q) => d[p] - d[q] || q - p);
  for (const i of drawn) {
    const used = (mask[i] & 1) !== 0;
    const flag = (mask[i] & 2) !== 0;
    const cx = X(i);
    const cy = Y(used ? d[i] : Math.min(d[i], o.range * 0.97));
    const g = el('g', { class: 'chart-point', 'data-index': i });
    g.append(used
      ? el('circle', { cx, cy, r: 3.2, fill: flag ? FLAG_COLOR : D_COLOR })
      : el('circle', { cx, cy, r: 3.2, fill: '#fff', stroke: OUT_COLOR, 'stroke-width': 1.5 }));
    const target = el('circle', { cx, cy, r: 7, fill: 'transparent' });
    const figures = pointFigures(data, o, i);
    target.addEventListener('mouseenter', () => readout.replaceChildren(figures));
    target.addEventListener('mouseleave', () => readout.replaceChildren());
    g.append(target);
    svg.append(g);
  }
  // The worst point in the fit by name.
  if (worst.length) {
    const i = worst[0];
    svg.append(el('text', { x: Math.min(X(i) + 6, W - BOX.right - 2), y: Math.max(Y(d[i]) - 6, BOX.top + 10), 'text-anchor': X(i) > W - 120 ? 'end' : 'start', class: 'chart-tick chart-worst', 'data-raw': 'true' }, packedAt(data.ids, i)));
  }
  frame(svg, o, Y);
  return { svg, per: Math.round(n / cols), marked: drawn.length, flagged, flaggedShown: marks.length };
}

/** The chart's content in words, for screen readers and as the canvas's text alternative. */
function describe(t: T, data: ChartData, o: ChartOptions): string {
  const worst = (arr: Float64Array) => {
    let k = -1;
    let m = -1;
    for (let i = 0; i < arr.length; i++) {
      const v = Math.abs(arr[i]);
      if (v > m && v !== Infinity) [k, m] = [i, v];
    }
    return k < 0 ? '—' : `${fixed(arr[k], o.decimals)} ${o.unit} (${packedAt(data.ids, k)})`;
  };
  return t('chart.summary', { count: data.dx.length, x: worst(data.dx), y: worst(data.dy), z: worst(data.dz) });
}

/**
 * The per-axis chart of one set of residuals, drawn decimated above DECIMATE_ABOVE points.
 * `testId` names the figure for the tests (charts compared side by side have their own).
 */
export function errorChart(t: T, data: ChartData, o: ChartOptions, testId = 'chart'): HTMLElement {
  const n = data.dx.length;
  const readout = h('p', { class: 'chart-readout no-print', attrs: { 'aria-hidden': 'true' } });
  const picture = h('div', { class: 'chart-picture', attrs: { 'aria-hidden': 'true' } });
  const many = n > DECIMATE_ABOVE;
  const dec = many ? drawDecimated(t, data, o, readout) : null;
  picture.append(dec ? dec.svg : draw(t, data, o, readout));
  let out = false;
  for (let i = 0; i < n && !out; i++) out = !(data.flags[i] & IN_FIT);
  const key = h('ul', { class: 'chart-key', attrs: { 'aria-hidden': 'true' } },
    (['residuals.dx', 'residuals.dy', 'residuals.dz'] as const).map((k, i) => h('li', {}, h('span', { class: `swatch swatch-${i}` }), t(k))),
    dec ? h('li', {}, h('span', { class: 'swatch swatch-dmax' }), t('chart.dMax')) : null,
    h('li', {}, h('span', { class: 'swatch swatch-d' }), t('residuals.d')),
    dec && dec.flagged > 0 ? h('li', {}, h('span', { class: 'swatch swatch-flag' }), t('chart.flagged')) : null,
    out ? h('li', {}, h('span', { class: 'swatch swatch-out' }), t('chart.outOfFit')) : null,
    o.tolerance > 0 ? h('li', {}, h('span', { class: 'swatch tolerance-line' }), t('chart.tolerance', { value: `${fixed(o.tolerance, o.decimals)} ${o.unit}` })) : null,
  );
  return h('figure', { class: 'chart', attrs: { 'data-testid': testId, 'data-decimated': many ? 'true' : undefined, role: 'img', 'aria-label': describe(t, data, o) } },
    h('div', { class: 'chart-title' }, o.title),
    picture,
    readout,
    key,
    dec
      ? h('p', { class: 'hint chart-note', attrs: { 'data-testid': `${testId}-note` } },
          t('chart.decimated', { count: n, per: dec.per, marked: dec.marked }),
          dec.flaggedShown < dec.flagged ? ` ${t('chart.capped', { flagged: dec.flagged, shown: dec.flaggedShown })}` : null,
        )
      : null,
  );
}
