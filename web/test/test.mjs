// The explorer's web page (web/dist, built by web/build.sh) in headless Chromium: it serves the
// page on localhost, waits for the first frame and takes a screenshot, clicks a C-space cell
// and checks the workspace pane's pixels changed, draws a circle and checks the C-space pane
// changed, runs a plan and checks that a path appears, exports the figures (downloads: the
// PNGs decode and are not blank), runs a long plan in the planning worker while the page keeps
// drawing and cancels it, runs a big PRM* plan to its end while frames keep coming as its
// reply is taken in and its roadmap drawn in the raster worker (none of it on the page),
// exports it in the export worker (Cancel, then to the end: frames keep coming, the six files
// arrive), and fails on any console error.
//
//   cd web/test && npm ci && node --test test.mjs
//
// CHROMIUM (default /usr/bin/chromium) is the browser; screenshots go to SHOTS (default
// web/test/out). Timings (first frame, frames while dragging) are printed, not asserted.
import { test } from "node:test";
import assert from "node:assert/strict";
import { createServer } from "node:http";
import { readFile, mkdir, mkdtemp, rm, writeFile } from "node:fs/promises";
import { tmpdir } from "node:os";
import { extname, join, normalize, dirname } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const here = dirname(fileURLToPath(import.meta.url));
const dist = join(here, "..", "dist");
const shots = process.env.SHOTS ?? join(here, "out");
const types = {
  ".html": "text/html; charset=utf-8",
  ".js": "text/javascript; charset=utf-8",
  ".wasm": "application/wasm",
};

/** A static server of web/dist on 127.0.0.1 (a free port). */
async function serve() {
  const server = createServer(async (req, res) => {
    const url = new URL(req.url, "http://localhost");
    const path = normalize(url.pathname === "/" ? "/index.html" : url.pathname);
    try {
      const body = await readFile(join(dist, path));
      res.writeHead(200, { "content-type": types[extname(path)] ?? "application/octet-stream" });
      res.end(body);
    } catch {
      res.writeHead(404);
      res.end();
    }
  });
  await new Promise((ok) => server.listen(0, "127.0.0.1", ok));
  return server;
}

const probe = (page) => page.evaluate(() => JSON.parse(window.cspaceProbe?.() || "null"));

/** Waits until `pred(probe)` holds (polling the page), returning that probe. */
async function until(page, pred, what, timeout = 20000) {
  const end = Date.now() + timeout;
  for (;;) {
    const p = await probe(page).catch(() => null);
    if (p && pred(p)) return p;
    if (Date.now() > end) throw new Error(`timed out waiting for ${what}; last probe: ${JSON.stringify(p)}`);
    await page.waitForTimeout(50);
  }
}

/** The screenshot of a probe rectangle [left, top, right, bottom]. */
const shot = (page, r) =>
  page.screenshot({ clip: { x: r[0], y: r[1], width: r[2] - r[0], height: r[3] - r[1] } });

/** A point a fraction (fx, fy) across rectangle r. */
const at = (r, fx, fy) => [r[0] + fx * (r[2] - r[0]), r[1] + fy * (r[3] - r[1])];

/** Lets the page draw what the last input changed: egui draws only when something changed, so
 * this waits for a new frame (or 5 s: SwiftShader's frames are slow on a loaded machine), a
 * little more, then for the jobs to finish. */
async function settle(page, since) {
  const f = since ?? (await probe(page)).frames;
  await until(page, (p) => p.frames > f, "a new frame", 5000).catch(() => {});
  await page.waitForTimeout(250);
  await until(page, (p) => !p.busy, "the jobs to finish");
}

test("the explorer runs in headless Chromium", async () => {
  await mkdir(shots, { recursive: true });
  const server = await serve();
  const profile = await mkdtemp(join(tmpdir(), "cspace-chromium-"));
  // A fresh profile (Playwright's persistent context is how it takes a --user-data-dir).
  const browser = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
    headless: true,
    viewport: { width: 1500, height: 760 },
    args: [
      "--no-sandbox",
      "--disable-gpu",
      "--disable-quic",
      "--no-first-run",
      "--disable-background-networking",
      "--disable-component-update",
      "--disable-sync",
      // WebGL without a GPU: Chromium's software renderer.
      "--use-angle=swiftshader",
      "--enable-unsafe-swiftshader",
    ],
  });
  const errors = [];
  const timings = {};
  try {
    const page = browser.pages()[0] ?? (await browser.newPage());
    page.on("console", (m) => {
      if (m.type() === "error") errors.push(`console: ${m.text()}`);
    });
    page.on("pageerror", (e) => errors.push(`page error: ${e.message}`));
    const port = server.address().port;
    const started = Date.now();
    await page.goto(`http://127.0.0.1:${port}/?scene=seed`);
    // The first frame with the panes laid out and the C-space computed.
    let p = await until(page, (p) => p.frames >= 1 && p.cspace_plot && p.cspace_version >= 1, "the first frame");
    timings.first_frame_ms = Date.now() - started;
    // Where the time went, on the page's clock (ms from its start): the script running, the
    // wasm module fetched, compiled and instantiated, eframe started, the first frame with a
    // C-space drawn.
    timings.first_frame_page = {
      ...(await page.evaluate(() => window.cspaceTimings)),
      first_frame: p.first_frame_at,
    };
    await settle(page);
    await writeFile(join(shots, "first.png"), await page.screenshot());
    p = await probe(page);
    assert.ok(p.workspace && p.task, `the three panes are laid out: ${JSON.stringify(p)}`);

    // Click a C-space cell: the arm moves, so the workspace pane changes.
    const workspaceBefore = await shot(page, p.workspace);
    await page.mouse.click(...at(p.cspace_plot, 0.3, 0.7));
    await settle(page);
    const workspaceAfter = await shot(page, p.workspace);
    assert.ok(!workspaceBefore.equals(workspaceAfter), "the workspace pane changed after a C-space click");
    await writeFile(join(shots, "cspace-click.png"), await page.screenshot());

    // Draw a circle with the Circle tool: the C-space pane changes.
    p = await probe(page);
    const obstacles = p.obstacles;
    const cspaceBefore = await shot(page, p.cspace_plot);
    await page.mouse.click(...at(p.circle_button, 0.5, 0.5));
    await settle(page);
    const centre = at(p.workspace, 0.62, 0.3);
    await page.mouse.click(...centre);
    await page.mouse.move(centre[0] + 12, centre[1], { steps: 4 });
    await page.mouse.click(centre[0] + 12, centre[1]);
    p = await until(page, (p) => p.obstacles === obstacles + 1 && !p.busy, "the new circle");
    await settle(page);
    const cspaceAfter = await shot(page, p.cspace_plot);
    assert.ok(!cspaceBefore.equals(cspaceAfter), "the C-space pane changed after drawing a circle");
    await writeFile(join(shots, "circle.png"), await page.screenshot());

    // Drag the new circle with the Select tool: frames drawn and C-space versions while dragging.
    await page.mouse.click(...at(p.select_button, 0.5, 0.5));
    await settle(page);
    const before = await probe(page);
    const dragStart = Date.now();
    await page.mouse.move(...centre);
    await page.mouse.down();
    for (let i = 1; i <= 40; i++) {
      await page.mouse.move(centre[0] + (i % 2 ? 1 : -1) * (i / 4), centre[1] + i / 8);
    }
    await page.mouse.up();
    const after = await probe(page);
    const dragMs = Date.now() - dragStart;
    const redraws = after.redraws - before.redraws;
    timings.drag = {
      moves: 40,
      ms: dragMs,
      frames: after.frames - before.frames,
      cspace_redraws: redraws,
      // Per frame that showed a new C-space grid: the app's own work, and eframe's CPU time of
      // the whole frame (tessellation and WebGL calls included).
      ui_ms_mean: (after.redraw_ui_ms - before.redraw_ui_ms) / redraws,
      cpu_ms_mean: (after.redraw_cpu_ms - before.redraw_cpu_ms) / redraws,
    };
    assert.ok(after.cspace_version > before.cspace_version, "the C-space was redrawn while dragging");

    // Plan from the scene's start to its goal: a path appears in the C-space pane.
    p = await settle(page).then(() => probe(page));
    const beforePlan = await shot(page, p.cspace_plot);
    await page.mouse.click(...at(p.plan_button, 0.5, 0.5));
    p = await until(page, (p) => p.has_path && !p.busy, "a planned path", 60000);
    await settle(page);
    const afterPlan = await shot(page, p.cspace_plot);
    assert.ok(!beforePlan.equals(afterPlan), "the C-space pane shows the path");
    assert.match(p.status, /path of \d+ waypoints/);
    await writeFile(join(shots, "plan.png"), await page.screenshot());

    // Export: the six figures are downloaded; the PNGs decode (in the page) and are not blank.
    const downloads = [];
    page.on("download", (d) => downloads.push(d));
    await page.mouse.click(...at(p.export_button, 0.5, 0.5));
    p = await until(page, (p) => /exported/.test(p.status) && !p.busy, "the export", 60000);
    const waitUntil = Date.now() + 10000;
    while (downloads.length < 6 && Date.now() < waitUntil) await page.waitForTimeout(100);
    const names = downloads.map((d) => d.suggestedFilename()).sort();
    assert.deepEqual(
      names,
      ["cspace.png", "cspace.svg", "taskspace.png", "taskspace.svg", "workspace.png", "workspace.svg"],
    );
    for (const d of downloads.filter((d) => d.suggestedFilename().endsWith(".png"))) {
      const file = join(shots, `export-${d.suggestedFilename()}`);
      await d.saveAs(file);
      const bytes = await readFile(file);
      const look = await page.evaluate(async (b64) => {
        const raw = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
        const image = await createImageBitmap(new Blob([raw], { type: "image/png" }));
        const canvas = new OffscreenCanvas(image.width, image.height);
        const g = canvas.getContext("2d");
        g.drawImage(image, 0, 0);
        const px = g.getImageData(0, 0, image.width, image.height).data;
        const colours = new Set();
        let dark = 0;
        for (let i = 0; i < px.length; i += 4) {
          colours.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
          if (px[i] + px[i + 1] + px[i + 2] < 200) dark++;
        }
        return { width: image.width, height: image.height, colours: colours.size, dark };
      }, bytes.toString("base64"));
      assert.equal(look.width, 1600, `${d.suggestedFilename()}: ${JSON.stringify(look)}`);
      assert.ok(look.colours > 20 && look.dark > 1000, `${d.suggestedFilename()} is blank: ${JSON.stringify(look)}`);
      timings[`export_${d.suggestedFilename()}`] = look;
    }

    // A long plan (100 000 samples, 60 neighbours each) runs in the planning worker: the page goes on drawing
    // (frames counted while it runs, each probe answered at once), and Cancel stops it.
    await page.evaluate(() => window.cspacePlanSize(100000, 60));
    await settle(page);
    await page.mouse.click(...at(p.plan_button, 0.5, 0.5));
    p = await until(page, (p) => p.planning, "the long plan to start");
    const framesAtStart = p.frames;
    let slowest = 0;
    let probes = 0;
    // Watched for 1 s, then cancelled at once (the screenshot comes after): a 40-neighbour plan
    // of this size ran to its end in about 2 s on a quiet 2-core machine, before a Cancel sent
    // after 1.5 s and a screenshot reached it; with 60 neighbours it runs longer still.
    const watchEnd = Date.now() + 1000;
    while (Date.now() < watchEnd) {
      const t = Date.now();
      p = await probe(page);
      probes++;
      slowest = Math.max(slowest, Date.now() - t);
      await page.waitForTimeout(100);
    }
    assert.ok(p.planning, `the long plan still runs after 1 s: ${p.status}`);
    timings.long_plan = { frames: p.frames - framesAtStart, probes, slowest_probe_ms: slowest };
    // A plan on the page's own thread would freeze it: no frame at all until the plan ends
    // (so none while it still runs), and one probe answered only then. The page repaints
    // every 50 ms while a job runs; on a loaded 2-core machine SwiftShader's frames take far
    // longer (0.5 s and more), so frames and answers while the plan runs are the claim, not
    // a frame rate.
    assert.ok(
      p.frames - framesAtStart >= 2 && probes >= 2,
      `frames while planning: ${JSON.stringify(timings.long_plan)}`,
    );
    const cancelAt = Date.now();
    await page.mouse.click(...at(p.plan_button, 0.5, 0.5));
    await writeFile(join(shots, "long-plan.png"), await page.screenshot());
    p = await until(page, (p) => !p.planning && !p.busy, "the cancelled plan to stop", 30000);
    timings.long_plan.cancel_ms = Date.now() - cancelAt;
    assert.match(p.status, /cancel/i);
    // And the next plan (a fresh worker) runs to its path.
    await page.evaluate(() => window.cspacePlanSize(500, 10));
    await settle(page);
    await page.mouse.click(...at(p.plan_button, 0.5, 0.5));
    p = await until(page, (p) => p.has_path && !p.busy && !p.planning, "a plan after the cancel", 60000);
    assert.match(p.status, /path of \d+ waypoints/);

    // A big PRM* plan (30 000 samples, about 700 000 edges; the 100 000-sample measurement is
    // web/test/arrival.mjs) runs to its end: its reply is taken in (the drawing's typed arrays
    // kept as they came, the roadmap file copied a slice a frame) and its roadmap's picture
    // drawn in the raster worker, the page only uploading the pixels; frames keep coming
    // meanwhile. Counted with requestAnimationFrame, which fires only when the page's thread
    // is free; the longest gap between callbacks is the longest frame (printed, not
    // asserted: it depends on the machine's load).
    await page.evaluate(() => {
      window.cspacePlanner("prm-star");
      window.cspacePlanSize(30000, 10);
    });
    await settle(page);
    await page.evaluate(() => {
      // Tasks of the page's thread over 50 ms (Chromium's long tasks): what held frames up.
      window.longTasks = [];
      new PerformanceObserver((list) => {
        for (const e of list.getEntries()) window.longTasks.push([e.startTime, e.duration]);
      }).observe({ type: "longtask" });
      window.rafTimes = [];
      const tick = (t) => {
        window.rafTimes.push(t);
        requestAnimationFrame(tick);
      };
      requestAnimationFrame(tick);
    });
    const planAt = await page.evaluate(() => performance.now());
    await page.mouse.click(...at(p.plan_button, 0.5, 0.5));
    p = await until(
      page,
      (p) => p.has_path && !p.planning && !p.busy && !p.roadmap_pending && p.has_roadmap,
      "the big PRM* plan and its roadmap",
      240000,
    );
    await page.waitForTimeout(500);
    const arrival = await page.evaluate(
      ({ planAt, arrival, raster }) => {
        const times = window.rafTimes.filter((t) => t >= planAt);
        const gaps = (from, to) => {
          const r = times.filter((t) => t >= from && t <= to);
          let longest = 0;
          for (let i = 1; i < r.length; i++) longest = Math.max(longest, r[i] - r[i - 1]);
          const tasks = window.longTasks.filter(([t, d]) => t + d >= from && t <= to);
          const longest_task_ms = Math.max(0, ...tasks.map(([, d]) => d));
          return { frames: r.length, longest_ms: longest, long_tasks: tasks.length, longest_task_ms };
        };
        return {
          reply: { ms: arrival[1] - arrival[0], slices: arrival[2], ...gaps(arrival[0], arrival[1]) },
          raster: { ms: raster[1] - raster[0], slices: raster[2], ...gaps(raster[0], raster[1]) },
          whole_plan: gaps(planAt, Math.max(arrival[1], raster[1])),
        };
      },
      { planAt, arrival: p.arrival, raster: p.raster },
    );
    timings.big_prm_star = { status: p.status, ...arrival, raster_max_ui_ms: p.raster_max_ui_ms };
    // The app's own work (ExplorerApp::ui) and eframe's CPU time per frame over the last
    // frames: what of a long task was the page's work (the rest is the software renderer and
    // the machine's load).
    const recent = p.recent.filter(([t]) => t >= planAt);
    timings.big_prm_star.page_work = {
      frames: recent.length,
      max_ui_ms: Math.max(0, ...recent.map((f) => f[1])),
      max_cpu_ms: Math.max(0, ...recent.map((f) => f[2])),
    };
    await writeFile(join(shots, "big-prm-star.png"), await page.screenshot());
    assert.match(p.status, /prm-star: path of \d+ waypoints/);
    const bigEdges = Number(/(\d+) edges/.exec(p.status)?.[1]);
    assert.ok(bigEdges > 400000, `a big roadmap: ${p.status}`);
    // The raster worker drew the picture: no frame of the page drew any of it (so none was
    // held up by it, whatever the machine's load); frames came while the plan ran and
    // arrived (a page busy planning or drawing would give none until the end); the reply is
    // taken in a slice a frame (within one on a quiet machine): at least one callback per two
    // slices. How many frames fall within the worker's raster itself depends on the load
    // (on a loaded 2-core machine SwiftShader's frames come a second apart), so it is printed.
    assert.equal(p.raster_page_frames, 0, `the page drew the raster itself: ${JSON.stringify(arrival.raster)}`);
    assert.ok(arrival.raster.slices >= 1 && arrival.raster.frames >= 1, `the raster: ${JSON.stringify(arrival.raster)}`);
    assert.ok(arrival.whole_plan.frames >= 2, `frames while the plan ran and arrived: ${JSON.stringify(arrival.whole_plan)}`);
    assert.ok(arrival.reply.slices >= 1 && arrival.reply.frames >= Math.floor(arrival.reply.slices / 2),
      `frames while the reply was taken in: ${JSON.stringify(arrival.reply)}`);

    // The export of the big plan (its roadmap file read and 700 000 edges drawn into the
    // C-space PNG and SVG) runs in the export worker: Cancel stops it (no file downloaded),
    // and run again its six files are downloaded while frames keep coming (the longest gap
    // between animation frames, long tasks and the page's own work per frame are printed).
    const bigDownloads = [];
    page.on("download", (d) => bigDownloads.push(d));
    await page.mouse.click(...at(p.export_button, 0.5, 0.5));
    p = await until(page, (p) => p.exporting, "the big export to start");
    await page.mouse.click(...at(p.export_button, 0.5, 0.5));
    p = await until(page, (p) => !p.exporting, "the cancelled export to stop", 10000);
    assert.match(p.status, /export cancelled/);
    const exportAt = await page.evaluate(() => performance.now());
    const exportClock = Date.now();
    await page.mouse.click(...at(p.export_button, 0.5, 0.5));
    p = await until(page, (p) => /exported/.test(p.status) && !p.exporting, "the big export", 240000);
    const exportEnd = await page.evaluate(() => performance.now());
    const bigWait = Date.now() + 10000;
    while (bigDownloads.length < 6 && Date.now() < bigWait) await page.waitForTimeout(100);
    assert.deepEqual(
      bigDownloads.map((d) => d.suggestedFilename()).sort(),
      ["cspace.png", "cspace.svg", "taskspace.png", "taskspace.svg", "workspace.png", "workspace.svg"],
      "the big export's files (and none of the cancelled one's)",
    );
    const bigPng = join(shots, "big-export-cspace.png");
    await bigDownloads.find((d) => d.suggestedFilename() === "cspace.png").saveAs(bigPng);
    timings.big_export = await page.evaluate(
      ({ from, to }) => {
        const r = window.rafTimes.filter((t) => t >= from && t <= to);
        let longest = 0;
        for (let i = 1; i < r.length; i++) longest = Math.max(longest, r[i] - r[i - 1]);
        const tasks = window.longTasks.filter(([t, d]) => t + d >= from && t <= to);
        return {
          ms: to - from,
          frames: r.length,
          longest_frame_gap_ms: longest,
          long_tasks: tasks.length,
          longest_task_ms: Math.max(0, ...tasks.map(([, d]) => d)),
        };
      },
      { from: exportAt, to: exportEnd },
    );
    const exportRecent = p.recent.filter(([t]) => t >= exportAt);
    timings.big_export.max_ui_ms = Math.max(0, ...exportRecent.map((f) => f[1]));
    timings.big_export.wall_ms = Date.now() - exportClock;
    assert.ok(timings.big_export.frames >= 2, `frames while the big export ran: ${JSON.stringify(timings.big_export)}`);
  } finally {
    await browser.close();
    server.close();
    await rm(profile, { recursive: true, force: true });
    console.log(`timings: ${JSON.stringify(timings)}`);
  }
  assert.deepEqual(errors, [], "no console errors");
});
