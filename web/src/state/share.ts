// Share links: the calculator's state in a URL fragment, which browsers never send to a server.
// Format: "s2." + base64url (no padding) of the UTF-8 JSON of the state's fields that differ from
// emptyState(). "s1." links (version-1 state) are still read. Decoding checks exactly as a session
// file is checked, and says why a fragment is refused.
import { failure, type Outcome } from './outcome';
import { stateOfVersion } from './session';
import { emptyState, type AppState } from './state';

/** Longest fragment encodeShare returns: wikis, chat and mail clients mangle longer links. */
export const SHARE_LIMIT = 8000;
const PREFIX = /^s([12])\./;

function toBase64Url(bytes: Uint8Array): string {
  let bin = '';
  for (const b of bytes) bin += String.fromCharCode(b);
  return btoa(bin).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(text: string): Uint8Array | null {
  if (!/^[A-Za-z0-9_-]*$/.test(text) || text.length % 4 === 1) return null;
  const bin = atob(text.replace(/-/g, '+').replace(/_/g, '/'));
  return Uint8Array.from(bin, (c) => c.charCodeAt(0));
}

/** The fragment (without '#') that restores `state`, or null when it would exceed SHARE_LIMIT. */
export function encodeShare(state: AppState): string | null {
  const defaults = emptyState() as unknown as Record<string, unknown>;
  const changed = Object.entries(state).filter(([k, v]) => JSON.stringify(v) !== JSON.stringify(defaults[k]));
  const fragment = 's2.' + toBase64Url(new TextEncoder().encode(JSON.stringify(Object.fromEntries(changed))));
  return fragment.length <= SHARE_LIMIT ? fragment : null;
}

/** Whether a fragment is meant for this calculator (so a foreign #anchor is left alone). */
export function isShareFragment(fragment: string): boolean {
  return PREFIX.test(fragment.replace(/^#/, ''));
}

/** The state in a fragment made by encodeShare (a leading '#' is allowed), or why it is refused. */
export function decodeShare(fragment: string): Outcome<AppState> {
  const text = fragment.replace(/^#/, '');
  const m = PREFIX.exec(text);
  if (!m) return failure('share_prefix');
  if (text.length > SHARE_LIMIT) return failure('share_too_long', { length: text.length, limit: SHARE_LIMIT });
  const bytes = fromBase64Url(text.slice(m[0].length));
  if (!bytes) return failure('share_damaged');
  let state: unknown;
  try {
    state = JSON.parse(new TextDecoder('utf-8', { fatal: true }).decode(bytes));
  } catch {
    return failure('share_damaged');
  }
  return stateOfVersion(state, Number(m[1]));
}
