// The panels held still during a pan (#18, crates/app/src/canvas/still.rs): while the canvas
// is dragged, frames after the first draw the panels from a picture of that first frame
// instead of laying them out. A held frame must look exactly like the same frame drawn in
// full: the screenshot taken on a held frame (the state export says the last frame was held,
// and no frame came after it) and the screenshot after the button is released (a frame drawn
// in full, the view unchanged) agree on every pixel outside the canvas, at device pixel
// ratios 1, 1.5 and 2 and at a laptop's, a tablet's and a phone's width. Not vacuous: frames
// were held, the pan moved the mesh under the panels, and the panels have content. And a
// change that reaches the panels during a pan (a drawing imported from the page) is in the
// picture held after it.
import { test } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import { useBrowser, state, waitState, settled, artifact, installPngDecoder } from "./harness.mjs";

const env = useBrowser();

const SCREENS = [
  { name: "laptop-dpr1", width: 1440, height: 900, dpr: 1 },
  { name: "laptop-dpr2", width: 1440, height: 900, dpr: 2 },
  { name: "laptop-dpr1.5", width: 1366, height: 768, dpr: 1.5 },
  { name: "tablet", width: 820, height: 1180, dpr: 2 },
  { name: "phone", width: 390, height: 844, dpr: 3 },
];

/** Compares two screenshots (PNG) pixel by pixel outside `hole` (CSS px, grown by 2 px):
 *  the number of pixels that differ, how many there are, and the distinct colours of the
 *  first; also how many pixels differ inside the hole. */
async function compare(page, a, b, hole, dpr) {
  return page.evaluate(async ([a, b, hole, dpr]) => {
    const load = async (b64) => {
      const g = await window.__png(b64);
      return g.getImageData(0, 0, g.canvas.width, g.canvas.height);
    };
    const [A, B] = [await load(a), await load(b)];
    const [hx, hy, hw, hh] = hole.map((v) => v * dpr);
    const m = 2 * dpr;
    let outside = 0, differ = 0, differInside = 0;
    const colours = new Set();
    for (let y = 0; y < A.height; y++) {
      for (let x = 0; x < A.width; x++) {
        const i = 4 * (y * A.width + x);
        const same = A.data[i] === B.data[i] && A.data[i + 1] === B.data[i + 1]
          && A.data[i + 2] === B.data[i + 2];
        const inHole = x >= hx + m && x < hx + hw - m && y >= hy + m && y < hy + hh - m;
        const nearHole = x >= hx - m && x < hx + hw + m && y >= hy - m && y < hy + hh + m;
        if (inHole) {
          if (!same) differInside++;
        } else if (!nearHole) {
          outside++;
          if (!same) differ++;
          colours.add((A.data[i] << 16) | (A.data[i + 1] << 8) | A.data[i + 2]);
        }
      }
    }
    return { outside, differ, differInside, colours: colours.size, size: [A.width, A.height] };
  }, [a.toString("base64"), b.toString("base64"), hole, dpr]);
}

/** A page of the app at `screen`'s size; its screenshots by DevTools (Playwright's make the
 *  page draw frames: it emulates the viewport again; this one shows the last frame drawn). */
async function openApp(screen) {
  const context = await env.browser.newContext({
    viewport: { width: screen.width, height: screen.height }, deviceScaleFactor: screen.dpr });
  const page = await context.newPage();
  const cdp = await context.newCDPSession(page);
  const shoot = async (name) => {
    const { data } = await cdp.send("Page.captureScreenshot", { format: "png" });
    const png = Buffer.from(data, "base64");
    fs.writeFileSync(artifact(name), png);
    return png;
  };
  await page.goto(`${env.server.url}/index.html`);
  await installPngDecoder(page);
  const s = await settled(page, (t) => t.started && t.triangles > 0 && t.frames >= 3,
    (t) => t.canvas, "the app to start");
  return { context, page, shoot, s };
}

/** Moves the pointer (its button down) a step at a time, each waited on for a frame, until
 *  a frame is held with more than `since` held frames in all; then a screenshot of a held
 *  frame (every frame since that one was held). */
async function untilHeld(page, shoot, step, name, since = 0) {
  for (let k = 0; k < 40; k++) {
    const f = (await state(page)).frames;
    await step();
    const t = await waitState(page, (t) => t.frames > f, "a frame after the move");
    if (t.still_last && t.still_frames > since + 1) {
      const shot = await shoot(name);
      const u = await state(page);
      if (u.frames - t.frames === u.still_frames - t.still_frames && u.still_last) {
        return { shot, s: u };
      }
    }
  }
  assert.fail(`no frame was held during the pan (${name})`);
}

/** Releases the right button and returns a screenshot of a frame drawn in full with the view
 *  of the held frame `held`. */
async function releaseAndShoot(page, shoot, held, name) {
  await page.mouse.up({ button: "right" });
  const full = await waitState(page, (t) => t.frames > held.s.frames && !t.still_last,
    "a frame drawn in full after the release");
  assert.deepEqual(full.view, held.s.view, "the release did not move the view");
  assert.deepEqual(full.canvas, held.s.canvas, "the canvas did not move");
  const after = await shoot(name);
  const u = await state(page);
  assert.equal(u.still_frames, full.still_frames, "no frame held after the release");
  assert.deepEqual(u.view, held.s.view, "the view as on the held frame");
  return after;
}

/** The held frame and the frame drawn in full agree outside the canvas, and the panels
 *  there have content. */
async function assertSamePanels(page, held, after, dpr, what) {
  const r = await compare(page, held.shot, after, held.s.canvas, dpr);
  assert.ok(r.outside > 0.05 * r.size[0] * r.size[1],
    `${what}: the panels cover ${r.outside} of ${r.size} pixels`);
  assert.ok(r.colours > 20, `${what}: the panels have ${r.colours} colours`);
  assert.equal(r.differ, 0,
    `${what}: ${r.differ} of ${r.outside} pixels outside the canvas differ between the held frame and the frame drawn in full`);
  return r;
}

for (const screen of SCREENS) {
  test(`a held frame is pixel for pixel the frame drawn in full (${screen.name})`, async () => {
    await env.ready;
    const { context, page, shoot, s: s0 } = await openApp(screen);
    const [cx, cy, cw, ch] = s0.canvas;
    // A refined mesh to pan.
    await page.mouse.click(cx + cw / 2, cy + ch / 2);
    await page.keyboard.press("End");
    let s = await waitState(page, (t) => t.done && !t.running, "the run to end");
    const x0 = cx + cw / 2, y0 = cy + ch / 2;
    await page.mouse.move(x0, y0);
    s = await waitState(page, (t) => t.frames > s.frames, "a frame with the pointer there");
    const before = await shoot(`still-${screen.name}-before.png`);
    await page.mouse.down({ button: "right" });
    let k = 0;
    const step = () => { k++; return page.mouse.move(x0 - 4 * k, y0 - 3 * k); };
    const held = await untilHeld(page, shoot, step, `still-${screen.name}-held.png`);
    const after = await releaseAndShoot(page, shoot, held, `still-${screen.name}-after.png`);
    await assertSamePanels(page, held, after, screen.dpr, screen.name);
    // Not vacuous: the pan moved the mesh under the panels.
    const moved = await compare(page, before, held.shot, held.s.canvas, screen.dpr);
    assert.ok(moved.differInside > 1000,
      `${screen.name}: the pan changed ${moved.differInside} canvas pixels`);
    assert.ok(held.s.view.center_x !== s.view.center_x, "the view panned");
    await context.close();
  });
}

test("a change to what the panels show during a pan is drawn in full, then held anew", async () => {
  await env.ready;
  const screen = SCREENS[0];
  const { context, page, shoot, s } = await openApp(screen);
  const [cx, cy, cw, ch] = s.canvas;
  const x0 = cx + cw / 2, y0 = cy + ch / 2;
  await page.mouse.move(x0, y0);
  await page.mouse.down({ button: "right" });
  let k = 0;
  const step = () => { k++; return page.mouse.move(x0 - 3 * k, y0 - 2 * k); };
  const first = await untilHeld(page, shoot, step, "still-change-first.png");
  // A new drawing arrives from the page in the middle of the gesture (a triangle: 3 input
  // vertices): the status line, the log and the counts change.
  await page.evaluate(() => window.refinery.importText("tri.poly",
    "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 1\n0\n"));
  await waitState(page, (u) => u.input_vertices === 3, "the new drawing");
  // Held again, and the held picture shows the new panels: it agrees with the frame drawn
  // in full after the release (a picture kept from before the change would not).
  const held = await untilHeld(page, shoot, step, "still-change-held.png", first.s.still_frames);
  const after = await releaseAndShoot(page, shoot, held, "still-change-after.png");
  await assertSamePanels(page, held, after, screen.dpr, "after the change");
  // Not vacuous: the panels before the change looked different.
  const r = await compare(page, first.shot, after, held.s.canvas, screen.dpr);
  assert.ok(r.differ > 100, `the change altered ${r.differ} panel pixels`);
  await context.close();
});

test("a click on a panel in the frame after held frames reaches its button", async () => {
  await env.ready;
  const { context, page, s } = await openApp(SCREENS[0]);
  assert.equal(s.step, 0);
  const [bx, by, bw, bh] = s.widgets["Step"];
  const [cx, cy, cw, ch] = s.canvas;
  await page.mouse.move(cx + cw / 2, cy + ch / 2);
  // Zoom by the wheel until a frame is held: its frame lays out the canvas alone, and no
  // release follows a wheel to lay the panels out again.
  let held = null;
  for (let k = 0; k < 40 && !held; k++) {
    const f = (await state(page)).frames;
    await page.mouse.wheel(0, -40);
    const t = await waitState(page, (t) => t.frames > f, "a frame after the wheel");
    if (t.still_last) held = t;
  }
  assert.ok(held, "no frame was held during the zoom");
  // The pointer goes to the Step button and clicks it, all in one frame's input as a quick
  // hand does (dispatched in one task, so that no frame can come between the move and the
  // press): the press must be hit-tested against the panels, not the held frame's canvas.
  await page.evaluate(([x, y]) => {
    const c = document.getElementById("refinery_canvas");
    const o = { clientX: x, clientY: y, bubbles: true, cancelable: true, pointerId: 1,
      pointerType: "mouse", isPrimary: true, button: 0 };
    c.dispatchEvent(new MouseEvent("mousemove", { ...o, buttons: 0 }));
    c.dispatchEvent(new PointerEvent("pointerdown", { ...o, buttons: 1 }));
    c.dispatchEvent(new PointerEvent("pointerup", { ...o, buttons: 0 }));
  }, [bx + bw / 2, by + bh / 2]);
  const t = await waitState(page, (t) => t.step === 1, "the step of the click");
  assert.equal(t.step, 1);
  await context.close();
});
