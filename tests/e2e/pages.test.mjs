// Course pages of any length (#31): a page of 40 widgets (generated here: the examples and
// the lessons in turn, lesson mode, 320 px high, a paragraph between them) scrolled from top
// to bottom and back; a lost WebGL context; a widget parked and revived keeping its step,
// its view and its exercise's score. Every wait is on a condition of the widgets' states
// (or of the page's census of them), never on the clock.
import { test, before } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import { useBrowser, artifact } from "./harness.mjs";

const env = useBrowser();
const EXAMPLES = ["polygon-with-holes", "narrow-slot", "segments-at-1", "segments-at-5",
  "segments-at-10", "three-segments-fig-20", "mutual-encroachment-fig-24", "fan-of-segments",
  "comb-of-long-close-segments", "tiny-segment-at-a-tip-fig-37", "guitar-fig-a-3"];
const LESSONS = ["ruppert-from-start-to-finish", "a-rejected-circumcenter", "chew-s-deletion",
  "mutual-encroachment-and-concentric-shells", "a-subsegment-cluster-split-as-a-unit",
  "the-terminator-declines-a-split", "circles-against-lenses", "exterior-triangles-removed-first",
  "a-quality-ordered-queue-at-33"];
const N = 40;
// The bound on the page's wasm memory at the end of the scroll (its heap never shrinks: it
// is the most the live widgets needed at once, LIVE_CAP of them).
const MEMORY_BOUND = 64 * 2 ** 20;

function pageOf40() {
  let body = "";
  for (let i = 0; i < N; i++) {
    const k = Math.floor(i / 2);
    const what = i % 2 === 0
      ? `data-example="${EXAMPLES[k % EXAMPLES.length]}"`
      : `data-lesson="${LESSONS[k % LESSONS.length]}"`;
    // Widget 1 is an exercise (its score must survive parking).
    const mode = i === 1 ? `data-mode="exercise" data-exercise="accept-or-reject"` : `data-mode="lesson"`;
    body += `<h2>Figure ${i}</h2><p>${"A paragraph of lecture notes between the figures. ".repeat(8)}</p>\n` +
      `<div id="w${i}" data-refinery ${what} ${mode} data-height="320"></div>\n`;
  }
  return `<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>40 widgets</title>
<style>body{max-width:760px;margin:1em auto;font:16px/1.5 serif}</style>
<script src="../../../web/embed.js" defer></script></head><body>${body}</body></html>`;
}

let page;
const consoleLines = [];
const errors = [];
before(async () => {
  await env.ready;
  fs.mkdirSync(artifact("pages"), { recursive: true });
  fs.writeFileSync(artifact("pages/forty.html"), pageOf40());
  page = await env.browser.newPage({ viewport: { width: 900, height: 800 } });
  page.on("console", (m) => consoleLines.push(m.text()));
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(`${env.server.url}/tests/artifacts/pages/forty.html`);
  await page.waitForFunction(() => window.Refinery, null, { timeout: 60000 });
  await page.evaluate(() => window.Refinery.ready);
});

const census = () => page.evaluate(() => window.Refinery.census());
const wstate = (i) => page.evaluate((i) => document.getElementById(`w${i}`).refinery.state(), i);

/** Scrolls widget i into the middle of the viewport and waits until it is live and has drawn
 *  its mesh. Returns its state. */
async function visit(i) {
  await page.evaluate((i) => document.getElementById(`w${i}`).scrollIntoView({ block: "center" }), i);
  await page.waitForFunction((i) => {
    const s = document.getElementById(`w${i}`).refinery.state();
    return s.live && s.frames > 2 && s.triangles > 0 && !document.querySelector(`#w${i} .refinery-picture`);
  }, i, { timeout: 120000 });
  return wstate(i);
}

// The canvas's colours for the mesh (crates/app/src/colors.rs): triangle edges and subsegments.
const EDGE = [90, 110, 140];
const SUBSEGMENT = [20, 20, 30];

/** The widget's canvas has its mesh drawn: inside the box the drawing's vertices cover on
 *  screen (from the state's view; the step controls are outside it), many pixels have the
 *  colour of the mesh's edges or subsegments, and outside it almost none of the edges'. */
async function drawn(i, s) {
  const png = await page.locator(`#w${i} canvas.refinery-canvas`).screenshot();
  const b64 = png.toString("base64");
  const [cx, cy, cw, ch] = s.canvas;
  const xs = s.drawing.vertices.map((v) => cx + cw / 2 + (v.x - s.view.center_x) * s.view.scale);
  const ys = s.drawing.vertices.map((v) => cy + ch / 2 - (v.y - s.view.center_y) * s.view.scale);
  const box = [Math.max(cx, Math.min(...xs)), Math.max(cy, Math.min(...ys)),
    Math.min(cx + cw, Math.max(...xs)), Math.min(cy + ch, Math.max(...ys))];
  return page.evaluate(async ([b64, box, EDGE, SUBSEGMENT]) => {
    const img = new Image();
    img.src = "data:image/png;base64," + b64;
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.width; c.height = img.height;
    const g = c.getContext("2d");
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const near = (p, q) => Math.hypot(d[p] - q[0], d[p + 1] - q[1], d[p + 2] - q[2]) < 40;
    let inside = 0, edges = 0, outsideEdges = 0, outside = 0;
    for (let y = 0; y < c.height; y += 2) {
      for (let x = 0; x < c.width; x += 2) {
        const p = 4 * (y * c.width + x);
        const inBox = x >= box[0] && x <= box[2] && y >= box[1] && y <= box[3];
        const e = near(p, EDGE) || near(p, SUBSEGMENT);
        if (inBox) { inside++; if (e) edges++; } else { outside++; if (near(p, EDGE)) outsideEdges++; }
      }
    }
    return { box, inside, edges, outside, outsideEdges };
  }, [b64, box, EDGE, SUBSEGMENT]);
}

test("40 widgets: every one drawn and stepping in view, never more live than the cap, none lost", async () => {
  const cap = await page.evaluate(() => window.Refinery.LIVE_CAP);
  assert.ok(cap <= 12, "well under Chromium's 16 contexts");
  const c0 = await census();
  assert.equal(c0.widgets.length, N);
  assert.ok(c0.live <= cap && c0.waiting >= N - cap, `widgets far down the page wait: ${JSON.stringify(c0)}`);
  const stepped = {};
  const order = [...Array(N).keys()];
  for (const i of [...order, ...order.slice().reverse()]) {
    const s = await visit(i);
    assert.equal(s.error, null, `w${i}: ${s.error}`);
    const px = await drawn(i, s);
    assert.ok(px.inside > 400 && px.edges >= 40 && px.edges >= px.inside / 200,
      `w${i} drawn with its mesh: ${JSON.stringify(px)}`);
    if (i === 1) continue; // the exercise: below
    // A step when asked (and once more on the way back).
    const before = s.step;
    await page.evaluate((i) => document.getElementById(`w${i}`).refinery.step(1), i);
    await page.waitForFunction(([i, b]) => document.getElementById(`w${i}`).refinery.state().step === b + 1,
      [i, before], { timeout: 60000 });
    if (stepped[i] !== undefined) assert.equal(before, stepped[i], `w${i} came back at its step`);
    stepped[i] = before + 1;
    const c = await census();
    assert.ok(c.live <= cap, `at most ${cap} live: ${c.live}`);
    assert.equal(c.lost, 0, "no context lost");
  }
  const end = await census();
  assert.ok(end.widgets.some((w) => w.parks > 0 && w.starts > 1), "widgets were parked and revived");
  assert.equal(end.contexts_lost, 0, "no context was lost on the page, recovered or not");
  assert.equal(end.widgets.reduce((a, w) => a + w.contexts_lost, 0), 0, "no widget lost its context");
  const lostLines = consoleLines.filter((l) => /WebGL|context lost|CONTEXT_LOST/i.test(l));
  assert.deepEqual(lostLines, [], "the browser never warned of too many contexts");
  const mem = await page.evaluate(() => window.Refinery.memoryBytes());
  console.log(`# 40 widgets: wasm memory ${(mem / 2 ** 20).toFixed(0)} MB after the scroll; ` +
    `${end.widgets.filter((w) => w.parks > 0).length} parked at least once`);
  fs.writeFileSync(artifact("pages-forty.json"), JSON.stringify({ memory_bytes: mem, census: end }, null, 1));
  assert.ok(mem < MEMORY_BOUND, `wasm memory ${mem} under ${MEMORY_BOUND}`);
  assert.deepEqual(errors, []);
});

test("a parked widget comes back with its step, its view and its exercise's score", async () => {
  const s0 = await visit(1);
  await page.waitForFunction(() => document.getElementById("w1").refinery.state().exercise.awaiting,
    null, { timeout: 60000 });
  await page.evaluate(() => document.getElementById("w1").refinery.answer("reject"));
  const answered = await page.waitForFunction(() => {
    const s = document.getElementById("w1").refinery.state();
    return s.exercise.asked === 1 && s;
  }, null, { timeout: 60000 }).then((h) => h.jsonValue());
  // Panned: the view is its own, not the fitted one.
  const box = await page.locator("#w1 canvas.refinery-canvas").boundingBox();
  await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2); // engage it
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down({ button: "right" });
  await page.mouse.move(box.x + box.width / 2 + 40, box.y + box.height / 2 + 25, { steps: 4 });
  await page.mouse.up({ button: "right" });
  const panned = await page.waitForFunction((v) => {
    const s = document.getElementById("w1").refinery.state();
    return s.view.center_x !== v.center_x && s;
  }, s0.view, { timeout: 60000 }).then((h) => h.jsonValue());
  // Far away: parked (its picture shown), then back.
  await visit(N - 1);
  await visit(N - 10);
  await page.waitForFunction(() => document.getElementById("w1").refinery.state().lifecycle === "parked",
    null, { timeout: 60000 });
  assert.equal(await page.locator("#w1 .refinery-picture").count(), 1, "a picture while parked");
  assert.equal(await page.locator("#w1 canvas.refinery-canvas").count(), 0, "no canvas (no context) while parked");
  // A bad call on a parked widget is an error at once (not when it wakes), and wakes nothing.
  const bad = await page.evaluate(() => {
    try { document.getElementById("w1").refinery.back(-2); return "accepted"; } catch (e) { return String(e); }
  });
  assert.match(bad, /unknown command/);
  assert.equal((await wstate(1)).lifecycle, "parked");
  const back = await visit(1);
  assert.equal(back.step, answered.step, "the step");
  assert.deepEqual([back.exercise.asked, back.exercise.correct], [answered.exercise.asked, answered.exercise.correct],
    "the score");
  assert.deepEqual(back.view, panned.view, "the view");
  assert.ok(back.parks >= 1 && back.starts >= 2);
});

test("a lost WebGL context is said in state() and the widget draws again", async () => {
  const s = await visit(5);
  const oldCanvas = await page.evaluate(() => {
    const c = document.querySelector("#w5 canvas.refinery-canvas");
    c.dataset.old = "1";
    const gl = c.getContext("webgl2") || c.getContext("webgl");
    gl.getExtension("WEBGL_lose_context").loseContext();
    return true;
  });
  assert.ok(oldCanvas);
  // Said, then (in view) drawn again on a new canvas, at the same step.
  const again = await page.waitForFunction(() => {
    const st = document.getElementById("w5").refinery.state();
    const c = document.querySelector("#w5 canvas.refinery-canvas");
    return st.contexts_lost === 1 && st.live && st.frames > 2 && c && !c.dataset.old &&
      !document.querySelector("#w5 .refinery-picture") && st;
  }, null, { timeout: 60000 }).then((h) => h.jsonValue());
  assert.equal(again.step, s.step);
  const px = await drawn(5, again);
  assert.ok(px.inside > 400 && px.edges >= 40, `drawn again: ${JSON.stringify(px)}`);
  assert.equal((await census()).contexts_lost, 1, "the page's count of lost contexts");
});
