// The residual vector plot: the common points in plan (XY) and elevation (XZ) at their A
// coordinates, each with its residual B′ − A as an arrow, exaggerated by a stated factor so that
// the largest arrow is about a fifth of the plot. Points out of the fit are drawn hollow with a
// dashed arrow; the worst point in the fit is labelled. Plain SVG, so it prints as it shows.
// Above ALL_ARROWS points a bounded number of arrows is drawn: the largest |d| always, the points
// out of the fit, and an even sample of the rest in list order; every point still sizes the plot
// and the plot says how many arrows of how many it shows. The A coordinates are the fit report's
// B′ − (B′ − A): the parsed lists need not be at hand (they stay in the worker).
import { IN_FIT } from '../../engine/residuals';
import { packedAt, type PackedStrings } from '../../lib/packed';
import { append, h, nextId } from '../dom';
import type { Ctx, Section } from '../view';
import { drawnPoints, worstK } from '../../engine/decimate';

/** Up to this many points every arrow is drawn. */
export const ALL_ARROWS = 600;
/** Up to this many points each arrow is an element of its own (a line with a marker); above,
 * the arrows of a kind are one path, so that a redraw costs a handful of nodes. */
const SEPARATE_ARROWS = 200;
/** Arrows drawn above ALL_ARROWS: the WORST_ARROWS largest |d| in the fit, up to OUT_ARROWS out
 * of the fit, and the sample of the rest. */
const ARROW_BUDGET = 600;
const WORST_ARROWS = 50;
const OUT_ARROWS = 50;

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
  ids: PackedStrings;
  /** B′ (B transformed into A) and the residuals B′ − A, x, y, z per point, in the input unit;
   * A is their difference. */
  transformed: Float64Array;
  residuals: Float64Array;
  /** IN_FIT per point (engine/residuals). */
  flags: Uint8Array;
  worst: number;
}

const count = (d: VectorData) => d.residuals.length / 3;
const used = (d: VectorData, i: number) => (d.flags[i] & IN_FIT) !== 0;
/** Coordinate k of point i in A. */
const at = (d: VectorData, i: number, k: number) => d.transformed[3 * i + k] - d.residuals[3 * i + k];

/** The exaggeration that makes the largest residual about a fifth of the points' extent. */
export function exaggeration(d: VectorData): number {
  const n = count(d);
  const { transformed: b, residuals: e } = d;
  let extent = 0;
  let largest = 0;
  for (let k = 0; k < 3; k++) {
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = k; i < 3 * n; i += 3) {
      const v = b[i] - e[i];
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
    extent = Math.max(extent, hi - lo);
  }
  for (let i = 0; i < n; i++) {
    if (!(d.flags[i] & IN_FIT)) continue;
    const x = e[3 * i];
    const y = e[3 * i + 1];
    const z = e[3 * i + 2];
    const len = Math.sqrt(x * x + y * y + z * z);
    if (len > largest) largest = len;
  }
  return largest > 0 && extent > 0 ? niceStep((0.2 * extent) / largest) : 1;
}

/** Per axis the lowest and highest of the points in A and of the arrow tips of the points in
 * the fit (exaggerated by k): what a panel must hold. [lo x, hi x, lo y, hi y, lo z, hi z]. */
function bounds(d: VectorData, k: number): Float64Array {
  const n = count(d);
  const { transformed: b, residuals: e, flags } = d;
  const out = new Float64Array([Infinity, -Infinity, Infinity, -Infinity, Infinity, -Infinity]);
  for (let a = 0; a < 3; a++) {
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = 0; i < n; i++) {
      const j = 3 * i + a;
      const v = b[j] - e[j];
      if (v < lo) lo = v;
      if (v > hi) hi = v;
      if (flags[i] & IN_FIT) {
        const tip = v + k * e[j];
        if (tip < lo) lo = tip;
        if (tip > hi) hi = tip;
      }
    }
    out[2 * a] = lo;
    out[2 * a + 1] = hi;
  }
  return out;
}

/** The points whose arrows are drawn, ascending: all of them up to ALL_ARROWS, else the worst,
 * those out of the fit and an even sample (deterministic). */
export function arrowsDrawn(d: VectorData): Uint32Array {
  const n = count(d);
  if (n <= ALL_ARROWS) return Uint32Array.from({ length: n }, (_, i) => i);
  const len = new Float64Array(n);
  const out = new Uint8Array(n);
  const e = d.residuals;
  for (let i = 0; i < n; i++) {
    const x = e[3 * i];
    const y = e[3 * i + 1];
    const z = e[3 * i + 2];
    len[i] = Math.sqrt(x * x + y * y + z * z);
    out[i] = d.flags[i] & IN_FIT ? 0 : 1;
  }
  const always = [...worstK(len, WORST_ARROWS, d.flags, IN_FIT), ...worstK(len, OUT_ARROWS, out, 1)];
  if (d.worst >= 0) always.push(d.worst);
  return drawnPoints(n, always, ARROW_BUDGET);
}

/** An arrowhead at (qx, qy) pointing away from (px, py), as path data. */
function head(px: number, py: number, qx: number, qy: number): string {
  const len = Math.hypot(qx - px, qy - py);
  if (len < 0.5) return '';
  const [ux, uy] = [(qx - px) / len, (qy - py) / len];
  const s = Math.min(5, len * 0.6);
  const r = (v: number) => Math.round(v * 10) / 10;
  return `M${r(qx - s * ux + 0.5 * s * uy)} ${r(qy - s * uy - 0.5 * s * ux)}L${r(qx)} ${r(qy)}L${r(qx - s * ux - 0.5 * s * uy)} ${r(qy - s * uy + 0.5 * s * ux)}`;
}

function panel(d: VectorData, axes: [number, number], title: string, k: number, label: (i: number) => boolean, drawn: Uint32Array, note: string | null, box: Float64Array): SVGElement {
  // Marker ids unique in the document, which may hold several calculators and both panels.
  const ids = { fit: nextId('arrow'), worst: nextId('arrow'), out: nextId('arrow') };
  const [u, v] = axes;
  const n = count(d);
  // The panel holds every point and the arrow tips of the points in the fit; tips of points out
  // of the fit do not size it (their arrows may be long); they are clipped.
  const [x0, x1, y0, y1] = [box[2 * u], box[2 * u + 1], box[2 * v], box[2 * v + 1]];
  const scale = Math.min((W - 2 * PAD) / (x1 - x0 || 1), (H - 2 * PAD) / (y1 - y0 || 1));
  const cx = (x0 + x1) / 2;
  const cy = (y0 + y1) / 2;
  const X = (x: number) => W / 2 + (x - cx) * scale;
  const Y = (y: number) => H / 2 - (y - cy) * scale;
  const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, width: W, height: H, class: 'vectors', role: 'img', 'aria-label': note ? `${title}; ${note}` : title });
  svg.append(el('rect', { x: 0.5, y: 0.5, width: W - 1, height: H - 1, fill: 'none', stroke: '#d5dae0' }));
  svg.append(el('text', { x: 8, y: 16, class: 'vector-title' }, title));
  if (note) svg.append(el('text', { x: W - 8, y: 16, 'text-anchor': 'end', class: 'vector-axis vector-count', 'data-testid': 'vectors-drawn' }, note));
  const axisName = (i: number) => 'xyz'[i];
  // Axis symbols and point IDs are data, the same in every language.
  svg.append(el('text', { x: W - 8, y: H - 8, 'text-anchor': 'end', class: 'vector-axis', 'data-raw': 'true' }, `${axisName(u)} →`));
  svg.append(el('text', { x: 8, y: H - 8, class: 'vector-axis', 'data-raw': 'true' }, `↑ ${axisName(v)}`));
  const ends = (i: number) => {
    const [x, y] = [at(d, i, u), at(d, i, v)];
    return [X(x), Y(y), X(x + k * d.residuals[3 * i + u]), Y(y + k * d.residuals[3 * i + v])];
  };
  if (n <= SEPARATE_ARROWS) {
    // A few points: one line and one dot each, as always.
    for (const i of drawn) {
      const [px, py, qx, qy] = ends(i);
      const inFit = used(d, i);
      const colour = i === d.worst ? '#b00020' : inFit ? '#1f5fa8' : '#8a939c';
      svg.append(el('line', { x1: px, y1: py, x2: qx, y2: qy, stroke: colour, 'stroke-width': 1.6, 'stroke-dasharray': inFit ? 'none' : '4 3', 'marker-end': `url(#${inFit ? (i === d.worst ? ids.worst : ids.fit) : ids.out})` }));
      svg.append(el('circle', { cx: px, cy: py, r: 3, fill: inFit ? colour : '#fff', stroke: colour, 'stroke-width': 1.2 }));
      if (label(i)) svg.append(el('text', { x: px + 5, y: py - 5, class: i === d.worst ? 'vector-worst' : 'vector-label', 'data-raw': 'true' }, packedAt(d.ids, i)));
    }
  } else {
    // Many: one path per kind (arrows with their heads, and dots), so the drawing is a handful
    // of nodes whatever the sample; the worst point on top, by name.
    const paths = { fit: '', out: '', dotsFit: '', dotsOut: '' };
    const r1 = (x: number) => Math.round(x * 10) / 10;
    for (const i of drawn) {
      if (i === d.worst) continue;
      const [px, py, qx, qy] = ends(i);
      const line = `M${r1(px)} ${r1(py)}L${r1(qx)} ${r1(qy)}${head(px, py, qx, qy)}`;
      const dot = `M${r1(px - 2)} ${r1(py)}a2 2 0 1 0 4 0a2 2 0 1 0 -4 0`;
      if (used(d, i)) [paths.fit, paths.dotsFit] = [paths.fit + line, paths.dotsFit + dot];
      else [paths.out, paths.dotsOut] = [paths.out + line, paths.dotsOut + dot];
    }
    if (paths.fit) svg.append(el('path', { d: paths.fit, stroke: '#1f5fa8', 'stroke-width': 1.1, fill: 'none', opacity: 0.85 }));
    if (paths.dotsFit) svg.append(el('path', { d: paths.dotsFit, fill: '#1f5fa8', stroke: 'none' }));
    if (paths.out) svg.append(el('path', { d: paths.out, stroke: '#8a939c', 'stroke-width': 1.1, 'stroke-dasharray': '4 3', fill: 'none' }));
    if (paths.dotsOut) svg.append(el('path', { d: paths.dotsOut, fill: '#fff', stroke: '#8a939c', 'stroke-width': 1 }));
    if (d.worst >= 0) {
      const [px, py, qx, qy] = ends(d.worst);
      svg.append(el('line', { x1: px, y1: py, x2: qx, y2: qy, stroke: '#b00020', 'stroke-width': 1.6, 'marker-end': `url(#${ids.worst})` }));
      svg.append(el('circle', { cx: px, cy: py, r: 3, fill: '#b00020', stroke: '#b00020', 'stroke-width': 1.2 }));
      svg.append(el('text', { x: px + 5, y: py - 5, class: 'vector-worst', 'data-raw': 'true' }, packedAt(d.ids, d.worst)));
    }
  }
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
  if (!fit || !result.pairing?.ok) return section;
  const data: VectorData = {
    ids: fit.residuals.ids,
    transformed: fit.report.transformed,
    residuals: fit.report.residuals,
    flags: fit.residuals.flags,
    worst: fit.worst,
  };
  const n = count(data);
  if (n === 0) return section;
  const k = exaggeration(data);
  const box = bounds(data, k);
  const drawn = arrowsDrawn(data);
  const sampled = drawn.length < n;
  const note = sampled ? t('vectors.drawn', { shown: drawn.length, count: n }) : null;
  // Every ID while they stay legible; beyond that only the worst point's.
  const label = (i: number) => n <= 30 || i === data.worst;
  append(section, [
    h('p', { class: 'hint' }, t('vectors.caption', { factor: String(k) })),
    h('div', { class: 'vector-panels' },
      panel(data, [0, 1], t('vectors.plan'), k, label, drawn, note, box) as unknown as HTMLElement,
      panel(data, [0, 2], t('vectors.elevation'), k, label, drawn, note, box) as unknown as HTMLElement,
    ),
    sampled ? h('p', { class: 'hint', attrs: { 'data-testid': 'vectors-sampled' } }, t('vectors.sampled', { shown: drawn.length, count: n, worst: WORST_ARROWS, flagged: OUT_ARROWS })) : null,
    h('p', { class: 'hint' }, t('vectors.key')),
  ]);
  return section;
}

export const vectors: Section = {
  deps: (c) => [c.lang, c.result.fit],
  render,
};
