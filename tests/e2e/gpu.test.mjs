// The mesh on the GPU (#18): a widget that draws its mesh with gpu="on" (vertex buffers and
// an egui_glow paint callback, the path large meshes take) shows the same picture as an
// identical widget with gpu="off" (the cached epaint mesh): the share of the canvas the mesh
// covers agrees cell by cell on a 6 x 4 grid, and so does its mean colour; after a pan of
// the view both still agree (the view is the callback's uniform, not rebuilt buffers). With
// the default (auto) a small mesh stays on the CPU path. Meshes are small (SwiftShader), and
// every wait is on the widgets' state export.
import { test, before } from "node:test";
import assert from "node:assert/strict";
import { useBrowser, waitWidget, artifact, installPngDecoder, SQUARE_WITH_HOLE as POLY } from "./harness.mjs";

const BACKGROUND = [250, 250, 252];

const env = useBrowser();
let page;
before(async () => {
  await env.ready;
  page = await env.browser.newPage({ viewport: { width: 900, height: 900 }, deviceScaleFactor: 1 });
  await page.goto(`${env.server.url}/web/course.html`);
  await page.evaluate(() => window.Refinery.ready);
  await installPngDecoder(page);
});

async function mount(id, gpu) {
  await page.evaluate(async ([id, poly, gpu]) => {
    const el = document.createElement("div");
    el.id = id;
    el.style.width = "600px";
    document.body.prepend(el);
    const opts = { poly, angle: 30, area: "0.001", mode: "lesson", height: 320 };
    if (gpu) opts.gpu = gpu;
    const w = await window.Refinery.mount(el, opts);
    w.play(false);
    w.run();
    window.scrollTo(0, 0);
  }, [id, POLY, gpu]);
  return waitWidget(page, id, (s) => s.done && s.triangles > 1000, `${id} refined`);
}

/** Waits until the widget has painted two more frames (a repaint request changes nothing). */
async function painted(id) {
  const f = (await waitWidget(page, id, () => true, id)).frames;
  await page.evaluate((id) => document.getElementById(id).refinery.setParams({}), id);
  return waitWidget(page, id, (s) => s.frames >= f + 2, `${id} painted`);
}

/** Coverage (share of pixels that are not the background) and mean colour of the mesh in
 *  each cell of a 6 x 4 grid over the widget's canvas area. */
async function cells(id, s, shot) {
  const el = await page.$(`#${id} canvas`);
  const png = await el.screenshot({ path: artifact(shot) });
  return page.evaluate(async ([b64, rect, bg]) => {
    const g = await window.__png(b64);
    const [x0, y0, w, h] = rect.map(Math.round);
    const d = g.getImageData(x0, y0, w, h).data;
    const out = [];
    for (let cy = 0; cy < 4; cy++) for (let cx = 0; cx < 6; cx++) {
      let n = 0, covered = 0;
      const sum = [0, 0, 0];
      for (let y = Math.floor(cy * h / 4) + 2; y < Math.floor((cy + 1) * h / 4) - 2; y += 2) {
        for (let x = Math.floor(cx * w / 6) + 2; x < Math.floor((cx + 1) * w / 6) - 2; x += 2) {
          const i = 4 * (y * w + x);
          n++;
          const p = [d[i], d[i + 1], d[i + 2]];
          if (Math.hypot(p[0] - bg[0], p[1] - bg[1], p[2] - bg[2]) > 6) {
            covered++;
            for (let k = 0; k < 3; k++) sum[k] += p[k];
          }
        }
      }
      out.push({ coverage: covered / n, mean: covered ? sum.map((v) => v / covered) : null });
    }
    return out;
  }, [png.toString("base64"), s.canvas, BACKGROUND]);
}

/** The two widgets show the same view: canvas size, scale and centre (to a billionth of
 *  a pixel: the same drag can round differently in the last bit). */
function sameView(a, b, what) {
  assert.deepEqual(a.canvas.slice(2), b.canvas.slice(2), `${what}: canvas size`);
  assert.equal(a.view.scale, b.view.scale, `${what}: scale`);
  for (const k of ["center_x", "center_y"]) {
    assert.ok(Math.abs(a.view[k] - b.view[k]) * a.view.scale < 1e-9, `${what}: ${k}`);
  }
}

function assertSame(a, b, what) {
  let meshCells = 0;
  for (let k = 0; k < a.length; k++) {
    assert.ok(Math.abs(a[k].coverage - b[k].coverage) < 0.06,
      `${what}: cell ${k} covered ${a[k].coverage.toFixed(3)} on the GPU, ${b[k].coverage.toFixed(3)} on the CPU`);
    if (a[k].coverage > 0.5 && b[k].coverage > 0.5) {
      meshCells++;
      const dist = Math.hypot(...a[k].mean.map((v, i) => v - b[k].mean[i]));
      assert.ok(dist < 30, `${what}: cell ${k} mean colour ${a[k].mean.map(Math.round)} vs ${b[k].mean.map(Math.round)}`);
    }
  }
  // Not vacuous: the mesh fills part of the canvas and leaves part (beside the square) empty.
  assert.ok(meshCells >= 6, `${what}: only ${meshCells} cells show the mesh`);
  assert.ok(a.some((c) => c.coverage < 0.05), `${what}: no empty cell`);
}

test("the GPU path draws what the CPU path draws, before and after a pan", async () => {
  const on = await mount("gpu-on", "on");
  const off = await mount("gpu-off", "off");
  assert.equal(on.triangles, off.triangles, "the same mesh");
  assert.equal(on.gpu_error, null);
  assert.equal(on.draw, "gpu", "gpu=on draws on the GPU");
  assert.equal(off.draw, "mesh");
  const sOn = await painted("gpu-on");
  const sOff = await painted("gpu-off");
  sameView(sOn, sOff, "same view");
  assertSame(await cells("gpu-on", sOn, "gpu-on.png"), await cells("gpu-off", sOff, "gpu-off.png"),
    "fitted");
  // Pan both views by the same drag: the GPU path only changes its uniforms.
  for (const id of ["gpu-on", "gpu-off"]) {
    const s = await waitWidget(page, id, () => true, id);
    const box = await (await page.$(`#${id} canvas`)).boundingBox();
    const [cx, cy, cw, ch] = s.canvas;
    const x = box.x + cx + cw / 2, y = box.y + cy + ch / 2;
    await page.mouse.click(x, y); // engages the widget (until then the page keeps gestures)
    await page.mouse.move(x, y);
    await page.mouse.down({ button: "right" });
    await page.mouse.move(x + 90, y + 40, { steps: 4 });
    await page.mouse.up({ button: "right" });
    // Two frames after the release: every event of the drag is handled while the widget is
    // engaged (the click on the next widget disengages this one).
    await painted(id);
    await waitWidget(page, id, (t) => t.view.center_x !== s.view.center_x, `${id} panned`);
  }
  // The pointer off both canvases (a hovered canvas shows the coordinates under it).
  await page.mouse.move(890, 890);
  const pOn = await painted("gpu-on");
  const pOff = await painted("gpu-off");
  sameView(pOn, pOff, "the same pan");
  assert.equal(pOn.gpu_error, null);
  assert.equal(pOn.draw, "gpu", "still on the GPU after the pan");
  assertSame(await cells("gpu-on", pOn, "gpu-on-panned.png"),
    await cells("gpu-off", pOff, "gpu-off-panned.png"), "panned");
});

test("by default a small mesh is drawn on the CPU; a bad gpu option is an error", async () => {
  const s = await mount("gpu-auto", undefined);
  assert.ok(s.triangles < 100000);
  assert.equal(s.draw, "mesh");
  const err = await page.evaluate(async (poly) => {
    const el = document.createElement("div");
    document.body.appendChild(el);
    try {
      await window.Refinery.mount(el, { poly, gpu: "sometimes" });
      return el.textContent;
    } catch (e) {
      return String(e);
    }
  }, POLY);
  assert.match(err, /gpu="sometimes"/);
});

/** Pixels (of the widgets' canvas areas) that differ between two screenshots. */
async function differing(idA, sA, idB, sB) {
  const shots = [];
  for (const [id, s] of [[idA, sA], [idB, sB]]) {
    const png = await (await page.$(`#${id} canvas`)).screenshot({ path: artifact(`${id}.png`) });
    shots.push([png.toString("base64"), s.canvas]);
  }
  return page.evaluate(async (shots) => {
    const data = [];
    for (const [b64, rect] of shots) {
      const g = await window.__png(b64);
      const [x0, y0, w, h] = rect.map(Math.round);
      data.push(g.getImageData(x0, y0, w, h).data);
    }
    let n = 0;
    for (let i = 0; i < data[0].length; i += 4) {
      if (Math.abs(data[0][i] - data[1][i]) + Math.abs(data[0][i + 1] - data[1][i + 1]) +
          Math.abs(data[0][i + 2] - data[1][i + 2]) > 0) n++;
    }
    return { n, total: data[0].length / 4 };
  }, shots);
}

/** A gpu="on" widget fixed at an integer place of the page (two screenshots then align to
 *  the pixel), stopped at step 0. */
async function mountFixed(id, top) {
  await page.evaluate(async ([id, poly, top]) => {
    const el = document.createElement("div");
    el.id = id;
    Object.assign(el.style, { position: "fixed", left: "0px", top: `${top}px`, width: "600px",
      zIndex: "10", background: "#fff" });
    document.body.appendChild(el);
    const w = await window.Refinery.mount(el, { poly, angle: 30, area: "0.001", mode: "lesson",
      height: 320, gpu: "on" });
    w.play(false);
  }, [id, POLY, top]);
  return waitWidget(page, id, (s) => s.started && s.frames > 2, `${id} mounted`);
}

test("stepping back updates only what changed and shows what a fresh upload shows", async () => {
  // A: refined to the end, then back to the middle (only the textures' rows that differ are
  // uploaded); B: a fresh widget seeked forward to the same step (all uploaded at once).
  await mountFixed("back-a", 0);
  await page.evaluate(() => document.getElementById("back-a").refinery.run());
  const a = await waitWidget(page, "back-a", (s) => s.done && s.triangles > 1000, "back-a refined");
  await painted("back-a");
  const mid = Math.floor(a.step / 2);
  await page.evaluate(([id, n]) => document.getElementById(id).refinery.seek(n), ["back-a", mid]);
  await waitWidget(page, "back-a", (s) => s.step === mid && !s.running, "back-a at the middle");
  await mountFixed("back-b", 400);
  await page.evaluate(([id, n]) => document.getElementById(id).refinery.seek(n), ["back-b", mid]);
  await waitWidget(page, "back-b", (s) => s.step === mid && !s.running, "back-b at the middle");
  await page.mouse.move(890, 890);
  const sA = await painted("back-a");
  const sB = await painted("back-b");
  assert.equal(sA.triangles, sB.triangles, "the same mesh");
  assert.ok(sA.triangles < a.triangles, "the middle has fewer triangles than the end");
  assert.equal(sA.draw, "gpu");
  sameView(sA, sB, "same view");
  const d = await differing("back-a", sA, "back-b", sB);
  assert.ok(d.total > 10000, "a real canvas");
  assert.equal(d.n, 0, `${d.n} of ${d.total} pixels differ between the stepped-back and the fresh picture`);
});

test("a run past the GPU threshold: no CPU tessellation of the growing mesh, the GPU at the end, the CPU's let go", async () => {
  // ~1e6 triangles from a CDT of 8 vertices (drawn on the CPU path before the run). While
  // the run is young its mesh is not redrawn: the CPU tessellation held is the one of before
  // the run, placed anew when the canvas moves (here the status line wraps once the run
  // begins), never a new one of the growing mesh (that cost ~70 MB and a long frame at
  // 300,000 triangles).
  await page.evaluate(async (poly) => {
    const el = document.createElement("div");
    el.id = "gpu-run";
    el.style.width = "600px";
    document.body.prepend(el);
    const w = await window.Refinery.mount(el, { poly, angle: 30, area: "0.0000014", budget: 2000000, height: 320 });
    w.play(false);
  }, POLY);
  const before = await waitWidget(page, "gpu-run", (s) => s.started && s.frames > 2, "gpu-run mounted");
  assert.equal(before.draw, "mesh");
  assert.ok(before.cpu_mesh_triangles > 0 && before.cpu_mesh_triangles < 100);
  const seen = await page.evaluate(async () => {
    const w = document.getElementById("gpu-run").refinery;
    const out = [];
    w.run();
    await new Promise((res) => {
      // One sample per frame of the page (no timer): each of the widget's frames is seen.
      const f = () => { const s = w.state(); out.push(s); if (s.done) res(); else requestAnimationFrame(f); };
      f();
    });
    return out.map((s) => ({ cpu: s.cpu_mesh_triangles, step: s.step, done: s.done, draw: s.draw, time: s.time }));
  });
  // Not vacuous: the run spanned frames (its first slice is half a second; the engine alone
  // takes about 0.7 s natively for this job).
  assert.ok(seen.some((s) => s.step > 0 && !s.done), "a frame in the middle of the run");
  for (const s of seen) {
    assert.ok(s.cpu <= before.cpu_mesh_triangles, `a CPU tessellation of ${s.cpu} triangles during the run`);
    // In the run's first 2 s (the app's clock, as its state reports it) the mesh stays on
    // the path it was drawn on: no switch to the GPU, whose upload and redraw of the growing
    // mesh each frame the change avoids.
    if (!s.done && s.time - before.time < 1.5) assert.equal(s.draw, "mesh", `step ${s.step}`);
  }
  const after = await painted("gpu-run");
  assert.ok(after.triangles > 100000, `${after.triangles} triangles`);
  assert.equal(after.draw, "gpu");
  assert.equal(after.cpu_mesh_triangles, 0, "the CPU tessellation is let go");
});

test("a pan during a run draws the mesh reached, not the young picture placed anew", async () => {
  // The CPU path (gpu="off"), a run long enough to pan in. While a run is young its picture
  // is kept and placed anew as the canvas moves; a pan or zoom by the user draws the mesh of
  // the step reached (the old picture, culled to the old view, left blanks and scaled edges).
  await page.evaluate(async (poly) => {
    const el = document.createElement("div");
    el.id = "pan-run";
    // Over the widgets of the tests before (some are fixed at the top of the page).
    Object.assign(el.style, { position: "fixed", left: "0px", top: "0px", width: "600px",
      zIndex: "20", background: "#fff" });
    document.body.appendChild(el);
    const w = await window.Refinery.mount(el, { poly, angle: 30, area: "0.000004", budget: 2000000,
      height: 320, gpu: "off" });
    w.play(false);
  }, POLY);
  const s0 = await waitWidget(page, "pan-run", (s) => s.started && s.frames > 2, "pan-run mounted");
  const box = await (await page.$("#pan-run canvas")).boundingBox();
  const [cx, cy, cw, ch] = s0.canvas;
  const x = box.x + cx + cw / 6, y = box.y + cy + ch / 2; // beside the square, nothing to select
  await page.mouse.click(x, y); // engages the widget
  // The pan begins before the run (the run's frames are long: its slices take most of them).
  await page.mouse.move(x, y);
  await page.mouse.down({ button: "right" });
  let f = (await waitWidget(page, "pan-run", () => true, "pan-run")).frames;
  await page.mouse.move(x + 4, y + 2);
  await waitWidget(page, "pan-run", (s) => s.frames > f, "a frame of the pan");
  // The CPU slowed (as on a phone), so that the run, whose slices take most of each frame,
  // spans frames enough to pan in.
  const cdp = await page.context().newCDPSession(page);
  await cdp.send("Emulation.setCPUThrottlingRate", { rate: 8 });
  // Every frame of the widget sampled in the page while the run goes and the view is panned.
  const sampling = page.evaluate(async () => {
    const w = document.getElementById("pan-run").refinery;
    const out = [];
    w.run();
    await new Promise((res) => {
      let last = -1;
      const f = () => {
        const s = w.state();
        if (s.frames !== last) {
          last = s.frames;
          out.push({ view: s.view, cpu: s.cpu_mesh_triangles, tris: s.triangles, running: s.running,
            done: s.done, draw: s.draw });
        }
        if (s.done) res(); else requestAnimationFrame(f);
      };
      f();
    });
    return out;
  });
  // The pan goes on, a move a frame, until the run ends.
  try {
    for (let k = 2; k < 200; k++) {
      const s = await waitWidget(page, "pan-run", () => true, "pan-run");
      if (s.done) break;
      await page.mouse.move(x + 4 * k, y + 2 * k);
      await waitWidget(page, "pan-run", (t) => t.frames > s.frames || t.done, "a frame of the pan");
    }
  } finally {
    // Whatever happened, the page as it was: the button up, the CPU at full speed.
    await page.mouse.up({ button: "right" });
    await cdp.send("Emulation.setCPUThrottlingRate", { rate: 1 });
    await cdp.detach();
  }
  const seen = await sampling;
  const panned = seen.filter((s, i) => i > 0 && s.running && !s.done
    && s.view.center_x !== seen[i - 1].view.center_x);
  // Not vacuous: frames of the run moved the view, and the mesh grew under them.
  assert.ok(panned.length >= 1, `${panned.length} frames of the run moved the view`);
  assert.ok(panned.some((s) => s.tris > 10 * s0.triangles), "the mesh grew during the pan");
  for (const s of panned) {
    assert.equal(s.draw, "mesh");
    assert.equal(s.cpu, s.tris, "a frame that moved the view drew the mesh it had reached");
  }
  await page.evaluate(() => document.getElementById("pan-run").remove());
});
