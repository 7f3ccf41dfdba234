// Typed errors and solver warnings in the interface's language, with 0-based point indices shown
// as the user's point IDs.
import type { ProcrustesError } from '../lib/errors';
import { errorMessage, warningMessage } from '../lib/messages';
import type { Warning } from '../lib/types';
import { t } from '../i18n/i18n';

/** The user-facing text of an error; `ids` maps point indices to names. */
export function errorText(e: ProcrustesError, ids: readonly string[] = []): string {
  return errorMessage(e.code, e.details, ids, t);
}

export function warningText(w: Warning, ids: readonly string[] = []): string {
  const details = Object.fromEntries(Object.entries(w).filter(([k]) => k !== 'code' && k !== 'message'));
  return warningMessage(w.code, details, ids, t);
}
