// parseNumber, for form fields (fixed scale, bar nominal length and uncertainty, tolerance): the
// point lists' grammar, and errors without a line or column.
import { describe, expect, it } from 'vitest';
import { ProcrustesError } from '../src/lib/errors';
import { parseNumber } from '../src/lib/parse';

function failure(text: string): ProcrustesError {
  try {
    parseNumber(text);
  } catch (e) {
    expect(e).toBeInstanceOf(ProcrustesError);
    return e as ProcrustesError;
  }
  throw new Error(`expected a ProcrustesError for ${JSON.stringify(text)}`);
}

describe('parseNumber', () => {
  it.each([
    ['1.000012', 1.000012],
    ['  0.5  ', 0.5],
    ['1,5', 1.5],
    ['0,001', 0.001],
    ['-1 405.306 71', -1405.30671],
    ['\u2212952.0458', -952.0458],
    ['2E+3', 2000],
    ['1e-400', 0],
    ['-0', -0],
  ])('reads %j', (text, value) => {
    expect(Object.is(parseNumber(text), value)).toBe(true);
  });

  it.each([
    ['', 'value_empty', 'no number was given'],
    ['   ', 'value_empty', 'no number was given'],
    ['abc', 'value_not_a_number', '"abc" is not a number'],
    ['1e309', 'value_range', '"1e309" is out of range (beyond ±1.8e308)'],
    ['0x1F', 'value_hex_number', '"0x1F" is not a decimal number (hexadecimal, octal and binary are not read)'],
    ['1,500', 'value_ambiguous', '"1,500" is ambiguous: 1.5 with a decimal comma, or 1500 with a thousands separator; write 1.5 or 1500'],
    ['1,234.5', 'value_group_mark', '"1,234.5" has digit-group separators; write it without them'],
    ['1\u200B5', 'value_invisible_char', '"1\u200B5" contains U+200B ZERO WIDTH SPACE, which is not part of a number'],
    ['１.５', 'value_full_width', '"１.５" contains the full-width character "１" (U+FF11 FULLWIDTH DIGIT ONE); type numbers with half-width (ASCII) digits and signs'],
    ['---', 'value_missing_value', '"---" marks a missing value, not a number'],
  ])('refuses %j with %s', (text, code, message) => {
    const e = failure(text);
    expect(e.code).toBe(code);
    expect(e.message).toBe(message);
    expect(e.message).not.toMatch(/line|column/);
  });
});
