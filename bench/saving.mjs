// A drawing of 1e6 vertices (a wavy closed outline, coordinates in the hundreds) imported into
// the full app (index.html, the built bundle, headless Chromium) is saved (to IndexedDB: its
// encoded form is about 36 MB) and is there after a reload: `node bench/saving.mjs [N]`.
// Prints the marker localStorage holds, the save's error (none), the times to save and to
// restore, and whether a vertex came back exactly. Not in the test suite (it takes minutes).
import { startServer, launch, waitState } from "../tests/e2e/harness.mjs";
const server = await startServer(); const browser = await launch();
const n = Number(process.argv[2] || 1000000);
const probe = Math.floor(0.654321 * n);
const lines = [`${n} 2 0 0`];
for (let i = 0; i < n; i++) {
  const t = (2 * Math.PI * i) / n;
  const r = 300 + 20 * Math.sin(7 * t) + 5 * Math.cos(31 * t);
  lines.push(`${i + 1} ${(r * Math.cos(t)).toFixed(6)} ${(r * Math.sin(t)).toFixed(6)}`);
}
lines.push(`${n} 0`);
for (let i = 0; i < n; i++) lines.push(`${i + 1} ${i + 1} ${((i + 1) % n) + 1}`);
lines.push("0");
const poly = lines.join("\n") + "\n";
const context = await browser.newContext({ viewport: { width: 1440, height: 900 } });
const page = await context.newPage();
await page.goto(`${server.url}/index.html`);
await waitState(page, (t) => t.started && t.frames >= 2, "the app");
const t0 = Date.now();
await page.evaluate((t) => window.refinery.importText("million.poly", t), poly);
let s = await waitState(page, (t) => t.input_vertices === n, "the import", 600000);
await page.waitForFunction(() => (localStorage.getItem("refinery.document.v2") || "").startsWith("indexeddb:"), null, { timeout: 600000 });
const marker = await page.evaluate(() => localStorage.getItem("refinery.document.v2"));
s = await waitState(page, (t) => t.frames > s.frames, "a frame", 600000);
console.log("saved", marker, "save_error", s.save_error, "after", Date.now() - t0, "ms");
const v = s.drawing.vertices[probe];
await page.reload();
const t1 = Date.now();
s = await waitState(page, (t) => t.started && t.input_vertices === n, "back after reload", 600000);
console.log("restored", s.input_vertices, "vertices,", s.input_segments, "segments, in", Date.now() - t1, "ms; same vertex:", JSON.stringify(s.drawing.vertices[probe]) === JSON.stringify(v));
await browser.close(); server.stop();
