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
  // the same as the engine alone with the widget's algorithm (plain Ruppert) and no area
  // bound, and small.
  const alone = await page.evaluate(async (text) => {
    const m = await window.Refinery.refine(text, { angle: 25, ruppert: true });
    return m.triangles.length / 3;
  }, text);
  assert.equal(s.triangles, alone);
  assert.ok(s.triangles >= 12 && s.triangles < 400, `${s.triangles} triangles`);
});

test("a page without widgets meshes with the engine-only module and never loads the app", async () => {
  const p = await env.browser.newPage({ viewport: { width: 800, height: 600 } });
  // Every wasm the page asks for, as the request starts (not when it ends).
  const requested = [];
  p.on("request", (q) => { if (q.url().endsWith(".wasm")) requested.push(q.url()); });
  try {
    await p.goto(`${env.server.url}/tests/e2e/fixtures/engine-only.html`);
    await p.waitForFunction(() => window.Refinery, null, { timeout: 60000 });
    const r = await p.evaluate(async () => {
      // An L-shaped outline; plain Ruppert at 20 degrees (every input angle is 90 or 270).
      const poly = "6 2 0 0\n1 0 0\n2 2 0\n3 2 1\n4 1 1\n5 1 2\n6 0 2\n6 0\n" +
        "1 1 2\n2 2 3\n3 3 4\n4 4 5\n5 5 6\n6 6 1\n0\n";
      const m = await window.Refinery.refine(poly, { angle: 20, area: 0.01 });
      return { v: Array.from(m.vertices), t: Array.from(m.triangles), check: m.check,
               complete: m.summary.complete, engineBytes: window.Refinery.memoryBytes("engine"),
               appBytes: window.Refinery.memoryBytes() };
    });
    assert.equal(r.check, "ok");
    assert.equal(r.complete, true);
    assert.deepEqual(requested.map((n) => n.split("/").slice(-2).join("/")),
      ["pkg-engine/refinery_engine_wasm_bg.wasm"], "the wasm the page fetched");
    assert.ok(r.engineBytes > 0 && r.appBytes === 0, JSON.stringify([r.engineBytes, r.appBytes]));
    // The mesh, judged by the test's own geometry: every angle at least 20 degrees, every
    // triangle within the area bound, counterclockwise, and the areas summing to the L's 3.
    let total = 0, minAngle = 180;
    for (let k = 0; k < r.t.length; k += 3) {
      const [a, b, c] = [r.t[k], r.t[k + 1], r.t[k + 2]].map((i) => [r.v[2 * i], r.v[2 * i + 1]]);
      const area = ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) / 2;
      assert.ok(area > 0 && area <= 0.01 * (1 + 1e-9), `triangle ${k / 3}: area ${area}`);
      total += area;
      for (const [p, q, s] of [[a, b, c], [b, c, a], [c, a, b]]) {
        const u = [q[0] - p[0], q[1] - p[1]], w = [s[0] - p[0], s[1] - p[1]];
        const cos = (u[0] * w[0] + u[1] * w[1]) / Math.hypot(...u) / Math.hypot(...w);
        minAngle = Math.min(minAngle, Math.acos(Math.min(1, Math.max(-1, cos))) * 180 / Math.PI);
      }
    }
    assert.ok(Math.abs(total - 3) < 1e-9, `area ${total}`);
    assert.ok(minAngle >= 20 - 1e-9, `smallest angle ${minAngle}`);
  } finally {
    await p.close();
  }
});

test("Refinery.refine reports a failed load of its module and loads it again on the next call", async () => {
  const p = await env.browser.newPage({ viewport: { width: 800, height: 600 } });
  try {
    // The first request of the engine's wasm fails (as on a dropped connection).
    let failed = 0;
    await p.route("**/pkg-engine/refinery_engine_wasm_bg.wasm", (route) => {
      if (failed++ === 0) return route.abort("connectionreset");
      return route.continue();
    });
    await p.goto(`${env.server.url}/tests/e2e/fixtures/engine-only.html`);
    await p.waitForFunction(() => window.Refinery, null, { timeout: 60000 });
    const poly = "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 1\n0\n";
    const first = await p.evaluate(async (poly) => {
      try { await window.Refinery.refine(poly, { angle: 20 }); return null; } catch (e) { return String(e); }
    }, poly);
    assert.ok(first, "the failed load was not reported");
    const second = await p.evaluate(async (poly) => {
      const m = await window.Refinery.refine(poly, { angle: 20 });
      return { check: m.check, triangles: m.triangles.length / 3 };
    }, poly);
    assert.equal(second.check, "ok");
    assert.ok(second.triangles >= 1, JSON.stringify(second));
    assert.equal(failed, 2, "the wasm was requested again");
  } finally {
    await p.close();
  }
});

test("Refinery.refine given only an angle returns the CLI's default mesh, vertex for vertex", async () => {
  // The mesher's default on every surface (the widgets keep the paper's plain algorithm):
  // real inputs nobody here wrote, refinery -pq30 against Refinery.refine(text, {angle: 30}).
  const { execFileSync } = await import("node:child_process");
  const os = await import("node:os");
  const cli = process.env.REFINERY_CLI || path.join(ROOT, "target", "debug", "refinery");
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "refinery-api-cli-"));
  for (const name of ["cdt_capital_A", "tnet_superior", "geo_nl_zones"]) {
    const text = fs.readFileSync(path.join(ROOT, "..", "shared", "real-inputs", `${name}.poly`), "utf8");
    fs.writeFileSync(path.join(dir, `${name}.poly`), text);
    execFileSync(cli, ["-Q", "-pq30", path.join(dir, `${name}.poly`)]);
    const rows = fs.readFileSync(path.join(dir, `${name}.1.node`), "utf8").split("\n")
      .map((l) => l.split("#")[0].trim()).filter(Boolean);
    const n = Number(rows[0].split(/\s+/)[0]);
    const want = rows.slice(1, 1 + n).flatMap((l) => l.split(/\s+/).slice(1, 3).map(Number));
    const got = await page.evaluate(async (t) => Array.from((await window.Refinery.refine(t, { angle: 30 })).vertices), text);
    assert.equal(got.length, want.length, `${name}: ${got.length / 2} vertices against the CLI's ${n}`);
    assert.deepEqual(got, want, `${name}: the vertices differ`);
  }
});
