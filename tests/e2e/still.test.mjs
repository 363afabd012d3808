// The panels held still during a pan (#18, crates/app/src/canvas/still.rs): while the canvas
// is dragged, frames after the first draw the panels from a picture of that first frame
// instead of laying them out. A held frame must look exactly like the same frame drawn in
// full: the screenshot taken on a held frame (the state export says the last frame was held,
// and no frame came after it) and the screenshot after the button is released (a frame drawn
// in full, the view unchanged) agree on every pixel outside the canvas, at device pixel
// ratios 1 and 2 and at a laptop's, a tablet's and a phone's width. Not vacuous: frames were
// held, the pan moved the mesh under the panels, and the panels have content.
import { test } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import { useBrowser, state, waitState, settled, artifact } from "./harness.mjs";

const env = useBrowser();

const SCREENS = [
  { name: "laptop-dpr1", width: 1440, height: 900, dpr: 1 },
  { name: "laptop-dpr2", width: 1440, height: 900, dpr: 2 },
  { name: "tablet", width: 820, height: 1180, dpr: 2 },
  { name: "phone", width: 390, height: 844, dpr: 3 },
];

/** Compares two screenshots (PNG) pixel by pixel outside `hole` (CSS px, grown by 2 px):
 *  the number of pixels that differ, how many there are, and the distinct colours of the
 *  first; also how many pixels differ inside the hole. */
async function compare(page, a, b, hole, dpr) {
  return page.evaluate(async ([a, b, hole, dpr]) => {
    const load = async (b64) => {
      const img = new Image();
      img.src = "data:image/png;base64," + b64;
      await img.decode();
      const c = document.createElement("canvas");
      c.width = img.width;
      c.height = img.height;
      const g = c.getContext("2d");
      g.drawImage(img, 0, 0);
      return g.getImageData(0, 0, img.width, img.height);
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

for (const screen of SCREENS) {
  test(`a held frame is pixel for pixel the frame drawn in full (${screen.name})`, async () => {
    await env.ready;
    const context = await env.browser.newContext({
      viewport: { width: screen.width, height: screen.height }, deviceScaleFactor: screen.dpr });
    const page = await context.newPage();
    // DevTools' own screenshot: Playwright's makes the page draw frames (it emulates the
    // viewport again), this one shows the last frame drawn.
    const cdp = await context.newCDPSession(page);
    const shoot = async (name) => {
      const { data } = await cdp.send("Page.captureScreenshot", { format: "png" });
      const png = Buffer.from(data, "base64");
      fs.writeFileSync(artifact(name), png);
      return png;
    };
    await page.goto(`${env.server.url}/index.html`);
    let s = await settled(page, (t) => t.started && t.triangles > 0 && t.frames >= 3,
      (t) => t.canvas, "the app to start");
    const [cx, cy, cw, ch] = s.canvas;
    // A refined mesh to pan.
    await page.mouse.click(cx + cw / 2, cy + ch / 2);
    await page.keyboard.press("End");
    s = await waitState(page, (t) => t.done && !t.running, "the run to end");
    const x0 = cx + cw / 2, y0 = cy + ch / 2;
    await page.mouse.move(x0, y0);
    s = await waitState(page, (t) => t.frames > s.frames, "a frame with the pointer there");
    const before = await shoot(`still-${screen.name}-before.png`);
    const start = s;
    await page.mouse.down({ button: "right" });
    let held = null;
    for (let k = 1; k <= 40 && !held; k++) {
      const f = (await state(page)).frames;
      await page.mouse.move(x0 - 4 * k, y0 - 3 * k);
      const t = await waitState(page, (t) => t.frames > f, `frame after move ${k}`);
      if (t.still_last && t.still_frames >= 2) {
        // The screenshot shows a held frame if every frame since this one was held.
        const shot = await shoot(`still-${screen.name}-held.png`);
        const u = await state(page);
        if (u.frames - t.frames === u.still_frames - t.still_frames && u.still_last) {
          held = { shot, s: u };
        }
      }
    }
    assert.ok(held, `no frame was held during the pan (${screen.name})`);
    await page.mouse.up({ button: "right" });
    const full = await waitState(page, (t) => t.frames > held.s.frames && !t.still_last,
      "a frame drawn in full after the release");
    assert.deepEqual(full.view, held.s.view, "the release did not move the view");
    assert.deepEqual(full.canvas, held.s.canvas, "the canvas did not move");
    const after = await shoot(`still-${screen.name}-after.png`);
    const u = await state(page);
    assert.equal(u.still_frames, full.still_frames, "no frame held after the release");
    assert.deepEqual(u.view, held.s.view, "the view as on the held frame");

    const r = await compare(page, held.shot, after, held.s.canvas, screen.dpr);
    assert.ok(r.outside > 0.05 * r.size[0] * r.size[1],
      `${screen.name}: the panels cover ${r.outside} of ${r.size} pixels`);
    assert.ok(r.colours > 20, `${screen.name}: the panels have ${r.colours} colours`);
    assert.equal(r.differ, 0,
      `${screen.name}: ${r.differ} of ${r.outside} pixels outside the canvas differ between the held frame and the frame drawn in full`);
    // Not vacuous: the pan moved the mesh under the panels.
    const moved = await compare(page, before, held.shot, held.s.canvas, screen.dpr);
    assert.ok(moved.differInside > 1000,
      `${screen.name}: the pan changed ${moved.differInside} canvas pixels`);
    assert.ok(held.s.view.center_x !== start.view.center_x, "the view panned");
    await context.close();
  });
}

test("a change to what the panels show during a pan is drawn in full, then held anew", async () => {
  await env.ready;
  const context = await env.browser.newContext({ viewport: { width: 1440, height: 900 } });
  const page = await context.newPage();
  await page.goto(`${env.server.url}/index.html`);
  let s = await settled(page, (t) => t.started && t.triangles > 0 && t.frames >= 3,
    (t) => t.canvas, "the app to start");
  const [cx, cy, cw, ch] = s.canvas;
  const x0 = cx + cw / 2, y0 = cy + ch / 2;
  await page.mouse.move(x0, y0);
  await page.mouse.down({ button: "right" });
  let k = 0;
  const move = async () => {
    k++;
    const f = (await state(page)).frames;
    await page.mouse.move(x0 - 3 * k, y0 - 2 * k);
    return waitState(page, (t) => t.frames > f, `frame after move ${k}`);
  };
  let t;
  do t = await move(); while (!t.still_last && k < 40);
  assert.ok(t.still_last, "frames are held during the pan");
  // A new drawing arrives from the page in the middle of the gesture (a triangle: 3 input
  // vertices): the status line, the log and the counts change.
  await page.evaluate(() => window.refinery.importText("tri.poly",
    "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 1\n0\n"));
  const changed = await waitState(page, (u) => u.input_vertices === 3, "the new drawing");
  assert.equal(changed.still_last, false,
    `the first frame with the new drawing is drawn in full (${changed.still_why})`);
  // Held again, with a picture of the new panels.
  const heldFrom = changed.still_frames;
  do t = await move(); while (!(t.still_last && t.still_frames > heldFrom) && k < 80);
  assert.ok(t.still_last && t.still_frames > heldFrom, "held again after the change");
  await page.mouse.up({ button: "right" });
  await context.close();
});
