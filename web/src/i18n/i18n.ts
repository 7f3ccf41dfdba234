// Message catalogues and lookup. Every user-visible string comes from here. Each calculator gets
// its own translator for its own language, so several calculators in different languages can
// share a page and no callback can write in the wrong one. When auditing, every string handed
// out is recorded, so a browser test can find text that bypassed the catalogues.
import { en, type Catalogue, type MessageKey } from './en';
import { zh } from './zh';
import { fill } from '../lib/messages';

export const LANGS = ['en', 'zh'] as const;
export type Lang = (typeof LANGS)[number];
export const CATALOGUES: Record<Lang, Catalogue> = { en, zh };

/** Looks a key up in one language and fills its placeholders. */
export type T = (key: MessageKey, params?: Record<string, string | number>) => string;

let audit: Set<string> | null = null;

/** The first visit follows the browser: Chinese for any zh-* language, English otherwise. */
export function detectLang(languages: readonly string[]): Lang {
  for (const l of languages) {
    const p = l.toLowerCase();
    if (p.startsWith('zh')) return 'zh';
    if (p.startsWith('en')) return 'en';
  }
  return 'en';
}

export function isLang(v: unknown): v is Lang {
  return LANGS.includes(v as Lang);
}

/** The BCP 47 tag for the document or element of a calculator in `lang`. */
export const langTag = (lang: Lang): string => (lang === 'zh' ? 'zh-Hans' : 'en');

/** Starts recording every string a translator returns, and returns the record. */
export function startAudit(): Set<string> {
  audit = new Set();
  return audit;
}

export function translator(lang: Lang): T {
  const catalogue = CATALOGUES[lang];
  return (key, params) => {
    const template = catalogue[key] ?? en[key];
    const text = params ? fill(template, params) : template;
    audit?.add(text);
    return text;
  };
}

export type { MessageKey };
