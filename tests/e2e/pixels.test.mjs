// The highlight of the current step, checked on the canvas's pixels (#17). The positions come
// from what the engine reports (the event in the state export, `last_event_data`, and the
// vertices' coordinates from the drawing and the events that inserted them), never from the
// app's own record of what it drew; the colours are the legend's (crates/app/src/colors.rs).
// Five event kinds: a circumcenter inserted, a circumcenter rejected with the subsegment it
// encroaches, a subsegment split, a free vertex deleted (Chew), a split declined (Terminator).
import { test, before } from "node:test";
import assert from "node:assert/strict";
import { useBrowser, widgetState, waitWidget, artifact, installPngDecoder } from "./harness.mjs";

const COLORS = {
  new_vertex: [30, 150, 60],
  rejected: [210, 40, 40],
  encroached: [230, 60, 30],
  deleted: [150, 60, 200],
  declined: [40, 110, 220],
};
/** Every other colour the canvas draws with (colors.rs, opaque forms) and its background: a
 *  pixel has a colour only if that colour is the nearest of all of these, so that close
 *  colours (the rejected red and the encroached red are 30 apart) cannot stand in for each
 *  other. */
const PALETTE = [...Object.values(COLORS), [222, 232, 245], [90, 110, 140], [20, 20, 30],
  [200, 120, 0], [40, 120, 200], [120, 60, 160], [200, 30, 120], [232, 234, 240],
  [230, 150, 40], [250, 250, 252], [255, 255, 255]];
const isColour = (q, c, tol) => dist(q, c) <= tol
  && PALETTE.every((o) => o === c || dist(q, o) > dist(q, c));

const env = useBrowser();
let page;
before(async () => {
  await env.ready;
  page = await env.browser.newPage({ viewport: { width: 1000, height: 900 }, deviceScaleFactor: 1 });
  await page.goto(`${env.server.url}/web/course.html`);
  await page.waitForFunction(() => window.Refinery, null, { timeout: 60000 });
  await page.evaluate(() => window.Refinery.ready);
  await installPngDecoder(page);
});

/** Mounts a lesson-mode widget (400 px high) at the top of the page; returns its id. */
async function mount(id, options) {
  await page.evaluate(async ([id, options]) => {
    const el = document.createElement("div");
    el.id = id;
    el.style.width = "800px";
    document.body.prepend(el);
    const w = await window.Refinery.mount(el, Object.assign({ mode: "lesson", height: 400 }, options));
    w.play(false);
    window.scrollTo(0, 0);
  }, [id, options]);
  return id;
}

const state = (id) => widgetState(page, id);
const until = (id, pred, what) => waitWidget(page, id, pred, what);

/** Runs the widget's refinement from the CDT to the end, taking every event through the
 *  JS API's subscription; then shows the first event of `kind`. Returns the state there, that
 *  event as the engine reported it, and every vertex's position (the drawing's, then each
 *  inserted vertex's from the event that inserted it). */
async function showFirst(id, kind) {
  await page.evaluate((id) => {
    const w = document.getElementById(id).refinery;
    w.reset();
    const seen = [];
    window.pixelEvents = { seen, off: w.on((e) => seen.push(e)) };
    w.run();
  }, id);
  // Done, and every step of the run handed to the subscriber.
  await page.waitForFunction((id) => {
    const s = document.getElementById(id).refinery.state();
    const { seen } = window.pixelEvents;
    return s.done && seen.length > 0 && seen[seen.length - 1].step >= s.step;
  }, id, { timeout: 60000 });
  const events = await page.evaluate(() => {
    window.pixelEvents.off();
    return window.pixelEvents.seen;
  });
  const s0 = await state(id);
  const pos = new Map(s0.drawing.vertices.map((v, i) => [i, [v.x, v.y]]));
  let hit = null;
  for (const e of events) {
    const [name] = Object.keys(e.event);
    const body = e.event[name];
    if (body && body.vertex !== undefined && body.at && (name === "InsertCircumcenter"
      || name === "SplitSubsegment")) {
      pos.set(body.vertex, [body.at.x, body.at.y]);
    }
    if (name === kind) {
      hit = { step: e.step, body };
      break;
    }
  }
  assert.ok(hit, `${id}: no ${kind} in ${events.length} events`);
  await page.evaluate(([id, k]) => document.getElementById(id).refinery.seek(k), [id, hit.step]);
  let s = await until(id, (t) => t.step === hit.step, `step ${hit.step}`);
  assert.deepEqual(s.last_event_data[kind], hit.body, "the state shows the event reported");
  // Let a frame that shows this step be painted (a repaint request that changes nothing).
  const f = s.frames;
  await page.evaluate((id) => document.getElementById(id).refinery.setParams({}), id);
  s = await until(id, (t) => t.frames >= f + 2, "the frame painted");
  return { s, ev: hit.body, pos };
}

/** Pixels of the widget's canvas at page points, read from a screenshot decoded in the page. */
async function pixels(id, points, shot) {
  const el = await page.$(`#${id} canvas`);
  const png = await el.screenshot({ path: artifact(shot) });
  return page.evaluate(async ([b64, points]) => {
    const g = await window.__png(b64);
    return points.map(([x, y]) => Array.from(g.getImageData(Math.round(x), Math.round(y), 1, 1).data).slice(0, 3));
  }, [png.toString("base64"), points]);
}

/** A world point in the canvas element's pixels (DPR 1). */
function screen(s, [wx, wy]) {
  const [cx, cy, cw, ch] = s.canvas;
  return [cx + cw / 2 + (wx - s.view.center_x) * s.view.scale,
          cy + ch / 2 - (wy - s.view.center_y) * s.view.scale];
}

const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

/** Does some pixel within `r` px of `p` have colour `c` (within `tol`)? Returns the best. */
async function colourNear(id, s, p, c, r, shot, tol = 45) {
  const pts = [];
  for (let dx = -r; dx <= r; dx++) for (let dy = -r; dy <= r; dy++) pts.push([p[0] + dx, p[1] + dy]);
  const px = await pixels(id, pts, shot);
  const best = Math.min(...px.map((q) => dist(q, c)));
  return { ok: px.some((q) => isColour(q, c, tol)), best };
}

/** The share of 16 directions around `p` in which the ring of radius `rad` (±1 px, for the
 *  antialiased stroke) has colour `c`. */
async function ringShare(id, p, rad, c, shot, tol = 60) {
  const pts = [];
  for (let k = 0; k < 16; k++) {
    const a = (k / 16) * 2 * Math.PI;
    for (const r of [rad - 1, rad, rad + 1]) pts.push([p[0] + r * Math.cos(a), p[1] + r * Math.sin(a)]);
  }
  const px = await pixels(id, pts, shot);
  let hits = 0;
  for (let k = 0; k < 16; k++) {
    if (px.slice(3 * k, 3 * k + 3).some((q) => isColour(q, c, tol))) hits++;
  }
  return hits / 16;
}

test("a circumcenter inserted: the new vertex in its colour where the engine put it", async () => {
  const id = await mount("px-insert", { example: "polygon-with-holes", angle: 25 });
  const { s, ev } = await showFirst(id, "InsertCircumcenter");
  const p = screen(s, [ev.at.x, ev.at.y]);
  const [centre] = await pixels(id, [p], "pixels-insert.png");
  assert.ok(isColour(centre, COLORS.new_vertex, 45),
    `pixel ${centre} at the new vertex ${p}, want ${COLORS.new_vertex}`);
});

test("a circumcenter rejected: an open red circle at it, the encroached subsegment in red", async () => {
  const id = await mount("px-reject", { lesson: "a-rejected-circumcenter" });
  const { s, ev, pos } = await showFirst(id, "RejectCircumcenter");
  const p = screen(s, [ev.at.x, ev.at.y]);
  const ring = await ringShare(id, p, 4.5, COLORS.rejected, "pixels-reject.png");
  assert.ok(ring >= 0.75, `${ring * 16} of 16 ring pixels around the rejected point are red`);
  const [centre] = await pixels(id, [p], "pixels-reject.png");
  assert.ok(dist(centre, COLORS.rejected) > 60, `the circle is open (centre ${centre})`);
  const sub = ev.encroached.find((e) => !(ev.declined || []).some((d) => d.subsegment.ends[0] === e.ends[0]
    && d.subsegment.ends[1] === e.ends[1]));
  assert.ok(sub, "an encroached subsegment is reported");
  const [a, b] = sub.ends.map((v) => pos.get(v));
  const q = screen(s, [(3 * a[0] + b[0]) / 4, (3 * a[1] + b[1]) / 4]);
  const near = await colourNear(id, s, q, COLORS.encroached, 1, "pixels-reject.png");
  assert.ok(near.ok, `the encroached subsegment at ${q}: nearest colour ${near.best} off`);
});

test("a subsegment split: the new vertex on it and the subsegment in the encroached colour", async () => {
  const id = await mount("px-split", { lesson: "a-rejected-circumcenter" });
  const { s, ev, pos } = await showFirst(id, "SplitSubsegment");
  const p = screen(s, [ev.at.x, ev.at.y]);
  const [centre] = await pixels(id, [p], "pixels-split.png");
  assert.ok(isColour(centre, COLORS.new_vertex, 45), `pixel ${centre} at the split point`);
  const [a, b] = ev.subsegment.ends.map((v) => pos.get(v));
  const q = screen(s, [(3 * a[0] + b[0]) / 4, (3 * a[1] + b[1]) / 4]);
  const near = await colourNear(id, s, q, COLORS.encroached, 1, "pixels-split.png");
  assert.ok(near.ok, `the split subsegment at ${q}: nearest colour ${near.best} off`);
});

test("a free vertex deleted (Chew): a violet circle where the vertex was", async () => {
  const id = await mount("px-delete", { lesson: "chew-s-deletion" });
  const { s, ev } = await showFirst(id, "DeleteVertex");
  const p = screen(s, [ev.at.x, ev.at.y]);
  const ring = await ringShare(id, p, 5, COLORS.deleted, "pixels-delete.png");
  assert.ok(ring >= 0.75, `${ring * 16} of 16 ring pixels around the deleted vertex are violet`);
});

test("a split declined (Terminator): the declined subsegment in blue", async () => {
  const id = await mount("px-decline", { lesson: "the-terminator-declines-a-split" });
  const { s, ev, pos } = await showFirst(id, "DeclineSplit");
  const d = ev.declined[0];
  const [a, b] = d.subsegment.ends.map((v) => pos.get(v));
  const q = screen(s, [(3 * a[0] + b[0]) / 4, (3 * a[1] + b[1]) / 4]);
  const near = await colourNear(id, s, q, COLORS.declined, 1, "pixels-decline.png");
  assert.ok(near.ok, `the declined subsegment at ${q}: nearest colour ${near.best} off`);
  const p = screen(s, [ev.at.x, ev.at.y]);
  const ring = await ringShare(id, p, 4.5, COLORS.rejected, "pixels-decline.png");
  assert.ok(ring >= 0.75, `${ring * 16} of 16 ring pixels around the declined point are red`);
});
