#!/usr/bin/env node
// Serves the built calculator on localhost (no other network use), and says where the single
// offline file is.
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { staticServer } from './static-server.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const port = Number(process.env.PORT ?? 5173);

await staticServer(join(root, 'web', 'dist', 'app'), port);
console.log(`\nCalculator: http://127.0.0.1:${port}/  (opens with the paper's example loaded)`);
console.log(`Single offline file: ${join(root, 'web', 'dist', 'single', 'index.html')}`);
console.log('Stop with Ctrl+C.');
