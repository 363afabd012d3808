// Exercise mode and animations for slides (issue #19), on the course page (web/course.html):
// an exercise widget stops before a rejected circumcenter and judges "reject" right and
// "accept" (in a second identical widget) wrong; a next-point answer at the engine's point is
// right and one far away is not; the score survives stepping back; a click on the canvas
// answers; animationSvg(0, 20) is an SVG with a group per step whose playback changes where
// the mesh changed. Every wait is on the widgets' state export.
import { test, before } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import { useBrowser, waitWidget, settledWidget, artifact } from "./harness.mjs";

const env = useBrowser();
let page;
const pageErrors = [];
before(async () => {
  await env.ready;
  page = await env.browser.newPage({ viewport: { width: 1000, height: 900 } });
  page.on("pageerror", (e) => pageErrors.push(String(e)));
  await page.goto(`${env.server.url}/web/course.html`);
  await page.evaluate(() => window.Refinery.ready);
});

/** Mounts a widget with these options in a new element with this id. */
async function mount(id, options) {
  await page.evaluate(async ([id, options]) => {
    const el = document.createElement("div");
    el.id = id;
    document.body.appendChild(el);
    await window.Refinery.mount(el, options);
  }, [id, options]);
}

const answer = (id, value) =>
  page.evaluate(([id, v]) => document.getElementById(id).refinery.answer(v), [id, value]);

const awaiting = (id, what) => waitWidget(page, id, (s) => s.exercise && s.exercise.awaiting, what);

test("accept-or-reject: stops before the rejection; reject is right, accept is not", async () => {
  // The course page's own widget, and a second identical one.
  await mount("exercise-2", {
    lesson: "a-rejected-circumcenter", mode: "exercise", exercise: "accept-or-reject",
  });
  for (const [id, value, right] of [["exercise", "reject", true], ["exercise-2", "accept", false]]) {
    const s = await awaiting(id, "the question");
    assert.equal(s.exercise.kind, "accept-or-reject");
    assert.equal(s.exercise.step, s.step + 1, `${id}: stopped before the event asked about`);
    assert.notEqual(s.last_event_kind, "reject", `${id}: the rejection is not shown yet`);
    assert.deepEqual([s.exercise.asked, s.exercise.correct], [0, 0]);
    // Stepping does not pass a question waiting (the frame count read as the command is
    // sent: the command is taken on the widget's next frame).
    const sent = await page.evaluate((id) => {
      const w = document.getElementById(id).refinery;
      const f = w.state().frames;
      w.step(3);
      return f;
    }, id);
    const held = await waitWidget(page, id, (t) => t.frames > sent, "a frame after the command");
    assert.equal(held.step, s.step, `${id}: held at the question`);
    await answer(id, value);
    const a = await waitWidget(page, id, (t) => t.exercise.asked === 1, "the answer judged");
    assert.equal(a.last_event_kind, "reject", `${id}: the event shown is the rejection`);
    assert.equal(a.step, s.step + 1);
    assert.equal(a.exercise.last.correct, right, `${id}: ${value} -> ${a.exercise.last.feedback}`);
    assert.equal(a.exercise.correct, right ? 1 : 0);
    assert.match(a.exercise.last.feedback, /rejected/);
  }
});

test("next-point: the engine's point is right, far away is not; the score survives stepping back", async () => {
  const opts = { example: "narrow-slot", mode: "exercise", exercise: "next-point" };
  await mount("points-a", opts);
  await mount("points-b", opts);
  const a0 = await awaiting("points-a", "a next-point question");
  assert.equal(a0.exercise.kind, "next-point");
  // Far away: outside the drawing.
  await answer("points-a", { x: 1e6, y: -1e6 });
  const a1 = await waitWidget(page, "points-a", (t) => t.exercise.asked === 1, "judged");
  assert.equal(a1.exercise.last.correct, false, a1.exercise.last.feedback);
  assert.equal(a1.step, a0.exercise.step, "the event is shown after the answer");
  const at = a1.last_event_data.InsertCircumcenter?.at ?? a1.last_event_data.SplitSubsegment?.at;
  assert.ok(at, `a vertex was inserted: ${JSON.stringify(a1.last_event_data)}`);
  // The same question in the identical widget, answered at the engine's point.
  const b0 = await awaiting("points-b", "the same question");
  assert.equal(b0.exercise.step, a0.exercise.step);
  await answer("points-b", { x: at.x, y: at.y });
  const b1 = await waitWidget(page, "points-b", (t) => t.exercise.asked === 1, "judged");
  assert.equal(b1.exercise.last.correct, true, b1.exercise.last.feedback);
  // Back to the start: the score stays, and forward again asks nothing already answered.
  await page.evaluate(() => document.getElementById("points-b").refinery.reset());
  const back = await waitWidget(page, "points-b", (t) => t.step === 0, "reset");
  assert.deepEqual([back.exercise.asked, back.exercise.correct], [1, 1]);
  await page.evaluate(() => document.getElementById("points-b").refinery.play(true));
  const again = await awaiting("points-b", "the next question");
  assert.ok(again.exercise.step > b0.exercise.step, "the answered step is not asked again");
  assert.deepEqual([again.exercise.asked, again.exercise.correct], [1, 1]);
});

test("a click on the canvas answers where the point is", async () => {
  const opts = { example: "narrow-slot", mode: "exercise", exercise: "next-point", height: 400 };
  // Where the engine will put it: the point an identical widget shows after an answer.
  await mount("click-ref", opts);
  await awaiting("click-ref", "the reference's question");
  await answer("click-ref", { x: 1e6, y: 1e6 });
  const ref = await waitWidget(page, "click-ref", (t) => t.exercise.asked === 1, "revealed");
  await mount("click", opts);
  await page.evaluate(() => document.getElementById("click").scrollIntoView());
  // The question with the widget's canvas and view settled (they are fitted over its first
  // frames; the click is judged within a fifth of the shortest edge).
  const s = await settledWidget(page, "click", (t) => t.exercise && t.exercise.awaiting,
    (t) => [t.canvas, t.view], "a question");
  assert.equal(s.exercise.step, ref.exercise.last.step);
  const d = ref.last_event_data;
  const at = d.InsertCircumcenter?.at ?? d.SplitSubsegment?.at;
  const [cx, cy, cw, ch] = s.canvas;
  const px = cx + cw / 2 + (at.x - s.view.center_x) * s.view.scale;
  const py = cy + ch / 2 - (at.y - s.view.center_y) * s.view.scale;
  const box = await page.evaluate(() => {
    const r = document.querySelector("#click canvas").getBoundingClientRect();
    return { x: r.left, y: r.top };
  });
  await page.mouse.click(box.x + px, box.y + py);
  const a = await waitWidget(page, "click", (t) => t.exercise.asked === 1, "the click judged");
  assert.equal(a.exercise.last.correct, true, a.exercise.last.feedback);
});

test("animationSvg(0, 20): a group per step, self-contained, and it plays", async () => {
  const svg = await page.evaluate(() => document.getElementById("lesson").refinery.animationSvg(0, 20));
  assert.ok(svg.length < 2e6, `${svg.length} bytes`);
  assert.ok(!/<script|href=/.test(svg), "no script, no external reference");
  const info = await page.evaluate((text) => {
    const doc = new DOMParser().parseFromString(text, "image/svg+xml");
    const err = doc.querySelector("parsererror");
    return {
      error: err ? err.textContent : null,
      root: doc.documentElement.nodeName,
      steps: Array.from(doc.querySelectorAll("g[data-step]")).map((g) => Number(g.getAttribute("data-step"))),
    };
  }, svg);
  assert.equal(info.error, null);
  assert.equal(info.root, "svg");
  assert.deepEqual(info.steps, Array.from({ length: 21 }, (_, k) => k), "a frame per step 0..20");
  // Played in Chromium: two moments of the animation differ (frames of 0.5 s).
  const p2 = await env.browser.newPage({ viewport: { width: 820, height: 820 } });
  await p2.setContent(`<html><body style="margin:0">${svg}</body></html>`);
  // Two animation frames after setting the time, the page has drawn it. On a busy machine
  // Chromium may refuse a capture before its compositor has a frame ("Unable to capture
  // screenshot"): then wait for two more frames and try again.
  const frames = () => p2.evaluate(() => new Promise((r) =>
    requestAnimationFrame(() => requestAnimationFrame(r))));
  const shot = async (t) => {
    await p2.evaluate((t) => {
      const s = document.querySelector("svg");
      s.pauseAnimations();
      s.setCurrentTime(t);
    }, t);
    for (let k = 0; ; k++) {
      await frames();
      try {
        return await p2.screenshot();
      } catch (e) {
        if (k >= 20 || !/Unable to capture screenshot/.test(String(e))) throw e;
      }
    }
  };
  const early = await shot(0.1);
  const late = await shot(9.9);
  fs.writeFileSync(artifact("animation-late.png"), late);
  assert.notDeepEqual(early, late, "the mesh changed between 0.1 s and 9.9 s");
  await p2.close();
});

test("bad exercise options are errors that name the option", async () => {
  for (const [opts, want] of [
    [{ example: "narrow-slot", mode: "exercise", exercise: "guess" }, /exercise: "guess"/],
    [{ example: "narrow-slot", exercise: "next-point" }, /only with mode="exercise"/],
  ]) {
    const msg = await page.evaluate(async (opts) => {
      const el = document.createElement("div");
      document.body.appendChild(el);
      try { await window.Refinery.mount(el, opts); return "mounted"; } catch (e) { return String(e && e.message ? e.message : e); }
    }, opts);
    assert.match(msg, want);
  }
  const bad = await page.evaluate(() => {
    try { document.getElementById("exercise").refinery.answer("maybe"); return "accepted"; } catch (e) { return String(e); }
  });
  assert.match(bad, /accept/);
  assert.deepEqual(pageErrors, [], "no page errors");
});
