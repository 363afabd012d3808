// `make dist`'s folder (#31), copied alone to an empty directory and served under a sub-path
// of another server, as an author uploads it: the app, the course page (with a lesson read
// from a .json beside it), the iframe page, and the interactive paper — every page without
// errors, every widget on it live when scrolled to (web/paper.html's figures one by one).
// Waits on the widgets' states only.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { execFileSync } from "node:child_process";
import { useBrowser, startServer, ROOT, waitState, clickWidget, settled } from "./harness.mjs";

const env = useBrowser();
const SUB = "courses/geometry-2027/refinery";
let site;
let base;


before(async () => {
  await env.ready;
  execFileSync(path.join(ROOT, "scripts", "dist.sh"), ["--prebuilt"], { cwd: ROOT, stdio: "inherit" });
  const root = fs.mkdtempSync(path.join(os.tmpdir(), "refinery-site-"));
  const dest = path.join(root, SUB);
  fs.mkdirSync(path.dirname(dest), { recursive: true });
  fs.cpSync(path.join(ROOT, "dist", "web"), dest, { recursive: true });
  // Only the folder: nothing of the repository beside it.
  assert.ok(!fs.existsSync(path.join(root, "web")) && !fs.existsSync(path.join(root, "index.html")));
  site = await startServer(root);
  base = `${site.url}/${SUB}`;
});
after(() => site && site.stop());

test("dist/refinery-web.zip holds exactly the folder's files", () => {
  const listing = (dir, pre = "") => fs.readdirSync(dir, { withFileTypes: true }).flatMap((d) =>
    d.isDirectory() ? listing(path.join(dir, d.name), `${pre}${d.name}/`) : [`${pre}${d.name}`]);
  const files = listing(path.join(ROOT, "dist", "web")).sort();
  const zipped = execFileSync("python3", ["-c", `
import sys, zipfile
for n in sorted(zipfile.ZipFile(sys.argv[1]).namelist()):
    if not n.endswith("/"): print(n)
`, path.join(ROOT, "dist", "refinery-web.zip")], { encoding: "utf8" }).trim().split("\n");
  const inner = zipped.map((n) => n.replace(/^web\//, "").replace(/^refinery-web\//, ""));
  assert.deepEqual(inner.sort(), files);
  for (const f of ["index.html", "embed.js", "embed.html", "frame.js", "course.html", "paper.html", "README.md"]) {
    assert.ok(files.includes(f), `${f} in the folder`);
  }
  assert.ok(files.some((f) => /^pkg\/.*\.wasm$/.test(f)) && files.some((f) => /^pkg-engine\/.*\.wasm$/.test(f)), "both wasm modules");
});

async function open(url) {
  const page = await env.browser.newPage({ viewport: { width: 1000, height: 850 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  const ours = (u) => !u.endsWith("/favicon.ico"); // the browser asks the site's root for it
  page.on("requestfailed", (r) => { if (ours(r.url())) errors.push(`request failed: ${r.url()}`); });
  page.on("response", (r) => { if (r.status() >= 400 && ours(r.url())) errors.push(`${r.status()} ${r.url()}`); });
  await page.goto(url);
  return { page, errors };
}

/** Scrolls to every widget of the page in turn; each must become live and draw its mesh. */
async function everyWidgetLive(page) {
  const ids = await page.evaluate(async () => {
    await window.Refinery.ready;
    return Array.from(document.querySelectorAll("div[data-refinery]")).map((el, i) => {
      if (!el.id) el.id = `auto-${i}`;
      return el.id;
    });
  });
  for (const id of ids) {
    await page.evaluate((id) => document.getElementById(id).scrollIntoView({ block: "center" }), id);
    await page.waitForFunction((id) => {
      const el = document.getElementById(id);
      const err = el.querySelector(".refinery-error");
      if (err) return true;
      const s = el.refinery && el.refinery.state();
      return s && s.live && s.frames > 1 && s.triangles > 0;
    }, id, { timeout: 120000 });
    const err = await page.evaluate((id) => {
      const e = document.getElementById(id).querySelector(".refinery-error");
      return e ? e.textContent : null;
    }, id);
    assert.equal(err, null, `${id}: ${err}`);
    // Where the page says it starts: its step (the end, for a step past it), its shading
    // and overlays, the side panel's tab.
    const [st, attrs] = await page.evaluate((id) => {
      const el = document.getElementById(id);
      return [el.refinery.state(), { step: el.dataset.step, shading: el.dataset.shading,
        overlays: el.dataset.overlays, panels: el.dataset.panels }];
    }, id);
    if (attrs.step !== undefined) {
      const want = Number(attrs.step);
      assert.ok(want >= 100000 ? st.done && st.step > 0 : st.step === want, `${id} starts at step ${attrs.step}: ${st.step}`);
    }
    if (attrs.shading) assert.equal(st.shading, attrs.shading, `${id}'s shading`);
    for (const o of (attrs.overlays || "").split(",").filter(Boolean)) assert.ok(st.overlays.includes(o), `${id} shows ${o}: ${st.overlays}`);
    const tab = (attrs.panels || "").split(",").find((p) => ["log", "stats", "legend", "debugger"].includes(p));
    if (tab) assert.equal(st.side_tab, tab, `${id}'s side panel opens on ${tab}`);
    // And it steps when asked (back from the end), stopped first if it plays; an exercise
    // asks before a step instead (its questions are tests/e2e/exercise.test.mjs's).
    if (st.exercise || (st.done && st.step === 0)) continue;
    let still = st;
    if (st.playing) {
      await page.evaluate((id) => document.getElementById(id).refinery.play(false), id);
      still = await page.waitForFunction((id) => { const t = document.getElementById(id).refinery.state(); return !t.playing && t; },
        id, { timeout: 60000 }).then((h) => h.jsonValue());
    }
    const moved = still.done && still.step > 0 ? still.step - 1 : still.step + 1;
    await page.evaluate(([id, back]) => back ? document.getElementById(id).refinery.back(1) : document.getElementById(id).refinery.step(1),
      [id, moved < still.step]);
    await page.waitForFunction(([id, k]) => document.getElementById(id).refinery.state().step === k, [id, moved], { timeout: 60000 })
      .catch((e) => { throw new Error(`${id} did not step from ${still.step} to ${moved}: ${e.message}`); });
    // And back where the page put it.
    await page.evaluate(([id, k]) => document.getElementById(id).refinery.seek(k), [id, still.step]);
    await page.waitForFunction(([id, k]) => document.getElementById(id).refinery.state().step === k, [id, still.step], { timeout: 60000 });
  }
  return ids;
}

test("the course page, under a sub-path, with a lesson from a .json beside it", async () => {
  const { page, errors } = await open(`${base}/course.html`);
  const ids = await everyWidgetLive(page);
  assert.ok(ids.length >= 8, `${ids.length} widgets`);
  const s = await page.evaluate(() => document.getElementById("own-lesson").refinery.state());
  assert.equal(s.lesson_step.index, 0);
  assert.match(await page.locator("#own-lesson .refinery-caption").textContent(), /constrained Delaunay/);
  assert.deepEqual(errors, []);
  await page.close();
});

test("the interactive paper: every figure's widget becomes live when scrolled to", async () => {
  const { page, errors } = await open(`${base}/paper.html`);
  const ids = await everyWidgetLive(page);
  assert.ok(ids.length >= 25, `${ids.length} widgets`);
  const c = await page.evaluate(() => window.Refinery.census());
  assert.ok(c.live <= c.cap, JSON.stringify(c));
  assert.equal(c.lost, 0);
  assert.deepEqual(errors, []);
  await page.close();
});

test("the iframe page and the app, from the folder alone", async () => {
  let { page, errors } = await open(`${base}/embed.html#example=narrow-slot&mode=lesson&angle=25`);
  await page.waitForFunction(() => {
    const el = document.getElementById("widget");
    return el.refinery && el.refinery.state().live && el.refinery.state().triangles > 0;
  }, null, { timeout: 90000 });
  assert.deepEqual(errors, []);
  await page.close();
  ({ page, errors } = await open(`${base}/index.html`));
  await waitState(page, (s) => s.started && s.triangles > 0, "the app");
  // Share points at this copy's own embed.js and embed.html, beside the app.
  await clickWidget(page, "Share");
  const s = await settled(page, (t) => t.share, (t) => t.share, "Share");
  assert.ok(s.share.snippet.includes(`src="${base}/embed.js"`), s.share.snippet);
  assert.ok(s.share.frame_url.startsWith(`${base}/embed.html#`), s.share.frame_url);
  assert.deepEqual(errors, []);
  await page.close();
});
