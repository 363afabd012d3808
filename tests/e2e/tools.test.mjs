// What a user touches in the app (#17): the exports of the File menu (.poly, .node/.ele, SVG,
// PNG, the animation, a WebM recording) checked on the downloaded files against the state export, a .node import, the notice
// for an invalid link, the Select, Polyline, Hole and Inspect tools, and Step over cascade.
// Waits on conditions of the state export only.
import { test } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import { useBrowser, waitState, clickWidget, settled, toScreen, state, appTimePast, framesAfter }
  from "./harness.mjs";

const env = useBrowser();

async function fresh(hash = "") {
  const context = await env.browser.newContext({ viewport: { width: 1440, height: 900 },
    acceptDownloads: true });
  const page = await context.newPage();
  await page.goto(`${env.server.url}/index.html${hash}`);
  await settled(page, (t) => t.started && t.widgets && t.widgets["Vertex"] && t.frames >= 3,
    (t) => t.canvas, "the app");
  return { context, page };
}

/** Clicks a File menu entry and returns the downloads it starts. */
async function fromFileMenu(page, entry, count = 1) {
  await clickWidget(page, "File");
  const downloads = [];
  const done = new Promise((res) => {
    page.on("download", (d) => { downloads.push(d); if (downloads.length === count) res(); });
  });
  const s = await settled(page, (t) => t.widgets[entry], (t) => t.widgets[entry], entry);
  const [x, y, w, h] = s.widgets[entry];
  await page.mouse.click(x + w / 2, y + h / 2);
  await done;
  page.removeAllListeners("download");
  const out = {};
  for (const d of downloads) out[d.suggestedFilename()] = fs.readFileSync(await d.path());
  return out;
}

const header = (text) => text.split("\n").find((l) => l.trim() && !l.startsWith("#"))
  .trim().split(/\s+/).map(Number);

test("the File menu's exports hold the mesh and the drawing shown", async () => {
  const { context, page } = await fresh();
  await clickWidget(page, "Run to end");
  const s = await waitState(page, (t) => t.done, "the run to the end");

  const poly = (await fromFileMenu(page, "Save drawing as .poly"))["drawing.poly"].toString();
  assert.equal(header(poly)[0], s.input_vertices, "the .poly's vertices");
  // Its vertex lines are the drawing's coordinates.
  const rows = poly.split("\n").filter((l) => l.trim() && !l.startsWith("#"))
    .map((l) => l.trim().split(/\s+/).map(Number));
  const verts = rows.slice(1, 1 + s.input_vertices).map((r) => ({ x: r[1], y: r[2] }));
  assert.deepEqual(verts, s.drawing.vertices, "the .poly's vertices are the drawing's");

  const files = await fromFileMenu(page, "Export mesh as .node/.ele", 2);
  const node = files["mesh.node"].toString(), ele = files["mesh.ele"].toString();
  assert.equal(header(node)[0], s.vertices, ".node vertices");
  assert.equal(header(ele)[0], s.triangles, ".ele triangles");
  const eleRows = ele.split("\n").filter((l) => l.trim() && !l.startsWith("#")).slice(1)
    .map((l) => l.trim().split(/\s+/).map(Number));
  assert.equal(eleRows.length, s.triangles, "one row per triangle");
  const base = Number(node.split("\n").filter((l) => l.trim() && !l.startsWith("#"))[1].trim()
    .split(/\s+/)[0]);
  assert.ok(eleRows.every((r) => r.slice(1, 4).every((v) => v >= base && v < base + s.vertices)),
    "every corner is a vertex of the .node");

  const svg = (await fromFileMenu(page, "Export mesh as SVG"))["mesh.svg"].toString();
  assert.match(svg, /^<svg|<\?xml/);
  assert.equal((svg.match(/<polygon/g) || []).length, s.triangles, "one polygon per triangle");

  const png = (await fromFileMenu(page, "Export mesh as PNG"))["mesh.png"];
  assert.deepEqual([...png.subarray(0, 8)], [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
  assert.ok(png.length > 1000, `a PNG of ${png.length} bytes`);
  await context.close();
});

test("the File menu exports an animation and records the canvas as WebM", async () => {
  const { context, page } = await fresh();
  for (let k = 1; k <= 4; k++) {
    await clickWidget(page, "Step");
    await waitState(page, (t) => t.step === k, `step ${k}`);
  }
  const svg = (await fromFileMenu(page, "Export animation (SVG)"))["refinement.svg"].toString();
  const steps = [...svg.matchAll(/<g data-step="(\d+)">/g)].map((m) => Number(m[1]));
  assert.deepEqual(steps, [0, 1, 2, 3, 4], "one frame per step up to the current one");
  assert.ok(!/<script/.test(svg));

  // Record: start, step while recording, stop (the video is downloaded).
  await clickWidget(page, "File");
  const r = await settled(page, (t) => t.widgets["Record WebM"], (t) => t.widgets["Record WebM"],
    "the Record entry");
  const [x, y, w, h] = r.widgets["Record WebM"];
  await page.mouse.click(x + w / 2, y + h / 2);
  const started = await waitState(page, (t) => /^Recording: /.test(t.message || ""), "recording");
  assert.equal(started.message, "Recording: started.", "Chromium has MediaRecorder");
  await clickWidget(page, "Step");
  await waitState(page, (t) => t.step === 5, "a step while recording");
  const video = (await fromFileMenu(page, "Record WebM"))["refinement.webm"];
  assert.ok(video.length > 100, `${video.length} bytes`);
  assert.deepEqual([...video.subarray(0, 4)], [0x1a, 0x45, 0xdf, 0xa3], "a WebM (EBML) file");
  // With frames in it: a Cluster element (ID 1F 43 B6 75) holds the recorded blocks.
  assert.ok(video.includes(Buffer.from([0x1f, 0x43, 0xb6, 0x75])), "the video has a cluster of frames");
  await context.close();
});

test("a .node file imports as points and is triangulated", async () => {
  const { context, page } = await fresh();
  await page.evaluate(() => window.refinery.importText("pts.node",
    "5 2 0 0\n1 0 0\n2 2 0\n3 2 2\n4 0 2\n5 1 1.2\n"));
  const s = await waitState(page, (t) => t.input_vertices === 5 && t.input_segments === 0,
    "the imported points");
  assert.equal(s.error, null);
  assert.equal(s.triangles, 4, "the convex hull of five points, one inside: four triangles");
  await context.close();
});

test("an invalid link opens the app without its settings and says so until closed", async () => {
  const { context, page } = await fresh("#angle=999");
  const s = await state(page);
  assert.equal(s.min_angle_param, 25, "the default angle, not the link's");
  const notice = await page.evaluate(() => {
    const n = document.getElementById("notice");
    return { shown: getComputedStyle(n).display !== "none", text: n.textContent };
  });
  assert.ok(notice.shown, "the notice is shown after the app started");
  assert.match(notice.text, /invalid/);
  assert.match(notice.text, /angle/);
  // Still there a while later (by the app's clock), until the user closes it.
  await appTimePast(page, s.time, 3);
  assert.notEqual(await page.evaluate(() => getComputedStyle(document.getElementById("notice")).display),
    "none", "the notice went away by itself");
  await page.click("#notice_close");
  assert.equal(await page.evaluate(() => getComputedStyle(document.getElementById("notice")).display), "none");
  await context.close();
});

test("Select and Delete, Polyline, Hole: each tool edits the drawing", async () => {
  const { context, page } = await fresh();
  let s = await state(page);
  const [cx, cy, cw, ch] = s.canvas;
  // Polyline: three clicks and Enter add two segments.
  await clickWidget(page, "Polyline");
  s = await waitState(page, (t) => t.tool === "Polyline", "the Polyline tool");
  const segs = s.input_segments, verts = s.input_vertices;
  // Outside the square (above it), so no click lands on a vertex or a segment.
  const pts = [[cx + cw * 0.3, cy + 30], [cx + cw * 0.5, cy + 60], [cx + cw * 0.7, cy + 30]];
  for (const [x, y] of pts) {
    // Apart in the app's own time, so no two clicks make a double click: the next waits
    // until the app's clock is past a frame that has this click (its press or later).
    const before = await state(page);
    await page.mouse.click(x, y);
    const clicked = await framesAfter(page, before.frames, 2);
    s = await appTimePast(page, clicked.time, 0.4);
  }
  await page.keyboard.press("Enter");
  s = await waitState(page, (t) => t.input_segments === segs + 2, "the polyline");
  assert.equal(s.input_vertices, verts + 3);

  // Hole: a marker where clicked.
  await clickWidget(page, "Hole");
  await waitState(page, (t) => t.tool === "Hole", "the Hole tool");
  const holes = s.input_holes;
  const [hx, hy] = toScreen(s, [0.15, 0.15]);
  await page.mouse.click(hx, hy);
  s = await waitState(page, (t) => t.input_holes === holes + 1, "the new hole");
  const h = s.drawing.holes[s.drawing.holes.length - 1];
  assert.ok(Math.hypot(h.x - 0.15, h.y - 0.15) <= 2 / s.view.scale, `hole at ${h.x}, ${h.y}`);
  // A second click in the same face flips it back: its marker goes (#32).
  {
    const before = await state(page);
    const clicked = await framesAfter(page, before.frames, 2);
    await appTimePast(page, clicked.time, 0.4);
  }
  const [h2x, h2y] = toScreen(s, [0.2, 0.12]);
  await page.mouse.click(h2x, h2y);
  s = await waitState(page, (t) => t.input_holes === holes, "the face flipped back");
  assert.ok(!s.drawing.holes.some((q) => Math.hypot(q.x - h.x, q.y - h.y) < 1e-9), "the marker is gone");

  // Select a vertex (the square's corner 2 at (1, 1)) and delete it.
  await clickWidget(page, "Select");
  await waitState(page, (t) => t.tool === "Select", "the Select tool");
  const [vx, vy] = toScreen(s, [1, 1]);
  await page.mouse.click(vx, vy);
  s = await waitState(page, (t) => t.selection && t.selection.Vertex === 2, "vertex 2 selected");
  const n = s.input_vertices;
  await page.keyboard.press("Delete");
  s = await waitState(page, (t) => t.input_vertices === n - 1, "the vertex deleted");
  assert.ok(!s.drawing.vertices.some((v) => v.x === 1 && v.y === 1), "(1, 1) is gone");
  await context.close();
});

test("Inspect shows a vertex's ancestry back to the input; Step over cascade ends the splits", async () => {
  const kind = (t) => (t.last_event_data ? Object.keys(t.last_event_data)[0] : null);
  const { context, page } = await fresh();
  let s = await state(page);
  // Step until a circumcenter is inserted, and inspect that vertex.
  for (let k = 0; k < 200 && kind(s) !== "InsertCircumcenter"; k++) {
    await page.keyboard.press("ArrowRight");
    const before = s.step;
    s = await waitState(page, (t) => t.step === before + 1, "a step");
  }
  assert.equal(kind(s), "InsertCircumcenter");
  const ev = s.last_event_data.InsertCircumcenter;
  await clickWidget(page, "Inspect");
  await waitState(page, (t) => t.tool === "Inspect", "the Inspect tool");
  const [x, y] = toScreen(s, [ev.at.x, ev.at.y]);
  await page.mouse.click(x, y);
  s = await waitState(page, (t) => t.inspected && t.inspected.vertex === ev.vertex,
    `vertex ${ev.vertex} inspected`);
  assert.equal(s.inspected.kind, "Free");
  const chain = s.inspected.ancestry;
  assert.ok(chain.length >= 1, "it has a parent");
  assert.ok(ev.tri.includes(chain[0]),
    `the parent ${chain[0]} of a circumcenter is a vertex of its triangle ${ev.tri}`);
  const last = chain[chain.length - 1];
  assert.ok(typeof last === "number" && last < s.input_vertices,
    `the ancestry ${JSON.stringify(chain)} ends at an input vertex`);

  // From a rejection, Step over cascade runs the subsegment splits that follow it.
  await page.keyboard.press("Home");
  s = await waitState(page, (t) => t.step === 0, "reset");
  for (let k = 0; k < 200 && kind(s) !== "RejectCircumcenter"; k++) {
    await page.keyboard.press("ArrowRight");
    const before = s.step;
    s = await waitState(page, (t) => t.step === before + 1, "a step");
  }
  assert.equal(kind(s), "RejectCircumcenter");
  const from = s.step;
  await clickWidget(page, "Debugger");
  await clickWidget(page, "Step over cascade");
  s = await waitState(page, (t) => t.step > from && !t.running, "the cascade stepped over");
  assert.ok(["SplitSubsegment", "DeleteVertex"].includes(kind(s)), kind(s));
  const end = s.step;
  // The next step is no split of that cascade: the subsegment queue was empty.
  await page.keyboard.press("ArrowRight");
  s = await waitState(page, (t) => t.step === end + 1, "one more step");
  assert.notEqual(kind(s), "SplitSubsegment", "the cascade was not over");
  assert.notEqual(kind(s), "DeleteVertex", "the cascade was not over");
  await context.close();
});
