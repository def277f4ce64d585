// A measurement, not a test: the page's frames while the Export button exports a big PRM*
// plan (SAMPLES samples, default 30 000, 10 neighbours: about 700 000 edges): the longest gap
// between requestAnimationFrame callbacks (which fire only when the page's thread is free),
// Chromium's long tasks, and the longest ExplorerApp::ui of the probe's last frames, from the
// click until the status says "exported" and the six files were downloaded.
//
//   cd web/test && node export_frames.mjs
//
// DIST: the web/dist to serve (default ../dist: an older build measures the export on the
// page); PW: where playwright-core is installed (default here).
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
let p = await until((p) => p.frames >= 1 && p.cspace_plot && p.cspace_version >= 1 && !p.busy, "first frame");
await page.evaluate((n) => { window.cspacePlanner("prm-star"); window.cspacePlanSize(n, 10); }, Number(process.env.SAMPLES ?? 30000));
await page.waitForTimeout(1000);
p = await probe();
const b = p.plan_button;
await page.mouse.click((b[0] + b[2]) / 2, (b[1] + b[3]) / 2);
p = await until((p) => p.has_path && !p.busy && !p.planning && !p.roadmap_pending, "the plan", 600000);
await page.waitForTimeout(2000);
const downloads = [];
page.on("download", (d) => downloads.push(d.suggestedFilename()));
await page.evaluate(() => {
  window.__raf = []; window.__long = [];
  new PerformanceObserver((l) => { for (const e of l.getEntries()) window.__long.push([e.startTime, e.duration]); }).observe({ type: "longtask" });
  const tick = (t) => { window.__raf.push(t); requestAnimationFrame(tick); }; requestAnimationFrame(tick);
});
const t0 = await page.evaluate(() => performance.now());
const wall = Date.now();
const e = p.export_button;
await page.mouse.click((e[0] + e[2]) / 2, (e[1] + e[3]) / 2);
p = await until((p) => /exported/.test(p.status) && !p.busy, "the export", 600000);
while (downloads.length < 6 && Date.now() - wall < 600000) await page.waitForTimeout(50);
const t1 = await page.evaluate(() => performance.now());
const out = await page.evaluate(({ t0, t1 }) => {
  const r = window.__raf.filter((t) => t >= t0 && t <= t1);
  let worst = 0;
  for (let i = 1; i < r.length; i++) worst = Math.max(worst, r[i] - r[i - 1]);
  const tasks = window.__long.filter(([t, d]) => t + d >= t0 && t <= t1);
  return { ms: t1 - t0, frames: r.length, longest_frame_ms: worst, long_tasks: tasks.length,
    longest_task_ms: Math.max(0, ...tasks.map(([, d]) => d)), long_task_total_ms: tasks.reduce((s, [, d]) => s + d, 0) };
}, { t0, t1 });
const recent = p.recent.filter(([t]) => t >= t0);
console.log(JSON.stringify({ ...out, slow_frames: recent.filter((f) => f[1] > 30).map((f) => [Math.round(f[0] - t0), f[1], f[2]]), max_ui_ms_last_frames: Math.max(0, ...recent.map((f) => f[1])), downloads: downloads.sort(), status: p.status }));
await browser.close(); server.close(); await rm(profile, { recursive: true, force: true });
