// refinery-mesh for browsers and bundlers: the wasm beside this file, loaded once (top-level
// await), so `refine` is synchronous after the import.
import init, * as wasm from "./wasm/refinery_engine_wasm.js";
import { makeRefine, makeRefineInWorker } from "./core.js";

await init({ module_or_path: new URL("./wasm/refinery_engine_wasm_bg.wasm", import.meta.url) });

/** Meshes a .poly text (or an SVG, DXF or GeoJSON text) or arrays; see index.d.ts. */
export const refine = makeRefine(wasm);

/** `refine` in a Web Worker, with progress and cancellation; see index.d.ts. */
export const refineInWorker = makeRefineInWorker(() => {
  const w = new Worker(new URL("./worker.js", import.meta.url), { type: "module" });
  return {
    post: (m) => w.postMessage(m),
    onMessage: (f) => { w.onmessage = (e) => f(e.data); },
    onError: (f) => { w.onerror = (e) => { e.preventDefault(); f(new Error(e.message || "the worker failed")); }; },
    terminate: () => w.terminate(),
  };
});

export default refine;
