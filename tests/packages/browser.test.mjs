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
    // A long run, cancelled after its progress passes 30,000 steps. The page's main thread is
    // free meanwhile: it handles each progress message, and the page's own work (a DOM write
    // per report, read back after) while the worker computes.
    const ac = new AbortController();
    const seen = [];
    let outcome;
    try {
      await window.pkg.refineInWorker(sq, { angle: 30, area: 1e-8 }, {
        signal: ac.signal, chunk: 5000,
        onProgress: (p) => {
          seen.push(p);
          document.title = `step ${p.steps}`;
          if (p.steps >= 30000 && !ac.signal.aborted) ac.abort();
        },
      });
      outcome = "finished";
    } catch (e) {
      outcome = e.name;
    }
    return {
      same: JSON.stringify(Array.from(here.vertices)) === JSON.stringify(Array.from(there.vertices)),
      triangles: here.triangles.length / 3, check: there.check, outcome,
      reports: seen.length, last: seen[seen.length - 1], title: document.title,
      increasing: seen.every((q, i) => i === 0 || q.steps > seen[i - 1].steps),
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
  // Several reports handled on the main thread while the worker went on, each later than the
  // last, and the page's own writes done meanwhile.
  assert.ok(r.reports >= 2 && r.increasing, JSON.stringify(r));
  assert.equal(r.title, `step ${r.last.steps}`);
  await page.close();
});
