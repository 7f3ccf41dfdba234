// Shared set-up for the browser tests: Chromium, the built single-file page, and read-outs of the
// figures it shows.
import assert from 'node:assert/strict';
import { existsSync, mkdirSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

export const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
export const SINGLE = join(ROOT, 'web', 'dist', 'single', 'index.html');
export const SINGLE_URL = pathToFileURL(SINGLE).href;
export const VERSION = JSON.parse(readFileSync(join(ROOT, 'package.json'), 'utf8')).version;
export const paper = JSON.parse(readFileSync(join(ROOT, 'web', 'src', 'example', 'wang2014.json'), 'utf8'));

/** The paper's figures as the page shows them (µm, 1 decimal). */
export const EXPECTED = {
  scale: paper.paper.scale,
  scaleText: '1.000012917551',
  ppmText: '12.9176',
  meanError: 17.1,
  rigidMeanError: 28.7,
  maxAbs: [24.5, 42.5, 32.8],
};

export function artifact(name) {
  const dir = join(ROOT, 'test-artifacts');
  mkdirSync(dir, { recursive: true });
  return join(dir, name);
}

export async function launch() {
  if (!existsSync(SINGLE)) throw new Error(`${SINGLE} is missing; run \`npm run build\` first`);
  return chromium.launch({
    executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--no-first-run', '--disable-sync', '--disable-default-apps'],
  });
}

/** A fresh context, so an empty localStorage; English, as the tests read English labels. */
export function newContext(browser, options = {}) {
  return browser.newContext({ acceptDownloads: true, locale: 'en-US', ...options });
}

/**
 * The single file open in `context` or a fresh one. The context is closed after the test, which
 * also fails if the page threw an uncaught error.
 */
export async function openApp(t, browser, { query = '', context } = {}) {
  const ctx = context ?? (await newContext(browser));
  const page = await ctx.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e));
  t.after(async () => {
    await ctx.close();
    if (errors.length) throw new Error(`uncaught page errors: ${errors.map((e) => e.message).join('; ')}`);
  });
  await page.goto(SINGLE_URL + query);
  await page.getByTestId('points-a').waitFor();
  return { context: ctx, page };
}

/** Retries `check` (which throws while the page is not there yet) until it passes or time is up. */
export async function eventually(check, timeout = 5000) {
  const end = Date.now() + timeout;
  for (;;) {
    try {
      return await check();
    } catch (e) {
      if (Date.now() > end) throw e;
      await new Promise((r) => setTimeout(r, 50));
    }
  }
}

/** The number in the value cell (first td) of a parameter or statistics row, without its unit. */
export async function cell(page, testId) {
  const td = page.getByTestId(testId).locator('td').first();
  const raw = td.locator('[data-raw]');
  return (await raw.count()) ? raw.first().innerText() : td.innerText();
}

/** S, M and the per-axis maxima as shown. */
export async function figures(page) {
  const max = await cell(page, 'stat-max');
  return {
    scale: await cell(page, 'param-scale'),
    ppm: await cell(page, 'param-ppm'),
    meanError: parseFloat(await cell(page, 'stat-m')),
    maxText: max,
    maxAbs: max.split(' / ').map(Number),
    used: await cell(page, 'stat-n'),
  };
}

/** The stored session once it contains `needle` (the save is coalesced to the next frame). */
export function stored(page, needle) {
  return eventually(async () => {
    const s = await page.evaluate(() => localStorage.getItem('procrustes-calculator/session'));
    if (!s?.includes(needle)) throw new Error(`session in localStorage does not contain ${JSON.stringify(needle)}`);
    return s;
  });
}

/** Clicks `testId` and returns the download it starts, with its text. */
export async function download(page, testId) {
  const [dl] = await Promise.all([page.waitForEvent('download'), page.getByTestId(testId).click()]);
  const path = await dl.path();
  return { download: dl, path, text: readFileSync(path, 'utf8') };
}

/** Clicks `testId`, answers the confirm dialog it opens, and returns the dialog's message. */
export async function confirmClick(page, testId, accept) {
  let message = null;
  // Answered from the handler: the click itself only returns once the dialog is closed.
  page.once('dialog', (d) => {
    message = d.message();
    void (accept ? d.accept() : d.dismiss());
  });
  await page.getByTestId(testId).click();
  assert.notEqual(message, null, `${testId} did not ask for confirmation`);
  return message;
}

/** Comma-separated point list with a header, as in the app's own example. */
export function pointList(ids, points) {
  return ['point, x, y, z', ...points.map((p, i) => [ids[i], ...p.map((c) => c.toFixed(4))].join(', '))].join('\n') + '\n';
}

/**
 * The paper's example under the rigorous adjustment with everything on: the tracker model in both
 * frames, point 4 bumped by 0.3 mm in y (for snooping to take out), S held, snooping, and `others`
 * as points to carry into A.
 */
export async function adjustEverything(page, others) {
  for (const f of ['a', 'b']) {
    await page.getByTestId(`uncertainty-${f}`).locator('summary').click();
    await page.getByTestId(`unc-kind-${f}`).selectOption('instrument');
    await page.getByTestId(`unc-example-${f}`).click();
  }
  const a = paper.a.map((p) => [...p]);
  a[3][1] += 0.3;
  await page.getByTestId('points-a').fill(pointList(paper.ids, a));
  await page.getByTestId('lock-s').check();
  await page.getByTestId('adjustment').getByTestId('snooping').check();
  await page.getByTestId('others-input').fill(others);
  await page.getByTestId('others-table').waitFor();
}
