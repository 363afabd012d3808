// refinery-mesh for Node (>= 18): the wasm is read from the package, not fetched.
import { readFileSync } from "node:fs";
import { Worker } from "node:worker_threads";
import * as wasm from "./wasm/refinery_engine_wasm.js";
import { makeRefine, makeRefineInWorker } from "./core.js";

wasm.initSync({ module: readFileSync(new URL("./wasm/refinery_engine_wasm_bg.wasm", import.meta.url)) });

/** Meshes a .poly text (or an SVG, DXF or GeoJSON text) or arrays; see index.d.ts. */
export const refine = makeRefine(wasm);

/** `refine` in a worker thread, with progress and cancellation; see index.d.ts. */
export const refineInWorker = makeRefineInWorker(() => {
  const w = new Worker(new URL("./worker.js", import.meta.url));
  return {
    post: (m) => w.postMessage(m),
    onMessage: (f) => w.on("message", f),
    onError: (f) => w.on("error", f),
    terminate: () => w.terminate(),
  };
});

export default refine;
