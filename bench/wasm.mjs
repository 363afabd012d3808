// Runs the wasm engine in headless Chromium on .poly files and prints one JSON line per
// run: `node bench/wasm.mjs PARAMS_JSON FILE.poly...`. Each file is refined four times in the
// same page: cold (the first call: memory grows, the JIT warms up), then warm three times.
import fs from "node:fs";
import { startServer, launch } from "../tests/e2e/harness.mjs";

const [paramsJson, ...files] = process.argv.slice(2);
const server = await startServer();
const browser = await launch();
try {
  const page = await browser.newPage();
  await page.goto(`${server.url}/bench/wasm.html`);
  await page.waitForFunction(() => window.benchReady === true, null, { timeout: 60000 });
  for (const f of files) {
    const poly = fs.readFileSync(f, "utf8");
    for (const run of ["cold", "warm", "warm", "warm"]) {
      const r = await page.evaluate(([p, q]) => window.benchRefine(p, q), [poly, paramsJson]);
      console.log(JSON.stringify({ file: f, run, ...r }));
    }
    await page.reload();
    await page.waitForFunction(() => window.benchReady === true, null, { timeout: 60000 });
  }
} finally {
  await browser.close();
  server.stop();
}
