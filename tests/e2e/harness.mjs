// Shared set-up for the browser tests: a static server on 127.0.0.1 and headless Chromium
// (the system one, through playwright-core; never a downloaded browser).
import { spawn } from "node:child_process";
import { once } from "node:events";
import net from "node:net";
import path from "node:path";
import fs from "node:fs";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";
import { before, after } from "node:test";

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");
export const ARTIFACTS = path.join(ROOT, "tests", "artifacts");

async function freePort() {
  const srv = net.createServer();
  srv.listen(0, "127.0.0.1");
  await once(srv, "listening");
  const { port } = srv.address();
  srv.close();
  await once(srv, "close");
  return port;
}

/** A static server of `dir` (the repository by default) on 127.0.0.1 and a free port: a
 *  second one is another origin (a host page embedding an iframe, a copy of `make dist`). */
export async function startServer(dir = ROOT) {
  const port = await freePort();
  const proc = spawn("python3", ["-m", "http.server", String(port), "--bind", "127.0.0.1",
    "--directory", dir], { stdio: "ignore" });
  // Wait until it accepts connections.
  for (let i = 0; i < 100; i++) {
    const ok = await new Promise((res) => {
      const s = net.connect(port, "127.0.0.1", () => { s.end(); res(true); });
      s.on("error", () => res(false));
    });
    if (ok) break;
    await new Promise((r) => setTimeout(r, 100));
  }
  return { url: `http://127.0.0.1:${port}`, stop: () => proc.kill() };
}

export async function launch() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
      "--disable-quic", "--no-first-run", "--disable-background-networking",
      "--disable-component-update", "--disable-sync"],
  });
}

export async function state(page) {
  return page.evaluate(() => window.refinery && window.refinery.state());
}

/** Waits until `pred(state)` holds; returns that state. */
export async function waitState(page, pred, what, timeout = 60000) {
  const t0 = Date.now();
  let s;
  while (Date.now() - t0 < timeout) {
    s = await state(page);
    if (s && pred(s)) return s;
    await page.waitForTimeout(100);
  }
  throw new Error(`timed out waiting for ${what}; last state: ${JSON.stringify(s)}`);
}

export function artifact(name) {
  fs.mkdirSync(ARTIFACTS, { recursive: true });
  return path.join(ARTIFACTS, name);
}

/** Waits until egui has drawn `n` frames after `frames`: the input sent since was processed
 *  (the caller makes sure frames come: an input event, or a running app). */
export async function framesAfter(page, frames, n = 2) {
  return waitState(page, (t) => t.frames >= frames + n, `${n} frames after frame ${frames}`);
}

/** Waits until `pred` holds and `pick(state)` is the same on two different frames (egui sizes
 *  panels and menus over their first frames). Moves the pointer so an idle app draws. */
export async function settled(page, pred, pick, what) {
  let a = await waitState(page, pred, what);
  for (let k = 0; k < 100; k++) {
    await page.mouse.move(1 + (k % 2), 1); // an event, so egui draws another frame
    const b = await waitState(page, (t) => pred(t) && t.frames > a.frames, what);
    if (JSON.stringify(pick(b)) === JSON.stringify(pick(a))) return b;
    a = b;
  }
  throw new Error(`${what} did not settle in 100 frames`);
}

/** Clicks the centre of the named widget of the page's app once its rectangle is settled,
 *  then waits until the app has drawn the frames that process the click. Conditions only. */
export async function clickWidget(page, name) {
  const a = await settled(page, (t) => t.widgets && t.widgets[name], (t) => t.widgets[name],
    `widget "${name}"`);
  const [x, y, w, h] = a.widgets[name];
  const before = (await state(page)).frames;
  await page.mouse.click(x + w / 2, y + h / 2);
  await framesAfter(page, before);
}

/** Waits until the app's own clock (egui's input time, in the state export) is `secs` past
 *  `since`: for UI rules measured in time, such as two clicks not making a double click. */
export async function appTimePast(page, since, secs) {
  let last = await state(page);
  for (let k = 0; ; k++) {
    await page.mouse.move(1 + (k % 2), 1); // an event, so egui draws another frame
    // Each round waits for a frame after the move (a stuck app fails here, as waitState
    // does, rather than hanging the suite).
    const t = await waitState(page, (u) => u.frames > last.frames, "a frame of the app's clock");
    if (t.time >= since + secs) return t;
    last = t;
  }
}

/** Screen position of a world point, from the exported view and canvas rectangle. */
export function toScreen(s, [wx, wy]) {
  const [cx, cy, cw, ch] = s.canvas;
  return [cx + cw / 2 + (wx - s.view.center_x) * s.view.scale,
          cy + ch / 2 - (wy - s.view.center_y) * s.view.scale];
}

/** A static server and headless Chromium for the test file that calls this (started before
 *  its tests, stopped after them): `const env = useBrowser()`, then `env.server.url` and
 *  `env.browser` (in a `before` of the file: after `await env.ready`). */
export function useBrowser() {
  const env = {};
  // Started at once, so that a file's own `before` can await `env.ready` whatever the order
  // its hooks run in.
  env.ready = (async () => {
    env.server = await startServer();
    env.browser = await launch();
    return env;
  })();
  before(() => env.ready);
  after(async () => {
    await env.ready.catch(() => {});
    await env.browser?.close();
    env.server?.stop();
  });
  return env;
}

/** The state of the widget mounted on the element with this id (its JS API), or null. */
export async function widgetState(page, id) {
  return page.evaluate((id) => {
    const el = document.getElementById(id);
    return el && el.refinery ? el.refinery.state() : null;
  }, id);
}

/** Waits until `pred` holds for the widget's state. The state changes only when the widget
 *  draws a frame, so between checks this waits for the next frame (or for the widget to be
 *  mounted), never for a time. */
export async function waitWidget(page, id, pred, what, timeout = 60000) {
  const t0 = Date.now();
  let s;
  for (;;) {
    s = await widgetState(page, id);
    if (s && pred(s)) return s;
    const left = timeout - (Date.now() - t0);
    const moved = left > 0 && await page.waitForFunction(([id, frames]) => {
      const el = document.getElementById(id);
      return !!(el && el.refinery) && el.refinery.state().frames !== frames;
    }, [id, s ? s.frames : null], { timeout: left }).then(() => true, () => false);
    if (!moved) {
      throw new Error(`${id}: timed out waiting for ${what}; last state: ${JSON.stringify(s)}`);
    }
  }
}

/** Waits until `pred` holds for widget `#id` and `pick(state)` is the same on two different
 *  frames (a widget sizes its panels and fits its view over its first frames). Frames are
 *  drawn by moving the pointer over a corner of the widget's canvas (a hover changes
 *  nothing). */
export async function settledWidget(page, id, pred, pick, what) {
  let a = await waitWidget(page, id, pred, what);
  for (let k = 0; k < 100; k++) {
    const r = await page.evaluate((id) => {
      const b = document.querySelector(`#${id} canvas`).getBoundingClientRect();
      return { x: b.left, y: b.top };
    }, id);
    await page.mouse.move(r.x + 3 + (k % 2), r.y + 3);
    const b = await waitWidget(page, id, (t) => pred(t) && t.frames > a.frames, what);
    if (JSON.stringify(pick(b)) === JSON.stringify(pick(a))) return b;
    a = b;
  }
  throw new Error(`${id}: ${what} did not settle in 100 frames`);
}

/** Pans widget `#id` with the right button from its canvas's centre: `moves` moves of
 *  `[dx, dy]` pixels each, every one waited on for two frames; returns each frame's CPU time
 *  (eframe's, `frame_cpu_ms`; nulls left out). `around` wraps the moves while the button is
 *  down (a profiler, for bench/pan-profile.mjs). */
export async function panWidget(page, id, moves, [dx, dy], around = (f) => f()) {
  const box = await (await page.$(`#${id} canvas`)).boundingBox();
  const [cx, cy, cw, ch] = (await widgetState(page, id)).canvas;
  const x = box.x + cx + cw / 2, y = box.y + cy + ch / 2;
  await page.mouse.click(x, y);
  await page.mouse.move(x, y);
  await page.mouse.down({ button: "right" });
  const times = [];
  await around(async () => {
    for (let i = 1; i <= moves; i++) {
      const f0 = (await widgetState(page, id)).frames;
      await page.mouse.move(x + dx * i, y + dy * i);
      await page.waitForFunction(([id, f0]) => document.getElementById(id).refinery.state().frames > f0 + 1,
        [id, f0], { polling: "raf" });
      const t = (await widgetState(page, id)).frame_cpu_ms;
      if (t !== null) times.push(t);
    }
  });
  await page.mouse.up({ button: "right" });
  return times;
}

/** The square with a hole (the engine's `Pslg::square_with_hole`) as a .poly text. */
export const SQUARE_WITH_HOLE = `8 2 0 0
1 0 0
2 1 0
3 1 1
4 0 1
5 0.35 0.35
6 0.65 0.35
7 0.65 0.65
8 0.35 0.65
8 0
1 1 2
2 2 3
3 3 4
4 4 1
5 5 6
6 6 7
7 7 8
8 8 5
1
1 0.5 0.5
`;

/** Defines `window.__png(b64)` in the page (do it after each navigation): a 2D context holding
 *  the base64 PNG, decoded by the page's own image decoder, for tests that read the pixels of
 *  a screenshot (`g.getImageData(...)`; `g.canvas` has its size). */
export async function installPngDecoder(page) {
  await page.evaluate(() => {
    window.__png = async (b64) => {
      const img = new Image();
      img.src = "data:image/png;base64," + b64;
      await img.decode();
      const c = document.createElement("canvas");
      c.width = img.width;
      c.height = img.height;
      const g = c.getContext("2d");
      g.drawImage(img, 0, 0);
      return g;
    };
  });
}

/** Drops a file on the app's canvas as the browser delivers one: a DataTransfer holding it,
 *  with dragenter, dragover and drop. */
export async function dropFile(page, name, text, type = "text/plain") {
  await page.evaluate(([name, text, type]) => {
    const canvas = document.getElementById("refinery_canvas");
    const dt = new DataTransfer();
    dt.items.add(new File([text], name, { type }));
    for (const kind of ["dragenter", "dragover", "drop"]) {
      canvas.dispatchEvent(new DragEvent(kind, { dataTransfer: dt, bubbles: true, cancelable: true }));
    }
  }, [name, text, type]);
}
