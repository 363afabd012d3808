// The debugger and the lessons in headless Chromium: a breakpoint on "circumcenter rejected"
// lands on the engine's first rejection; screenshots of the flow graph and the radius
// timeline, and of three lessons; a lesson embedded in a page opens at its first step.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { startServer, launch, state, waitState, artifact, clickWidget, toScreen } from "./harness.mjs";

let server, browser;
before(async () => {
  server = await startServer();
  browser = await launch();
});
after(async () => {
  await browser?.close();
  server?.stop();
});


test("breakpoint, flow graph, radius timeline, lessons", async () => {
  const context = await browser.newContext({ viewport: { width: 1400, height: 900 } });
  const page = await context.newPage();
  await page.goto(`${server.url}/index.html`);
  await waitState(page, (s) => s.started && s.frames > 1, "the app to start");
  await clickWidget(page, "Debugger");
  await clickWidget(page, "Run to breakpoint");
  const s = await waitState(page, (t) => t.last_event_kind === "reject", "the breakpoint");
  assert.ok(s.step > 0);
  assert.match(s.message, new RegExp(`Breakpoint at step ${s.step}:`));
  await page.screenshot({ path: artifact("debugger-flow-graph-and-radii.png") });
  // It is the first rejection: stepping back one step at a time to the CDT, no earlier
  // step is a rejection.
  await page.mouse.click(s.canvas[0] + s.canvas[2] / 2, s.canvas[1] + s.canvas[3] / 2);
  for (let k = s.step - 1; k >= 1; k--) {
    await page.keyboard.press("ArrowLeft");
    const t = await waitState(page, (x) => x.step === k, `step ${k}`);
    assert.notEqual(t.last_event_kind, "reject", `step ${k} is an earlier rejection`);
  }
  await clickWidget(page, "Lessons");
  for (const name of ["A rejected circumcenter", "The Terminator declines a split",
    "Mutual encroachment and concentric shells"]) {
    const key = `lesson: ${name}`;
    await waitState(page, (t) => t.widgets && t.widgets[key], `the lesson entry "${name}"`);
    await clickWidget(page, key);
    const t = await waitState(page, (x) => x.message && x.message.includes(name), `lesson ${name}`);
    assert.ok(t.triangles > 0);
    await page.screenshot({ path: artifact(`lesson-${name.replace(/\W+/g, "-").toLowerCase()}.png`) });
  }
  await context.close();
});

test("a lesson embedded in a page opens at its first step", async () => {
  const page = await browser.newPage({ viewport: { width: 1000, height: 900 } });
  await page.goto(`${server.url}/web/course.html`);
  await page.waitForFunction(() => {
    const el = document.getElementById("lesson");
    return el && el.refinery && el.refinery.state().frames > 0;
  }, null, { timeout: 60000 });
  const s = await page.evaluate(() => document.getElementById("lesson").refinery.state());
  assert.ok(s.step > 0, "the lesson starts where its event is next");
  await page.evaluate(() => document.getElementById("lesson").refinery.step(1));
  await page.waitForFunction(() => document.getElementById("lesson").refinery.state().last_event_kind === "reject",
    null, { timeout: 20000 });
  await page.close();
});
