#!/usr/bin/env node
// `npm run bench:web`: times the fit in headless Chromium, in ONE page, for 10³, 10⁵ and 10⁶ pairs:
// the pure-JS one-pass baseline (web/bench/baseline.js), the zero-copy wasm fit (fitBuffers), the
// copying fit(), leave-one-out for every point by chunks, and memory. Prints medians and the
// ratios against the baseline. Timings are never asserted anywhere.
//
// Needs web/pkg (`npm run build:wasm`). Builds web/bench/ with Vite into a temporary directory,
// serves it on 127.0.0.1 and drives /usr/bin/chromium (or CHROMIUM_PATH) with playwright-core.
//
//   node scripts/bench-web.mjs [--sizes=1000,100000,1000000] [--rounds=9] [--native] [--no-app]
//
// Then the calculator itself (scripts/bench-app.mjs): the built single file from file://, first
// result, untick, longest page-thread task and peak memory per size (needs `npm run build`).
//
// --native also runs `cargo bench -p procrustes --bench fit -- fit_into/1000000` and prints its
// median beside the wasm figure (the first run compiles the bench for a few minutes).
//
// A row is one entry of ROWS: a name, the number of timed rounds per size, and `run(page, n)`
// returning milliseconds. Add rows there.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { build } from 'vite';
import { appLines, appRows } from './bench-app.mjs';
import { staticServer } from './static-server.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const arg = (name, fallback) => process.argv.find((a) => a.startsWith(`--${name}=`))?.split('=')[1] ?? fallback;
const SIZES = arg('sizes', '1000,100000,1000000').split(',').map(Number);
const ROUNDS = Number(arg('rounds', '9'));
const NATIVE = process.argv.includes('--native');
/** --no-app leaves out the calculator's own rows (which need a build). */
const APP = !process.argv.includes('--no-app');
const CHUNK = 50_000;

/** Repeats so that small sizes are timed over at least ~10 ms. */
const repeat = (n) => Math.max(1, Math.round(20_000 / n));
const call = (page, what, n, ...args) =>
  page.evaluate(([w, k, a]) => {
    let t = 0;
    for (let i = 0; i < k; i++) t += window.bench[w](...a);
    return t / k;
  }, [what, repeat(n), args]);

/** The table's rows, each timed per size; `baseline: true` marks the one the ratios divide. */
const ROWS = [
  {
    key: 'parse',
    name: 'parse both lists (id,x,y,z CSV)',
    rounds: (n) => (n >= 1e6 ? 3 : ROUNDS),
    run: (page, n) => (n >= 1e5 ? page.evaluate(() => window.bench.parse()) : call(page, 'parse', n)),
  },
  { key: 'baseline', name: 'pure-JS one-pass fit + residuals', baseline: true, run: (page, n) => call(page, 'baseline', n) },
  { key: 'zeroCopy', name: 'wasm fitBuffers (zero-copy, views)', run: (page, n) => call(page, 'zeroCopy', n) },
  { key: 'zeroCopyInFit', name: 'wasm fitBuffers + inFit boolean[]', run: (page, n) => call(page, 'zeroCopyInFit', n) },
  { key: 'copying', name: 'wasm fit() (copies in and out)', run: (page, n) => call(page, 'copying', n) },
  {
    key: 'loo',
    name: `leave-one-out, all points, chunks of ${CHUNK / 1000}k`,
    rounds: (n) => (n >= 1e6 ? 1 : n >= 1e5 ? 3 : ROUNDS),
    run: (page, n) => page.evaluate((c) => window.bench.leaveOneOut(c), CHUNK),
  },
];

const median = (xs) => [...xs].sort((x, y) => x - y)[xs.length >> 1];
const ms = (x) => (x === undefined ? '—' : x < 1 ? x.toFixed(3) : x < 100 ? x.toFixed(2) : x.toFixed(0));
const mb = (x) => `${(x / 2 ** 20).toFixed(1)}`;

function nativeFigure() {
  const r = spawnSync('cargo', ['bench', '-p', 'procrustes', '--bench', 'fit', '--', '--warm-up-time', '1', '--measurement-time', '3', 'fit_into/1000000'], {
    cwd: root,
    encoding: 'utf8',
  });
  const m = /fit_into\/1000000\s+time:\s+\[[\d.]+ \w+ ([\d.]+) (ms|µs|s)/.exec(r.stdout ?? '');
  if (!m) return null;
  return Number(m[1]) * { ms: 1, µs: 1e-3, s: 1e3 }[m[2]];
}

async function main() {
  const out = mkdtempSync(join(tmpdir(), 'bench-web-'));
  await build({
    configFile: false,
    root: join(root, 'web', 'bench'),
    base: './',
    logLevel: 'warn',
    assetsInclude: ['**/*.wasm'],
    define: { __APP_VERSION__: '"bench"' },
    build: { outDir: out, emptyOutDir: true, target: 'es2022' },
  });
  const server = await staticServer(out);
  const launch = () =>
    chromium.launch({
      executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium',
      args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--no-first-run', '--js-flags=--expose-gc'],
    });
  const browser = await launch();
  const results = {};
  const memory = {};
  try {
    const page = await browser.newPage();
    const cdp = await page.context().newCDPSession(page);
    await cdp.send('Performance.enable');
    await page.goto(`http://127.0.0.1:${server.address().port}/index.html`);
    await page.waitForFunction(() => document.title === 'bench ready');
    const version = await browser.version();
    for (const n of SIZES) {
      await page.evaluate((k) => window.bench.setup(k), n);
      const check = await page.evaluate(() => window.bench.check());
      if (Math.abs(check.scale - check.wasmScale) > 1e-9 || Math.abs(check.meanError - check.wasmMeanError) > 1e-9 * Math.max(1, check.meanError)) {
        throw new Error(`the JS baseline disagrees with the wasm fit at n = ${n}: ${JSON.stringify(check)}`);
      }
      for (const row of ROWS) await row.run(page, n); // warm-up: compile and tier up
      // Rounds interleave the rows, so that load on a shared machine falls on all of them alike.
      const times = Object.fromEntries(ROWS.map((r) => [r.key, []]));
      for (let round = 0; round < ROUNDS; round++) {
        for (const row of ROWS) {
          if (round < (row.rounds?.(n) ?? ROUNDS)) times[row.key].push(await row.run(page, n));
        }
      }
      for (const row of ROWS) (results[row.key] ??= {})[n] = median(times[row.key]);
      await page.evaluate(() => window.gc?.());
      const metrics = Object.fromEntries((await cdp.send('Performance.getMetrics')).metrics.map((m) => [m.name, m.value]));
      const mem = await page.evaluate(() => window.bench.memory());
      memory[n] = { heap: metrics.JSHeapUsedSize, ...mem };
      process.stderr.write(`  n = ${n} done\n`);
    }
    const native = NATIVE ? nativeFigure() : null;

    const head = ['', ...SIZES.map((n) => `n = ${n.toExponential(0).replace('e+', 'e')}`)];
    const lines = [head];
    for (const row of ROWS) lines.push([`${row.name} (ms)`, ...SIZES.map((n) => ms(results[row.key][n]))]);
    const base = ROWS.find((r) => r.baseline).key;
    for (const row of ROWS.filter((r) => !r.baseline && r.key !== 'loo' && r.key !== 'parse')) {
      lines.push([`baseline / ${row.key}`, ...SIZES.map((n) => `${(results[base][n] / results[row.key][n]).toFixed(2)}×`)]);
    }
    lines.push(['leave-one-out µs per point', ...SIZES.map((n) => ((1000 * results.loo[n]) / n).toFixed(2))]);
    lines.push(['JS heap used (MB, after gc)', ...SIZES.map((n) => mb(memory[n].heap))]);
    lines.push(['wasm memory (MB)', ...SIZES.map((n) => mb(memory[n].wasm))]);
    lines.push(['page typed arrays (MB)', ...SIZES.map((n) => mb(memory[n].arrays))]);
    lines.push(['total (MB)', ...SIZES.map((n) => mb(memory[n].heap + memory[n].wasm + memory[n].arrays))]);
    const widths = head.map((_, c) => Math.max(...lines.map((l) => l[c].length)));
    console.log(`\n${version}, ${ROUNDS} rounds, medians\n`);
    for (const l of lines) console.log(l.map((cell, c) => (c === 0 ? cell.padEnd(widths[c]) : cell.padStart(widths[c]))).join('  '));
    if (APP) {
      await browser.close(); // its data set of 10⁶ pairs would weigh on the calculator's memory
      const app = await appRows(launch, { sizes: SIZES, single: process.env.BENCH_SINGLE ?? join(root, 'web', 'dist', 'single', 'index.html') });
      console.log(`\nThe calculator (web/dist/single/index.html from file://, Open file… with both lists):\n`);
      const rows = [head, ...appLines(app, SIZES, ms)];
      const w = head.map((_, c) => Math.max(...rows.map((l) => l[c].length)));
      for (const l of rows.slice(1)) console.log(l.map((cell, c) => (c === 0 ? cell.padEnd(w[c]) : cell.padStart(w[c]))).join('  '));
      console.log(`\npaper example, navigation to first result painted: ${ms(app.paper)} ms (median of 5)`);
    }
    if (native !== null) {
      const wasm1e6 = results.zeroCopy[1e6];
      console.log(`\nnative fit_into at 1e6 (cargo bench): ${ms(native)} ms; wasm fitBuffers / native = ${wasm1e6 ? (wasm1e6 / native).toFixed(2) : '—'}×`);
    } else {
      console.log('\nnative: cargo bench -p procrustes --bench fit -- fit_into/1000000   (or run this script with --native)');
    }
  } finally {
    await browser.close();
    server.close();
    rmSync(out, { recursive: true, force: true });
  }
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
