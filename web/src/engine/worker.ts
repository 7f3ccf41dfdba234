// The worker's side of the boundary: one engine with its stage caches, the latest request wins.
// A run gives way at each pause of the pipeline; if a newer request arrived meanwhile, the run
// stops there (its finished stages stay cached) and the newer one starts.
import { Cancelled, type Control } from './control';
import { ensureWasm } from '../lib/wasm';
import { resultDetail } from './detail';
import { exportText } from './exports';
import { createEngine, type Result } from './pipeline';
import { buffers, diff, encodeHolders, restoreTexts, type Reply, type Request, type TextSlot } from './wire';

export interface Port {
  postMessage(message: Reply, transfer?: Transferable[]): void;
  addEventListener(type: 'message', listener: (e: MessageEvent<Request>) => void): void;
}

/** A pause that lets queued messages in: a task, not a microtask. */
function yieldTask(): Promise<void> {
  return new Promise((resolve) => setTimeout(resolve, 0));
}

const none = new Float64Array(0);

/** Drops what the page does not show and cannot use: the fit's and the adjustment's per-point
 * arrays and the adjustment's copy of its inputs (the residual columns and the plots hold what
 * the page shows; the exports and the element's detail are built here, from the full result).
 * At a million points they would be hundreds of megabytes to clone. */
function forPage(r: Result): Result {
  const comparison = r.comparison && { ...r.comparison, methods: r.comparison.methods.map((m) => ({ ...m, residuals: none })) };
  const fit = r.fit;
  if (!fit?.ok) return { ...r, comparison };
  const closed = fit.value.report;
  const solved = { ...fit.value, report: { ...closed, transformed: none, residuals: none, distances: none, leaveOneOut: closed.leaveOneOut && none, inFit: [] } };
  if (!solved.rigorous) return { ...r, comparison, fit: { ok: true, value: solved } };
  const rig = solved.rigorous;
  const adj = rig.report;
  const input = { ...adj.input, a: none, b: none, covA: null, covB: null };
  const tests = { ...adj.tests, w: none, standardized: none, controlled: [], t3: none, t3Dof: new Uint8Array(0), rejected: [], mdb: none, mdb3: none, pValue: none, t3Criticals: none };
  const report = { ...adj, residuals: none, distances: none, inFit: [], redundancyNumbers: none, tests, input };
  return { ...r, comparison, fit: { ok: true, value: { ...solved, rigorous: { ...rig, report } } } };
}

function attemptOrNull<T>(f: () => T | null): T | null {
  try {
    return f();
  } catch (e) {
    console.error('procrustes: an export failed in the worker', e);
    return null;
  }
}

/** Serves engine requests on `port` until the worker is terminated. */
export function serve(port: Port): void {
  const engine = createEngine();
  const texts = new Map<TextSlot, string>();
  let latest = 0;
  let last: Result | null = null;
  let lastSent: Result | null = null;
  let state: Extract<Request, { type: 'run' }>['state'] | null = null;

  const run = async (req: Extract<Request, { type: 'run' }>) => {
    const s = restoreTexts(req.state, req.kept, texts);
    // The page keeps its copy of every stage that did not change; the rest is cloned here and
    // its buffers moved, so the engine's caches stay intact.
    const send = (result: Result, partial: boolean) => {
      const reply = diff(req.id, result, lastSent);
      const slim = forPage(result);
      const changed = structuredClone(encodeHolders({ ...reply.changed, ...(reply.changed.fit ? { fit: slim.fit } : {}), ...(reply.changed.comparison ? { comparison: slim.comparison } : {}) }));
      lastSent = result;
      last = result;
      state = s;
      port.postMessage({ ...reply, changed, ...(partial ? { partial } : {}) }, buffers(changed));
    };
    const control: Control = {
      progress: (stage, done, total) => port.postMessage({ type: 'progress', id: req.id, stage, done, total }),
      pause: async () => {
        await yieldTask();
        if (latest !== req.id) throw new Cancelled();
      },
      partial: (result) => {
        if (latest === req.id) send(result, true);
      },
    };
    try {
      const result = await engine(s, control);
      if (latest !== req.id) return;
      send(result, false);
    } catch (e) {
      if (e instanceof Cancelled) return;
      port.postMessage({ type: 'failed', id: req.id, message: e instanceof Error ? `${e.name}: ${e.message}` : String(e) });
    }
  };

  port.addEventListener('message', (e) => {
    const req = e.data;
    if (req.type === 'run') {
      latest = req.id;
      void run(req);
    } else if (req.type === 'export') {
      // Guarded: an uncaught error here would read, on the page, as a worker that cannot run.
      const text = attemptOrNull(() => (last && state ? exportText(req.kind, state, last, req.meta) : null));
      port.postMessage({ type: 'export', id: req.id, text });
    } else if (req.type === 'detail') {
      port.postMessage({ type: 'detail', id: req.id, detail: attemptOrNull(() => (last ? resultDetail(last) : null)) });
    }
  });
}

/** In the engine's worker (the calculator's own script, started by connectEngine): serves
 * requests and returns true; on a page, returns false and does nothing. */
export function serveIfWorker(): boolean {
  const scope = globalThis as unknown as { document?: unknown; postMessage?: unknown; addEventListener?: unknown };
  if (scope.document !== undefined || typeof scope.postMessage !== 'function' || typeof scope.addEventListener !== 'function') return false;
  serve(globalThis as unknown as Port);
  // The wasm is decoded and compiled now, while the page builds itself, not on the first request.
  setTimeout(ensureWasm, 0);
  return true;
}
