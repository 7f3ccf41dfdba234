// Share fragments: round trips, the size limit, and garbage in.
import { describe, expect, it } from 'vitest';
import { exampleState } from '../src/app/example';
import { emptyState, type AppState } from '../src/app/state';
import { decodeShare, encodeShare, SHARE_LIMIT } from '../src/share';

const b64url = (text: string) => Buffer.from(text, 'utf8').toString('base64url');

describe('encodeShare / decodeShare', () => {
  it('round-trips the example state, and a leading # is accepted', () => {
    const s = exampleState();
    const f = encodeShare(s);
    expect(f).toMatch(/^s1\.[A-Za-z0-9_-]+$/);
    expect(decodeShare(f!)).toEqual(s);
    expect(decodeShare(`#${f}`)).toEqual(s);
  });

  it('keeps user text exactly, including non-ASCII names and odd characters', () => {
    const s: AppState = {
      ...emptyState(),
      a: { name: '基准 <b>&"\'', text: 'P1;1,5;2;3\nP2;4;5;6\n' },
      b: { name: '站 2 🛰', text: '' },
      model: 'fixed_scale',
      fixedScale: '12.5',
      excluded: ['P2'],
      sort: { column: 'd', descending: true },
    };
    expect(decodeShare(encodeShare(s)!)).toEqual(s);
  });

  it('stores only what differs from the defaults', () => {
    expect(encodeShare(emptyState())).toBe(`s1.${b64url('{}')}`);
    expect(encodeShare({ ...emptyState(), decimals: 3 })).toBe(`s1.${b64url('{"decimals":3}')}`);
    expect(decodeShare(`s1.${b64url('{}')}`)).toEqual(emptyState());
  });

  it('returns null when the inputs are too large for a link', () => {
    const row = (i: number) => `P${i},${1000 + i}.1234,${2000 + i}.5678,${300 + i}.9012`;
    const text = Array.from({ length: 400 }, (_, i) => row(i)).join('\n');
    expect(encodeShare({ ...emptyState(), a: { name: '', text }, b: { name: '', text } })).toBeNull();
    const small = encodeShare({ ...emptyState(), a: { name: '', text: text.slice(0, 2000) } });
    expect(small!.length).toBeLessThanOrEqual(SHARE_LIMIT);
  });

  it('sanitises values as a session file is sanitised', () => {
    const s = decodeShare(`s1.${b64url('{"model":"bogus","decimals":99,"tolerance":-3,"a":{"name":7,"text":"1,2,3"}}')}`);
    expect(s).toEqual({ ...emptyState(), decimals: 8, tolerance: 0, a: { name: '', text: '1,2,3' } });
  });

  it.each([
    ['empty', ''],
    ['no prefix', b64url('{}')],
    ['other version', `s2.${b64url('{}')}`],
    ['not base64url', 's1.e30=='],
    ['bad base64 length', 's1.e'],
    ['not JSON', `s1.${b64url('{a:1}')}`],
    ['not UTF-8', `s1.${Buffer.from([0x7b, 0xff, 0x7d]).toString('base64url')}`],
    ['an array', `s1.${b64url('[1,2]')}`],
    ['a number', `s1.${b64url('5')}`],
    ['null', `s1.${b64url('null')}`],
    ['unknown fields', `s1.${b64url('{"format":"x","a":{"text":"1,2,3"}}')}`],
    ['too long', `s1.${'A'.repeat(SHARE_LIMIT)}`],
  ])('rejects %s', (_what, fragment) => {
    expect(decodeShare(fragment)).toBeNull();
  });
});
