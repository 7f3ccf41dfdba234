// Prints the release wasm's size, raw and gzip, and fails the build above the budget.
import { readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';

// Raised from 64 KB when the rigorous adjustment and its statistics came in (67.5 KB measured),
// and from 72 KB for large inputs (76.4 KB measured): the zero-copy fit, chunked leave-one-out
// and the duplicate check at any size (+4 KB), and the fit's hot loops compiled at opt-level 3 in
// the adapter instead of "z" (+5 KB, 6× faster at 10⁶ points; crates/procrustes/src/fit.rs). The budget that binds is the single
// HTML file's (scripts/size.mjs, 150 KB gzip), which inlines the wasm LZMA-compressed (scripts/wasm-lzma.mjs).
const BUDGET_GZIP = 78 * 1024;
const path = new URL('../web/pkg/procrustes_wasm_bg.wasm', import.meta.url);
const bytes = readFileSync(path);
const gz = gzipSync(bytes, { level: 9 }).length;
const kb = (n) => `${(n / 1024).toFixed(1)} KB`;
console.log(`wasm: ${kb(bytes.length)} raw, ${kb(gz)} gzip (budget ${kb(BUDGET_GZIP)} gzip)`);
if (gz > BUDGET_GZIP) {
  console.error('wasm is over its size budget');
  process.exit(1);
}
