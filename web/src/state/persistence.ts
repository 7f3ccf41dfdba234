// Where the work persists between visits, guarded so that no storage problem loses it:
// - storage that throws on access (a sandboxed iframe) falls back to memory and says so;
// - a failed save (storage full) is reported, and the older copy is marked stale so a reload
//   says what it restores;
// - a second tab never overwrites this tab's stored work unnoticed: every save first checks the
//   stored sequence number; a tab whose copy is behind goes "detached" and keeps its work under
//   a key of its own, and a tab with nothing unsaved follows the other tab's changes;
// - a share link opened over stored work is shown detached, with the stored work untouched.
import { readSession, toSession } from './session';
import type { AppState } from './state';

/** The part of the Web Storage API used here. */
export interface StorageLike {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
  removeItem(key: string): void;
}

export const KEYS = {
  main: 'procrustes-calculator/session',
  meta: 'procrustes-calculator/session-meta',
  stale: 'procrustes-calculator/stale',
  unreadable: 'procrustes-calculator/session-unreadable',
  tab: (id: string) => `procrustes-calculator/tab/${id}`,
  tabId: 'procrustes-calculator/tab-id',
  tabMode: 'procrustes-calculator/tab-mode',
  lang: 'procrustes-calculator/lang',
} as const;

/** Why this tab saves under its own key rather than the main copy. */
export type DetachReason = 'other-tab' | 'link';

/** Texts longer than this (UTF-16 units: 4 MB stored; a longer write stalls the page for tens of ms) are not stored: every browser's
 * storage quota is smaller (5–10 MB). */
export const MAX_STORED_CHARS = 2_000_000;

/** A session file's text without its time of saving. */
const withoutTime = (session: string) => session.replace(/"savedAt": "[^"]*"/, '');

function textChars(s: AppState): number {
  return s.frames.reduce((n, f) => n + f.text.length, 0) + s.otherPoints.length + s.externals.reduce((n, e) => n + e.text.length, 0) + s.bars.text.length;
}

export type PersistStatus =
  | { kind: 'saved' }
  | { kind: 'memory' } // by design (embedded calculators): nothing to report
  | { kind: 'unavailable' } // storage blocked: work lives as long as the page
  | { kind: 'failed'; at: string; chars?: number } // the last save did not fit (or was too large to try: chars)
  | { kind: 'detached'; reason: DetachReason };

/** What load() found worth telling the user. */
export type LoadNotice =
  | { kind: 'stale'; savedAt: string; failedAt: string }
  | { kind: 'unreadable'; code: string }
  | { kind: 'restored-detached'; reason: DetachReason };

interface Meta {
  tab: string;
  seq: number;
  /** Set by "make this tab's work the main copy": other tabs must not silently follow it. */
  override?: boolean;
}

/** Access to a storage that may throw on every call, or on the property read itself. */
export function guardedStorage(get: () => StorageLike | null | undefined): StorageLike | null {
  try {
    const s = get();
    if (!s) return null;
    const probe = 'procrustes-calculator/probe';
    try {
      s.setItem(probe, '1');
    } catch (e) {
      // A storage full to the last byte still holds the user's work: read it, and let the
      // next save report that it did not fit. Only an empty one that takes nothing is no storage.
      if (s.getItem(KEYS.main) === null) throw e;
      return s;
    }
    s.removeItem(probe);
    return s;
  } catch {
    return null;
  }
}

function readMeta(text: string | null): Meta | null {
  if (!text) return null;
  try {
    const m = JSON.parse(text) as Partial<Meta>;
    return typeof m.tab === 'string' && typeof m.seq === 'number' ? { tab: m.tab, seq: m.seq, override: m.override === true } : null;
  } catch {
    return null;
  }
}

const randomId = () => Math.random().toString(36).slice(2, 10) + Date.now().toString(36);

export interface PersistenceOptions {
  /** localStorage, or null when it is unavailable. */
  local: StorageLike | null;
  /** sessionStorage (per tab, survives a reload), or null. */
  session: StorageLike | null;
  /** True for embedded calculators, which keep their state in memory by design. */
  memoryOnly?: boolean;
  now?: () => Date;
}

export class Persistence {
  status: PersistStatus;
  private readonly local: StorageLike | null;
  private readonly session: StorageLike | null;
  private readonly tabId: string;
  /** The main copy's sequence number this tab last read or wrote. */
  private seq = 0;
  /** The main copy's text as this tab last read or wrote it. */
  private mainText: string | null = null;
  private readonly now: () => Date;

  constructor(o: PersistenceOptions) {
    this.local = o.memoryOnly ? null : o.local;
    this.session = o.memoryOnly ? null : o.session;
    this.now = o.now ?? (() => new Date());
    this.status = o.memoryOnly ? { kind: 'memory' } : this.local ? { kind: 'saved' } : { kind: 'unavailable' };
    this.tabId = this.sessionGet(KEYS.tabId) ?? randomId();
    this.sessionSet(KEYS.tabId, this.tabId);
    const mode = this.sessionGet(KEYS.tabMode);
    if (this.local && (mode === 'other-tab' || mode === 'link')) this.status = { kind: 'detached', reason: mode };
  }

  /** The stored state to start from, or null, and what the user should be told about it. */
  load(): { state: AppState | null; notice: LoadNotice | null } {
    if (!this.local) return { state: null, notice: null };
    if (this.status.kind === 'detached') {
      const own = this.read(KEYS.tab(this.tabId));
      if (own) return { state: own, notice: { kind: 'restored-detached', reason: this.status.reason } };
      this.attach();
    }
    const text = this.get(KEYS.main);
    this.mainText = text;
    this.seq = readMeta(this.get(KEYS.meta))?.seq ?? 0;
    if (!text) return { state: null, notice: null };
    const r = readSession(text);
    if (!r.ok) {
      // Kept aside, not overwritten by the next save: it may still be recoverable by hand.
      this.set(KEYS.unreadable, text);
      this.remove(KEYS.main);
      return { state: null, notice: { kind: 'unreadable', code: r.error.code } };
    }
    const stale = this.staleFlag();
    // A mark older than the copy (another tab saved since) no longer describes it.
    const current = stale && r.savedAt !== undefined && r.savedAt > stale.failedAt;
    return { state: r.value, notice: stale && !current ? { kind: 'stale', savedAt: r.savedAt ?? '', failedAt: stale.failedAt } : null };
  }

  /** Saves the state where this tab keeps it; returns the new status. */
  save(state: AppState): PersistStatus {
    if (!this.local) return this.status;
    // Another tab's save first: a tab whose work cannot be stored must still keep it apart.
    if (this.status.kind !== 'detached') {
      const meta = readMeta(this.get(KEYS.meta));
      if (meta && meta.seq !== this.seq) return this.detach('other-tab', state);
    }
    // Far past any browser's quota: not even tried, so a million points do not cost a long
    // serialisation on every edit only to be refused.
    const chars = textChars(state);
    if (chars > MAX_STORED_CHARS) return this.failed(chars);
    const text = toSession(state, this.now());
    if (this.status.kind === 'detached') {
      return this.write(KEYS.tab(this.tabId), text) ? this.status : this.failed();
    }
    // The stored copy holds this very state (just restored, or an edit undone): rewriting it would
    // change only its time, and the user's stored work stays byte for byte as it was.
    if (this.mainText !== null && withoutTime(this.mainText) === withoutTime(text)) return this.saved();
    return this.writeMain(text, false);
  }

  /**
   * Another tab wrote the main copy (the `storage` event). A tab with nothing of its own unsaved
   * follows it and gets the new state; otherwise, or when the other tab overrode the stored work
   * deliberately, this tab detaches and keeps its work. Returns the state to show, or null.
   */
  otherTabSaved(key: string | null, current: AppState): AppState | null {
    if (!this.local || (key !== KEYS.meta && key !== null) || this.status.kind === 'detached') return null;
    const meta = readMeta(this.get(KEYS.meta));
    if (!meta || meta.seq === this.seq) return null;
    // This tab's latest work is not stored (too large, or storage full): following the other tab
    // would drop it, so it is kept apart.
    if (this.status.kind === 'failed') {
      this.detach('other-tab', current);
      return null;
    }
    // The other tab writes the number before the copy (and may drop the copy to make room for
    // it): until the copy itself has changed, the one here is the old one, and following it
    // would take the new copy's number for it. (The app asks again on the copy's own event.)
    const text = this.get(KEYS.main);
    if (!meta.override && (text === null || text === this.mainText)) return null;
    const stored = meta.override ? null : this.parse(text as string);
    if (!stored) {
      this.detach('other-tab', current);
      return null;
    }
    this.seq = meta.seq;
    this.mainText = text;
    return stored;
  }

  /** Shows a share link's state without touching the stored work (when there is any). */
  openLink(linked: AppState, stored: AppState | null): void {
    if (!this.local || !stored || JSON.stringify(stored) === JSON.stringify(linked)) return;
    this.detach('link', linked);
  }

  /** Back to the main copy: returns it (null when there is none); this tab's own copy is dropped. */
  returnToMain(): AppState | null {
    this.attach();
    this.seq = readMeta(this.get(KEYS.meta))?.seq ?? 0;
    this.mainText = this.get(KEYS.main);
    return this.read(KEYS.main);
  }

  /** Makes this tab's state the main copy; other tabs showing the old one detach and keep it. */
  makeMain(state: AppState): PersistStatus {
    this.attach();
    this.seq = readMeta(this.get(KEYS.meta))?.seq ?? 0;
    return this.writeMain(toSession(state, this.now()), true);
  }

  /** The stored language, or null. */
  language(): string | null {
    return this.get(KEYS.lang);
  }

  setLanguage(lang: string): void {
    this.set(KEYS.lang, lang);
  }

  private writeMain(text: string, override: boolean): PersistStatus {
    // The sequence number first: a main copy written without it would look like another tab's
    // to this tab's next save, and like this tab's old copy to the other tabs.
    const meta: Meta = { tab: this.tabId, seq: this.seq + 1, ...(override ? { override } : {}) };
    const oldMeta = this.get(KEYS.meta);
    if (!this.write(KEYS.meta, JSON.stringify(meta))) return this.failed();
    if (!this.write(KEYS.main, text)) {
      if (oldMeta === null || !this.set(KEYS.meta, oldMeta)) this.remove(KEYS.meta);
      return this.failed();
    }
    this.seq = meta.seq;
    this.mainText = text;
    return this.saved();
  }

  private saved(): PersistStatus {
    this.remove(KEYS.stale);
    this.sessionRemove(KEYS.stale);
    this.status = { kind: 'saved' };
    return this.status;
  }

  private detach(reason: DetachReason, state: AppState): PersistStatus {
    this.status = { kind: 'detached', reason };
    this.sessionSet(KEYS.tabMode, reason);
    const chars = textChars(state);
    if (chars > MAX_STORED_CHARS) return this.failed(chars);
    return this.write(KEYS.tab(this.tabId), toSession(state, this.now())) ? this.status : this.failed();
  }

  private attach(): void {
    this.remove(KEYS.tab(this.tabId));
    this.sessionRemove(KEYS.tabMode);
    this.status = { kind: 'saved' };
  }

  private failed(chars?: number): PersistStatus {
    const at = this.now().toISOString();
    // Tiny, so it usually fits where the session did not; the copy it marks stays readable. A
    // storage full to the last byte takes not even that: this tab's sessionStorage (a quota of
    // its own, kept over a reload) holds it too.
    if (this.status.kind !== 'detached') {
      const mark = JSON.stringify({ failedAt: at });
      this.set(KEYS.stale, mark);
      this.sessionSet(KEYS.stale, mark);
    }
    const status: PersistStatus = chars === undefined ? { kind: 'failed', at } : { kind: 'failed', at, chars };
    if (this.status.kind !== 'detached') this.status = status;
    return this.status.kind === 'detached' ? status : this.status;
  }

  private staleFlag(): { failedAt: string } | null {
    try {
      const v = JSON.parse(this.get(KEYS.stale) ?? this.sessionGet(KEYS.stale) ?? 'null') as { failedAt?: unknown } | null;
      return v && typeof v.failedAt === 'string' ? { failedAt: v.failedAt } : null;
    } catch {
      return null;
    }
  }

  private read(key: string): AppState | null {
    const text = this.get(key);
    return text ? this.parse(text) : null;
  }

  private parse(text: string): AppState | null {
    const r = readSession(text);
    return r.ok ? r.value : null;
  }

  /** setItem, retried once after dropping the old value of the same key (which may free the
   * room it needs); false when it still does not fit. */
  private write(key: string, value: string): boolean {
    if (this.set(key, value)) return true;
    const old = this.get(key);
    this.remove(key);
    if (this.set(key, value)) return true;
    if (old !== null) this.set(key, old);
    return false;
  }

  private get(key: string): string | null {
    try {
      return this.local?.getItem(key) ?? null;
    } catch {
      return null;
    }
  }

  private set(key: string, value: string): boolean {
    try {
      this.local?.setItem(key, value);
      return true;
    } catch {
      return false;
    }
  }

  private remove(key: string): void {
    try {
      this.local?.removeItem(key);
    } catch {
      // nothing to free
    }
  }

  private sessionGet(key: string): string | null {
    try {
      return this.session?.getItem(key) ?? null;
    } catch {
      return null;
    }
  }

  private sessionSet(key: string, value: string): void {
    try {
      this.session?.setItem(key, value);
    } catch {
      // without sessionStorage a reload starts a new tab identity; nothing is lost
    }
  }

  private sessionRemove(key: string): void {
    try {
      this.session?.removeItem(key);
    } catch {
      // as above
    }
  }
}
