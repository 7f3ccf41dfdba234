// Builds the calculator twice: the usual multi-file site, and (mode "single") one
// self-contained HTML file with the wasm, JS and CSS inlined.
import { readFileSync } from 'node:fs';
import { defineConfig } from 'vite';
import { viteSingleFile } from 'vite-plugin-singlefile';

export default defineConfig(({ mode }) => {
  const single = mode === 'single';
  const version = JSON.parse(readFileSync(new URL('./package.json', import.meta.url), 'utf8')).version as string;
  return {
    define: { __APP_VERSION__: JSON.stringify(version) },
    root: 'web',
    base: './',
    assetsInclude: ['**/*.wasm', '**/*.deflate'],
    plugins: single ? [viteSingleFile({ removeViteModuleLoader: true })] : [],
    build: {
      outDir: single ? 'dist/single' : 'dist/app',
      emptyOutDir: true,
      target: 'es2022',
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
