// Shared set-up for the browser tests: a static server on 127.0.0.1 and headless Chromium
// (the system one, through playwright-core; never a downloaded browser).
import { spawn } from "node:child_process";
import { once } from "node:events";
import net from "node:net";
import path from "node:path";
import fs from "node:fs";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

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

export async function startServer() {
  const port = await freePort();
  const proc = spawn("python3", ["-m", "http.server", String(port), "--bind", "127.0.0.1",
    "--directory", ROOT], { stdio: "ignore" });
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

/** Waits until egui has drawn frames after `frames`: the input sent since was processed.
 *  Moves the pointer off the widgets meanwhile, so that an idle app still draws. */
export async function framesAfter(page, frames, n = 2) {
  return waitState(page, (t) => t.frames >= frames + n, `${n} frames after frame ${frames}`);
}

/** Clicks the centre of the named widget of the page's app once its rectangle is settled
 *  (the same on two frames: menus size themselves on their first frame), then waits until
 *  the app has drawn the frames that process the click. Conditions only, no clock. */
export async function clickWidget(page, name) {
  let a = await waitState(page, (t) => t.widgets && t.widgets[name], `widget "${name}"`);
  for (;;) {
    await page.mouse.move(1, 1); // an event, so egui draws another frame
    const b = await waitState(page, (t) => t.widgets && t.widgets[name] && t.frames > a.frames,
      `widget "${name}"`);
    if (JSON.stringify(b.widgets[name]) === JSON.stringify(a.widgets[name])) break;
    a = b;
  }
  const [x, y, w, h] = a.widgets[name];
  const before = (await state(page)).frames;
  await page.mouse.click(x + w / 2, y + h / 2);
  await framesAfter(page, before);
}

/** Screen position of a world point, from the exported view and canvas rectangle. */
export function toScreen(s, [wx, wy]) {
  const [cx, cy, cw, ch] = s.canvas;
  return [cx + cw / 2 + (wx - s.view.center_x) * s.view.scale,
          cy + ch / 2 - (wy - s.view.center_y) * s.view.scale];
}
