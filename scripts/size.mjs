#!/usr/bin/env node
// Prints the size of each single-file build, raw and gzip, and fails above the budget.
import { readFileSync, existsSync } from 'node:fs';
import { gzipSync } from 'node:zlib';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const BUDGET_GZIP = 150 * 1024;
const files = process.argv.slice(2).length ? process.argv.slice(2) : ['web/dist/single/index.html'];
const kb = (n) => `${(n / 1024).toFixed(1)} KB`;
let over = false;
for (const f of files) {
  const path = join(root, f);
  if (!existsSync(path)) continue;
  const bytes = readFileSync(path);
  const gz = gzipSync(bytes, { level: 9 }).length;
  console.log(`${f}: ${kb(bytes.length)} raw, ${kb(gz)} gzip (budget ${kb(BUDGET_GZIP)} gzip)`);
  if (gz > BUDGET_GZIP) over = true;
}
if (over) {
  console.error('a single-file build is over its size budget');
  process.exit(1);
}
