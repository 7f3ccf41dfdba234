// CSV export cells: formula injection neutralised (OWASP), RFC 4180 quoting, and point lists that
// parsePoints reads back exactly.
import { describe, expect, it } from 'vitest';
import paper from '../src/example/wang2014.json';
import { csvCell, csvRow, pointsCsv } from '../src/lib/csv';
import { parsePoints } from '../src/lib/parse';

describe('csvCell', () => {
  it.each([
    ['=1+1', "'=1+1"],
    ['+1+1', "'+1+1"],
    ['-1+1', "'-1+1"],
    ['@SUM(1)', "'@SUM(1)"],
    ['=HYPERLINK("http://x","y")', `"'=HYPERLINK(""http://x"",""y"")"`],
    ['\t=1', `"'\t=1"`],
    ['\r=1', `"'\r=1"`],
    [' =1', "' =1"],
    ['  @x', "'  @x"],
    ["'=1", "''=1"],
  ])('neutralises the formula %j', (text, cell) => {
    expect(csvCell(text)).toBe(cell);
  });

  it.each(['-1.5', '+2', '-0', '1e-7', '-.5', 'P1', "'abc", 'a=b', 'TP-3'])('leaves %j as it is', (text) => {
    expect(csvCell(text)).toBe(text);
  });

  it.each([
    ['a,b', '"a,b"'],
    ['say "hi"', '"say ""hi"""'],
    ['two\nlines', '"two\nlines"'],
    ['P;1', '"P;1"'],
    ['#1', '"#1"'],
    [' P1', '" P1"'],
  ])('quotes %j as RFC 4180 needs', (text, cell) => {
    expect(csvCell(text)).toBe(cell);
  });

  it('writes numbers in full and keeps the sign of zero', () => {
    expect(csvRow(['P1', 0.1 + 0.2, -0, 1e21])).toBe('P1,0.30000000000000004,-0,1e+21');
  });
});

describe('pointsCsv', () => {
  const hostile = ['=1+1', '+1+1', '-1+1', '@SUM(1)', '=HYPERLINK("x")', "'=1", "''+2", '#1', 'a,b', 'P;1', 'P\t1', 'say "hi"', '-1.5', 'Å1', '点1'];

  it('round-trips hostile IDs and exact coordinates through parsePoints', () => {
    const points = hostile.map((id, i) => ({ id, xyz: [0.1 + i / 3, -0, -(1e-300 * i)] as [number, number, number] }));
    const back = parsePoints(pointsCsv(points));
    expect(back.ids).toEqual(hostile);
    expect(back.count).toBe(points.length);
    points.forEach((p, i) => p.xyz.forEach((v, k) => expect(Object.is(back.xyz[3 * i + k], v)).toBe(true)));
  });

  it('writes no cell a spreadsheet would run', () => {
    const text = pointsCsv(hostile.map((id) => ({ id, xyz: [1, 2, 3] })));
    const cells = text.split('\r\n').slice(1, -1).map((line) => line.slice(0, line.lastIndexOf(',', line.lastIndexOf(',', line.lastIndexOf(',') - 1) - 1)));
    for (const cell of cells) expect(cell === '-1.5' || !/^"?\s*[=+\-@\t\r]/.test(cell), cell).toBe(true);
  });

  it('writes the paper table with a header, CRLF and fixed decimals on request', () => {
    const text = pointsCsv(paper.a.slice(0, 2).map((xyz, i) => ({ id: paper.ids[i], xyz: xyz as [number, number, number] })), 2);
    expect(text).toBe(`id,x,y,z\r\n${paper.ids[0]},${paper.a[0].map((v) => v.toFixed(2)).join(',')}\r\n${paper.ids[1]},${paper.a[1].map((v) => v.toFixed(2)).join(',')}\r\n`);
  });
});
