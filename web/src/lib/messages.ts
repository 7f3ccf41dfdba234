// Message text for typed errors and solver warnings, from the library's one catalogue
// (catalogue/en.json, keyed by the codes Rust and TypeScript raise). The library writes English
// (ProcrustesError.message, Warning.message); the interface passes its own lookup, whose
// catalogues extend this one.
import en from './catalogue/en.json';
import type { ErrorDetails } from './errors';
import { packedAt, type PackedStrings } from './packed';

export type LibraryKey = keyof typeof en;

/** Looks a key up and fills its placeholders. */
export type Lookup = (key: LibraryKey, params: Record<string, string | number>) => string;

const PLURAL = /\{(\w+), plural, one \{([^{}]*)\} other \{([^{}]*)\}\}/g;

/**
 * Fills a template: `{name}` takes the parameter, `{n, plural, one {# point} other {# points}}`
 * picks by the English rule (1 is singular) with `#` the number. Unknown names stay as written.
 */
export function fill(template: string, params: Record<string, string | number>): string {
  return template
    .replace(PLURAL, (m, name: string, one: string, other: string) =>
      name in params ? (Number(params[name]) === 1 ? one : other).replace(/#/g, String(params[name])) : m,
    )
    .replace(/\{(\w+)\}/g, (m, name: string) => (name in params ? String(params[name]) : m));
}

const english: Lookup = (key, params) => fill(en[key], params);

const POINT_FIELDS = ['point', 'first', 'second'];

export function hasKey(key: string): key is LibraryKey {
  return key in en;
}

/** Figures the library writes itself (a character's name, a file format), never cut. */
const LIBRARY_TEXT = ['char', 'format', 'encoding'];

/** Longest user text repeated in a message; longer text is cut with an ellipsis. */
export const QUOTE_LIMIT = 40;

function quote(text: string): string {
  if (text.length <= QUOTE_LIMIT) return text;
  // Never cut between the two halves of a surrogate pair (an emoji, a rare CJK character).
  const high = text.charCodeAt(QUOTE_LIMIT - 1);
  const cut = high >= 0xd800 && high <= 0xdbff ? QUOTE_LIMIT - 1 : QUOTE_LIMIT;
  return `${text.slice(0, cut)}…`;
}

function number(v: number): string {
  if (!Number.isFinite(v)) return String(v);
  if (Number.isInteger(v) && Math.abs(v) < 1e6) return String(v);
  return Math.abs(v) >= 1e4 || Math.abs(v) < 1e-2 ? v.toPrecision(3) : v.toFixed(2);
}

/** Figures ready for a message: 0-based point indices become IDs (or 1-based numbers), long
 * texts are cut. */
/** Point names by index: a list, or packed. */
export type PointNames = readonly string[] | PackedStrings;

const nameOf = (ids: PointNames, i: number): string | undefined => ('ends' in ids ? (i >= 0 && i < ids.ends.length ? packedAt(ids, i) : undefined) : ids[i]);

export function figures(details: ErrorDetails, ids: PointNames = []): Record<string, string | number> {
  const out: Record<string, string | number> = {};
  for (const [k, v] of Object.entries(details)) {
    if (POINT_FIELDS.includes(k) && typeof v === 'number') out[k] = nameOf(ids, v) ?? String(v + 1);
    else if (k === 'bar' && typeof v === 'number') out[k] = v + 1;
    else if (typeof v === 'number') out[k] = number(v);
    else if (v === null) out[k] = '—';
    else out[k] = LIBRARY_TEXT.includes(k) ? v : quote(v);
  }
  return out;
}

export function errorMessage(code: string, details: ErrorDetails, ids: PointNames = [], lookup: Lookup = english): string {
  const key = `error.${code}`;
  return hasKey(key) ? lookup(key, figures(details, ids)) : lookup('error.internal', { message: quote(code) });
}

export function warningMessage(code: string, details: ErrorDetails, ids: PointNames = [], lookup: Lookup = english): string {
  const key = `warning.${code}`;
  return lookup(hasKey(key) ? key : 'warning.other', figures(details, ids));
}
