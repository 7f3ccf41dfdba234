// Many short strings (point IDs) as one string and the end of each, so a million of them cross
// a worker boundary as two objects rather than a million, and hold a fraction of the memory.

export interface PackedStrings {
  text: string;
  /** End offset of string i in `text`; string i starts where string i − 1 ends (0 for the first). */
  ends: Uint32Array;
}

export function pack(list: readonly string[]): PackedStrings {
  const ends = new Uint32Array(list.length);
  let n = 0;
  list.forEach((s, i) => {
    n += s.length;
    ends[i] = n;
  });
  return { text: list.join(''), ends };
}

export function packedCount(p: PackedStrings): number {
  return p.ends.length;
}

/** String i (0-based). */
export function packedAt(p: PackedStrings, i: number): string {
  return p.text.slice(i === 0 ? 0 : p.ends[i - 1], p.ends[i]);
}

/** The first `max` strings, for messages that name a few of many. */
export function packedHead(p: PackedStrings, max: number): string[] {
  const n = Math.min(max, p.ends.length);
  const out = new Array<string>(n);
  for (let i = 0; i < n; i++) out[i] = packedAt(p, i);
  return out;
}

export function unpack(p: PackedStrings): string[] {
  return packedHead(p, p.ends.length);
}
