// A widget in an iframe (#31), as a learning platform shows it: a host page on another
// origin (a second server, another port) embeds web/embed.html#..., receives "ready" and the
// frame's height, an exercise's result after a real click in the frame, and a step driven by
// its own postMessage; malformed messages change nothing; the frame stores nothing. Waits
// on messages and states only.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { useBrowser, startServer } from "./harness.mjs";

const env = useBrowser();
let host = null;
let page;
// Every request the host page and its frames made (from the start).
const requests = [];



before(async () => {
  await env.ready;
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "refinery-host-"));
  const ex = `${env.server.url}/web/embed.html#lesson=a-rejected-circumcenter&mode=exercise&exercise=accept-or-reject&height=380`;
  const le = `${env.server.url}/web/embed.html#example=polygon-with-holes&angle=25&mode=lesson&height=300`;
  fs.writeFileSync(path.join(dir, "host.html"), `<!DOCTYPE html><html><head><meta charset="utf-8">
<title>A course platform's page</title></head><body>
<h1>Week 3: Ruppert's algorithm</h1>
<iframe id="ex" src="${ex}" width="700" height="200" style="border:0"></iframe>
<iframe id="le" src="${le}" width="700" height="200" style="border:0"></iframe>
<script>
  window.msgs = { ex: [], le: [] };
  addEventListener("message", (e) => {
    const d = e.data;
    if (!d || d.source !== "refinery") return;
    for (const id of ["ex", "le"]) {
      const f = document.getElementById(id);
      if (e.source === f.contentWindow) {
        window.msgs[id].push(Object.assign({ origin: e.origin }, d));
        // What a wrapper does with the height: the frame fits its widget.
        if (d.type === "height") f.style.height = d.height + "px";
      }
    }
  });
  window.send = (id, msg) => document.getElementById(id).contentWindow.postMessage(msg, "*");
</script></body></html>`);
  host = await startServer(dir);
  page = await env.browser.newPage({ viewport: { width: 900, height: 1000 } });
  page.on("request", (r) => requests.push({ url: r.url(), method: r.method(), frame: r.frame() === page.mainFrame() ? "host" : "frame" }));
  await page.goto(`${host.url}/host.html`);
});
after(() => host && host.stop());

const msgs = (id, type) => page.evaluate(([id, type]) => window.msgs[id].filter((m) => !type || m.type === type), [id, type]);
const waitMsg = (id, pred, what) => page.waitForFunction(([id, src]) => {
  // eslint-disable-next-line no-new-func
  const f = new Function("m", `return (${src})(m)`);
  return window.msgs[id].find(f) || null;
}, [id, pred.toString()], { timeout: 90000 }).then((h) => h.jsonValue()).catch((e) => {
  throw new Error(`${what}: ${e.message}`);
});
const frameOf = (id) => page.frames().find((f) => f.url().includes("embed.html") &&
  f.url().includes(id === "ex" ? "mode=exercise" : "mode=lesson"));

test("the frame says ready and its height, from its own origin", async () => {
  assert.notEqual(new URL(host.url).origin, new URL(env.server.url).origin, "two origins");
  for (const id of ["ex", "le"]) {
    const ready = await waitMsg(id, (m) => m.type === "ready", `${id} ready`);
    assert.equal(ready.origin, new URL(env.server.url).origin);
    assert.ok(ready.state.triangles > 0, "ready carries the widget's state");
    const h = await waitMsg(id, (m) => m.type === "height" && m.height >= 300, `${id} height`);
    assert.ok(h.height < 1000, `a height in CSS pixels: ${h.height}`);
  }
  // The host sized the frame by it: the widget fills it, nothing cut off, and the frame does
  // not grow on its own (a host that follows the heights ends at the content's).
  const r = await page.evaluate(() => document.getElementById("le").getBoundingClientRect().height);
  assert.ok(r >= 300, `frame height ${r}`);
  const f = frameOf("le");
  const content = await f.evaluate(() => Math.ceil(document.getElementById("widget").getBoundingClientRect().height));
  const hs = (await msgs("le", "height")).map((m) => m.height);
  assert.equal(hs[hs.length - 1], content, `the last height is the content's: ${hs}`);
  assert.ok(hs.length <= 4, `a few height messages, not a growing loop: ${hs}`);
});

test("an exercise answered by a real click in the frame reaches the host", async () => {
  const f = frameOf("ex");
  assert.ok(f, "the exercise frame");
  await f.waitForFunction(() => {
    const s = document.getElementById("widget").refinery.state();
    return s.exercise && s.exercise.awaiting && s.widgets && s.widgets["Rejected"];
  }, null, { timeout: 90000 });
  const [x, y, w, h] = await f.evaluate(() => document.getElementById("widget").refinery.state().widgets["Rejected"]);
  const frameBox = await page.locator("#ex").boundingBox();
  const canvasBox = await f.locator("canvas.refinery-canvas").boundingBox(); // in the page's coordinates
  assert.ok(frameBox && canvasBox);
  await page.mouse.click(canvasBox.x + x + w / 2, canvasBox.y + y + h / 2);
  const m = await waitMsg("ex", (m) => m.type === "exercise", "the exercise message");
  assert.deepEqual([m.asked, m.correct, m.right], [1, 1, true], JSON.stringify(m));
  assert.ok("max" in m && m.kind === "accept-or-reject");
  // Nothing stored, no cookie, in the frame's origin.
  const stored = await f.evaluate(() => ({ cookie: document.cookie, local: localStorage.length, session: sessionStorage.length }));
  assert.deepEqual(stored, { cookie: "", local: 0, session: 0 });
  const dbs = await f.evaluate(async () => (await indexedDB.databases()).map((d) => d.name));
  assert.deepEqual(dbs, [], "no IndexedDB database");
  // No network but the frame's own static files: every request of a frame is a GET from
  // the frame's origin for a file of the copy of Refinery it comes from.
  const origin = new URL(env.server.url).origin;
  const ofFrames = requests.filter((r) => r.frame === "frame");
  assert.ok(ofFrames.length >= 4, JSON.stringify(ofFrames));
  for (const r of ofFrames) {
    const u = new URL(r.url);
    assert.ok(r.method === "GET" && u.origin === origin && /^\/web\/(embed\.html|embed\.js|frame\.js|pkg\/[\w.-]+)$/.test(u.pathname),
      `a frame's request for its own static files only: ${JSON.stringify(r)}`);
  }
  const ofHost = requests.filter((r) => r.frame === "host" && !r.url.includes("embed.html"));
  assert.ok(ofHost.every((r) => new URL(r.url).origin === new URL(host.url).origin), JSON.stringify(ofHost));
});

test("the host drives a step by postMessage; malformed messages change nothing", async () => {
  const f = frameOf("le");
  const at = await f.evaluate(() => document.getElementById("widget").refinery.state().step);
  assert.equal(at, 0);
  await page.evaluate(() => window.send("le", { source: "refinery", type: "command", step: 3 }));
  const m = await waitMsg("le", (m) => m.type === "step" && m.step === 3, "step 3 reported");
  assert.ok(typeof m.text === "string" && m.text.length > 10, "with its sentence");
  const bad = [
    { source: "refinery", type: "command", step: -1 },
    { source: "refinery", type: "command", step: 2.5 },
    { source: "refinery", type: "command", step: 1, back: 1 },
    { source: "refinery", type: "command", seek: "9" },
    { source: "refinery", type: "command", launch: true },
    { source: "refinery", type: "explode" },
    { type: "command", step: 5 },
    "step 5",
    null,
  ];
  const errorsBefore = (await msgs("le", "error")).length;
  for (const b of bad) await page.evaluate((b) => window.send("le", b), b);
  // A message that is ours is answered (an error naming what was wrong); a later good
  // command is seen after every bad one (messages arrive in order).
  await page.evaluate(() => window.send("le", { source: "refinery", type: "state" }));
  const st = await waitMsg("le", (m) => m.type === "state", "the state reply");
  const errs = (await msgs("le", "error")).slice(errorsBefore);
  assert.equal(errs.length, 6, JSON.stringify(errs));
  assert.ok(errs.every((e) => e.message.startsWith("ignored:")), JSON.stringify(errs));
  assert.equal(st.state.step, 3, "nothing moved");
  assert.equal(await f.evaluate(() => document.getElementById("widget").refinery.state().step), 3);
  // The other commands in the widget API's words: seek, back, options, reset.
  const step = () => f.evaluate(() => document.getElementById("widget").refinery.state());
  const until = (pred, what) => f.waitForFunction(`(${pred})(document.getElementById("widget").refinery.state())`,
    null, { timeout: 90000 }).catch((e) => { throw new Error(`${what}: ${e.message}`); });
  await page.evaluate(() => window.send("le", { source: "refinery", type: "command", seek: 7 }));
  await until((s) => s.step === 7, "seek 7");
  await page.evaluate(() => window.send("le", { source: "refinery", type: "command", back: 2 }));
  await until((s) => s.step === 5, "back 2");
  await page.evaluate(() => window.send("le", { source: "refinery", type: "command", options: { angle: "30" } }));
  await until((s) => s.min_angle_param === 30, "options angle=30");
  await page.evaluate(() => window.send("le", { source: "refinery", type: "command", step: 2 }));
  await until((s) => s.step === 2, "a step after the options");
  await page.evaluate(() => window.send("le", { source: "refinery", type: "command", reset: true }));
  await until((s) => s.step === 0, "reset");
  assert.equal((await step()).min_angle_param, 30, "reset keeps the options");
});
