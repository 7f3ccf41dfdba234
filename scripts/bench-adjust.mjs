// The rigorous adjustment of 1 000 points with full covariances in both frames against the closed
// form, both in wasm in this process (V8, the engine of Chromium). Run after `npm run build`.
import { adjust, fit, instrumentCovariances } from '../web/dist/lib/procrustes.js';
const n = 1000;
const b = new Float64Array(3 * n), a = new Float64Array(3 * n);
for (let i = 0; i < n; i++) {
  const t = i * 0.37;
  b.set([5000 * Math.sin(t), 4000 * Math.cos(1.3 * t), 1500 * Math.sin(0.7 * t) + 2000], 3 * i);
  a.set([b[3 * i + 1] + 100 + 0.01 * Math.sin(i), -b[3 * i] - 50 + 0.01 * Math.cos(i), b[3 * i + 2] + 3], 3 * i);
}
const model = { distanceA: 0.005, distanceB: 5e-7, angleH: 2.4e-6, angleV: 2.4e-6 };
const covA = instrumentCovariances(a, model), covB = instrumentCovariances(b, model);
const time = (f, k = 20) => { f(); const t0 = performance.now(); for (let i = 0; i < k; i++) f(); return (performance.now() - t0) / k; };
const closed = time(() => fit(a, b, { diagnosticsLimit: 0 }));
const rig = time(() => adjust(a, b, { covA, covB }));
console.log(`1000 points, V8 wasm in Node: closed form ${closed.toFixed(2)} ms, adjustment with full covariances in both frames and its tests ${rig.toFixed(2)} ms (${(rig / closed).toFixed(1)}×)`);
