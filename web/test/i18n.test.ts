// Catalogue checks: zh matches en key for key and placeholder for placeholder, every message is
// translated, t() fills placeholders, and every error/warning code the code can raise has a message.
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterEach, describe, expect, it } from 'vitest';
import { en, type MessageKey } from '../src/i18n/en';
import { zh } from '../src/i18n/zh';
import { detectLang, setLang, t } from '../src/i18n/i18n';

const ROOT = fileURLToPath(new URL('../../', import.meta.url));
const catalogues = { en: en as Record<string, string>, zh: zh as Record<string, string> };

/** Letter runs that are symbols or units, not words: zh may repeat them unchanged. */
const SYMBOL_TOKENS = new Set(['mm', 'µm', 'ppm', 'in', 'ft', 'RMS', 'Tx', 'Ty', 'Tz', 'dx', 'dy', 'dz', 'εX', 'εY', 'εZ']);

function placeholders(text: string): string[] {
  return [...new Set([...text.matchAll(/\{(\w+)\}/g)].map((m) => m[1]))].sort();
}

/** Runs of two or more letters that are not symbols; single letters (M, n, x) are symbols. */
function words(text: string): string[] {
  return (text.match(/\p{L}{2,}/gu) ?? []).filter((w) => !SYMBOL_TOKENS.has(w));
}

function read(path: string): string {
  return readFileSync(join(ROOT, path), 'utf8');
}

/** The text of a Rust `fn name` up to its closing brace at column 0. */
function rustFn(source: string, name: string): string {
  const start = source.indexOf(`fn ${name}(`);
  expect(start, `fn ${name} not found`).toBeGreaterThanOrEqual(0);
  const end = source.indexOf('\n}\n', start);
  return source.slice(start, end < 0 ? undefined : end);
}

function tsFiles(dir: string): string[] {
  return readdirSync(join(ROOT, dir), { withFileTypes: true }).flatMap((e) =>
    e.isDirectory() ? tsFiles(join(dir, e.name)) : e.name.endsWith('.ts') ? [join(dir, e.name)] : [],
  );
}

function missingKeys(prefix: string, codes: Iterable<string>): string[] {
  return [...new Set(codes)].filter((c) => !(`${prefix}.${c}` in en)).map((c) => `${prefix}.${c}`).sort();
}

describe('catalogues', () => {
  it('have the same keys', () => {
    const enKeys = Object.keys(catalogues.en);
    const zhKeys = Object.keys(catalogues.zh);
    const missing = enKeys.filter((k) => !(k in catalogues.zh));
    const extra = zhKeys.filter((k) => !(k in catalogues.en));
    expect({ missing, extra }).toEqual({ missing: [], extra: [] });
  });

  it('have the same placeholders in each message', () => {
    const mismatches = Object.keys(en)
      .filter((k) => k in zh)
      .filter((k) => placeholders(catalogues.en[k]).join() !== placeholders(catalogues.zh[k]).join())
      .map((k) => `${k}: en {${placeholders(catalogues.en[k]).join(', ')}}, zh {${placeholders(catalogues.zh[k]).join(', ')}}`);
    expect(mismatches).toEqual([]);
  });

  it('translate every message that has words', () => {
    const empty = Object.keys(zh).filter((k) => catalogues.zh[k].trim() === '');
    const untranslated = Object.keys(en).filter((k) => catalogues.zh[k] === catalogues.en[k] && words(catalogues.en[k]).length > 0);
    expect({ empty, untranslated }).toEqual({ empty: [], untranslated: [] });
  });

  it('keep numbers and placeholders in ASCII', () => {
    const fullWidth = Object.keys(zh).filter((k) => /[０-９｛｝]/u.test(catalogues.zh[k]));
    expect(fullWidth).toEqual([]);
  });
});

describe('t()', () => {
  afterEach(() => setLang('en'));

  const params = { line: 7, found: 3, firstLine: 2, expected: 4 };

  it('fills placeholders in English', () => {
    setLang('en');
    expect(t('error.columns', params)).toBe('line 7: 3 fields, but line 2 has 4');
    expect(t('app.version', { version: '1.2.3' })).toBe('Version 1.2.3');
  });

  it('fills placeholders in Chinese', () => {
    setLang('zh');
    const text = t('error.columns', params);
    expect(text).not.toMatch(/[{}]/);
    for (const v of Object.values(params)) expect(text).toContain(String(v));
    expect(text).toBe(zh['error.columns'].replace('{line}', '7').replace('{found}', '3').replace('{firstLine}', '2').replace('{expected}', '4'));
    expect(t('app.version', { version: '1.2.3' })).toContain('1.2.3');
    expect(t('app.version', { version: '1.2.3' })).not.toBe('Version 1.2.3');
  });

  it('follows the browser language', () => {
    expect(detectLang(['zh-CN'])).toBe('zh');
    expect(detectLang(['en-GB'])).toBe('en');
    expect(detectLang(['fr-FR'])).toBe('en');
    expect(detectLang(['fr', 'zh-TW'])).toBe('zh');
  });
});

describe('every raised code has a message', () => {
  it('error codes from the wasm adapter', () => {
    const convert = read('crates/procrustes-wasm/src/convert.rs');
    const fromParts = [...rustFn(convert, 'error_parts').matchAll(/\(\s*"(\w+)"\s*,/g)].map((m) => m[1]);
    expect(fromParts.length).toBeGreaterThan(10);
    // Errors built by hand as "code\t{details}\ttext" (shape, model, transform).
    const rustSources = readdirSync(join(ROOT, 'crates/procrustes-wasm/src'))
      .filter((f) => f.endsWith('.rs'))
      .map((f) => read(`crates/procrustes-wasm/src/${f}`))
      .join('\n');
    const literal = [...rustSources.matchAll(/"(\w+)\\t\{/g)].map((m) => m[1]);
    expect(literal).toEqual(expect.arrayContaining(['shape', 'model', 'transform']));
    expect(missingKeys('error', [...fromParts, ...literal])).toEqual([]);
  });

  it('error codes from the parser and the app', () => {
    const files = [...tsFiles('web/src/lib'), ...tsFiles('web/src/app')];
    const codes = files.flatMap((f) => [...read(f).matchAll(/new ProcrustesError\(\s*['"`](\w+)['"`]/g)].map((m) => m[1]));
    expect(codes.length).toBeGreaterThan(10);
    expect(missingKeys('error', codes)).toEqual([]);
  });

  it('warning codes from the wasm adapter', () => {
    const body = rustFn(read('crates/procrustes-wasm/src/convert.rs'), 'warning_json');
    const codes = [...body.matchAll(/\\"code\\":\\"(\w+)\\"/g)].map((m) => m[1]);
    expect(codes.length).toBeGreaterThan(5);
    expect(missingKeys('warning', codes)).toEqual([]);
  });

  it('error.internal and warning.other exist as fallbacks', () => {
    const keys: MessageKey[] = ['error.internal', 'warning.other'];
    for (const k of keys) expect(en[k]).toBeTruthy();
  });
});
