// Message text for typed errors and solver warnings, from a catalogue. The library writes English
// (ProcrustesError.message, Warning.message); the interface passes its current language.
import { en, type MessageKey } from '../i18n/en';
import type { ErrorDetails } from './errors';

/** Looks a key up and fills its `{name}` placeholders. */
export type Lookup = (key: MessageKey, params: Record<string, string | number>) => string;

/** Fills a template's `{name}` placeholders; unknown names stay as written. */
export function fill(template: string, params: Record<string, string | number>): string {
  return template.replace(/\{(\w+)\}/g, (m, name: string) => (name in params ? String(params[name]) : m));
}

const english: Lookup = (key, params) => fill(en[key], params);

const POINT_FIELDS = ['point', 'first', 'second'];

export function hasKey(key: string): key is MessageKey {
  return key in en;
}

function number(v: number): string {
  if (Number.isInteger(v) && Math.abs(v) < 1e6) return String(v);
  return Math.abs(v) >= 1e4 || Math.abs(v) < 1e-2 ? v.toPrecision(3) : v.toFixed(2);
}

/** Figures ready for a message: 0-based point indices become IDs (or 1-based numbers). */
export function figures(details: ErrorDetails, ids: readonly string[] = []): Record<string, string | number> {
  const out: Record<string, string | number> = {};
  for (const [k, v] of Object.entries(details)) {
    if (POINT_FIELDS.includes(k) && typeof v === 'number') out[k] = ids[v] ?? String(v + 1);
    else if (k === 'bar' && typeof v === 'number') out[k] = v + 1;
    else if (typeof v === 'number') out[k] = number(v);
    else out[k] = v === null ? '—' : v;
  }
  return out;
}

export function errorMessage(code: string, details: ErrorDetails, ids: readonly string[] = [], lookup: Lookup = english): string {
  const key = `error.${code}`;
  return hasKey(key) ? lookup(key, figures(details, ids)) : lookup('error.internal', { message: code });
}

export function warningMessage(code: string, details: ErrorDetails, ids: readonly string[] = [], lookup: Lookup = english): string {
  const key = `warning.${code}`;
  return lookup(hasKey(key) ? key : 'warning.other', figures(details, ids));
}
