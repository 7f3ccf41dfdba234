// Prints the release wasm's size, raw and gzip, and fails the build above the budget.
import { readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';

const BUDGET_GZIP = 64 * 1024;
const path = new URL('../web/pkg/procrustes_wasm_bg.wasm', import.meta.url);
const bytes = readFileSync(path);
const gz = gzipSync(bytes, { level: 9 }).length;
const kb = (n) => `${(n / 1024).toFixed(1)} KB`;
console.log(`wasm: ${kb(bytes.length)} raw, ${kb(gz)} gzip (budget ${kb(BUDGET_GZIP)} gzip)`);
if (gz > BUDGET_GZIP) {
  console.error('wasm is over its size budget');
  process.exit(1);
}
