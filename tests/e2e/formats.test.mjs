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
import { useBrowser, waitState, clickWidget, settled, dropFile } from "./harness.mjs";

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
  await context.close();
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
