// The app against the engine alone, in one headless Chromium page on the built bundle
// (`scripts/build-web.sh` first): `node bench/app.mjs [AREA...]`. For each job (the square
// with a hole, 30 degrees, the area bound given; by default ~1.8e5 and ~1e6 triangles, a Steiner budget of 2e6 for both) it prints
// the engine alone (`Refinery.refine`, best of 3), a widget's Run to end on the same job (the
// full app, its log and statistics, best of 3) and their ratio; then, on each job, one
// step back, the wasm memory the widget holds, and the CPU time per frame while panning it
// (eframe's measure; the GPU path draws from 1e5 triangles), and the same pan on a mesh of a few
// hundred triangles (the floor: egui's panels and WebGL calls). Last, the course page's first widget:
// navigation to interactive, and the interactive paper's (web/paper.html): its first widget
// interactive after navigation, then a scroll to every widget in turn (each waited on until
// live), the page's wasm memory and its widgets' census at the end. Prints one table; the
// README's figures come from it. `node bench/app.mjs --pages` runs only the two pages.
import fs from "node:fs";
import path from "node:path";
import { startServer, launch, panWidget, ROOT, SQUARE_WITH_HOLE as POLY } from "../tests/e2e/harness.mjs";

// What it prints is also appended, dated, to bench/results.md (the one file of measured runs).
const printed = [];
const say = (line) => { console.log(line); printed.push(line); };

/** The lower quartile, median and upper quartile of `xs` (sorted here). */
function quartiles(xs) {
  const v = [...xs].sort((a, b) => a - b);
  return [v[Math.floor(v.length / 4)], v[Math.floor(v.length / 2)], v[Math.floor((3 * v.length) / 4)]];
}

const PAGES_ONLY = process.argv.includes("--pages");
const areas = process.argv.slice(2).filter((a) => a !== "--pages").map(Number);
// GPU=off (or on) in the environment mounts the widgets with that gpu option (default auto).
const GPU = process.env.GPU || "auto";
const jobs = PAGES_ONLY ? [] : areas.length ? areas : [8e-6, 1.4e-6];
const server = await startServer();
const browser = await launch();
const rows = [];
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  await page.goto(`${server.url}/bench/app.html`);
  await page.waitForFunction(() => window.Refinery, null, { timeout: 60000 });
  await page.evaluate(() => window.Refinery.ready);
  for (const area of jobs) {
    const engine = [];
    let triangles = 0;
    for (let k = 0; k < 3; k++) {
      const r = await page.evaluate(async ([poly, area]) => {
        const t0 = performance.now();
        const m = await window.Refinery.refine(poly, { angle: 30, area, budget: 2000000 });
        return { ms: performance.now() - t0, triangles: m.triangles.length / 3, check: m.check };
      }, [POLY, area]);
      if (r.check !== "ok") throw new Error(`the engine's mesh fails its check: ${r.check}`);
      engine.push(r.ms);
      triangles = r.triangles;
    }
    const app = [];
    let widgetTriangles = 0, back = null, memory = null, draw = null, pan = null;
    for (let k = 0; k < 3; k++) {
      const r = await page.evaluate(async ([poly, area, last, gpu]) => {
        const el = document.getElementById("w");
        el.innerHTML = "";
        delete el.refinery;
        const w = await window.Refinery.mount(el, { poly, angle: 30, area: String(area), budget: 2000000,
          height: 700, gpu });
        await new Promise((res) => {
          const f = () => (w.state().frames > 2 ? res() : setTimeout(f, 20));
          f();
        });
        // The page's own next two frames: the widget's start (its first paints, shader
        // compilation in the GPU process) is behind it, as when a user presses Run to end.
        // Without it the first slice waited 60-190 ms for its frame.
        await new Promise((res) => requestAnimationFrame(() => requestAnimationFrame(res)));
        const t0 = performance.now();
        w.run();
        let s;
        await new Promise((res) => {
          const f = () => { s = w.state(); if (s.done) res(); else setTimeout(f, 20); };
          f();
        });
        const ms = performance.now() - t0;
        const out = { ms, triangles: s.triangles, step: s.step, back: null, memory: null };
        if (last) {
          const b0 = performance.now();
          w.back(1);
          await new Promise((res) => {
            const f = () => (w.state().step === s.step - 1 ? res() : setTimeout(f, 5));
            f();
          });
          out.back = performance.now() - b0;
          out.memory = window.Refinery.memoryBytes();
          out.draw = w.state().draw;
          return out; // kept mounted: the pan below runs on it
        }
        w.destroy();
        return out;
      }, [POLY, area, k === 2, GPU]);
      app.push(r.ms);
      widgetTriangles = r.triangles;
      if (r.back !== null) {
        back = r.back; memory = r.memory; draw = r.draw;
        // Pan the final mesh with the mouse (right button) for 30 frames and read each
        // frame's CPU time (eframe's measure, exported as frame_cpu_ms).
        const times = await panWidget(page, "w", 30, [4, 2]);
        pan = times.length ? quartiles(times) : null;
        await page.evaluate(() => document.getElementById("w").refinery.destroy());
      }
    }
    if (widgetTriangles !== triangles) {
      throw new Error(`the widget's mesh has ${widgetTriangles} triangles, the engine's ${triangles}`);
    }
    rows.push({ area, triangles, engine: Math.min(...engine), app: Math.min(...app), back, memory, draw, pan });
  }
  // The floor under the pan figures: the same widget panning a mesh of a few hundred
  // triangles (drawn with gpu="on", so the frame is the 1e6 frame's less the mesh's size):
  // what egui's panels and the browser's WebGL calls cost a frame on this machine.
  const floor = PAGES_ONLY ? 0 : await page.evaluate(async (poly) => {
    const el = document.getElementById("w");
    el.innerHTML = "";
    delete el.refinery;
    const w = await window.Refinery.mount(el, { poly, angle: 30, area: "0.01", height: 700, gpu: "on" });
    w.run();
    await new Promise((res) => {
      const f = () => (w.state().done && w.state().draw === "gpu" ? res() : setTimeout(f, 20));
      f();
    });
    return w.state().triangles;
  }, POLY);
  const floorPan = PAGES_ONLY ? null : quartiles(await panWidget(page, "w", 30, [4, 2]));
  await page.evaluate(() => { const w = document.getElementById("w").refinery; if (w) w.destroy(); });
  // The course page: navigation to the first widget drawn and answering, five times, each in
  // a fresh browser context (no cache) once the page of the jobs above is closed (its 1e6
  // mesh no longer keeps the software GPU busy); the browser's GPU process runs already, as
  // a user's does.
  await page.close();
  const loads = [];
  for (let k = 0; k < 5; k++) {
    const ctx = await browser.newContext({ viewport: { width: 1000, height: 900 } });
    const p2 = await ctx.newPage();
    const t0 = Date.now();
    await p2.goto(`${server.url}/web/course.html`);
    await p2.waitForFunction(() => {
      const el = document.getElementById("ruppert");
      if (!el || !el.refinery) return false;
      const s = el.refinery.state();
      return s.frames > 0 && s.widgets && s.widgets["Step"];
    }, null, { timeout: 60000, polling: 10 });
    loads.push(Date.now() - t0);
    await ctx.close();
  }
  loads.sort((a, b) => a - b);
  const interactive = `best ${loads[0]}, median ${loads[2]} (of 5:${loads.map((x) => " " + x)})`;
  say("job (square with a hole, q30)   triangles  engine ms  app ms  app/engine  back ms  wasm MB  pan: frame CPU ms (quartiles of 30: lower / median / upper), drawn by");
  for (const r of rows) {
    say(`area ${String(r.area).padEnd(24)} ${String(r.triangles).padStart(9)}  ${r.engine.toFixed(0).padStart(9)}  ${r.app.toFixed(0).padStart(6)}  ${(r.app / r.engine).toFixed(2).padStart(10)}  ${r.back === null ? "" : r.back.toFixed(0).padStart(7)}  ${r.memory === null ? "" : (r.memory / 2 ** 20).toFixed(0).padStart(7)}  ${r.pan === null ? "" : r.pan.map((v) => v.toFixed(2)).join(" / ").padStart(18) + "  " + r.draw}`);
  }
  if (floorPan) say(`pan floor: the same widget with ${floor} triangles (gpu="on"): frame CPU ${floorPan.map((v) => v.toFixed(2)).join(" / ")} ms (quartiles of 30)`);
  say(`course page: first widget interactive ${interactive} ms after navigation`);
  // The interactive paper: three loads, each scrolled to every widget.
  const paper = [];
  for (let k = 0; k < 3; k++) {
    const ctx = await browser.newContext({ viewport: { width: 1000, height: 900 } });
    const p3 = await ctx.newPage();
    const t0 = Date.now();
    await p3.goto(`${server.url}/web/paper.html`);
    // The first widget to be interactive: the page opens on its title and contents, so the
    // first widgets in or near the view start (the rest wait for the reader).
    await p3.waitForFunction(() => Array.from(document.querySelectorAll("div[data-refinery]")).some((el) => {
      const s = el.refinery && el.refinery.state();
      return s && s.live && s.frames > 0 && s.widgets && s.widgets["Step"];
    }), null, { timeout: 60000, polling: 10 });
    const first = Date.now() - t0;
    const n = await p3.evaluate(() => document.querySelectorAll("div[data-refinery]").length);
    const s0 = Date.now();
    for (let i = 0; i < n; i++) {
      await p3.evaluate((i) => document.querySelectorAll("div[data-refinery]")[i].scrollIntoView({ block: "center" }), i);
      await p3.waitForFunction((i) => {
        const el = document.querySelectorAll("div[data-refinery]")[i];
        const s = el.refinery && el.refinery.state();
        return !!el.querySelector(".refinery-error") || (s && s.live && s.frames > 1);
      }, i, { timeout: 120000 });
    }
    const end = await p3.evaluate(() => ({ mem: window.Refinery.memoryBytes(), census: window.Refinery.census() }));
    paper.push({ first, n, scroll: Date.now() - s0, mem: end.mem, live: end.census.live, parked: end.census.parked,
      lost: end.census.lost });
    await ctx.close();
  }
  const firsts = paper.map((r) => r.first).sort((a, b) => a - b);
  say(`paper page (${paper[0].n} widgets): first widget interactive best ${firsts[0]}, median ${firsts[1]} ms ` +
    `(of 3: ${paper.map((r) => r.first).join(", ")}); after a scroll to every widget (${paper.map((r) => (r.scroll / 1000).toFixed(0)).join(", ")} s): ` +
    `wasm memory ${paper.map((r) => (r.mem / 2 ** 20).toFixed(0)).join(", ")} MB, ` +
    `live ${paper[0].live}, parked ${paper[0].parked}, contexts lost ${paper.reduce((a, r) => a + r.lost, 0)}`);
  fs.appendFileSync(path.join(ROOT, "bench", "results.md"),
    `\n## bench/app.mjs ${process.argv.slice(2).join(" ")}, ${new Date().toISOString()}\n\n\`\`\`\n${printed.join("\n")}\n\`\`\`\n`);
} finally {
  await browser.close();
  server.stop();
}
