// Failures and solver warnings in the interface's language, with 0-based point indices shown as
// the user's point IDs. The UI catalogue extends the library's, so app-level codes (sessions,
// share links, fields) and library codes are written the same way.
import { figures } from '../lib/messages';
import type { Warning } from '../lib/types';
import type { MessageKey, T } from '../i18n/i18n';
import { en } from '../i18n/en';
import type { Failure } from '../state/outcome';

const known = (key: string): key is MessageKey => key in en;

/** The user-facing text of a failure; `ids` maps point indices to names. */
export function errorText(t: T, e: Failure, ids: readonly string[] = []): string {
  const key = `error.${e.code}`;
  return known(key) ? t(key, figures(e.details, ids)) : t('error.internal', { message: e.code });
}

export function warningText(t: T, w: Warning | Failure, ids: readonly string[] = []): string {
  const details = 'details' in w ? w.details : Object.fromEntries(Object.entries(w).filter(([k]) => k !== 'code' && k !== 'message'));
  const key = `warning.${w.code}`;
  return t(known(key) ? key : 'warning.other', figures(details as Failure['details'], ids));
}
