// Writes the release wasm deflated (raw DEFLATE, level 9) beside it. The pages inline the wasm as
// base64, and base64 of raw wasm compresses badly under the page's own gzip: inlining the deflated
// bytes and inflating them at start-up keeps the single HTML file within its size budget.
import { readFileSync, writeFileSync } from 'node:fs';
import { deflateRawSync } from 'node:zlib';

const path = new URL('../web/pkg/procrustes_wasm_bg.wasm', import.meta.url);
const deflated = deflateRawSync(readFileSync(path), { level: 9 });
writeFileSync(new URL('../web/pkg/procrustes_wasm_bg.wasm.deflate', import.meta.url), deflated);
console.log(`wasm: ${(deflated.length / 1024).toFixed(1)} KB deflated for inlining`);
