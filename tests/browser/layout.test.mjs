// Layout: the page fits narrow windows without sideways scrolling, and screenshots for review
// (test-artifacts/, not committed): wide, 800 px, Chinese, print, and a refused session file.
import assert from 'node:assert/strict';
import { writeFileSync } from 'node:fs';
import { after, before, test } from 'node:test';
import { EXPECTED, artifact, eventually, figures, launch, newContext, openApp } from './helpers.mjs';

let browser;
before(async () => { browser = await launch(); });
after(() => browser?.close());

async function ready(page) {
  await eventually(async () => assert.equal((await figures(page)).scale, EXPECTED.scaleText));
  await page.getByTestId('compare-table').waitFor();
}

/** Elements wider than the window, outermost first, to say what widens the page. */
function overflowing(page, width) {
  return page.evaluate((w) => {
    const out = [];
    for (const el of document.body.querySelectorAll('*')) {
      const r = el.getBoundingClientRect();
      if (r.right > w + 1 && el.checkVisibility() && !el.closest('.scroll')?.contains(el.parentElement)) {
        out.push(`${el.localName}${el.dataset.testid ? `[${el.dataset.testid}]` : ''}.${el.className} right=${Math.round(r.right)}`);
      }
    }
    return out.slice(0, 8);
  }, width);
}

for (const width of [800, 640]) {
  test(`at ${width} px the page does not scroll sideways (the tables scroll in their boxes)`, async (t) => {
    const context = await newContext(browser, { viewport: { width, height: 900 } });
    const { page } = await openApp(t, browser, { context });
    await ready(page);
    const scrollWidth = await page.evaluate(() => document.body.scrollWidth);
    assert.ok(scrollWidth <= width, `document.body.scrollWidth = ${scrollWidth} > ${width}: ${(await overflowing(page, width)).join('; ')}`);
    const docWidth = await page.evaluate(() => document.documentElement.scrollWidth);
    assert.ok(docWidth <= width, `document scrollWidth = ${docWidth}`);
    if (width === 800) await page.screenshot({ path: artifact('layout-800.png'), fullPage: true });
  });
}

test('screenshots: wide (1280), Chinese (zh-CN), print media, and a refused session file', async (t) => {
  const wide = await newContext(browser, { viewport: { width: 1280, height: 900 } });
  const { page } = await openApp(t, browser, { context: wide });
  await ready(page);
  await page.screenshot({ path: artifact('layout-1280.png'), fullPage: true });

  await page.emulateMedia({ media: 'print' });
  await page.screenshot({ path: artifact('layout-print.png'), fullPage: true });
  writeFileSync(artifact('layout-print.pdf'), await page.pdf({ format: 'A4' }));
  await page.emulateMedia({ media: 'screen' });

  await page.getByTestId('session-file').setInputFiles({ name: 'not-a-session.json', mimeType: 'application/json', buffer: Buffer.from('{"hello": 1}') });
  await page.getByTestId('notice-session-error').waitFor();
  assert.match(await page.getByTestId('notice-session-error').innerText(), /not-a-session\.json.*not a session saved by this calculator/s);
  await page.screenshot({ path: artifact('layout-session-error.png'), fullPage: false });

  const zhContext = await newContext(browser, { viewport: { width: 1280, height: 900 }, locale: 'zh-CN' });
  const { page: zh } = await openApp(t, browser, { context: zhContext });
  await ready(zh);
  assert.equal(await zh.getByTestId('lang').inputValue(), 'zh');
  assert.equal(await zh.evaluate(() => document.documentElement.lang), 'zh-Hans');
  await zh.screenshot({ path: artifact('layout-zh-CN.png'), fullPage: true });
});
