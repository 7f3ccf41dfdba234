// The calculator on the single offline file: the paper's figures, pasted tables, excluding a
// point, bad input, persistence and the Clear confirmation.
import assert from 'node:assert/strict';
import { after, before, test } from 'node:test';
import { EXPECTED, cell, confirmClick, eventually, figures, launch, openApp, paper, pointList, stored } from './helpers.mjs';

let browser;
before(async () => { browser = await launch(); });
after(() => browser?.close());

/** A coordinate as PDFs print it: digit groups of 3 on both sides of the decimal point. */
function printed(v) {
  const [int, frac] = Math.abs(v).toFixed(4).split('.');
  const sign = v < 0 ? '-' : '';
  return `${sign}${int.replace(/\B(?=(\d{3})+$)/g, ' ')}.${frac.replace(/(\d{3})(?=\d)/g, '$1 ')}`;
}

/** Tables 1 and 2 as copied out of the paper: tab-separated, with the Chinese header. */
function printedTable(points) {
  return ['点号\tX\tY\tZ', ...points.map((p, i) => [paper.ids[i], ...p.map(printed)].join('\t'))].join('\n');
}

function assertPaperFigures(f) {
  assert.equal(f.scale, EXPECTED.scaleText);
  assert.equal(f.ppm, EXPECTED.ppmText);
  assert.ok(Math.abs(f.meanError - EXPECTED.meanError) <= 0.05, `M = ${f.meanError}, paper ${EXPECTED.meanError}`);
  assert.equal(f.maxAbs.length, 3, f.maxText);
  f.maxAbs.forEach((v, k) => assert.ok(Math.abs(v - EXPECTED.maxAbs[k]) <= 0.05, `max |${'xyz'[k]}| = ${v}, paper ${EXPECTED.maxAbs[k]}`));
}

async function clearAll(page) {
  await confirmClick(page, 'clear', true);
  await eventually(async () => assert.equal(await page.getByTestId('points-a').inputValue(), ''));
}

test('a. Load example from file:// shows the paper\'s S, M and maxima', async (t) => {
  const { page } = await openApp(t, browser);
  assert.ok(page.url().startsWith('file://'));
  // Own points first, so that Load example has to replace them (and asks).
  await page.getByTestId('points-b').fill(pointList(paper.ids, paper.paper.table3_vendor));
  await eventually(async () => assert.notEqual((await figures(page)).scale, EXPECTED.scaleText));
  const message = await confirmClick(page, 'load-example', true);
  assert.match(message, /example/i);
  await eventually(async () => assertPaperFigures(await figures(page)));
  assert.equal(await cell(page, 'stat-n'), '9 / 9');
});

test('b. Tables pasted as printed (tabs, digit-group spaces, Chinese header) give the same figures', async (t) => {
  const { page } = await openApp(t, browser);
  await clearAll(page);
  assert.equal(await page.getByTestId('stat-m').count(), 0);
  await page.getByTestId('points-a').fill(printedTable(paper.a));
  await page.getByTestId('points-b').fill(printedTable(paper.b));
  await eventually(async () => assertPaperFigures(await figures(page)));
  for (const side of ['a', 'b']) {
    const status = await page.getByTestId(`status-${side}`).innerText();
    assert.match(status, /9 points/);
    assert.match(status, /tab-separated/);
    assert.match(status, /header on line 1/);
  }
});

test('c. Unticking point 8 refits at once; a fresh page without point 8 agrees', async (t) => {
  const { page } = await openApp(t, browser);
  const row8 = page.locator('[data-testid="residual-row"][data-id="8"]');
  // [order, id, dx, dy, dz, |d|, leave-one-out |d|]
  const rowFigures = () => row8.locator('[data-raw]').allInnerTexts();
  // The result arrives from the engine after the page is up: wait for the row's figures.
  const looBefore = await eventually(async () => {
    const loo = (await rowFigures())[6];
    assert.match(loo ?? '', /^\d+\.\d$/, `leave-one-out |d| of point 8 before: ${loo}`);
    return loo;
  });
  const before = await figures(page);
  await page.getByRole('checkbox', { name: 'Use point 8 in the fit' }).uncheck();
  await eventually(async () => assert.equal(await cell(page, 'stat-n'), '8 / 9'));
  const excluded = await figures(page);
  assert.notEqual(excluded.meanError, before.meanError);
  assert.match(await row8.getAttribute('class'), /\bexcluded\b/);
  assert.equal(await row8.getByTestId('in-fit').isChecked(), false);
  // Left out, point 8's |d| and leave-one-out |d| are both its residual under the 8-point fit,
  // which is what its leave-one-out |d| was before.
  const [, , , , , d, loo] = await rowFigures();
  assert.match(loo, /^\d+\.\d$/, `leave-one-out |d| of point 8: ${loo}`);
  assert.equal(d, looBefore);
  assert.equal(loo, looBefore);

  // Second route: the same data with point 8 deleted, in a fresh page.
  const { page: other } = await openApp(t, browser);
  await clearAll(other);
  const keep = paper.ids.map((_, i) => i).filter((i) => paper.ids[i] !== '8');
  await other.getByTestId('points-a').fill(pointList(keep.map((i) => paper.ids[i]), keep.map((i) => paper.a[i])));
  await other.getByTestId('points-b').fill(pointList(keep.map((i) => paper.ids[i]), keep.map((i) => paper.b[i])));
  await eventually(async () => assert.equal(await cell(other, 'stat-n'), '8 / 8'));
  const reference = await figures(other);
  assert.equal(excluded.meanError, reference.meanError);
  assert.equal(excluded.maxText, reference.maxText);
  assert.equal(excluded.scale, reference.scale);
});

test('d. A bad coordinate names line and column, and the typed text is kept, also after reload', async (t) => {
  const { page } = await openApp(t, browser);
  const b = page.getByTestId('points-b');
  await b.fill(printedTable(paper.b));
  await eventually(async () => assertPaperFigures(await figures(page)));
  // Select the y field of line 4 and type over it key by key, as a user would.
  const text = await b.inputValue();
  const lines = text.split('\n');
  const fields = lines[3].split('\t');
  const start = lines.slice(0, 3).join('\n').length + 1 + fields[0].length + 1 + fields[1].length + 1;
  await b.evaluate((el, [s, e]) => { el.focus(); el.setSelectionRange(s, e); }, [start, start + fields[2].length]);
  await page.keyboard.type('12,5x');
  const typed = text.slice(0, start) + '12,5x' + text.slice(start + fields[2].length);
  const alert = page.getByTestId('status-b').getByRole('alert');
  await eventually(async () => assert.match(await alert.innerText(), /line 4, column 3: "12,5x" is not a number/));
  assert.equal(await b.inputValue(), typed);
  assert.equal(await page.getByTestId('stat-m').count(), 0);

  await stored(page, '12,5x');
  await page.reload();
  assert.equal(await page.getByTestId('points-b').inputValue(), typed);
  await eventually(async () => assert.match(await alert.innerText(), /line 4, column 3/));
});

test('e. Frame name, model and tolerance survive a reload, and the results are recomputed', async (t) => {
  const { page } = await openApp(t, browser);
  await page.getByTestId('name-a').fill('Hall 3 — reference');
  await page.getByTestId('model').selectOption('rigid');
  await page.getByTestId('tolerance').fill('30');
  await stored(page, '"text": "30"');
  await stored(page, 'Hall 3 — reference');
  await page.reload();
  await page.getByTestId('points-a').waitFor();
  assert.equal(await page.getByTestId('name-a').inputValue(), 'Hall 3 — reference');
  assert.equal(await page.getByTestId('model').inputValue(), 'rigid');
  assert.equal(await page.getByTestId('tolerance').inputValue(), '30');
  await eventually(async () => assert.equal(parseFloat(await cell(page, 'stat-m')), EXPECTED.rigidMeanError));
  assert.equal(await cell(page, 'param-scale'), '1.000000000000');
  assert.match(await page.getByTestId('chart').locator('.chart-key').innerText(), /±30\.0 µm/);
  // Over-tolerance rows follow the restored tolerance: exactly the rows with |d| > 30.
  for (const row of await page.getByTestId('residual-row').all()) {
    const d = parseFloat((await row.locator('[data-raw]').allInnerTexts())[5]);
    assert.equal(/\bover\b/.test((await row.getAttribute('class')) ?? ''), d > 30, `row ${await row.getAttribute('data-id')}, |d| = ${d}`);
  }
});

test('j. Clear asks first: dismissed, nothing changes; accepted, both lists are empty', async (t) => {
  const { page } = await openApp(t, browser);
  const before = [await page.getByTestId('points-a').inputValue(), await page.getByTestId('points-b').inputValue()];
  assert.ok(before[0].length > 100 && before[1].length > 100);
  const message = await confirmClick(page, 'clear', false);
  assert.match(message, /clear/i);
  await page.waitForTimeout(300);
  assert.equal(await page.getByTestId('points-a').inputValue(), before[0]);
  assert.equal(await page.getByTestId('points-b').inputValue(), before[1]);
  assertPaperFigures(await figures(page));

  await confirmClick(page, 'clear', true);
  await eventually(async () => assert.equal(await page.getByTestId('points-a').inputValue(), ''));
  assert.equal(await page.getByTestId('points-b').inputValue(), '');
  assert.equal(await page.getByTestId('name-a').inputValue(), '');
  assert.equal(await page.getByTestId('stat-m').count(), 0);
  await page.reload();
  assert.equal(await page.getByTestId('points-a').inputValue(), '');
});

test('l. Error columns sort worst first on the first click, and focus stays on the sort button', async (t) => {
  const { page } = await openApp(t, browser);
  await page.getByTestId('residual-row').first().waitFor();
  const column = (k) => page.getByTestId('residual-row').evaluateAll((rows, i) => rows.map((r) => Math.abs(parseFloat(r.querySelectorAll('[data-raw]')[i].textContent))), k);
  const ids = () => page.getByTestId('residual-row').evaluateAll((rows) => rows.map((r) => r.dataset.id));
  await page.getByTestId('sort-d').click();
  await eventually(async () => assert.equal(await page.getByTestId('sort-d').locator('xpath=..').getAttribute('aria-sort'), 'descending'));
  const d = await column(5);
  assert.deepEqual(d, [...d].sort((p, q) => q - p), `|d| worst first: ${d}`);
  assert.equal((await ids())[0], await cell(page, 'stat-worst'), 'the first row is the Summary\'s worst point');
  assert.equal(await page.evaluate(() => document.activeElement?.dataset.testid), 'sort-d');
  await page.keyboard.press('Enter');
  await eventually(async () => assert.equal(await page.getByTestId('sort-d').locator('xpath=..').getAttribute('aria-sort'), 'ascending'));
  const up = await column(5);
  assert.deepEqual(up, [...up].sort((p, q) => p - q));
  assert.equal(await page.evaluate(() => document.activeElement?.dataset.testid), 'sort-d');
  await page.getByTestId('sort-dy').click();
  await eventually(async () => assert.equal(await page.getByTestId('sort-dy').locator('xpath=..').getAttribute('aria-sort'), 'descending'));
  const dy = await column(3);
  assert.deepEqual(dy, [...dy].sort((p, q) => q - p), `|dy| worst first: ${dy}`);
  await page.getByTestId('sort-order').click();
  await eventually(async () => assert.deepEqual(await ids(), paper.ids));
});
