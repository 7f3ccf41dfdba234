// Point lists as metrologists paste them: SpatialAnalyzer and tracker CSV exports, Excel
// ranges, PDF tables. Every error names the physical line (1-based, blank and comment lines
// counted) and, where it applies, the 1-based field number.
import Papa from 'papaparse';
import { ProcrustesError } from './errors';

export type Separator = 'comma' | 'semicolon' | 'tab' | 'space';

export interface ParsedPoint {
  id: string | null;
  xyz: [number, number, number];
  line: number;
}

export interface ParsedList {
  points: ParsedPoint[];
  hasIds: boolean;
  /** The detected header row's fields, or null. */
  header: string[] | null;
  separator: Separator;
  decimalComma: boolean;
}

/** A data line (not blank, not a comment) split into trimmed fields. */
export interface Row {
  line: number;
  fields: string[];
}

const DELIMITER = { comma: ',', semicolon: ';', tab: '\t' } as const;

/** The error for text without data rows (a header alone is not data). */
export function noData(): ProcrustesError {
  return new ProcrustesError('empty', {});
}

/** Splits text into data rows and detects the separator. */
export function tokenise(text: string): { rows: Row[]; separator: Separator } {
  const lines = text
    .replace(/^\uFEFF/, '')
    .split(/\r\n|\r|\n/)
    .map((t, i) => ({ t, line: i + 1 }))
    .filter(({ t }) => !/^\s*(#|$)/.test(t));
  const separator = detectSeparator(lines.map(({ t }) => t.trim()));
  const rows = lines.map(({ t, line }) => {
    const raw = separator === 'space' ? t.trim().split(/[ \t]+/) : splitDelimited(t, line, DELIMITER[separator]);
    return { line, fields: raw.map((f) => f.trim()) };
  });
  return { rows, separator };
}

function detectSeparator(lines: string[]): Separator {
  if (lines.some((t) => t.includes('\t'))) return 'tab';
  if (lines.some((t) => t.includes(';'))) return 'semicolon';
  if (lines.some((t) => t.split(',').length >= 3)) return 'comma';
  return 'space';
}

function splitDelimited(text: string, line: number, delimiter: string): string[] {
  // Without a quote PapaParse would split exactly the same way, only far slower.
  if (!text.includes('"')) return text.split(delimiter);
  const result = Papa.parse<string[]>(text, { delimiter, skipEmptyLines: false });
  const fields = result.data[0] ?? [];
  if (result.errors.length > 0) {
    const column = fields.length;
    throw new ProcrustesError('quote', { line, column });
  }
  return fields;
}

// Digit groups as PDFs print them (`3 260.870 6`): single spaces between digits only, three
// digits to a group away from the decimal mark, so `5 2` (a misread decimal-comma list) fails.
const GROUP = '[ \\u00A0\\u2009\\u202F]';
const SIGN = '[+\\-\\u2212]';
const INT = `\\d{1,3}(?:${GROUP}\\d{3})+|\\d+`;
const FRAC = `(?:\\d{3}${GROUP})+\\d{1,3}|\\d+`;
const NUMBER = new RegExp(`^(${SIGN}?)(${INT})?(?:([.,])(${FRAC})?)?(?:[eE](${SIGN}?\\d+))?$`);

// The common case, a plain ASCII number with a decimal point or none, goes straight to Number().
const PLAIN = /^[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?$/;

function scan(text: string): { value: number; mark: string | undefined } | null {
  if (PLAIN.test(text)) {
    const value = Number(text);
    return Number.isFinite(value) ? { value, mark: text.includes('.') ? '.' : undefined } : null;
  }
  const m = NUMBER.exec(text);
  if (!m || (m[2] === undefined && m[4] === undefined)) return null; // a sign or mark alone
  const [, sign, int = '', mark, frac = '', exp = '0'] = m;
  const digits = (s: string) => s.replace(/\D/g, '');
  const minus = sign === '' || sign === '+' ? '' : '-';
  // A plain literal of the same digits, so Number() rounds exactly as for the JSON figures.
  const value = Number(`${minus}${digits(int)}.${digits(frac)}e${exp.replace('\u2212', '-')}`);
  return Number.isFinite(value) ? { value, mark } : null;
}

/** Reads the numbers of one list: decimal commas only with semicolons or tabs, and one decimal mark throughout. */
export class NumberReader {
  private readonly commaAllowed: boolean;
  private first: { mark: string; line: number } | null = null;

  constructor(separator: Separator) {
    this.commaAllowed = separator === 'semicolon' || separator === 'tab';
  }

  get decimalComma(): boolean {
    return this.first?.mark === ',';
  }

  isNumber(text: string): boolean {
    const r = scan(text);
    return r !== null && (r.mark !== ',' || this.commaAllowed);
  }

  read(text: string, line: number, column: number): number {
    const r = scan(text);
    if (r !== null && r.mark === undefined) return r.value;
    if (r !== null && r.mark === this.first?.mark) return r.value;
    if (text === '') throw new ProcrustesError('empty_field', { line, column });
    if (r === null) {
      throw new ProcrustesError('not_a_number', { line, column, text });
    }
    if (r.mark === ',' && !this.commaAllowed) {
      throw new ProcrustesError('decimal_comma', { line, column, text });
    }
    if (r.mark !== undefined) {
      if (this.first === null) this.first = { mark: r.mark, line };
      else if (this.first.mark !== r.mark) {
        throw new ProcrustesError('mixed_decimal', { line, column, text, firstLine: this.first.line });
      }
    }
    return r.value;
  }
}

/**
 * Splits off the first row if it is a header: at least three of its fields (all, if it has
 * fewer) are words rather than numbers. With the space separator, unit tokens such as
 * `[mm]` are joined to the name before them.
 */
export function splitHeader(
  rows: Row[],
  separator: Separator,
  numbers: NumberReader,
): { header: Row | null; data: Row[] } {
  const [first, ...rest] = rows;
  const words = first.fields.filter((f) => f !== '' && !numbers.isNumber(f)).length;
  if (words < Math.min(3, first.fields.length)) return { header: null, data: rows };
  const fields = separator === 'space' ? joinUnits(first.fields) : first.fields;
  return { header: { line: first.line, fields }, data: rest };
}

function joinUnits(fields: string[]): string[] {
  const joined: string[] = [];
  for (const f of fields) {
    if (joined.length > 0 && /^[[(].*[\])]$/.test(f)) joined[joined.length - 1] += ` ${f}`;
    else joined.push(f);
  }
  return joined;
}

/** Checks that every row has as many fields as the first; returns that count. */
export function checkColumns(rows: Row[]): number {
  const first = rows[0];
  const expected = first.fields.length;
  for (const { line, fields } of rows) {
    if (fields.length !== expected) {
      throw new ProcrustesError('columns', { line, expected, found: fields.length, firstLine: first.line });
    }
  }
  return expected;
}

/** The trimmed IDs in one column, or null when the column is empty throughout. */
export function readIds(rows: Row[], index: number): string[] | null {
  const ids = rows.map((r) => r.fields[index]);
  const named = ids.findIndex((id) => id !== '');
  if (named < 0) return null;
  const column = index + 1;
  const seen = new Map<string, number>();
  rows.forEach(({ line }, i) => {
    const id = ids[i];
    if (id === '') {
      const idLine = rows[named].line;
      throw new ProcrustesError('mixed_ids', { line, column, idLine });
    }
    const firstLine = seen.get(id);
    if (firstLine !== undefined) {
      throw new ProcrustesError('duplicate_id', { id, line, column, firstLine });
    }
    seen.set(id, line);
  });
  return ids;
}

/** Parses a pasted or loaded point list. */
export function parsePoints(text: string): ParsedList {
  const { rows, separator } = tokenise(text);
  if (rows.length === 0) throw noData();
  const numbers = new NumberReader(separator);
  const { header, data } = splitHeader(rows, separator, numbers);
  if (data.length === 0) throw noData();
  checkColumns(header ? [header, ...data] : data);
  const { xyz, id } = layout(header, data, numbers);
  const ids = id === null ? null : readIds(data, id);
  const points = data.map(({ line, fields }, i): ParsedPoint => {
    const [x, y, z] = xyz.map((c) => numbers.read(fields[c], line, c + 1));
    return { id: ids?.[i] ?? null, xyz: [x, y, z], line };
  });
  const decimalComma = numbers.decimalComma;
  return { points, hasIds: ids !== null, header: header?.fields ?? null, separator, decimalComma };
}

const AXIS = /^([xyz])(?![a-z0-9])/i;
const ID_NAME = /^(?:id|point|pt|name|label|n[or](?![a-z])|点)/i;

/** Which fields hold x, y, z and the ID (0-based). */
function layout(header: Row | null, data: Row[], numbers: NumberReader): { xyz: number[]; id: number | null } {
  const { line, fields } = header ?? data[0];
  const count = fields.length;
  if (count < 3) {
    throw new ProcrustesError('too_few_columns', { line, found: count });
  }
  const names = header?.fields ?? [];
  const xyz = ['x', 'y', 'z'].map((a) => names.findIndex((n) => AXIS.exec(n)?.[1].toLowerCase() === a));
  if (xyz.every((c) => c >= 0)) {
    const others = names.map((_, i) => i).filter((i) => !xyz.includes(i));
    return { xyz, id: count === 4 ? others[0] : (others.find((i) => ID_NAME.test(names[i])) ?? null) };
  }
  if (count === 3) return { xyz: [0, 1, 2], id: null };
  if (count > 4) {
    throw new ProcrustesError('too_many_columns', { line, found: count });
  }
  const byName = names.findIndex((n) => ID_NAME.test(n));
  const id = byName >= 0 ? byName : guessIdColumn(data, numbers);
  return { xyz: [0, 1, 2, 3].filter((c) => c !== id), id };
}

/** The first field, unless it is always a number and the last mostly is not (`x,y,z,name`). */
function guessIdColumn(data: Row[], numbers: NumberReader): number {
  const firstNumeric = data.every((r) => numbers.isNumber(r.fields[0]));
  const lastWords = data.filter((r) => !numbers.isNumber(r.fields[3])).length;
  return firstNumeric && 2 * lastWords > data.length ? 3 : 0;
}
