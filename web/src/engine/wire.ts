// The worker boundary's messages. Plain data only: the state (its long texts sent once), results
// as changes against the last one sent (so the page keeps its objects, and its views, for every
// stage that did not change), and the typed arrays moved rather than copied.
import type { ResultDetail } from './detail';
import type { ExportKind } from './exports';
import type { Stage } from './control';
import type { Result } from './pipeline';
import type { AppState } from '../state/state';
import { ProcrustesError, type ErrorDetails } from '../lib/errors';

/** The texts of a state that may be long, by slot: sent only when they changed. */
export type TextSlot = `frame${number}` | 'others' | `external${number}`;

export type Request =
  | { type: 'run'; id: number; state: AppState; kept: TextSlot[] }
  | { type: 'export'; id: number; kind: ExportKind; meta: { tool: string; version: string; created: string } }
  | { type: 'detail'; id: number };

export type Reply =
  | { type: 'progress'; id: number; stage: Stage; done: number; total: number }
  | { type: 'result'; id: number; changed: Partial<Result>; same: (keyof Result)[]; sameFrames: number[]; sameExternals: number[]; partial?: boolean }
  | { type: 'export'; id: number; text: string | null }
  | { type: 'detail'; id: number; detail: ResultDetail | null }
  | { type: 'failed'; id: number; message: string };

/** The state with each long text that the other side already has replaced by '' and named in `kept`. */
export function elideTexts(state: AppState, sent: Map<TextSlot, string>): { state: AppState; kept: TextSlot[] } {
  const kept: TextSlot[] = [];
  const take = (slot: TextSlot, text: string) => {
    if (sent.get(slot) === text && text !== '') {
      kept.push(slot);
      return '';
    }
    sent.set(slot, text);
    return text;
  };
  return {
    state: {
      ...state,
      frames: state.frames.map((f, i) => ({ ...f, text: take(`frame${i}`, f.text) })),
      otherPoints: take('others', state.otherPoints),
      externals: state.externals.map((e, i) => ({ ...e, text: take(`external${i}`, e.text) })),
    },
    kept,
  };
}

/** The inverse of elideTexts, with the texts remembered from earlier requests. */
export function restoreTexts(state: AppState, kept: TextSlot[], texts: Map<TextSlot, string>): AppState {
  const keep = new Set(kept);
  const get = (slot: TextSlot, text: string) => {
    if (keep.has(slot)) return texts.get(slot) ?? '';
    texts.set(slot, text);
    return text;
  };
  return {
    ...state,
    frames: state.frames.map((f, i) => ({ ...f, text: get(`frame${i}`, f.text) })),
    otherPoints: get('others', state.otherPoints),
    externals: state.externals.map((e, i) => ({ ...e, text: get(`external${i}`, e.text) })),
  };
}

const sameAt = <T>(p: readonly T[] | undefined, q: readonly T[]) => q.flatMap((x, i) => (p && i < p.length && Object.is(p[i], x) ? [i] : []));

const ERROR_HOLDERS = ['fit', 'comparison', 'bars'] as const;

/** Arrays of numbers, strings or booleans: nothing in them to encode. */
const flat = (v: object) => Array.isArray(v) && (v.length === 0 || typeof v[0] !== 'object');

/** `changed` with its errors as plain data. Only the fit (the adjustment's snooping error), the
 * comparison and the scale-bar check hold errors as objects; the walk skips typed and flat
 * arrays, so it stays off the columns. */
export function encodeHolders(changed: Partial<Result>): Partial<Result> {
  const out = { ...changed };
  for (const key of ERROR_HOLDERS) if (out[key]) (out as Record<string, unknown>)[key] = encodeErrors(out[key]);
  return out;
}

/** What changed since `last` (null: everything), as a reply. */
export function diff(id: number, result: Result, last: Result | null): Extract<Reply, { type: 'result' }> {
  const changed: Partial<Result> = {};
  const same: (keyof Result)[] = [];
  for (const key of Object.keys(result) as (keyof Result)[]) {
    if (last && Object.is(last[key], result[key])) same.push(key);
    else (changed as Record<string, unknown>)[key] = result[key];
  }
  const sameFrames = sameAt(last?.frames, result.frames);
  const sameExternals = sameAt(last?.externals, result.externals);
  if (changed.frames) changed.frames = result.frames.map((f, i) => (sameFrames.includes(i) ? null : f));
  if (changed.externals) changed.externals = result.externals.map((f, i) => (sameExternals.includes(i) ? null : f));
  return { type: 'result', id, changed: encodeHolders(changed), same, sameFrames, sameExternals };
}

/** The page's side of diff: the new result, sharing every unchanged part with `last`. */
export function merge(reply: Extract<Reply, { type: 'result' }>, last: Result | null): Result {
  const out = { ...reply.changed } as Result;
  for (const key of ERROR_HOLDERS) if (out[key]) (out as unknown as Record<string, unknown>)[key] = reviveErrors(out[key]);
  for (const key of reply.same) (out as unknown as Record<string, unknown>)[key] = (last as unknown as Record<string, unknown>)[key];
  if (reply.changed.frames) out.frames = reply.changed.frames.map((f, i) => (reply.sameFrames.includes(i) ? (last as Result).frames[i] : f));
  if (reply.changed.externals) out.externals = reply.changed.externals.map((f, i) => (reply.sameExternals.includes(i) ? (last as Result).externals[i] : f));
  return out;
}

/** Every ArrayBuffer under `v`, once each, to move with postMessage. */
export function buffers(v: unknown, out = new Set<ArrayBuffer>(), seen = new Set<object>()): ArrayBuffer[] {
  if (typeof v !== 'object' || v === null || seen.has(v)) return [...out];
  seen.add(v);
  if (ArrayBuffer.isView(v)) {
    if (v.buffer instanceof ArrayBuffer) out.add(v.buffer);
  } else {
    for (const x of Array.isArray(v) ? v : Object.values(v)) buffers(x, out, seen);
  }
  return [...out];
}

/** A ProcrustesError as plain data: a structured clone keeps an Error's message, not its class,
 * code or details (the comparison's and the scale-bar check's reasons are such errors). */
interface SentError {
  $procrustesError: { code: string; details: ErrorDetails };
}

/** `v` with every ProcrustesError under it as plain data, for postMessage (diff's reply holds
 * them so, merge revives them). Nothing is mutated: parts that hold none are shared, the rest
 * copied. */
export function encodeErrors<T>(v: T): T {
  if (v instanceof ProcrustesError) return { $procrustesError: { code: v.code, details: v.details } } satisfies SentError as T;
  if (typeof v !== 'object' || v === null || ArrayBuffer.isView(v) || flat(v)) return v;
  let copy: Record<string, unknown> | null = null;
  for (const [k, x] of Object.entries(v)) {
    const y = typeof x === 'object' && x !== null ? encodeErrors(x) : x;
    if (!Object.is(y, x)) (copy ??= (Array.isArray(v) ? [...v] : { ...v }) as Record<string, unknown>)[k] = y;
  }
  return (copy ?? v) as T;
}

/** The inverse of encodeErrors, in place, on data just received. */
export function reviveErrors<T>(v: T): T {
  if (typeof v !== 'object' || v === null || ArrayBuffer.isView(v) || flat(v)) return v;
  const sent = (v as Partial<SentError>).$procrustesError;
  if (sent) return new ProcrustesError(sent.code, sent.details) as T;
  for (const [k, x] of Object.entries(v)) {
    const y = typeof x === 'object' && x !== null ? reviveErrors(x) : x;
    if (!Object.is(y, x)) (v as Record<string, unknown>)[k] = y;
  }
  return v;
}
