// The single-file page, the widget, the element and the JS API under a strict
// Content-Security-Policy (no 'unsafe-inline', no 'unsafe-eval'): no violation, no request, and
// the paper's S computed.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { after, before, test } from 'node:test';
import { BUILT, ORIGIN, PAPER_STATE, SCALE_TEXT, fragment, html, js, launch, strictCsp, strictPage, textOf } from './embed-helpers.mjs';

let browser;
before(async () => { browser = await launch(); });
after(() => browser?.close());

test('the policy allows the inline blocks by hash only', () => {
  const policy = strictCsp('<script type="module">a()</script><style>p{}</style><script src="x.js"></script>');
  assert.match(policy, /script-src 'self' 'wasm-unsafe-eval' 'sha256-[A-Za-z0-9+/]+=*';/);
  assert.match(policy, /style-src 'self' 'sha256-[A-Za-z0-9+/]+=*';/);
  assert.doesNotMatch(policy, /'unsafe-inline'|'unsafe-eval'/);
});

test('single-file page', async (t) => {
  const { page, clean } = await strictPage(t, browser, { '/index.html': html(readFileSync(BUILT.single, 'utf8')) });
  await page.goto(`${ORIGIN}/index.html`);
  assert.match(await textOf(page.getByTestId('param-scale'), SCALE_TEXT), new RegExp(SCALE_TEXT));
  await clean();
});

test('widget', async (t) => {
  const { page, clean } = await strictPage(t, browser, { '/widget.html': html(readFileSync(BUILT.widget, 'utf8')) });
  await page.goto(`${ORIGIN}/widget.html#${fragment({ ...PAPER_STATE, decimals: 2 })}`);
  assert.match(await textOf(page.getByTestId('param-scale'), SCALE_TEXT), new RegExp(SCALE_TEXT));
  await clean();
});

test('custom element', async (t) => {
  const preset = JSON.stringify(PAPER_STATE).replace(/</g, '\\u003c');
  const { page, clean } = await strictPage(t, browser, {
    '/element.html': html(`<!doctype html><html><head><meta charset="utf-8"><title>element</title>
<script src="/procrustes-calculator.js"></script></head><body>
<procrustes-calculator lang="en"><script type="application/json">${preset}</script></procrustes-calculator>
</body></html>`),
    '/procrustes-calculator.js': js(readFileSync(BUILT.element, 'utf8')),
  });
  await page.goto(`${ORIGIN}/element.html`);
  assert.match(await textOf(page.locator('procrustes-calculator').getByTestId('param-scale'), SCALE_TEXT), new RegExp(SCALE_TEXT));
  // Styled from the adopted sheet: the hidden file inputs are out of the layout.
  const hiddenInput = await page.locator('procrustes-calculator input[type=file]').first().evaluate((e) => getComputedStyle(e).position);
  assert.equal(hiddenInput, 'absolute');
  await clean();
});

test('the JS API as an ES module in the browser', async (t) => {
  const { page, clean } = await strictPage(t, browser, {
    '/api.html': html(`<!doctype html><html><head><meta charset="utf-8"><title>api</title></head><body><output id="s"></output>
<script type="module">
import { coordinates, fit, pairPoints, parsePoints } from '/procrustes.js';
const [a, b] = ${JSON.stringify([PAPER_STATE.a.text, PAPER_STATE.b.text])}.map(parsePoints);
const p = pairPoints(a, b);
const r = fit(coordinates(a, p.pairs.map((x) => x.a)), coordinates(b, p.pairs.map((x) => x.b)));
document.getElementById('s').textContent = r.transform.scale.toFixed(12);
</script></body></html>`),
    '/procrustes.js': js(readFileSync(BUILT.lib, 'utf8')),
  });
  await page.goto(`${ORIGIN}/api.html`);
  assert.equal(await textOf(page.locator('#s'), SCALE_TEXT), SCALE_TEXT);
  await clean();
});
