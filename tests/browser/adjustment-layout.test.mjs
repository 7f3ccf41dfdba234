// The adjustment's interface for review (test-artifacts/, not committed): the uncertainty panels,
// the adjustment options, the statistics, residual and vector sections with the tracker example
// and other points, at 1280 and 800 px, in Chinese and in print. At 800 px nothing widens the page.
import assert from 'node:assert/strict';
import { after, before, test } from 'node:test';
import { EXPECTED, adjustEverything, artifact, eventually, figures, launch, newContext, openApp } from './helpers.mjs';

let browser;
before(async () => { browser = await launch(); });
after(() => browser?.close());

const SECTIONS = ['uncertainty-a', 'adjustment', 'statistics', 'residual-table', 'vectors', 'others-output'];

/** The example with the tracker example in both frames, S held, a bumped point, snooping on
 * and two other points. */
async function adjusted(t, options) {
  const context = await newContext(browser, options);
  const { page } = await openApp(t, browser, { context });
  await eventually(async () => assert.equal((await figures(page)).scale, EXPECTED.scaleText));
  await adjustEverything(page, 'P1, 100, 200, 300\nP2, 1000, 2000, 30\n');
  await page.getByTestId('verdict').waitFor();
  await page.getByTestId('correlation').waitFor();
  return page;
}

async function shoot(page, name) {
  await page.screenshot({ path: artifact(`adjustment-${name}.png`), fullPage: true });
  for (const id of SECTIONS) {
    const el = page.getByTestId(id).first();
    if (await el.isVisible()) await el.screenshot({ path: artifact(`adjustment-${name}-${id}.png`) });
  }
}

test('screenshots: wide (1280)', async (t) => {
  const page = await adjusted(t, { viewport: { width: 1280, height: 900 } });
  await shoot(page, '1280');
});

test('at 800 px the adjustment UI does not widen the page', async (t) => {
  const page = await adjusted(t, { viewport: { width: 800, height: 900 } });
  const scrollWidth = await page.evaluate(() => document.body.scrollWidth);
  assert.ok(scrollWidth <= 800, `document.body.scrollWidth = ${scrollWidth} > 800`);
  await shoot(page, '800');
});

test('screenshots: Chinese (zh-CN)', async (t) => {
  const page = await adjusted(t, { viewport: { width: 1280, height: 900 }, locale: 'zh-CN' });
  assert.equal(await page.getByTestId('lang').inputValue(), 'zh');
  await shoot(page, 'zh-CN');
});

test('screenshots: print media', async (t) => {
  const page = await adjusted(t, { viewport: { width: 1280, height: 900 } });
  await page.emulateMedia({ media: 'print' });
  await page.screenshot({ path: artifact('adjustment-print.png'), fullPage: true });
  for (const id of ['statistics', 'vectors']) await page.getByTestId(id).screenshot({ path: artifact(`adjustment-print-${id}.png`) });
  // The adjustment's inputs are screen-only controls; what was held prints in the results.
  assert.equal(await page.getByTestId('uncertainty-a').isVisible(), false, 'the uncertainty panel prints');
});
