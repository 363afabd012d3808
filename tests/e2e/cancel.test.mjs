// Cancel (#18): a long run to the end, stopped with the Cancel button as a user clicks it,
// stops where it is and leaves a consistent state: not done, the timeline recorded up to
// the step shown, one more step and a second run to the end go on from there and end in the
// same mesh as the engine alone (`Refinery.refine`, same job, same page); seeking back to
// the cancelled step shows the same mesh again. Then `widget.cancel()` (the JS API) stops a
// second long run the same way.
//
// The job has ~1e6 triangles and the page's CPU is throttled 16x (Chromium's emulation) while
// the run goes, so that it spans many frames: a run's slice is at most 1 s of wall time a
// frame, and the engine's work takes ~20 s of it throttled, however fast the machine is (a
// loaded machine only makes it longer). The click, sent right after a state export that
// shows the run going, lands in one of the next frames. Every wait is on the state export.
import { test, before } from "node:test";
import assert from "node:assert/strict";
import { useBrowser, waitWidget, SQUARE_WITH_HOLE as POLY } from "./harness.mjs";

const AREA = "0.0000014"; // ~1e6 triangles

const env = useBrowser();
let page, engine;
before(async () => {
  await env.ready;
  page = await env.browser.newPage({ viewport: { width: 1100, height: 800 }, deviceScaleFactor: 1 });
  await page.goto(`${env.server.url}/web/course.html`);
  await page.evaluate(() => window.Refinery.ready);
  engine = await page.evaluate(async ([poly, area]) => {
    // The widget's own algorithm (the paper's plain one, the widgets' default), by name.
    const m = await window.Refinery.refine(poly, { angle: 30, area, budget: 2000000, ruppert: true });
    return { triangles: m.triangles.length / 3, steps: m.summary.steps, check: m.check };
  }, [POLY, AREA]);
  assert.equal(engine.check, "ok");
  assert.ok(engine.triangles > 800000, `the job is long: ${engine.triangles} triangles`);
});

async function mount(id) {
  await page.evaluate(async ([id, poly, area]) => {
    const el = document.createElement("div");
    el.id = id;
    el.style.width = "1000px";
    document.body.prepend(el);
    const w = await window.Refinery.mount(el, { poly, angle: 30, area, budget: 2000000, height: 600 });
    w.play(false);
    window.scrollTo(0, 0);
  }, [id, POLY, AREA]);
  return waitWidget(page, id, (s) => s.started && s.frames > 2 && s.widgets && s.widgets["Run to end"],
    `${id} mounted`);
}

/** After a cancel: stopped, not done, recorded to the step shown; then it goes on from there
 *  to the engine's mesh, and the timeline shows the cancelled step's mesh again. */
async function checkConsistent(id, stopped) {
  assert.ok(!stopped.running && !stopped.done, `${id}: stopped, not done`);
  assert.ok(stopped.step > 0 && stopped.step < engine.steps,
    `${id}: stopped inside the run (step ${stopped.step} of ${engine.steps})`);
  assert.ok(stopped.triangles < engine.triangles, `${id}: ${stopped.triangles} triangles so far`);
  assert.equal(stopped.known_steps, stopped.step, `${id}: the timeline is recorded to the step shown`);
  await page.evaluate((id) => document.getElementById(id).refinery.step(1), id);
  const one = await waitWidget(page, id, (s) => s.step === stopped.step + 1, `${id}: one step on`);
  assert.ok(!one.done && !one.running);
  await page.evaluate((id) => document.getElementById(id).refinery.run(), id);
  const end = await waitWidget(page, id, (s) => s.done && !s.running, `${id}: run to the end`, 240000);
  assert.equal(end.triangles, engine.triangles, `${id}: the same mesh as the engine alone`);
  assert.equal(end.step, engine.steps, `${id}: the same number of steps`);
  await page.evaluate(([id, n]) => document.getElementById(id).refinery.seek(n), [id, stopped.step]);
  const again = await waitWidget(page, id, (s) => s.step === stopped.step && !s.running,
    `${id}: back at the cancelled step`, 240000);
  assert.equal(again.triangles, stopped.triangles, `${id}: the cancelled step's mesh again`);
}

/** Chromium's CPU throttling of the page (1 = none), through one DevTools session kept
 *  open (detaching it would end the emulation). */
let cdp = null;
async function throttle(rate) {
  cdp ??= await page.context().newCDPSession(page);
  await cdp.send("Emulation.setCPUThrottlingRate", { rate });
}

test("the Cancel button stops a long run to the end and leaves a consistent state", async () => {
  await mount("c1");
  await throttle(16);
  await page.evaluate(() => document.getElementById("c1").refinery.run());
  const running = await waitWidget(page, "c1", (s) => s.running && s.step > 0 && s.widgets["Cancel"],
    "the run going, with its Cancel button", 240000);
  const [x, y, w, h] = running.widgets["Cancel"];
  const box = await page.evaluate(() => {
    const r = document.querySelector("#c1 canvas").getBoundingClientRect();
    return { x: r.left, y: r.top };
  });
  await page.mouse.click(box.x + x + w / 2, box.y + y + h / 2);
  const stopped = await waitWidget(page, "c1", (s) => !s.running, "the run cancelled", 240000);
  await throttle(1);
  await checkConsistent("c1", stopped);
  await page.evaluate(() => document.getElementById("c1").refinery.destroy());
});

test("widget.cancel() stops a long run the same way", async () => {
  await mount("c2");
  await throttle(16);
  await page.evaluate(() => document.getElementById("c2").refinery.run());
  await waitWidget(page, "c2", (s) => s.running && s.step > 0, "the run going", 240000);
  await page.evaluate(() => document.getElementById("c2").refinery.cancel());
  const stopped = await waitWidget(page, "c2", (s) => !s.running, "the run cancelled", 240000);
  await throttle(1);
  await checkConsistent("c2", stopped);
});
