// parsePoints on 10³, 10⁵ and 10⁶ generated lines, in this Node process (V8, the engine of
// Chromium), for each list format the parser's fast path reads. Not asserted anywhere.
//   node scripts/bench-parse.mjs [module.ts] [--sizes=1000,100000,1000000] [--formats=comma|tab|...] [--browser]
// The module defaults to web/src/lib/parse.ts, bundled with rolldown into a temporary file.
// --browser runs the same in headless Chromium (/usr/bin/chromium, or $CHROMIUM) instead of Node.
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { build } from 'rolldown';

const args = process.argv.slice(2);
const option = (name, fallback) => args.find((a) => a.startsWith(`--${name}=`))?.split('=')[1] ?? fallback;
const entry = resolve(args.find((a) => !a.startsWith('--')) ?? 'web/src/lib/parse.ts');
const sizes = option('sizes', '1000,100000,1000000').split(',').map(Number);

/** One list's text: `n` points, with the header, separator, decimal mark and σ of `format`. */
export function listText(n, format) {
  const { sep, comma, sigma, header = true, ids = true } = FORMATS[format];
  const num = (v) => (comma ? v.toFixed(4).replace('.', ',') : v.toFixed(4));
  const names = [...(ids ? ['id'] : []), 'x', 'y', 'z', ...(sigma ? ['sx', 'sy', 'sz'] : [])];
  const out = header ? [names.join(sep)] : [];
  for (let i = 1; i <= n; i++) {
    const t = i * 0.37;
    const cells = [5000 * Math.sin(t), 4000 * Math.cos(1.3 * t), 1500 * Math.sin(0.7 * t) + 2000].map(num);
    if (ids) cells.unshift(`P${i}`);
    if (sigma) cells.push(num(0.01 + (i % 7) * 1e-3), num(0.012), num(0.02));
    out.push(cells.join(sep));
  }
  return `${out.join('\n')}\n`;
}

export const FORMATS = {
  comma: { sep: ',' },
  'comma, no header': { sep: ',', header: false },
  semicolon: { sep: ';', comma: true },
  tab: { sep: '\t' },
  space: { sep: ' ' },
  'comma, σ': { sep: ',', sigma: true },
  'no IDs': { sep: ',', ids: false },
};
const formats = option('formats', Object.keys(FORMATS).join('|')).split('|');

const dir = mkdtempSync(join(tmpdir(), 'bench-parse-'));
try {
  const file = join(dir, 'parse.mjs');
  await build({ input: entry, output: { file, format: 'esm' }, logLevel: 'silent' });
  const browser = args.includes('--browser');
  let run;
  let close = async () => {};
  if (browser) {
    const { chromium } = await import('playwright-core');
    const b = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium' });
    close = () => b.close();
    const page = await b.newPage();
    await page.goto('about:blank');
    const code = readFileSync(file, 'utf8').replace(/^export \{[^}]*\};?\s*$/m, '');
    await page.addScriptTag({ content: `${code}\nwindow.parsePoints = parsePoints;\nwindow.listText = ${listText.toString()};\nwindow.FORMATS = ${JSON.stringify(FORMATS)};` });
    console.log(`parsePoints, ${entry.replace(`${process.cwd()}/`, '')}, ${await page.evaluate(() => navigator.userAgent.match(/(?:Headless)?Chrome\/[\d.]+/)?.[0])}`);
    run = (n, format, runs) =>
      page.evaluate(
        ({ n, format, runs }) => {
          const text = window.listText(n, format);
          window.parsePoints(text);
          let best = Infinity;
          for (let r = 0; r < runs; r++) {
            const t0 = performance.now();
            const list = window.parsePoints(text);
            best = Math.min(best, performance.now() - t0);
            if (list.count !== n) throw new Error(`${format}: ${list.count} points, not ${n}`);
          }
          return best;
        },
        { n, format, runs },
      );
  } else {
    const { parsePoints } = await import(pathToFileURL(file).href);
    console.log(`parsePoints, ${entry.replace(`${process.cwd()}/`, '')}, Node ${process.version}`);
    run = (n, format, runs) => {
      const text = listText(n, format);
      parsePoints(text);
      let best = Infinity;
      for (let r = 0; r < runs; r++) {
        const t0 = performance.now();
        const list = parsePoints(text);
        best = Math.min(best, performance.now() - t0);
        if (list.count !== n) throw new Error(`${format}: ${list.count} points, not ${n}`);
      }
      return best;
    };
  }
  console.log(['format'.padEnd(18), ...sizes.map((n) => `${n.toLocaleString('en')} lines`.padStart(16))].join(' '));
  for (const format of formats) {
    const cells = [];
    for (const n of sizes) {
      const best = await run(n, format, n <= 1000 ? 200 : n <= 100_000 ? 10 : 3);
      cells.push(`${best.toFixed(best < 10 ? 2 : 0)} ms`.padStart(16));
    }
    console.log([format.padEnd(18), ...cells].join(' '));
  }
  await close();
  const mb = (listText(1_000_000, 'comma').length / 1e6).toFixed(0);
  console.log(`(best of several runs; the 10⁶-line comma list is ${mb} MB)`);
} finally {
  rmSync(dir, { recursive: true, force: true });
}
