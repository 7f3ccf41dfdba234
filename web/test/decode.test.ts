// Opened files: the encodings point lists come in, and the wrong files users pick.
import { describe, expect, it } from 'vitest';
import { decodeFile } from '../src/lib/decode';
import { parsePoints } from '../src/lib/parse';
import { failure } from './helpers';

const TEXT = 'Pt,X,Y,Z\nÅ1,1.5,2,3\n点2,4,5,6\n';

function utf16(text: string, bigEndian: boolean, bom: boolean): Uint8Array {
  const out = new Uint8Array(2 * text.length + (bom ? 2 : 0));
  const view = new DataView(out.buffer);
  if (bom) view.setUint16(0, 0xfeff, !bigEndian);
  for (let i = 0; i < text.length; i++) view.setUint16(2 * i + (bom ? 2 : 0), text.charCodeAt(i), !bigEndian);
  return out;
}

const bytes = (...b: number[]) => Uint8Array.from(b);
const utf8 = (text: string) => new TextEncoder().encode(text);

describe('decodeFile', () => {
  it.each([
    ['UTF-8', utf8(TEXT)],
    ['UTF-8 with a BOM', Uint8Array.from([0xef, 0xbb, 0xbf, ...utf8(TEXT)])],
    ['UTF-16 LE with a BOM', utf16(TEXT, false, true)],
    ['UTF-16 BE with a BOM', utf16(TEXT, true, true)],
    ['UTF-16 LE without a BOM', utf16(TEXT, false, false)],
    ['UTF-16 BE without a BOM', utf16(TEXT, true, false)],
  ])('reads %s', (_, data) => {
    expect(decodeFile(data)).toBe(TEXT);
    expect(parsePoints(decodeFile(data)).ids).toEqual(['Å1', '点2']);
  });

  it('reads an empty file as empty text', () => {
    expect(decodeFile(new Uint8Array(0))).toBe('');
  });

  it.each([
    ['PNG', bytes(0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 13)],
    ['PDF', utf8('%PDF-1.7\n%âãÏÓ\n')],
    ['ZIP (.xlsx, .docx)', bytes(0x50, 0x4b, 0x03, 0x04, 20, 0, 6, 0)],
    ['OLE (.xls, .doc)', bytes(0xd0, 0xcf, 0x11, 0xe0, 0xa1, 0xb1, 0x1a, 0xe1)],
    ['JPEG', bytes(0xff, 0xd8, 0xff, 0xe0, 0, 16)],
    ['gzip', bytes(0x1f, 0x8b, 8, 0)],
  ])('names a %s file', (format, data) => {
    const e = failure(() => decodeFile(data));
    expect(e).toMatchObject({ code: 'binary_file', details: { format } });
    expect(e.message).toBe(`the file is in ${format} format, not a point list; export the points as CSV or text`);
  });

  it('does not take a point list starting with BM for a bitmap', () => {
    expect(decodeFile(utf8('BM1 1 2 3\nBM2 4 5 6'))).toBe('BM1 1 2 3\nBM2 4 5 6');
  });

  it('refuses other NUL-heavy data', () => {
    const data = Uint8Array.from({ length: 256 }, (_, i) => (i % 3 === 0 ? 0 : i));
    expect(failure(() => decodeFile(data))).toMatchObject({ code: 'binary_data', details: { offset: 0 } });
  });

  it('leaves a few NULs of padding to the parser, which names them', () => {
    const lines = Array.from({ length: 30 }, (_, i) => `P${i},1,2,3`).join('\n');
    const text = decodeFile(Uint8Array.from([...utf8(`id,x,y,z\n${lines}`), 0, 0]));
    expect(text.endsWith('3\0\0')).toBe(true);
    expect(() => parsePoints(text)).toThrowError(/^line 31, column 4: .* contains U\+0000 NULL/);
  });

  it('refuses UTF-32', () => {
    expect(failure(() => decodeFile(bytes(0xff, 0xfe, 0, 0, 0x31, 0, 0, 0)))).toMatchObject({ code: 'unsupported_encoding', details: { encoding: 'UTF-32' } });
  });

  it('names the line of a byte that is not UTF-8 (a GBK or Windows-1252 file)', () => {
    const data = Uint8Array.from([...utf8('id,x,y,z\nP1,1,2,3\n'), 0xb5, 0xe3, ...utf8('2,4,5,6\n')]);
    const e = failure(() => decodeFile(data));
    expect(e).toMatchObject({ code: 'not_utf8', details: { line: 3, byte: 'B5' } });
    expect(e.message).toMatch(/^line 3 is not valid UTF-8 \(byte 0xB5\)/);
  });

  it('refuses UTF-16 with an odd byte count or a lone surrogate', () => {
    expect(failure(() => decodeFile(utf16(TEXT, false, false).subarray(1)))).toMatchObject({ code: 'bad_encoding' });
    expect(failure(() => decodeFile(bytes(0xff, 0xfe, 0x00, 0xd8, 0x31, 0)))).toMatchObject({ code: 'bad_encoding', details: { encoding: 'UTF-16LE' } });
  });
});
