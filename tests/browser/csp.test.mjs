// The single-file page, the widget, the element and the JS API under a strict
// Content-Security-Policy (no 'unsafe-inline', no 'unsafe-eval', workers from blob: only): no
// violation, no request, the paper's S computed, and the engine in its worker. Under the same
// policy without worker-src the calculators compute on the page thread and say so.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { after, before, test } from 'node:test';
import { BUILT, ORIGIN, PAPER_STATE, SCALE_TEXT, WORKER_VIOLATION, fragment, html, js, launch, strictCsp, strictPage, textOf } from './embed-helpers.mjs';

let browser;
before(async () => { browser = await launch(); });
after(() => browser?.close());

test('the policy allows the inline blocks by hash only', () => {
  const policy = strictCsp('<script type="module">a()</script><style>p{}</style><script src="x.js"></script>');
  assert.match(policy, /script-src 'self' 'wasm-unsafe-eval' 'sha256-[A-Za-z0-9+/]+=*';/);
  assert.match(policy, /style-src 'self' 'sha256-[A-Za-z0-9+/]+=*';/);
  assert.match(policy, /(^|; )worker-src blob:($|;)/);
  assert.doesNotMatch(policy, /'unsafe-inline'|'unsafe-eval'/);
  assert.doesNotMatch(strictCsp('<p></p>', { worker: false }), /worker-src/);
});

/** A page with one <procrustes-calculator> per language in `langs`, each with the paper's points. */
function elementPage(langs) {
  const preset = JSON.stringify(PAPER_STATE).replace(/</g, '\\u003c');
  const elements = langs.map((lang) => `<procrustes-calculator id="calc-${lang}" lang="${lang}"><script type="application/json">${preset}</script></procrustes-calculator>`);
  return {
    '/element.html': html(`<!doctype html><html><head><meta charset="utf-8"><title>element</title>
<script src="/procrustes-calculator.js"></script></head><body>
${elements.join('\n')}
</body></html>`),
    '/procrustes-calculator.js': js(readFileSync(BUILT.element, 'utf8')),
  };
}

/** The engine ran in its worker: one was started from a blob: URL, and no notice says otherwise. */
async function inWorker(root, workers) {
  assert.ok(workers.length >= 1, 'no worker was started');
  for (const w of workers) assert.match(w.url(), /^blob:http:\/\/csp\.test\//);
  assert.equal(await root.getByTestId('notice-no-worker').count(), 0);
}

test('single-file page', async (t) => {
  const { page, clean, workers } = await strictPage(t, browser, { '/index.html': html(readFileSync(BUILT.single, 'utf8')) });
  await page.goto(`${ORIGIN}/index.html`);
  assert.match(await textOf(page.getByTestId('param-scale'), SCALE_TEXT), new RegExp(SCALE_TEXT));
  await inWorker(page, workers);
  await clean();
});

test('widget', async (t) => {
  const { page, clean, workers } = await strictPage(t, browser, { '/widget.html': html(readFileSync(BUILT.widget, 'utf8')) });
  await page.goto(`${ORIGIN}/widget.html#${fragment({ ...PAPER_STATE, decimals: 2 })}`);
  assert.match(await textOf(page.getByTestId('param-scale'), SCALE_TEXT), new RegExp(SCALE_TEXT));
  await inWorker(page, workers);
  await clean();
});

test('custom element', async (t) => {
  const { page, clean, workers } = await strictPage(t, browser, elementPage(['en']));
  await page.goto(`${ORIGIN}/element.html`);
  assert.match(await textOf(page.locator('procrustes-calculator').getByTestId('param-scale'), SCALE_TEXT), new RegExp(SCALE_TEXT));
  // Styled from the adopted sheet: the hidden file inputs are out of the layout.
  const hiddenInput = await page.locator('procrustes-calculator input[type=file]').first().evaluate((e) => getComputedStyle(e).position);
  assert.equal(hiddenInput, 'absolute');
  await inWorker(page.locator('procrustes-calculator'), workers);
  await clean();
});

test('the JS API as an ES module in the browser', async (t) => {
  const { page, clean } = await strictPage(t, browser, {
    '/api.html': html(`<!doctype html><html><head><meta charset="utf-8"><title>api</title></head><body><output id="s"></output>
<script type="module">
import { coordinates, fit, pairPoints, parsePoints } from '/procrustes.js';
const [a, b] = ${JSON.stringify([PAPER_STATE.a.text, PAPER_STATE.b.text])}.map(parsePoints);
const p = pairPoints(a, b);
const r = fit(coordinates(a, p.a), coordinates(b, p.b));
document.getElementById('s').textContent = r.transform.scale.toFixed(12);
</script></body></html>`),
    '/procrustes.js': js(readFileSync(BUILT.lib, 'utf8')),
  });
  await page.goto(`${ORIGIN}/api.html`);
  assert.equal(await textOf(page.locator('#s'), SCALE_TEXT), SCALE_TEXT);
  await clean();
});

// Without worker-src, Chromium falls back to script-src ('self' and hashes), which does not
// allow blob:, so the engine's worker is refused, as a host with an older policy would.

/** Every problem recorded is the refused worker, one console error and one violation per
 * calculator on the page. */
async function onlyWorkerRefused(problems, calculators) {
  const all = await problems();
  const violations = all.filter((p) => WORKER_VIOLATION.test(p));
  const consoleErrors = all.filter((p) => /^console: Creating a worker from 'blob:http:\/\/csp\.test\/[^']+' violates .*"script-src /.test(p));
  assert.deepEqual(all.filter((p) => !violations.includes(p) && !consoleErrors.includes(p)), [], 'problems besides the refused worker');
  assert.equal(violations.length, calculators, `worker-src violations: ${JSON.stringify(violations)}`);
  assert.equal(consoleErrors.length, calculators, `console errors: ${JSON.stringify(consoleErrors)}`);
}

const NO_WORKER_EN = /security policy allows no background worker.*computes on the page itself.*worker-src blob:/;
const NO_WORKER_ZH = /安全策略不允许后台线程.*页面内计算.*worker-src blob:/;

test('without worker-src: the single page computes on the page thread, says so, and refits', async (t) => {
  const { page, workers, problems } = await strictPage(t, browser, { '/index.html': html(readFileSync(BUILT.single, 'utf8')) }, { worker: false });
  await page.goto(`${ORIGIN}/index.html`);
  assert.match(await textOf(page.getByTestId('param-scale'), SCALE_TEXT), new RegExp(SCALE_TEXT));
  assert.match(await textOf(page.getByTestId('notice-no-worker'), 'worker-src'), NO_WORKER_EN);
  // A second run goes to the page thread too.
  await page.getByRole('checkbox', { name: 'Use point 8 in the fit' }).uncheck();
  await textOf(page.getByTestId('stat-n'), '8 / 9');
  assert.doesNotMatch(await page.getByTestId('param-scale').innerText(), new RegExp(SCALE_TEXT));
  assert.equal(await page.getByTestId('notice-no-worker').count(), 1);
  assert.deepEqual(workers.map((w) => w.url()), [], 'a worker ran');
  await onlyWorkerRefused(problems, 1);
});

test('without worker-src: the element computes on the page thread and says so, in English and in Chinese', async (t) => {
  const { page, workers, problems } = await strictPage(t, browser, elementPage(['en', 'zh']), { worker: false });
  await page.goto(`${ORIGIN}/element.html`);
  for (const [lang, text] of [['en', NO_WORKER_EN], ['zh', NO_WORKER_ZH]]) {
    const el = page.locator(`#calc-${lang}`);
    assert.match(await textOf(el.getByTestId('param-scale'), SCALE_TEXT), new RegExp(SCALE_TEXT));
    assert.match(await textOf(el.getByTestId('notice-no-worker'), 'worker-src'), text, lang);
  }
  assert.deepEqual(workers.map((w) => w.url()), [], 'a worker ran');
  await onlyWorkerRefused(problems, 2);
});
