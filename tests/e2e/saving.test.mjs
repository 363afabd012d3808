// Saving never fails silently (#18): with the browser's storage made to refuse the write (as
// a full localStorage does, QuotaExceededError), the app says so at once, offers the drawing
// as a .poly download, and the last drawing that was saved is still there after a reload.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import { startServer, launch, waitState, settled } from "./harness.mjs";

let server, browser;
before(async () => {
  server = await startServer();
  browser = await launch();
});
after(async () => {
  await browser?.close();
  server?.stop();
});

const TRIANGLE = "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 1\n0\n";
const PENTAGON = "5 2 0 0\n1 0 0\n2 2 0\n3 3 1\n4 1 3\n5 -1 1\n5 0\n1 1 2\n2 2 3\n3 3 4\n4 4 5\n5 5 1\n0\n";

test("a refused save is shown with a download, and the last saved drawing survives", async () => {
  const context = await browser.newContext({ viewport: { width: 1440, height: 900 },
    acceptDownloads: true });
  const page = await context.newPage();
  await page.goto(`${server.url}/index.html`);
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
