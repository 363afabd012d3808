// The widget JS API a course page calls (README, "JavaScript API"): back, play, setPslg,
// destroy on a widget from a direct Refinery.mount; Refinery.refine rejecting a bad .poly
// with its line; a widget loading its outline through data-src (same origin) and meshing it
// in the outline's own units. Waits on conditions of the state export only.
import { test, before } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { useBrowser, widgetState, waitWidget, ROOT } from "./harness.mjs";

const env = useBrowser();
let page;
before(async () => {
  await env.ready;
  page = await env.browser.newPage({ viewport: { width: 1000, height: 900 } });
  await page.goto(`${env.server.url}/bench/app.html`);
  await page.waitForFunction(() => window.Refinery, null, { timeout: 60000 });
  await page.evaluate(() => window.Refinery.ready);
});

const state = (id) => widgetState(page, id);
const until = (id, pred, what) => waitWidget(page, id, pred, what);

const call = (id, fn, ...args) => page.evaluate(([id, fn, args]) =>
  document.getElementById(id).refinery[fn](...args), [id, fn, args]);

test("back, play, setPslg and destroy on a mounted widget", async () => {
  await page.evaluate(async () => {
    const el = document.createElement("div");
    el.id = "api";
    document.body.appendChild(el);
    await window.Refinery.mount(el, { example: "polygon-with-holes", angle: 25 });
  });
  await until("api", (t) => t.started && t.step === 0, "the widget");
  // The sentences of steps 1..5, one step at a time.
  const said = [];
  for (let k = 1; k <= 5; k++) {
    await call("api", "step", 1);
    const s = await until("api", (t) => t.step === k, `step ${k}`);
    said[k] = s.last_event;
  }
  await call("api", "back", 2);
  let s = await until("api", (t) => t.step === 3, "two steps back");
  assert.equal(s.last_event, said[3], "back(2) shows step 3 again");
  await call("api", "back");
  s = await until("api", (t) => t.step === 2, "one step back");
  assert.equal(s.last_event, said[2]);

  // Play advances on its own; pause stops it.
  await call("api", "play", true);
  s = await until("api", (t) => t.playing && t.step >= 5, "playing past step 5");
  await call("api", "play", false);
  s = await until("api", (t) => !t.playing, "paused");
  // Paused for half a second of the app's clock (10 steps at its default 20 steps/s).
  const at = s.step;
  const since = s.time;
  while (s.time < since + 0.5) {
    const f = s.frames;
    await call("api", "setParams", {}); // a frame, changing nothing
    s = await until("api", (t) => t.frames > f, "a frame after the pause");
    assert.equal(s.step, at, "no step while paused");
  }

  // A new PSLG: a triangle, from the CDT.
  await call("api", "setPslg", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 1\n0\n");
  s = await until("api", (t) => t.input_vertices === 3 && t.input_segments === 3, "the new PSLG");
  assert.equal(s.step, 0);
  assert.equal(s.triangles, 1);

  // Destroy: the canvas leaves the page, the element stays.
  await call("api", "destroy");
  const left = await page.evaluate(() => {
    const el = document.getElementById("api");
    return { el: !!el, canvas: !!el.querySelector("canvas") };
  });
  assert.deepEqual(left, { el: true, canvas: false });
});

test("Refinery.refine rejects a bad .poly, naming its line", async () => {
  const err = await page.evaluate(async () => {
    try {
      await window.Refinery.refine("3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 9\n3 3 1\n0\n", {});
      return null;
    } catch (e) {
      return String(e && e.message ? e.message : e);
    }
  });
  assert.ok(err, "the bad .poly was accepted");
  assert.match(err, /line 7/, err);
});

test("data-src: a same-origin outline in the hundreds meshes in its own units", async () => {
  const rel = "tests/e2e/fixtures/outline-in-hundreds.poly";
  const text = fs.readFileSync(path.join(ROOT, rel), "utf8");
  await page.evaluate(async (src) => {
    const el = document.createElement("div");
    el.id = "src";
    el.setAttribute("data-refinery", "");
    el.setAttribute("data-src", src);
    el.setAttribute("data-angle", "25");
    document.body.appendChild(el);
    await window.Refinery.scan();
  }, "/" + rel);
  let s = await until("src", (t) => t.started && t.input_vertices === 14, "the outline loaded");
  assert.equal(s.error, null);
  await call("src", "run");
  s = await until("src", (t) => t.done, "the run to the end");
  // No absolute area bound: the mesh is what the outline's geometry needs at 25 degrees,
  // the same as the engine alone with no area bound, and small.
  const alone = await page.evaluate(async (text) => {
    const m = await window.Refinery.refine(text, { angle: 25 });
    return m.triangles.length / 3;
  }, text);
  assert.equal(s.triangles, alone);
  assert.ok(s.triangles >= 12 && s.triangles < 400, `${s.triangles} triangles`);
});
