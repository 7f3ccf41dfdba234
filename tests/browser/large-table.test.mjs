// 10⁵ common points opened with "Open file…" into both panes: the result appears, the residual
// table (a virtual window) scrolls to its last row, and the page thread never froze: no long task
// over 200 ms from opening the files to the last row (a generous bound that still catches a
// freeze; the engine runs in a worker). Then the end of the scroll range and a refit at the
// bottom of the table.
//
// PROCRUSTES_SINGLE=/path/to/index.html runs it against another build of the single file (the
// default is web/dist/single/index.html, as for every browser test).
import assert from 'node:assert/strict';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { after, before, test } from 'node:test';
import { eventually, launch, newContext, openApp as openSingle } from './helpers.mjs';

const OTHER = process.env.PROCRUSTES_SINGLE;
/** openApp, on the other build where one is named. */
async function openApp(t, browser, options) {
  if (!OTHER) return openSingle(t, browser, options);
  const page = await options.context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e));
  t.after(async () => {
    await options.context.close();
    if (errors.length) throw new Error(`uncaught page errors: ${errors.map((e) => e.message).join('; ')}`);
  });
  await page.goto(pathToFileURL(OTHER).href);
  await page.getByTestId('points-a').waitFor();
  return { context: options.context, page };
}

let browser;
before(async () => { browser = await launch(); });
after(() => browser?.close());

const N = 100_000;
const LONG_TASK_MS = 200;

/** A deterministic pseudo-random sequence (mulberry32), so the files are the same every run. */
function random(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** A and B of n points, B a rotated, shifted copy of A with 20 µm of noise, in mm. */
function lists(n) {
  const rnd = random(10);
  const [c, s] = [Math.cos(0.3), Math.sin(0.3)];
  const a = ['point, x, y, z'];
  const b = ['point, x, y, z'];
  for (let i = 0; i < n; i++) {
    const [x, y, z] = [rnd() * 20000 - 10000, rnd() * 8000 - 4000, rnd() * 3000];
    const noise = () => (rnd() - 0.5) * 0.04;
    a.push(`P${i + 1}, ${x.toFixed(4)}, ${y.toFixed(4)}, ${z.toFixed(4)}`);
    // a = R·b + T, so b = Rᵀ·(a − T).
    const [u, v, w] = [x - 1500, y + 700, z - 25];
    b.push(`P${i + 1}, ${(c * u + s * v + noise()).toFixed(4)}, ${(-s * u + c * v + noise()).toFixed(4)}, ${(w + noise()).toFixed(4)}`);
  }
  return [a.join('\n') + '\n', b.join('\n') + '\n'];
}

test(`${N} common points from files: result, last table row, no long task over ${LONG_TASK_MS} ms`, { timeout: 180_000 }, async (t) => {
  const context = await newContext(browser);
  // Long tasks from the start, each with its start time, so that only those after the files
  // were opened are judged.
  await context.addInitScript(() => {
    window.__longTasks = [];
    try {
      new PerformanceObserver((list) => {
        for (const e of list.getEntries()) window.__longTasks.push({ start: e.startTime, duration: e.duration });
      }).observe({ type: 'longtask', buffered: true });
    } catch {
      window.__longTasks = null;
    }
  });
  const { page } = await openApp(t, browser, { context });
  assert.notEqual(await page.evaluate(() => window.__longTasks), null, 'this Chromium reports no long tasks');
  // Files on disk, as a user opens them: a buffer would be turned into a File by the test
  // harness's own script on the page thread, a long task of its own.
  const dir = mkdtempSync(join(tmpdir(), 'large-table-'));
  t.after(() => rmSync(dir, { recursive: true, force: true }));
  const paths = lists(N).map((text, i) => {
    const path = join(dir, `${'ab'[i]}.csv`);
    writeFileSync(path, text);
    return path;
  });
  const from = await page.evaluate(() => performance.now());
  await page.getByTestId('file-a').setInputFiles(paths[0]);
  await page.getByTestId('file-b').setInputFiles(paths[1]);

  // The result: the statistics count every point, and the table lists the first rows.
  await eventually(async () => {
    const n = await page.getByTestId('stat-n').locator('td').first().innerText();
    assert.match(n.replace(/[\s,\u202f]/g, ''), new RegExp(`^${N}\\b`));
  }, 120_000);
  await eventually(async () => assert.equal(await page.getByTestId('residual-row').first().getAttribute('data-id'), 'P1'), 30_000);
  const rowsInDom = await page.getByTestId('residual-row').count();
  assert.ok(rowsInDom < 200, `${rowsInDom} rows in the DOM: the table is not a window`);
  assert.equal(await page.getByTestId('residual-table').getAttribute('aria-rowcount'), String(N + 1));

  // Scrolled to the end, the last row (the list's last point, in list order) is drawn and in view.
  const box = page.getByTestId('residual-scroll');
  await box.evaluate((el) => { el.scrollTop = el.scrollHeight; });
  const last = await eventually(async () => {
    const id = await page.getByTestId('residual-row').last().getAttribute('data-id');
    assert.equal(id, `P${N}`);
    return page.locator(`[data-testid="residual-row"][data-id="P${N}"]`);
  }, 10_000);
  const [row, view] = await Promise.all([last.boundingBox(), box.boundingBox()]);
  assert.ok(row && view && row.y >= view.y - 1 && row.y + row.height <= view.y + view.height + 1, `the last row ${JSON.stringify(row)} is not inside the scroll box ${JSON.stringify(view)}`);
  assert.equal(await last.locator('th [data-raw]').innerText(), `P${N}`);
  // The heading stays in view over the scrolled rows.
  const head = await page.getByTestId('sort-d').boundingBox();
  assert.ok(head && head.y >= view.y - 1 && head.y < view.y + 60, `the sticky heading is at ${JSON.stringify(head)}, the box at ${JSON.stringify(view)}`);

  // Unticking the last point refits; its row stays in view with its box unticked and focused.
  await last.getByTestId('in-fit').uncheck();
  await eventually(async () => {
    const n = await page.getByTestId('stat-n').locator('td').first().innerText();
    assert.match(n.replace(/[\s,\u202f]/g, ''), new RegExp(`^${N - 1}\\b`));
  }, 60_000);
  await eventually(async () => {
    const row = page.locator(`[data-testid="residual-row"][data-id="P${N}"]`);
    assert.equal(await row.getAttribute('class'), 'excluded');
    assert.equal(await page.evaluate(() => document.activeElement?.dataset.focus), `in-fit:P${N}`);
  }, 10_000);

  // The page measured its paint after the refit (procrustes:render, read by the bench).
  const render = await page.evaluate(() => performance.getEntriesByName('procrustes:render').length);
  assert.ok(render > 0, 'no procrustes:render measure after a result');
  // The scroll range stays under every browser's limit.
  assert.ok(await box.evaluate((el) => el.scrollHeight) < 10_100_000);

  // Let the last frames land, then judge the long tasks since the files were opened.
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const tasks = (await page.evaluate(() => window.__longTasks)).filter((e) => e.start >= from);
  const longest = tasks.reduce((m, e) => Math.max(m, e.duration), 0);
  t.diagnostic(`long tasks after opening the files: ${tasks.length}, the longest ${longest.toFixed(0)} ms`);
  const over = tasks.filter((e) => e.duration > LONG_TASK_MS).map((e) => `${e.duration.toFixed(0)} ms at ${(e.start - from).toFixed(0)} ms`);
  assert.deepEqual(over, [], `long tasks over ${LONG_TASK_MS} ms on the page thread`);
});
