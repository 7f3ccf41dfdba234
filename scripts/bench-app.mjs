// The calculator itself under `npm run bench:web` (called by scripts/bench-web.mjs): the built
// single file from file://, in headless Chromium, as a user meets it. Per size, a fresh page opens
// two files with "Open file…", and the table gives:
// - first result: from the files given to the page to the first result painted (the worker
//   parses, pairs and fits; leave-one-out and the tests follow);
// - complete: to the last result painted (leave-one-out for every point and the tests done);
// - untick render: the page-thread paint of the result after unticking one point (the
//   `procrustes:render` measure, median of 5), and untick total: click to that paint;
// - longest page-thread task (PerformanceObserver 'longtask') over the whole run;
// - memory: peak resident set (VmHWM) of the renderer process, which holds the page and its
//   worker, with the wasm memory of both.
// Plus the paper's example: navigation to its first result painted, from file://.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';

/** A similarity of 10⁻⁵ scale with 10 µm of noise, as web/bench/bench.ts makes. */
function files(dir, n) {
  const a = ['id,x,y,z'];
  const b = ['id,x,y,z'];
  const c = Math.cos(0.3);
  const s = Math.sin(0.3);
  for (let i = 0; i < n; i++) {
    const p = [4000 * Math.sin(i * 0.618), 4000 * Math.cos(i * 0.414), 600 * Math.sin(i * 0.273)];
    const noise = 0.01 * Math.sin(i * 12.9898);
    const q = [1.00001 * (c * p[0] - s * p[1]) + 105.3 + noise, 1.00001 * (s * p[0] + c * p[1]) - 42.1, 1.00001 * p[2] + 7.7];
    a.push(`P${i + 1},${q.map((v) => v.toFixed(4)).join(',')}`);
    b.push(`P${i + 1},${p.map((v) => v.toFixed(4)).join(',')}`);
  }
  const paths = [join(dir, `a-${n}.csv`), join(dir, `b-${n}.csv`)];
  writeFileSync(paths[0], a.join('\n') + '\n');
  writeFileSync(paths[1], b.join('\n') + '\n');
  return paths;
}

/** Peak resident memory (MB) of the renderer processes under `root` (this script: the one browser it
 * has open), which hold the page and its worker. */
function rendererPeak(root) {
  const children = (pid) => {
    try {
      return execFileSync('pgrep', ['-P', String(pid)], { encoding: 'utf8' }).split('\n').filter(Boolean).map(Number);
    } catch {
      return [];
    }
  };
  const all = [];
  const walk = (pid) => children(pid).forEach((c) => (all.push(c), walk(c)));
  walk(root);
  let peak = 0;
  for (const pid of all) {
    try {
      if (!readFileSync(`/proc/${pid}/cmdline`, 'utf8').includes('--type=renderer')) continue;
      const m = /VmHWM:\s+(\d+) kB/.exec(readFileSync(`/proc/${pid}/status`, 'utf8'));
      if (m) peak = Math.max(peak, Number(m[1]) / 1024);
    } catch {
      // gone meanwhile
    }
  }
  return peak;
}

const renders = (page) => page.evaluate(() => performance.getEntriesByName('procrustes:render').map((e) => [e.startTime, e.duration]));
const stat = (page) => page.getByTestId('stat-n').textContent().catch(() => '');

async function watch(page) {
  await page.evaluate(() => {
    window.__long = [];
    new PerformanceObserver((l) => {
      for (const e of l.getEntries()) window.__long.push(e.duration);
    }).observe({ type: 'longtask' });
  });
}

/** Waits until the page shows `n` points in the fit ("n / all") and no progress bar. */
async function settled(page, n) {
  await page.waitForFunction(
    (k) => /^\D*(\d+)/.exec(document.querySelector('[data-testid=stat-n]')?.textContent ?? '')?.[1] === String(k) && !document.querySelector('[data-testid=progress] progress'),
    n,
    { timeout: 600_000, polling: 20 },
  );
}

export async function appRows(launch, { sizes, single }) {
  if (!existsSync(single)) throw new Error(`${single} is missing: run npm run build first`);
  const url = pathToFileURL(single).href;
  const dir = mkdtempSync(join(tmpdir(), 'bench-app-'));
  const out = {};
  try {
    const browser = await launch();
    // The paper's example, five fresh loads.
    const paper = [];
    for (let k = 0; k < 5; k++) {
      const page = await browser.newPage();
      await page.goto(url);
      await page.waitForFunction(() => performance.getEntriesByName('procrustes:render').length > 0, null, { timeout: 30_000 });
      const [start, duration] = (await renders(page))[0];
      paper.push(start + duration);
      await page.close();
    }
    await browser.close();
    // The renderer of a fresh browser with the paper's example: the baseline the sizes add to.
    const base = await launch();
    const basePage = await base.newPage();
    await basePage.goto(url);
    await settled(basePage, 9);
    out.paperMemory = rendererPeak(process.pid);
    await base.close();
    out.paper = paper.sort((x, y) => x - y)[2];

    for (const n of sizes) {
      const [fa, fb] = files(dir, n);
      const b = await launch();
      const page = await b.newPage();
      await page.goto(url);
      await settled(page, 9);
      await watch(page);
      const before = (await renders(page)).length;
      const t0 = await page.evaluate(() => performance.now());
      await page.getByTestId('file-a').setInputFiles(fa);
      await page.getByTestId('file-b').setInputFiles(fb);
      await page.waitForFunction((k) => /\/\s*(\d+)/.exec(document.querySelector('[data-testid=stat-n]')?.textContent ?? '')?.[1] === String(k), n, { timeout: 600_000, polling: 20 });
      // The measure is recorded just after the paint that shows the count.
      await page.waitForFunction((k) => performance.getEntriesByName('procrustes:render').length > k, before, { timeout: 60_000, polling: 20 });
      const first = (await renders(page)).slice(before).find(() => true);
      await settled(page, n);
      const all = (await renders(page)).slice(before);
      const last = all[all.length - 1];
      const untick = [];
      const total = [];
      for (let k = 0; k < 5; k++) {
        const box = page.getByTestId('in-fit').first();
        const count = (await renders(page)).length;
        const c0 = await page.evaluate(() => performance.now());
        if (k % 2 === 0) await box.uncheck();
        else await box.check();
        await settled(page, k % 2 === 0 ? n - 1 : n);
        const r = (await renders(page)).slice(count);
        const done = r[r.length - 1];
        untick.push(done[1]);
        total.push(done[0] + done[1] - c0);
      }
      const med = (xs) => [...xs].sort((x, y) => x - y)[xs.length >> 1];
      const longest = Math.max(0, ...(await page.evaluate(() => window.__long)));
      out[n] = {
        first: first ? first[0] + first[1] - t0 : NaN,
        complete: last[0] + last[1] - t0,
        untickRender: med(untick),
        untickTotal: med(total),
        longest,
        memory: rendererPeak(process.pid),
        shown: await stat(page),
      };
      await b.close();
      process.stderr.write(`  calculator, n = ${n} done\n`);
    }
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
  return out;
}

/** The rows as lines of the printed table. */
export function appLines(r, sizes, ms) {
  return [
    ['calculator: first result after opening the files (ms)', ...sizes.map((n) => ms(r[n].first))],
    ['calculator: complete, leave-one-out and tests (ms)', ...sizes.map((n) => ms(r[n].complete))],
    ['calculator: untick, page render (ms, median of 5)', ...sizes.map((n) => ms(r[n].untickRender))],
    ['calculator: untick, click to result painted (ms)', ...sizes.map((n) => ms(r[n].untickTotal))],
    ['calculator: longest page-thread task (ms)', ...sizes.map((n) => ms(r[n].longest))],
    ['calculator: peak memory, page + worker (MB, renderer VmHWM)', ...sizes.map((n) => r[n].memory.toFixed(0))],
    ['  over the paper example\'s page (MB)', ...sizes.map((n) => (r[n].memory - r.paperMemory).toFixed(0))],
  ];
}
