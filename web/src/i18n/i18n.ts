// Message catalogues and lookup. Every user-visible string comes from here; t() records what it
// hands out when auditing, so a browser test can find text that bypassed the catalogue.
import { en, type Catalogue, type MessageKey } from './en';
import { zh } from './zh';
import { fill } from '../lib/messages';

export type Lang = 'en' | 'zh';
export const LANGS: Lang[] = ['en', 'zh'];
export const CATALOGUES: Record<Lang, Catalogue> = { en, zh };

let current: Lang = 'en';
let audit: Set<string> | null = null;

export function setLang(lang: Lang): void {
  current = lang;
}

export function getLang(): Lang {
  return current;
}

/** The first visit follows the browser: Chinese for any zh-* language, English otherwise. */
export function detectLang(languages: readonly string[]): Lang {
  for (const l of languages) {
    const p = l.toLowerCase();
    if (p.startsWith('zh')) return 'zh';
    if (p.startsWith('en')) return 'en';
  }
  return 'en';
}

/** Starts recording every string t() returns, and returns the record. */
export function startAudit(): Set<string> {
  audit = new Set();
  return audit;
}

/** The message for `key` in the current language, with `{name}` placeholders filled. */
export function t(key: MessageKey, params?: Record<string, string | number>): string {
  const template = CATALOGUES[current][key] ?? en[key];
  const text = params ? fill(template, params) : template;
  audit?.add(text);
  return text;
}

export type { MessageKey };
