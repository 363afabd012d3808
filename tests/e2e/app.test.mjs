// The interactive app in headless Chromium, driven by real clicks on its widgets (their
// rectangles come from window.refinery.state().widgets) and on the canvas: draw a PSLG,
// choose lenses, step until a circumcenter is rejected and check that what is highlighted is
// what the engine reports, run to the end and check the statistics, reload and check that
// the drawing survived.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { startServer, launch, state, waitState, artifact, clickWidget, toScreen, appTimePast,
  framesAfter } from "./harness.mjs";

let server, browser;
before(async () => {
  server = await startServer();
  browser = await launch();
});
after(async () => {
  await browser?.close();
  server?.stop();
});



test("draw, choose lenses, step to a rejection, run, reload", async () => {
  const context = await browser.newContext({ viewport: { width: 1280, height: 860 } });
  const page = await context.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(`${server.url}/index.html`);
  await waitState(page, (s) => s.started && s.triangles > 0, "the app to start");

  // An empty canvas (File menu), then the polygon tool.
  await clickWidget(page, "File");
  await clickWidget(page, "Empty canvas"); // waits for the menu's settled layout
  let s = await waitState(page, (t) => t.input_vertices === 0, "an empty drawing");
  await clickWidget(page, "Polygon");
  s = await waitState(page, (t) => t.tool === "Polygon", "the polygon tool");

  // A nonconvex polygon, clicked corner by corner; clicking the first corner closes it.
  const corners = [[0.05, 0.05], [0.95, 0.1], [0.9, 0.6], [0.55, 0.45], [0.5, 0.95], [0.08, 0.8]];
  for (const c of corners) {
    const [x, y] = toScreen(s, c);
    const before = await state(page);
    await page.mouse.click(x, y);
    // Not a double click: egui takes two clicks within 0.3 s of its clock as one, so the
    // next corner waits until the app's own time has moved on from the frame of this click
    // (conditions on the export).
    const clicked = await framesAfter(page, before.frames, 2); // a frame with the press in it, or later
    await appTimePast(page, clicked.time, 0.35);
  }
  const [fx, fy] = toScreen(s, corners[0]);
  await page.mouse.click(fx, fy);
  s = await waitState(page, (t) => t.input_segments === corners.length, "the closed polygon");
  assert.equal(s.input_vertices, corners.length);
  assert.equal(s.error, null);
  for (let i = 0; i < corners.length; i++) {
    const v = s.drawing.vertices[i];
    assert.ok(Math.abs(v.x - corners[i][0]) < 0.01 && Math.abs(v.y - corners[i][1]) < 0.01,
      `corner ${i}: ${JSON.stringify(v)}`);
  }
  await page.screenshot({ path: artifact("app-drawn.png") });

  // Lenses.
  await clickWidget(page, "diametral lenses");
  s = await waitState(page, (t) => t.encroachment === "DiametralLens", "lenses");
  assert.equal(s.step, 0, "a parameter change restarts from the CDT");

  // Step until a circumcenter is rejected.
  let rejected = null;
  for (let i = 0; i < 400 && !rejected; i++) {
    const step = s.step;
    await clickWidget(page, "Step");
    s = await waitState(page, (t) => t.step === step + 1, `step ${step + 1}`);
    if (s.last_event_kind === "reject") rejected = s;
  }
  assert.ok(rejected, "a circumcenter is rejected within 400 steps");
  const ev = rejected.last_event_data.RejectCircumcenter;
  const hl = rejected.highlight;
  assert.equal(hl.kind, "reject");
  assert.deepEqual(hl.rejected, [ev.at.x, ev.at.y], "the open circle is the rejected vertex");
  assert.deepEqual(hl.triangle, ev.tri, "the bad triangle drawn is the engine's");
  const declined = new Set((ev.declined || []).map((d) => d.subsegment.ends.join("-")));
  const expected = ev.encroached.map((e) => e.ends).filter((e) => !declined.has(e.join("-")));
  assert.deepEqual(hl.encroached, expected, "the encroached subsegments drawn");
  assert.equal(hl.region, "lens", "with lenses, the lens is drawn");
  await page.screenshot({ path: artifact("app-rejected.png") });

  // Run to the end; the statistics agree with the mesh.
  await clickWidget(page, "Run to end");
  s = await waitState(page, (t) => t.done && !t.running, "the end of the refinement", 120000);
  // The log follows: its rows in view include the last step.
  s = await waitState(page, (t) => t.log_rows[0] <= t.step && t.step <= t.log_rows[1],
    `the log to show step ${s.step}`);
  assert.ok(s.log_rows[0] > 1, `the log scrolled (rows ${s.log_rows}, step ${s.step})`);
  await clickWidget(page, "Statistics");
  s = await waitState(page, (t) => t.stats, "the statistics tab");
  assert.ok(s.stats, JSON.stringify(s));
  assert.equal(s.stats.triangles, s.triangles);
  assert.equal(s.stats.vertices, s.vertices);
  assert.equal(s.stats.below_bound, 0, JSON.stringify(s.stats));
  assert.ok(s.stats.min_angle >= s.min_angle_param - 1e-9, JSON.stringify(s.stats));
  assert.equal(s.stats.histogram.reduce((a, b) => a + b, 0), s.triangles);
  assert.equal(s.stats.stop, "converged");
  await page.screenshot({ path: artifact("app-finished.png") });

  // Reload: the drawing (and the lens setting) survive.
  const drawn = s.drawing;
  await page.reload();
  s = await waitState(page, (t) => t.started && t.frames > 2, "the app to restart");
  assert.deepEqual(s.drawing, drawn, "the drawing survived the reload");
  assert.equal(s.encroachment, "DiametralLens");
  await page.screenshot({ path: artifact("app-reloaded.png") });
  assert.deepEqual(errors, []);
  await context.close();
});

test("an invalid drawing shows the culprit and the app keeps working", async () => {
  const context = await browser.newContext({ viewport: { width: 1280, height: 860 } });
  const page = await context.newPage();
  await page.goto(`${server.url}/index.html`);
  await waitState(page, (s) => s.started, "the app to start");
  // A .poly whose segment names a missing vertex: the import is refused with its line.
  await page.evaluate(() => window.refinery.importText("bad.poly",
    "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n2 0\n1 1 2\n2 2 9\n0\n"));
  let s = await waitState(page, (t) => t.message && t.message.includes("bad.poly"), "the message");
  assert.match(s.message, /line 7/);
  assert.match(s.message, /unchanged/);
  // A valid file replaces the drawing; undo brings the old one back.
  const before = s.drawing;
  await page.evaluate(() => window.refinery.importText("tri.poly",
    "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 1\n0\n"));
  s = await waitState(page, (t) => t.input_vertices === 3, "the import");
  await clickWidget(page, "Undo");
  s = await waitState(page, (t) => t.input_vertices === before.vertices.length, "undo");
  assert.deepEqual(s.drawing, before);
  await context.close();
});

test("after a crash, Reload brings the drawing back", async () => {
  const context = await browser.newContext({ viewport: { width: 1100, height: 760 } });
  const page = await context.newPage();
  await page.goto(`${server.url}/index.html`);
  await waitState(page, (s) => s.started && s.frames > 1, "the app to start");
  // An edit: a pentagon imported as the drawing (saved right after the edit).
  await page.evaluate(() => window.refinery.importText("pent.poly",
    "5 2 0 0\n1 0 0\n2 2 0\n3 2.5 1.5\n4 1 2.5\n5 -0.5 1.5\n5 0\n1 1 2\n2 2 3\n3 3 4\n4 4 5\n5 5 1\n0\n"));
  const before = await waitState(page, (t) => t.input_vertices === 5, "the import");
  // Crash: the page shows the message and a Reload button.
  await page.evaluate(() => window.refinery.panicForTest());
  await page.waitForSelector("#panic", { state: "visible", timeout: 20000 });
  const msg = await page.textContent("#panic_message");
  assert.match(msg, /panic requested for testing/);
  await Promise.all([page.waitForNavigation(), page.click("#panic_reload")]);
  const after = await waitState(page, (t) => t.started && t.frames > 1, "the app after reload");
  assert.deepEqual(after.drawing, before.drawing, "the drawing survived the crash");
  await page.screenshot({ path: artifact("app-after-crash.png") });
  await context.close();
});
