// Session files: the state, versioned, and checked on the way in, so that a foreign or damaged
// file is refused with the reason and never replaces the user's work.
import { failure, type Outcome } from './outcome';
import { migrateV1, validateState, type AppState } from './state';

export const SESSION_FORMAT = 'procrustes-calculator-session';
/** 2: frames as a list, tolerance with its unit. Version 1 files are read and migrated. */
export const SESSION_VERSION = 2;

export interface SessionFile {
  format: typeof SESSION_FORMAT;
  version: number;
  savedAt: string;
  state: AppState;
}

export function toSession(state: AppState, now = new Date()): string {
  const file: SessionFile = { format: SESSION_FORMAT, version: SESSION_VERSION, savedAt: now.toISOString(), state };
  return JSON.stringify(file, null, 1);
}

/** The state of a session of `version` (1 or 2), checked. */
export function stateOfVersion(state: unknown, version: number): Outcome<AppState> {
  if (state === undefined) return failure('session_no_state');
  return validateState(version === 1 ? migrateV1(state) : state);
}

/** Reads a session file's text: the state, or the reason it is not one. */
export function readSession(text: string): Outcome<AppState> & { savedAt?: string } {
  let file: unknown;
  try {
    file = JSON.parse(text);
  } catch {
    return text.trim() === '' ? failure('session_empty') : failure('session_not_json');
  }
  if (file === null || typeof file !== 'object' || Array.isArray(file)) return failure('session_format');
  const f = file as Partial<Record<keyof SessionFile, unknown>>;
  if (f.format !== SESSION_FORMAT) return failure('session_format');
  if (typeof f.version !== 'number' || !Number.isInteger(f.version) || f.version < 1) return failure('session_format');
  if (f.version > SESSION_VERSION) return failure('session_version', { version: f.version, supported: SESSION_VERSION });
  const out = stateOfVersion(f.state, f.version);
  return typeof f.savedAt === 'string' ? { ...out, savedAt: f.savedAt } : out;
}
