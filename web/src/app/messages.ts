// Turns typed errors and solver warnings into catalogue text, with 0-based point indices shown as
// the user's point IDs.
import type { ProcrustesError } from '../lib/errors';
import type { Warning } from '../lib/types';
import { fixed } from '../lib/format';
import { CATALOGUES, t, type MessageKey } from '../i18n/i18n';

const POINT_FIELDS = ['point', 'first', 'second'];

function has(key: string): key is MessageKey {
  return key in CATALOGUES.en;
}

function figures(details: Record<string, unknown>, ids: readonly string[]): Record<string, string | number> {
  const out: Record<string, string | number> = {};
  for (const [k, v] of Object.entries(details)) {
    if (POINT_FIELDS.includes(k) && typeof v === 'number') out[k] = ids[v] ?? String(v + 1);
    else if (k === 'bar' && typeof v === 'number') out[k] = v + 1;
    else if (typeof v === 'number') out[k] = Math.abs(v) >= 1e4 || (v !== 0 && Math.abs(v) < 1e-2) ? v.toPrecision(3) : fixed(v, v % 1 === 0 ? 0 : 2);
    else out[k] = v === null ? '—' : String(v);
  }
  return out;
}

/** The user-facing text of an error; `ids` maps point indices to names. */
export function errorText(e: ProcrustesError, ids: readonly string[] = []): string {
  const key = `error.${e.code}`;
  if (!has(key)) return t('error.internal', { message: e.message });
  return t(key, figures(e.details, ids));
}

export function warningText(w: Warning, ids: readonly string[] = []): string {
  const key = `warning.${w.code}`;
  const rest = Object.fromEntries(Object.entries(w).filter(([k]) => k !== 'code' && k !== 'message'));
  return t(has(key) ? key : 'warning.other', figures(rest, ids));
}
