// The documented embedding examples (examples/embed/), opened from file:// as a user would after
// `npm run build`: each computes the paper's S.
import assert from 'node:assert/strict';
import { after, before, test } from 'node:test';
import { SCALE_TEXT, fileUrl, launch, openPage, paper, textOf } from './embed-helpers.mjs';
import { eventually } from './helpers.mjs';

let browser;
before(async () => { browser = await launch(); });
after(() => browser?.close());

/** The example page, and the engine workers it started (each calculator starts its own). */
const open = async (t, name) => {
  const page = await openPage(t, browser);
  const workers = [];
  page.on('worker', (w) => workers.push(w));
  await page.goto(fileUrl('examples', 'embed', name));
  return Object.assign(page, { workers });
};

/** `count` calculators ran their engine in a worker (blob: URLs of the opaque file:// and
 * sandboxed origins), and none says it computes on the page thread. */
async function inWorkers(page, roots, count) {
  await eventually(() => assert.equal(page.workers.length, count, `workers: ${page.workers.map((w) => w.url())}`));
  for (const w of page.workers) {
    assert.match(w.url(), /^blob:null\//);
    assert.equal(await w.evaluate(() => self.name), 'procrustes-engine');
  }
  for (const root of roots) assert.equal(await root.getByTestId('notice-no-worker').count(), 0);
}

test('confluence.html: the iframe widget and the compact element', async (t) => {
  const page = await open(t, 'confluence.html');
  const frame = page.frameLocator('#widget');
  assert.match(await textOf(frame.getByTestId('param-scale'), SCALE_TEXT), new RegExp(SCALE_TEXT));
  assert.equal(await frame.getByTestId('name-a').inputValue(), 'Station 1');
  const el = page.locator('#element');
  assert.match(await textOf(el.getByTestId('param-scale'), SCALE_TEXT), new RegExp(SCALE_TEXT));
  // residual-unit="um" and tolerance="40" reached the options; compact hides the comparison.
  assert.equal(await el.getByTestId('residual-unit').inputValue(), 'µm');
  assert.equal(await el.getByTestId('tolerance').inputValue(), '40');
  assert.equal(await el.locator('.comparison').isVisible(), false);
  assert.equal(await el.getByTestId('residual-table').isVisible(), true);
  // The widget in its sandboxed frame and the element on the page, each with its worker.
  await inWorkers(page, [frame, el], 2);
});

test('mediawiki.html: the widget in Chinese', async (t) => {
  const page = await open(t, 'mediawiki.html');
  const frame = page.frameLocator('#widget');
  assert.match(await textOf(frame.getByTestId('param-scale'), SCALE_TEXT), new RegExp(SCALE_TEXT));
  // The widget is marked embedded, so the calculator's root (not <html>) carries the language.
  assert.equal(await frame.locator('#app').getAttribute('lang'), 'zh-Hans');
  assert.equal(await frame.getByTestId('lang').inputValue(), 'zh');
  await inWorkers(page, [frame], 1);
});

test('intranet.html: the element with a preset script, and the page reading its result event', async (t) => {
  const page = await open(t, 'intranet.html');
  const el = page.locator('#calc');
  assert.match(await textOf(el.getByTestId('param-scale'), SCALE_TEXT), new RegExp(SCALE_TEXT));
  assert.equal(await el.getByTestId('name-a').inputValue(), 'Station 1');
  assert.equal(await el.getByTestId('name-b').inputValue(), '');
  assert.equal(await textOf(page.locator('#scale'), SCALE_TEXT), SCALE_TEXT);
  assert.ok(paper.ids.includes(await page.locator('#worst').innerText()));
  // Not compact: the comparison is there.
  assert.equal(await el.locator('.comparison').isVisible(), true);
  await inWorkers(page, [el], 1);
});
