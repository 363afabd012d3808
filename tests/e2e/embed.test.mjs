// The example course page (web/course.html): every widget starts, each answers its own
// controls without changing the others, the JavaScript API steps and subscribes, the
// engine-only API returns a mesh that passes the engine's checks, and bad attributes show an
// error inside their widget only. The time to the first interactive widget is measured and
// written to tests/artifacts/embed-timing.json (reported, not asserted).
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import { startServer, launch, artifact, waitWidget } from "./harness.mjs";

let server, browser;
before(async () => {
  server = await startServer();
  browser = await launch();
});
after(async () => {
  await browser?.close();
  server?.stop();
});

const IDS = ["ruppert", "circles", "lenses", "terminator"];

async function widgetState(page, id) {
  return page.evaluate((id) => document.getElementById(id).refinery.state(), id);
}

/** Clicks a named control inside widget `id` (its rect is relative to the widget's canvas)
 *  once the widget has drawn it, then waits for the frames that process the click. */
async function clickIn(page, id, name) {
  await page.waitForFunction(([id, name]) => {
    const s = document.getElementById(id).refinery.state();
    return s.widgets && s.widgets[name];
  }, [id, name], { timeout: 60000 });
  const s = await widgetState(page, id);
  const [x, y, w, h] = s.widgets[name];
  const box = await page.evaluate((id) => {
    const r = document.querySelector(`#${id} canvas`).getBoundingClientRect();
    return { x: r.left, y: r.top };
  }, id);
  const f = (await widgetState(page, id)).frames;
  await page.mouse.click(box.x + x + w / 2, box.y + y + h / 2);
  // eframe handles the press at once and the release on a later frame (a hover frame may
  // come first, so a caller that needs the click's effect waits on it).
  await page.waitForFunction(([id, f]) => document.getElementById(id).refinery.state().frames >= f + 2,
    [id, f], { timeout: 60000 });
}

test("the course page: independent widgets, the JS API, errors in place", async () => {
  // The browser's GPU process started first (a user's browser runs already): a throwaway
  // page makes a WebGL2 context, so the timing below is the page's own.
  const warm = await browser.newPage();
  await warm.evaluate(() => !!document.createElement("canvas").getContext("webgl2"));
  await warm.close();
  const page = await browser.newPage({ viewport: { width: 1000, height: 900 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  const t0 = Date.now();
  await page.goto(`${server.url}/web/course.html`);
  // The first widget interactive: it has drawn a frame with its controls.
  await page.waitForFunction(() => {
    const el = document.getElementById("ruppert");
    if (!el || !el.refinery) return false;
    const s = el.refinery.state();
    return s.started && s.frames > 0 && s.widgets && s.widgets["Step"];
  }, null, { timeout: 60000 });
  const firstMs = Date.now() - t0;
  await page.evaluate(() => window.Refinery.ready);
  fs.writeFileSync(artifact("embed-timing.json"),
    JSON.stringify({ first_widget_interactive_ms: firstMs, date: new Date().toISOString() }, null, 1));
  console.log(`# first widget interactive after ${firstMs} ms`);

  // Every widget started, with its own settings.
  const states = {};
  for (const id of IDS) {
    await page.waitForFunction((id) => {
      const el = document.getElementById(id);
      return el.refinery && el.refinery.state().started && el.refinery.state().frames > 0;
    }, id, { timeout: 60000 });
    states[id] = await widgetState(page, id);
    assert.equal(states[id].error, null, `${id}: ${states[id].error}`);
    assert.ok(states[id].triangles > 0, id);
  }
  assert.equal(states.circles.encroachment, "DiametralCircle");
  assert.equal(states.lenses.encroachment, "DiametralLens");
  assert.ok(states.terminator.terminator, "the Terminator widget has the Terminator on");
  assert.equal(states.ruppert.step, 0);
  assert.equal(states.circles.step, 0);
  assert.equal(states.lenses.step, 0);
  await page.screenshot({ path: artifact("embed-course.png"), fullPage: true });

  // Each widget answers its own controls; the others do not move.
  await clickIn(page, "ruppert", "Step");
  await waitWidget(page, "ruppert", (t) => t.step === 1, "the first step by its button");
  await clickIn(page, "ruppert", "Step");
  await waitWidget(page, "ruppert", (t) => t.step === 2, "the second step by its button");
  assert.equal((await widgetState(page, "circles")).step, 0);
  assert.equal((await widgetState(page, "lenses")).step, 0);
  await clickIn(page, "lenses", "Step");
  await waitWidget(page, "lenses", (t) => t.step === 1, "a step of the lenses widget");
  assert.equal((await widgetState(page, "circles")).step, 0);
  assert.equal((await widgetState(page, "ruppert")).step, 2);
  await clickIn(page, "circles", "Run to end");
  await page.waitForFunction(() => document.getElementById("circles").refinery.state().done,
    null, { timeout: 60000 });
  assert.equal((await widgetState(page, "lenses")).step, 1, "running one widget leaves the other");
  // The autoplaying widget moved on its own: nothing here steps it, and it stops at its
  // last step (so "later than now" could wait for ever on a slow machine; past 0 cannot).
  await page.waitForFunction(() => document.getElementById("terminator").refinery.state().step > 0,
    null, { timeout: 60000 });

  // The JS API: subscribe, step, reset — each awaited as a condition on the page.
  await page.evaluate(() => {
    const w = document.getElementById("ruppert").refinery;
    window.__seen = [];
    window.__off = w.on((e) => window.__seen.push(e));
    w.step(3);
  });
  await page.waitForFunction(() => window.__seen.length >= 3, null, { timeout: 60000 });
  await page.evaluate(() => {
    window.__off();
    document.getElementById("ruppert").refinery.reset();
  });
  await page.waitForFunction(() => document.getElementById("ruppert").refinery.state().step === 0,
    null, { timeout: 60000 });
  const got = await page.evaluate(() => ({
    seen: window.__seen,
    after: document.getElementById("ruppert").refinery.state().step,
  }));
  assert.deepEqual(got.seen.map((e) => e.step), [3, 4, 5]);
  assert.ok(got.seen.every((e) => typeof e.text === "string" && e.kind), JSON.stringify(got.seen[0]));
  assert.equal(got.after, 0);

  // The engine alone.
  const r = await page.evaluate(async () => {
    const poly = "5 2 0 0\n1 0 0\n2 2 0\n3 2 1\n4 1 0.4\n5 0 1\n5 0\n1 1 2\n2 2 3\n3 3 4\n4 4 5\n5 5 1\n0\n";
    const m = await window.Refinery.refine(poly, { min_angle: 28, max_area: 0.01 });
    return { check: m.check, nv: m.vertices.length, nt: m.triangles.length, ns: m.segments.length,
             complete: m.summary.complete, tris: m.summary.triangles,
             typed: m.vertices instanceof Float64Array && m.triangles instanceof Uint32Array };
  });
  assert.equal(r.check, "ok");
  assert.ok(r.typed);
  assert.equal(r.nt / 3, r.tris);
  assert.ok(r.complete && r.nt > 100 && r.ns > 0, JSON.stringify(r));

  // Bad attributes: an error in that widget only.
  await page.evaluate(() => {
    const add = (id, attrs) => {
      const d = document.createElement("div");
      d.id = id;
      d.setAttribute("data-refinery", "");
      for (const [k, v] of Object.entries(attrs)) d.setAttribute(k, v);
      document.body.appendChild(d);
    };
    add("bad-angle", { "data-example": "narrow-slot", "data-angle": "99" });
    add("bad-origin", { "data-src": "https://example.com/evil.poly" });
    add("bad-name", { "data-example": "no-such-example" });
    add("bad-attr", { "data-colour": "red" });
    add("good", { "data-example": "narrow-slot", "data-mode": "lesson" });
  });
  await page.evaluate(() => window.Refinery.scan());
  const errs = await page.evaluate(() => Object.fromEntries(
    ["bad-angle", "bad-origin", "bad-name", "bad-attr", "good"].map((id) => {
      const el = document.getElementById(id);
      const e = el.querySelector(".refinery-error");
      return [id, { error: e ? e.textContent : null, mounted: !!el.refinery }];
    })));
  assert.match(errs["bad-angle"].error, /angle="99"/);
  assert.match(errs["bad-origin"].error, /this site/);
  assert.match(errs["bad-name"].error, /unknown/);
  assert.match(errs["bad-attr"].error, /data-colour/);
  assert.equal(errs.good.error, null);
  assert.ok(errs.good.mounted);
  for (const id of ["bad-angle", "bad-origin", "bad-name", "bad-attr"]) assert.ok(!errs[id].mounted, id);
  for (const id of IDS) {
    const s = await widgetState(page, id);
    assert.equal(s.error, null, id);
  }
  await page.screenshot({ path: artifact("embed-errors.png"), fullPage: true });
  assert.deepEqual(errors, []);
  await page.close();
});

test("a shared link opens the app with its settings", async () => {
  const page = await browser.newPage({ viewport: { width: 1200, height: 800 } });
  await page.goto(`${server.url}/index.html#example=segments-at-10&angle=27&encroachment=lenses&step=5`);
  await page.waitForFunction(() => window.refinery && window.refinery.state().started
    && window.refinery.state().frames > 0, null, { timeout: 60000 });
  const s = await page.evaluate(() => window.refinery.state());
  assert.equal(s.min_angle_param, 27);
  assert.equal(s.encroachment, "DiametralLens");
  assert.equal(s.step, 5);
  assert.ok(s.terminator, "the example's Terminator");
  await page.close();
});
