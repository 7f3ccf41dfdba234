// The residual vector plot: the common points in plan (XY) and elevation (XZ) at their A
// coordinates, each with its residual B′ − A as an arrow, exaggerated by a stated factor so that
// the largest arrow is about a fifth of the plot. Points out of the fit are drawn hollow with a
// dashed arrow; the worst point in the fit is labelled. Plain SVG, so it prints as it shows.
// Above ALL_ARROWS points a bounded number of arrows is drawn: the largest |d| always, the points
// out of the fit, and an even sample of the rest in list order; every point still sizes the plot
// and the plot says how many arrows of how many it shows. The A coordinates are the fit report's
// B′ − (B′ − A): the parsed lists need not be at hand (they stay in the worker).
import { ALL_ARROWS, OUT_ARROWS, VECTOR_PANEL, WORST_ARROWS, niceStep, type VectorPanel, type VectorPlot } from '../../engine/plots';
import { append, h, nextId } from '../dom';
import type { Ctx, Section } from '../view';

export { ALL_ARROWS, niceStep };

const SVG = 'http://www.w3.org/2000/svg';
const W = VECTOR_PANEL.width;
const H = VECTOR_PANEL.height;

function el(tag: string, attrs: Record<string, string | number>, text?: string): SVGElement {
  const e = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
  if (text !== undefined) e.textContent = text;
  return e;
}

/** One panel drawn from its pixels (engine/plots.ts): a line and a dot per point when they are
 * few, else a path per kind, the worst point on top by name. */
function panel(d: VectorPlot, p: VectorPanel, axes: [number, number], title: string, label: (j: number) => boolean, note: string | null): SVGElement {
  // Marker ids unique in the document, which may hold several calculators and both panels.
  const ids = { fit: nextId('arrow'), worst: nextId('arrow'), out: nextId('arrow') };
  const [u, v] = axes;
  const svg = el('svg', { viewBox: `0 0 ${W} ${H}`, width: W, height: H, class: 'vectors', role: 'img', 'aria-label': note ? `${title}; ${note}` : title });
  svg.append(el('rect', { x: 0.5, y: 0.5, width: W - 1, height: H - 1, fill: 'none', stroke: '#d5dae0' }));
  svg.append(el('text', { x: 8, y: 16, class: 'vector-title' }, title));
  if (note) svg.append(el('text', { x: W - 8, y: 16, 'text-anchor': 'end', class: 'vector-axis vector-count', 'data-testid': 'vectors-drawn' }, note));
  const axisName = (i: number) => 'xyz'[i];
  // Axis symbols and point IDs are data, the same in every language.
  svg.append(el('text', { x: W - 8, y: H - 8, 'text-anchor': 'end', class: 'vector-axis', 'data-raw': 'true' }, `${axisName(u)} →`));
  svg.append(el('text', { x: 8, y: H - 8, class: 'vector-axis', 'data-raw': 'true' }, `↑ ${axisName(v)}`));
  const ends = (j: number) => [p.ends[4 * j], p.ends[4 * j + 1], p.ends[4 * j + 2], p.ends[4 * j + 3]];
  const m = d.index.length;
  if (!p.paths) {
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
    const paths = p.paths;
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
      panel(plot, plot.panels[0], [0, 1], t('vectors.plan'), label, note) as unknown as HTMLElement,
      panel(plot, plot.panels[1], [0, 2], t('vectors.elevation'), label, note) as unknown as HTMLElement,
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
