// Share links: the calculator's state in a URL fragment, which browsers never send to a server.
// Format: "s1." + base64url (no padding) of the UTF-8 JSON of the state's fields that differ from
// emptyState(). Decoding validates exactly as a session file is validated.
import { fromSession, SESSION_FORMAT, SESSION_VERSION } from './app/session';
import { emptyState, type AppState } from './app/state';

/** Longest fragment encodeShare returns: wikis, chat and mail clients mangle longer links. */
export const SHARE_LIMIT = 8000;
const PREFIX = 's1.';

function toBase64Url(bytes: Uint8Array): string {
  let bin = '';
  for (const b of bytes) bin += String.fromCharCode(b);
  return btoa(bin).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(text: string): Uint8Array | null {
  if (!/^[A-Za-z0-9_-]*$/.test(text)) return null;
  try {
    const bin = atob(text.replace(/-/g, '+').replace(/_/g, '/'));
    return Uint8Array.from(bin, (c) => c.charCodeAt(0));
  } catch {
    return null;
  }
}

/** The fragment (without '#') that restores `state`, or null when it would exceed SHARE_LIMIT. */
export function encodeShare(state: AppState): string | null {
  const defaults = emptyState() as unknown as Record<string, unknown>;
  const changed = Object.entries(state).filter(([k, v]) => JSON.stringify(v) !== JSON.stringify(defaults[k]));
  const fragment = PREFIX + toBase64Url(new TextEncoder().encode(JSON.stringify(Object.fromEntries(changed))));
  return fragment.length <= SHARE_LIMIT ? fragment : null;
}

/** The state in a fragment made by encodeShare (a leading '#' is allowed), or null for anything else. */
export function decodeShare(fragment: string): AppState | null {
  const text = fragment.startsWith('#') ? fragment.slice(1) : fragment;
  if (!text.startsWith(PREFIX) || text.length > SHARE_LIMIT) return null;
  const bytes = fromBase64Url(text.slice(PREFIX.length));
  if (!bytes) return null;
  let state: unknown;
  try {
    state = JSON.parse(new TextDecoder('utf-8', { fatal: true }).decode(bytes));
  } catch {
    return null;
  }
  if (typeof state !== 'object' || state === null || Array.isArray(state)) return null;
  const known = emptyState();
  if (!Object.keys(state).every((k) => k in known)) return null;
  return fromSession(JSON.stringify({ format: SESSION_FORMAT, version: SESSION_VERSION, state }));
}
