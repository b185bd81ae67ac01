// Issue 7, benchmark 2: frames in a real browser. Headless Chromium (Debian's, no GPU, so
// Skia's software rasteriser) renders every view of the "Varying number" scene at 500 and
// 5,000 robots on the frame benchmark page (/static/bench/frames.html): a warm-up, then
// FRAMES frames of one tick and one drawing each, timed inside wasm
// (client/src/bench_frames.rs). Prints a Markdown table per devicePixelRatio: median and
// 99th percentile of the whole frame (simulation + issuing the drawing + rasterising it),
// its parts, and the requestAnimationFrame intervals; `--json FILE` writes every sample.
//
//   source scripts/lib/toolchain.sh && build_bench_bundle && cargo build -p swarm-server
//   node bench/browser-frames.mjs [--frames 600] [--warmup 120] [--dpr 1,2] [--robots 500,5000]
//                                 [--views full-state,convex-hull,mean,mean-variance] [--json out.json]
//                                 [--throttle 1]
//
// --throttle N runs every page under DevTools' N-times CPU throttling
// (Emulation.setCPUThrottlingRate), to see where a slow device's frame goes (issue 22).
//
// bench/browser.sh builds what it needs and runs this and bench/page-weight.mjs.
import fs from 'node:fs';
import { environment, launchBrowser, median, ms, quantile, startServer } from './lib/harness.mjs';

const VIEWS = ['full-state', 'convex-hull', 'mean', 'mean-variance'];
const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
};
const list = (name, fallback) => option(name, fallback).split(',').filter(Boolean);
const frames = Number(option('frames', '600'));
const warmup = Number(option('warmup', '120'));
const dprs = list('dpr', '1,2').map(Number);
const robotCounts = list('robots', '500,5000').map(Number);
const views = list('views', VIEWS.join(','));
const jsonOut = option('json', null);
const throttle = Number(option('throttle', '1'));
// The targets of issue 7.
const TARGET_P99_5000_FULL = 16.7;
const TARGET_500 = 4;

const server = await startServer();
const browser = await launchBrowser();
const results = [];
try {
  const env = await environment(browser);
  console.error(`Chromium ${env.chromium}, ${env.cpu}, ${frames} frames after ${warmup} of warm-up`);
  for (const dpr of dprs) {
    for (const view of views) {
      for (const robots of robotCounts) {
        // A fresh context per run: nothing cached, no state of the run before.
        const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: dpr });
        const page = await context.newPage();
        const errors = [];
        page.on('pageerror', (e) => errors.push(e.message));
        page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
        if (throttle !== 1) await (await context.newCDPSession(page)).send('Emulation.setCPUThrottlingRate', { rate: throttle });
        const url = `${server.base}/static/bench/frames.html?robots=${robots}&view=${view}&frames=${frames}&warmup=${warmup}`;
        await page.goto(url);
        const timeout = Math.max(60000, (frames + warmup) * 200);
        await page.waitForFunction(() => window.swarmControlBench && (window.swarmControlBench.result || window.swarmControlBench.error), null, { timeout, polling: 250 });
        const { result, error } = await page.evaluate(() => window.swarmControlBench);
        if (error || !result) throw new Error(`${view} at ${robots}: ${error} ${errors.join('; ')}`);
        if (result.robots !== robots) throw new Error(`${view}: asked for ${robots} robots, the page ran ${result.robots}`);
        const s = result.samples;
        const row = { dpr, view, robots, pageDpr: result.devicePixelRatio, ticks: result.tick, frames: s.total.length };
        for (const part of ['total', 'sim', 'draw', 'raster', 'raf_interval']) {
          row[part] = { median: median(s[part]), p99: quantile(s[part], 0.99), max: Math.max(...s[part]) };
        }
        row.samples = s;
        results.push(row);
        console.error(
          `dpr ${dpr} ${view.padEnd(13)} ${String(robots).padStart(5)}: frame median ${ms(row.total.median)} ms, p99 ${ms(row.total.p99)} ms` +
            ` (sim ${ms(row.sim.median)}, draw ${ms(row.draw.median)}, raster ${ms(row.raster.median)}; rAF ${ms(row.raf_interval.median)} / p99 ${ms(row.raf_interval.p99)})`,
        );
        await context.close();
      }
    }
  }

  const throttled = throttle === 1 ? '' : `, CPU throttled ${throttle}x`;
  console.log(`\nChromium ${env.chromium} headless, --disable-gpu (software rasterising)${throttled}, ${env.cpu}, ${env.date}; ${frames} frames after ${warmup} of warm-up; milliseconds.\n`);
  for (const dpr of dprs) {
    console.log(`devicePixelRatio ${dpr}, viewport 1280×800, canvas 600×600:\n`);
    console.log('| view | robots | frame median | frame p99 | sim median | sim p99 | draw median | draw p99 | raster median | raster p99 | rAF interval median | rAF p99 |');
    console.log('|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|');
    for (const r of results.filter((r) => r.dpr === dpr)) {
      const cells = ['total', 'sim', 'draw', 'raster', 'raf_interval'].flatMap((p) => [ms(r[p].median), ms(r[p].p99)]);
      console.log(`| ${r.view} | ${r.robots} | ${cells.join(' | ')} |`);
    }
    console.log('');
  }
  console.log('Targets:');
  for (const r of results) {
    if (r.robots === 5000 && r.view === 'full-state') {
      console.log(`- dpr ${r.dpr}, full-state at 5,000: p99 ${ms(r.total.p99)} ms against ${TARGET_P99_5000_FULL} ms: ${r.total.p99 < TARGET_P99_5000_FULL ? 'met' : 'missed'}`);
    }
    if (r.robots === 500) {
      console.log(`- dpr ${r.dpr}, ${r.view} at 500: median ${ms(r.total.median)} ms, p99 ${ms(r.total.p99)} ms against ${TARGET_500} ms: ${r.total.p99 < TARGET_500 ? 'met (p99)' : r.total.median < TARGET_500 ? 'met (median), not at p99' : 'missed'}`);
    }
  }
  if (jsonOut) {
    fs.writeFileSync(jsonOut, JSON.stringify({ env, frames, warmup, results }, null, 1));
    console.error(`samples written to ${jsonOut}`);
  }
} finally {
  await browser.close();
  await server.stop();
}
