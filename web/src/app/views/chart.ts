// Grouped bars of dx, dy and dz per point with |d| and the tolerance band, as in the paper's
// Figs 2-4, drawn as plain SVG: it scales to the page and to paper alike, and the colour key is
// ours (HTML), so it prints. Hovering a point shows its ID and figures; a text summary stands in
// for the picture.
import { fixed } from '../../lib/format';
import type { T } from '../../i18n/i18n';
import { h } from '../dom';
import { niceStep } from './vectors';
export interface ChartData {
  ids: string[];
  dx: Float64Array;
  dy: Float64Array;
  dz: Float64Array;
  /** Points out of the fit are drawn apart (their |d| hollow, no bars) and do not set the scale. */
  inFit: boolean[];
}

export interface ChartOptions {
  /** Drawn above the chart as HTML, so user text stays marked as data. */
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

function draw(t: T, data: ChartData, o: ChartOptions, readout: HTMLElement): SVGElement {
  const n = data.ids.length;
  const [dx, dy, dz, dIn, dOut] = columns(data, o.range);
  const pw = W - BOX.left - BOX.right;
  const ph = H - BOX.top - BOX.bottom;
  const X = (x: number) => BOX.left + ((x + 0.5) / Math.max(n, 1)) * pw;
  const Y = (v: number) => BOX.top + ph / 2 - (v / o.range) * (ph / 2);
  const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, width: W, height: H, class: 'bars-chart' });
  const step = niceStep(o.range / 2.5);
  for (let v = -Math.floor(o.range / step) * step; v <= o.range + 1e-12; v += step) {
    svg.append(el('line', { x1: BOX.left, x2: W - BOX.right, y1: Y(v), y2: Y(v), stroke: v === 0 ? '#999' : '#e3e6ea' }));
    svg.append(el('text', { x: BOX.left - 6, y: Y(v) + 4, 'text-anchor': 'end', class: 'chart-tick', 'data-raw': 'true' }, fixed(v, o.decimals)));
  }
  svg.append(el('text', { x: 14, y: BOX.top + ph / 2, transform: `rotate(-90 14 ${BOX.top + ph / 2})`, 'text-anchor': 'middle', class: 'chart-label' }, t('chart.axis', { unit: o.unit })));
  svg.append(el('text', { x: BOX.left + pw / 2, y: H - 6, 'text-anchor': 'middle', class: 'chart-label' }, t('chart.point')));
  // Every ID while they fit; beyond that every k-th.
  const every = Math.max(1, Math.ceil(n / 40));
  const slot = pw / Math.max(n, 1);
  data.ids.forEach((id, i) => {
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
    const figures = `${id}: dx ${fixed(data.dx[i], o.decimals)}, dy ${fixed(data.dy[i], o.decimals)}, dz ${fixed(data.dz[i], o.decimals)}, |d| ${fixed(Math.hypot(data.dx[i], data.dy[i], data.dz[i]), o.decimals)} ${o.unit}`;
    hit.addEventListener('mouseenter', () => readout.replaceChildren(figures));
    hit.addEventListener('mouseleave', () => readout.replaceChildren());
    g.append(hit);
    svg.append(g);
    if (i % every === 0) svg.append(el('text', { x: X(i), y: BOX.top + ph + 16, 'text-anchor': 'middle', class: 'chart-tick', 'data-raw': 'true' }, id));
  });
  if (o.tolerance > 0) {
    for (const v of [o.tolerance, -o.tolerance]) {
      svg.append(el('line', { x1: BOX.left, x2: W - BOX.right, y1: Y(v), y2: Y(v), stroke: '#b00020', 'stroke-width': 1.5, 'stroke-dasharray': '6 4' }));
    }
  }
  svg.append(el('rect', { x: BOX.left, y: BOX.top, width: pw, height: ph, fill: 'none', stroke: '#d5dae0' }));
  return svg;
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

export function errorChart(t: T, data: ChartData, o: ChartOptions, testId = 'chart'): HTMLElement {
  const readout = h('p', { class: 'chart-readout no-print', attrs: { 'aria-hidden': 'true' } });
  const picture = h('div', { class: 'chart-picture', attrs: { 'aria-hidden': 'true' } });
  picture.append(draw(t, data, o, readout));
  const key = h('ul', { class: 'chart-key', attrs: { 'aria-hidden': 'true' } },
    (['residuals.dx', 'residuals.dy', 'residuals.dz'] as const).map((k, i) => h('li', {}, h('span', { class: `swatch swatch-${i}` }), t(k))),
    h('li', {}, h('span', { class: 'swatch swatch-d' }), t('residuals.d')),
    data.inFit.some((x) => !x) ? h('li', {}, h('span', { class: 'swatch swatch-out' }), t('chart.outOfFit')) : null,
    o.tolerance > 0 ? h('li', {}, h('span', { class: 'swatch tolerance-line' }), t('chart.tolerance', { value: `${fixed(o.tolerance, o.decimals)} ${o.unit}` })) : null,
  );
  return h('figure', { class: 'chart', attrs: { 'data-testid': testId, role: 'img', 'aria-label': describe(t, data, o) } },
    h('div', { class: 'chart-title' }, o.title),
    picture,
    readout,
    key,
  );
}
