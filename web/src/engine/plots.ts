// What the charts and the vector plot draw, as small plain data, computed once per fit where the
// result is made (the worker): the per-axis chart's extremes per pixel column and its points drawn
// one by one, each comparison chart's, and the vector plot's exaggeration, extents and sample of
// arrows. Every O(n) pass over the points happens here; the page draws a few kilobytes whatever
// the number of points, so that unticking a point redraws in a frame at 10⁴ points and beyond.
// DOM-free.
import type { Comparison } from '../lib/compare';
import { packedAt, type PackedStrings } from '../lib/packed';
import { columnRange, drawnPoints, minMaxColumns, niceStep, worstK, type ColumnExtremes } from './decimate';
import { IN_FIT, REJECTED } from './residuals';
import type { Solved } from './pipeline';

export { columnRange, niceStep };

/** Above this many points a chart is drawn decimated: a bar is then under 1.5 px wide anyway,
 * and the per-point drawing costs about 65 ms per 1000 points and chart in Chromium. */
export const DECIMATE_ABOVE = 500;
/** Pixel columns of a decimated chart: its plot area (650 px of the 720 px wide SVG) in columns
 * of 3 px. The chart's geometry (views/chart.ts) is fixed; the SVG scales as a picture. */
export const CHART_COLUMNS = 216;
/** Points in the fit with the largest |d| drawn one by one in a decimated chart. */
export const WORST_POINTS = 10;
/** At most this many flagged points (out of the fit, over the tolerance, rejected) drawn one by
 * one, the largest |d| first. */
export const FLAGGED_POINTS = 100;

/** Bits of ChartPoints.mask. */
export const POINT_IN_FIT = 1;
/** Out of the fit, over the tolerance (this chart's own |d|) or rejected. */
export const POINT_FLAGGED = 2;

/** Points of a chart drawn one by one, as columns. */
export interface ChartPoints {
  /** Index of each in the pairing (the x position). */
  index: Uint32Array;
  ids: string[];
  dx: Float64Array;
  dy: Float64Array;
  dz: Float64Array;
  d: Float64Array;
  /** POINT_IN_FIT | POINT_FLAGGED. */
  mask: Uint8Array;
}

/** The per-axis chart of one set of residuals, ready to draw. */
export interface ChartPlot {
  /** Points in the chart. */
  count: number;
  /** Half-height that shows every residual and |d| of the points in the fit and the tolerance. */
  range: number;
  /** The largest |d| in the fit or the tolerance, whichever is larger (charts side by side
   * share the scale of the largest). */
  top: number;
  /** Whether any point is out of the fit (the key then names the hollow mark). */
  outOfFit: boolean;
  /** Per pixel column (CHART_COLUMNS) the extremes of dx, dy and dz of the points in the fit and
   * their largest |d|; null when the chart is drawn point by point (count ≤ DECIMATE_ABOVE). */
  columns: { dx: ColumnExtremes; dy: ColumnExtremes; dz: ColumnExtremes; dMax: Float64Array } | null;
  /** Every point (drawn point by point), or the worst and flagged ones of a decimated chart,
   * smallest |d| first so that the worst lie on top. */
  points: ChartPoints;
  /** Position in `points` of the worst point in the fit (named on a decimated chart), or −1. */
  worst: number;
  /** Flagged points, and how many of them are drawn one by one (decimated). */
  flagged: number;
  flaggedShown: number;
  /** The largest |dx|, |dy| and |dz| with their point, for the text alternative; null without one. */
  extremes: ({ value: number; id: string } | null)[];
}

/** The residual vector plot, ready to draw. */
export interface VectorPlot {
  count: number;
  /** The exaggeration: the largest residual in the fit about a fifth of the points' extent. */
  factor: number;
  /** Per axis the lowest and highest of the points in A and of the exaggerated arrow tips of the
   * points in the fit: [lo x, hi x, lo y, hi y, lo z, hi z] (input unit). */
  box: Float64Array;
  /** The points whose arrows are drawn, ascending: every one up to ALL_ARROWS, else a sample. */
  index: Uint32Array;
  ids: string[];
  /** A coordinates and residuals B′ − A of the drawn points, x, y, z each (input unit). */
  a: Float64Array;
  e: Float64Array;
  /** 1 where the drawn point is in the fit. */
  inFit: Uint8Array;
  /** Position in `index` of the worst point in the fit, or −1. */
  worst: number;
  /** The plan (x, y) and elevation (x, z) panels in the panel's pixels (VECTOR_PANEL). */
  panels: [VectorPanel, VectorPanel];
}

/** One panel of the vector plot, in pixels of a VECTOR_PANEL-sized SVG. */
export interface VectorPanel {
  /** Per drawn point its position and its exaggerated arrow tip: px, py, qx, qy. */
  ends: Float64Array;
  /** Above SEPARATE_ARROWS points, the arrows (with heads) and dots of the points in and out of
   * the fit as SVG path data, the worst point left out (drawn on its own); null below. */
  paths: { fit: string; dotsFit: string; out: string; dotsOut: string } | null;
}

/** The vector plot's panel size, px (the SVG scales as a picture). */
export const VECTOR_PANEL = { width: 420, height: 300, pad: 28 };
/** Up to this many points each arrow is an element of its own (a line with a marker); above,
 * the arrows of a kind are one path, so that a redraw costs a handful of nodes. */
export const SEPARATE_ARROWS = 200;

export interface Plots {
  chart: ChartPlot;
  vectors: VectorPlot | null;
  /** One chart per method of the comparison, in its order, on one scale (`range`). */
  compare: { range: number; charts: ChartPlot[] } | null;
}

/** Up to this many points every arrow is drawn. */
export const ALL_ARROWS = 600;
/** Arrows drawn above ALL_ARROWS: the WORST_ARROWS largest |d| in the fit, up to OUT_ARROWS out
 * of the fit, and an even sample of the rest. */
export const ARROW_BUDGET = 600;
export const WORST_ARROWS = 50;
export const OUT_ARROWS = 50;

/** One set of residuals as columns in the residual unit, in pairing order. */
export interface ChartSeries {
  ids: PackedStrings;
  dx: Float64Array;
  dy: Float64Array;
  dz: Float64Array;
  /** IN_FIT and REJECTED (engine/residuals). */
  flags: Uint8Array;
}

function pointsAt(s: ChartSeries, d: Float64Array, mask: Uint8Array, index: Uint32Array): ChartPoints {
  const m = index.length;
  const out: ChartPoints = { index, ids: new Array<string>(m), dx: new Float64Array(m), dy: new Float64Array(m), dz: new Float64Array(m), d: new Float64Array(m), mask: new Uint8Array(m) };
  for (let j = 0; j < m; j++) {
    const i = index[j];
    out.ids[j] = packedAt(s.ids, i);
    out.dx[j] = s.dx[i];
    out.dy[j] = s.dy[i];
    out.dz[j] = s.dz[i];
    out.d[j] = d[i];
    out.mask[j] = mask[i];
  }
  return out;
}

function largest(s: ChartSeries, values: Float64Array): { value: number; id: string } | null {
  let k = -1;
  let m = -1;
  for (let i = 0; i < values.length; i++) {
    const v = Math.abs(values[i]);
    if (v > m && v !== Infinity) {
      k = i;
      m = v;
    }
  }
  return k < 0 ? null : { value: values[k], id: packedAt(s.ids, k) };
}

const rangeOf = (top: number) => (top > 0 && Number.isFinite(top) ? top * 1.15 : 1);

/** The chart of one set of residuals against a tolerance (0: none), with its own scale. */
export function chartPlot(s: ChartSeries, tolerance: number): ChartPlot {
  const n = s.dx.length;
  const d = new Float64Array(n);
  const mask = new Uint8Array(n);
  let flagged = 0;
  let outOfFit = false;
  let top = tolerance;
  for (let i = 0; i < n; i++) {
    const x = s.dx[i];
    const y = s.dy[i];
    const z = s.dz[i];
    const di = Math.sqrt(x * x + y * y + z * z);
    d[i] = di;
    const used = (s.flags[i] & IN_FIT) !== 0;
    const flag = !used || (s.flags[i] & REJECTED) !== 0 || (tolerance > 0 && di > tolerance);
    mask[i] = (used ? POINT_IN_FIT : 0) | (flag ? POINT_FLAGGED : 0);
    if (flag && di - di === 0) flagged++;
    if (!used) outOfFit = true;
    else if (di > top) top = di;
  }
  const range = rangeOf(top);
  const extremes = [largest(s, s.dx), largest(s, s.dy), largest(s, s.dz)];
  if (n <= DECIMATE_ABOVE) {
    const all = Uint32Array.from({ length: n }, (_, i) => i);
    return { count: n, range, top, outOfFit, columns: null, points: pointsAt(s, d, mask, all), worst: -1, flagged, flaggedShown: flagged, extremes };
  }
  const columns = {
    dx: minMaxColumns(s.dx, CHART_COLUMNS, s.flags, IN_FIT),
    dy: minMaxColumns(s.dy, CHART_COLUMNS, s.flags, IN_FIT),
    dz: minMaxColumns(s.dz, CHART_COLUMNS, s.flags, IN_FIT),
    dMax: minMaxColumns(d, CHART_COLUMNS, mask, POINT_IN_FIT).max,
  };
  const worst = worstK(d, WORST_POINTS, mask, POINT_IN_FIT);
  const marks = worstK(d, FLAGGED_POINTS, mask, POINT_FLAGGED);
  const drawn = Uint32Array.from(new Set([...worst, ...marks])).sort((p, q) => d[p] - d[q] || q - p);
  const points = pointsAt(s, d, mask, drawn);
  return { count: n, range, top, outOfFit, columns, points, worst: worst.length ? drawn.indexOf(worst[0]) : -1, flagged, flaggedShown: marks.length, extremes };
}

/** The vector plot of a fit: B′ and the residuals B′ − A (input unit, interleaved), whose
 * difference is A; `worst` is the worst point in the fit or −1. */
export function vectorPlot(ids: PackedStrings, transformed: Float64Array, residuals: Float64Array, flags: Uint8Array, worst: number): VectorPlot | null {
  const n = residuals.length / 3;
  if (n === 0) return null;
  const b = transformed;
  const e = residuals;
  // Extents of A per axis, the largest residual in the fit and every |e|.
  const box = new Float64Array(6);
  let extent = 0;
  for (let k = 0; k < 3; k++) {
    let lo = Infinity;
    let hi = -Infinity;
    for (let j = k; j < 3 * n; j += 3) {
      const v = b[j] - e[j];
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
    box[2 * k] = lo;
    box[2 * k + 1] = hi;
    extent = Math.max(extent, hi - lo);
  }
  const len = new Float64Array(n);
  const out = new Uint8Array(n);
  let big = 0;
  for (let i = 0; i < n; i++) {
    const x = e[3 * i];
    const y = e[3 * i + 1];
    const z = e[3 * i + 2];
    len[i] = Math.sqrt(x * x + y * y + z * z);
    if (flags[i] & IN_FIT) {
      if (len[i] > big) big = len[i];
    } else out[i] = 1;
  }
  const factor = big > 0 && extent > 0 ? niceStep((0.2 * extent) / big) : 1;
  // The panels also hold the exaggerated arrow tips of the points in the fit.
  for (let i = 0; i < n; i++) {
    if (!(flags[i] & IN_FIT)) continue;
    for (let k = 0; k < 3; k++) {
      const tip = b[3 * i + k] - e[3 * i + k] + factor * e[3 * i + k];
      if (tip < box[2 * k]) box[2 * k] = tip;
      if (tip > box[2 * k + 1]) box[2 * k + 1] = tip;
    }
  }
  let index: Uint32Array;
  if (n <= ALL_ARROWS) index = Uint32Array.from({ length: n }, (_, i) => i);
  else {
    const always = [...worstK(len, WORST_ARROWS, flags, IN_FIT), ...worstK(len, OUT_ARROWS, out, 1)];
    if (worst >= 0) always.push(worst);
    index = drawnPoints(n, always, ARROW_BUDGET);
  }
  const m = index.length;
  const none: VectorPanel = { ends: new Float64Array(0), paths: null };
  const plot: VectorPlot = { count: n, factor, box, index, ids: new Array<string>(m), a: new Float64Array(3 * m), e: new Float64Array(3 * m), inFit: new Uint8Array(m), worst: -1, panels: [none, none] };
  for (let j = 0; j < m; j++) {
    const i = index[j];
    plot.ids[j] = packedAt(ids, i);
    for (let k = 0; k < 3; k++) {
      plot.e[3 * j + k] = e[3 * i + k];
      plot.a[3 * j + k] = b[3 * i + k] - e[3 * i + k];
    }
    plot.inFit[j] = flags[i] & IN_FIT ? 1 : 0;
    if (i === worst) plot.worst = j;
  }
  plot.panels = [panelOf(plot, 0, 1), panelOf(plot, 0, 2)];
  return plot;
}

const r1 = (x: number) => Math.round(x * 10) / 10;

/** An arrowhead at (qx, qy) pointing away from (px, py), as path data. */
function arrowHead(px: number, py: number, qx: number, qy: number): string {
  const len = Math.hypot(qx - px, qy - py);
  if (len < 0.5) return '';
  const ux = (qx - px) / len;
  const uy = (qy - py) / len;
  const s = Math.min(5, len * 0.6);
  return `M${r1(qx - s * ux + 0.5 * s * uy)} ${r1(qy - s * uy - 0.5 * s * ux)}L${r1(qx)} ${r1(qy)}L${r1(qx - s * ux - 0.5 * s * uy)} ${r1(qy - s * uy + 0.5 * s * ux)}`;
}

/** The panel of axes (u, v): every point and the arrow tips of the points in the fit inside it;
 * tips of points out of the fit do not size it (their arrows may be long) and are clipped. */
function panelOf(d: VectorPlot, u: number, v: number): VectorPanel {
  const { width: W, height: H, pad } = VECTOR_PANEL;
  const box = d.box;
  const x0 = box[2 * u];
  const x1 = box[2 * u + 1];
  const y0 = box[2 * v];
  const y1 = box[2 * v + 1];
  const scale = Math.min((W - 2 * pad) / (x1 - x0 || 1), (H - 2 * pad) / (y1 - y0 || 1));
  const cx = (x0 + x1) / 2;
  const cy = (y0 + y1) / 2;
  const m = d.index.length;
  const ends = new Float64Array(4 * m);
  const k = d.factor;
  for (let j = 0; j < m; j++) {
    const x = d.a[3 * j + u];
    const y = d.a[3 * j + v];
    ends[4 * j] = W / 2 + (x - cx) * scale;
    ends[4 * j + 1] = H / 2 - (y - cy) * scale;
    ends[4 * j + 2] = W / 2 + (x + k * d.e[3 * j + u] - cx) * scale;
    ends[4 * j + 3] = H / 2 - (y + k * d.e[3 * j + v] - cy) * scale;
  }
  if (d.count <= SEPARATE_ARROWS) return { ends, paths: null };
  const fit: string[] = [];
  const dotsFit: string[] = [];
  const out: string[] = [];
  const dotsOut: string[] = [];
  for (let j = 0; j < m; j++) {
    if (j === d.worst) continue;
    const px = ends[4 * j];
    const py = ends[4 * j + 1];
    const qx = ends[4 * j + 2];
    const qy = ends[4 * j + 3];
    const line = `M${r1(px)} ${r1(py)}L${r1(qx)} ${r1(qy)}${arrowHead(px, py, qx, qy)}`;
    const dot = `M${r1(px - 2)} ${r1(py)}a2 2 0 1 0 4 0a2 2 0 1 0 -4 0`;
    if (d.inFit[j] === 1) {
      fit.push(line);
      dotsFit.push(dot);
    } else {
      out.push(line);
      dotsOut.push(dot);
    }
  }
  return { ends, paths: { fit: fit.join(''), dotsFit: dotsFit.join(''), out: out.join(''), dotsOut: dotsOut.join('') } };
}

/** The comparison's charts: each method's residuals in the residual unit (`factor` from the
 * input unit) with the fit's IDs and flags, and the scale they share. */
export function comparePlots(cmp: Comparison, ids: PackedStrings, flags: Uint8Array, factor: number, tolerance: number): { range: number; charts: ChartPlot[] } {
  const n = ids.ends.length;
  const charts = cmp.methods.map((m) => {
    const col = (k: number) => {
      const out = new Float64Array(n);
      for (let i = 0; i < n; i++) out[i] = m.residuals[3 * i + k] * factor;
      return out;
    };
    return chartPlot({ ids, dx: col(0), dy: col(1), dz: col(2), flags }, tolerance);
  });
  return { range: rangeOf(charts.reduce((m, c) => Math.max(m, c.top), 0)), charts };
}

interface Memo {
  tolerance: number;
  chart: ChartPlot;
  vectors: VectorPlot | null;
  comparison: Comparison | null;
  plots: Plots;
}
const memo = new WeakMap<Solved, Memo>();

/**
 * The plots of a fit and its comparison, remembered per fit: the same arguments give the same
 * object (so the worker sends it once and the page redraws nothing), and a new comparison on
 * the same fit recomputes only its charts.
 */
export function plotsOf(s: Solved, comparison: Comparison | null, tolerance: number): Plots {
  const hit = memo.get(s);
  if (hit && hit.tolerance === tolerance && hit.comparison === comparison) return hit.plots;
  const r = s.residuals;
  const chart = hit && hit.tolerance === tolerance ? hit.chart : chartPlot(r, tolerance);
  const vectors = hit ? hit.vectors : vectorPlot(r.ids, s.report.transformed, s.report.residuals, r.flags, s.worst);
  const compare = comparison ? comparePlots(comparison, r.ids, r.flags, s.residualFactor, tolerance) : null;
  const plots: Plots = { chart, vectors, compare };
  memo.set(s, { tolerance, chart, vectors, comparison, plots });
  return plots;
}
