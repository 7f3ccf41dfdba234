// Results as plain data, so they cross a worker boundary and a session file alike: a value, or a
// failure with the code and figures of a message in the catalogues.
import { ProcrustesError, type ErrorDetails } from '../lib/errors';

export interface Failure {
  code: string;
  details: ErrorDetails;
}

export type Outcome<T> = { ok: true; value: T } | { ok: false; error: Failure };

export const failure = (code: string, details: ErrorDetails = {}): { ok: false; error: Failure } => ({ ok: false, error: { code, details } });

/** Runs `f`; a ProcrustesError becomes a Failure, anything else is a bug and propagates. */
export function attempt<T>(f: () => T): Outcome<T> {
  try {
    return { ok: true, value: f() };
  } catch (e) {
    if (e instanceof ProcrustesError) return failure(e.code, e.details);
    throw e;
  }
}
