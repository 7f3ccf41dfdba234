// Session files: round trip, version 1 migrated, and every way a file is refused, with its code.
import { describe, expect, it } from 'vitest';
import { exampleState } from '../src/app/example';
import { translator } from '../src/i18n/i18n';
import { readSession, SESSION_FORMAT, SESSION_VERSION, stateOfVersion, toSession } from '../src/state/session';
import { emptyState, type AppState, emptyUncertainty } from '../src/state/state';

const example = exampleState(translator('en'));
const file = (v: Record<string, unknown>) => JSON.stringify({ format: SESSION_FORMAT, ...v });

describe('toSession / readSession', () => {
  it('round-trips the example with its save time', () => {
    const s: AppState = { ...example, excluded: ['3'], tolerance: { text: '12', unit: 'mm' }, sort: { column: 'd', descending: true } };
    const now = new Date('2026-03-04T05:06:07.890Z');
    const text = toSession(s, now);
    const doc = JSON.parse(text);
    expect(doc.format).toBe('procrustes-calculator-session');
    expect(doc.version).toBe(2);
    expect(SESSION_VERSION).toBe(2);
    expect(doc.savedAt).toBe('2026-03-04T05:06:07.890Z');
    expect(readSession(text)).toEqual({ ok: true, value: s, savedAt: '2026-03-04T05:06:07.890Z' });
  });

  it('round-trips user text exactly: HTML, quotes, line ends, emoji, CJK', () => {
    const s: AppState = {
      ...emptyState(),
      frames: [
        { name: '<img src=x onerror=alert(1)> "A" \'quoted\'', text: 'P1;1,5;2;3\r\nP2;4;5;6\n', uncertainty: emptyUncertainty() },
        { name: '站 2 🛰 \u202e', text: '\tx\\y\u0000', uncertainty: emptyUncertainty() },
      ],
      otherPoints: '=1+1,0,0,0',
    };
    const r = readSession(toSession(s));
    expect(r.ok && r.value).toEqual(s);
  });

  it('reads a file without savedAt, and ignores a savedAt that is not text', () => {
    expect(readSession(file({ version: 2, state: {} }))).toEqual({ ok: true, value: emptyState() });
    expect(readSession(file({ version: 2, state: {}, savedAt: 5 }))).toEqual({ ok: true, value: emptyState() });
  });

  it('migrates a version-1 file', () => {
    const v1 = {
      version: 1,
      savedAt: '2025-01-01T00:00:00.000Z',
      state: { a: example.frames[0], b: example.frames[1], tolerance: 30, residualUnit: 'µm', excluded: ['8'], decimals: 2 },
    };
    expect(readSession(file(v1))).toEqual({
      ok: true,
      savedAt: '2025-01-01T00:00:00.000Z',
      value: { ...emptyState(), frames: example.frames, tolerance: { text: '30', unit: 'µm' }, excluded: ['8'], decimals: 2 },
    });
  });

  it('a version-2 file with v1 fields is refused, not migrated', () => {
    const r = readSession(file({ version: 2, state: { a: { text: '' } } }));
    expect(r).toEqual({ ok: false, error: { code: 'state_unknown_field', details: { field: 'a' } } });
  });

  it('stateOfVersion checks as readSession does', () => {
    expect(stateOfVersion(undefined, 2)).toEqual({ ok: false, error: { code: 'session_no_state', details: {} } });
    expect(stateOfVersion({ a: { name: 'x', text: '' } }, 1)).toEqual({ ok: true, value: { ...emptyState(), frames: [{ name: 'x', text: '', uncertainty: emptyUncertainty() }, { name: '', text: '', uncertainty: emptyUncertainty() }] } });
  });
});

describe('readSession refuses', () => {
  it.each<[string, string, string, Record<string, unknown>?]>([
    ['text that is not JSON', 'not json', 'session_not_json'],
    ['a truncated file', toSession(example).slice(0, 200), 'session_not_json'],
    ['a CSV file', 'id,x,y,z\n1,2,3,4\n', 'session_not_json'],
    ['an empty file', '', 'session_empty'],
    ['white space only', ' \n\t\r\n ', 'session_empty'],
    ['JSON null', 'null', 'session_format'],
    ['a JSON number', '5', 'session_format'],
    ['a JSON string', '"procrustes-calculator-session"', 'session_format'],
    ['a JSON list', '[{"format":"procrustes-calculator-session"}]', 'session_format'],
    ['another format', '{"format":"other","version":2,"state":{}}', 'session_format'],
    ['no format', '{"version":2,"state":{}}', 'session_format'],
    ['a result export', JSON.stringify({ schema: 'procrustes-result', version: 1 }), 'session_format'],
    ['no version', file({ state: {} }), 'session_format'],
    ['version as text', file({ version: '2', state: {} }), 'session_format'],
    ['version 0', file({ version: 0, state: {} }), 'session_format'],
    ['version 1.5', file({ version: 1.5, state: {} }), 'session_format'],
    ['a newer version', file({ version: 3, state: {} }), 'session_version', { version: 3, supported: 2 }],
    ['a much newer version', file({ version: 99, state: {} }), 'session_version', { version: 99, supported: 2 }],
    ['no state', file({ version: 2 }), 'session_no_state'],
    ['no state in v1', file({ version: 1 }), 'session_no_state'],
    ['state a string', file({ version: 2, state: 'hello' }), 'state_field', { field: 'state', expected: 'an object' }],
    ['state null', file({ version: 2, state: null }), 'state_field', { field: 'state', expected: 'an object' }],
    ['state a list', file({ version: 1, state: [] }), 'state_field', { field: 'state', expected: 'an object' }],
    ['a bad field', file({ version: 2, state: { decimals: 12 } }), 'state_field', { field: 'decimals', expected: 'an integer from 0 to 8' }],
    ['a mistyped frame text', file({ version: 2, state: { frames: [{}, { text: 1 }] } }), 'state_field', { field: 'frames[1].text', expected: 'text' }],
    ['a bad unit in v1', file({ version: 1, state: { inputUnit: 'furlong' } }), 'state_field', { field: 'inputUnit', expected: 'mm, m, in, ft' }],
    ['an unknown field', file({ version: 2, state: { theme: 'dark' } }), 'state_unknown_field', { field: 'theme' }],
    ['a prototype name', '{"format":"procrustes-calculator-session","version":2,"state":{"__proto__":{"decimals":3}}}', 'state_unknown_field', { field: '__proto__' }],
  ])('%s', (_what, text, code, details = {}) => {
    expect(readSession(text)).toEqual({ ok: false, error: { code, details } });
  });

  it('every refusal code has an English message', async () => {
    const { en } = await import('../src/i18n/en');
    for (const code of ['session_not_json', 'session_empty', 'session_format', 'session_version', 'session_no_state', 'state_field', 'state_unknown_field']) {
      expect(en[`error.${code}` as keyof typeof en], code).toBeTruthy();
    }
  });
});
