// Shared helpers of the vitest suites.
import { expect } from 'vitest';
import { ProcrustesError } from '../src/lib/errors';

/** The ProcrustesError that f throws. */
export function failure(f: () => unknown): ProcrustesError {
  try {
    f();
  } catch (e) {
    expect(e).toBeInstanceOf(ProcrustesError);
    return e as ProcrustesError;
  }
  throw new Error('expected a ProcrustesError');
}
