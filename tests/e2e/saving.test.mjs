// Saving never fails silently (#18): with the browser's storage made to refuse the write (as
// a full localStorage does, QuotaExceededError), the app says so at once, offers the drawing
// as a .poly download, and the last drawing that was saved is still there after a reload.
import { test } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import { useBrowser, waitState, settled, dropFile } from "./harness.mjs";

const env = useBrowser();

const TRIANGLE = "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 1\n0\n";
const PENTAGON = "5 2 0 0\n1 0 0\n2 2 0\n3 3 1\n4 1 3\n5 -1 1\n5 0\n1 1 2\n2 2 3\n3 3 4\n4 4 5\n5 5 1\n0\n";

test("a refused save is shown with a download, and the last saved drawing survives", async () => {
  const context = await env.browser.newContext({ viewport: { width: 1440, height: 900 },
    acceptDownloads: true });
  const page = await context.newPage();
  await page.goto(`${env.server.url}/index.html`);
  await waitState(page, (t) => t.started && t.frames >= 2, "the app");
  // A drawing that saves.
  await page.evaluate((t) => window.refinery.importText("triangle.poly", t), TRIANGLE);
  let s = await waitState(page, (t) => t.input_vertices === 3, "the triangle");
  assert.equal(s.save_error, null);
  const saved = s.drawing;
  // The storage refuses from now on, as a full one does.
  await page.evaluate(() => {
    Storage.prototype.setItem = function () {
      throw new DOMException("The quota has been exceeded.", "QuotaExceededError");
    };
  });
  await page.evaluate((t) => window.refinery.importText("pentagon.poly", t), PENTAGON);
  s = await waitState(page, (t) => t.input_vertices === 5 && t.save_error, "the refused save");
  assert.match(s.save_error, /Not saved/);
  assert.match(s.save_error, /5 vertices/);
  // The way to keep it: a .poly of the drawing shown.
  s = await settled(page, (t) => t.widgets["Download .poly"], (t) => t.widgets["Download .poly"],
    "the download button");
  const [x, y, w, h] = s.widgets["Download .poly"];
  const [download] = await Promise.all([page.waitForEvent("download"),
    page.mouse.click(x + w / 2, y + h / 2)]);
  const text = fs.readFileSync(await download.path(), "utf8");
  assert.equal(text.split("\n").find((l) => l.trim() && !l.startsWith("#")).trim().split(/\s+/)[0], "5");
  // After a reload (the storage works again), the last drawing that was saved is there.
  await page.reload();
  s = await waitState(page, (t) => t.started && t.frames >= 2, "the app after the reload");
  assert.deepEqual(s.drawing, saved, "the triangle, the last good save");
  assert.equal(s.save_error, null);
  await context.close();
});

test("a drawing of 1e5 vertices is saved and is there after a reload", async () => {
  const n = 100000;
  const poly = wavy(n);
  const context = await env.browser.newContext({ viewport: { width: 1440, height: 900 } });
  const page = await context.newPage();
  await page.goto(`${env.server.url}/index.html`);
  await waitState(page, (t) => t.started && t.frames >= 2, "the app");
  await page.evaluate((t) => window.refinery.importText("big.poly", t), poly);
  let s = await waitState(page, (t) => t.input_vertices === n && t.triangles > 0, "the import",
    180000);
  // Saved where it fits: in localStorage itself, or (above 3.5 million characters) in
  // IndexedDB with localStorage naming it once the write is confirmed.
  await page.waitForFunction(() => (localStorage.getItem("refinery.document.v2") || "").length > 0,
    null, { timeout: 120000 });
  s = await waitState(page, (t) => t.frames > s.frames, "a frame after the save");
  assert.equal(s.save_error, null, "saved");
  const first = s.drawing.vertices[12345];
  await page.reload();
  s = await waitState(page, (t) => t.started && t.input_vertices === n, "the drawing after the reload",
    180000);
  assert.equal(s.input_segments, n);
  assert.deepEqual(s.drawing.vertices[12345], first);
  await context.close();
});

/** A wavy closed outline of n vertices, coordinates in the hundreds (a user's dropped file). */
function wavy(n) {
  const lines = [`${n} 2 0 0`];
  for (let i = 0; i < n; i++) {
    const t = (2 * Math.PI * i) / n;
    const r = 300 + 20 * Math.sin(7 * t) + 5 * Math.cos(31 * t);
    lines.push(`${i + 1} ${(r * Math.cos(t)).toFixed(6)} ${(r * Math.sin(t)).toFixed(6)}`);
  }
  lines.push(`${n} 0`);
  for (let i = 0; i < n; i++) lines.push(`${i + 1} ${i + 1} ${((i + 1) % n) + 1}`);
  lines.push("0");
  return lines.join("\n") + "\n";
}

const LOCAL_KEY = "refinery.document.v2";

test("a drawing too large for localStorage (2e5 vertices) is kept in IndexedDB across a reload", async () => {
  const n = 200000;
  const context = await env.browser.newContext({ viewport: { width: 1440, height: 900 } });
  const page = await context.newPage();
  await page.goto(`${env.server.url}/index.html`);
  await waitState(page, (t) => t.started && t.frames >= 2, "the app");
  await page.evaluate((t) => window.refinery.importText("huge.poly", t), wavy(n));
  let s = await waitState(page, (t) => t.input_vertices === n && t.triangles > 0, "the import",
    240000);
  // The write is confirmed when localStorage names the database copy.
  await page.waitForFunction((k) => (localStorage.getItem(k) || "").startsWith("indexeddb:"),
    LOCAL_KEY, { timeout: 120000 });
  s = await waitState(page, (t) => t.frames > s.frames, "a frame after the write");
  assert.equal(s.save_error, null, "saved");
  const first = s.drawing.vertices[123456];
  await page.reload();
  s = await waitState(page, (t) => t.started && t.input_vertices === n,
    "the drawing back from IndexedDB after the reload", 240000);
  assert.equal(s.input_segments, n);
  assert.deepEqual(s.drawing.vertices[123456], first);
  await context.close();
});

test("a refused database write is shown, and the last saved drawing survives", async () => {
  const context = await env.browser.newContext({ viewport: { width: 1440, height: 900 } });
  const page = await context.newPage();
  await page.goto(`${env.server.url}/index.html`);
  await waitState(page, (t) => t.started && t.frames >= 2, "the app");
  await page.evaluate((t) => window.refinery.importText("triangle.poly", t), TRIANGLE);
  let s = await waitState(page, (t) => t.input_vertices === 3, "the triangle");
  const saved = s.drawing;
  // The database refuses, as a full one does.
  await page.evaluate(() => {
    window.refineryStore.put = () =>
      Promise.reject(new DOMException("The quota has been exceeded.", "QuotaExceededError"));
  });
  const n = 200000;
  await page.evaluate((t) => window.refinery.importText("huge.poly", t), wavy(n));
  s = await waitState(page, (t) => t.input_vertices === n && t.save_error, "the refused save",
    240000);
  assert.match(s.save_error, /could not be stored in the browser's database/);
  assert.match(s.save_error, /quota has been exceeded/);
  assert.match(s.save_error, /200000 vertices/);
  assert.equal(await page.evaluate((k) => localStorage.getItem(k).startsWith("indexeddb:"), LOCAL_KEY),
    false, "localStorage still holds the triangle");
  await page.reload();
  s = await waitState(page, (t) => t.started && t.frames >= 2, "the app after the reload");
  assert.deepEqual(s.drawing, saved, "the triangle, the last good save");
  await context.close();
});

test("a 100,000-vertex drawing dropped on the app survives a reload made as soon as it shows", async () => {
  const n = 100000;
  const context = await env.browser.newContext({ viewport: { width: 1440, height: 900 } });
  const page = await context.newPage();
  await page.goto(`${env.server.url}/index.html`);
  await waitState(page, (t) => t.started && t.frames >= 2, "the app");
  // Dropped as the browser delivers a file: a DataTransfer on the canvas.
  await dropFile(page, "big.poly", wavy(n));
  // The moment the drawing shows, reload: it is kept (stored before it is shown; until then
  // the status line says it is being saved).
  const shown = await waitState(page, (t) => t.input_vertices === n, "the dropped drawing", 240000);
  const first = shown.drawing.vertices[54321];
  await page.reload();
  const s = await waitState(page, (t) => t.started && t.input_vertices === n,
    "the dropped drawing after the reload", 240000);
  assert.equal(s.input_segments, n);
  assert.deepEqual(s.drawing.vertices[54321], first);
  await context.close();
});
