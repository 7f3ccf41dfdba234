// The printed report: an A4 PDF of the example page holds the report header, the key figures and
// the method comparison, and none of the input boxes.
import assert from 'node:assert/strict';
import { writeFileSync } from 'node:fs';
import { after, before, test } from 'node:test';
import { EXPECTED, VERSION, artifact, eventually, figures, launch, newContext, openApp } from './helpers.mjs';
import { mediaBox, pdfText, popplerText } from './pdf-text.mjs';

let browser;
before(async () => { browser = await launch(); });
after(() => browser?.close());

/** A comparison row: its label, then its figures, each perhaps followed by the best mark (★,
 * and "best" for screen readers, which innerText includes). */
const row = (label, values) => new RegExp(`${label}${values.map((v) => `\\s+${v.replace('.', '\\.')}(?:\\s*★)?(?:\\s*best)?`).join('')}\\s`);

/** What every rendering of the report must say, as [description, pattern]. */
const REPORT = [
  ['report title', /Station transform report/],
  ['tool version', new RegExp(`Tool version\\s+${VERSION.replace(/\./g, '\\.')}\\s`)],
  ['scale S', new RegExp(`Scale S\\s+${EXPECTED.scaleText.replace('.', '\\.')}\\s`)],
  ['mean error M', /Mean error M\s+17\.1\s*[µμ]m/], // NFKC turns the micro sign into mu; the unit is a span of its own
  ['per-axis maxima', /Max \|error\| x \/ y \/ z \([µμ]m\)\s+24\.5 \/ 42\.5 \/ 32\.8\s/],
  ['7-parameter comparison row', row('7-parameter', ['17.1', '15.2', '18.5', '17.4', '24.5', '42.5', '32.8'])],
  ['rigid comparison row', row('6-parameter rigid', ['28.7'])],
  ['Table 3 comparison row', row('Tracker software \\(paper Table 3\\)', ['25.0', '21.2', '34.2', '16.2', '52.6', '71.9', '29.9'])],
];

/** Text that only the input boxes hold: their content and their labels. */
const INPUTS_ONLY = [
  ['A\'s first point as typed', /-952\.0458/],
  ['B\'s first point as typed', /2062\.2185/],
  ['Table 3 as typed', /-952\.0253/],
  ['the point-list label', /Points: ID, x, y, z/],
  ['the header row of the lists', /point, x, y, z/],
];

/** The appendix lists the coordinates the fit used, as parsed (not the boxes' text). */
const APPENDIX = [
  ['A\'s first point', /1\s+-952\.0458\s+3260\.8706\s+-342\.4913/],
  ['B\'s first point', /1\s+2062\.2185\s+-433\.7100\s+-324\.0913/],
];

function checkReport(text, route) {
  for (const [what, pattern] of REPORT) assert.match(text, pattern, `${route}: ${what} missing`);
  const at = text.indexOf('Appendix: input coordinates');
  assert.ok(at > 0, `${route}: the appendix of input coordinates is missing`);
  const [body, appendix] = [text.slice(0, at), text.slice(at)];
  for (const [what, pattern] of INPUTS_ONLY) assert.doesNotMatch(body, pattern, `${route}: ${what} is printed`);
  for (const [what, pattern] of APPENDIX) assert.match(appendix, pattern, `${route}: appendix: ${what} missing`);
  for (const [what, pattern] of INPUTS_ONLY.slice(2)) assert.doesNotMatch(appendix, pattern, `${route}: appendix: ${what} is printed`);
}

test('PDF (A4) of the example: header, figures and comparison, no input boxes', async (t) => {
  const { page } = await openApp(t, browser);
  await eventually(async () => assert.equal((await figures(page)).scale, EXPECTED.scaleText));
  const pdf = await page.pdf({ format: 'A4', printBackground: false });
  const file = artifact('report.pdf');
  writeFileSync(file, pdf);

  assert.equal(pdf.subarray(0, 5).toString('latin1'), '%PDF-');
  assert.ok(pdf.length > 50_000, `PDF is only ${pdf.length} bytes`);
  const [x0, y0, x1, y1] = mediaBox(pdf);
  // A4 is 595.3 × 841.9 pt; Chromium rounds the page to whole CSS pixels.
  assert.ok(Math.abs(x1 - x0 - 595) < 1.5 && Math.abs(y1 - y0 - 842) < 1.5, `MediaBox ${[x0, y0, x1, y1]}`);

  checkReport(pdfText(pdf), 'PDF text');
  const poppler = popplerText(file);
  if (poppler !== null) checkReport(poppler, 'pdftotext');
});

test('print media: the report header shows, the input boxes do not', async (t) => {
  const { page } = await openApp(t, browser);
  await eventually(async () => assert.equal((await figures(page)).scale, EXPECTED.scaleText));
  assert.equal(await page.getByTestId('report-header').isVisible(), false, 'report header on screen');
  await page.emulateMedia({ media: 'print' });
  assert.equal(await page.getByTestId('report-header').isVisible(), true, 'report header in print');
  for (const id of ['points-a', 'points-b', 'external-points', 'bar-points', 'others-input', 'load-example']) {
    assert.equal(await page.getByTestId(id).isVisible(), false, `${id} is printed`);
  }
  checkReport(await page.locator('body').innerText(), 'print-media innerText');
});

test('print media: no buttons print, except the residual table\'s column headings', async (t) => {
  const { page } = await openApp(t, browser);
  await page.getByTestId('compare-table').waitFor();
  await page.emulateMedia({ media: 'print' });
  const printed = await page.locator('button:not(.sort)').evaluateAll((buttons) =>
    buttons.filter((b) => b.checkVisibility()).map((b) => `${b.textContent} [${b.dataset.testid ?? ''}]`));
  assert.deepEqual(printed, [], `buttons in the printed report: ${printed.join(', ')}`);
});

test('print media: each printed chart fits the A4 text width', async (t) => {
  // 210 mm less the 2 × 12 mm page margins of the print style sheet, in CSS pixels.
  const width = Math.floor(((210 - 24) / 25.4) * 96);
  const context = await newContext(browser, { viewport: { width, height: 1100 } });
  const { page } = await openApp(t, browser, { context });
  await page.getByTestId('compare-table').waitFor();
  await page.emulateMedia({ media: 'print' });
  const charts = await page.locator('figure.chart').evaluateAll((figs) => figs.map((fig) => {
    const box = fig.getBoundingClientRect();
    const chart = fig.querySelector('svg.bars-chart').getBoundingClientRect();
    return { id: fig.dataset.testid, figure: Math.round(box.right), chart: Math.round(chart.right) };
  }));
  assert.equal(charts.length, 4);
  const cropped = charts.filter((c) => c.chart > c.figure + 1);
  assert.deepEqual(cropped, [], `printed charts wider than the page (${width} px), so cut off on paper`);
});
