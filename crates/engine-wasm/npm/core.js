// The API of refinery-mesh over the engine's wasm module (shared by the Node and the browser
// entries, which differ only in how they load the module and start a worker).

const ARRAY_KEYS = [
  "vertices", "segments", "holes", "regions", "vertexMarkers", "segmentMarkers",
  "vertexAttributes", "triangles", "triangleAttributes", "triangleMaxArea",
];

/** An array of numbers, flat, from a typed array, number[] or number[][] (rows of `k`). */
function flat(value, name, k, Kind, check) {
  if (value === undefined || value === null) return new Kind(0);
  let out;
  if (ArrayBuffer.isView(value)) {
    if (value instanceof Kind) {
      // The engine's own kind, as it is (no copy); doubles only scanned for NaN and infinity.
      if (Kind === Float64Array) {
        for (let i = 0; i < value.length; i++) {
          if (!Number.isFinite(value[i])) throw new Error(`${name}[${i}]: ${value[i]} is not a finite number`);
        }
      }
      return value;
    }
    // Another kind of typed array: each value checked, as a plain array's are.
    out = new Kind(value.length);
    for (let i = 0; i < value.length; i++) out[i] = check(Number(value[i]), `${name}[${i}]`);
  } else if (Array.isArray(value)) {
    const rows = value.length > 0 && Array.isArray(value[0]);
    const n = rows ? value.length * k : value.length;
    out = new Kind(n);
    let i = 0;
    for (let r = 0; r < value.length; r++) {
      const row = value[r];
      if (rows) {
        if (!Array.isArray(row) || (k && row.length !== k)) {
          throw new Error(`${name}[${r}]: expected ${k} numbers, got ${JSON.stringify(row)}`);
        }
        for (const x of row) out[i++] = check(x, `${name}[${r}]`);
      } else {
        out[i++] = check(row, `${name}[${r}]`);
      }
    }
  } else {
    throw new Error(`${name}: expected a typed array or an array of numbers`);
  }
  return out;
}

const number = (x, at) => {
  if (typeof x !== "number" || !Number.isFinite(x)) {
    throw new Error(`${at}: ${String(x)} is not a finite number`);
  }
  return x;
};
const index = (x, at) => {
  if (!Number.isInteger(x) || x < 0 || x > 0xffffffff) {
    throw new Error(`${at}: ${JSON.stringify(x)} is not a vertex index (an integer from 0)`);
  }
  return x;
};
const integer = (x, at) => {
  if (!Number.isInteger(x) || x < -0x80000000 || x > 0x7fffffff) {
    throw new Error(`${at}: ${JSON.stringify(x)} is not a 32-bit integer marker`);
  }
  return x;
};

/** The arrays of an object input, flat and typed, in the engine's order. */
export function arraysOf(input) {
  if (input === null || typeof input !== "object" || Array.isArray(input)) {
    throw new Error("input: a .poly text (or SVG, DXF, GeoJSON) or {vertices, segments, ...}");
  }
  for (const k of Object.keys(input)) {
    if (!ARRAY_KEYS.includes(k)) {
      throw new Error(`input: unknown key '${k}' (the keys: ${ARRAY_KEYS.join(", ")})`);
    }
  }
  if (input.vertices === undefined) throw new Error("input: 'vertices' is missing");
  const nAttr = Array.isArray(input.vertexAttributes) && Array.isArray(input.vertexAttributes[0])
    ? input.vertexAttributes[0].length : 0;
  return [
    flat(input.vertices, "vertices", 2, Float64Array, number),
    flat(input.segments, "segments", 2, Uint32Array, index),
    flat(input.holes, "holes", 2, Float64Array, number),
    flat(input.regions, "regions", 4, Float64Array, number),
    flat(input.vertexMarkers, "vertexMarkers", 1, Int32Array, integer),
    flat(input.segmentMarkers, "segmentMarkers", 1, Int32Array, integer),
    flat(input.vertexAttributes, "vertexAttributes", nAttr, Float64Array, number),
    flat(input.triangles, "triangles", 3, Uint32Array, index),
    flat(input.triangleAttributes, "triangleAttributes", 1, Float64Array, number),
    flat(input.triangleMaxArea, "triangleMaxArea", 1, Float64Array, number),
  ];
}

/** Parameters: an object in the one vocabulary (with `switches`, `ruppert`, `format`, ...),
 *  or a string of Triangle's switches. Returns [json, size function or undefined]. */
export function paramsOf(params) {
  // The mesh's own invariant check (a pass over the whole mesh) only when asked: `check:
  // true`, or Triangle's C.
  if (params === undefined || params === null) return [JSON.stringify({ check: false }), undefined];
  if (typeof params === "string") {
    return [JSON.stringify({ switches: params, check: /C/.test(params) }), undefined];
  }
  if (typeof params !== "object") throw new Error("params: an object or a string of Triangle's switches");
  const { size, signal, onProgress, chunk, ...rest } = params;
  for (const [k, v] of Object.entries(rest)) {
    if (typeof v === "number" && !Number.isFinite(v)) throw new Error(`params: ${k} is ${v}, not a finite number`);
  }
  if (rest.check === undefined) rest.check = typeof rest.switches === "string" && /C/.test(rest.switches);
  if (typeof size === "function") return [JSON.stringify(rest), size];
  return [JSON.stringify(size === undefined ? rest : { ...rest, size }), undefined];
}

/** An engine error as an `Error` (the wasm module throws them; a trap is wrapped). */
function wrap(e) {
  if (e instanceof Error && !(e instanceof WebAssembly.RuntimeError)) return e;
  if (e instanceof WebAssembly.RuntimeError) {
    return new Error(`refinery-mesh: the engine stopped on an internal error (${e.message}); please report the input`);
  }
  return new Error(String(e));
}

/** The synchronous `refine` over a loaded module. */
export function makeRefine(wasm) {
  return function refine(input, params) {
    const [json, size] = paramsOf(params);
    try {
      if (typeof input === "string") return wasm.refine_poly(input, json, size);
      if (input === null || typeof input !== "object") {
        throw new Error("input: a .poly text (or SVG, DXF, GeoJSON) or {vertices, segments, ...}");
      }
      return wasm.refine_arrays(...arraysOf(input), json, size);
    } catch (e) {
      throw wrap(e);
    }
  };
}

/** A job in steps (the worker's side): progress after every `chunk` steps. */
export function runJob(wasm, message, post) {
  const { input, json } = message;
  let job;
  try {
    job = typeof input === "string"
      ? new wasm.Job(input, ...arraysOf({ vertices: [] }), json)
      : new wasm.Job(undefined, ...arraysOf(input), json);
    const chunk = message.chunk || 20000;
    while (!job.advance(chunk)) post({ type: "progress", progress: job.progress() });
    const result = job.result();
    const transfer = [];
    const collect = (o) => {
      for (const v of Object.values(o)) {
        if (ArrayBuffer.isView(v)) transfer.push(v.buffer);
        else if (v && typeof v === "object" && !Array.isArray(v)) collect(v);
      }
    };
    collect(result);
    post({ type: "result", result }, transfer);
  } catch (e) {
    const err = wrap(e);
    post({ type: "error", message: err.message });
  } finally {
    if (job) job.free();
  }
}

/** `refineInWorker` over a way to start the package's worker. */
export function makeRefineInWorker(spawn) {
  return function refineInWorker(input, params, options = {}) {
    const opts = { ...(params && typeof params === "object" ? params : {}), ...options };
    const { signal, onProgress, chunk } = opts;
    return new Promise((resolve, reject) => {
      let json;
      try {
        if (params && typeof params === "object" && typeof params.size === "function") {
          throw new Error("size: a function cannot go to a worker; give an expression (size: \"0.02 + 0.1*x\")");
        }
        [json] = paramsOf(params);
        if (typeof input !== "string") arraysOf(input); // checked here, named here
        else if (input.length === 0) throw new Error("input: an empty text");
      } catch (e) {
        reject(e);
        return;
      }
      if (signal && signal.aborted) {
        reject(signal.reason instanceof Error ? signal.reason : abortError());
        return;
      }
      const w = spawn();
      let done = false;
      const end = () => {
        done = true;
        if (signal) signal.removeEventListener("abort", onAbort);
        w.terminate();
      };
      const onAbort = () => {
        if (done) return;
        end();
        reject(signal.reason instanceof Error ? signal.reason : abortError());
      };
      if (signal) signal.addEventListener("abort", onAbort);
      w.onMessage((m) => {
        if (done) return;
        if (m.type === "progress") {
          if (onProgress) onProgress(m.progress);
        } else if (m.type === "result") {
          end();
          resolve(m.result);
        } else if (m.type === "error") {
          end();
          reject(new Error(m.message));
        }
      });
      w.onError((e) => {
        if (done) return;
        end();
        reject(e instanceof Error ? e : new Error(String(e && e.message || e)));
      });
      w.post({ input, json, chunk });
    });
  };
}

function abortError() {
  const e = new Error("the refinement was cancelled");
  e.name = "AbortError";
  return e;
}
