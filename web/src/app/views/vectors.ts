// The residual vector plot: the common points in plan (XY) and elevation (XZ) at their A
// coordinates, each with its residual B′ − A as an arrow, exaggerated by a stated factor so that
// the largest arrow is about a fifth of the plot. Points out of the fit are drawn hollow with a
// dashed arrow; the worst point in the fit is labelled. Plain SVG, so it prints as it shows.
import { h, nextId } from '../dom';
import type { Ctx, Section } from '../view';

const SVG = 'http://www.w3.org/2000/svg';
const W = 420;
const H = 300;
const PAD = 28;

function el(tag: string, attrs: Record<string, string | number>, text?: string): SVGElement {
  const e = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
  if (text !== undefined) e.textContent = text;
  return e;
}

/** 1, 2 or 5 times a power of ten, the nearest to x on a log scale. */
export function niceStep(x: number): number {
  if (!(x > 0) || !Number.isFinite(x)) return 1;
  const p = 10 ** Math.floor(Math.log10(x));
  const steps = [1, 2, 5, 10].map((m) => m * p);
  return steps.reduce((best, s) => (Math.abs(Math.log(s / x)) < Math.abs(Math.log(best / x)) ? s : best));
}

export interface VectorData {
  ids: string[];
  /** A coordinates and residuals, x, y, z per point, in the input unit. */
  at: Float64Array;
  residuals: Float64Array;
  inFit: boolean[];
  worst: number;
}

/** The exaggeration that makes the largest residual about a fifth of the points' extent. */
export function exaggeration(d: VectorData): number {
  let extent = 0;
  let largest = 0;
  for (let k = 0; k < 3; k++) {
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = 0; i < d.ids.length; i++) {
      lo = Math.min(lo, d.at[3 * i + k]);
      hi = Math.max(hi, d.at[3 * i + k]);
    }
    extent = Math.max(extent, hi - lo);
  }
  for (let i = 0; i < d.ids.length; i++) {
    if (d.inFit[i]) largest = Math.max(largest, Math.hypot(d.residuals[3 * i], d.residuals[3 * i + 1], d.residuals[3 * i + 2]));
  }
  return largest > 0 && extent > 0 ? niceStep((0.2 * extent) / largest) : 1;
}

function panel(d: VectorData, axes: [number, number], title: string, k: number, label: (i: number) => boolean): SVGElement {
  // Marker ids unique in the document, which may hold several calculators and both panels.
  const ids = { fit: nextId('arrow'), worst: nextId('arrow'), out: nextId('arrow') };
  const [u, v] = axes;
  const xs = d.ids.map((_, i) => d.at[3 * i + u]);
  const ys = d.ids.map((_, i) => d.at[3 * i + v]);
  // The panel holds the points and the arrow tips.
  const tipX = xs.map((x, i) => x + k * d.residuals[3 * i + u]);
  const tipY = ys.map((y, i) => y + k * d.residuals[3 * i + v]);
  // Tips of points out of the fit do not size the panel (their arrows may be long); they are clipped.
  const fitX = tipX.filter((_, i) => d.inFit[i]);
  const fitY = tipY.filter((_, i) => d.inFit[i]);
  const [x0, x1] = [Math.min(...xs, ...fitX), Math.max(...xs, ...fitX)];
  const [y0, y1] = [Math.min(...ys, ...fitY), Math.max(...ys, ...fitY)];
  const scale = Math.min((W - 2 * PAD) / (x1 - x0 || 1), (H - 2 * PAD) / (y1 - y0 || 1));
  const cx = (x0 + x1) / 2;
  const cy = (y0 + y1) / 2;
  const X = (x: number) => W / 2 + (x - cx) * scale;
  const Y = (y: number) => H / 2 - (y - cy) * scale;
  const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, width: W, height: H, class: 'vectors', role: 'img', 'aria-label': title });
  svg.append(el('rect', { x: 0.5, y: 0.5, width: W - 1, height: H - 1, fill: 'none', stroke: '#d5dae0' }));
  svg.append(el('text', { x: 8, y: 16, class: 'vector-title' }, title));
  const axisName = (i: number) => 'xyz'[i];
  // Axis symbols and point IDs are data, the same in every language.
  svg.append(el('text', { x: W - 8, y: H - 8, 'text-anchor': 'end', class: 'vector-axis', 'data-raw': 'true' }, `${axisName(u)} →`));
  svg.append(el('text', { x: 8, y: H - 8, class: 'vector-axis', 'data-raw': 'true' }, `↑ ${axisName(v)}`));
  d.ids.forEach((id, i) => {
    const [px, py, qx, qy] = [X(xs[i]), Y(ys[i]), X(tipX[i]), Y(tipY[i])];
    const used = d.inFit[i];
    const colour = i === d.worst ? '#b00020' : used ? '#1f5fa8' : '#8a939c';
    svg.append(el('line', { x1: px, y1: py, x2: qx, y2: qy, stroke: colour, 'stroke-width': 1.6, 'stroke-dasharray': used ? 'none' : '4 3', 'marker-end': `url(#${used ? (i === d.worst ? ids.worst : ids.fit) : ids.out})` }));
    svg.append(el('circle', { cx: px, cy: py, r: 3, fill: used ? colour : '#fff', stroke: colour, 'stroke-width': 1.2 }));
    if (label(i)) svg.append(el('text', { x: px + 5, y: py - 5, class: i === d.worst ? 'vector-worst' : 'vector-label', 'data-raw': 'true' }, id));
  });
  const defs = el('defs', {});
  for (const [name, colour] of [['fit', '#1f5fa8'], ['worst', '#b00020'], ['out', '#8a939c']] as const) {
    const m = el('marker', { id: ids[name], viewBox: '0 0 8 8', refX: 7, refY: 4, markerWidth: 5, markerHeight: 5, orient: 'auto-start-reverse' });
    m.append(el('path', { d: 'M0,0 L8,4 L0,8 z', fill: colour }));
    defs.append(m);
  }
  svg.prepend(defs);
  return svg;
}

function render(c: Ctx): HTMLElement {
  const { t, result } = c;
  const section = h('section', { class: 'vectors-section', attrs: { 'aria-labelledby': 'vectors-title', 'data-testid': 'vectors' } }, h('h2', { id: 'vectors-title' }, t('vectors.title')));
  const fit = result.fit?.ok ? result.fit.value : null;
  const a = result.frames[0]?.ok ? result.frames[0].value : null;
  if (!fit || !a || !result.pairing?.ok) return section;
  const pairs = result.pairing.value.pairs;
  const data: VectorData = {
    ids: pairs.map((p) => p.id),
    at: Float64Array.from(pairs.flatMap((p) => a.points[p.a].xyz)),
    residuals: fit.report.residuals,
    inFit: fit.report.inFit,
    worst: fit.worst,
  };
  const k = exaggeration(data);
  // Every ID while they stay legible; beyond that only the worst point's.
  const label = (i: number) => pairs.length <= 30 || i === data.worst;
  section.append(
    h('p', { class: 'hint' }, t('vectors.caption', { factor: String(k) })),
    h('div', { class: 'vector-panels' },
      panel(data, [0, 1], t('vectors.plan'), k, label) as unknown as HTMLElement,
      panel(data, [0, 2], t('vectors.elevation'), k, label) as unknown as HTMLElement,
    ),
    h('p', { class: 'hint' }, t('vectors.key')),
  );
  return section;
}

export const vectors: Section = {
  deps: (c) => [c.lang, c.result.fit, c.result.pairing],
  render,
};
