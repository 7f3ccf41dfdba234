// Opened files to text. Point lists arrive as UTF-8 (with or without a BOM) or, from Windows
// tools, UTF-16; a wrong file (a screenshot, a PDF report, an .xlsx workbook) is named rather than
// read as one garbled field per line.
import { ProcrustesError } from './errors';

/** Signatures of files users pick by mistake, named as the message (in any language) shows them. */
const SIGNATURES: [string, number[]][] = [
  ['PNG', [0x89, 0x50, 0x4e, 0x47]],
  ['PDF', [0x25, 0x50, 0x44, 0x46]],
  ['ZIP (.xlsx, .docx)', [0x50, 0x4b, 0x03, 0x04]],
  ['ZIP (.xlsx, .docx)', [0x50, 0x4b, 0x05, 0x06]],
  ['OLE (.xls, .doc)', [0xd0, 0xcf, 0x11, 0xe0]],
  ['JPEG', [0xff, 0xd8, 0xff]],
  ['GIF', [0x47, 0x49, 0x46, 0x38]],
  ['gzip', [0x1f, 0x8b]],
  ['7z', [0x37, 0x7a, 0xbc, 0xaf]],
  ['BMP', [0x42, 0x4d]],
];

function signature(bytes: Uint8Array): string | null {
  for (const [format, magic] of SIGNATURES) {
    // A BMP's "BM" could start a text file (a point named BM1): only a real BMP header counts.
    if (format === 'BMP' && (bytes.length < 14 || bytes[6] !== 0 || bytes[7] !== 0)) continue;
    if (magic.every((b, i) => bytes[i] === b)) return format;
  }
  return null;
}

/** Bytes sampled for the NUL pattern. */
const SAMPLE = 4096;

function nulPattern(bytes: Uint8Array): 'utf-16le' | 'utf-16be' | 'binary' | null {
  const n = Math.min(bytes.length, SAMPLE);
  let even = 0;
  let odd = 0;
  for (let i = 0; i < n; i++) {
    if (bytes[i] === 0) {
      if (i % 2 === 0) even++;
      else odd++;
    }
  }
  // A few NULs (padding some exporters leave at the end) are left to the field that holds them.
  if (even + odd < Math.max(1, 0.01 * n)) return null;
  const half = n / 2;
  // ASCII in UTF-16 has a NUL in (nearly) every other byte and none in between; a point list is
  // mostly ASCII digits even with a Chinese header.
  if (odd >= 0.7 * half && even <= 0.02 * half) return 'utf-16le';
  if (even >= 0.7 * half && odd <= 0.02 * half) return 'utf-16be';
  return 'binary';
}

function decode(encoding: string, bytes: Uint8Array): string {
  try {
    return new TextDecoder(encoding, { fatal: true, ignoreBOM: true }).decode(bytes);
  } catch {
    throw badText(encoding, bytes);
  }
}

/** The first byte that is not valid in the encoding, with its line, for the message. */
function badText(encoding: string, bytes: Uint8Array): ProcrustesError {
  if (encoding !== 'utf-8') return new ProcrustesError('bad_encoding', { encoding: encoding.toUpperCase() });
  // Decode line by line (a line never starts inside a UTF-8 sequence) to find the first bad one.
  let line = 1;
  let start = 0;
  const strict = new TextDecoder('utf-8', { fatal: true });
  for (let i = 0; i <= bytes.length; i++) {
    if (i === bytes.length || bytes[i] === 0x0a) {
      try {
        strict.decode(bytes.subarray(start, i));
      } catch {
        const bad = bytes.subarray(start, i).findIndex((b) => b >= 0x80);
        const byte = bytes[start + Math.max(0, bad)].toString(16).toUpperCase().padStart(2, '0');
        return new ProcrustesError('not_utf8', { line, byte });
      }
      line++;
      start = i + 1;
    }
  }
  return new ProcrustesError('bad_encoding', { encoding: 'UTF-8' });
}

/**
 * The text of an opened file: UTF-8 with or without a BOM, UTF-16 LE or BE with a BOM, or
 * UTF-16 without one when every other byte of ASCII text is NUL. The BOM is dropped.
 * @throws ProcrustesError `binary_file` (a PNG, PDF, ZIP/xlsx, ... named by `format`),
 * `binary_data` (other NUL-heavy bytes), `not_utf8` (with the line and byte), `bad_encoding`
 * (invalid UTF-16), `unsupported_encoding` (UTF-32).
 */
export function decodeFile(bytes: Uint8Array): string {
  const [b0, b1, b2, b3] = bytes;
  if (b0 === 0xef && b1 === 0xbb && b2 === 0xbf) return decode('utf-8', bytes.subarray(3));
  if ((b0 === 0xff && b1 === 0xfe && b2 === 0 && b3 === 0) || (b0 === 0 && b1 === 0 && b2 === 0xfe && b3 === 0xff)) {
    throw new ProcrustesError('unsupported_encoding', { encoding: 'UTF-32' });
  }
  if (b0 === 0xff && b1 === 0xfe) return decode('utf-16le', bytes.subarray(2));
  if (b0 === 0xfe && b1 === 0xff) return decode('utf-16be', bytes.subarray(2));
  const format = signature(bytes);
  if (format !== null) throw new ProcrustesError('binary_file', { format });
  const pattern = nulPattern(bytes);
  if (pattern === 'binary') throw new ProcrustesError('binary_data', { offset: bytes.indexOf(0) });
  if (pattern !== null) {
    // An odd byte count cannot be UTF-16; refuse it rather than drop the last byte.
    if (bytes.length % 2 !== 0) throw new ProcrustesError('bad_encoding', { encoding: pattern.toUpperCase() });
    return decode(pattern, bytes);
  }
  return decode('utf-8', bytes);
}

/** Text signatures of binary files read as text (the bytes above 0x7F may have become U+FFFD). */
const TEXT_SIGNATURES: [string, RegExp][] = [
  ['PNG', /^[\u0089\uFFFD]PNG\r\n/],
  ['PDF', /^%PDF-/],
  ['ZIP (.xlsx, .docx)', /^PK\u0003\u0004/],
];

/**
 * Refuses pasted or already decoded text that is a binary file or UTF-16 read as UTF-8 (NUL
 * characters throughout), which would otherwise give "1 field" on every line.
 * @throws ProcrustesError `binary_file` or `nul_text` (with the first NUL's line).
 */
export function checkText(text: string): void {
  for (const [format, re] of TEXT_SIGNATURES) if (re.test(text)) throw new ProcrustesError('binary_file', { format });
  const nul = text.indexOf('\0');
  if (nul < 0) return;
  // A stray NUL is left to the field that holds it, which names it; many mean the wrong decoding.
  let count = 0;
  for (let i = nul; i >= 0; i = text.indexOf('\0', i + 1)) count++;
  if (count < Math.max(2, text.length / 8)) return;
  const line = (text.slice(0, nul).match(/\r\n|\r|\n/g)?.length ?? 0) + 1;
  throw new ProcrustesError('nul_text', { line });
}
