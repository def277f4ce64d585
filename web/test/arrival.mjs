// A measurement, not a test: the longest frame (gap between requestAnimationFrame callbacks,
// which fire only when the page's thread is free) from pressing Plan on a 100 000-sample plan
// until its path and roadmap are shown, with the probe's times of the reply's intake and the
// roadmap's raster.
//
//   cd web/test && PLANNER=prm-star node arrival.mjs
//
// DIST: the web/dist to serve (default ../dist); PLANNER: the planner (needs the page's
// cspacePlanner hook; default the page's, PRM); K: neighbours for PRM (default 40); PW: where
// playwright-core is installed (default here).
import { openSeedPage } from "./measure_page.mjs";
const { page, probe, until, first, close } = await openSeedPage();
let p = first;
await page.waitForTimeout(1000);
if (process.env.PLANNER) await page.evaluate((n) => window.cspacePlanner(n), process.env.PLANNER);
await page.evaluate((k) => window.cspacePlanSize(100000, k), Number(process.env.K ?? 40));
await page.waitForTimeout(1000);
p = await probe();
await page.evaluate(() => { window.__raf = []; const tick = (t) => { window.__raf.push(t); requestAnimationFrame(tick); }; requestAnimationFrame(tick); });
const b = p.plan_button;
const t0 = await page.evaluate(() => performance.now());
await page.mouse.click((b[0] + b[2]) / 2, (b[1] + b[3]) / 2);
p = await until((p) => p.has_path && !p.busy && !p.planning && !p.roadmap_pending, "the plan", 600000);
await page.waitForTimeout(2000);
const out = await page.evaluate(({ t0, arrival, raster }) => {
  const r = window.__raf.filter((t) => t >= t0);
  const longest = (from, to) => {
    const w = r.filter((t) => t >= from && t <= to);
    let worst = 0;
    for (let i = 1; i < w.length; i++) worst = Math.max(worst, w[i] - w[i - 1]);
    return { callbacks: w.length, longest_frame_ms: worst };
  };
  return {
    whole: { span_ms: r[r.length - 1] - r[0], ...longest(t0, Infinity) },
    reply: arrival && { ms: arrival[1] - arrival[0], slices: arrival[2], ...longest(arrival[0], arrival[1]) },
    raster: raster && { ms: raster[1] - raster[0], slices: raster[2], ...longest(raster[0], raster[1]) },
  };
}, { t0, arrival: p.arrival ?? null, raster: p.raster ?? null });
console.log(JSON.stringify({ ...out, status: p.status }));
await close();
