// Loads the solver's wasm, inlined at build time so the page and the package need no network
// and work from file://. It is inlined deflated (scripts/wasm-deflate.mjs: base64 of raw wasm
// compresses badly) and inflated and compiled synchronously on first use: the module is far
// below the browsers' limit for main-thread compilation.
import { inflateSync } from 'fflate';
import { initSync } from '../../pkg/procrustes_wasm.js';
import wasmDataUrl from '../../pkg/procrustes_wasm_bg.wasm.deflate?inline';

let memory: WebAssembly.Memory | null = null;

function decodeBase64(b64: string): Uint8Array {
  if (typeof atob === 'function') {
    const bin = atob(b64);
    const out = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
    return out;
  }
  return new Uint8Array(Buffer.from(b64, 'base64'));
}

/** Instantiates the wasm once; later calls are free. */
export function ensureWasm(): void {
  if (memory) return;
  const b64 = wasmDataUrl.slice(wasmDataUrl.indexOf(',') + 1);
  memory = initSync({ module: inflateSync(decodeBase64(b64)) }).memory;
}

/**
 * The wasm module's memory, for views on data that lives in it (`PointBuffer`, `fitBuffers`).
 * Read `.buffer` afresh for every view: it is replaced (and the old one detached) whenever the
 * memory grows.
 */
export function wasmMemory(): WebAssembly.Memory {
  ensureWasm();
  return memory!;
}
