// The page side of `npm run bench:web` (scripts/bench-web.mjs drives it through `window.bench`):
// one data set in JS arrays and in wasm memory, and one timed function per table row.
import { parsePoints } from '../src/lib/parse';
import { fit, fitBuffers, leaveOneOut, PointBuffer } from '../src/lib/solver';
import { wasmMemory } from '../src/lib/wasm';
import { jsFit } from './baseline.js';

interface Data {
  n: number;
  a: Float64Array;
  b: Float64Array;
  /** The same points as CSV text, `id,x,y,z` with 4 decimals, as a tracker exports them. */
  texts: [string, string];
  buffer: PointBuffer;
  residuals: Float64Array;
}

let data: Data | null = null;

/** The points of `cargo bench`'s fit benchmark: a similarity with 10 µm of noise. */
function generate(n: number): { a: Float64Array; b: Float64Array } {
  const a = new Float64Array(3 * n);
  const b = new Float64Array(3 * n);
  const s = 1.00001;
  const [ex, ey, ez] = [1, 2, 89].map((d) => (d * Math.PI) / 180);
  const [cx, sx, cy, sy, cz, sz] = [Math.cos(ex), Math.sin(ex), Math.cos(ey), Math.sin(ey), Math.cos(ez), Math.sin(ez)];
  // R = Rx·Ry·Rz
  const R = [cy * cz, -cy * sz, sy, sx * sy * cz + cx * sz, -sx * sy * sz + cx * cz, -sx * cy, -cx * sy * cz + sx * sz, cx * sy * sz + sx * cz, cx * cy];
  const T = [-1405.3, 1205.1, -4.4];
  for (let i = 0; i < n; i++) {
    const p = [4000 * Math.sin(i * 0.618), 4000 * Math.cos(i * 0.414), 600 * Math.sin(i * 0.273)];
    const noise = 0.01 * Math.sin(i * 12.9898);
    for (let k = 0; k < 3; k++) {
      b[3 * i + k] = p[k];
      a[3 * i + k] = s * (R[3 * k] * p[0] + R[3 * k + 1] * p[1] + R[3 * k + 2] * p[2]) + T[k] + noise;
    }
  }
  return { a, b };
}

function csv(xyz: Float64Array): string {
  const lines = ['id,x,y,z'];
  for (let i = 0; i < xyz.length / 3; i++) lines.push(`P${i + 1},${xyz[3 * i].toFixed(4)},${xyz[3 * i + 1].toFixed(4)},${xyz[3 * i + 2].toFixed(4)}`);
  return lines.join('\n') + '\n';
}

function timed(f: () => void): number {
  const t0 = performance.now();
  f();
  return performance.now() - t0;
}

const bench = {
  /** Makes the data set of n pairs (freeing the previous one). */
  setup(n: number): void {
    data?.buffer.free();
    data = null;
    const { a, b } = generate(n);
    data = { n, a, b, texts: [csv(a), csv(b)], buffer: PointBuffer.from(a, b), residuals: new Float64Array(3 * n) };
  },
  /** parsePoints of both lists (the worker's parser, here on the page thread). */
  parse(): number {
    const d = data!;
    return timed(() => {
      for (const text of d.texts) if (parsePoints(text).count !== d.n) throw new Error('parse');
    });
  },
  /** The pure-JS one-pass fit and residual pass. */
  baseline(): number {
    const d = data!;
    return timed(() => jsFit(d.a, d.b, d.residuals));
  },
  /** fitBuffers: the coordinates already in wasm memory, results as views; diagnostics deferred. */
  zeroCopy(): number {
    const d = data!;
    return timed(() => fitBuffers(d.buffer, { diagnosticsLimit: 0 }).free());
  },
  /** The same, and `inFit` as boolean[] as the report's consumers read it today. */
  zeroCopyInFit(): number {
    const d = data!;
    return timed(() => {
      const h = fitBuffers(d.buffer, { diagnosticsLimit: 0 });
      if (h.report.inFit.length !== d.n) throw new Error('inFit');
      h.free();
    });
  },
  /** fit(): copies A and B in and every per-point array out. */
  copying(): number {
    const d = data!;
    return timed(() => fit(d.a, d.b, { diagnosticsLimit: 0 }));
  },
  /** Leave-one-out for every point, by chunks, after a fit that deferred it. */
  leaveOneOut(chunk: number): number {
    const d = data!;
    return timed(() => {
      const h = fitBuffers(d.buffer, { diagnosticsLimit: 0 });
      for (let s = 0; s < d.n; s += chunk) leaveOneOut(h, s, Math.min(d.n, s + chunk));
      h.free();
    });
  },
  /** The JS and wasm results agree (a check on the baseline, not a timing). */
  check(): { scale: number; wasmScale: number; meanError: number; wasmMeanError: number } {
    const d = data!;
    const js = jsFit(d.a, d.b, d.residuals);
    const h = fitBuffers(d.buffer, { diagnosticsLimit: 0 });
    const out = { scale: js.scale, wasmScale: h.report.transform.scale, meanError: js.meanError, wasmMeanError: h.report.used.meanError };
    h.free();
    return out;
  },
  /** Bytes of wasm memory, and of the JS typed arrays this page holds. */
  memory(): { wasm: number; arrays: number } {
    const d = data;
    return { wasm: wasmMemory().buffer.byteLength, arrays: d ? (d.a.length + d.b.length + d.residuals.length) * 8 : 0 };
  },
};

(window as unknown as { bench: typeof bench }).bench = bench;
document.title = 'bench ready';
