// CSV cells for exports. Point IDs are user text and a spreadsheet runs a cell that starts with
// `=`, `+`, `-` or `@` as a formula (`=HYPERLINK(...)`), so such cells get the apostrophe that
// marks text (OWASP, "CSV Injection"); parsePoints drops it again, so exports read back exactly.

// A trigger, after any white space; tab and CR count as triggers themselves. An apostrophe run
// before a trigger is included, so that a literal `'=x` keeps its own apostrophe through the
// round trip (parsePoints drops exactly one).
const FORMULA = /^'*[^\S\t\r]*[=+\-@\t\r]/;
const PLAIN_NUMBER = /^[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?$/;
// RFC 4180 quotes fields with the separator, quotes or line breaks; parsePoints would also take
// a bare semicolon or tab for the separator, `#` for a comment line, and trim outer spaces.
const NEEDS_QUOTES = /[",;\t\r\n]|^#|^\s|\s$/;

/** One CSV cell: formula triggers neutralised, quoted as RFC 4180 needs. Plain numbers such
 * as `-1.5` or `+2e3` stay as they are. */
export function csvCell(value: string | number): string {
  let text = typeof value === 'number' ? numberText(value) : value;
  if (FORMULA.test(text) && !PLAIN_NUMBER.test(text)) text = `'${text}`;
  return NEEDS_QUOTES.test(text) ? `"${text.replace(/"/g, '""')}"` : text;
}

/** One CSV row of cells, comma-separated, without the line end. */
export function csvRow(cells: readonly (string | number)[]): string {
  return cells.map(csvCell).join(',');
}

/** The shortest text that reads back as the same double, `-0` included; `fixed` decimals otherwise. */
function numberText(v: number, decimals?: number): string {
  if (decimals !== undefined && Number.isFinite(v)) {
    const s = v.toFixed(decimals);
    return /^-0(\.0*)?$/.test(s) ? s.slice(1) : s;
  }
  return Object.is(v, -0) ? '-0' : String(v);
}

/**
 * A point list as CSV, `id,x,y,z` with a header and CRLF line ends (RFC 4180), that parsePoints
 * reads back with the same IDs and, when `decimals` is omitted, bit-identical coordinates. When a
 * point has `sigma`, the list gets `sx,sy,sz` columns, always written exactly (a σ of 0.004
 * rounded to 2 decimals would read back as 0); a point without one then has empty σ cells,
 * which parsePoints refuses by line.
 */
export function pointsCsv(
  points: readonly { id: string; xyz: readonly [number, number, number]; sigma?: readonly [number, number, number] | null }[],
  decimals?: number,
): string {
  const withSigma = points.some((p) => p.sigma != null);
  const rows = points.map((p) => {
    const cells = [csvCell(p.id), ...p.xyz.map((v) => numberText(v, decimals))];
    if (withSigma) cells.push(...(p.sigma?.map((v) => numberText(v)) ?? ['', '', '']));
    return cells.join(',');
  });
  return [withSigma ? 'id,x,y,z,sx,sy,sz' : 'id,x,y,z', ...rows].map((r) => `${r}\r\n`).join('');
}

/** The ID as written before csvCell neutralised it: one leading apostrophe before a trigger goes. */
export function unneutralise(id: string): string {
  return id.startsWith("'") && FORMULA.test(id.slice(1)) && !PLAIN_NUMBER.test(id.slice(1)) ? id.slice(1) : id;
}
