// Where a frame of panning goes: `node bench/pan-profile.mjs [AREA]` mounts a widget of the
// square with a hole (30 degrees, AREA, default 8e-6: ~1.8e5 triangles), runs it to the end,
// pans with the right button for 60 moves under the CDP sampling profiler, and prints the
// median frame CPU time (eframe's), the WebGL calls per frame (and the bytes of bufferData),
// and the functions with the most self and inclusive time. Function names need a bundle
// built with them: `KEEP_NAMES=1 scripts/build-web.sh`.
import { startServer, launch, panWidget, SQUARE_WITH_HOLE as POLY } from "../tests/e2e/harness.mjs";
const area = Number(process.argv[2] || 8e-6);
const server = await startServer();
const browser = await launch();
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  await page.addInitScript(() => {
    window.__gl = {};
    const P = WebGL2RenderingContext.prototype;
    for (const k of ["getParameter", "getError", "getShaderParameter", "copyTexImage2D", "drawElements", "drawArrays", "bufferData", "scissor", "bufferSubData", "texSubImage2D", "useProgram", "bindTexture", "bindBuffer", "bindVertexArray", "uniform1i", "uniform2f", "viewport", "enable", "disable", "blendFuncSeparate", "activeTexture", "clear", "colorMask", "vertexAttribPointer", "enableVertexAttribArray"]) {
      const f = P[k];
      P[k] = function (...a) { window.__gl[k] = (window.__gl[k] || 0) + 1; if (k === "bufferData" && a[1] && a[1].byteLength !== undefined) { window.__gl.bytes = (window.__gl.bytes || 0) + a[1].byteLength; } return f.apply(this, a); };
    }
    // With __clips set: the bytes of bufferData per scissor rectangle (egui's clip rects:
    // one per panel), for one frame.
    const sc = P.scissor, bd = P.bufferData;
    let clip = "";
    P.scissor = function (...a) { clip = a.join(","); return sc.apply(this, a); };
    P.bufferData = function (...a) {
      if (window.__clips && a[1] && a[1].byteLength !== undefined) {
        window.__clips[clip] = (window.__clips[clip] || 0) + a[1].byteLength;
      }
      return bd.apply(this, a);
    };
  });
  await page.goto(`${server.url}/bench/app.html`);
  await page.waitForFunction(() => window.Refinery, null, { timeout: 60000 });
  await page.evaluate(() => window.Refinery.ready);
  await page.evaluate(async ([poly, area]) => {
    const el = document.getElementById("w");
    const w = await window.Refinery.mount(el, { poly, angle: 30, area: String(area), budget: 2000000, height: 700, gpu: "auto" });
    await new Promise((res) => { const f = () => (w.state().frames > 2 ? res() : setTimeout(f, 20)); f(); });
    w.run();
    await new Promise((res) => { const f = () => (w.state().done ? res() : setTimeout(f, 20)); f(); });
  }, [POLY, area]);
  const st = await page.evaluate(() => document.getElementById("w").refinery.state());
  const cdp = await page.context().newCDPSession(page);
  let g0, fr0, g1, fr1, profile;
  const times = await panWidget(page, "w", 60, [2, 1], async (moves) => {
    g0 = await page.evaluate(() => ({ ...window.__gl }));
    fr0 = await page.evaluate(() => document.getElementById("w").refinery.state().frames);
    await cdp.send("Profiler.enable");
    await cdp.send("Profiler.setSamplingInterval", { interval: 100 });
    await cdp.send("Profiler.start");
    await moves();
    ({ profile } = await cdp.send("Profiler.stop"));
    g1 = await page.evaluate(() => ({ ...window.__gl }));
    fr1 = await page.evaluate(() => document.getElementById("w").refinery.state().frames);
  });
  // One frame of panning more, its upload bytes by clip rectangle (x,y,w,h in pixels).
  await panWidget(page, "w", 2, [2, 1], async (moves) => {
    await moves();
    await page.evaluate(() => { window.__clips = {}; });
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const clips = await page.evaluate(() => { const c = window.__clips; window.__clips = null; return c; });
    console.log("bufferData bytes of one frame by clip rectangle:",
      Object.entries(clips).sort((a, b) => b[1] - a[1]).map(([k, v]) => `${k}: ${v}`).join("; "));
  });
  console.log("frames", fr1 - fr0, Object.keys(g1).map((k) => `${k} ${((g1[k] - (g0[k] || 0)) / (fr1 - fr0)).toFixed(1)}`).join(", "));
  times.sort((a, b) => a - b);
  console.log("frame_cpu_ms median", times[times.length >> 1], "draw", st.draw);
  // self time per function
  const byId = new Map(profile.nodes.map((n) => [n.id, n]));
  const self = new Map();
  const dt = profile.timeDeltas;
  for (let i = 0; i < profile.samples.length; i++) {
    const n = byId.get(profile.samples[i]);
    const k = n.callFrame.functionName || `(${n.callFrame.url.split("/").pop()})`;
    self.set(k, (self.get(k) || 0) + (dt[i] || 0));
  }
  // inclusive time: build parent map
  const parent = new Map();
  for (const n of profile.nodes) for (const c of n.children || []) parent.set(c, n.id);
  const incl = new Map();
  for (let i = 0; i < profile.samples.length; i++) {
    const seen = new Set();
    let id = profile.samples[i];
    while (id !== undefined) {
      const k = byId.get(id).callFrame.functionName;
      if (!seen.has(k)) { incl.set(k, (incl.get(k) || 0) + (dt[i] || 0)); seen.add(k); }
      id = parent.get(id);
    }
  }
  const total = dt.reduce((a, b) => a + b, 0);
  console.log("total ms", total / 1000);
  const top = [...self.entries()].sort((a, b) => b[1] - a[1]).slice(0, 35);
  for (const [k, v] of top) console.log("self", (v / 1000).toFixed(1).padStart(8), k.slice(0, 140));
  const topi = [...incl.entries()].sort((a, b) => b[1] - a[1]).slice(0, 60);
  for (const [k, v] of topi) console.log("incl", (v / 1000).toFixed(1).padStart(8), k.slice(0, 140));
} finally {
  await browser.close();
  server.stop();
}
