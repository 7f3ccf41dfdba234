// The residual vector plot: the common points in plan (XY) and elevation (XZ) at their A
// coordinates, each with its residual B′ − A as an arrow, exaggerated by a stated factor so that
// the largest arrow is about a fifth of the plot. Points out of the fit are drawn hollow with a
// dashed arrow; the worst point in the fit is labelled. Plain SVG, so it prints as it shows.
// Above ALL_ARROWS points a bounded number of arrows is drawn: the largest |d| always, the points
// out of the fit, and an even sample of the rest in list order; every point still sizes the plot
// and the plot says how many arrows of how many it shows. The A coordinates are the fit report's
// B′ − (B′ − A): the parsed lists need not be at hand (they stay in the worker).
import { ALL_ARROWS, OUT_ARROWS, WORST_ARROWS, niceStep, type VectorPlot } from '../../engine/plots';
import { append, h, nextId } from '../dom';
import type { Ctx, Section } from '../view';

export { ALL_ARROWS, niceStep };

/** Up to this many points each arrow is an element of its own (a line with a marker); above,
 * the arrows of a kind are one path, so that a redraw costs a handful of nodes. */
const SEPARATE_ARROWS = 200;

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

/** An arrowhead at (qx, qy) pointing away from (px, py), as path data. */
function head(px: number, py: number, qx: number, qy: number): string {
  const len = Math.hypot(qx - px, qy - py);
  if (len < 0.5) return '';
  const [ux, uy] = [(qx - px) / len, (qy - py) / len];
  const s = Math.min(5, len * 0.6);
  const r = (v: number) => Math.round(v * 10) / 10;
  return `M${r(qx - s * ux + 0.5 * s * uy)} ${r(qy - s * uy - 0.5 * s * ux)}L${r(qx)} ${r(qy)}L${r(qx - s * ux - 0.5 * s * uy)} ${r(qy - s * uy + 0.5 * s * ux)}`;
}

function panel(d: VectorPlot, axes: [number, number], title: string, label: (j: number) => boolean, note: string | null): SVGElement {
  // Marker ids unique in the document, which may hold several calculators and both panels.
  const ids = { fit: nextId('arrow'), worst: nextId('arrow'), out: nextId('arrow') };
  const [u, v] = axes;
  const k = d.factor;
  const box = d.box;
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
  const ends = (j: number) => {
    const x = d.a[3 * j + u];
    const y = d.a[3 * j + v];
    return [X(x), Y(y), X(x + k * d.e[3 * j + u]), Y(y + k * d.e[3 * j + v])];
  };
  const m = d.index.length;
  if (d.count <= SEPARATE_ARROWS) {
    // A few points: one line and one dot each, as always.
    for (let j = 0; j < m; j++) {
      const [px, py, qx, qy] = ends(j);
      const inFit = d.inFit[j] === 1;
      const colour = j === d.worst ? '#b00020' : inFit ? '#1f5fa8' : '#8a939c';
      svg.append(el('line', { x1: px, y1: py, x2: qx, y2: qy, stroke: colour, 'stroke-width': 1.6, 'stroke-dasharray': inFit ? 'none' : '4 3', 'marker-end': `url(#${inFit ? (j === d.worst ? ids.worst : ids.fit) : ids.out})` }));
      svg.append(el('circle', { cx: px, cy: py, r: 3, fill: inFit ? colour : '#fff', stroke: colour, 'stroke-width': 1.2 }));
      if (label(j)) svg.append(el('text', { x: px + 5, y: py - 5, class: j === d.worst ? 'vector-worst' : 'vector-label', 'data-raw': 'true' }, d.ids[j]));
    }
  } else {
    // Many: one path per kind (arrows with their heads, and dots), so the drawing is a handful
    // of nodes whatever the sample; the worst point on top, by name.
    const paths = { fit: '', out: '', dotsFit: '', dotsOut: '' };
    const r1 = (x: number) => Math.round(x * 10) / 10;
    for (let j = 0; j < m; j++) {
      if (j === d.worst) continue;
      const [px, py, qx, qy] = ends(j);
      const line = `M${r1(px)} ${r1(py)}L${r1(qx)} ${r1(qy)}${head(px, py, qx, qy)}`;
      const dot = `M${r1(px - 2)} ${r1(py)}a2 2 0 1 0 4 0a2 2 0 1 0 -4 0`;
      if (d.inFit[j] === 1) [paths.fit, paths.dotsFit] = [paths.fit + line, paths.dotsFit + dot];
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
      svg.append(el('text', { x: px + 5, y: py - 5, class: 'vector-worst', 'data-raw': 'true' }, d.ids[d.worst]));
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
  const plot = result.fit?.ok ? result.plots?.vectors : null;
  if (!plot || !result.pairing?.ok) return section;
  const n = plot.count;
  const shown = plot.index.length;
  const sampled = shown < n;
  const note = sampled ? t('vectors.drawn', { shown, count: n }) : null;
  // Every ID while they stay legible; beyond that only the worst point's.
  const label = (j: number) => n <= 30 || j === plot.worst;
  append(section, [
    h('p', { class: 'hint' }, t('vectors.caption', { factor: String(plot.factor) })),
    h('div', { class: 'vector-panels' },
      panel(plot, [0, 1], t('vectors.plan'), label, note) as unknown as HTMLElement,
      panel(plot, [0, 2], t('vectors.elevation'), label, note) as unknown as HTMLElement,
    ),
    sampled ? h('p', { class: 'hint', attrs: { 'data-testid': 'vectors-sampled' } }, t('vectors.sampled', { shown, count: n, worst: WORST_ARROWS, flagged: OUT_ARROWS })) : null,
    h('p', { class: 'hint' }, t('vectors.key')),
  ]);
  return section;
}

/** Drawn from the plot the engine made once per fit (result.plots): ≤ ARROW_BUDGET arrows. */
export const vectors: Section = {
  deps: (c) => [c.lang, c.result.fit?.ok, c.result.plots?.vectors],
  render,
};
