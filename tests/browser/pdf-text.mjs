// Text of a PDF as Chromium (Skia) writes it, for tests on machines without pdftotext: Flate
// content streams, Type0 fonts with ToUnicode maps, one hex glyph string per Tj/TJ. Each BT…ET
// block becomes one line. Not a general PDF reader.
import { execFileSync } from 'node:child_process';
import { inflateSync } from 'node:zlib';

function objects(pdf) {
  const objs = new Map();
  for (const m of pdf.matchAll(/(\d+) 0 obj\s*([\s\S]*?)endobj/g)) objs.set(m[1], m[2]);
  return objs;
}

function streamText(obj) {
  const m = /stream\r?\n([\s\S]*?)\r?\nendstream/.exec(obj);
  if (!m) return '';
  const bytes = Buffer.from(m[1], 'latin1');
  return (/\/FlateDecode/.test(obj) ? inflateSync(bytes) : bytes).toString('latin1');
}

const hex = (h) => parseInt(h, 16);
const utf16 = (h) => String.fromCharCode(...(h.match(/.{4}/g) ?? []).map(hex));

function toUnicode(cmap) {
  const map = new Map();
  for (const b of cmap.matchAll(/beginbfchar([\s\S]*?)endbfchar/g)) {
    for (const m of b[1].matchAll(/<(\w+)>\s*<(\w+)>/g)) map.set(hex(m[1]), utf16(m[2]));
  }
  for (const b of cmap.matchAll(/beginbfrange([\s\S]*?)endbfrange/g)) {
    for (const m of b[1].matchAll(/<(\w+)>\s*<(\w+)>\s*<(\w+)>/g)) {
      for (let c = hex(m[1]); c <= hex(m[2]); c++) map.set(c, String.fromCharCode(hex(m[3]) + c - hex(m[1])));
    }
  }
  return map;
}

/** The first page's MediaBox, [x0, y0, x1, y1] in points. */
export function mediaBox(bytes) {
  const m = /\/MediaBox\s*\[([^\]]*)\]/.exec(bytes.toString('latin1'));
  return m ? m[1].trim().split(/\s+/).map(Number) : null;
}

/** The text of every page, NFKC-normalised (so the ﬁ ligature reads as "fi"). */
export function pdfText(bytes) {
  const objs = objects(bytes.toString('latin1'));
  const fonts = new Map(); // resource name → glyph map; Skia names font resources uniquely
  for (const o of objs.values()) {
    for (const dict of o.matchAll(/\/Font\s*<<([^>]*)>>/g)) {
      for (const [, name, id] of dict[1].matchAll(/\/(\w+)\s+(\d+) 0 R/g)) {
        const cmap = /\/ToUnicode (\d+) 0 R/.exec(objs.get(id) ?? '');
        if (cmap && !fonts.has(name)) fonts.set(name, toUnicode(streamText(objs.get(cmap[1]))));
      }
    }
  }
  const pages = [...objs.values()].filter((o) => /\/Type\s*\/Page\b/.test(o));
  let text = '';
  for (const page of pages) {
    const contents = /\/Contents (\d+) 0 R/.exec(page);
    let font = new Map();
    for (const m of streamText(objs.get(contents?.[1]) ?? '').matchAll(/\/(\w+) [\d.]+ Tf|\[([^\]]*)\]\s*TJ|<(\w*)>\s*Tj|\bET\b/g)) {
      if (m[1]) font = fonts.get(m[1]) ?? new Map();
      const glyphs = m[2] !== undefined ? [...m[2].matchAll(/<(\w*)>/g)].map((g) => g[1]) : m[3] !== undefined ? [m[3]] : [];
      for (const g of glyphs) for (const code of g.match(/.{4}/g) ?? []) text += font.get(hex(code)) ?? '\uFFFD';
      if (m[0] === 'ET') text += '\n';
    }
  }
  return text.normalize('NFKC');
}

/** pdftotext's reading of the file, or null when poppler-utils is not installed. */
export function popplerText(file) {
  try {
    return execFileSync('pdftotext', ['-layout', file, '-'], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }).normalize('NFKC');
  } catch {
    return null;
  }
}
