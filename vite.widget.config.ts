// The iframe widget as one self-contained HTML file, like the single-file page:
// web/dist/widget/widget.html.
import { fileURLToPath } from 'node:url';
import { defineConfig, mergeConfig } from 'vite';
import base from './vite.config.ts';

export default defineConfig((env) =>
  mergeConfig(base({ ...env, mode: 'single' }), {
    build: {
      outDir: 'dist/widget',
      rolldownOptions: { input: fileURLToPath(new URL('./web/widget.html', import.meta.url)) },
    },
  }),
);
