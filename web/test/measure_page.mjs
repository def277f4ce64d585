// The set-up the two measurements share (arrival.mjs, export_frames.mjs): web/dist served on
// 127.0.0.1, headless Chromium with a fresh profile on it, the seed scene loaded to its first
// frame, and the page's probe. Not a test of its own (.ci/web runs test.mjs, which has its own
// server and checks).
//
// DIST: the web/dist to serve (default ../dist); PW: where playwright-core is installed
// (default here).
import { createServer } from "node:http";
import { readFile, mkdtemp, rm } from "node:fs/promises";
import { tmpdir } from "node:os";
import { extname, join, normalize } from "node:path";
import { createRequire } from "node:module";
const here = new URL(".", import.meta.url).pathname;
const require = createRequire((process.env.PW ?? here) + "/");
const { chromium } = require("playwright-core");
const dist = process.env.DIST ?? join(here, "..", "dist");
const types = { ".html": "text/html", ".js": "text/javascript", ".wasm": "application/wasm" };

/** The seed scene's page at its first frame: `page`, `probe()` (the page's probe, parsed),
 * `until(pred, what, timeout)` (polls the probe until `pred` holds), `first` (the probe at the
 * first frame) and `close()` (browser, server and profile). */
export async function openSeedPage() {
  const server = createServer(async (req, res) => {
    const url = new URL(req.url, "http://localhost");
    const path = normalize(url.pathname === "/" ? "/index.html" : url.pathname);
    try { const body = await readFile(join(dist, path)); res.writeHead(200, { "content-type": types[extname(path)] ?? "application/octet-stream" }); res.end(body); }
    catch { res.writeHead(404); res.end(); }
  });
  await new Promise((ok) => server.listen(0, "127.0.0.1", ok));
  const profile = await mkdtemp(join(tmpdir(), "cspace-m-"));
  const browser = await chromium.launchPersistentContext(profile, {
    executablePath: "/usr/bin/chromium", headless: true, viewport: { width: 1500, height: 760 },
    args: ["--no-sandbox", "--disable-gpu", "--no-first-run", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
  });
  const page = browser.pages()[0] ?? (await browser.newPage());
  page.on("console", (m) => { if (m.type() === "error") console.log("console error:", m.text()); });
  const probe = () => page.evaluate(() => JSON.parse(window.cspaceProbe?.() || "null"));
  async function until(pred, what, timeout = 120000) {
    const end = Date.now() + timeout;
    for (;;) { const p = await probe().catch(() => null); if (p && pred(p)) return p; if (Date.now() > end) throw new Error(what + JSON.stringify(p)); await page.waitForTimeout(50); }
  }
  await page.goto(`http://127.0.0.1:${server.address().port}/?scene=seed`);
  const first = await until((p) => p.frames >= 1 && p.cspace_plot && p.cspace_version >= 1 && !p.busy, "first frame");
  const close = async () => { await browser.close(); server.close(); await rm(profile, { recursive: true, force: true }); };
  return { page, probe, until, first, close };
}
