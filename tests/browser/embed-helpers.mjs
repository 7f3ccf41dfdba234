// Shared set-up for the embedding tests: Chromium, the built embeddable files, the paper's data
// as CSV and as a share fragment, and pages served under a strict Content-Security-Policy.
import assert from 'node:assert/strict';
import { createHash } from 'node:crypto';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

export const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
export const BUILT = {
  single: join(ROOT, 'web', 'dist', 'single', 'index.html'),
  widget: join(ROOT, 'web', 'dist', 'widget', 'widget.html'),
  element: join(ROOT, 'web', 'dist', 'element', 'procrustes-calculator.js'),
  lib: join(ROOT, 'web', 'dist', 'lib', 'procrustes.js'),
};
export const paper = JSON.parse(readFileSync(join(ROOT, 'web', 'src', 'example', 'wang2014.json'), 'utf8'));
/** S of the paper's example as the results table shows it (12 decimals). */
export const SCALE_TEXT = '1.000012917551';

export const fileUrl = (...parts) => pathToFileURL(join(ROOT, ...parts)).href;

export async function launch() {
  for (const f of Object.values(BUILT)) if (!existsSync(f)) throw new Error(`${f} is missing; run \`npm run build\` first`);
  return chromium.launch({
    executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--no-first-run', '--disable-sync'],
  });
}

export function csv(points) {
  return ['id,x,y,z', ...points.map((p, i) => [paper.ids[i], ...p].join(','))].join('\n') + '\n';
}

/** The share fragment (share.ts's format, written independently): "s1." + base64url(JSON). */
export function fragment(state) {
  return `s1.${Buffer.from(JSON.stringify(state), 'utf8').toString('base64url')}`;
}

export const PAPER_STATE = { a: { name: 'Station 1', text: csv(paper.a) }, b: { name: 'Station 2', text: csv(paper.b) } };

/** A fresh page; fails the test on uncaught errors. */
export async function openPage(t, browser) {
  const context = await browser.newContext();
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  t.after(async () => {
    await context.close();
    assert.deepEqual(errors, [], 'uncaught page errors');
  });
  return page;
}

/** Waits until `locator`'s text contains `text`, and returns the text. */
export async function textOf(locator, text) {
  await locator.filter({ hasText: text }).first().waitFor({ timeout: 10_000 });
  return locator.first().innerText();
}

const sha256 = (text) => `'sha256-${createHash('sha256').update(text, 'utf8').digest('base64')}'`;

/**
 * The strict policy for `html`, allowing exactly its inline <script> and <style> blocks by hash,
 * and workers from blob: URLs (the engine's worker is the calculator's own script as a Blob).
 * `worker: false` leaves worker-src out, so workers fall back to script-src, which refuses blob:.
 */
export function strictCsp(html, { worker = true } = {}) {
  const blocks = (re) => [...html.matchAll(re)].map((m) => sha256(m[1]));
  const scripts = blocks(/<script\b(?![^>]*\bsrc=)[^>]*>([\s\S]*?)<\/script>/gi);
  const styles = blocks(/<style\b[^>]*>([\s\S]*?)<\/style>/gi);
  return [
    "default-src 'none'",
    `script-src 'self' 'wasm-unsafe-eval' ${scripts.join(' ')}`.trim(),
    `style-src 'self' ${styles.join(' ')}`.trim(),
    "img-src 'self' data: blob:",
    "connect-src 'none'",
    ...(worker ? ['worker-src blob:'] : []),
  ].join('; ');
}

export const ORIGIN = 'http://csp.test';

/** The worker violation a policy without worker-src reports, as strictPage records violations. */
export const WORKER_VIOLATION = /^worker-src blob /;

/**
 * Serves `files` (path → { body, type }) at ORIGIN, HTML under strictCsp (`options` as there),
 * and aborts any other request. Returns the page, a check that no violation, CSP console error
 * or stray request happened, the workers the page started (playwright's page.on('worker')), and
 * `problems()`: what clean() checks, to read where a violation is expected.
 */
export async function strictPage(t, browser, files, options = {}) {
  const page = await openPage(t, browser);
  const problems = [];
  const workers = [];
  page.on('worker', (w) => workers.push(w));
  await page.addInitScript(() => {
    window.__violations = [];
    document.addEventListener('securitypolicyviolation', (e) => window.__violations.push(`${e.violatedDirective} ${e.blockedURI} ${e.sourceFile}:${e.lineNumber}`));
  });
  page.on('console', (m) => {
    if (/Content.Security.Policy|Refused to/i.test(m.text())) problems.push(`console: ${m.text()}`);
  });
  await page.route('**/*', (route) => {
    const url = new URL(route.request().url());
    const file = url.origin === ORIGIN ? files[url.pathname] : undefined;
    if (!file) {
      problems.push(`request: ${url.href}`);
      return route.abort();
    }
    const headers = { 'content-type': file.type };
    if (file.type.startsWith('text/html')) headers['content-security-policy'] = strictCsp(file.body, options);
    return route.fulfill({ status: 200, headers, body: file.body });
  });
  const all = async () => [...problems, ...(await page.evaluate(() => window.__violations))];
  const clean = async () => assert.deepEqual(await all(), [], 'CSP violations or network requests');
  return { page, clean, workers, problems: all };
}

export const html = (body) => ({ body, type: 'text/html; charset=utf-8' });
export const js = (body) => ({ body, type: 'text/javascript' });
