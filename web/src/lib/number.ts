// The number grammar shared by point lists and form fields, and the diagnosis of text that is
// not a number: each common way of getting a number wrong has its own error code, so the
// message can say what to change.
import { ProcrustesError } from './errors';

// Digit groups as PDFs print them (`3 260.870 6`): single spaces between digits only, three
// digits to a group away from the decimal mark, so `5 2` (a misread decimal-comma list) fails.
const GROUP = '[ \\u00A0\\u2009\\u202F]';
const SIGN = '[+\\-\\u2212]';
const INT = `\\d{1,3}(?:${GROUP}\\d{3})+|\\d+`;
const FRAC = `(?:\\d{3}${GROUP})+\\d{1,3}|\\d+`;
const NUMBER = new RegExp(`^(${SIGN}?)(${INT})?(?:([.,])(${FRAC})?)?(?:[eE](${SIGN}?\\d+))?$`);

// The common case, a plain ASCII number with a decimal point or none, goes straight to Number().
const PLAIN = /^[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?$/;

/** A number as written: its value (±Infinity when out of range) and its decimal mark. */
export interface Scanned {
  value: number;
  mark: ',' | '.' | undefined;
}

/** Reads the grammar; null when the text is not a number at all. */
export function scan(text: string): Scanned | null {
  if (PLAIN.test(text)) return { value: Number(text), mark: text.includes('.') ? '.' : undefined };
  const m = NUMBER.exec(text);
  if (!m || (m[2] === undefined && m[4] === undefined)) return null; // a sign or mark alone
  const [, sign, int = '', mark, frac = '', exp = '0'] = m;
  const digits = (s: string) => s.replace(/\D/g, '');
  const minus = sign === '' || sign === '+' ? '' : '-';
  // A plain literal of the same digits, so Number() rounds exactly as for the JSON figures.
  const value = Number(`${minus}${digits(int)}.${digits(frac)}e${exp.replace('\u2212', '-')}`);
  return { value, mark: mark as Scanned['mark'] };
}

/** Why a text is not a number: the code (without location) and the extra figures. */
export interface NumberProblem {
  code: 'not_a_number' | 'number_range' | 'invisible_char' | 'full_width' | 'hex_number' | 'missing_value' | 'group_mark';
  char?: string;
}

const NAMES: Record<number, string> = {
  0x00: 'NULL',
  0x09: 'CHARACTER TABULATION',
  0x0b: 'LINE TABULATION',
  0x0c: 'FORM FEED',
  0x1b: 'ESCAPE',
  0x7f: 'DELETE',
  0x85: 'NEXT LINE',
  0xa0: 'NO-BREAK SPACE',
  0xad: 'SOFT HYPHEN',
  0x2002: 'EN SPACE',
  0x2003: 'EM SPACE',
  0x2007: 'FIGURE SPACE',
  0x2009: 'THIN SPACE',
  0x200b: 'ZERO WIDTH SPACE',
  0x200c: 'ZERO WIDTH NON-JOINER',
  0x200d: 'ZERO WIDTH JOINER',
  0x200e: 'LEFT-TO-RIGHT MARK',
  0x200f: 'RIGHT-TO-LEFT MARK',
  0x2028: 'LINE SEPARATOR',
  0x2029: 'PARAGRAPH SEPARATOR',
  0x202a: 'LEFT-TO-RIGHT EMBEDDING',
  0x202b: 'RIGHT-TO-LEFT EMBEDDING',
  0x202c: 'POP DIRECTIONAL FORMATTING',
  0x202d: 'LEFT-TO-RIGHT OVERRIDE',
  0x202e: 'RIGHT-TO-LEFT OVERRIDE',
  0x202f: 'NARROW NO-BREAK SPACE',
  0x2060: 'WORD JOINER',
  0x2066: 'LEFT-TO-RIGHT ISOLATE',
  0x2067: 'RIGHT-TO-LEFT ISOLATE',
  0x2068: 'FIRST STRONG ISOLATE',
  0x2069: 'POP DIRECTIONAL ISOLATE',
  0x3000: 'IDEOGRAPHIC SPACE',
  0x3002: 'IDEOGRAPHIC FULL STOP',
  0xfeff: 'ZERO WIDTH NO-BREAK SPACE (BOM)',
  0xfffd: 'REPLACEMENT CHARACTER',
  0xff0b: 'FULLWIDTH PLUS SIGN',
  0xff0c: 'FULLWIDTH COMMA',
  0xff0d: 'FULLWIDTH HYPHEN-MINUS',
  0xff0e: 'FULLWIDTH FULL STOP',
  0xff25: 'FULLWIDTH LATIN CAPITAL LETTER E',
  0xff45: 'FULLWIDTH LATIN SMALL LETTER E',
};
const DIGITS = ['ZERO', 'ONE', 'TWO', 'THREE', 'FOUR', 'FIVE', 'SIX', 'SEVEN', 'EIGHT', 'NINE'];

/** `U+200B ZERO WIDTH SPACE`; the name where it is known. */
export function describeChar(char: string): string {
  const cp = char.codePointAt(0) as number;
  const hex = cp.toString(16).toUpperCase().padStart(4, '0');
  const name = cp >= 0xff10 && cp <= 0xff19 ? `FULLWIDTH DIGIT ${DIGITS[cp - 0xff10]}` : NAMES[cp];
  return name ? `U+${hex} ${name}` : `U+${hex}`;
}

/** Control, format and unusual space characters, and U+FFFD left by a wrong encoding. */
export const INVISIBLE = /[\p{Cc}\p{Cf}\p{Zl}\p{Zp}\u2000-\u200A\u205F\uFFFD]/u;
const FULL_WIDTH = /[\uFF01-\uFF5E\u3000\u3002]/u;
const MISSING = /^(?:[-\u2010-\u2015\u2212_.*?/]+|n\/?a|n\.a\.|null|none|nil)$/i;
const HEX = /^[+\-\u2212]?0[xXbBoO][0-9a-fA-F]+$/;
const GROUPED = /^[+\-\u2212]?\d{1,3}(?:(?:,\d{3})+(?:\.\d*)?|(?:\.\d{3})+(?:,\d*)?)$/;

/** Trims white space but not U+FEFF, which String.prototype.trim would drop unseen. */
export function trimSpace(text: string): string {
  // By index: a trailing-space regex would be quadratic on long inner runs of spaces.
  const space = (i: number) => {
    const c = text.charCodeAt(i);
    // Printable ASCII is never white space: the regex only for the rest.
    return c === 32 || ((c < 33 || c > 126) && c !== 0xfeff && /\s/.test(text[i]));
  };
  let start = 0;
  let end = text.length;
  while (start < end && space(start)) start++;
  while (end > start && space(end - 1)) end--;
  return start === 0 && end === text.length ? text : text.slice(start, end);
}

/** Why `text` (which scan did not accept, or found out of range) is not a number. */
export function diagnose(text: string): NumberProblem {
  const r = scan(text);
  if (r !== null && !Number.isFinite(r.value)) return { code: 'number_range' };
  const invisible = INVISIBLE.exec(text);
  if (invisible) return { code: 'invisible_char', char: describeChar(invisible[0]) };
  const wide = FULL_WIDTH.exec(text);
  if (wide) return { code: 'full_width', char: `"${wide[0]}" (${describeChar(wide[0])})` };
  if (MISSING.test(text)) return { code: 'missing_value' };
  if (HEX.test(text)) return { code: 'hex_number' };
  if (GROUPED.test(text)) return { code: 'group_mark' };
  return { code: 'not_a_number' };
}

/** The error for a list's field: `code` with line, column and the text. */
export function fieldError(text: string, line: number, column: number): ProcrustesError {
  const { code, char } = diagnose(text);
  return new ProcrustesError(code, char === undefined ? { line, column, text } : { line, column, text, char });
}

// One decimal comma before exactly three digits, after one to three: `1,500` may be 1.5 or 1500.
const AMBIGUOUS = /^[+\-\u2212]?[1-9]\d{0,2},\d{3}$/;

/**
 * Reads one number typed in a form field, with the grammar of the point lists (a decimal point
 * or comma, digit groups of spaces, `e` exponents, U+2212 minus). Surrounding white space is
 * ignored.
 * @throws ProcrustesError with a code `value_*` (no line or column: the caller names the field):
 * `value_empty`, `value_not_a_number`, `value_range` (1e309), `value_invisible_char`,
 * `value_full_width`, `value_hex_number`, `value_missing_value`, `value_group_mark` (1,234.5),
 * `value_ambiguous` (1,500: a decimal comma or a thousands separator).
 */
export function parseNumber(text: string): number {
  const t = trimSpace(text);
  if (t === '') throw new ProcrustesError('value_empty', {});
  const r = scan(t);
  if (r !== null && Number.isFinite(r.value)) {
    if (AMBIGUOUS.test(t)) {
      const decimal = String(r.value);
      const grouped = String(Number(t.replace(',', '').replace('\u2212', '-')));
      throw new ProcrustesError('value_ambiguous', { text: t, decimal, grouped });
    }
    return r.value;
  }
  const { code, char } = diagnose(t);
  const name = code === 'number_range' ? 'value_range' : code === 'not_a_number' ? 'value_not_a_number' : `value_${code}`;
  throw new ProcrustesError(name, char === undefined ? { text: t } : { text: t, char });
}
