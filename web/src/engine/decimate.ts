// Reductions that keep a chart's cost bounded whatever the number of points: the extremes of a
// series per pixel column, the k worst points, and an even sample. DOM-free and allocation-light
// (typed arrays only, one pass each), so they cost a few milliseconds at 10⁶ points; they run in
// the worker, once per fit (engine/plots.ts), and the page draws their few-kilobyte output.

/** The extremes of one series per column; NaN where a column holds no counted point. */
export interface ColumnExtremes {
  min: Float64Array;
  max: Float64Array;
}

/** The column (0 … columns − 1) of index i of n: columns cover equal runs of consecutive indices. */
export function columnOf(i: number, n: number, columns: number): number {
  return Math.floor((i * columns) / n);
}

/** The indices [start, end) that column c of `columns` covers among n. */
export function columnRange(c: number, n: number, columns: number): [number, number] {
  return [Math.ceil((c * n) / columns), Math.ceil(((c + 1) * n) / columns)];
}

/**
 * Min and max of `values` per column. Only finite values count, and where `mask` is given only
 * indices whose `mask[i] & bit` is set. The extremes are the values themselves (no rounding).
 */
export function minMaxColumns(values: Float64Array, columns: number, mask: Uint8Array | null = null, bit = 1): ColumnExtremes {
  const n = values.length;
  const min = new Float64Array(columns).fill(NaN);
  const max = new Float64Array(columns).fill(NaN);
  if (n === 0 || columns <= 0) return { min, max };
  for (let i = 0; i < n; i++) {
    const v = values[i];
    if (!(v - v === 0)) continue; // NaN and ±∞
    if (mask && !(mask[i] & bit)) continue;
    const c = Math.floor((i * columns) / n);
    // NaN compares false, so the first value of a column always lands.
    if (!(min[c] <= v)) min[c] = v;
    if (!(max[c] >= v)) max[c] = v;
  }
  return { min, max };
}

/**
 * Indices of the k largest finite `values` (by magnitude when `abs`), largest first, ties by the
 * lower index; only indices with `mask[i] & bit` where `mask` is given. A bounded min-heap:
 * O(n log k), no sort of the whole series.
 */
export function worstK(values: Float64Array, k: number, mask: Uint8Array | null = null, bit = 1, abs = true): Uint32Array {
  const cap = Math.max(0, Math.floor(k));
  const heap = new Uint32Array(cap);
  const key = new Float64Array(cap);
  let size = 0;
  // "p is worse than q": larger, or equal and earlier. The heap's root is the least bad kept.
  const worse = (kp: number, ip: number, kq: number, iq: number) => kp > kq || (kp === kq && ip < iq);
  const down = (from: number) => {
    let j = from;
    for (;;) {
      const l = 2 * j + 1;
      const r = l + 1;
      let m = j;
      if (l < size && worse(key[m], heap[m], key[l], heap[l])) m = l;
      if (r < size && worse(key[m], heap[m], key[r], heap[r])) m = r;
      if (m === j) return;
      [heap[j], heap[m]] = [heap[m], heap[j]];
      [key[j], key[m]] = [key[m], key[j]];
      j = m;
    }
  };
  if (cap > 0) {
    for (let i = 0; i < values.length; i++) {
      if (mask && !(mask[i] & bit)) continue;
      const raw = values[i];
      const v = abs ? Math.abs(raw) : raw;
      if (!(v - v === 0)) continue;
      if (size < cap) {
        // Sift up.
        let j = size++;
        heap[j] = i;
        key[j] = v;
        while (j > 0) {
          const p = (j - 1) >> 1;
          if (!worse(key[p], heap[p], key[j], heap[j])) break;
          [heap[j], heap[p]] = [heap[p], heap[j]];
          [key[j], key[p]] = [key[p], key[j]];
          j = p;
        }
      } else if (worse(v, i, key[0], heap[0])) {
        heap[0] = i;
        key[0] = v;
        down(0);
      }
    }
  }
  const out = Array.from(heap.subarray(0, size), (i, j) => [i, key[j]] as const);
  out.sort((p, q) => (worse(p[1], p[0], q[1], q[0]) ? -1 : 1));
  return Uint32Array.from(out, (e) => e[0]);
}

/**
 * `count` indices spread evenly over 0 … n − 1 (all of them when count ≥ n), ascending and
 * deterministic: the middle of each of `count` equal runs.
 */
export function evenSample(n: number, count: number): Uint32Array {
  const m = Math.max(0, Math.min(n, Math.floor(count)));
  if (m === n) return Uint32Array.from({ length: n }, (_, i) => i);
  const out = new Uint32Array(m);
  for (let j = 0; j < m; j++) out[j] = Math.floor(((j + 0.5) * n) / m);
  return out;
}

/**
 * The points to draw one by one out of n: always `always` (e.g. the worst), then an even sample
 * of the rest up to `budget` in all. Ascending, without duplicates, deterministic.
 */
export function drawnPoints(n: number, always: ArrayLike<number>, budget: number): Uint32Array {
  if (budget >= n) return Uint32Array.from({ length: n }, (_, i) => i);
  const chosen = new Uint8Array(n);
  let k = 0;
  for (let j = 0; j < always.length; j++) {
    const i = always[j];
    if (i >= 0 && i < n && !chosen[i]) {
      chosen[i] = 1;
      k++;
    }
  }
  // The sample is taken over every index; the ones already chosen are not counted twice, so the
  // total may fall a little short of the budget; it exceeds it only when `always` alone does.
  const room = Math.max(0, budget - k);
  if (room > 0) {
    const sample = evenSample(n, room);
    for (let j = 0; j < sample.length; j++) {
      const i = sample[j];
      if (!chosen[i]) {
        chosen[i] = 1;
        k++;
      }
    }
  }
  const out = new Uint32Array(k);
  let o = 0;
  for (let i = 0; i < n; i++) if (chosen[i]) out[o++] = i;
  return out;
}

/** 1, 2 or 5 times a power of ten, the nearest to x on a log scale. */
export function niceStep(x: number): number {
  if (!(x > 0) || !Number.isFinite(x)) return 1;
  const p = 10 ** Math.floor(Math.log10(x));
  const steps = [1, 2, 5, 10].map((m) => m * p);
  return steps.reduce((best, s) => (Math.abs(Math.log(s / x)) < Math.abs(Math.log(best / x)) ? s : best));
}
