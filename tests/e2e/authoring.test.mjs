// Authoring in the app (#31): a lesson written in the Lessons tab's editor (two steps, two
// captions, a highlight), shared as a snippet, pasted into a fresh page, plays its captions
// at its steps with its highlight; the iframe form of the same lesson shows it too, and
// Share's preview shows that frame. Waits on the state export only.
import { test, before } from "node:test";
import assert from "node:assert/strict";
import { useBrowser, waitState, clickWidget, settled, state } from "./harness.mjs";

const env = useBrowser();
let page;
before(async () => {
  await env.ready;
  page = await env.browser.newPage({ viewport: { width: 1400, height: 950 } });
  await page.goto(`${env.server.url}/index.html`);
  await waitState(page, (s) => s.started && s.frames > 2, "the app");
});

const CAPTION_0 = "The CDT: every skinny triangle, ratio above $B = 1/(2\\sin\\theta)$, is queued.";
const CAPTION_3 = "Three steps on; shaded by quality.";

async function typeInto(name, text) {
  await clickWidget(page, name);
  await page.keyboard.type(text);
  await waitState(page, (s) => s.frames > 0, "typed");
}

test("a lesson written in the app, shared as a snippet, plays on a fresh page", async () => {
  await clickWidget(page, "Examples");
  await clickWidget(page, "Narrow slot");
  await waitState(page, (s) => s.input_vertices === 8 && s.step === 0, "the narrow slot");
  await clickWidget(page, "Lessons");
  await clickWidget(page, "lesson add step");
  await waitState(page, (s) => s.lesson_draft_steps === 1, "a step added");
  await typeInto("lesson caption 0", CAPTION_0);
  // On to step 3 with the quality shading, and a second step there.
  await page.evaluate(() => {
    window.refinery.handle.command(JSON.stringify({ step: 3 }));
    window.refinery.handle.command(JSON.stringify({ view: { shading: "quality" } }));
  });
  await waitState(page, (s) => s.step === 3 && s.shading === "quality", "step 3, shaded");
  await clickWidget(page, "lesson add step");
  await waitState(page, (s) => s.lesson_draft_steps === 2, "a second step");
  await typeInto("lesson caption 1", CAPTION_3);
  await clickWidget(page, "lesson share");
  const s = await settled(page, (t) => t.share && t.share.snippet.includes("lesson-json")
    && t.share.snippet.includes("Three steps on"), (t) => t.share, "Share with the lesson");
  const { snippet, frame_url: frameUrl } = s.share;
  assert.ok(snippet.includes('data-example="narrow-slot"'), snippet);
  // The lesson being written is kept with the drawing: a reload finds it.
  await page.reload();
  const again = await waitState(page, (t) => t.started && t.frames > 2, "the app reloaded");
  assert.equal(again.lesson_draft_steps, 2, "the lesson survives a reload");
  assert.ok(snippet.includes(`src="${env.server.url}/web/embed.js"`), snippet);
  // The preview shows the frame as it will look (Share opened again after the reload).
  await clickWidget(page, "Lessons");
  await clickWidget(page, "lesson share");
  const s2 = await settled(page, (t) => t.share && t.share.frame_url.includes("Three%20steps%20on"),
    (t) => t.share, "Share again, with the lesson kept");
  // The widget's look chosen in Share: exercise mode, then lesson with the log panel, and a
  // height from the slider (clicked near its right end); each is in the frame's link.
  await clickWidget(page, "share mode exercise");
  await settled(page, (t) => t.share && t.share.frame_url.includes("mode=exercise"), (t) => t.share, "mode=exercise");
  await clickWidget(page, "share mode lesson");
  await clickWidget(page, "share panel log");
  const s3 = await settled(page, (t) => t.share && t.share.frame_url.includes("mode=lesson") &&
    /panels=[^&]*log/.test(t.share.frame_url), (t) => t.share, "lesson with the log panel");
  const [hx, hy, hw, hh] = s3.widgets["share height"];
  await page.mouse.click(hx + hw * 0.6, hy + hh / 2);
  const s4 = await settled(page, (t) => t.share && t.share.frame_height !== s3.share.frame_height,
    (t) => t.share, "a new height");
  const h = Number(new URL(s4.share.frame_url).hash.match(/height=(\d+)/)[1]);
  assert.ok(h > 480 && h <= 1200, `the height chosen is in the link: ${s4.share.frame_url}`);
  assert.ok(s4.share.iframe.includes(`height="${s4.share.frame_height}"`), s4.share.iframe);
  // Preview: the frame as it will look, its widget live with that look.
  await clickWidget(page, "share preview");
  await page.waitForFunction((u) => document.getElementById("preview_frame").src === u,
    s4.share.frame_url, { timeout: 30000 });
  const preview = page.frames().find((f) => f.url() === s4.share.frame_url);
  assert.ok(preview, "the preview's frame");
  const ps = await preview.waitForFunction(() => {
    const w = document.getElementById("widget");
    const s = w && w.refinery && w.refinery.state();
    return s && s.live && s.frames > 2 && s.triangles > 0 && s.lesson_step && s;
  }, null, { timeout: 90000 }).then((x) => x.jsonValue());
  assert.equal(ps.lesson_step.caption, CAPTION_0, "the preview plays the lesson");
  assert.ok(ps.widgets && Object.keys(ps.widgets).some((k) => /log/i.test(k)), `the log panel: ${Object.keys(ps.widgets)}`);

  // A fresh page: the snippet pasted in (its script element made anew, as a parser would).
  const fresh = await env.browser.newPage({ viewport: { width: 900, height: 900 } });
  const errors = [];
  fresh.on("pageerror", (e) => errors.push(String(e)));
  await fresh.goto(`${env.server.url}/tests/e2e/fixtures/blank.html`);
  await fresh.evaluate((snippet) => {
    const t = document.createElement("template");
    t.innerHTML = snippet;
    for (const n of Array.from(t.content.childNodes)) {
      if (n.nodeName === "SCRIPT") {
        const s = document.createElement("script");
        s.src = n.getAttribute("src");
        document.head.appendChild(s);
      } else {
        document.getElementById("here").appendChild(n);
      }
    }
  }, snippet);
  const w = () => fresh.evaluate(() => document.querySelector("[data-refinery]").refinery.state());
  await fresh.waitForFunction(() => {
    const el = document.querySelector("[data-refinery]");
    return el && el.refinery && el.refinery.state().live && el.refinery.state().frames > 1;
  }, null, { timeout: 90000 });
  let st = await w();
  assert.equal(st.step, 0);
  assert.equal(st.lesson_step.caption, CAPTION_0);
  assert.equal(await fresh.locator(".refinery-caption").textContent(), CAPTION_0, "the caption as typed, $ and all");
  assert.equal(st.shading, "plain");
  // Next: the lesson's second step, its caption and its highlight.
  await fresh.locator(".refinery-lesson button", { hasText: "›" }).click();
  await fresh.waitForFunction(() => {
    const s = document.querySelector("[data-refinery]").refinery.state();
    return s.step === 3 && s.lesson_step.index === 1 && s.shading === "quality";
  }, null, { timeout: 60000 });
  assert.equal(await fresh.locator(".refinery-caption").textContent(), CAPTION_3);
  // Back with the widget's own control: the caption follows.
  await fresh.evaluate(() => document.querySelector("[data-refinery]").refinery.back(1));
  await fresh.waitForFunction(() => {
    const s = document.querySelector("[data-refinery]").refinery.state();
    return s.step === 2 && s.lesson_step.index === 0;
  }, null, { timeout: 60000 });
  assert.equal(await fresh.locator(".refinery-caption").textContent(), CAPTION_0);
  // state() is never behind its step: read in the same moment the step arrives, the lesson's
  // index and the caption on the page are already the step's.
  const at3 = await fresh.evaluate(() => new Promise((done) => {
    const el = document.querySelector("[data-refinery]");
    el.refinery.seek(3);
    const poll = () => {
      const s = el.refinery.state();
      if (s.step !== 3) return requestAnimationFrame(poll);
      done({ index: s.lesson_step.index, caption: el.querySelector(".refinery-caption").textContent });
    };
    poll();
  }));
  assert.deepEqual(at3, { index: 1, caption: CAPTION_3 });
  assert.deepEqual(errors, []);

  // The iframe form: the same lesson in embed.html.
  const framed = await env.browser.newPage({ viewport: { width: 800, height: 700 } });
  await framed.goto(frameUrl);
  await framed.waitForFunction(() => {
    const el = document.getElementById("widget");
    return el.refinery && el.refinery.state().live && el.refinery.state().lesson_step;
  }, null, { timeout: 90000 });
  assert.equal(await framed.locator(".refinery-caption").textContent(), CAPTION_0);
  await fresh.close();
  await framed.close();
});

test("a lesson's bad JSON is an error naming the culprit, in that widget only", async () => {
  const p = await env.browser.newPage();
  await p.goto(`${env.server.url}/tests/e2e/fixtures/blank.html`);
  const out = await p.evaluate(async () => {
    const s = document.createElement("script");
    s.src = "../../../web/embed.js";
    document.head.appendChild(s);
    await new Promise((r) => { s.onload = r; });
    const cases = {
      notjson: "{steps:",
      nosteps: '{"title": "x"}',
      badstep: '{"steps": [{"step": -2, "caption": "a"}]}',
      badkey: '{"steps": [{"step": 1, "caption": "a", "colour": "red"}]}',
      badhl: '{"steps": [{"step": 1, "caption": "a", "highlight": {"overlays": "sparkles"}}]}',
      good: '{"steps": [{"step": 0, "caption": "fine"}]}',
    };
    for (const [id, json] of Object.entries(cases)) {
      const d = document.createElement("div");
      d.id = id;
      d.setAttribute("data-refinery", "");
      d.setAttribute("data-example", "narrow-slot");
      d.setAttribute("data-lesson-json", json);
      document.body.appendChild(d);
    }
    await window.Refinery.scan();
    const r = {};
    for (const id of Object.keys(cases)) {
      const el = document.getElementById(id);
      const e = el.querySelector(".refinery-error");
      r[id] = e ? e.textContent : null;
    }
    return r;
  });
  assert.match(out.notjson, /lesson-json: not JSON/);
  assert.match(out.nosteps, /lesson-json: steps/);
  assert.match(out.badstep, /steps\[0\]\.step/);
  assert.match(out.badkey, /steps\[0\]: unknown key "colour"/);
  await p.waitForFunction(() => document.querySelector("#badhl .refinery-error"), null, { timeout: 60000 });
  assert.match(await p.locator("#badhl .refinery-error").textContent(), /highlight.*sparkles/);
  assert.equal(out.good, null);
  await p.close();
});
