#!/usr/bin/env node
// Finishes web/dist/lib after `vite build -c vite.lib.config.ts` and `tsc -p tsconfig.lib.json`:
// writes its package.json, and gives the declarations' relative imports the .js extension that
// Node's ES module resolution (TypeScript's "nodenext") requires.
import { readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = fileURLToPath(new URL('..', import.meta.url));
const lib = join(root, 'web', 'dist', 'lib');
const app = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8'));
const types = './types/lib/index.d.ts';

const pkg = {
  name: app.name,
  version: app.version,
  license: app.license,
  type: 'module',
  sideEffects: false,
  main: './procrustes.js',
  types,
  exports: { '.': { types, default: './procrustes.js' } },
};
writeFileSync(join(lib, 'package.json'), `${JSON.stringify(pkg, null, 2)}\n`);

for (const file of readdirSync(join(lib, 'types'), { recursive: true })) {
  if (!file.endsWith('.d.ts')) continue;
  const path = join(lib, 'types', file);
  const text = readFileSync(path, 'utf8').replace(/(from\s+|import\()(['"])(\.\.?\/[^'"]+?)(?<!\.js)\2/g, '$1$2$3.js$2');
  writeFileSync(path, text);
}
