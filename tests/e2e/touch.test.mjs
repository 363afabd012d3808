// Phones and tablets (#13), as a student opens the app or a course page: touch emulation at a
// device scale of 2 on a 390x844 phone and an 820x1180 tablet. The canvas takes the screen,
// controls are finger-sized, a pinch zooms around the fingers, a tap with the Vertex tool adds
// a vertex where the finger was, and a swipe over a widget that is not in use scrolls the
// page. Then the keyboard: Tab focuses a widget (with a visible ring), a step by keyboard is
// announced in the widget's aria-live region; a widget that mounts leaves the page's focus
// alone; the app's ring shows once the keyboard is used. Waits on conditions of the state export only.
import { test } from "node:test";
import assert from "node:assert/strict";
import { useBrowser, widgetState, waitWidget, waitState, artifact, toScreen, state } from "./harness.mjs";

const env = useBrowser();

const DEVICES = { phone: { width: 390, height: 844 }, tablet: { width: 820, height: 1180 } };

async function touchContext(viewport) {
  return env.browser.newContext({ viewport, deviceScaleFactor: 2, isMobile: true, hasTouch: true });
}

/** The app's state once it has started and laid out its controls. */
async function appStarted(page) {
  return waitState(page, (t) => t.started && t.frames >= 3 && t.widgets && t.widgets["Step"]
    && t.canvas[2] > 0, "the app to start");
}

/** The app's state once `pick` of it is the same on two frames (a menu or the canvas is laid
 *  out over its first frames). Frames are asked for through the page's handle (a repaint
 *  request that changes nothing), since an emulated phone has no mouse to move. */
async function settledOn(page, pred, pick, what) {
  let a = await waitState(page, pred, what);
  for (let k = 0; k < 100; k++) {
    await page.evaluate(() => window.refinery.handle.set_engaged(true));
    const b = await waitState(page, (t) => t.frames > a.frames && pred(t), what);
    if (JSON.stringify(pick(b)) === JSON.stringify(pick(a))) return b;
    a = b;
  }
  throw new Error(`${what} did not settle in 100 frames`);
}

/** The app's named control once its rectangle is the same on two frames. */
async function settledControl(page, name) {
  return settledOn(page, (t) => t.widgets && t.widgets[name], (t) => t.widgets[name],
    `control "${name}"`);
}

/** Taps the centre of the app's named control. */
async function tapControl(page, name) {
  const s = await settledControl(page, name);
  const [x, y, w, h] = s.widgets[name];
  await page.touchscreen.tap(x + w / 2, y + h / 2);
}

/** Touch points through the DevTools protocol (real touch events, through the compositor). */
async function touch(cdp, type, points) {
  await cdp.send("Input.dispatchTouchEvent", {
    type,
    touchPoints: points.map(([x, y], id) => ({ x, y, id, radiusX: 4, radiusY: 4, force: 1 })),
  });
}

/** The course page at a laptop's size, every widget of it mounted. */
async function openCourse() {
  const context = await env.browser.newContext({ viewport: { width: 1000, height: 900 } });
  const page = await context.newPage();
  await page.goto(`${env.server.url}/web/course.html`);
  await page.evaluate(() => window.Refinery.ready);
  return { context, page };
}

for (const [name, viewport] of Object.entries(DEVICES)) {
  test(`${name}: the app's canvas takes the screen and its controls are finger-sized`, async () => {
    const context = await touchContext(viewport);
    const page = await context.newPage();
    await page.goto(`${env.server.url}/index.html`);
    await appStarted(page);
    const s = await settledOn(page, (t) => t.canvas[2] > 0, (t) => t.canvas, "the canvas laid out");
    assert.equal(s.layout, "compact", `${name}: layout ${s.layout}`);
    assert.ok(s.touch, `${name}: touch-sized controls`);
    const [, , cw, ch] = s.canvas;
    const share = (cw * ch) / (viewport.width * viewport.height);
    assert.ok(share >= 0.5, `${name}: the canvas ${JSON.stringify(s.canvas)} covers ${share}`);
    // The toolbar is one row, inside the screen, each control at least 40 CSS px.
    const bar = ["Menu", "Tool", "Back", "Step", "Play", "Run to end", "Parameters", "Panels"];
    const rows = new Set();
    for (const b of bar) {
      const r = s.widgets[b];
      assert.ok(r, `${name}: the ${b} button is shown (${Object.keys(s.widgets)})`);
      assert.ok(r[2] >= 40 && r[3] >= 40, `${name}: ${b} is ${r[2]}x${r[3]}`);
      assert.ok(r[0] >= 0 && r[0] + r[2] <= viewport.width, `${name}: ${b} at x ${r[0]}`);
      rows.add(Math.round(r[1]));
    }
    assert.equal(rows.size, 1, `${name}: the toolbar has ${rows.size} rows`);
    await page.screenshot({ path: artifact(`touch-${name}-app.png`) });

    // The parameters open as a drawer over the canvas, which keeps its size.
    await tapControl(page, "Parameters");
    const d = await waitState(page, (t) => t.drawer === "params" && t.widgets["drawer"],
      "the parameters drawer");
    assert.deepEqual(d.canvas, s.canvas, `${name}: the canvas moved when the drawer opened`);
    await page.screenshot({ path: artifact(`touch-${name}-parameters.png`) });
    await context.close();
  });

  test(`${name}: an embedded widget's canvas covers at least half of the widget`, async () => {
    const context = await touchContext(viewport);
    const page = await context.newPage();
    await page.goto(`${env.server.url}/web/course.html`);
    await page.evaluate(async () => {
      await window.Refinery.ready;
      const el = document.createElement("div");
      el.id = "full";
      document.body.appendChild(el);
      await window.Refinery.mount(el, { example: "polygon-with-holes", angle: 25 });
    });
    for (const id of ["ruppert", "full"]) {
      const s = await waitWidget(page, id, (t) => t.started && t.frames >= 2 && t.widgets
        && t.widgets.Step && t.canvas[2] > 0, `widget ${id}`);
      const box = await page.evaluate((id) => {
        const r = document.getElementById(id).querySelector("canvas").getBoundingClientRect();
        return { w: r.width, h: r.height };
      }, id);
      const share = (s.canvas[2] * s.canvas[3]) / (box.w * box.h);
      assert.ok(share >= 0.5, `${name}, ${id}: canvas ${JSON.stringify(s.canvas)} in ${box.w}x${box.h}`);
      assert.equal(s.layout, "compact", `${name}, ${id}`);
      if (id === "ruppert") {
        // A lesson widget: the canvas and one row of step controls.
        const rows = new Set(["Reset", "Back", "Step", "Play", "Run to end"]
          .map((b) => Math.round(s.widgets[b][1])));
        assert.equal(rows.size, 1, `${name}: the lesson's step controls in one row`);
        assert.ok(!s.widgets["Menu"] && !s.widgets["Parameters"], `${name}: lesson controls only`);
      }
    }
    await page.evaluate(() => document.getElementById("ruppert").scrollIntoView());
    await page.screenshot({ path: artifact(`touch-${name}-course.png`) });
    await context.close();
  });
}

test("phone: a pinch zooms around the fingers", async () => {
  const context = await touchContext(DEVICES.phone);
  const page = await context.newPage();
  await page.goto(`${env.server.url}/index.html`);
  const s0 = await appStarted(page);
  const cdp = await context.newCDPSession(page);
  const [cx, cy, cw, ch] = s0.canvas;
  // Off the centre, so that zooming about the wrong point shows.
  const mx = cx + cw * 0.3, my = cy + ch * 0.6;
  const world = [s0.view.center_x + (mx - (cx + cw / 2)) / s0.view.scale,
                 s0.view.center_y - (my - (cy + ch / 2)) / s0.view.scale];
  let frames = s0.frames;
  await touch(cdp, "touchStart", [[mx - 30, my], [mx + 30, my]]);
  for (let k = 1; k <= 6; k++) {
    const d = 30 + k * 15;
    await touch(cdp, "touchMove", [[mx - d, my], [mx + d, my]]);
    const t = await waitState(page, (t) => t.frames > frames, "a frame after the move");
    frames = t.frames;
  }
  await touch(cdp, "touchEnd", []);
  const s1 = await waitState(page, (t) => t.frames > frames + 1, "frames after the pinch");
  const ratio = s1.view.scale / s0.view.scale;
  assert.ok(ratio > 2 && ratio < 5, `the pinch (fingers 60 -> 240 px apart) zoomed ${ratio}x`);
  const [sx, sy] = toScreen(s1, world);
  assert.ok(Math.hypot(sx - mx, sy - my) <= 6,
    `the point under the fingers moved from ${mx},${my} to ${sx},${sy}`);
  await context.close();
});

test("phone: a tap with the Vertex tool adds a vertex where the finger was", async () => {
  const context = await touchContext(DEVICES.phone);
  const page = await context.newPage();
  await page.goto(`${env.server.url}/index.html`);
  let s = await appStarted(page);
  await tapControl(page, "Tool");
  s = await settledControl(page, "Vertex");
  assert.ok(s.widgets["Vertex"][3] >= 40, `the tool menu's items are ${s.widgets["Vertex"]}`);
  await tapControl(page, "Vertex");
  s = await waitState(page, (t) => t.tool === "Vertex", "the Vertex tool");
  const before = s.input_vertices;
  const [cx, cy, cw, ch] = s.canvas;
  const x = cx + cw * 0.5 + 17, y = cy + ch * 0.2; // above the drawing, off its vertices
  await page.touchscreen.tap(x, y);
  s = await waitState(page, (t) => t.input_vertices === before + 1, "the new vertex");
  const v = s.drawing.vertices[s.drawing.vertices.length - 1];
  const [vx, vy] = toScreen(s, [v.x, v.y]);
  assert.ok(Math.hypot(vx - x, vy - y) <= 2, `tapped at ${x},${y}, vertex drawn at ${vx},${vy}`);
  await context.close();
});

test("phone: a swipe over a lesson widget scrolls the page, and a tap then engages it", async () => {
  const context = await touchContext(DEVICES.phone);
  const page = await context.newPage();
  await page.goto(`${env.server.url}/web/course.html`);
  let s0 = await waitWidget(page, "ruppert", (t) => t.started && t.frames >= 2 && t.widgets
    && t.widgets.Step, "the lesson widget");
  // The view the widget settles on (it is fitted again while egui sizes its panels over the
  // first frames): the same canvas and view on two frames in a row.
  for (;;) {
    const prev = s0;
    await page.evaluate(() => document.getElementById("ruppert").refinery.setParams({}));
    s0 = await waitWidget(page, "ruppert", (t) => t.frames > prev.frames, "a frame");
    if (JSON.stringify([s0.canvas, s0.view]) === JSON.stringify([prev.canvas, prev.view])) break;
  }
  assert.equal(s0.engaged, false, "a widget is not in use before it is touched");
  await page.evaluate(() => window.scrollTo(0, document.getElementById("ruppert").offsetTop - 100));
  const y0 = await page.evaluate(() => window.scrollY);
  const r = await page.evaluate(() => {
    const b = document.getElementById("ruppert").querySelector("canvas").getBoundingClientRect();
    return { x: b.left + b.width / 2, top: b.top, bottom: b.bottom };
  });
  const cdp = await context.newCDPSession(page);
  const yStart = r.bottom - 40, yEnd = r.top + 40; // the swipe stays on the widget's canvas
  await touch(cdp, "touchStart", [[r.x, yStart]]);
  for (let k = 1; k <= 10; k++) {
    await touch(cdp, "touchMove", [[r.x, yStart + (yEnd - yStart) * k / 10]]);
  }
  await touch(cdp, "touchEnd", []);
  await page.waitForFunction((y0) => window.scrollY > y0 + 100, y0, { timeout: 30000 });
  // A frame begun after the swipe has all of its events (a pointer hover asks for it).
  const f1 = (await widgetState(page, "ruppert")).frames;
  const c1 = await page.evaluate(() => {
    const c = document.getElementById("ruppert").querySelector("canvas").getBoundingClientRect();
    return { x: c.left + 3, y: c.top + 3 };
  });
  await page.mouse.move(c1.x, c1.y);
  const s1 = await waitWidget(page, "ruppert", (t) => t.frames > f1, "a frame after the swipe");
  assert.deepEqual(s1.view, s0.view, "the widget did not pan under the page's swipe");

  // A tap on the widget engages it: its canvas then takes the gestures.
  const b = await page.evaluate(() => {
    const c = document.getElementById("ruppert").querySelector("canvas").getBoundingClientRect();
    return { x: c.left + c.width / 2, y: c.top + c.height / 2 };
  });
  await page.touchscreen.tap(b.x, b.y);
  await waitWidget(page, "ruppert", (t) => t.engaged, "the widget engaged by a tap");
  const ta = await page.evaluate(() =>
    getComputedStyle(document.getElementById("ruppert").querySelector("canvas")).touchAction);
  assert.equal(ta, "none");
  await context.close();
});

test("keyboard: Tab focuses a widget with a visible ring, a step is announced", async () => {
  const context = await env.browser.newContext({ viewport: { width: 1000, height: 900 } });
  const page = await context.newPage();
  await page.goto(`${env.server.url}/web/course.html`);
  await waitWidget(page, "ruppert", (t) => t.started && t.frames >= 2, "the first widget");
  const canvasOf = (id) => `#${id} canvas`;
  const label = await page.getAttribute(canvasOf("ruppert"), "aria-label");
  assert.match(label, /polygon-with-holes/, `aria-label ${label}`);
  // Every widget of the page mounted and drew, and none of them took the focus as it started
  // (eframe focuses its app on start; each widget in turn took it, and Tab raced them).
  await page.evaluate(() => window.Refinery.ready);
  await page.waitForFunction(() => Array.from(document.querySelectorAll("div[data-refinery]"))
    .every((el) => el.refinery && el.refinery.state().frames > 0), null, { timeout: 60000 });
  const held = await page.evaluate(() => document.activeElement && document.activeElement.tagName);
  assert.equal(held, "BODY", "no widget took the focus as it mounted");
  // Tab from the top of the page reaches the first widget's canvas.
  for (let k = 0; k < 20; k++) {
    await page.keyboard.press("Tab");
    const on = await page.evaluate(() => document.activeElement
      && document.activeElement.closest("#ruppert") !== null);
    if (on) break;
  }
  const focus = await page.evaluate(() => {
    const c = document.activeElement;
    const st = getComputedStyle(c);
    return { id: c.closest("#ruppert") ? "ruppert" : null, outline: st.outlineStyle,
             width: parseFloat(st.outlineWidth), tag: c.tagName };
  });
  assert.equal(focus.id, "ruppert", "Tab reached the widget");
  assert.equal(focus.tag, "CANVAS");
  assert.ok(focus.outline === "solid" && focus.width >= 2, `focus ring ${JSON.stringify(focus)}`);
  await page.keyboard.press("ArrowRight");
  const s = await waitWidget(page, "ruppert", (t) => t.step === 1 && t.last_event,
    "the step by keyboard");
  await page.waitForFunction((want) => {
    const live = document.querySelector("#ruppert .refinery-live");
    return live && live.textContent === want;
  }, s.last_event, { timeout: 30000 });
  const live = await page.evaluate(() => {
    const l = document.querySelector("#ruppert .refinery-live");
    return { text: l.textContent, aria: l.getAttribute("aria-live") };
  });
  assert.equal(live.aria, "polite");
  assert.equal(live.text, s.last_event);
  await context.close();
});

test("keyboard: a widget that mounts leaves the focus where the reader has it", async () => {
  const { context, page } = await openCourse();
  // The reader types into a field of the page while a widget is added and mounts.
  await page.evaluate(() => {
    const i = document.createElement("input");
    i.id = "reader-field";
    document.body.prepend(i);
    i.focus();
    const d = document.createElement("div");
    d.id = "late";
    d.setAttribute("data-refinery", "");
    d.setAttribute("data-example", "narrow-slot");
    i.after(d); // where the reader is (a widget far down the page starts when scrolled to)
    window.Refinery.scan();
  });
  await waitWidget(page, "late", (t) => t.started && t.frames >= 2, "the widget added late");
  await page.keyboard.type("ab");
  const f = await page.evaluate(() => ({ id: document.activeElement.id,
    value: document.getElementById("reader-field").value }));
  assert.deepEqual(f, { id: "reader-field", value: "ab" }, "the field kept the focus and the keys");
  await context.close();
});

test("keyboard: widgets that mount together leave an engaged widget its focus and its keys", async () => {
  const { context, page } = await openCourse();
  const s0 = await waitWidget(page, "ruppert", (t) => t.started && t.frames >= 2, "the first widget");
  // The reader clicks the first widget: it is engaged and its canvas has the focus.
  const b = await page.evaluate(() => {
    const c = document.querySelector("#ruppert canvas").getBoundingClientRect();
    return { x: c.left + c.width / 2, y: c.top + c.height / 2 };
  });
  await page.mouse.click(b.x, b.y);
  await waitWidget(page, "ruppert", (t) => t.engaged, "the widget engaged by the click");
  // Two widgets are mounted at once by the page's script (the public mount()).
  await page.evaluate(async () => {
    const make = (id) => {
      const d = document.createElement("div");
      d.id = id;
      document.body.append(d);
      return window.Refinery.mount(d, { example: "narrow-slot" });
    };
    await Promise.all([make("two-a"), make("two-b")]);
  });
  await waitWidget(page, "two-a", (t) => t.frames >= 1, "the first widget mounted");
  await waitWidget(page, "two-b", (t) => t.frames >= 1, "the second widget mounted");
  const f = await page.evaluate(() => ({
    inFirst: document.activeElement === document.querySelector("#ruppert canvas"),
    engaged: document.getElementById("ruppert").hasAttribute("data-engaged"),
  }));
  assert.deepEqual(f, { inFirst: true, engaged: true }, "the first widget kept the focus and stayed engaged");
  await page.keyboard.press("ArrowRight");
  await waitWidget(page, "ruppert", (t) => t.step === s0.step + 1, "a step by the keyboard");
  await context.close();
});

test("keyboard: the app shows its focus ring once a key is used, not at every load", async () => {
  const context = await env.browser.newContext({ viewport: { width: 1000, height: 900 } });
  const page = await context.newPage();
  await page.goto(`${env.server.url}/index.html`);
  await appStarted(page);
  const ring = () => page.evaluate(() => {
    const c = document.getElementById("refinery_canvas");
    const st = getComputedStyle(c);
    return { focused: document.activeElement === c, outline: st.outlineStyle };
  });
  await page.waitForFunction(() => document.activeElement
    === document.getElementById("refinery_canvas"), null, { timeout: 60000 });
  assert.deepEqual(await ring(), { focused: true, outline: "none" }, "no ring at load");
  await page.keyboard.press("Shift");
  assert.deepEqual(await ring(), { focused: true, outline: "solid" }, "the ring after a key");
  const s = await state(page);
  const [cx, cy, cw, ch] = s.canvas;
  await page.mouse.click(cx + cw / 2, cy + ch / 2);
  assert.deepEqual(await ring(), { focused: true, outline: "none" }, "no ring after a click");
  await context.close();
});

test("phone: a long press selects the vertex under the finger, whatever the tool", async () => {
  const context = await touchContext(DEVICES.phone);
  const page = await context.newPage();
  await page.goto(`${env.server.url}/index.html`);
  let s = await appStarted(page);
  // With the Vertex tool a tap would add a vertex; a long press selects instead.
  await tapControl(page, "Tool");
  await tapControl(page, "Vertex");
  s = await waitState(page, (t) => t.tool === "Vertex", "the Vertex tool");
  assert.equal(s.selection, null);
  const k = 2; // the square's corner (1, 1)
  const v = s.drawing.vertices[k];
  const [x, y] = toScreen(s, [v.x, v.y]);
  const cdp = await context.newCDPSession(page);
  await touch(cdp, "touchStart", [[x - 3, y + 3]]);
  const t0 = (await state(page)).time;
  // Held still: the app keeps its clock running and selects after egui's long-press time.
  s = await waitState(page, (t) => t.selection && t.selection.Vertex === k,
    `vertex ${k} selected by the long press`);
  assert.ok(s.time - t0 >= 0.7, `selected after ${s.time - t0} s, not by a tap`);
  await touch(cdp, "touchEnd", []);
  // A frame begun after the release was sent has it (the app also repaints while a finger
  // is down, so a frame counted from before could be one without it).
  const frames = (await state(page)).frames;
  s = await waitState(page, (t) => t.frames > frames, "the frame of the release");
  assert.equal(s.input_vertices, 8, "the long press added no vertex");
  assert.deepEqual(s.selection, { Vertex: k });
  await context.close();
});
