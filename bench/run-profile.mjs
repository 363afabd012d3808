// Where a widget's Run to end goes: `node bench/run-profile.mjs [AREA]` mounts the square
// with a hole (30 degrees, AREA, default 1.4e-6: ~1e6 triangles), runs it to the end twice
// (warming the page's wasm memory), then a third time under the CDP sampling profiler, and
// prints the run's time and frames and the functions with the most self and inclusive time
// (WebGL calls by name; wasm functions by name with `KEEP_NAMES=1 scripts/build-web.sh`).
import { startServer, launch, SQUARE_WITH_HOLE as POLY } from "../tests/e2e/harness.mjs";
const area = Number(process.argv[2] || 1.4e-6);
const server = await startServer();
const browser = await launch();
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  await page.goto(`${server.url}/bench/app.html`);
  await page.waitForFunction(() => window.Refinery, null, { timeout: 60000 });
  await page.evaluate(() => window.Refinery.ready);
  for (let k = 0; k < 2; k++) await page.evaluate(async ([poly, area]) => {
    const el = document.getElementById("w"); el.innerHTML = ""; delete el.refinery;
    const w = await window.Refinery.mount(el, { poly, angle: 30, area: String(area), budget: 2000000, height: 700, gpu: "auto" });
    await new Promise((res) => { const f = () => (w.state().frames > 2 ? res() : setTimeout(f, 20)); f(); });
    w.run(); await new Promise((res) => { const f = () => (w.state().done ? res() : setTimeout(f, 20)); f(); });
    w.destroy();
  }, [POLY, area]);
  await page.evaluate(async ([poly, area]) => {
    const el = document.getElementById("w"); el.innerHTML = ""; delete el.refinery;
    window.__w = await window.Refinery.mount(el, { poly, angle: 30, area: String(area), budget: 2000000, height: 700, gpu: "auto" });
    await new Promise((res) => { const f = () => (window.__w.state().frames > 2 ? res() : setTimeout(f, 20)); f(); });
  }, [POLY, area]);
  const cdp = await page.context().newCDPSession(page);
  await cdp.send("Profiler.enable");
  await cdp.send("Profiler.setSamplingInterval", { interval: 200 });
  await cdp.send("Profiler.start");
  const r = await page.evaluate(async () => {
    const w = window.__w; const f0 = w.state().frames;
    const t0 = performance.now(); w.run();
    let s; await new Promise((res) => { const f = () => { s = w.state(); if (s.done) res(); else setTimeout(f, 20); }; f(); });
    return { ms: performance.now() - t0, frames: s.frames - f0, tris: s.triangles };
  });
  const { profile } = await cdp.send("Profiler.stop");
  console.log(JSON.stringify(r));
  const byId = new Map(profile.nodes.map((n) => [n.id, n]));
  const parent = new Map();
  for (const n of profile.nodes) for (const c of n.children || []) parent.set(c, n.id);
  const self = new Map(), incl = new Map();
  const dt = profile.timeDeltas;
  for (let i = 0; i < profile.samples.length; i++) {
    const n = byId.get(profile.samples[i]);
    const k = n.callFrame.functionName || `(${n.callFrame.url.split("/").pop()})`;
    self.set(k, (self.get(k) || 0) + (dt[i] || 0));
    const seen = new Set(); let id = profile.samples[i];
    while (id !== undefined) { const kk = byId.get(id).callFrame.functionName; if (!seen.has(kk)) { incl.set(kk, (incl.get(kk) || 0) + (dt[i] || 0)); seen.add(kk); } id = parent.get(id); }
  }
  for (const [k, v] of [...self.entries()].sort((a, b) => b[1] - a[1]).slice(0, 25)) console.log("self", (v / 1000).toFixed(1).padStart(8), k.slice(0, 130));
  for (const [k, v] of [...incl.entries()].sort((a, b) => b[1] - a[1]).slice(0, 70)) console.log("incl", (v / 1000).toFixed(1).padStart(8), k.slice(0, 130));
} finally { await browser.close(); server.stop(); }
