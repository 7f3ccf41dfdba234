// Persistence on fake storages: sandboxed (every access throws), full (quota), two tabs on one
// localStorage, share links over stored work, unreadable copies, reloads. The rule under test:
// no storage problem and no second tab ever loses the user's text.
import { describe, expect, it } from 'vitest';
import { guardedStorage, KEYS, MAX_STORED_CHARS, Persistence, type StorageLike } from '../src/state/persistence';
import { readSession } from '../src/state/session';
import { emptyState, emptyUncertainty, type AppState } from '../src/state/state';

class MapStorage implements StorageLike {
  readonly map = new Map<string, string>();
  getItem(k: string): string | null {
    return this.map.get(k) ?? null;
  }
  setItem(k: string, v: string): void {
    this.map.set(k, String(v));
  }
  removeItem(k: string): void {
    this.map.delete(k);
  }
  /** Every stored value, to look for a text wherever it was kept. */
  values(): string[] {
    return [...this.map.values()];
  }
  keys(prefix = ''): string[] {
    return [...this.map.keys()].filter((k) => k.startsWith(prefix));
  }
}

/** localStorage of a sandboxed iframe or with cookies blocked: every access throws. */
class ThrowingStorage implements StorageLike {
  getItem(): string | null {
    throw new DOMException('The operation is insecure.', 'SecurityError');
  }
  setItem(): void {
    throw new DOMException('The operation is insecure.', 'SecurityError');
  }
  removeItem(): void {
    throw new DOMException('The operation is insecure.', 'SecurityError');
  }
}

/** A storage that holds at most `limit` characters of keys and values, as browsers do. */
class QuotaStorage extends MapStorage {
  constructor(public limit: number) {
    super();
  }
  size(except?: string): number {
    let n = 0;
    for (const [k, v] of this.map) if (k !== except) n += k.length + v.length;
    return n;
  }
  override setItem(k: string, v: string): void {
    if (this.size(k) + k.length + v.length > this.limit) throw new DOMException('The quota has been exceeded.', 'QuotaExceededError');
    super.setItem(k, v);
  }
}

const withText = (a: string, b = ''): AppState => ({ ...emptyState(), frames: [{ name: 'A', text: a, uncertainty: emptyUncertainty() }, { name: 'B', text: b, uncertainty: emptyUncertainty() }] });
const X = withText('X1,1,2,3\nX2,4,5,6\n', 'tab one');
const Y = withText('Y1,7,8,9\nY2,1,1,1\n', 'tab two');

/** A clock that moves on a second per call, so save times differ. */
function clock(start = Date.parse('2026-05-01T10:00:00Z')) {
  let t = start;
  return () => new Date((t += 1000));
}

const tabKeys = (s: MapStorage) => s.keys('procrustes-calculator/tab/');
const stored = (s: StorageLike, key: string) => {
  const r = readSession(s.getItem(key) ?? '');
  return r.ok ? r.value : null;
};
const tabIdOf = (session: MapStorage) => session.getItem(KEYS.tabId) as string;

describe('guardedStorage', () => {
  it('gives null for a storage that throws on every access (sandboxed iframe)', () => {
    expect(guardedStorage(() => new ThrowingStorage())).toBeNull();
  });

  it('gives null when reading the property itself throws, or there is none', () => {
    expect(
      guardedStorage(() => {
        throw new DOMException('denied', 'SecurityError');
      }),
    ).toBeNull();
    expect(guardedStorage(() => null)).toBeNull();
    expect(guardedStorage(() => undefined)).toBeNull();
  });

  it('gives null for a storage that reads but cannot write (quota 0)', () => {
    expect(guardedStorage(() => new QuotaStorage(0))).toBeNull();
  });

  it('gives a working storage back, and leaves no probe behind', () => {
    const s = new MapStorage();
    s.setItem('other', 'kept');
    expect(guardedStorage(() => s)).toBe(s);
    expect(s.keys()).toEqual(['other']);
  });
});

describe('without storage', () => {
  it('falls back to memory and says storage is unavailable', () => {
    const p = new Persistence({ local: guardedStorage(() => new ThrowingStorage()), session: guardedStorage(() => new ThrowingStorage()) });
    expect(p.status).toEqual({ kind: 'unavailable' });
    expect(p.load()).toEqual({ state: null, notice: null });
    expect(p.save(X)).toEqual({ kind: 'unavailable' });
    expect(p.language()).toBeNull();
    p.setLanguage('zh');
    expect(p.returnToMain()).toBeNull();
  });

  it('survives a throwing storage passed in unguarded', () => {
    const p = new Persistence({ local: new ThrowingStorage(), session: new ThrowingStorage() });
    expect(() => p.load()).not.toThrow();
    expect(p.load()).toEqual({ state: null, notice: null });
    expect(p.save(X).kind).toBe('failed');
    expect(() => p.otherTabSaved(KEYS.meta, X)).not.toThrow();
  });

  it('embedded calculators keep memory by design and touch no storage', () => {
    const local = new MapStorage();
    const session = new MapStorage();
    const p = new Persistence({ local, session, memoryOnly: true });
    expect(p.status).toEqual({ kind: 'memory' });
    expect(p.save(X)).toEqual({ kind: 'memory' });
    expect(p.load()).toEqual({ state: null, notice: null });
    expect(local.keys()).toEqual([]);
    expect(session.keys()).toEqual([]);
  });
});

describe('one tab', () => {
  it('saves and restores the state, and the language', () => {
    const local = new MapStorage();
    const p = new Persistence({ local, session: new MapStorage(), now: clock() });
    expect(p.load()).toEqual({ state: null, notice: null });
    expect(p.save(X)).toEqual({ kind: 'saved' });
    p.setLanguage('zh');
    const q = new Persistence({ local, session: new MapStorage() });
    expect(q.load()).toEqual({ state: X, notice: null });
    expect(q.language()).toBe('zh');
  });

  it('saves again and again without detaching itself', () => {
    const local = new MapStorage();
    const p = new Persistence({ local, session: new MapStorage() });
    p.load();
    for (let i = 0; i < 5; i++) expect(p.save(withText(`P${i},1,2,3`))).toEqual({ kind: 'saved' });
    expect(stored(local, KEYS.main)).toEqual(withText('P4,1,2,3'));
    expect(tabKeys(local)).toEqual([]);
  });

  it('leaves the stored copy byte for byte as it was when the state is the one it holds', () => {
    const local = new MapStorage();
    const p = new Persistence({ local, session: new MapStorage(), now: clock() });
    p.load();
    p.save(X);
    const before = local.getItem(KEYS.main);
    expect(p.save(X)).toEqual({ kind: 'saved' });
    expect(local.getItem(KEYS.main)).toBe(before);
    // A change is written, with its own time.
    p.save(Y);
    expect(local.getItem(KEYS.main)).not.toBe(before);
    expect(stored(local, KEYS.main)).toEqual(Y);
  });

  it('does not even try to store texts past MAX_STORED_CHARS, and says how large they are', () => {
    const local = new MapStorage();
    const p = new Persistence({ local, session: new MapStorage(), now: clock() });
    p.load();
    p.save(X);
    const huge = withText('P1,1,2,3\n'.repeat(MAX_STORED_CHARS / 9 + 1));
    const status = p.save(huge);
    expect(status).toMatchObject({ kind: 'failed', chars: huge.frames[0].text.length });
    // The stored copy is the last that fitted, marked stale for the next load.
    expect(stored(local, KEYS.main)).toEqual(X);
    expect(new Persistence({ local, session: new MapStorage() }).load().notice?.kind).toBe('stale');
  });
});

describe('a save that does not fit', () => {
  const big = withText('P,1,2,3\n'.repeat(3000));

  it('reports failed, keeps the old copy readable and marks it stale for the next load', () => {
    const local = new QuotaStorage(6000);
    const now = clock();
    const p = new Persistence({ local, session: new MapStorage(), now });
    p.load();
    expect(p.save(X)).toEqual({ kind: 'saved' });
    const before = local.getItem(KEYS.main);
    const savedAt = JSON.parse(before as string).savedAt;
    const status = p.save(big);
    expect(status.kind).toBe('failed');
    expect(p.status).toEqual(status);
    // The old copy is still there, byte for byte, and still reads.
    expect(local.getItem(KEYS.main)).toBe(before);
    expect(stored(local, KEYS.main)).toEqual(X);
    // A reload restores it and says it is older than the last change.
    const q = new Persistence({ local, session: new MapStorage() });
    const loaded = q.load();
    expect(loaded.state).toEqual(X);
    expect(loaded.notice).toEqual({ kind: 'stale', savedAt, failedAt: (status as { at: string }).at });
  });

  it('a later save that fits clears the stale mark', () => {
    const local = new QuotaStorage(6000);
    const p = new Persistence({ local, session: new MapStorage(), now: clock() });
    p.load();
    p.save(X);
    expect(p.save(big).kind).toBe('failed');
    expect(p.save(Y)).toEqual({ kind: 'saved' });
    expect(local.getItem(KEYS.stale)).toBeNull();
    expect(new Persistence({ local, session: new MapStorage() }).load()).toEqual({ state: Y, notice: null });
  });

  it('a save that fits only once the old copy is dropped is made', () => {
    const mid = withText('P,1,2,3\n'.repeat(400)); // ≈ 3.6 KB: two copies do not fit in 6000
    const local = new QuotaStorage(6000);
    const p = new Persistence({ local, session: new MapStorage() });
    p.load();
    expect(p.save(mid)).toEqual({ kind: 'saved' });
    const mid2 = withText('Q,1,2,3\n'.repeat(400));
    expect(p.save(mid2)).toEqual({ kind: 'saved' });
    expect(stored(local, KEYS.main)).toEqual(mid2);
  });

  it('whatever part of a save does not fit, a lone tab never detaches from its own copy', () => {
    // Regression: the main copy fitted but its sequence number did not, so the next save took
    // the tab for another's and detached it.
    const small = withText('S,1,2,3\n'.repeat(10));
    const large = withText('L,1,2,3\n'.repeat(30));
    const now = () => new Date(0);
    const probe = new MapStorage();
    const sizes = new Persistence({ local: probe, session: null, now });
    for (let i = 0; i < 9; i++) sizes.save(small);
    const base = [...probe.map].reduce((n, [k, v]) => n + k.length + v.length, 0);
    const full = base + (large.frames[0].text.length - small.frames[0].text.length) + 40;
    for (let limit = base; limit <= full; limit++) {
      const local = new QuotaStorage(1e9);
      const p = new Persistence({ local, session: null, now });
      for (let i = 0; i < 9; i++) p.save(small); // seq 9 → 10 makes the number one digit longer
      local.limit = limit;
      const status = p.save(large);
      const expected = status.kind === 'saved' ? large : small;
      expect(stored(local, KEYS.main), `limit ${limit}`).toEqual(expected);
      local.limit = 1e9;
      expect(p.save(small), `limit ${limit}`).toEqual({ kind: 'saved' });
      expect(new Persistence({ local, session: new MapStorage() }).load().state).toEqual(small);
    }
  });

  it('a first save that fails leaves nothing behind but the stale mark, and load says nothing is stored', () => {
    const local = new QuotaStorage(2000);
    const p = new Persistence({ local, session: new MapStorage() });
    p.load();
    expect(p.save(big).kind).toBe('failed');
    expect(local.getItem(KEYS.main)).toBeNull();
    expect(new Persistence({ local, session: new MapStorage() }).load()).toEqual({ state: null, notice: null });
  });

  it('a detached tab whose save fails stays detached and does not mark the main copy stale', () => {
    const local = new QuotaStorage(6000);
    const s1 = new MapStorage();
    const s2 = new MapStorage();
    const one = new Persistence({ local, session: s1 });
    const two = new Persistence({ local, session: s2 });
    one.load();
    two.load();
    one.save(X);
    expect(two.save(Y)).toEqual({ kind: 'detached', reason: 'other-tab' });
    expect(two.save(big).kind).toBe('failed');
    expect(two.status).toEqual({ kind: 'detached', reason: 'other-tab' });
    expect(local.getItem(KEYS.stale)).toBeNull();
    expect(stored(local, KEYS.tab(tabIdOf(s2)))).toEqual(Y);
  });
});

describe('two tabs on one localStorage', () => {
  it('a tab whose work is too large to store keeps it apart when another tab saves, never follows it', () => {
    const huge = withText('P1,1,2,3\n'.repeat(MAX_STORED_CHARS / 9 + 1));
    for (const how of ['event', 'save'] as const) {
      const local = new MapStorage();
      const one = new Persistence({ local, session: new MapStorage(), now: clock() });
      const two = new Persistence({ local, session: new MapStorage(), now: clock() });
      one.load();
      two.load();
      expect(one.save(huge).kind).toBe('failed');
      expect(two.save(Y)).toEqual({ kind: 'saved' });
      if (how === 'event') expect(one.otherTabSaved(KEYS.meta, huge)).toBeNull();
      else expect(one.save(huge).kind).toBe('failed');
      expect(one.status).toEqual({ kind: 'detached', reason: 'other-tab' });
      expect(stored(local, KEYS.main)).toEqual(Y);
    }
  });

  function tabs() {
    const local = new MapStorage();
    const s1 = new MapStorage();
    const s2 = new MapStorage();
    const one = new Persistence({ local, session: s1, now: clock() });
    const two = new Persistence({ local, session: s2, now: clock() });
    one.load();
    two.load();
    return { local, s1, s2, one, two };
  }

  it('have different tab identities', () => {
    const { s1, s2 } = tabs();
    expect(tabIdOf(s1)).toBeTruthy();
    expect(tabIdOf(s1)).not.toBe(tabIdOf(s2));
  });

  it('a tab that saves behind the other tab\'s back detaches and keeps its own copy; neither text is lost', () => {
    const { local, s2, one, two } = tabs();
    expect(one.save(X)).toEqual({ kind: 'saved' });
    expect(two.save(Y)).toEqual({ kind: 'detached', reason: 'other-tab' });
    expect(two.status).toEqual({ kind: 'detached', reason: 'other-tab' });
    expect(stored(local, KEYS.main)).toEqual(X);
    expect(tabKeys(local)).toEqual([KEYS.tab(tabIdOf(s2))]);
    expect(stored(local, KEYS.tab(tabIdOf(s2)))).toEqual(Y);
    const all = local.values().join('\n');
    for (const text of [X.frames[0].text, X.frames[1].text, Y.frames[0].text, Y.frames[1].text]) expect(all).toContain(JSON.stringify(text).slice(1, -1));
    // Both go on saving where they keep their work.
    const X2 = withText('X3,0,0,0', 'one again');
    const Y2 = withText('Y3,0,0,0', 'two again');
    expect(one.save(X2)).toEqual({ kind: 'saved' });
    expect(two.save(Y2)).toEqual({ kind: 'detached', reason: 'other-tab' });
    expect(stored(local, KEYS.main)).toEqual(X2);
    expect(stored(local, KEYS.tab(tabIdOf(s2)))).toEqual(Y2);
  });

  it('a tab with nothing unsaved adopts the other tab\'s newer copy, and saves on top of it', () => {
    const { local, one, two } = tabs();
    one.save(X);
    expect(two.otherTabSaved(KEYS.meta, emptyState())).toEqual(X);
    expect(two.status).toEqual({ kind: 'saved' });
    // Having followed, it is no longer behind: its next save is the main copy.
    expect(two.save(Y)).toEqual({ kind: 'saved' });
    expect(stored(local, KEYS.main)).toEqual(Y);
    expect(one.otherTabSaved(KEYS.meta, X)).toEqual(Y);
    expect(one.save(X)).toEqual({ kind: 'saved' });
    expect(tabKeys(local)).toEqual([]);
  });

  it('ignores events about other keys and its own writes', () => {
    const { one, two } = tabs();
    one.save(X);
    expect(two.otherTabSaved(KEYS.lang, emptyState())).toBeNull();
    expect(two.otherTabSaved(KEYS.main, emptyState())).toBeNull();
    expect(one.otherTabSaved(KEYS.meta, X)).toBeNull();
    expect(one.status).toEqual({ kind: 'saved' });
  });

  it('a detached tab does not follow the other tab', () => {
    const { one, two } = tabs();
    one.save(X);
    two.save(Y);
    one.save(withText('X9,0,0,0'));
    expect(two.otherTabSaved(KEYS.meta, Y)).toBeNull();
    expect(two.status).toEqual({ kind: 'detached', reason: 'other-tab' });
  });

  it('makeMain marks an override: the other tab detaches with its work instead of adopting', () => {
    const { local, s1, s2, one, two } = tabs();
    one.save(X);
    two.save(Y); // detached
    expect(two.makeMain(Y)).toEqual({ kind: 'saved' });
    expect(stored(local, KEYS.main)).toEqual(Y);
    expect(local.getItem(KEYS.tab(tabIdOf(s2)))).toBeNull();
    expect(JSON.parse(local.getItem(KEYS.meta) as string).override).toBe(true);
    expect(one.otherTabSaved(KEYS.meta, X)).toBeNull();
    expect(one.status).toEqual({ kind: 'detached', reason: 'other-tab' });
    expect(stored(local, KEYS.tab(tabIdOf(s1)))).toEqual(X);
    // The overriding tab goes on saving the main copy.
    expect(two.save(withText('Y5,0,0,0'))).toEqual({ kind: 'saved' });
    expect(stored(local, KEYS.tab(tabIdOf(s1)))).toEqual(X);
  });

  it('a reload of a detached tab restores its own copy, not the main one', () => {
    const { local, s2, one, two } = tabs();
    one.save(X);
    two.save(Y);
    const reloaded = new Persistence({ local, session: s2 });
    expect(reloaded.status).toEqual({ kind: 'detached', reason: 'other-tab' });
    expect(reloaded.load()).toEqual({ state: Y, notice: { kind: 'restored-detached', reason: 'other-tab' } });
    const id = tabIdOf(s2);
    expect(reloaded.save(withText('Y7,0,0,0'))).toEqual({ kind: 'detached', reason: 'other-tab' });
    expect(tabKeys(local)).toEqual([KEYS.tab(id)]);
    expect(stored(local, KEYS.main)).toEqual(X);
    // A new tab (new session storage) gets the main copy.
    expect(new Persistence({ local, session: new MapStorage() }).load().state).toEqual(X);
  });

  it('a reload of a detached tab whose own copy is gone goes back to the main copy', () => {
    const { local, s2, one, two } = tabs();
    one.save(X);
    two.save(Y);
    local.removeItem(KEYS.tab(tabIdOf(s2)));
    const reloaded = new Persistence({ local, session: s2 });
    expect(reloaded.load()).toEqual({ state: X, notice: null });
    expect(reloaded.status).toEqual({ kind: 'saved' });
    expect(s2.getItem(KEYS.tabMode)).toBeNull();
  });

  it('returnToMain drops this tab\'s copy and gives the main one', () => {
    const { local, s2, one, two } = tabs();
    one.save(X);
    two.save(Y);
    expect(two.returnToMain()).toEqual(X);
    expect(two.status).toEqual({ kind: 'saved' });
    expect(tabKeys(local)).toEqual([]);
    expect(s2.getItem(KEYS.tabMode)).toBeNull();
    // Attached again and up to date: the next save is the main copy, without detaching.
    expect(two.save(Y)).toEqual({ kind: 'saved' });
    expect(stored(local, KEYS.main)).toEqual(Y);
  });
});

describe('share links over stored work', () => {
  const L = withText('L1,1,1,1\nL2,2,2,2\n', 'from a link');

  function withStored() {
    const local = new MapStorage();
    const first = new Persistence({ local, session: new MapStorage() });
    first.load();
    first.save(X);
    const session = new MapStorage();
    const p = new Persistence({ local, session });
    const loaded = p.load();
    return { local, session, p, loaded, main: local.getItem(KEYS.main) as string, meta: local.getItem(KEYS.meta) };
  }

  it('a link over different stored work detaches and leaves the main copy byte-identical', () => {
    const { local, session, p, loaded, main, meta } = withStored();
    expect(loaded.state).toEqual(X);
    p.openLink(L, loaded.state);
    expect(p.status).toEqual({ kind: 'detached', reason: 'link' });
    expect(p.save(withText('L1,1,1,1\nL2,2,2,2\nL3,3,3,3', 'edited'))).toEqual({ kind: 'detached', reason: 'link' });
    expect(local.getItem(KEYS.main)).toBe(main);
    expect(local.getItem(KEYS.meta)).toBe(meta);
    expect(stored(local, KEYS.tab(tabIdOf(session)))?.frames[1].text).toBe('edited');
    // A reload of the link's tab keeps showing the link's work.
    expect(new Persistence({ local, session }).load()).toEqual({
      state: withText('L1,1,1,1\nL2,2,2,2\nL3,3,3,3', 'edited'),
      notice: { kind: 'restored-detached', reason: 'link' },
    });
  });

  it('returnToMain from a link gives the stored work back', () => {
    const { local, p, loaded, main } = withStored();
    p.openLink(L, loaded.state);
    expect(p.returnToMain()).toEqual(X);
    expect(p.status).toEqual({ kind: 'saved' });
    expect(local.getItem(KEYS.main)).toBe(main);
  });

  it('makeMain from a link makes the link\'s work the stored work', () => {
    const { local, p, loaded } = withStored();
    p.openLink(L, loaded.state);
    expect(p.makeMain(L)).toEqual({ kind: 'saved' });
    expect(stored(local, KEYS.main)).toEqual(L);
    expect(tabKeys(local)).toEqual([]);
  });

  it('a link with nothing stored, or the same as the stored work, stays attached', () => {
    const local = new MapStorage();
    const p = new Persistence({ local, session: new MapStorage() });
    p.openLink(L, p.load().state);
    expect(p.status).toEqual({ kind: 'saved' });
    expect(p.save(L)).toEqual({ kind: 'saved' });
    expect(stored(local, KEYS.main)).toEqual(L);
    const q = new Persistence({ local, session: new MapStorage() });
    q.openLink(L, q.load().state);
    expect(q.status).toEqual({ kind: 'saved' });
  });
});

describe('an unreadable stored copy', () => {
  it.each([
    ['not JSON', '{"format":"procrustes-calculator-session","version":2,"state":{"fra'],
    ['a newer version', JSON.stringify({ format: 'procrustes-calculator-session', version: 9, state: {} })],
    ['a bad field', JSON.stringify({ format: 'procrustes-calculator-session', version: 2, state: { decimals: 'x' } })],
  ])('(%s) is set aside under session-unreadable, not overwritten by the next save', (_what, text) => {
    const local = new MapStorage();
    local.setItem(KEYS.main, text);
    const p = new Persistence({ local, session: new MapStorage() });
    const r = readSession(text);
    const code = r.ok ? '' : r.error.code;
    expect(p.load()).toEqual({ state: null, notice: { kind: 'unreadable', code } });
    expect(KEYS.unreadable).toBe('procrustes-calculator/session-unreadable');
    expect(local.getItem(KEYS.unreadable)).toBe(text);
    expect(p.save(X)).toEqual({ kind: 'saved' });
    expect(local.getItem(KEYS.unreadable)).toBe(text);
    expect(stored(local, KEYS.main)).toEqual(X);
  });
});
