// Property-based fuzzing of the readers: whatever the input, the only exception is a
// ProcrustesError with a filled catalogue message, and a point list written by pointsCsv reads
// back with the same IDs and bit-identical coordinates.
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { parseBars } from '../src/lib/bars';
import { pointsCsv } from '../src/lib/csv';
import { decodeFile } from '../src/lib/decode';
import { ProcrustesError } from '../src/lib/errors';
import { hasKey, warningMessage } from '../src/lib/messages';
import { packedAt, packedCount } from '../src/lib/packed';
import { pairPoints } from '../src/lib/pairing';
import { parseNumber, parsePoints, type ParsedList } from '../src/lib/parse';

const RUNS = 1000;
const SEED = 20_140_601;
const settings = { numRuns: RUNS, seed: SEED };

/** No template syntax left: `{name}` or `{n, plural, ...}`. */
const UNFILLED = /\{\w+(?:, plural,[^}]*)?\}/;

function checkError(e: unknown): ProcrustesError {
  if (!(e instanceof ProcrustesError)) throw e;
  expect(hasKey(`error.${e.code}`), `error.${e.code} is in the catalogue`).toBe(true);
  expect(e.message).not.toMatch(UNFILLED);
  expect(e.message).not.toMatch(/^unexpected error/);
  expect(e.message.length).toBeLessThan(600);
  return e;
}

/** Runs f; a ProcrustesError is checked and gives null, anything else escapes. */
function attempt<T>(f: () => T): T | null {
  try {
    return f();
  } catch (e) {
    checkError(e);
    return null;
  }
}

function checkNotes(list: ParsedList): void {
  for (const n of list.notes) {
    expect(hasKey(`warning.${n.code}`)).toBe(true);
    expect(warningMessage(n.code, n.details)).not.toMatch(UNFILLED);
  }
}

// Pieces point lists are made of, and the characters that break readers.
const HOSTILE = ['=', '+', '-', '@', '\t', '\r', "'", '"', ',', ';', '#', ' ', '\u00A0', '\u200B', '\uFEFF', '\0', 'Å', 'A\u030A', '点', '😀', '\uD800', '１', '.', 'e', 'E', '\u2212', 'x', 'P', '0', '9'];
const piece = fc.oneof(
  fc.constantFrom(...HOSTILE),
  fc.double({ noNaN: true }).map(String),
  fc.integer({ min: -5000, max: 5000 }).map(String),
  fc.constantFrom('3,260.8706', '1 234.5', '1,5', '1e309', '0x1F', '---', 'NaN', 'id', 'X [mm]', '"P 1"', 'bar1-a', 'bar1-b', '\n', '\r\n'),
  fc.string({ unit: 'binary', maxLength: 4 }),
);
const line = fc.array(piece, { maxLength: 8 }).chain((parts) =>
  fc.constantFrom(',', ';', '\t', ' ', '').map((sep) => parts.join(sep)),
);
const listText = fc.oneof(
  { weight: 3, arbitrary: fc.array(line, { maxLength: 8 }).map((ls) => ls.join('\n')) },
  { weight: 1, arbitrary: fc.string({ unit: 'binary', maxLength: 200 }) },
);

/** IDs of hostile characters, and lists of them as a simple CSV writer (quoting every ID) gives. */
const id = fc.array(fc.oneof(fc.constantFrom(...HOSTILE.filter((c) => c !== '\r')), fc.string({ unit: 'binary', minLength: 1, maxLength: 2 })), { minLength: 1, maxLength: 6 }).map((cs) => cs.join('').replace(/[\r\n]/g, ''));
const coordinate = fc.double({ noNaN: true, noDefaultInfinity: true });
const points = fc.uniqueArray(fc.record({ id, xyz: fc.tuple(coordinate, coordinate, coordinate) }), { minLength: 1, maxLength: 12, selector: (p) => p.id });
const quoted = (s: string) => `"${s.replace(/"/g, '""')}"`;
const writtenList = points.map((ps) => ps.map((p) => [quoted(p.id), ...p.xyz.map(String)].join(',')).join('\n'));

describe('fuzzing the readers', { timeout: 30_000 }, () => {
  it('parsePoints throws nothing but ProcrustesError, with filled messages', () => {
    fc.assert(
      fc.property(listText, (text) => {
        const list = attempt(() => parsePoints(text));
        if (list === null) return;
        checkNotes(list);
        expect(list.xyz).toHaveLength(3 * list.count);
        expect(list.xyz.every(Number.isFinite)).toBe(true);
      }),
      settings,
    );
  });

  it('parseBars throws nothing but ProcrustesError, with filled messages', () => {
    fc.assert(
      fc.property(listText, (text) => {
        const bars = attempt(() => parseBars(text));
        for (const b of bars ?? []) expect([...b.end1, ...b.end2].every(Number.isFinite)).toBe(true);
      }),
      settings,
    );
  });

  it('parseNumber gives a finite number or a value_* error without a location', () => {
    const numberish = fc.array(fc.oneof(fc.constantFrom(...HOSTILE, '1', '5', ',', '.', ' ', '0x'), fc.string({ unit: 'binary', maxLength: 2 })), { maxLength: 10 }).map((cs) => cs.join(''));
    fc.assert(
      fc.property(fc.oneof(numberish, fc.string({ unit: 'binary' })), (text) => {
        try {
          expect(Number.isFinite(parseNumber(text))).toBe(true);
        } catch (e) {
          const err = checkError(e);
          expect(err.code).toMatch(/^value_/);
          expect(err.details).not.toHaveProperty('line');
        }
      }),
      settings,
    );
  });

  it('parseNumber reads back every double as written by String()', () => {
    fc.assert(
      fc.property(coordinate, (v) => {
        expect(Object.is(parseNumber(String(v)), Object.is(v, -0) ? 0 : v)).toBe(true);
      }),
      settings,
    );
  });

  it('decodeFile gives text or a ProcrustesError for any bytes', () => {
    const bytes = fc.oneof(
      fc.uint8Array({ maxLength: 300 }),
      fc.string({ unit: 'binary', maxLength: 100 }).map((s) => new Uint8Array(Buffer.from(s, 'utf16le'))),
      fc.tuple(fc.constantFrom([0x89, 0x50, 0x4e, 0x47], [0xff, 0xfe], [0xfe, 0xff], [0xef, 0xbb, 0xbf], [0x25, 0x50, 0x44, 0x46]), fc.uint8Array({ maxLength: 60 })).map(([h, t]) => Uint8Array.from([...h, ...t])),
    );
    fc.assert(
      fc.property(bytes, (b) => {
        const text = attempt(() => decodeFile(b));
        if (text !== null) attempt(() => parsePoints(text));
      }),
      settings,
    );
  });

  it('decodeFile reads back any text saved as UTF-8 or as UTF-16 with a BOM', () => {
    fc.assert(
      fc.property(fc.string({ unit: 'binary', maxLength: 100 }), (s) => {
        // FF FE 00 00 is the UTF-32 BOM: UTF-16 text cannot start with U+0000 and be told apart.
        if (!s.startsWith('\0')) expect(decodeFile(new Uint8Array(Buffer.from(`\uFEFF${s}`, 'utf16le')))).toBe(s);
        expect(decodeFile(Uint8Array.from([0xef, 0xbb, 0xbf, ...Buffer.from(s, 'utf8')]))).toBe(s);
      }),
      settings,
    );
  });

  it('pairPoints pairs equal IDs only (or rows in order), or says no ID is shared', () => {
    fc.assert(
      fc.property(writtenList, writtenList, (ta, tb) => {
        const a = attempt(() => parsePoints(ta));
        const b = attempt(() => parsePoints(tb));
        if (a === null || b === null) return;
        const pairing = attempt(() => pairPoints(a, b));
        if (pairing === null) return;
        expect(pairing.byId).toBe(a.hasIds && b.hasIds);
        for (let k = 0; k < pairing.count; k++) {
          const pid = packedAt(pairing.ids, k);
          if (pairing.byId) {
            expect(a.ids?.[pairing.a[k]]).toBe(pid);
            expect(b.ids?.[pairing.b[k]]).toBe(pid);
          } else {
            expect([pairing.a[k], pairing.b[k]]).toEqual([Number(pid) - 1, Number(pid) - 1]);
          }
        }
        expect(pairing.count + packedCount(pairing.onlyA)).toBe(a.count);
        expect(pairing.count + packedCount(pairing.onlyB.ids)).toBe(b.count);
      }),
      settings,
    );
  });

  it('parse → pointsCsv → parse keeps the IDs and the coordinates bit for bit', () => {
    fc.assert(
      fc.property(writtenList, fc.boolean(), (text, crlf) => {
        const first = attempt(() => parsePoints(crlf ? text.replace(/\n/g, '\r\n') : text));
        if (first === null || !first.hasIds) return;
        const written = (first.ids as string[]).map((id, i) => ({ id, xyz: [...first.xyz.subarray(3 * i, 3 * i + 3)] as [number, number, number] }));
        const again = parsePoints(pointsCsv(written));
        expect(again.ids).toEqual(written.map((p) => p.id));
        again.xyz.forEach((v, j) => expect(Object.is(v, written[Math.floor(j / 3)].xyz[j % 3])).toBe(true));
      }),
      settings,
    );
  });

  it('the round trip happens for most generated lists (the property is not vacuous)', () => {
    const samples = fc.sample(writtenList, { numRuns: 200, seed: SEED });
    const parsed = samples.filter((t) => attempt(() => parsePoints(t)) !== null).length;
    expect(parsed).toBeGreaterThan(100);
  });
});
