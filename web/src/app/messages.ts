// Failures and solver warnings in the interface's language, with 0-based point indices shown as
// the user's point IDs. The UI catalogue extends the library's, so app-level codes (sessions,
// share links, fields) and library codes are written the same way.
import { figures, type PointNames } from '../lib/messages';
import type { Warning } from '../lib/types';
import type { MessageKey, T } from '../i18n/i18n';
import { en } from '../i18n/en';
import type { Failure } from '../state/outcome';

const known = (key: string): key is MessageKey => key in en;

/** Labels of the form fields that app-level failures name by their state key. */
const FIELD_LABELS: Record<string, MessageKey> = {
  sigma: 'unc.sigma',
  distanceA: 'unc.distanceA',
  distanceB: 'unc.distanceB',
  angleH: 'unc.angleH',
  angleV: 'unc.angleV',
  position: 'unc.positionShort',
  alpha: 'adj.alpha',
  alpha0: 'adj.alpha0',
  beta: 'adj.beta',
};
/** The parameters as the tables name them. */
const PARAMETER_SYMBOLS: Record<string, string> = { tx: 'tx', ty: 'ty', tz: 'tz', ex: 'εX', ey: 'εY', ez: 'εZ', s: 'S' };

/** The user-facing text of a failure; `ids` maps point indices to names. */
export function errorText(t: T, e: Failure, ids: PointNames = []): string {
  const key = `error.${e.code}`;
  if (!known(key)) return t('error.internal', { message: e.code });
  const f = figures(e.details, ids);
  const field = typeof e.details.field === 'string' ? FIELD_LABELS[e.details.field] : undefined;
  if (field) f.field = t(field, { unit: '' });
  if (typeof e.details.parameter === 'string' && e.details.parameter in PARAMETER_SYMBOLS) f.parameter = PARAMETER_SYMBOLS[e.details.parameter];
  return t(key, f);
}

export function warningText(t: T, w: Warning | Failure, ids: PointNames = []): string {
  const details = 'details' in w ? w.details : Object.fromEntries(Object.entries(w).filter(([k]) => k !== 'code' && k !== 'message'));
  const key = `warning.${w.code}`;
  return t(known(key) ? key : 'warning.other', figures(details as Failure['details'], ids));
}
