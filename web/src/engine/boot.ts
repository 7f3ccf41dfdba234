// The engine's worker, started as the first thing the calculator's script does: the worker then
// reads and compiles the script (and its wasm) while the page is still building itself, which
// takes a good part of the first result's time off its path. Nothing else is imported here, so
// that the bundle runs this module first.

declare const __procrustesBundle: (() => void) | undefined;

/** Makes workers from the calculator's own script (the build wraps it so: see vite.config.ts). */
export type WorkerMaker = () => Worker;

let url: string | null = null;
let early: Worker | null = null;

/** Whether this script runs as a worker (the engine's): it starts none of its own. */
const inWorker = () => typeof (globalThis as { WorkerGlobalScope?: unknown }).WorkerGlobalScope !== 'undefined';

/** A maker of engine workers, or null where there can be none (a build without the wrapper, no
 * Worker, or the script itself running as the worker). Its workers may fail where the host's
 * policy refuses them: at once (a SecurityError) or with an error event. */
export function workerMaker(): WorkerMaker | null {
  if (typeof __procrustesBundle !== 'function' || typeof Worker === 'undefined' || typeof Blob === 'undefined' || inWorker()) return null;
  const own = (url ??= URL.createObjectURL(new Blob([`(${__procrustesBundle.toString()})();\n`], { type: 'text/javascript' })));
  // A classic worker: Chromium refuses module workers from blob: URLs of a file:// page, and
  // the bundle is self-contained (no import, no import.meta), so it runs as either.
  return () => new Worker(own, { name: 'procrustes-engine' });
}

/** The worker started early, once: the first calculator takes it, the others make their own.
 * 'refused' when it failed before anyone listened (a policy refusing workers): that calculator
 * then computes on the page thread without trying again. */
export function takeEarlyWorker(): Worker | 'refused' | null {
  const w = failed ? 'refused' : early;
  // Its later errors are its calculator's to handle.
  early?.removeEventListener('error', onEarlyError);
  early = null;
  failed = false;
  return w;
}

let failed = false;
const onEarlyError = () => (failed = true);
try {
  early = workerMaker()?.() ?? null;
  early?.addEventListener('error', onEarlyError);
} catch {
  // Refused by the host's policy at once: connectEngine finds out again and says so.
}
