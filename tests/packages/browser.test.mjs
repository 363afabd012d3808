// The npm package as installed, in headless Chromium: a page that is not ours imports the
// installed package's browser entry (index.js: the wasm beside it, fetched by URL), meshes
// on the main thread, then in a worker (the same mesh), and cancels a long worker run midway
// while the page keeps running its own timers. PKG_PROJECT is the fresh project the tarball
// was installed into (tests/packages/run.sh).
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { startServer, launch } from "../e2e/harness.mjs";

const project = process.env.PKG_PROJECT;
let server, browser;
before(async () => {
  fs.writeFileSync(path.join(project, "page.html"), `<!doctype html><meta charset="utf-8">
<title>a page that is not ours</title>
<script type="module">
  import { refine, refineInWorker } from "./node_modules/refinery-mesh/index.js";
  window.pkg = { refine, refineInWorker };
</script>`);
  server = await startServer(project);
  browser = await launch();
});
after(async () => {
  await browser?.close();
  server?.stop();
});

test("the browser entry meshes, meshes in a worker, and cancels a worker run midway", async () => {
  const page = await browser.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(`${server.url}/page.html`);
  await page.waitForFunction(() => window.pkg, null, { timeout: 60000 });
  const r = await page.evaluate(async () => {
    const sq = { vertices: [[0, 0], [1, 0], [1, 1], [0, 1]], segments: [[0, 1], [1, 2], [2, 3], [3, 0]] };
    const here = window.pkg.refine(sq, { angle: 30, area: 1e-3 });
    const there = await window.pkg.refineInWorker(sq, { angle: 30, area: 1e-3, check: true });
    // A long run, cancelled after its progress passes 30,000 steps; meanwhile the page's own
    // timer keeps ticking (the main thread is free).
    let ticks = 0, stop = false;
    const tick = () => { ticks++; if (!stop) setTimeout(tick, 0); };
    tick();
    const ac = new AbortController();
    const seen = [];
    let ticksAtAbort = -1;
    let outcome;
    try {
      await window.pkg.refineInWorker(sq, { angle: 30, area: 1e-8 }, {
        signal: ac.signal, chunk: 5000,
        onProgress: (p) => { seen.push(p); if (p.steps >= 30000 && ticksAtAbort < 0) { ticksAtAbort = ticks; ac.abort(); } },
      });
      outcome = "finished";
    } catch (e) {
      outcome = e.name;
    }
    stop = true;
    return {
      same: JSON.stringify(Array.from(here.vertices)) === JSON.stringify(Array.from(there.vertices)),
      triangles: here.triangles.length / 3, check: there.check, outcome, ticksAtAbort,
      reports: seen.length, last: seen[seen.length - 1],
    };
  });
  assert.deepEqual(errors, []);
  assert.equal(r.check, "ok");
  assert.ok(r.same, "the worker's mesh is the main thread's");
  assert.ok(r.triangles > 1000, `${r.triangles} triangles`);
  assert.equal(r.outcome, "AbortError");
  // Cancelled midway: aborted at the first report past 30,000 steps (chunks of 5,000), long
  // before the run's end (1e-8 of the square: about 1.6e8 triangles).
  assert.ok(r.last.steps >= 30000 && r.last.steps < 40000 && r.last.triangles < 1e6, JSON.stringify(r));
  assert.ok(r.ticksAtAbort >= 3, `the page's timer ticked ${r.ticksAtAbort} times during the run`);
  await page.close();
});
