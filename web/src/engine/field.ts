// Numbers typed into form fields, read with the point lists' number grammar.
import { parseNumber } from '../lib/parse';
import { attempt, failure, type Failure } from '../state/outcome';

/** A typed number: null when the field is empty, the value, or why it is refused (the number
 * reader's code, or `field_range` with the allowed bound). */
export type Field = { ok: true; value: number | null } | { ok: false; error: Failure };

export function numberField(text: string, allow: (v: number) => boolean, bound: string): Field {
  if (text.trim() === '') return { ok: true, value: null };
  const r = attempt(() => parseNumber(text));
  if (!r.ok) return r;
  return allow(r.value) ? r : failure('field_range', { text, bound });
}
