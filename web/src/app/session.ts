// Session files and localStorage: the state, versioned, validated on the way in so a foreign or
// damaged file never replaces the user's work.
import { LENGTH_UNITS, RESIDUAL_UNITS } from '../lib/units';
import { emptyState, type AppState } from './state';

export const SESSION_FORMAT = 'procrustes-calculator-session';
export const SESSION_VERSION = 1;
export const STORAGE_KEY = 'procrustes-calculator/session';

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

const str = (v: unknown, fallback: string) => (typeof v === 'string' ? v : fallback);
const num = (v: unknown, fallback: number) => (typeof v === 'number' && Number.isFinite(v) ? v : fallback);
const oneOf = <T extends string>(v: unknown, allowed: readonly T[], fallback: T): T =>
  allowed.includes(v as T) ? (v as T) : fallback;

/** The state in a session file, or null when the text is not one. Unknown or missing fields take
 * their defaults. */
export function fromSession(text: string): AppState | null {
  let file: Partial<SessionFile>;
  try {
    file = JSON.parse(text) as Partial<SessionFile>;
  } catch {
    return null;
  }
  if (!file || file.format !== SESSION_FORMAT || typeof file.version !== 'number' || file.version > SESSION_VERSION) return null;
  const s = (file.state ?? {}) as Partial<AppState>;
  const d = emptyState();
  const pane = (p: unknown) => {
    const o = (p ?? {}) as Partial<AppState['a']>;
    return { name: str(o.name, ''), text: str(o.text, '') };
  };
  return {
    a: pane(s.a),
    b: pane(s.b),
    inputUnit: oneOf(s.inputUnit, LENGTH_UNITS, d.inputUnit),
    residualUnit: oneOf(s.residualUnit, RESIDUAL_UNITS, d.residualUnit),
    decimals: Math.min(8, Math.max(0, Math.round(num(s.decimals, d.decimals)))),
    model: oneOf(s.model, ['similarity', 'rigid', 'fixed_scale'] as const, d.model),
    fixedScale: str(s.fixedScale, d.fixedScale),
    fixedScaleUnit: oneOf(s.fixedScaleUnit, ['factor', 'ppm'] as const, d.fixedScaleUnit),
    tolerance: Math.max(0, num(s.tolerance, d.tolerance)),
    excluded: Array.isArray(s.excluded) ? s.excluded.filter((x): x is string => typeof x === 'string') : [],
    sort: {
      column: oneOf(s.sort?.column, ['order', 'id', 'dx', 'dy', 'dz', 'd', 'loo'] as const, 'order'),
      descending: s.sort?.descending === true,
    },
    otherPoints: str(s.otherPoints, ''),
    externals: Array.isArray(s.externals) ? s.externals.map((e) => ({ name: str(e?.name, ''), text: str(e?.text, '') })) : [],
    bars: {
      text: str(s.bars?.text, ''),
      nominal: str(s.bars?.nominal, ''),
      uncertainty: str(s.bars?.uncertainty, ''),
    },
  };
}

/** Where the state persists between visits. */
export interface Store {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
  removeItem(key: string): void;
}

export function saveTo(store: Store, state: AppState): void {
  try {
    store.setItem(STORAGE_KEY, toSession(state));
  } catch {
    // storage full or disabled: the page still works, it just won't remember
  }
}

export function loadFrom(store: Store): AppState | null {
  try {
    const text = store.getItem(STORAGE_KEY);
    return text ? fromSession(text) : null;
  } catch {
    return null;
  }
}
