// The worker of refineInWorker (a Node worker thread or a browser module worker): one job,
// in steps, with progress between them.
import * as wasm from "./wasm/refinery_engine_wasm.js";
import { runJob } from "./core.js";

const node = typeof process !== "undefined" && process.versions && process.versions.node;
if (node) {
  const { parentPort } = await import("node:worker_threads");
  const { readFileSync } = await import("node:fs");
  wasm.initSync({ module: readFileSync(new URL("./wasm/refinery_engine_wasm_bg.wasm", import.meta.url)) });
  parentPort.on("message", (m) => runJob(wasm, m, (msg, transfer) => parentPort.postMessage(msg, transfer)));
} else {
  // The handler first (a message may arrive while the module loads), then the module.
  const ready = wasm.default({ module_or_path: new URL("./wasm/refinery_engine_wasm_bg.wasm", import.meta.url) });
  self.onmessage = async (e) => {
    try {
      await ready;
    } catch (err) {
      self.postMessage({ type: "error", message: `refinery-mesh: loading the engine: ${err.message || err}` });
      return;
    }
    runJob(wasm, e.data, (msg, transfer) => self.postMessage(msg, transfer));
  };
}
