// Drawings in, solver meshes out, in the app (#32): an SVG from a public icon set (the letters
// PDF on a page, holes by `fill-rule="evenodd"`), dropped on the canvas as a user drops a
// file, shows its outline with the holes its fill rule makes; it refines to the end; the File
// menu's "Export .msh" downloads a file that meshio (another program's reader) reads with
// the mesh's points and triangles.
import { test } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { execFileSync } from "node:child_process";
import os from "node:os";
import { useBrowser, waitState, clickWidget, settled, dropFile, toScreen, state } from "./harness.mjs";

const env = useBrowser();
const SHARED = path.resolve(import.meta.dirname, "../../../shared/real-inputs/formats");

test("an SVG dropped on the app refines and exports a .msh meshio reads", async () => {
  const context = await env.browser.newContext({ viewport: { width: 1440, height: 900 },
    acceptDownloads: true });
  const page = await context.newPage();
  await page.goto(`${env.server.url}/index.html`);
  await waitState(page, (t) => t.started && t.frames >= 2, "the app");
  const svg = fs.readFileSync(path.join(SHARED, "svg/bootstrap_filetype-pdf.svg"), "utf8");
  // A drop as the browser delivers one: a DataTransfer holding the file, on the canvas.
  await dropFile(page, "filetype-pdf.svg", svg, "image/svg+xml");
  let s = await waitState(page, (t) => t.input_vertices > 0 && /Imported filetype-pdf\.svg/.test(t.message || ""),
    "the dropped drawing");
  // The page outline, P (one counter), D (one counter), F: the counters of P and D, and the
  // letters cut out of the page by evenodd, are holes.
  assert.ok(s.input_holes >= 2, `holes marked: ${s.input_holes} (${s.message})`);
  assert.equal(s.error, null);
  // Every hole point lies inside the drawing's box (the page, 16 x 16 user units, y up).
  for (const h of s.drawing.holes) {
    assert.ok(h.x > 0 && h.x < 16 && h.y > 0 && h.y < 16, JSON.stringify(h));
  }
  await clickWidget(page, "Run to end");
  s = await waitState(page, (t) => t.done && !t.running, "the end of the refinement", 120000);
  assert.ok(s.triangles > 0);
  await clickWidget(page, "File");
  s = await settled(page, (t) => t.widgets["Export .msh"], (t) => t.widgets["Export .msh"],
    "the Export .msh button");
  const [x, y, w, h] = s.widgets["Export .msh"];
  const [download] = await Promise.all([page.waitForEvent("download"),
    page.mouse.click(x + w / 2, y + h / 2)]);
  assert.equal(download.suggestedFilename(), "mesh.msh");
  const file = await download.path();
  const read = execFileSync("python3", ["-c", `
import sys, meshio
m = meshio.read(sys.argv[1], file_format="gmsh")
tri = sum(len(c.data) for c in m.cells if c.type == "triangle")
print(len(m.points), tri)
`, file], { encoding: "utf8" }).trim().split(" ").map(Number);
  assert.deepEqual(read, [s.vertices, s.triangles], "meshio reads the app's mesh");
  // The holes are where the drawing's fill rule puts them: the app's mesh, read back by
  // meshio, judged by tests/formats_oracle.py (the SVG read again by svgelements, evenodd
  // winding computed there; every centroid material, a grid inside the mesh exactly where
  // the drawing is filled).
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "refinery-svg-"));
  execFileSync("python3", ["-c", `
import sys, meshio
m = meshio.read(sys.argv[1], file_format="gmsh")
tri = [c.data for c in m.cells if c.type == "triangle"][0]
with open(sys.argv[2] + ".node", "w") as f:
    f.write("%d 2 0 0\\n" % len(m.points))
    for i, p in enumerate(m.points): f.write("%d %.17g %.17g\\n" % (i, p[0], p[1]))
with open(sys.argv[2] + ".ele", "w") as f:
    f.write("%d 3 0\\n" % len(tri))
    for i, t in enumerate(tri): f.write("%d %d %d %d\\n" % (i, t[0], t[1], t[2]))
`, file, path.join(dir, "app")]);
  const oracle = path.resolve(import.meta.dirname, "../formats_oracle.py");
  let out;
  try {
    out = execFileSync("python3", [oracle, path.join(SHARED, "svg/bootstrap_filetype-pdf.svg"), path.join(dir, "app")],
      { encoding: "utf8" });
  } catch (e) {
    assert.fail(`the oracle judged the app's mesh wrong: ${String(e.stdout).slice(0, 800)}`);
  }
  const report = JSON.parse(out);
  assert.ok(report.centroids_not_material === 0 && report.grid_mismatches === 0 && report.grid_points > 1000,
    JSON.stringify(report).slice(0, 600));
  await context.close();
});

test("the app: holes by nesting marked and flipped by the Hole tool; the curve tolerance; .msh 2.2 second order", async () => {
  const context = await env.browser.newContext({ viewport: { width: 1440, height: 900 },
    acceptDownloads: true });
  const page = await context.newPage();
  await page.goto(`${env.server.url}/index.html#holes=auto`);
  await waitState(page, (t) => t.started && t.frames >= 2, "the app");
  // A square in a square, no hole point: by nesting, the inner face is a hole.
  const nested = "8 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n5 0.3 0.3\n6 0.7 0.3\n7 0.7 0.7\n8 0.3 0.7\n" +
    "8 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n5 5 6\n6 6 7\n7 7 8\n8 8 5\n0\n";
  await dropFile(page, "nested.poly", nested);
  let s = await waitState(page, (t) => /Imported nested\.poly/.test(t.message || "") && t.nesting_holes.length === 1,
    "the nesting's hole marked");
  const mark = s.nesting_holes[0];
  assert.ok(mark.x > 0.3 && mark.x < 0.7 && mark.y > 0.3 && mark.y < 0.7, `the mark is in the inner square: ${JSON.stringify(mark)}`);
  assert.equal(s.input_holes, 0);
  const cdt = s.triangles;
  assert.equal(cdt, 8, "the ring between the squares: 8 triangles, the inner square not meshed");
  // The Hole tool in the inner square: the nesting's hole becomes a hole point and flips
  // away (holes by nesting goes off), so the inner square is meshed.
  await clickWidget(page, "Hole");
  await waitState(page, (t) => t.tool === "Hole", "the Hole tool");
  const [px, py] = toScreen(s, [0.5, 0.45]);
  await page.mouse.click(px, py);
  s = await waitState(page, (t) => t.nesting_holes.length === 0 && t.triangles === 10, "the inner square meshed");
  assert.equal(s.input_holes, 0);
  assert.match(s.message, /holes found by nesting are hole points now/);

  // An SVG circle, imported at the default tolerance, then at 0.01 from the File menu:
  // imported again, fewer vertices, every one on the circle.
  const svg = `<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100"><circle cx="50" cy="50" r="40"/></svg>`;
  await dropFile(page, "circle.svg", svg, "image/svg+xml");
  s = await waitState(page, (t) => /Imported circle\.svg/.test(t.message || "") && t.reimportable, "the circle");
  assert.equal(s.import_tolerance, 0.001);
  assert.match(s.message, /curves flattened to 0\.001 of its diagonal/);
  const fine = s.input_vertices;
  // SVG renderers (and usvg, which reads it) draw a circle as four cubic Béziers, at most
  // 2.7e-4 of the radius outside it: every vertex lies on those curves, so between the
  // circle and that much outside it (y is up: the centre stays at (50, 50)).
  const onCircle = (t) => t.drawing.vertices.every((v) => {
    const d = Math.hypot(v.x - 50, v.y - 50) - 40;
    return d > -1e-9 && d <= 2.8e-4 * 40;
  });
  assert.ok(onCircle(s), "every vertex on the circle's curves");
  // The chord's sagitta is at most the tolerance times the diagonal (100 * sqrt 2).
  const sag = (n) => 40 * (1 - Math.cos(Math.PI / n));
  assert.ok(sag(fine) <= 0.001 * 100 * Math.SQRT2, `${fine} vertices`);
  await clickWidget(page, "File");
  await clickWidget(page, "curve tolerance");
  await page.keyboard.press("Control+A");
  await page.keyboard.type("0.01");
  await page.keyboard.press("Enter");
  s = await waitState(page, (t) => t.import_tolerance === 0.01 && t.input_vertices < fine && /0\.01 of its diagonal/.test(t.message || ""),
    "imported again at 0.01");
  assert.ok(onCircle(s), "every vertex still on the circle");
  assert.ok(sag(s.input_vertices) <= 0.01 * 100 * Math.SQRT2 && s.input_vertices >= 4, `${s.input_vertices} vertices`);
  // A bad tolerance is said and changes nothing.
  await clickWidget(page, "curve tolerance");
  await page.keyboard.press("Control+A");
  await page.keyboard.type("2");
  await page.keyboard.press("Enter");
  const kept = await waitState(page, (t) => /curve tolerance 2: /.test(t.message || ""), "the bad tolerance refused");
  assert.equal(kept.import_tolerance, 0.01);
  assert.equal(kept.input_vertices, s.input_vertices);

  // File > second order, Export .msh (2.2): meshio reads 6-node triangles.
  await clickWidget(page, "second order (-o2)");
  s = await settled(page, (t) => t.widgets["Export .msh (2.2)"], (t) => t.widgets["Export .msh (2.2)"], "Export .msh (2.2)");
  const [x, y, w, h] = s.widgets["Export .msh (2.2)"];
  const [download] = await Promise.all([page.waitForEvent("download"), page.mouse.click(x + w / 2, y + h / 2)]);
  const text = fs.readFileSync(await download.path(), "utf8");
  assert.match(text, /^\$MeshFormat\n2\.2 0 8\n/, text.slice(0, 40));
  const read = execFileSync("python3", ["-c", `
import sys, meshio
m = meshio.read(sys.argv[1], file_format="gmsh")
print(len(m.points), sum(len(c.data) for c in m.cells if c.type == "triangle6"), sum(len(c.data) for c in m.cells if c.type == "triangle"))
`, await download.path()], { encoding: "utf8" }).trim().split(" ").map(Number);
  const st = await state(page);
  assert.equal(read[1], st.triangles, "every triangle has six nodes");
  assert.equal(read[2], 0);
  assert.ok(read[0] > st.vertices, "with the midside nodes");
  await context.close();
});

test("setPslg takes a drawing with its format name, or recognises it; a bad format is an error", async () => {
  const page = await env.browser.newPage({ viewport: { width: 900, height: 700 } });
  await page.goto(`${env.server.url}/tests/e2e/fixtures/blank.html`);
  await page.evaluate((src) => {
    const s = document.createElement("script"); s.src = src; document.head.appendChild(s);
    document.getElementById("here").innerHTML = '<div id="w" data-refinery data-mode="lesson" data-height="300"></div>';
  }, `${env.server.url}/web/embed.js`);
  const ws = () => page.evaluate(() => document.getElementById("w").refinery.state());
  await page.waitForFunction(() => { const w = document.getElementById("w"); return w && w.refinery && w.refinery.state().live; }, null, { timeout: 90000 });
  // A square with a square hole drawn as one evenodd path: the hole by the fill rule.
  const svg = `<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><path fill-rule="evenodd" d="M0 0H10V10H0Z M3 3H7V7H3Z"/></svg>`;
  await page.evaluate((svg) => document.getElementById("w").refinery.setPslg(svg, "svg"), svg);
  let s = await page.waitForFunction(() => { const t = document.getElementById("w").refinery.state(); return t.input_vertices === 8 && t.drawing.vertices.some((v) => v.x === 10) && t; },
    null, { timeout: 60000 }).then((h) => h.jsonValue());
  assert.equal(s.input_holes, 1);
  const h = s.drawing.holes[0];
  assert.ok(h.x > 3 && h.x < 7 && h.y > 3 && h.y < 7, JSON.stringify(h));
  // A GeoJSON without a format name: recognised by its first characters.
  const geo = JSON.stringify({ type: "Polygon", coordinates: [[[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]], [[1, 1], [2, 1], [2, 2], [1, 2], [1, 1]]] });
  await page.evaluate((g) => document.getElementById("w").refinery.setPslg(g), geo);
  s = await page.waitForFunction(() => { const t = document.getElementById("w").refinery.state(); return t.input_vertices === 8 && t.drawing.vertices.some((v) => v.x === 4) && t; },
    null, { timeout: 60000 }).then((h) => h.jsonValue());
  assert.equal(s.input_holes, 1);
  // An unknown format is an error naming it, and the drawing stays.
  const err = await page.evaluate(() => { try { document.getElementById("w").refinery.setPslg("x", "pdf"); return "accepted"; } catch (e) { return String(e.message || e); } });
  assert.match(err, /format "?pdf"?: one of poly, node, svg, dxf, geojson/);
  assert.equal((await ws()).input_vertices, 8);
  await page.close();
});

test("Refinery.refine meshes a GeoJSON and a DXF text, returns .msh/.vtu, follows a size callback", async () => {
  const page = await env.browser.newPage({ viewport: { width: 800, height: 600 } });
  await page.goto(`${env.server.url}/tests/e2e/fixtures/engine-only.html`);
  const zaf = fs.readFileSync(path.join(SHARED, "geojson/worldgeojson_ZAF.geojson"), "utf8");
  const dxf = fs.readFileSync(path.join(SHARED, "dxf/bjnortier_squareandcircle.dxf"), "latin1");
  const r = await page.evaluate(async ([zaf, dxf]) => {
    const g = await window.Refinery.refine(zaf, { angle: 30, msh: "2.2", vtu: true });
    const d = await window.Refinery.refine(dxf, { format: "dxf", angle: 25 });
    // A size callback: edges no longer than 0.05 + |x| / 10 around the circle's square.
    const calls = { n: 0 };
    const f = await window.Refinery.refine(dxf, { angle: 25, size: (x, y) => { calls.n++; return 0.05 + Math.abs(x) / 10; } });
    let thrown = null;
    try {
      await window.Refinery.refine(dxf, { angle: 25, size: () => { throw new Error("no size here"); } });
    } catch (e) { thrown = String(e && e.message ? e.message : e); }
    let bad = null;
    try { await window.Refinery.refine(zaf, { format: "stl" }); } catch (e) { bad = String(e.message || e); }
    return { g: { tris: g.triangles.length / 3, verts: g.vertices.length / 2, check: g.check,
                  msh: g.msh.slice(0, 40), vtu: g.vtu.includes("UnstructuredGrid"), holes: g.summary },
             d: { tris: d.triangles.length / 3, check: d.check },
             f: { v: Array.from(f.vertices), t: Array.from(f.triangles), check: f.check, calls: calls.n },
             thrown, bad };
  }, [zaf, dxf]);
  assert.equal(r.g.check, "ok");
  assert.ok(r.g.tris > 100, JSON.stringify(r.g));
  assert.match(r.g.msh, /^\$MeshFormat\n2\.2 0 8/);
  assert.ok(r.g.vtu);
  assert.equal(r.d.check, "ok");
  assert.ok(r.d.tris > 20);
  assert.equal(r.f.check, "ok");
  assert.ok(r.f.calls > 0, "the callback was called");
  assert.ok(r.f.t.length / 3 > r.d.tris, "the size field refines further");
  // Every edge within the field at its midpoint, computed here.
  let worst = 0;
  for (let i = 0; i < r.f.t.length; i += 3) {
    for (let k = 0; k < 3; k++) {
      const a = r.f.t[i + k], b = r.f.t[i + (k + 1) % 3];
      const [ax, ay, bx, by] = [r.f.v[2 * a], r.f.v[2 * a + 1], r.f.v[2 * b], r.f.v[2 * b + 1]];
      worst = Math.max(worst, Math.hypot(ax - bx, ay - by) / (0.05 + Math.abs((ax + bx) / 2) / 10));
    }
  }
  assert.ok(worst <= 1 + 1e-9, `an edge exceeds the field: ${worst}`);
  assert.match(r.thrown, /size\(.*\) threw: .*no size here/);
  assert.match(r.bad, /format 'stl'/);
  await page.close();
});

test("a GeoJSON pasted on the canvas is imported with its hole", async () => {
  const context = await env.browser.newContext({ viewport: { width: 1440, height: 900 } });
  const page = await context.newPage();
  await page.goto(`${env.server.url}/index.html`);
  await waitState(page, (t) => t.started && t.frames >= 2, "the app");
  const lake = fs.readFileSync(path.join(SHARED, "geojson/turf_lake_bled_polygon_with_hole.geojson"), "utf8");
  // Ctrl+V as the browser delivers it: a paste event holding the text.
  await page.evaluate((text) => {
    const dt = new DataTransfer();
    dt.setData("text/plain", text);
    const ev = new ClipboardEvent("paste", { clipboardData: dt, bubbles: true, cancelable: true });
    (document.activeElement || document.body).dispatchEvent(ev);
  }, lake);
  const s = await waitState(page, (t) => /Imported pasted text/.test(t.message || ""), "the pasted lake");
  // The shore and Bled Island: 38 positions in all (two of them the rings' closing repeats).
  assert.equal(s.input_vertices, 36);
  assert.equal(s.input_holes, 1, "the island is a hole in the lake");
  const h = s.drawing.holes[0];
  // Bled Island lies near 14.0909 E, 46.3623 N.
  assert.ok(Math.abs(h.x - 14.09) < 0.01 && Math.abs(h.y - 46.362) < 0.01, JSON.stringify(h));
  await context.close();
});

test("the app's size field: the floor in effect shown, and said at the end of the run", async () => {
  const context = await env.browser.newContext({ viewport: { width: 1440, height: 900 } });
  const page = await context.newPage();
  await page.goto(`${env.server.url}/index.html`);
  let s = await waitState(page, (t) => t.started && t.frames >= 2 && t.widgets && t.widgets["size field"], "the app");
  assert.equal(s.size_floor, null, "no field, no floor");
  const xs = s.drawing.vertices.map((v) => v.x), ys = s.drawing.vertices.map((v) => v.y);
  const diagonal = Math.hypot(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys));
  await clickWidget(page, "size field");
  await page.keyboard.type("0.02 + 0.1*x");
  await page.keyboard.press("Enter");
  s = await waitState(page, (t) => t.size_floor !== null && t.widgets["size floor"], "the floor shown");
  assert.ok(Math.abs(s.size_floor - diagonal / 1000) <= 1e-12 * diagonal, `a thousandth of the diagonal: ${s.size_floor} vs ${diagonal}`);
  await clickWidget(page, "Run to end");
  s = await waitState(page, (t) => t.done && !t.running, "the end", 120000);
  assert.match(s.outcome, /the size field is followed down to [0-9.]+ \(its floor\)/, s.outcome);
  await context.close();
});
