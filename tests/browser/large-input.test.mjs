// Bad input at scale: a file past the size limit is refused before it is read, and one bad value
// at line 900 000 of a million-line file is named while the page stays usable (the worker reads
// it; the page thread never blocks for long).
import assert from 'node:assert/strict';
import { mkdtempSync, rmSync, truncateSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before, test } from 'node:test';
import { eventually, launch, openApp } from './helpers.mjs';

let browser;
const dir = mkdtempSync(join(tmpdir(), 'procrustes-large-'));
before(async () => {
  browser = await launch();
});
after(async () => {
  await browser?.close();
  rmSync(dir, { recursive: true, force: true });
});

/** Records long tasks of the page thread from now on. */
async function watchLongTasks(page) {
  await page.evaluate(() => {
    window.__long = [];
    new PerformanceObserver((l) => {
      for (const e of l.getEntries()) window.__long.push(Math.round(e.duration));
    }).observe({ type: 'longtask' });
  });
  return () => page.evaluate(() => window.__long);
}

test('a 200 MB file is refused with its size, and the pane keeps its text', async (t) => {
  const { page } = await openApp(t, browser);
  const before = await page.getByTestId('points-a').inputValue();
  const path = join(dir, 'huge.csv');
  writeFileSync(path, '');
  truncateSync(path, 200_000_000); // sparse: no 200 MB written to disk
  await page.getByTestId('file-a').setInputFiles(path);
  const notice = page.getByTestId('notice-file-error');
  await notice.waitFor();
  assert.match(await notice.textContent(), /huge\.csv.*200 MB.*100 MB/s);
  assert.equal(await page.getByTestId('points-a').inputValue(), before);
});

test('one bad value at line 900 000 of a million lines is named; the page stays usable', async (t) => {
  const lines = ['id,x,y,z'];
  for (let i = 1; i < 1_000_000; i++) lines.push(i === 899_999 ? `P${i},12.34.5,2.5,3.25` : `P${i},${(i * 0.37).toFixed(4)},${(i * 0.11).toFixed(4)},${(i % 977).toFixed(4)}`);
  const path = join(dir, 'million.csv');
  writeFileSync(path, lines.join('\n') + '\n');
  const { page } = await openApp(t, browser);
  const longTasks = await watchLongTasks(page);
  await page.getByTestId('file-a').setInputFiles(path);
  // While the worker reads it, typing still works at once.
  const name = page.getByTestId('name-a');
  await name.fill('Station 7');
  assert.equal(await name.inputValue(), 'Station 7');
  await eventually(async () => assert.match(await page.getByTestId('status-a').textContent(), /line 900000/), 120_000);
  const status = await page.getByTestId('status-a').textContent();
  assert.match(status, /line 900000, column 2/);
  // No text box holds a million lines: the bad line itself is shown.
  assert.match(await page.getByTestId('line-text-a').textContent(), /P899999,12\.34\.5,2\.5,3\.25/);
  // Opening the 38 MB file costs the page thread a task or two of 100–300 ms on a loaded 2-core
  // machine (measured in CI: 220 and 289 ms): decoding it (about 50 ms when quiet), counting its
  // lines for the preview and handing the text to the worker; the page keeps the text. The bound
  // catches a freeze (the old page-thread parse took seconds), not those.
  const long = (await longTasks()).filter((d) => d > 500);
  assert.deepEqual(long, [], `page-thread tasks over 500 ms: ${long.join(', ')}`);
});
