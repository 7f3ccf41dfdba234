// Scale-bar ends, in both layouts.
import { describe, expect, it } from 'vitest';
import { parseBars } from '../src/lib/bars';
import { ProcrustesError } from '../src/lib/errors';

/** The ProcrustesError that parseBars throws on text. */
function fails(text: string): ProcrustesError {
  try {
    parseBars(text);
  } catch (e) {
    expect(e).toBeInstanceOf(ProcrustesError);
    return e as ProcrustesError;
  }
  throw new Error('expected a ProcrustesError');
}

describe('one point per bar end', () => {
  it('groups the ends by stem and orders them a/1, b/2', () => {
    const text = [
      'id,x,y,z',
      'bar1-a,1,2,3',
      'bar1-b,4,5,6',
      'bar2_b,10,11,12',
      'bar2_a,7,8,9',
      '# the long one',
      'B3-2,16,17,18',
      'left.bar.A,19,20,21',
      'B3-1,13,14,15',
      'left.bar.B,22,23,24',
    ].join('\n');
    expect(parseBars(text)).toEqual([
      { id: 'bar1', end1: [1, 2, 3], end2: [4, 5, 6], lines: [2, 3], endIds: ['bar1-a', 'bar1-b'] },
      { id: 'bar2', end1: [7, 8, 9], end2: [10, 11, 12], lines: [5, 4], endIds: ['bar2_a', 'bar2_b'] },
      { id: 'B3', end1: [13, 14, 15], end2: [16, 17, 18], lines: [9, 7], endIds: ['B3-1', 'B3-2'] },
      { id: 'left.bar', end1: [19, 20, 21], end2: [22, 23, 24], lines: [8, 10], endIds: ['left.bar.A', 'left.bar.B'] },
    ]);
  });

  it('uses the point parser: decimal commas, digit groups, comments', () => {
    expect(parseBars('# bar\nbar1-a\t1 000,5\t0\t0\nbar1-b\t2 000,25\t0\t0')).toEqual([
      { id: 'bar1', end1: [1000.5, 0, 0], end2: [2000.25, 0, 0], lines: [2, 3], endIds: ['bar1-a', 'bar1-b'] },
    ]);
  });

  it('rejects a bar with one end', () => {
    const e = fails('bar1-a 1 2 3\nbar1-b 4 5 6\nbar2-b 7 8 9');
    expect(e.code).toBe('bar_incomplete');
    expect(e.details).toEqual({ bar: 'bar2', line: 3 });
    expect(e.message).toBe('line 3: bar "bar2" has only one end');
  });

  it('rejects a second end of the same kind', () => {
    const e = fails('bar1-a 1 2 3\nbar1-b 4 5 6\n\nbar1-1 7 8 9');
    expect(e.code).toBe('bar_ends');
    expect(e.details).toEqual({ bar: 'bar1', end: 1, line: 4, firstLine: 1 });
    expect(e.message).toBe('line 4: bar "bar1" already has this end, on line 1');
    expect(fails('bar1-b 1 2 3\nbar1-B 4 5 6').details).toEqual({ bar: 'bar1', end: 2, line: 2, firstLine: 1 });
  });

  it.each(['P7', 'bar1-c', 'bar1a', '-a'])('rejects %s as a bar end name', (id) => {
    const e = fails(`bar1-a 1 2 3\n${id} 4 5 6`);
    expect(e.code).toBe('bar_end_name');
    expect(e.details).toEqual({ line: 2, id });
    expect(e.message).toMatch(/^line 2: /);
  });

  it('needs IDs', () => {
    const e = fails('\n1 2 3\n4 5 6');
    expect(e.code).toBe('bar_ids');
    expect(e.details).toEqual({ line: 2 });
    expect(e.message).toMatch(/^line 2: bar ends need IDs/);
  });

  it('passes on the point parser errors', () => {
    expect(fails('bar1-a 1 2 3\nbar1-a 4 5 6').code).toBe('duplicate_id');
  });
});

describe('one row per bar', () => {
  it('names bars without an ID by row', () => {
    expect(parseBars('1 2 3 4 5 6\n\n7 8 9 10 11 12')).toEqual([
      { id: 'bar1', end1: [1, 2, 3], end2: [4, 5, 6], lines: [1, 1] },
      { id: 'bar2', end1: [7, 8, 9], end2: [10, 11, 12], lines: [3, 3] },
    ]);
  });

  it('reads a header and a leading ID column', () => {
    const text = 'bar;x1;y1;z1;x2;y2;z2\r\nlong;1,5;0;0;2 001,5;0;0\r\nshort;0;1;0;0;501;0';
    expect(parseBars(text)).toEqual([
      { id: 'long', end1: [1.5, 0, 0], end2: [2001.5, 0, 0], lines: [2, 2] },
      { id: 'short', end1: [0, 1, 0], end2: [0, 501, 0], lines: [3, 3] },
    ]);
  });

  it('names the line and column of a bad coordinate', () => {
    const e = fails('B1,1,2,3,4,5,6\nB2,1,2,3,4,5x,6');
    expect(e.code).toBe('not_a_number');
    expect(e.details).toEqual({ line: 2, column: 6, text: '5x' });
    expect(e.message).toBe('line 2, column 6: "5x" is not a number');
  });

  it('rejects rows of different lengths', () => {
    expect(fails('1 2 3 4 5 6\n1 2 3 4 5 6 7').details).toEqual({ line: 2, expected: 6, found: 7, firstLine: 1 });
  });

  it('rejects duplicate and missing bar IDs', () => {
    expect(fails('B1 1 2 3 4 5 6\nB1 1 2 3 4 5 6').details).toEqual({ id: 'B1', line: 2, column: 1, firstLine: 1 });
    expect(fails('B1;1;2;3;4;5;6\n;1;2;3;4;5;6').code).toBe('mixed_ids');
  });

  it.each(['', '# nothing', 'x1,y1,z1,x2,y2,z2'])('reports no data in %j', (text) => {
    expect(fails(text).code).toBe('empty');
  });
});
