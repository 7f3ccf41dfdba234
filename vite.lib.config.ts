// The JS/TS API (web/src/lib/index.ts) as one ES module with the wasm inlined, for browsers and
// Node: web/dist/lib/procrustes.js. tsc -p tsconfig.lib.json adds the declarations, and
// scripts/lib-package.mjs the package.json.
import { fileURLToPath } from 'node:url';
import { defineConfig, mergeConfig } from 'vite';
import base from './vite.config.ts';

export default defineConfig((env) =>
  mergeConfig(base({ ...env, mode: 'production' }), {
    build: {
      outDir: 'dist/lib',
      lib: {
        entry: fileURLToPath(new URL('./web/src/lib/index.ts', import.meta.url)),
        formats: ['es'],
        fileName: () => 'procrustes.js',
      },
    },
  }),
);
