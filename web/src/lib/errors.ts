// Typed errors. The wasm adapter's messages are `code<TAB>details-json<TAB>English text`; the
// parser and the pairing raise the same shape, so the interface can translate every error.

export type ErrorDetails = Record<string, string | number | null>;

/** An error a user can act on: a code for translation, its figures, and English text. */
export class ProcrustesError extends Error {
  readonly code: string;
  readonly details: ErrorDetails;

  constructor(code: string, details: ErrorDetails, message: string) {
    super(message);
    this.name = 'ProcrustesError';
    this.code = code;
    this.details = details;
  }
}

/** Rebuilds a typed error from whatever the wasm threw. */
export function fromWasm(e: unknown): ProcrustesError {
  const text = e instanceof Error ? e.message : String(e);
  const parts = text.split('\t');
  if (parts.length >= 3) {
    let details: ErrorDetails = {};
    try {
      details = JSON.parse(parts[1]) as ErrorDetails;
    } catch {
      // keep the text; the details are a convenience
    }
    return new ProcrustesError(parts[0], details, parts.slice(2).join('\t'));
  }
  return new ProcrustesError('internal', {}, text);
}

/** Runs a wasm call and turns its failure into a ProcrustesError. */
export function wasmCall<T>(f: () => T): T {
  try {
    return f();
  } catch (e) {
    throw fromWasm(e);
  }
}
