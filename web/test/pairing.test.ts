// Pairing two parsed lists into common points.
import { describe, expect, it } from 'vitest';
import paper from '../src/example/wang2014.json';
import { ProcrustesError } from '../src/lib/errors';
import { pack, unpack } from '../src/lib/packed';
import { coordinates, pairPoints, type Pairing } from '../src/lib/pairing';
import { parsePoints } from '../src/lib/parse';

/** A list with the given IDs (or none) and x = 1, 2, 3, ... */
function list(ids: (string | null)[]) {
  return parsePoints(ids.map((id, i) => `${id ?? ''} ${i + 1} 0 0`).join('\n'));
}

const none = (n: number) => Array<null>(n).fill(null);

/** The common points as (id, a, b) triples, the B-only points as (id, b): the columns read row by row. */
const pairsOf = (p: Pairing) => unpack(p.ids).map((id, i) => ({ id, a: p.a[i], b: p.b[i] }));
const onlyBOf = (p: Pairing) => unpack(p.onlyB.ids).map((id, i) => ({ id, b: p.onlyB.b[i] }));
const u32 = (...v: number[]) => Uint32Array.from(v);

describe('pairing by ID', () => {
  it('pairs in any order, in the order of A, and lists the unmatched points', () => {
    expect(pairPoints(list(['1', '2', '3', '4']), list(['3', '1', '5']))).toEqual({
      byId: true,
      count: 2,
      ids: pack(['1', '3']),
      a: u32(0, 2),
      b: u32(1, 0),
      onlyA: pack(['2', '4']),
      onlyB: { ids: pack(['5']), b: u32(2) },
    });
  });

  it('compares IDs case-sensitively', () => {
    const p = pairPoints(list(['p1', 'P2']), list(['P1', 'P2']));
    expect(pairsOf(p)).toEqual([{ id: 'P2', a: 1, b: 1 }]);
    expect(p.count).toBe(1);
    expect(unpack(p.onlyA)).toEqual(['p1']);
    expect(onlyBOf(p)).toEqual([{ id: 'P1', b: 0 }]);
  });

  it('rejects lists without a common ID and says when only the case differs', () => {
    let err: unknown;
    try {
      pairPoints(list(['p1', 'p2', 'q']), list(['P1', 'P2']));
    } catch (e) {
      err = e;
    }
    expect(err).toBeInstanceOf(ProcrustesError);
    const e = err as ProcrustesError;
    expect(e.code).toBe('no_common_points');
    expect(e.details).toEqual({ countA: 3, countB: 2, ignoringCase: 2 });
    expect(e.message).toBe('no point ID occurs in both lists (3 in A, 2 in B; 2 would match ignoring case)');
    expect(() => pairPoints(list(['a']), list(['b']))).toThrowError(/^no point ID occurs in both lists \(1 in A, 1 in B; 0 would match/);
  });

  it('pairs IDs typed precomposed and decomposed (NFC at parse)', () => {
    const pa = parsePoints('\u00C51,1,2,3\nB\u0327,4,5,6');
    const pb = parsePoints('A\u030A1,1,2,3\n\u1E08,4,5,6');
    expect(unpack(pairPoints(pa, pb).ids)).toEqual(['\u00C51']);
    expect(unpack(pairPoints(pa, pb).onlyA)).toEqual(['B\u0327']);
  });
});

describe('pairing by order', () => {
  it('pairs row by row when neither list has IDs; extra A rows are unmatched', () => {
    expect(pairPoints(list(none(3)), list(none(2)))).toEqual({
      byId: false,
      count: 2,
      ids: pack(['1', '2']),
      a: u32(0, 1),
      b: u32(0, 1),
      onlyA: pack(['3']),
      onlyB: { ids: pack([]), b: u32() },
    });
  });

  it('keeps extra B rows as other points, by row number', () => {
    const p = pairPoints(list(none(1)), list(none(3)));
    expect(pairsOf(p)).toEqual([{ id: '1', a: 0, b: 0 }]);
    expect(unpack(p.onlyA)).toEqual([]);
    expect(onlyBOf(p)).toEqual([
      { id: '2', b: 1 },
      { id: '3', b: 2 },
    ]);
  });

  it('pairs by order when only one list has IDs', () => {
    for (const [a, b] of [
      [list(['P2', 'P1']), list(none(2))],
      [list(none(2)), list(['P2', 'P1'])],
    ]) {
      const p = pairPoints(a, b);
      expect(p.byId).toBe(false);
      expect(p.count).toBe(2);
      expect(pairsOf(p)).toEqual([
        { id: '1', a: 0, b: 0 },
        { id: '2', a: 1, b: 1 },
      ]);
    }
  });
});

describe('coordinates', () => {
  it('flattens the chosen points in the order given', () => {
    const l = parsePoints('P1 1 2 3\nP2 4 5 6\nP3 7 8 9');
    expect(coordinates(l, [2, 0])).toEqual(Float64Array.from([7, 8, 9, 1, 2, 3]));
    expect(coordinates(l, [])).toEqual(new Float64Array(0));
  });

  it('gives the paper tables back for the pairs, with B shuffled', () => {
    const text = (pts: number[][], order: number[]) =>
      order.map((i) => `${paper.ids[i]},${pts[i].join(',')}`).join('\n');
    const a = parsePoints(text(paper.a, [0, 1, 2, 3, 4, 5, 6, 7, 8]));
    const b = parsePoints(text(paper.b, [8, 3, 0, 5, 1, 7, 2, 6, 4]));
    const p = pairPoints(a, b);
    expect(unpack(p.ids)).toEqual(paper.ids);
    expect(coordinates(a, p.a)).toEqual(Float64Array.from(paper.a.flat()));
    expect(coordinates(b, p.b)).toEqual(Float64Array.from(paper.b.flat()));
  });
});
