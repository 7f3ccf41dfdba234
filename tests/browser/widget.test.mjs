// The iframe widget on its own (served under the strict CSP): state from the URL fragment,
// re-read on hashchange, nothing stored.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { after, before, test } from 'node:test';
import { BUILT, ORIGIN, PAPER_STATE, SCALE_TEXT, fragment, html, launch, strictPage, textOf } from './embed-helpers.mjs';

let browser;
before(async () => { browser = await launch(); });
after(() => browser?.close());

const files = { '/widget.html': html(readFileSync(BUILT.widget, 'utf8')) };
const scale = (page) => page.getByTestId('param-scale').locator('td').first();

test('the fragment sets the inputs and options, and a new fragment replaces them', async (t) => {
  const { page, clean } = await strictPage(t, browser, files);
  await page.goto(`${ORIGIN}/widget.html#${fragment({ ...PAPER_STATE, tolerance: 30 })}`);
  await textOf(scale(page), SCALE_TEXT);
  assert.equal(await page.getByTestId('name-b').inputValue(), 'Station 2');
  assert.equal(await page.getByTestId('tolerance').inputValue(), '30');
  const rigid = fragment({ ...PAPER_STATE, model: 'rigid', a: { ...PAPER_STATE.a, name: 'Rigid' } });
  await page.evaluate((h) => { location.hash = h; }, rigid);
  assert.equal(await textOf(scale(page), '1.000000000000'), '1.000000000000');
  assert.equal(await page.getByTestId('model').inputValue(), 'rigid');
  assert.equal(await page.getByTestId('name-a').inputValue(), 'Rigid');
  assert.equal(await page.getByTestId('tolerance').inputValue(), '50');
  assert.equal(await page.evaluate(() => localStorage.length), 0);
  await clean();
});

test('no fragment shows the paper example; a broken one says why and changes nothing', async (t) => {
  const { page, clean } = await strictPage(t, browser, files);
  await page.goto(`${ORIGIN}/widget.html`);
  await textOf(scale(page), SCALE_TEXT);
  assert.equal(await page.getByTestId('name-a').inputValue(), 'Station A (paper Table 1)');
  const before = await page.getByTestId('points-a').inputValue();
  await page.evaluate(() => { location.hash = 's1.not-a-share-link'; });
  assert.match(await textOf(page.getByTestId('notice-link-error'), 'could not be opened'), /damaged or cut short.*Nothing was changed/);
  assert.equal(await page.getByTestId('points-a').inputValue(), before);
  assert.equal(await page.getByTestId('name-a').inputValue(), 'Station A (paper Table 1)');
  assert.equal(await scale(page).locator('[data-raw]').first().innerText(), SCALE_TEXT);
  await clean();
});
