// Foundation smoke test: the app starts in headless Chromium, draws the sample mesh, pans and
// zooms, and shows a readable message when it panics.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { startServer, launch, state, waitState, artifact } from "./harness.mjs";

let server, browser;
before(async () => {
  server = await startServer();
  browser = await launch();
});
after(async () => {
  await browser?.close();
  server?.stop();
});

async function openApp() {
  const page = await browser.newPage({ viewport: { width: 1000, height: 700 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(`${server.url}/index.html`);
  const s = await waitState(page, (s) => s.started && s.triangles > 0, "the app to start");
  return { page, s, errors };
}

test("the sample PSLG is triangulated and drawn", async () => {
  const { page, s, errors } = await openApp();
  assert.equal(s.panicked, false);
  // The square with a square hole: 8 vertices; its CDT restricted to the domain has 8
  // triangles (V + 2h - 2 with h = 1 hole).
  assert.equal(s.step, 0);
  assert.equal(s.input_vertices, 8);
  assert.equal(s.vertices, 8);
  assert.equal(s.triangles, 8);
  assert.equal(s.error, null);
  await page.screenshot({ path: artifact("smoke-start.png") });
  assert.deepEqual(errors, [], "no error on the page");
  await page.close();
});

test("dragging pans and the wheel zooms the canvas", async () => {
  const { page, s, errors } = await openApp();
  const before = s.view;
  // The canvas fills the area right of the parameter panel.
  await page.mouse.move(640, 360);
  await page.mouse.down();
  await page.mouse.move(540, 300, { steps: 8 });
  await page.mouse.up();
  const panned = await waitState(page, (t) => t.view.center_x !== before.center_x,
    "the view to pan");
  // Dragged left and up: the world point at the centre moves right (+x) and down (-y).
  assert.ok(panned.view.center_x > before.center_x, JSON.stringify(panned.view));
  assert.ok(panned.view.center_y < before.center_y, JSON.stringify(panned.view));
  assert.equal(panned.view.scale, before.scale);
  await page.mouse.move(640, 360);
  await page.mouse.wheel(0, -300);
  const zoomed = await waitState(page, (t) => t.view.scale > before.scale * 1.05, "zoom in");
  assert.ok(zoomed.view.scale > before.scale);
  await page.screenshot({ path: artifact("smoke-panned.png") });
  assert.deepEqual(errors, [], "no error on the page");
  await page.close();
});

test("keyboard shortcuts step forward and back through the refinement", async () => {
  const { page, errors } = await openApp();
  await page.mouse.click(640, 360); // focus the canvas
  for (let i = 0; i < 3; i++) {
    await page.keyboard.press("ArrowRight");
  }
  const s3 = await waitState(page, (t) => t.step === 3, "three steps");
  assert.ok(s3.last_event_kind, JSON.stringify(s3));
  assert.ok(s3.triangles > 8, "steps insert vertices");
  await page.screenshot({ path: artifact("smoke-stepped.png") });
  await page.keyboard.press("ArrowLeft");
  const s2 = await waitState(page, (t) => t.step === 2, "one step back");
  await page.keyboard.press("End");
  const done = await waitState(page, (t) => t.done, "run to the end");
  assert.ok(done.triangles > s2.triangles);
  assert.equal(done.error, null);
  await page.keyboard.press("Home");
  await waitState(page, (t) => t.step === 0 && t.triangles === 8, "reset to the CDT");
  assert.deepEqual(errors, [], "no error on the page");
  await page.close();
});

test("a panic shows a readable message instead of a frozen canvas", async () => {
  const { page } = await openApp();
  await page.evaluate(() => window.refinery.panicForTest());
  await page.waitForSelector("#panic", { state: "visible", timeout: 30000 });
  const text = await page.textContent("#panic_message");
  assert.match(text, /panic requested for testing/);
  const s = await state(page);
  assert.equal(s.panicked, true);
  await page.screenshot({ path: artifact("smoke-panic.png") });
  await page.close();
});
