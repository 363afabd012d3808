// One parameter vocabulary: Refinery.refine, a widget's setParams, the embed attributes and
// the link take the same names and values ({encroachment: "lenses", terminator: "on"}), and
// an unknown name or value is an error that lists the valid ones.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { startServer, launch } from "./harness.mjs";

let server, browser;
before(async () => {
  server = await startServer();
  browser = await launch();
});
after(async () => {
  await browser?.close();
  server?.stop();
});

const POLY = "5 2 0 0\n1 0 0\n2 2 0\n3 2 1\n4 1 0.4\n5 0 1\n5 0\n1 1 2\n2 2 3\n3 3 4\n4 4 5\n5 5 1\n0\n";

test("Refinery.refine and setParams share the engine's vocabulary", async () => {
  const page = await browser.newPage({ viewport: { width: 1000, height: 900 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(`${server.url}/web/course.html`);
  await page.evaluate(() => window.Refinery.ready);

  const r = await page.evaluate(async (poly) => {
    const opts = { encroachment: "lenses", terminator: "on", angle: 30, area: 0.01 };
    const lens = await window.Refinery.refine(poly, opts);
    const circ = await window.Refinery.refine(poly, { ...opts, encroachment: "circles" });
    const bare = await window.Refinery.refine(poly, {});
    const fail = async (o) => {
      try { await window.Refinery.refine(poly, o); return null; } catch (e) { return String(e); }
    };
    return {
      lens: { check: lens.check, t: lens.summary.triangles, deleted: lens.summary.deleted,
              min: lens.summary.min_angle },
      circ: { t: circ.summary.triangles, deleted: circ.summary.deleted },
      bare: bare.summary.triangles,
      badValue: await fail({ encroachment: "DiametralLens" }),
      badName: await fail({ angel: 30 }),
    };
  }, POLY);
  assert.equal(r.lens.check, "ok");
  // angle and area were read: far more triangles than the bare CDT, and the area bound met.
  assert.ok(r.lens.t > 150 && r.bare < 20, JSON.stringify(r));
  assert.ok(r.lens.min > 28, `the Terminator with lenses at 30°: ${r.lens.min}`);
  // Lenses delete free vertices before splits (§6.4); circles never do.
  assert.equal(r.circ.deleted, 0);
  assert.notEqual(r.lens.t, r.circ.t, "encroachment was read");
  assert.match(r.badValue, /encroachment="DiametralLens": expected one of circles, lenses, chew/);
  assert.match(r.badName, /unknown parameter "angel".*angle, area, encroachment, terminator/);

  // The same object through a widget's setParams, each answer awaited as a condition.
  const widget = () => document.getElementById("ruppert").refinery;
  await page.evaluate(`(${widget})().setParams({ encroachment: "lenses", terminator: "on", angle: 30 })`);
  await page.waitForFunction(`(${widget})().state().encroachment === "DiametralLens"`, null,
    { timeout: 60000 });
  const ok = await page.evaluate(`(${widget})().state()`);
  await page.evaluate(`(${widget})().setParams({ queue: "sideways" })`);
  await page.waitForFunction(`((${widget})().state().message || "").includes("queue")`, null,
    { timeout: 60000 });
  const bad = await page.evaluate(`(${widget})().state()`);
  const w = { enc: ok.encroachment, term: ok.terminator, angle: ok.min_angle_param,
              message: bad.message, encAfter: bad.encroachment };
  assert.equal(w.enc, "DiametralLens");
  assert.equal(w.term, "ABCDEF");
  assert.equal(w.angle, 30);
  assert.match(w.message, /queue="sideways": expected one of buckets, heap, fifo/);
  assert.equal(w.encAfter, "DiametralLens", "a bad option changes nothing");
  assert.deepEqual(errors, []);
  await page.close();
});
