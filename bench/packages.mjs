#!/usr/bin/env node
// The npm package refinery-mesh (its packed tarball, installed into a temporary project)
// against triangle-wasm 1.0.0 (Triangle 1.6 by Emscripten, from npm) in one Node process, on
// the same inputs with the same switches: the unit square at `pzq30a<A>` for about 1e3 and 1e4
// triangles (median times and their ratio), then the largest mesh each makes as the area
// bound halves (triangle-wasm's memory is fixed at 16 MB). Appends its summary, dated, to
// bench/results.md.
//   node bench/packages.mjs [--tarball dist/pack/refinery-mesh-0.1.0.tgz] [--no-record]
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { createRequire } from "node:module";
import { fileURLToPath, pathToFileURL } from "node:url";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..");
const args = process.argv.slice(2);
const at = (k) => (args.includes(k) ? args[args.indexOf(k) + 1] : undefined);
let tarball = at("--tarball");
if (!tarball) {
  execFileSync(path.join(ROOT, "scripts", "pack.sh"), ["npm"], { stdio: "inherit" });
  tarball = fs.readdirSync(path.join(ROOT, "dist", "pack")).filter((f) => f.startsWith("refinery-mesh-") && f.endsWith(".tgz"))
    .map((f) => path.join(ROOT, "dist", "pack", f))[0];
}
const proj = fs.mkdtempSync(path.join(os.tmpdir(), "refinery-bench-npm-"));
execFileSync("npm", ["init", "-y"], { cwd: proj, stdio: "ignore" });
execFileSync("npm", ["install", "--no-audit", "--no-fund", "--silent", path.resolve(tarball)], { cwd: proj, stdio: "inherit" });
const { refine } = await import(pathToFileURL(path.join(proj, "node_modules", "refinery-mesh", "node.js")).href);

// triangle-wasm under Node >= 18: its Emscripten loader fetches the wasm when `fetch` exists
// (and a file path cannot be fetched), so it is loaded with fetch hidden.
const require = createRequire(import.meta.url);
const T = require(path.join(ROOT, "node_modules", "triangle-wasm"));
const saved = globalThis.fetch;
globalThis.fetch = undefined;
await T.init(path.join(ROOT, "node_modules", "triangle-wasm", "triangle.out.wasm"));
globalThis.fetch = saved;

const SQUARE = { pointlist: [0, 0, 1, 0, 1, 1, 0, 1], segmentlist: [0, 1, 1, 2, 2, 3, 3, 0] };
const ARRAYS = { vertices: new Float64Array(SQUARE.pointlist), segments: new Uint32Array(SQUARE.segmentlist) };
const sw = (a) => `pzQq30a${a.toFixed(12).replace(/0+$/, "")}`;

function tw(a) {
  const input = T.makeIO(SQUARE), output = T.makeIO();
  try {
    const t0 = performance.now();
    T.triangulate(sw(a), input, output);
    return { ms: performance.now() - t0, triangles: output.numberoftriangles };
  } finally {
    T.freeIO(input, true);
    T.freeIO(output);
  }
}
function ours(a) {
  const t0 = performance.now();
  const m = refine(ARRAYS, sw(a));
  return { ms: performance.now() - t0, triangles: m.triangles.length / 3 };
}
const median = (xs) => [...xs].sort((x, y) => x - y)[Math.floor(xs.length / 2)];

const lines = [];
const say = (s) => { console.log(s); lines.push(s); };
say("size    switches                refinery-mesh         triangle-wasm         time ratio");
// The unit square at q30 makes about 1.58 / a triangles.
for (const [a, reps] of [[1.58e-3, 31], [1.58e-4, 11]]) {
  for (let i = 0; i < 3; i++) { ours(a); tw(a); } // warm-up (JIT, wasm tiers)
  const o = [], t = [];
  let no = 0, nt = 0;
  for (let i = 0; i < reps; i++) {
    const x = ours(a); o.push(x.ms); no = x.triangles;
    const y = tw(a); t.push(y.ms); nt = y.triangles;
  }
  say(`${String(Math.round(1.58 / a)).padEnd(7)} ${sw(a).padEnd(23)} ${String(no).padStart(7)} in ${median(o).toFixed(2).padStart(7)} ms  ${String(nt).padStart(7)} in ${median(t).toFixed(2).padStart(7)} ms  ${(median(o) / median(t)).toFixed(2)}`);
}
// The largest each makes: the area bound halved until a run fails (or 4e6 triangles).
let largestTw = 0, failTw = null;
for (let a = 1e-4; a > 1e-7; a /= 2) {
  try {
    largestTw = Math.max(largestTw, tw(a).triangles);
  } catch (e) {
    failTw = `${sw(a)}: ${String(e.message || e).split(".")[0]}`;
    break;
  }
}
let largestOurs = 0, failOurs = null;
for (let a = 1e-4; a > 2e-7; a /= 2) {
  try {
    largestOurs = Math.max(largestOurs, ours(a).triangles);
  } catch (e) {
    failOurs = `${sw(a)}: ${e.message}`;
    break;
  }
}
say(`largest mesh: refinery-mesh ${largestOurs} triangles${failOurs ? ` (failed at ${failOurs})` : " (every size tried, to a bound of 2e-7)"}; ` +
    `triangle-wasm ${largestTw} (failed at ${failTw ?? "none"})`);
fs.rmSync(proj, { recursive: true, force: true });
if (!args.includes("--no-record")) {
  let commit = "";
  try { commit = execFileSync("git", ["rev-parse", "--short", "HEAD"], { cwd: ROOT }).toString().trim(); } catch {}
  const stamp = new Date().toISOString().slice(0, 16) + "Z";
  fs.appendFileSync(path.join(ROOT, "bench", "results.md"),
    `\n## bench/packages.mjs (npm package against triangle-wasm 1.0.0, Node ${process.version}), ${stamp} (commit ${commit})\n\n\`\`\`\n${lines.join("\n")}\n\`\`\`\n`);
}
