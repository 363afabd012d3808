// High-DPI screens: the app and an embedded widget are laid out the same in CSS pixels at
// device pixel ratios 1, 1.5, 2 and 3, the exported canvas rectangle is where the canvas
// really is (a click at its centre with the Vertex tool adds a vertex at the view's centre),
// and the backing store has the device's resolution.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { startServer, launch, waitState, artifact, clickWidget, settled, settledWidget }
  from "./harness.mjs";

let server, browser;
before(async () => {
  server = await startServer();
  browser = await launch();
});
after(async () => {
  await browser?.close();
  server?.stop();
});

const RATIOS = [1, 1.5, 2, 3];

test("the app's layout in CSS pixels does not depend on the device pixel ratio", async () => {
  const layouts = {};
  for (const dpr of RATIOS) {
    const context = await browser.newContext({ viewport: { width: 1440, height: 900 },
      deviceScaleFactor: dpr });
    const page = await context.newPage();
    await page.goto(`${server.url}/index.html`);
    let s = await settled(page, (t) => t.started && t.triangles > 0 && t.widgets
      && t.widgets["Vertex"] && t.frames >= 3, (t) => t.canvas, `the app to start at ratio ${dpr}`);
    const backing = await page.evaluate(() => {
      const c = document.getElementById("refinery_canvas");
      const r = c.getBoundingClientRect();
      return { w: c.width, h: c.height, cssW: r.width, cssH: r.height };
    });
    assert.ok(Math.abs(backing.w - backing.cssW * dpr) <= 2
      && Math.abs(backing.h - backing.cssH * dpr) <= 2,
      `ratio ${dpr}: backing store ${backing.w}x${backing.h} for ${backing.cssW}x${backing.cssH} CSS px`);
    layouts[dpr] = { canvas: s.canvas, vertex: s.widgets["Vertex"] };
    await page.screenshot({ path: artifact(`dpi-${dpr}-app.png`) });

    // A click at the exported canvas centre lands there: the Vertex tool adds a vertex at
    // the view's centre (the world point drawn at the canvas centre).
    await clickWidget(page, "Vertex");
    s = await waitState(page, (t) => t.tool === "Vertex", "the vertex tool");
    const before = s.input_vertices;
    const [cx, cy, cw, ch] = s.canvas;
    await page.mouse.click(cx + cw / 2, cy + ch / 2);
    s = await waitState(page, (t) => t.input_vertices === before + 1, "the new vertex");
    const v = s.drawing.vertices[s.drawing.vertices.length - 1];
    const tol = 2 / s.view.scale; // two CSS pixels in world units
    assert.ok(Math.abs(v.x - s.view.center_x) <= tol && Math.abs(v.y - s.view.center_y) <= tol,
      `ratio ${dpr}: vertex at ${JSON.stringify(v)}, view centre ${s.view.center_x}, ${s.view.center_y}`);
    await context.close();
  }
  const ref = layouts[1];
  assert.ok(ref.canvas[2] > 600 && ref.canvas[3] > 600, `canvas at ratio 1: ${ref.canvas}`);
  for (const dpr of RATIOS) {
    for (const [what, r] of [["canvas", layouts[dpr].canvas], ["Vertex button", layouts[dpr].vertex]]) {
      const r0 = what === "canvas" ? ref.canvas : ref.vertex;
      for (let i = 0; i < 4; i++) {
        assert.ok(Math.abs(r[i] - r0[i]) <= 2,
          `ratio ${dpr}: ${what} ${JSON.stringify(r)}, at ratio 1 ${JSON.stringify(r0)}`);
      }
    }
  }
});

test("an embedded widget's layout does not depend on the device pixel ratio", async () => {
  const rects = {};
  for (const dpr of [1, 2]) {
    const context = await browser.newContext({ viewport: { width: 1000, height: 900 },
      deviceScaleFactor: dpr });
    const page = await context.newPage();
    await page.goto(`${server.url}/web/course.html`);
    // The layout once it has settled (the same canvas and Step button on two frames).
    await settledWidget(page, "ruppert", (s) => s.started && s.frames > 0 && s.widgets
      && s.widgets["Step"], (s) => [s.canvas, s.widgets["Step"]], `the widget at ratio ${dpr}`);
    rects[dpr] = await page.evaluate(() => {
      const el = document.getElementById("ruppert");
      const s = el.refinery.state();
      const c = el.querySelector("canvas");
      return { canvas: s.canvas, step: s.widgets["Step"], w: c.width,
               cssW: c.getBoundingClientRect().width };
    });
    assert.ok(Math.abs(rects[dpr].w - rects[dpr].cssW * dpr) <= 2,
      `ratio ${dpr}: widget backing store ${rects[dpr].w} for ${rects[dpr].cssW} CSS px`);
    await context.close();
  }
  for (const key of ["canvas", "step"]) {
    for (let i = 0; i < 4; i++) {
      assert.ok(Math.abs(rects[2][key][i] - rects[1][key][i]) <= 2,
        `${key} at ratio 2 ${JSON.stringify(rects[2][key])}, at 1 ${JSON.stringify(rects[1][key])}`);
    }
  }
});
