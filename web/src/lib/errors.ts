// Typed errors. The wasm adapter's messages are `code<TAB>details-json`, with floats as
// "f64:<hex bits>"; the parser and the pairing raise the same shape, so the interface can
// translate every error and the library can still give an English message.
import { errorMessage } from './messages';

export type ErrorDetails = Record<string, string | number | null>;

/** An error a user can act on: a code for translation, its figures, and English text written
 * from the library's catalogue. */
export class ProcrustesError extends Error {
  readonly code: string;
  readonly details: ErrorDetails;

  constructor(code: string, details: ErrorDetails = {}) {
    super(errorMessage(code, details));
    this.name = 'ProcrustesError';
    this.code = code;
    this.details = details;
  }
}

const F64 = /^f64:([0-9a-f]{16})$/;

/** Restores the floats the wasm sent as bit patterns. */
export function decodeDetails(raw: Record<string, unknown>): ErrorDetails {
  const out: ErrorDetails = {};
  const view = new DataView(new ArrayBuffer(8));
  for (const [k, v] of Object.entries(raw)) {
    const m = typeof v === 'string' ? F64.exec(v) : null;
    if (m) {
      view.setBigUint64(0, BigInt(`0x${m[1]}`));
      out[k] = view.getFloat64(0);
    } else {
      out[k] = typeof v === 'number' || typeof v === 'string' ? v : null;
    }
  }
  return out;
}

/** Rebuilds a typed error from whatever the wasm threw. */
export function fromWasm(e: unknown): ProcrustesError {
  const text = e instanceof Error ? e.message : String(e);
  const tab = text.indexOf('\t');
  if (tab > 0) {
    const code = text.slice(0, tab);
    let details: ErrorDetails = {};
    try {
      details = decodeDetails(JSON.parse(text.slice(tab + 1)) as Record<string, unknown>);
    } catch {
      // a malformed detail still leaves the code
    }
    return new ProcrustesError(code, details);
  }
  return new ProcrustesError('internal', { message: text });
}
