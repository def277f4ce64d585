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
import { openSeedPage } from "./measure_page.mjs";
const { page, probe, until, first, close } = await openSeedPage();
let p = first;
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
await close();
