// Builds the calculator twice: the usual multi-file site, and (mode "single") one
// self-contained HTML file with the wasm, JS and CSS inlined.
import { readFileSync } from 'node:fs';
import { defineConfig, type Plugin } from 'vite';
import { viteSingleFile } from 'vite-plugin-singlefile';

/**
 * Wraps each self-contained entry script in a named function, so that the running script can
 * hand its own text to a Blob and start itself as the engine's module worker (engine/bridge.ts):
 * one file serves page and worker, from file:// too, and the wasm is not inlined twice.
 */
export const selfWorker: Plugin = {
  name: 'self-worker',
  generateBundle(_options, bundle) {
    for (const chunk of Object.values(bundle)) {
      if (chunk.type !== 'chunk' || !chunk.isEntry || chunk.imports.length > 0 || chunk.exports.length > 0) continue;
      chunk.code = `(function __procrustesBundle(){\n${chunk.code}\n})();\n`;
    }
  },
};

export default defineConfig(({ mode }) => {
  const single = mode === 'single';
  const version = JSON.parse(readFileSync(new URL('./package.json', import.meta.url), 'utf8')).version as string;
  return {
    define: { __APP_VERSION__: JSON.stringify(version) },
    root: 'web',
    base: './',
    assetsInclude: ['**/*.wasm'],
    plugins: single ? [selfWorker, viteSingleFile({ removeViteModuleLoader: true })] : [selfWorker],
    build: {
      outDir: single ? 'dist/single' : 'dist/app',
      emptyOutDir: true,
      target: 'es2022',
      // The polyfill touches `document` first thing, and the same script runs as the worker.
      modulePreload: { polyfill: false },
      // The wasm is imported ?inline anyway; this keeps other small assets inline too.
      assetsInlineLimit: single ? 100_000_000 : 4096,
    },
    server: { fs: { allow: ['..'] } },
    test: {
      root: '.',
      include: ['web/test/**/*.test.ts'],
    },
  };
});
