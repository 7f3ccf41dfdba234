// The documented embedding examples (examples/embed/), opened from file:// as a user would after
// `npm run build`: each computes the paper's S.
import assert from 'node:assert/strict';
import { after, before, test } from 'node:test';
import { SCALE_TEXT, fileUrl, launch, openPage, paper, textOf } from './embed-helpers.mjs';

let browser;
before(async () => { browser = await launch(); });
after(() => browser?.close());

const open = async (t, name) => {
  const page = await openPage(t, browser);
  await page.goto(fileUrl('examples', 'embed', name));
  return page;
};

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
});

test('mediawiki.html: the widget in Chinese', async (t) => {
  const page = await open(t, 'mediawiki.html');
  const frame = page.frameLocator('#widget');
  assert.match(await textOf(frame.getByTestId('param-scale'), SCALE_TEXT), new RegExp(SCALE_TEXT));
  // The widget is marked embedded, so the calculator's root (not <html>) carries the language.
  assert.equal(await frame.locator('#app').getAttribute('lang'), 'zh-Hans');
  assert.equal(await frame.getByTestId('lang').inputValue(), 'zh');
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
});
